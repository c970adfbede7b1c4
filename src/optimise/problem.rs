//! The design problem: the study's `[design]` variables mapped to the unit box, the profile
//! evaluation as objective, and the transient checks of MODEL.md §4.5 as constraints on every
//! design that could become the incumbent.
//!
//! Steady points are cheap and transients are not, so a batch is handled in two steps: all its
//! designs are evaluated over the profile in parallel; then, in descending order of objective
//! (ties by batch position — deterministic), the designs that would beat the incumbent are
//! checked in transients until one passes. A design below the incumbent cannot become the optimum
//! and is returned unchecked; a design that breaks a transient limit is returned infeasible with
//! the limit named. Every design is evaluated once (a cache keyed by the exact bits of its values).

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

use rayon::prelude::*;
use serde::Serialize;

use super::search::{Eval, Objective};
use crate::design::{Design, Gains};
use crate::evaluate::aggregate::totals;
use crate::evaluate::{evaluate_with_baselines, Baselines, BinResult, Evaluation};
use crate::model::assist::AssistLaw;
use crate::model::control::ControlMode;
use crate::plant::Ship;
use crate::profile::Profile;
use crate::solve::steady::Validity;
use crate::study::{DesignVar, Objective as Goal, Study};
use crate::transient::{run, KeyFigures, Run, ScenarioSpec};

/// A candidate is checked in transients when it beats the incumbent by more than this fraction;
/// closer ones stay "pending" and the search's final best is checked at the end
/// ([`PlantObjective::confirm`]), so that polishing steps of a local search do not each cost a
/// transient run.
pub const CHECK_MARGIN: f64 = 1e-3;

/// A variable within this fraction (1 %) of its range from a bound is reported as on the bound (the
/// local searches approach a bound asymptotically through their box transform).
pub const BOUND_TOL: f64 = 1e-2;

/// Names of the continuous design variables, in [`Design`] order.
pub const VARIABLES: [&str; 4] = [
    "d_pipe_m",
    "bleed_limit",
    "assist_rating_kw",
    "droop_gain_w_per_pa",
];

/// The continuous design variables of a study and the assist law of one search.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignMap {
    /// Bounds and start of each variable (SI: the rating in W), in [`VARIABLES`] order.
    pub vars: [DesignVar; 4],
    /// The assist law held by this search.
    pub law: AssistLaw,
    /// Indices of the free (not fixed) variables; the droop gain is fixed for the astatic law,
    /// which does not use it.
    pub free: Vec<usize>,
    /// The study's controller gains: every design of the map starts from them (the transient
    /// gate may retune the free ones, [`super::gains`]).
    pub gains: Gains,
}

impl DesignMap {
    /// The map of `study` for assist law `law`.
    pub fn new(study: &Study, law: AssistLaw) -> Self {
        let d = &study.design;
        let vars = [d.d_pipe, d.bleed_limit, d.assist_rating, d.droop_gain];
        let free = (0..4)
            .filter(|&i| !vars[i].fixed && vars[i].max > vars[i].min)
            .filter(|&i| !(i == 3 && law != AssistLaw::Droop))
            .collect();
        DesignMap {
            vars,
            law,
            free,
            gains: Gains::of(&study.plant.controllers),
        }
    }

    /// Physical values of all four variables at unit-box point `x` (fixed ones at their start).
    pub fn values(&self, x: &[f64]) -> [f64; 4] {
        let mut v = self.vars.map(|d| d.start);
        for (k, &i) in self.free.iter().enumerate() {
            let d = &self.vars[i];
            v[i] = d.min + x[k].clamp(0.0, 1.0) * (d.max - d.min);
        }
        v
    }

    /// The design at unit-box point `x`.
    pub fn design(&self, x: &[f64]) -> Design {
        let v = self.values(x);
        Design {
            d_pipe_m: v[0],
            bleed_limit: v[1],
            assist_rating_w: v[2],
            droop_gain_w_per_pa: v[3],
            assist_law: self.law,
            gains: self.gains,
        }
    }

