//! Shared bookkeeping of one search ([`Recorder`]): the evaluation memo keyed by a point's bit
//! pattern, the points known only not to exceed a floor, the feasible points, the best point
//! and the convergence history.

use std::collections::HashMap;

use super::{Eval, HistoryEntry, Objective, SearchError, SearchResult};

/// Whether `a` comes after `b` in lexicographic order (coordinates by `total_cmp`).
fn lexicographically_after(a: &[f64], b: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .map(|(p, q)| p.total_cmp(q))
        .find(|o| o.is_ne())
        .is_some_and(|o| o.is_gt())
}

/// Memo key of a point: the bit patterns of its coordinates (`−0.0` folded onto `+0.0`).
pub(super) fn point_key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| (v + 0.0).to_bits()).collect()
}

/// Shared bookkeeping of one search: evaluation memo, feasible points, best point, history.
pub(super) struct Recorder<'a, O: ?Sized> {
    pub(super) objective: &'a O,
    pub(super) dim: usize,
    pub(super) evaluations: usize,
    /// Every point seen (evaluated or supplied), with its value or `None` if infeasible.
    pub(super) memo: HashMap<Vec<u64>, Option<f64>>,
    /// Points known only not to exceed a floor ([`Objective::evaluate_batch_above`]), with that
    /// floor; not in `memo` until evaluated exactly.
    pub(super) below: HashMap<Vec<u64>, f64>,
    /// Feasible points in the order they became known.
    pub(super) feasible: Vec<(Vec<f64>, f64)>,
    /// Best feasible point; ties keep the earlier point.
    pub(super) best: Option<(Vec<f64>, f64)>,
    pub(super) history: Vec<HistoryEntry>,
}

impl<'a, O: Objective + ?Sized> Recorder<'a, O> {
    pub(super) fn new(objective: &'a O) -> Result<Self, SearchError> {
        let dim = objective.dim();
        if dim == 0 {
            return Err(SearchError::InvalidInput(
                "the objective has no free variable".into(),
            ));
        }
        Ok(Self {
            objective,
            dim,
            evaluations: 0,
            memo: HashMap::new(),
            below: HashMap::new(),
            feasible: Vec::new(),
            best: None,
            history: Vec::new(),
        })
    }

    /// Checks that `x` is a point of `[0, 1]^d`.
    pub(super) fn check_point(&self, x: &[f64], what: &str) -> Result<(), SearchError> {
        if x.len() != self.dim {
            return Err(SearchError::InvalidInput(format!(
                "{what} has {} coordinates, the objective has {}",
                x.len(),
                self.dim
            )));
        }
        if let Some(v) = x.iter().find(|v| !(0.0..=1.0).contains(*v)) {
            return Err(SearchError::InvalidInput(format!(
                "{what} has coordinate {v} outside [0, 1]"
            )));
        }
        Ok(())
    }

    pub(super) fn record_feasible(&mut self, x: Vec<f64>, value: f64) {
        let improves = self.best.as_ref().is_none_or(|(_, best)| value > *best);
        if improves {
            self.best = Some((x.clone(), value));
        }
        self.feasible.push((x, value));
    }

    /// Adds a feasible point evaluated by the caller (not counted as an evaluation).
    pub(super) fn add_known(&mut self, x: &[f64], value: f64) {
        if let std::collections::hash_map::Entry::Vacant(slot) = self.memo.entry(point_key(x)) {
            slot.insert(Some(value));
            self.record_feasible(x.to_vec(), value);
        }
    }

    /// Values of `xs` (`None` = infeasible); the points not in the memo go to the objective as one
    /// batch (duplicates within `xs` once), followed by one history entry.
    pub(super) fn evaluate(
        &mut self,
        xs: &[Vec<f64>],
        phase: &'static str,
    ) -> Result<Vec<Option<f64>>, SearchError> {
        self.evaluate_above(xs, &vec![None; xs.len()], phase)
    }

