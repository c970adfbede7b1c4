//! The design problem: the study's `[design]` variables mapped to the unit box, the profile
//! evaluation as objective, and the transient checks of MODEL.md §4.5 as constraints on every
//! design that could become the incumbent.
//!
//! [`PlantObjective`] holds no lock and no lazily filled value: its β = 0 baselines are solved
//! when it is built, before any parallel region, so its evaluations may run in any rayon job at
//! any thread count. The search's cache, incumbent and transient gate are the
//! [`super::gate::GatedObjective`]'s, which never holds a lock while it waits on parallel work.

use serde::Serialize;

use super::transient_check::{check_bins, checks_at, TransientChecks, TransientFailure};
use crate::design::{Design, N_VARIABLES, VARIABLES};
use crate::evaluate::aggregate::totals;
use crate::evaluate::{evaluate_with_baselines, Baselines, Evaluation};
use crate::model::assist::AssistLaw;
use crate::model::blower::AirSupply;
use crate::params::gains::Gains;
use crate::profile::Profile;
use crate::study::{DesignVar, Objective as Goal, Study};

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