    /// The unit-box point of a design's free variables.
    pub fn unit(&self, d: &Design) -> Vec<f64> {
        let v = [
            d.d_pipe_m,
            d.bleed_limit,
            d.assist_rating_w,
            d.droop_gain_w_per_pa,
        ];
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
                    Some(format!("{} (lower)", VARIABLES[i]))
                } else if u >= 1.0 - BOUND_TOL {
                    Some(format!("{} (upper)", VARIABLES[i]))
                } else {
                    None
                }
            })
            .collect()
    }
}

/// Transient checks of one design (MODEL.md §4.5) at its most demanding ALS-on bin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientChecks {
    /// Condition of the bin checked.
    pub condition: String,
    /// Speed of the bin checked [kn].
    pub speed_kn: f64,
    /// Key figures: switch-on and switch-off, modes N and V.
    pub runs: Vec<KeyFigures>,
    /// Every limit held in every run.
    pub passed: bool,
    /// `run: limit` for every limit broken (or the integrator's stop reason).
    pub violated: Vec<String>,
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
    /// Hours per year with the ALS on [h].
    pub als_on_hours: f64,
    /// Capital cost [USD].
    pub capital_usd: f64,
    /// Net present value [USD].
    pub npv_usd: f64,
    /// Simple payback [yr]; `None` if nothing is saved.
    pub payback_yr: Option<f64>,
    /// Transient checks, if the design was a candidate incumbent.
    pub transient: Option<TransientChecks>,
    /// "feasible", "feasible (transients not checked: below the incumbent)", or why not.
    pub status: String,
}

impl DesignKpis {
    /// The value the search maximises.
    pub fn objective(&self, goal: Goal) -> f64 {
        match goal {
            Goal::FuelSaving => self.fuel_saved_t,
            Goal::NetPresentValue => self.npv_usd,
        }
    }
}

/// `kpis` with its transient checks and the status they give.
pub fn with_checks(kpis: DesignKpis, checks: TransientChecks) -> DesignKpis {
    DesignKpis {
        status: if checks.passed {
            "feasible (transients passed)".into()
        } else {
            format!("infeasible: transient {}", checks.violated.join("; "))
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
    /// Model validity.
    pub validity: Validity,
    /// Variables and law.
    pub map: DesignMap,
    cache: Mutex<HashMap<[u64; 4], DesignKpis>>,
    incumbent: Mutex<Option<f64>>,
    order: Mutex<Vec<[u64; 4]>>,
    progress: Option<&'a (dyn Fn(&str) + Sync)>,
    /// The profile's β = 0 baselines on the study plant, solved at the first evaluation (they do
    /// not depend on the design).
    baselines: OnceLock<Baselines>,
}

fn key(v: &[f64; 4]) -> [u64; 4] {
    v.map(f64::to_bits)
}

/// The most demanding ALS-on bin: deepest draft first, then highest load of the ALS point.
pub fn demanding_bin<'e>(eval: &'e Evaluation, profile: &Profile) -> Option<&'e BinResult> {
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
    eval.bins.iter().filter(|b| b.als_on).max_by(|a, b| {
        draft(a)
            .total_cmp(&draft(b))
            .then(load(a).total_cmp(&load(b)))
            .then(b.speed_kn.total_cmp(&a.speed_kn))
    })
}

