//! The design problem: the study's `[design]` variables mapped to the unit box, the profile
//! evaluation as objective, and the transient checks of MODEL.md §4.5 as constraints on every
//! design that could become the incumbent.
//!
//! [`PlantObjective`] holds no lock and no lazily filled value: its β = 0 baselines are solved
//! when it is built, before any parallel region, so its evaluations may run in any rayon job at
//! any thread count. The search's cache, incumbent and transient gate are the
//! [`super::gate::GatedObjective`]'s, which never holds a lock while it waits on parallel work.

use rayon::prelude::*;
use serde::Serialize;

use crate::design::{Design, N_VARIABLES, VARIABLES};
use crate::evaluate::aggregate::totals;
use crate::evaluate::{evaluate_with_baselines, Baselines, BinResult, Evaluation};
use crate::model::assist::AssistLaw;
use crate::model::blower::AirSupply;
use crate::model::control::ControlMode;
use crate::params::gains::Gains;
use crate::plant::{Ship, ShipError};
use crate::profile::Profile;
use crate::study::{DesignVar, Objective as Goal, Study};
use crate::transient::{
    run, run_blower, KeyFigures, Run, ScenarioSpec, TransientError, TransientLimit,
};

/// A candidate is checked in transients when it beats the incumbent by more than this fraction;
/// closer ones stay "pending" and the search's final best is checked at the end
/// ([`super::gate::GatedObjective::confirm_best`]), so that polishing steps of a local search do not each cost a
/// transient run.
pub const CHECK_MARGIN: f64 = 1e-3;

/// A variable within this fraction (1 %) of its range from a bound is reported as on the bound (the
/// local searches approach a bound asymptotically through their box transform).
pub const BOUND_TOL: f64 = 1e-2;

/// The continuous design variables of a study and the assist law and air supply of one search.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignMap {
    /// Bounds and start of each variable (SI: the rating in W), in [`VARIABLES`] order.
    pub vars: [DesignVar; N_VARIABLES],
    /// The assist law held by this search.
    pub law: AssistLaw,
    /// The air supply held by this search (MODEL.md §7.2, §7.3).
    pub supply: AirSupply,
    /// Indices of the free (not fixed) variables; the droop gain is fixed for the astatic law,
    /// which does not use it, and each source's variables for a supply without that source.
    pub free: Vec<usize>,
    /// The controller gains every design of the map starts from: the study's, or for a hybrid
    /// search those its start took from a source's optimum (the transient gate may retune the
    /// free ones, [`super::gains`]).
    pub gains: Gains,
}

impl DesignMap {
    /// The map of `study` for assist law `law` with the bleed as the air supply.
    pub fn new(study: &Study, law: AssistLaw) -> Self {
        Self::with_supply(study, law, AirSupply::Bleed)
    }

    /// The map of `study` for assist law `law` and air supply `supply`.
    pub fn with_supply(study: &Study, law: AssistLaw, supply: AirSupply) -> Self {
        let d = &study.design;
        let vars = VARIABLES.map(|v| *(v.space)(d));
        let free = (0..N_VARIABLES)
            .filter(|&i| !vars[i].fixed && vars[i].max > vars[i].min)
            .filter(|&i| VARIABLES[i].used_by(law) && VARIABLES[i].used_by_supply(supply))
            .collect();
        DesignMap {
            vars,
            law,
            supply,
            free,
            gains: Gains::of(&study.plant.controllers),
        }
    }

    /// Physical values of all the variables at unit-box point `x` (fixed ones at their start).
    pub fn values(&self, x: &[f64]) -> [f64; N_VARIABLES] {
        let mut v = self.vars.map(|d| d.start);
        for (k, &i) in self.free.iter().enumerate() {
            let d = &self.vars[i];
            v[i] = d.min + x[k].clamp(0.0, 1.0) * (d.max - d.min);
        }
        v
    }

    /// The design at unit-box point `x`.
    pub fn design(&self, x: &[f64]) -> Design {
        Design::from_values(self.values(x), self.law, self.supply, self.gains)
    }

    /// The unit-box point of a design's free variables.
    pub fn unit(&self, d: &Design) -> Vec<f64> {
        let v = d.values();
        self.free
            .iter()
            .map(|&i| {
                let b = &self.vars[i];
                ((v[i] - b.min) / (b.max - b.min)).clamp(0.0, 1.0)
            })
            .collect()
    }

