//! The search objective of one assist law: steady profile evaluations (cached), gated by transient
//! checks that are run only for designs that would become the incumbent and that an earlier
//! check does not already decide by dominance.
//!
//! # Dominance screen
//! The transient checks of MODEL.md §4.5 run at a design's most demanding ALS-on bin. At that
//! bin, a design is taken to be no easier to pass than another with the same bin (and a pipe
//! diameter within [`PIPE_TOL`] of its range) if it bleeds at least as much (β_lim no lower),
//! with a droop gain no higher and an assist rating no higher: more bleed is a larger step of air
//! flow and drag at switch-on and switch-off, and less droop gain or rating less assist to
//! hold the scavenge pressure; a blower (MODEL.md §7.2) with at least as much flow and rating
//! is a step at least as large (a bleed-only design's blower values are fixed, and so equal). So a
//! design at least as hard as one that failed is skipped as
//! infeasible without a run (a pass is never inferred). Inferred failures steer the search
//! only: the design reported ([`GatedObjective::confirm_best`]) is always checked for real.
//!
//! # Control co-design
//! When the study frees controller gains, a check asks whether any of the [`GainTuner`]'s
//! candidate gain sets passes (see [`super::gains`]); a failure means that none does.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;

use super::gains::GainTuner;
use super::problem::{with_checks, DesignKpis, DesignMap, PlantObjective, CHECK_MARGIN};
use super::search::{Eval, Objective};
use super::transient_check::demanding_bin;
use crate::design::{Design, N_VARIABLES};
use crate::profile::Profile;
use crate::study::Study;

/// Two pipe diameters within this fraction of their range count as the same for the dominance
/// screen. The whole range: on the shipped study the binding transient limit (switch-off
/// settling time in mode V) is set by the bleed limit and the droop gain whatever the pipe.
pub const PIPE_TOL: f64 = 1.0;

/// What is known of a design's transients.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Gate {
    /// Not checked, nothing inferred.
    Unknown,
    /// Checked (the result is in the design's [`DesignKpis::transient`]).
    Checked(bool),
    /// Decided by dominance without a run.
    Inferred(bool),
}

struct Entry {
    kpis: DesignKpis,
    /// Most demanding ALS-on bin (condition, speed bits), `None` if the ALS never runs.
    bin: Option<(String, u64)>,
    /// Physical values of the variables ([`crate::design::VARIABLES`] order).
    values: [f64; N_VARIABLES],
    gate: Gate,
    /// Checked with retunable gains ([`GatedObjective::enable_tuning`]).
    tuned: bool,
    /// In a robust search, a floor its quantile is proven not to exceed, its distribution not
    /// evaluated on every sample (see [`GatedObjective::evaluate_batch_above`]); `None` once it
    /// is known exactly.
    below: Option<f64>,
}

/// What [`GatedObjective::ensure_above`] has to do for one design.
enum Todo {
    /// Evaluate the design (steady KPIs, and the distribution down to its floor).
    New(usize),
    /// Evaluate the distribution of a design known only to lie below a higher floor.
    Tighten(usize),
}

/// The gated objective of one law (see the module documentation).
pub struct GatedObjective<'a> {
    /// Steady evaluations and transient checks.
    pub plant: PlantObjective<'a>,
    entries: Mutex<HashMap<[u64; N_VARIABLES], Entry>>,
    order: Mutex<Vec<[u64; N_VARIABLES]>>,
    incumbent: Mutex<Option<f64>>,
    /// Transient runs made (checks).
    runs: Mutex<usize>,
    progress: Option<&'a (dyn Fn(&str) + Sync)>,
    /// The controller-gain candidates of the control co-design.
    pub tuner: GainTuner,
    /// Whether a check may retune the gains ([`GatedObjective::enable_tuning`]); until then
    /// every design is checked with the study's gains.
    tuning: AtomicBool,
    /// In a robust search, the best exactly known objective value and the sample order of its
    /// design ([`super::robust::SampleSet::ascending`]): the order a floor is tested in.
    leader: Mutex<Option<(f64, Vec<usize>)>>,
}

fn key(v: &[f64; N_VARIABLES]) -> [u64; N_VARIABLES] {
    v.map(|x| (x + 0.0).to_bits())
}

