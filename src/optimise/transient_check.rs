//! The transient checks of MODEL.md §4.5 on a design: which bins they run at (the most
//! demanding ALS-on bin of each air supply and mode), the runs, and their verdict — the
//! constraint the design problem ([`super::problem`]) and the robust search
//! ([`super::robust`]) put on a design that could become the incumbent.

use rayon::prelude::*;
use serde::Serialize;

use crate::design::Design;
use crate::evaluate::{BinResult, Evaluation};
use crate::model::blower::AirSupply;
use crate::model::control::ControlMode;
use crate::plant::{Ship, ShipError};
use crate::profile::Profile;
use crate::study::Study;
use crate::transient::{
    run, run_blower, KeyFigures, Run, ScenarioSpec, TransientError, TransientLimit,
};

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