    /// Names of the free variables whose value at `x` sits on a bound (within [`BOUND_TOL`] of
    /// the range).
    pub fn bounds_active(&self, x: &[f64]) -> Vec<String> {
        self.free
            .iter()
            .zip(x)
            .filter_map(|(&i, &u)| {
                if u <= BOUND_TOL {
                    Some(format!("{} (lower)", VARIABLES[i].key))
                } else if u >= 1.0 - BOUND_TOL {
                    Some(format!("{} (upper)", VARIABLES[i].key))
                } else {
                    None
                }
            })
            .collect()
    }
}

/// One failure of a design's transient checks, shown (and serialised) as `run: limit` or as the
/// reason a run could not be made.
#[derive(Debug, Clone, PartialEq)]
pub enum TransientFailure {
    /// A §4.5 limit broken in one run.
    Limit {
        /// The run's scenario name (`…/switch-off` for the window after the switch-off).
        run: String,
        /// The limit broken.
        limit: TransientLimit,
    },
    /// A run that could not be set up or completed.
    Stopped(RunError),
}

/// Why one of a design's transient runs could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The bin's loading condition is not one of the profile's.
    #[error("unknown condition {0}")]
    UnknownCondition(String),
    /// The plant cannot be set up in the condition.
    #[error(transparent)]
    Ship(#[from] ShipError),
    /// The design's values are outside their declared ranges ([`Design::apply`]).
    #[error("parameter out of range: {0}")]
    Parameter(#[from] crate::params::spec::ParamError),
    /// The run stopped (its initial steady state or the integrator failed).
    #[error("{run}: {source}")]
    Stopped {
        /// The run's scenario name.
        run: String,
        /// Why it stopped.
        source: TransientError,
    },
}

impl std::fmt::Display for TransientFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TransientFailure::Limit { run, limit } => write!(f, "{run}: {limit}"),
            TransientFailure::Stopped(reason) => write!(f, "{reason}"),
        }
    }
}

impl Serialize for TransientFailure {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Transient checks of one design (MODEL.md §4.5) at its most demanding ALS-on bin (for the
/// hybrid, at each source's: [`check_bins`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientChecks {
    /// Condition of the (first) bin checked.
    pub condition: String,
    /// Speed of the (first) bin checked \[kn\].
    pub speed_kn: f64,
    /// Key figures: switch-on and switch-off, modes N and V.
    pub runs: Vec<KeyFigures>,
    /// The bin (condition, speed \[kn\]) each run of `runs` sailed.
    pub run_bins: Vec<(String, f64)>,
    /// Every limit held in every run.
    pub passed: bool,
    /// Every limit broken, per run (or the reason a run could not be made).
    pub violated: Vec<TransientFailure>,
}

impl TransientChecks {
    /// The bin of the run named `run` (a failure's run: the scenario, maybe with a window suffix
    /// `/switch-off`), the first bin if no run has that name.
    pub fn bin_of(&self, run: &str) -> (&str, f64) {
        self.runs
            .iter()
            .zip(&self.run_bins)
            .find(|(f, _)| run == f.scenario || run.starts_with(&format!("{}/", f.scenario)))
            .map_or((self.condition.as_str(), self.speed_kn), |(_, b)| {
                (b.0.as_str(), b.1)
            })
    }

    /// The bins checked, each once in order: "laden 14.0 kn" or, for a hybrid, "laden 14.0 kn
    /// and laden 12.5 kn".
    pub fn bins_text(&self) -> String {
        let mut seen: Vec<String> = Vec::new();
        for (c, v) in &self.run_bins {
            let t = format!("{c} {v:.1} kn");
            if !seen.contains(&t) {
                seen.push(t);
            }
        }
        if seen.is_empty() {
            seen.push(format!("{} {:.1} kn", self.condition, self.speed_kn));
        }
        seen.join(" and ")
    }

    /// The failures as text, `run: limit` joined by `sep`.
    pub fn violations(&self, sep: &str) -> String {
        let text: Vec<String> = self.violated.iter().map(ToString::to_string).collect();
        text.join(sep)
    }
}

/// What is known of a design's feasibility (the `status` column of the designs table).
#[derive(Debug, Clone, PartialEq)]
pub enum DesignStatus {
    /// Feasible at every profile bin; its transients were not checked, because it did not beat
    /// the incumbent.
    SteadyFeasible,
    /// Feasible, and every transient limit held.
    TransientsPassed,
    /// The transient checks failed.
    TransientsFailed(Vec<TransientFailure>),
}

impl DesignStatus {
    /// Whether the design may be reported (not rejected by its transient checks).
    pub fn is_feasible(&self) -> bool {
        !matches!(self, DesignStatus::TransientsFailed(_))
    }
}

impl std::fmt::Display for DesignStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DesignStatus::SteadyFeasible => {
                f.write_str("feasible (transients not checked: not above the incumbent)")
            }
            DesignStatus::TransientsPassed => f.write_str("feasible (transients passed)"),
            DesignStatus::TransientsFailed(v) => {
                let text: Vec<String> = v.iter().map(ToString::to_string).collect();
                write!(f, "infeasible: transient {}", text.join("; "))
            }
        }
    }
}