/// `a` is at least as hard to pass as `b` (same bin, same pipe within tolerance).
fn harder(map: &DesignMap, a: &Entry, b: &Entry) -> bool {
    let pipe_range = map.vars[0].max - map.vars[0].min;
    a.bin.is_some()
        && a.bin == b.bin
        && (a.values[0] - b.values[0]).abs() <= PIPE_TOL * pipe_range
        && a.values[1] >= b.values[1]
        && a.values[2] <= b.values[2]
        && a.values[3] <= b.values[3]
        && a.values[4] >= b.values[4]
        && a.values[5] >= b.values[5]
}

impl<'a> GatedObjective<'a> {
    /// The gated objective of `study` over `profile` for the variables and law of `map`.
    pub fn new(study: &'a Study, profile: &'a Profile, map: DesignMap) -> Self {
        GatedObjective {
            plant: PlantObjective::new(study, profile, map),
            entries: Mutex::new(HashMap::new()),
            order: Mutex::new(Vec::new()),
            incumbent: Mutex::new(None),
            runs: Mutex::new(0),
            progress: None,
            tuner: GainTuner::new(study),
            tuning: AtomicBool::new(false),
            leader: Mutex::new(None),
        }
    }

    /// The same objective, telling `progress` the evaluation count and incumbent per batch.
    pub fn with_progress(self, progress: &'a (dyn Fn(&str) + Sync)) -> Self {
        GatedObjective {
            progress: Some(progress),
            ..self
        }
    }

    /// The same objective evaluating every design on `samples` too (the robust search).
    pub fn with_samples(self, samples: Option<&'a super::robust::SampleSet>) -> Self {
        GatedObjective {
            plant: self.plant.with_samples(samples),
            ..self
        }
    }

    /// The variables and law.
    pub fn map(&self) -> &DesignMap {
        &self.plant.map
    }