    /// [`Recorder::evaluate`] with a floor per point ([`Objective::evaluate_batch_above`]):
    /// `None` also for a point proven not to exceed its floor. A point whose value would tie
    /// the best point's and win the tie-break (value, then the lexicographically smaller point,
    /// as [`multistart`] ranks) is asked to beat the next float below its floor instead, so a
    /// point answered `None` can never become the best. A point known not to exceed a floor at
    /// or under the one asked is not sent again; one known only under a higher floor (or asked
    /// with none) is, down to the new floor. Only points never sent before count as evaluations
    /// and make a history entry, so the counts and the history are those of a search that
    /// evaluates every point.
    pub(super) fn evaluate_above(
        &mut self,
        xs: &[Vec<f64>],
        floors: &[Option<f64>],
        phase: &'static str,
    ) -> Result<Vec<Option<f64>>, SearchError> {
        // The points to send, each once, with the lowest of its floors (none if any has none).
        let lead = self.lexicographic_best();
        let mut sent: Vec<(Vec<f64>, Vec<u64>, Option<f64>)> = Vec::new();
        let mut at: HashMap<Vec<u64>, usize> = HashMap::new();
        for (i, x) in xs.iter().enumerate() {
            let key = point_key(x);
            let floor = floors.get(i).copied().flatten().map(|f| match &lead {
                Some((bx, bv)) if f < *bv || lexicographically_after(x, bx) => f,
                _ => f.next_down(),
            });
            if self.memo.contains_key(&key) {
                continue;
            }
            if let Some(&j) = at.get(&key) {
                let f = &mut sent[j].2;
                *f = f.zip(floor).map(|(a, b)| a.min(b));
                continue;
            }
            at.insert(key.clone(), sent.len());
            sent.push((x.clone(), key, floor));
        }
        sent.retain(|(_, key, floor)| match (self.below.get(key), floor) {
            (Some(&b), Some(f)) => b > *f,
            _ => true,
        });
        let fresh = sent
            .iter()
            .filter(|(_, key, _)| !self.below.contains_key(key))
            .count();
        if !sent.is_empty() {
            let points: Vec<Vec<f64>> = sent.iter().map(|(x, _, _)| x.clone()).collect();
            let point_floors: Vec<Option<f64>> = sent.iter().map(|(_, _, f)| *f).collect();
            let evals = if point_floors.iter().all(Option::is_none) {
                self.objective
                    .evaluate_batch(&points)
                    .into_iter()
                    .map(Some)
                    .collect()
            } else {
                self.objective.evaluate_batch_above(&points, &point_floors)
            };
            if evals.len() != points.len() {
                return Err(SearchError::BatchLength {
                    expected: points.len(),
                    got: evals.len(),
                });
            }
            self.evaluations += fresh;
            for ((x, key, floor), eval) in sent.into_iter().zip(evals) {
                let Some(eval) = eval else {
                    let Some(f) = floor else {
                        return Err(SearchError::InvalidInput(
                            "the objective answered a point without a floor as below it".into(),
                        ));
                    };
                    self.below.insert(key, f);
                    continue;
                };
                self.below.remove(&key);
                let value = match eval {
                    Eval::Feasible(v) if v.is_finite() => Some(v),
                    Eval::Feasible(_) | Eval::Infeasible { .. } => None,
                };
                self.memo.insert(key, value);
                if let Some(v) = value {
                    self.record_feasible(x, v);
                }
            }
            if fresh > 0 {
                if let Some((_, best_value)) = &self.best {
                    self.history.push(HistoryEntry {
                        evaluation: self.evaluations,
                        best_value: *best_value,
                        phase,
                    });
                }
            }
        }
        Ok(xs
            .iter()
            .map(|x| self.memo.get(&point_key(x)).copied().flatten())
            .collect())
    }

    /// The best feasible point so far by value, ties to the lexicographically smaller point (a
    /// seed-independent tie-break: the [`super::multistart`] search's best).
    pub(super) fn lexicographic_best(&self) -> Option<(Vec<f64>, f64)> {
        let mut best: Option<(&[f64], f64)> = None;
        for (x, v) in &self.feasible {
            let wins =
                best.is_none_or(|(bx, bv)| *v > bv || (*v == bv && lexicographically_after(bx, x)));
            if wins {
                best = Some((x, *v));
            }
        }
        best.map(|(x, v)| (x.to_vec(), v))
    }

    /// The best feasible point so far.
    pub(super) fn best_x(&self) -> Result<Vec<f64>, SearchError> {
        self.best
            .as_ref()
            .map(|(x, _)| x.clone())
            .ok_or(SearchError::NoFeasiblePoint {
                evaluations: self.evaluations,
            })
    }

    pub(super) fn finish(self) -> Result<SearchResult, SearchError> {
        match self.best {
            Some((best_x, best_value)) => Ok(SearchResult {
                best_x,
                best_value,
                evaluations: self.evaluations,
                history: self.history,
            }),
            None => Err(SearchError::NoFeasiblePoint {
                evaluations: self.evaluations,
            }),
        }
    }
}