impl Serialize for DesignStatus {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Key performance indicators of one evaluated design (a row of the designs table).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignKpis {
    /// The design.
    pub design: Design,
    /// Annual fuel saved over the profile [t/yr].
    pub fuel_saved_t: f64,
    /// Profile net saving [-].
    pub net_saving: f64,
    /// Hours per year with the ALS on \[h\].
    pub als_on_hours: f64,
    /// Capital cost \[USD\].
    pub capital_usd: f64,
    /// Net present value \[USD\].
    pub npv_usd: f64,
    /// Simple payback \[yr\]; `None` if nothing is saved.
    pub payback_yr: Option<f64>,
    /// Transient checks, if the design was a candidate incumbent.
    pub transient: Option<TransientChecks>,
    /// Feasible with or without transient checks, or why not.
    pub status: DesignStatus,
    /// Its distribution over the uncertain samples, when the search is robust (MODEL.md §7.4).
    #[serde(skip)]
    pub robust: Option<super::robust::Distribution>,
}

impl DesignKpis {
    /// The value the search maximises: the robust objective's quantile for
    /// [`Goal::Robust`] (−∞ for a design not evaluated on the samples).
    pub fn objective(&self, goal: Goal) -> f64 {
        match goal {
            Goal::FuelSaving => self.fuel_saved_t,
            Goal::NetPresentValue => self.npv_usd,
            Goal::Robust => self.robust.as_ref().map_or(f64::NEG_INFINITY, |r| r.value),
        }
    }
}

/// `kpis` with its transient checks and the status they give.
pub fn with_checks(kpis: DesignKpis, checks: TransientChecks) -> DesignKpis {
    DesignKpis {
        status: if checks.passed {
            DesignStatus::TransientsPassed
        } else {
            DesignStatus::TransientsFailed(checks.violated.clone())
        },
        transient: Some(checks),
        ..kpis
    }
}

/// The plant objective of one assist law's search.
pub struct PlantObjective<'a> {
    /// The study.
    pub study: &'a Study,
    /// The operating profile.
    pub profile: &'a Profile,
    /// Variables and law.
    pub map: DesignMap,
    /// The profile's β = 0 baselines on the study plant (they do not depend on the design),
    /// solved once in [`PlantObjective::new`], before any parallel evaluation: a lazily filled
    /// lock would be waited on inside rayon jobs while its filler runs a parallel loop whose
    /// stolen jobs wait on the same lock (a deadlock at 8+ threads).
    baselines: Baselines,
    /// The uncertain samples of a robust search (their baselines solved before any parallel
    /// evaluation too), `None` otherwise.
    samples: Option<&'a super::robust::SampleSet>,
}

/// The most demanding ALS-on bin: deepest draft first, then highest load of the ALS point.
pub fn demanding_bin<'e>(eval: &'e Evaluation, profile: &Profile) -> Option<&'e BinResult> {
    demanding_bin_where(eval, profile, |_| true)
}

/// The most demanding bin where `source` runs the ALS (as [`demanding_bin`]; MODEL.md §7.3: the
/// hybrid is checked at the most demanding bin of each source).
pub fn demanding_bin_of<'e>(
    eval: &'e Evaluation,
    profile: &Profile,
    source: AirSupply,
) -> Option<&'e BinResult> {
    demanding_bin_where(eval, profile, |b| b.source == source)
}

/// The bins a design's transients are checked at: the most demanding ALS-on bin, and for the
/// hybrid the most demanding of each source that runs (MODEL.md §7.3), bleed first.
pub fn check_bins<'e>(eval: &'e Evaluation, profile: &Profile) -> Vec<&'e BinResult> {
    if eval.design.air_supply == AirSupply::Hybrid {
        [AirSupply::Bleed, AirSupply::Blower]
            .into_iter()
            .filter_map(|s| demanding_bin_of(eval, profile, s))
            .collect()
    } else {
        demanding_bin(eval, profile).into_iter().collect()
    }
}