/// The transient runs of `design` at `bin`: a switch-on/switch-off scenario (on at 20 s, off at
/// 320 s, end 600 s, MODEL.md §4.5) in modes N and V, run in parallel.
pub fn transient_runs(
    study: &Study,
    profile: &Profile,
    design: &Design,
    bin: &BinResult,
    validity: &Validity,
) -> Vec<Result<Run, String>> {
    let plant = design.apply(&study.plant);
    let Some(pc) = profile.conditions.iter().find(|c| c.name == bin.condition) else {
        return vec![Err(format!("unknown condition {}", bin.condition))];
    };
    let mut cond = pc.condition.clone();
    cond.k = cond.k.map(|k| k * (1.0 + bin.resistance_margin));
    let ship = match Ship::with_condition(&plant, &cond) {
        Ok(s) => s,
        Err(e) => return vec![Err(e.to_string())],
    };
    [ControlMode::EngineSpeed, ControlMode::ShipSpeed]
        .par_iter()
        .map(|&mode| {
            let spec = ScenarioSpec {
                name: format!("onoff_{}", mode.name()),
                mode,
                law: design.assist_law,
                speed: crate::units::kn_to_mps(bin.speed_kn),
                beta: bin.beta,
                t_on: 20.0,
                t_off: Some(320.0),
                t_end: 600.0,
            };
            run(&ship, &spec, validity).map_err(|e| format!("{}: {e}", spec.name))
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
    validity: &Validity,
) -> TransientChecks {
    let mut checks = TransientChecks {
        condition: bin.condition.clone(),
        speed_kn: bin.speed_kn,
        runs: Vec::new(),
        passed: true,
        violated: Vec::new(),
    };
    for r in transient_runs(study, profile, design, bin, validity) {
        match r {
            Ok(run) => {
                let mut off = run.figures;
                off.scenario = format!("{}/switch-off", off.scenario);
                for f in run.switch_on.into_iter().chain([off]) {
                    for v in &f.violated {
                        checks.violated.push(format!("{}: {v}", f.scenario));
                    }
                    checks.runs.push(f);
                }
            }
            Err(e) => checks.violated.push(e),
        }
    }
    checks.passed = checks.violated.is_empty();
    checks
}

impl<'a> PlantObjective<'a> {
    /// The objective of `study` over `profile` for the variables and law of `map`.
    pub fn new(study: &'a Study, profile: &'a Profile, map: DesignMap) -> Self {
        PlantObjective {
            study,
            profile,
            validity: Validity { j_max: study.j_max },
            map,
            cache: Mutex::new(HashMap::new()),
            incumbent: Mutex::new(None),
            order: Mutex::new(Vec::new()),
            progress: None,
            baselines: OnceLock::new(),
        }
    }

    /// The same objective, telling `progress` the evaluation count and the incumbent after every
    /// batch.
    pub fn with_progress(self, progress: &'a (dyn Fn(&str) + Sync)) -> Self {
        PlantObjective {
            progress: Some(progress),
            ..self
        }
    }

    /// Steady evaluation of a design over the profile (no transients).
    pub fn steady_kpis(&self, design: &Design) -> (DesignKpis, Evaluation) {
        let s = self.study;
        let baselines = self
            .baselines
            .get_or_init(|| Baselines::solve(&s.plant, self.profile, &self.validity));
        let eval = evaluate_with_baselines(
            &s.plant,
            self.profile,
            design,
            s.optimiser.policy,
            &self.validity,
            baselines,
        );
        let t = totals(&eval, s.fuel.carbon_factor);
        let econ = &s.economics;
        let capital =
            econ.capital_cost(s.plant.air.length, design.d_pipe_m, design.assist_rating_w);
        let kpis = DesignKpis {
            design: *design,
            fuel_saved_t: t.fuel_saved_t,
            net_saving: t.net_saving,
            als_on_hours: t.als_on_hours,
            capital_usd: capital,
            npv_usd: econ.npv(capital, t.fuel_saved_t),
            payback_yr: econ.payback_yr(capital, t.fuel_saved_t),
            transient: None,
            status: "feasible (transients not checked: not above the incumbent)".into(),
        };
        (kpis, eval)
    }

    /// Every design evaluated so far, in evaluation order.
    pub fn evaluated(&self) -> Vec<DesignKpis> {
        let cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        let order = self.order.lock().unwrap_or_else(|e| e.into_inner());
        order.iter().filter_map(|k| cache.get(k).cloned()).collect()
    }

    /// The transient checks of `design` at the most demanding ALS-on bin of its evaluation; a
    /// design that never runs the ALS has nothing to check and passes.
    pub(crate) fn check(&self, design: &Design, eval: &Evaluation) -> TransientChecks {
        match demanding_bin(eval, self.profile) {
            Some(bin) => transient_checks(self.study, self.profile, design, bin, &self.validity),
            None => TransientChecks {
                condition: String::new(),
                speed_kn: 0.0,
                runs: Vec::new(),
                passed: true,
                violated: Vec::new(),
            },
        }
    }

    /// The best design of the search that passes its transient checks: the search's best if it
    /// was checked (or is checked now and passes), else the best checked-and-passed design.
    /// `None` if no design passes.
    pub fn confirm(&self, best: &Design) -> Option<DesignKpis> {
        let goal = self.study.optimiser.objective;
        let v = [
            best.d_pipe_m,
            best.bleed_limit,
            best.assist_rating_w,
            best.droop_gain_w_per_pa,
        ];
        let k = key(&v);
        let mut cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        let entry = cache.get(&k).cloned()?;
        if entry.transient.is_none() {
            let (_, eval) = self.steady_kpis(best);
            let checks = self.check(best, &eval);
            cache.insert(k, with_checks(entry, checks));
        }
        let order = self.order.lock().unwrap_or_else(|e| e.into_inner());
        order
            .iter()
            .filter_map(|k| cache.get(k))
            .filter(|d| d.transient.as_ref().is_some_and(|t| t.passed))
            .max_by(|a, b| a.objective(goal).total_cmp(&b.objective(goal)))
            .cloned()
    }

    fn eval_of(&self, k: &DesignKpis) -> Eval {
        let goal = self.study.optimiser.objective;
        match &k.transient {
            Some(t) if !t.passed => Eval::Infeasible {
                reason: t.violated.join("; "),
            },
            _ => Eval::Feasible(k.objective(goal)),
        }
    }
}

impl Objective for PlantObjective<'_> {
    fn dim(&self) -> usize {
        self.map.free.len()
    }

    fn evaluate_batch(&self, xs: &[Vec<f64>]) -> Vec<Eval> {
        let goal = self.study.optimiser.objective;
        let designs: Vec<Design> = xs.iter().map(|x| self.map.design(x)).collect();
        let keys: Vec<[u64; 4]> = xs.iter().map(|x| key(&self.map.values(x))).collect();
        // 1. Steady evaluation of the designs not yet cached (parallel).
        let fresh: Vec<(usize, DesignKpis, Evaluation)> = {
            let cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
            let mut seen = Vec::new();
            let todo: Vec<usize> = (0..xs.len())
                .filter(|&i| {
                    let new = !cache.contains_key(&keys[i]) && !seen.contains(&keys[i]);
                    if new {
                        seen.push(keys[i]);
                    }
                    new
                })
                .collect();
            drop(cache);
            todo.par_iter()
                .map(|&i| {
                    let (k, e) = self.steady_kpis(&designs[i]);
                    (i, k, e)
                })
                .collect()
        };
        // 2. Transient checks of the candidates that would beat the incumbent, best first.
        let mut incumbent = self.incumbent.lock().unwrap_or_else(|e| e.into_inner());
        let mut ranked: Vec<&(usize, DesignKpis, Evaluation)> = fresh.iter().collect();
        ranked.sort_by(|a, b| {
            b.1.objective(goal)
                .total_cmp(&a.1.objective(goal))
                .then(a.0.cmp(&b.0))
        });
        let mut checked: HashMap<usize, TransientChecks> = HashMap::new();
        for (i, k, eval) in ranked {
            let value = k.objective(goal);
            if incumbent.is_some_and(|inc| value <= inc + CHECK_MARGIN * inc.abs()) {
                break;
            }
            let checks = self.check(&k.design, eval);
            let passed = checks.passed;
            checked.insert(*i, checks);
            if passed {
                *incumbent = Some(value);
                break;
            }
        }
        drop(incumbent);
        // 3. Cache and answer in batch order.
        let mut cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        let mut order = self.order.lock().unwrap_or_else(|e| e.into_inner());
        for (i, k, _) in fresh {
            let k = match checked.remove(&i) {
                Some(t) => with_checks(k, t),
                None => k,
            };
            order.push(keys[i]);
            cache.insert(keys[i], k);
        }
        if let Some(report) = self.progress {
            let inc = *self.incumbent.lock().unwrap_or_else(|e| e.into_inner());
            report(&format!(
                "{} law: {} designs evaluated, incumbent {}",
                self.map.law.name(),
                order.len(),
                inc.map_or("none yet".to_string(), |v| format!("{v:.2}"))
            ));
        }
        keys.iter()
            .map(|k| match cache.get(k) {
                Some(kpis) => self.eval_of(kpis),
                None => Eval::Infeasible {
                    reason: "not evaluated".into(),
                },
            })
            .collect()
    }
}