    /// Transient checks run so far.
    pub fn runs(&self) -> usize {
        *self.runs.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Every design evaluated so far, in evaluation order.
    pub fn evaluated(&self) -> Vec<DesignKpis> {
        let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        let order = self.order.lock().unwrap_or_else(|e| e.into_inner());
        order
            .iter()
            .filter_map(|k| entries.get(k).map(|e| e.kpis.clone()))
            .collect()
    }

    /// Steady evaluation of the designs of `xs` not yet known (in parallel), stored in order.
    fn ensure(&self, xs: &[Vec<f64>]) -> Vec<[u64; N_VARIABLES]> {
        self.ensure_above(xs, &vec![None; xs.len()])
    }

    /// [`GatedObjective::ensure`] with a floor per design: in a robust search a new design's
    /// distribution stops at a proof that its quantile does not exceed its floor, and a design
    /// known only not to exceed a higher floor than asked (or with no floor asked) is evaluated
    /// again down to the new one. A design asked twice in `xs` is evaluated down to the lower of its
    /// floors (no floor if either has none).
    fn ensure_above(&self, xs: &[Vec<f64>], floors: &[Option<f64>]) -> Vec<[u64; N_VARIABLES]> {
        let map = self.map();
        let keys: Vec<[u64; N_VARIABLES]> = xs.iter().map(|x| key(&map.values(x))).collect();
        let lowest = |i: usize| {
            (0..xs.len())
                .filter(|&j| keys[j] == keys[i])
                .map(|j| floors.get(j).copied().flatten())
                .try_fold(f64::INFINITY, |m, f| f.map(|f| m.min(f)))
        };
        let todo: Vec<(Todo, Option<f64>)> = {
            let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
            let mut seen = Vec::new();
            (0..xs.len())
                .filter_map(|i| {
                    if seen.contains(&keys[i]) {
                        return None;
                    }
                    seen.push(keys[i]);
                    let floor = lowest(i);
                    match entries.get(&keys[i]) {
                        None => Some((Todo::New(i), floor)),
                        Some(e) => match e.below {
                            Some(b) if floor.is_none_or(|f| f < b) => {
                                Some((Todo::Tighten(i), floor))
                            }
                            _ => None,
                        },
                    }
                })
                .collect()
        };
        if todo.is_empty() {
            return keys;
        }
        let order: Vec<usize> = self
            .leader
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .as_ref()
            .map(|(_, o)| o.clone())
            .unwrap_or_default();
        let fresh: Vec<(
            usize,
            Option<Entry>,
            Option<super::robust::Distribution>,
            bool,
        )> = todo
            .par_iter()
            .map(|(t, floor)| match *t {
                Todo::New(i) => {
                    let design = map.design(&xs[i]);
                    let (kpis, eval, pruned) =
                        self.plant.steady_kpis_above(&design, *floor, &order);
                    let bin = demanding_bin(&eval, self.plant.profile)
                        .map(|b| (b.condition.clone(), b.speed_kn.to_bits()));
                    let entry = Entry {
                        kpis,
                        bin,
                        values: map.values(&xs[i]),
                        gate: Gate::Unknown,
                        tuned: false,
                        below: if pruned { *floor } else { None },
                    };
                    (i, Some(entry), None, pruned)
                }
                Todo::Tighten(i) => {
                    let design = map.design(&xs[i]);
                    let (d, pruned) = self.plant.distribution_above(&design, *floor, &order);
                    (i, None, d, pruned)
                }
            })
            .collect();
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        let mut order = self.order.lock().unwrap_or_else(|e| e.into_inner());
        for ((i, entry, dist, pruned), (_, floor)) in fresh.into_iter().zip(&todo) {
            match entry {
                Some(e) => {
                    order.push(keys[i]);
                    entries.insert(keys[i], e);
                }
                None => {
                    if let Some(e) = entries.get_mut(&keys[i]) {
                        e.kpis.robust = dist;
                        e.below = if pruned { *floor } else { None };
                    }
                }
            }
            if let Some(e) = entries.get(&keys[i]) {
                self.lead(e);
            }
        }
        keys
    }

    /// Makes `e` the leader (its sample order the one floors are tested in) if it is known
    /// exactly and better than the leader.
    fn lead(&self, e: &Entry) {
        let (Some(samples), Some(d)) = (self.plant.samples(), e.kpis.robust.as_ref()) else {
            return;
        };
        let mut leader = self.leader.lock().unwrap_or_else(|e| e.into_inner());
        if leader.as_ref().is_none_or(|(v, _)| d.value > *v) {
            *leader = Some((d.value, samples.ascending(d)));
        }
    }

    /// Evaluates exactly every design known only not to exceed a floor at or above `threshold`
    /// (a design not exceeding a floor below it lies below `threshold` too): after this, every
    /// design whose objective may reach `threshold` is known exactly.
    pub fn resolve_above(&self, threshold: f64) {
        let keys: Vec<[u64; N_VARIABLES]> = {
            let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
            let order = self.order.lock().unwrap_or_else(|e| e.into_inner());
            order
                .iter()
                .filter(|k| entries[*k].below.is_some_and(|b| b >= threshold))
                .copied()
                .collect()
        };
        self.resolve(&keys);
    }

    /// Evaluates the designs under `keys` exactly (their distributions on every sample).
    fn resolve(&self, keys: &[[u64; N_VARIABLES]]) {
        if keys.is_empty() {
            return;
        }
        let designs: Vec<Design> = {
            let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
            keys.iter().map(|k| entries[k].kpis.design).collect()
        };
        let dists: Vec<Option<super::robust::Distribution>> = designs
            .par_iter()
            .map(|d| self.plant.distribution_above(d, None, &[]).0)
            .collect();
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        for (k, d) in keys.iter().zip(dists) {
            if let Some(e) = entries.get_mut(k) {
                e.kpis.robust = d;
                e.below = None;
            }
            if let Some(e) = entries.get(k) {
                self.lead(e);
            }
        }
    }

    /// Runs the transient checks of the design under `k` (once).
    fn check(&self, k: &[u64; N_VARIABLES]) -> bool {
        let (design, known, robust) = {
            let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
            let e = &entries[k];
            (e.kpis.design, e.gate, e.kpis.robust.clone())
        };
        if let Gate::Checked(p) = known {
            return p;
        }
        let eval = self.plant.evaluation(&design);
        // The candidates differ from the design in their controller gains only, which the steady
        // evaluation does not read: the design's distribution is theirs.
        let check = |d: &Design| {
            *self.runs.lock().unwrap_or_else(|e| e.into_inner()) += 1;
            self.plant.check(d, &eval, robust.as_ref())
        };
        let tuned = self.tuning.load(Ordering::SeqCst);
        let (design, checks) = if tuned {
            self.tuner.first_passing(&design, check)
        } else {
            let c = check(&design);
            (design, c)
        };
        let passed = checks.passed;
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(e) = entries.get_mut(k) {
            let kpis = DesignKpis {
                design,
                ..e.kpis.clone()
            };
            e.kpis = with_checks(kpis, checks);
            e.gate = Gate::Checked(passed);
            e.tuned = tuned;
        }
        passed
    }

    /// From now on a check may retune the free controller gains (control co-design). Designs
    /// already checked keep their verdict with the study's gains (a failure there stays a
    /// failure: retrying every one with each candidate would cost more than the search), and
    /// the dominance screen infers failures from failures with retuning only. Nothing changes
    /// when no gain is free.
    pub fn enable_tuning(&self) {
        if self.tuner.is_active() {
            self.tuning.store(true, Ordering::SeqCst);
        }
    }

    /// The optimum's canonical controller gains ([`GainTuner::best`]) and its checks with them;
    /// `kpis` unchanged when no gain is free.
    pub fn canonical_gains(&self, kpis: DesignKpis) -> DesignKpis {
        if !self.tuner.is_active() {
            return kpis;
        }
        let eval = self.plant.evaluation(&kpis.design);
        let (design, checks) = self.tuner.best(&kpis.design, |d| {
            self.plant.check(d, &eval, kpis.robust.as_ref())
        });
        with_checks(DesignKpis { design, ..kpis }, checks)
    }

    /// The transient verdict of `k` inferred from the checked designs, if any.
    fn infer(&self, k: &[u64; N_VARIABLES]) -> Option<bool> {
        let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        let e = &entries[k];
        if e.bin.is_none() {
            return Some(true);
        }
        let map = self.map();
        let tuning = self.tuning.load(Ordering::SeqCst);
        for other in entries.values() {
            match other.gate {
                Gate::Checked(false) if other.tuned == tuning && harder(map, e, other) => {
                    return Some(false)
                }
                Gate::Unknown | Gate::Checked(_) | Gate::Inferred(_) => {}
            }
        }
        None
    }

    /// Whether the design at `x` passes its transient checks, running them if they were not run.
    pub fn passes(&self, x: &[f64]) -> bool {
        let k = self.ensure(&[x.to_vec()])[0];
        self.check(&k)
    }

    /// The KPIs of the design at `x` (evaluated if needed).
    pub fn kpis(&self, x: &[f64]) -> DesignKpis {
        let k = self.ensure(&[x.to_vec()])[0];
        let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        entries[&k].kpis.clone()
    }

    /// The best design that passes its transient checks for real: the designs not known
    /// (checked) or inferred to fail, best steady value first, checked until one passes; after
    /// `max_checks` failed checks, the best design that passed. `None` if none passed. A design
    /// known only not to exceed a floor ranks at its floor (an upper bound) and is evaluated
    /// exactly when its turn comes, then ranked again.
    pub fn confirm_best(&self, max_checks: usize) -> Option<DesignKpis> {
        let goal = self.plant.study.optimiser.objective;
        let mut failed = 0;
        'rank: loop {
            let ranked: Vec<([u64; N_VARIABLES], bool)> = {
                let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
                let order = self.order.lock().unwrap_or_else(|e| e.into_inner());
                let mut r: Vec<(usize, [u64; N_VARIABLES], f64, bool)> = order
                    .iter()
                    .enumerate()
                    .filter(|(_, k)| {
                        !matches!(
                            entries[*k].gate,
                            Gate::Checked(false) | Gate::Inferred(false)
                        )
                    })
                    .map(|(i, k)| {
                        let e = &entries[k];
                        let value = e.below.unwrap_or_else(|| e.kpis.objective(goal));
                        (i, *k, value, e.below.is_some())
                    })
                    .collect();
                r.sort_by(|a, b| b.2.total_cmp(&a.2).then(a.0.cmp(&b.0)));
                r.into_iter().map(|(_, k, _, p)| (k, p)).collect()
            };
            for (k, pruned) in ranked {
                if failed >= max_checks {
                    break 'rank;
                }
                if pruned {
                    self.resolve(&[k]);
                    continue 'rank;
                }
                let known = self.entries.lock().unwrap_or_else(|e| e.into_inner())[&k].gate;
                if known != Gate::Checked(true) && !self.check(&k) {
                    failed += 1;
                    continue;
                }
                let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
                return Some(entries[&k].kpis.clone());
            }
            break;
        }
        self.evaluated()
            .into_iter()
            .filter(|k| k.transient.as_ref().is_some_and(|t| t.passed))
            .max_by(|a, b| {
                a.objective(goal)
                    .total_cmp(&b.objective(goal))
                    .then(std::cmp::Ordering::Greater)
            })
    }
}