/// [`demanding_bin`] among the bins `keep` selects.
fn demanding_bin_where<'e>(
    eval: &'e Evaluation,
    profile: &Profile,
    keep: impl Fn(&BinResult) -> bool,
) -> Option<&'e BinResult> {
    let draft = |b: &BinResult| {
        profile
            .conditions
            .iter()
            .find(|c| c.name == b.condition)
            .map_or(0.0, |c| c.condition.draft)
    };
    let load = |b: &BinResult| match &b.als {
        Some(Ok(p)) => p.load,
        _ => 0.0,
    };
    eval.bins
        .iter()
        .filter(|b| b.als_on && keep(b))
        .max_by(|a, b| {
            draft(a)
                .total_cmp(&draft(b))
                .then(load(a).total_cmp(&load(b)))
                .then(b.speed_kn.total_cmp(&a.speed_kn))
        })
}

/// The transient runs of `design` at `bin`: a switch-on/switch-off scenario (on at 20 s, off at
/// 320 s, end 600 s, MODEL.md §4.5) in modes N and V, run in parallel; with the source of the
/// bin's ALS point (the blower's runs are named `blower_onoff_…`, MODEL.md §7.2).
pub fn transient_runs(
    study: &Study,
    profile: &Profile,
    design: &Design,
    bin: &BinResult,
) -> Vec<Result<Run, RunError>> {
    let plant = match design.apply(&study.plant) {
        Ok(p) => p,
        Err(e) => return vec![Err(e.into())],
    };
    let Some(pc) = profile.conditions.iter().find(|c| c.name == bin.condition) else {
        return vec![Err(RunError::UnknownCondition(bin.condition.clone()))];
    };
    let cond = crate::evaluate::with_margin(&pc.condition, bin.resistance_margin);
    let ship = match Ship::with_condition(&plant, &cond) {
        Ok(s) => s,
        Err(e) => return vec![Err(e.into())],
    };
    [ControlMode::EngineSpeed, ControlMode::ShipSpeed]
        .par_iter()
        .map(|&mode| {
            let blower = bin.source == AirSupply::Blower;
            let prefix = if blower { "blower_" } else { "" };
            let spec = ScenarioSpec {
                name: format!("{prefix}onoff_{}", mode.name()),
                mode,
                law: design.assist_law,
                speed: crate::units::kn_to_mps(bin.speed_kn),
                beta: bin.beta,
                t_on: 20.0,
                t_off: Some(320.0),
                t_end: 600.0,
            };
            let result = if blower {
                run_blower(&ship, &spec)
            } else {
                run(&ship, &spec)
            };
            result.map_err(|source| RunError::Stopped {
                run: spec.name.clone(),
                source,
            })
        })
        .collect()
}

/// The transient checks of `design` at `bin` ([`transient_runs`]), judged on the switch-on window
/// and the switch-off window of each run.
pub fn transient_checks(
    study: &Study,
    profile: &Profile,
    design: &Design,
    bin: &BinResult,
) -> TransientChecks {
    let mut checks = TransientChecks {
        condition: bin.condition.clone(),
        speed_kn: bin.speed_kn,
        runs: Vec::new(),
        run_bins: Vec::new(),
        passed: true,
        violated: Vec::new(),
    };
    for r in transient_runs(study, profile, design, bin) {
        match r {
            Ok(run) => {
                let mut off = run.figures;
                off.scenario = format!("{}/switch-off", off.scenario);
                for f in run.switch_on.into_iter().chain([off]) {
                    for &limit in &f.violated {
                        checks.violated.push(TransientFailure::Limit {
                            run: f.scenario.clone(),
                            limit,
                        });
                    }
                    checks.runs.push(f);
                    checks.run_bins.push((bin.condition.clone(), bin.speed_kn));
                }
            }
            Err(e) => checks.violated.push(TransientFailure::Stopped(e)),
        }
    }
    checks.passed = checks.violated.is_empty();
    checks
}

/// The transient checks of `design` at `bins` ([`transient_checks`] at each, joined: the first
/// bin names the condition and speed); none to check passes.
pub fn checks_at(
    study: &Study,
    profile: &Profile,
    design: &Design,
    bins: &[&BinResult],
) -> TransientChecks {
    let mut all = TransientChecks {
        condition: String::new(),
        speed_kn: 0.0,
        runs: Vec::new(),
        run_bins: Vec::new(),
        passed: true,
        violated: Vec::new(),
    };
    for (i, bin) in bins.iter().enumerate() {
        let c = transient_checks(study, profile, design, bin);
        if i == 0 {
            all.condition = c.condition;
            all.speed_kn = c.speed_kn;
        }
        all.runs.extend(c.runs);
        all.run_bins.extend(c.run_bins);
        all.violated.extend(c.violated);
    }
    all.passed = all.violated.is_empty();
    all
}

