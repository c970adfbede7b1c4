//! Control co-design: the controller gains of a candidate design, chosen by its transient checks.
//!
//! The ship-speed and bypass-valve PI gains (MODEL.md §1.9.2, §1.9.3) do not enter the steady
//! equations (§1.12: every controller at its set point), so a design's annual saving and capital
//! cost are the same whatever its gains; only the transient limits of §4.5 depend on them. The
//! optimiser therefore searches the steady design variables, and its transient gate asks of each
//! candidate: *is there a gain set, among a fixed candidate set, with which every transient limit
//! holds?*
//!
//! The candidate set is the study's own gains followed by `gain_candidates` points of a Halton
//! sequence on the logarithmic box of the free gains' `[design]` bounds (gains act by ratios, so
//! decades are searched evenly). The set does not depend on the seed or on the search path, so
//! whether a design passes does not either; the gains that passed most recently are tried first
//! only to save transient runs. The gains reported for the optimum are canonical
//! ([`GainTuner::best`]): of every candidate that passes, the one with the largest worst relative
//! margin (the smallest margin/limit over all limits and runs), ties broken by the candidate's
//! position in the set (the study's gains first).

use std::sync::Mutex;

use rayon::prelude::*;

use super::search::{halton, primes};
use super::transient_check::TransientChecks;
use crate::design::Design;
use crate::params::gains::GAINS;
use crate::study::{DesignVar, Study};

/// Candidates checked together (in parallel) by [`GainTuner::first_passing`]: a constant, so that
/// which candidate is found first — and so the gains stored with a design — does not depend on
/// the thread count.
pub const CHUNK: usize = 2;

/// How many recently passing candidates are tried first.
pub const RECENT: usize = 3;

/// The candidate gain sets of a study and the memory of which passed lately.
#[derive(Debug)]
pub struct GainTuner {
    /// Free gains: index into [`GAINS`] and bounds.
    free: Vec<(usize, DesignVar)>,
    /// Candidate gain values, in [`GAINS`] order; the study's gains first.
    candidates: Vec<[f64; 4]>,
    /// Indices of candidates that passed, most recent first (at most [`RECENT`]).
    recent: Mutex<Vec<usize>>,
}

/// The worst relative margin of a passing check: min over runs and limits of margin/|limit|.
pub fn worst_margin(checks: &TransientChecks) -> f64 {
    checks
        .runs
        .iter()
        .flat_map(|r| r.limits.iter())
        .map(|l| l.margin / l.limit.abs().max(f64::MIN_POSITIVE))
        .fold(f64::INFINITY, f64::min)
}

impl GainTuner {
    /// The tuner of `study`: its free gains and `[optimiser] gain_candidates` Halton points.
    pub fn new(study: &Study) -> GainTuner {
        let start: [f64; 4] =
            std::array::from_fn(|i| (GAINS[i].of_controllers)(&study.plant.controllers));
        let free: Vec<(usize, DesignVar)> = study
            .design
            .gains
            .iter()
            .enumerate()
            .filter_map(|(i, v)| v.filter(|v| !v.fixed && v.max > v.min).map(|v| (i, v)))
            .collect();
        let mut candidates = vec![start];
        if !free.is_empty() {
            let bases = primes(free.len());
            for k in 1..=study.optimiser.gain_candidates {
                let u = halton(k as u64, &bases);
                let mut g = start;
                for ((i, v), x) in free.iter().zip(&u) {
                    g[*i] = v.min * (v.max / v.min).powf(*x);
                }
                candidates.push(g);
            }
        }
        GainTuner {
            free,
            candidates,
            recent: Mutex::new(Vec::new()),
        }
    }

    /// Whether any gain is free (otherwise the study's gains are the only candidate).
    pub fn is_active(&self) -> bool {
        !self.free.is_empty()
    }

    /// Number of candidate gain sets (the study's included).
    pub fn len(&self) -> usize {
        self.candidates.len()
    }

    /// Whether there is no candidate (never: the study's gains are always one).
    pub fn is_empty(&self) -> bool {
        self.candidates.is_empty()
    }

    fn with(&self, design: &Design, k: usize) -> Design {
        let mut d = *design;
        for (v, &x) in GAINS.iter().zip(&self.candidates[k]) {
            (v.set)(&mut d.gains, x);
        }
        d
    }

    /// The first candidate with which `check` passes — the recently passing candidates first,
    /// then the set in order, [`CHUNK`] at a time — or, if none passes, the study's gains with
    /// their failed checks.
    pub fn first_passing<F>(&self, design: &Design, check: F) -> (Design, TransientChecks)
    where
        F: Fn(&Design) -> TransientChecks + Sync,
    {
        let recent = self
            .recent
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        let order: Vec<usize> = std::iter::once(0)
            .chain(recent.iter().copied().filter(|&k| k != 0))
            .chain((1..self.len()).filter(|k| !recent.contains(k)))
            .collect();
        let mut first_failure: Option<(Design, TransientChecks)> = None;
        for chunk in order.chunks(CHUNK) {
            let results: Vec<(usize, Design, TransientChecks)> = chunk
                .par_iter()
                .map(|&k| {
                    let d = self.with(design, k);
                    let c = check(&d);
                    (k, d, c)
                })
                .collect();
            for (k, d, c) in results {
                if c.passed {
                    self.remember(k);
                    return (d, c);
                }
                if k == 0 {
                    first_failure = Some((d, c));
                }
            }
        }
        first_failure.unwrap_or_else(|| {
            let d = self.with(design, 0);
            let c = check(&d);
            (d, c)
        })
    }

    fn remember(&self, k: usize) {
        let mut recent = self.recent.lock().unwrap_or_else(|e| e.into_inner());
        recent.retain(|&j| j != k);
        recent.insert(0, k);
        recent.truncate(RECENT);
    }

    /// The canonical gains of `design`: every candidate checked, the passing one with the largest
    /// [`worst_margin`] (ties: the earlier candidate); if none passes, the study's gains with
    /// their failed checks.
    pub fn best<F>(&self, design: &Design, check: F) -> (Design, TransientChecks)
    where
        F: Fn(&Design) -> TransientChecks + Sync,
    {
        let results: Vec<(Design, TransientChecks)> = (0..self.len())
            .into_par_iter()
            .map(|k| {
                let d = self.with(design, k);
                let c = check(&d);
                (d, c)
            })
            .collect();
        let best = results
            .iter()
            .enumerate()
            .filter(|(_, (_, c))| c.passed)
            .map(|(k, (_, c))| (k, worst_margin(c)))
            .fold(None::<(usize, f64)>, |acc, (k, m)| match acc {
                Some((_, bm)) if bm >= m => acc,
                _ => Some((k, m)),
            });
        let k = best.map_or(0, |(k, _)| k);
        results.into_iter().nth(k).unwrap_or_else(|| {
            let d = self.with(design, 0);
            let c = check(&d);
            (d, c)
        })
    }
}
