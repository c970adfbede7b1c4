//! Nelder–Mead phase (see [`super::nelder_mead`]): argmin's simplex over `x = (1 + sin z) / 2`.

use std::cell::RefCell;

use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;

use super::{NmSettings, Objective, Recorder, SearchError, INFEASIBLE_COST};

const PHASE: &str = "nelder-mead";

/// Box point of the unbounded variable `z`; inside `[0, 1]` for every finite `z`.
fn to_box(z: &[f64]) -> Vec<f64> {
    z.iter()
        .map(|zk| (0.5 * (1.0 + zk.sin())).clamp(0.0, 1.0))
        .collect()
}

/// A `z` with `to_box(z) = x` for `x ∈ [0, 1]^d`, in `[−π/2, π/2]^d`.
fn from_box(x: &[f64]) -> Vec<f64> {
    x.iter()
        .map(|xk| (2.0 * xk - 1.0).clamp(-1.0, 1.0).asin())
        .collect()
}

/// argmin cost `−f(to_box(z))` (or [`INFEASIBLE_COST`]), evaluated through the recorder.
///
/// argmin unwraps the costs of the initial simplex, so this never returns an error: an
/// objective failure is stored in `failure`, later costs are [`INFEASIBLE_COST`] without calling
/// the objective, and the caller reports the failure after the run.
struct TransformedCost<'c, 'r, 'a, O: ?Sized> {
    recorder: &'c RefCell<&'r mut Recorder<'a, O>>,
    failure: &'c RefCell<Option<SearchError>>,
}

impl<O: Objective + ?Sized> CostFunction for TransformedCost<'_, '_, '_, O> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, z: &Self::Param) -> Result<Self::Output, argmin::core::Error> {
        if self.failure.borrow().is_some() {
            return Ok(INFEASIBLE_COST);
        }
        let x = to_box(z);
        let value = self
            .recorder
            .borrow_mut()
            .evaluate(std::slice::from_ref(&x), PHASE);
        Ok(match value {
            Ok(values) => values
                .first()
                .copied()
                .flatten()
                .map_or(INFEASIBLE_COST, |f| -f),
            Err(e) => {
                *self.failure.borrow_mut() = Some(e);
                INFEASIBLE_COST
            }
        })
    }
}

/// Runs the simplex from `start`, recording every evaluation in `recorder`.
pub(super) fn run<O: Objective + ?Sized>(
    recorder: &mut Recorder<'_, O>,
    settings: &NmSettings,
    start: &[f64],
) -> Result<(), SearchError> {
    let z0 = from_box(start);
    let mut simplex = vec![z0.clone()];
    for k in 0..z0.len() {
        let mut z = z0.clone();
        z[k] += settings.initial_step;
        simplex.push(z);
    }
    // The initial simplex as one batch; argmin's own initial cost calls then hit the memo.
    let vertices: Vec<Vec<f64>> = simplex.iter().map(|z| to_box(z)).collect();
    recorder.evaluate(&vertices, PHASE)?;

    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(settings.tol)
        .map_err(|e| SearchError::Backend(e.to_string()))?;
    let max_iters = u64::try_from(settings.max_iter).unwrap_or(u64::MAX);
    let recorder = RefCell::new(recorder);
    let failure = RefCell::new(None);
    let cost = TransformedCost {
        recorder: &recorder,
        failure: &failure,
    };
    // The best point is tracked by the recorder, not read from argmin's state.
    let outcome = Executor::new(cost, solver)
        .configure(|state| state.max_iters(max_iters))
        .timer(false)
        .run()
        .map(|_| ())
        .map_err(|e| SearchError::Backend(e.to_string()));
    match failure.into_inner() {
        Some(e) => Err(e),
        None => outcome,
    }
}