impl<'a> PlantObjective<'a> {
    /// The objective of `study` over `profile` for the variables and law of `map`.
    pub fn new(study: &'a Study, profile: &'a Profile, map: DesignMap) -> Self {
        PlantObjective {
            study,
            profile,
            map,
            baselines: Baselines::solve(&study.plant, profile),
            samples: None,
        }
    }

    /// The same objective evaluating every design on `samples` too (the robust search).
    pub fn with_samples(self, samples: Option<&'a super::robust::SampleSet>) -> Self {
        PlantObjective { samples, ..self }
    }

    /// The uncertain samples of a robust search, if it is one.
    pub fn samples(&self) -> Option<&'a super::robust::SampleSet> {
        self.samples
    }

    /// The design's evaluation over the profile at the nominal inputs alone (what a transient
    /// check needs; [`PlantObjective::steady_kpis`] adds the figures and, in a robust search,
    /// the distribution over the samples, which costs a profile evaluation per sample).
    pub fn evaluation(&self, design: &Design) -> Evaluation {
        let s = self.study;
        evaluate_with_baselines(
            &s.plant,
            self.profile,
            design,
            s.optimiser.policy,
            &self.baselines,
        )
    }

    /// Steady evaluation of a design over the profile (no transients).
    pub fn steady_kpis(&self, design: &Design) -> (DesignKpis, Evaluation) {
        let (kpis, eval, _) = self.steady_kpis_above(design, None, &[]);
        (kpis, eval)
    }

    /// [`PlantObjective::steady_kpis`], where in a robust search the distribution over the
    /// samples may stop at a proof that the design's quantile does not exceed `floor`
    /// ([`super::robust::SampleSet::distribution_above`], samples in `order`): then the KPIs
    /// carry no distribution and the third value is `true`.
    pub fn steady_kpis_above(
        &self,
        design: &Design,
        floor: Option<f64>,
        order: &[usize],
    ) -> (DesignKpis, Evaluation, bool) {
        let s = self.study;
        let eval = self.evaluation(design);
        let t = totals(&eval, s.fuel.carbon_factor);
        let econ = &s.economics;
        let capital = design.capital_usd(s);
        let (robust, pruned) = self.distribution_above(design, floor, order);
        let kpis = DesignKpis {
            design: *design,
            fuel_saved_t: t.fuel_saved_t,
            net_saving: t.net_saving,
            als_on_hours: t.als_on_hours,
            capital_usd: capital,
            npv_usd: econ.npv(capital, t.fuel_saved_t),
            payback_yr: econ.payback_yr(capital, t.fuel_saved_t),
            transient: None,
            status: DesignStatus::SteadyFeasible,
            robust,
        };
        (kpis, eval, pruned)
    }

    /// The design's distribution over the samples of a robust search (`None` without samples),
    /// and whether it was pruned at `floor` instead
    /// ([`super::robust::SampleSet::distribution_above`]).
    pub fn distribution_above(
        &self,
        design: &Design,
        floor: Option<f64>,
        order: &[usize],
    ) -> (Option<super::robust::Distribution>, bool) {
        match self.samples {
            None => (None, false),
            Some(r) => match r.distribution_above(design, floor, order) {
                Some(d) => (Some(d), false),
                None => (None, true),
            },
        }
    }

    /// The transient checks of `design` at the most demanding ALS-on bin of its evaluation (for
    /// the hybrid, at each source's, [`check_bins`]); a design that never runs the ALS has
    /// nothing to check and passes.
    /// In a robust search, also at the sample that defines the design's quantile
    /// ([`super::robust::SampleSet::sample_checks`]; `known`: the design's distribution, if the
    /// caller has it).
    pub(crate) fn check(
        &self,
        design: &Design,
        eval: &Evaluation,
        known: Option<&super::robust::Distribution>,
    ) -> TransientChecks {
        let nominal = checks_at(
            self.study,
            self.profile,
            design,
            &check_bins(eval, self.profile),
        );
        match self.samples {
            Some(s) => s.sample_checks(design, nominal, known),
            None => nominal,
        }
    }
}