impl Objective for GatedObjective<'_> {
    fn dim(&self) -> usize {
        self.map().free.len()
    }

    fn evaluate_batch(&self, xs: &[Vec<f64>]) -> Vec<Eval> {
        self.evaluate_batch_above(xs, &vec![None; xs.len()])
            .into_iter()
            .map(|e| {
                e.unwrap_or_else(|| Eval::Infeasible {
                    reason: "below a floor".into(),
                })
            })
            .collect()
    }

    /// The batch with a floor per design: in a robust search a design whose quantile is proven
    /// not to exceed its floor is answered `None` without being evaluated on every sample
    /// ([`super::robust::SampleSet::distribution_above`]). Such a design could not have become
    /// the incumbent, nor been checked in transients: before the checks, any of the batch whose
    /// floor lies above the value a candidate must beat (or every one, while there is no
    /// incumbent) is evaluated exactly, so that the checks run exactly as without floors.
    fn evaluate_batch_above(&self, xs: &[Vec<f64>], floors: &[Option<f64>]) -> Vec<Option<Eval>> {
        let goal = self.plant.study.optimiser.objective;
        let keys = self.ensure_above(xs, floors);
        let mut incumbent = *self.incumbent.lock().unwrap_or_else(|e| e.into_inner());
        let must_beat = |inc: Option<f64>| inc.map(|inc| inc + CHECK_MARGIN * inc.abs());
        let open: Vec<[u64; N_VARIABLES]> = {
            let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
            let beat = must_beat(incumbent);
            let mut open: Vec<[u64; N_VARIABLES]> = Vec::new();
            for k in &keys {
                let b = entries[k].below;
                if b.is_some_and(|b| beat.is_none_or(|t| b > t)) && !open.contains(k) {
                    open.push(*k);
                }
            }
            open
        };
        self.resolve(&open);
        // Candidates that would beat the incumbent, best first (ties by batch position).
        let mut ranked: Vec<(usize, f64)> = {
            let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
            keys.iter()
                .enumerate()
                .map(|(i, k)| (i, entries[k].kpis.objective(goal)))
                .collect()
        };
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        for (i, value) in ranked {
            if must_beat(incumbent).is_some_and(|t| value <= t) {
                break;
            }
            let k = keys[i];
            let gate = self.entries.lock().unwrap_or_else(|e| e.into_inner())[&k].gate;
            let passed = match gate {
                Gate::Checked(p) | Gate::Inferred(p) => p,
                Gate::Unknown => match self.infer(&k) {
                    Some(p) => {
                        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
                        if let Some(e) = entries.get_mut(&k) {
                            e.gate = Gate::Inferred(p);
                        }
                        p
                    }
                    None => self.check(&k),
                },
            };
            if passed {
                incumbent = Some(value);
                break;
            }
        }
        *self.incumbent.lock().unwrap_or_else(|e| e.into_inner()) = incumbent;
        let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(report) = self.progress {
            report(&format!(
                "{} law: {} designs evaluated, {} transient checks, incumbent {}",
                self.map().law.name(),
                entries.len(),
                self.runs(),
                incumbent.map_or("none yet".to_string(), |v| format!("{v:.2}"))
            ));
        }
        keys.iter()
            .map(|k| {
                let e = &entries[k];
                match (e.gate, e.below) {
                    (_, Some(_)) => None,
                    (Gate::Checked(false), _) => Some(Eval::Infeasible {
                        reason: e.kpis.status.to_string(),
                    }),
                    (Gate::Inferred(false), _) => Some(Eval::Infeasible {
                        reason: "transient limits (inferred from a checked design)".into(),
                    }),
                    _ => Some(Eval::Feasible(e.kpis.objective(goal))),
                }
            })
            .collect()
    }
}
