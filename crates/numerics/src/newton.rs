//! Damped Newton's method with a supplied (analytic) Jacobian and a backtracking line search, on
//! fixed-size nalgebra vectors (the §1.12 engine balance; no heap allocation). Residuals are
//! expected scaled to order one.

use nalgebra::{SMatrix, SVector};

/// Settings of the Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Convergence: max |r_i| ≤ `tol` (scaled residuals, MODEL.md §0.4 asks ≤ 1e-9).
    pub tol: f64,
    /// Iteration budget.
    pub max_iter: usize,
    /// A root with max |r_i| above this (but within `tol`) gets one polishing Newton step.
    pub polish_above: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            tol: 1e-11,
            max_iter: 60,
            polish_above: 1e-14,
        }
    }
}

/// A converged Newton solve.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonSolution<const N: usize, A> {
    /// The root.
    pub x: SVector<f64, N>,
    /// The by-products of the residual evaluation at the root (a caller that needs the quantities
    /// the residuals were computed from need not evaluate them again).
    pub aux: A,
    /// max |r_i| at the root.
    pub residual: f64,
    /// Newton iterations taken (the polishing step not counted).
    pub iterations: usize,
    /// Residual evaluations.
    pub evaluations: usize,
}

/// Why Newton stopped without a root.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NewtonError {
    /// The residual function or its Jacobian refused the point (non-finite or outside the model).
    #[error("residual not finite at iteration {iteration}")]
    NotFinite {
        /// Iteration at which it happened.
        iteration: usize,
    },
    /// The Jacobian is singular.
    #[error("singular Jacobian at iteration {iteration}")]
    Singular {
        /// Iteration at which it happened.
        iteration: usize,
    },
    /// The line search found no decrease.
    #[error("line search failed at iteration {iteration} (residual {residual:.3e})")]
    LineSearch {
        /// Iteration at which it happened.
        iteration: usize,
        /// max |r| there.
        residual: f64,
    },
    /// Iteration budget exhausted.
    #[error("no convergence in {iterations} iterations (residual {residual:.3e})")]
    MaxIterations {
        /// Iterations taken.
        iterations: usize,
        /// max |r| reached.
        residual: f64,
    },
}

fn finite<const R: usize, const C: usize>(v: &SMatrix<f64, R, C>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The Newton step −J⁻¹ r (Gaussian elimination with partial pivoting; an exactly zero pivot is a
/// singular Jacobian).
fn newton_step<const N: usize>(
    mut jac: SMatrix<f64, N, N>,
    r: &SVector<f64, N>,
    iteration: usize,
) -> Result<SVector<f64, N>, NewtonError> {
    if !finite(&jac) {
        return Err(NewtonError::NotFinite { iteration });
    }
    let mut b = -r;
    for k in 0..N {
        let p = (k..N)
            .max_by(|&i, &j| jac[(i, k)].abs().total_cmp(&jac[(j, k)].abs()))
            .unwrap_or(k);
        if jac[(p, k)] == 0.0 {
            return Err(NewtonError::Singular { iteration });
        }
        jac.swap_rows(k, p);
        b.swap_rows(k, p);
        for i in k + 1..N {
            let f = jac[(i, k)] / jac[(k, k)];
            for j in k + 1..N {
                jac[(i, j)] -= f * jac[(k, j)];
            }
            b[i] -= f * b[k];
        }
    }
    for k in (0..N).rev() {
        let s: f64 = (k + 1..N).map(|j| jac[(k, j)] * b[j]).sum();
        b[k] = (b[k] - s) / jac[(k, k)];
    }
    if finite(&b) {
        Ok(b)
    } else {
        Err(NewtonError::Singular { iteration })
    }
}

/// Solves r(x) = 0 from `x0`.
///
/// `residual` returns r(x) and any by-products `A` of its evaluation; `jacobian` gets x and those
/// by-products and returns ∂r/∂x; the solution holds the by-products at the root. Each iteration takes the Newton step and halves it (up to 30
/// times) until ‖r‖₂ decreases (Armijo, c = 1e-4). Once max |r_i| ≤ `tol`, one more Newton step is
/// taken, unless max |r_i| ≤ `polish_above` already, and kept if it does not increase ‖r‖₂:
/// Newton converges quadratically, so the returned root is then accurate to rounding rather than
/// to `tol`, whatever the starting point.
pub fn solve<const N: usize, A, R, J>(
    mut residual: R,
    mut jacobian: J,
    x0: SVector<f64, N>,
    opts: &NewtonOptions,
) -> Result<NewtonSolution<N, A>, NewtonError>
where
    R: FnMut(&SVector<f64, N>) -> (SVector<f64, N>, A),
    J: FnMut(&SVector<f64, N>, &A) -> SMatrix<f64, N, N>,
{
    let mut x = x0;
    let (mut r, mut aux) = residual(&x);
    let mut evaluations = 1;
    if !finite(&r) {
        return Err(NewtonError::NotFinite { iteration: 0 });
    }
    for iteration in 0..opts.max_iter {
        let rmax = r.amax();
        if rmax <= opts.tol {
            let polish =
                (rmax > opts.polish_above).then(|| newton_step(jacobian(&x, &aux), &r, iteration));
            return Ok(polished(
                &mut residual,
                (x, r, aux),
                polish,
                iteration,
                evaluations,
            ));
        }
        let step = newton_step(jacobian(&x, &aux), &r, iteration)?;
        let norm0 = r.norm_squared();
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let xt = x + step * lambda;
            let (rt, at) = residual(&xt);
            evaluations += 1;
            if finite(&rt) && rt.norm_squared() <= (1.0 - 2e-4 * lambda) * norm0 {
                (x, r, aux) = (xt, rt, at);
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            return Err(NewtonError::LineSearch {
                iteration,
                residual: rmax,
            });
        }
    }
    let rmax = r.amax();
    if rmax <= opts.tol {
        let polish =
            (rmax > opts.polish_above).then(|| newton_step(jacobian(&x, &aux), &r, opts.max_iter));
        return Ok(polished(
            &mut residual,
            (x, r, aux),
            polish,
            opts.max_iter,
            evaluations,
        ));
    }
    Err(NewtonError::MaxIterations {
        iterations: opts.max_iter,
        residual: rmax,
    })
}

/// The converged solution `(x, r, aux)` after the polishing step `step`, if any (kept only if it
/// does not increase ‖r‖₂; a failed step leaves the converged point).
fn polished<const N: usize, A, R>(
    residual: &mut R,
    converged: (SVector<f64, N>, SVector<f64, N>, A),
    step: Option<Result<SVector<f64, N>, NewtonError>>,
    iterations: usize,
    evaluations: usize,
) -> NewtonSolution<N, A>
where
    R: FnMut(&SVector<f64, N>) -> (SVector<f64, N>, A),
{
    let ((mut x, mut r, mut aux), mut evaluations) = (converged, evaluations);
    if let Some(Ok(step)) = step {
        let xt = x + step;
        let (rt, at) = residual(&xt);
        evaluations += 1;
        if finite(&rt) && rt.norm_squared() <= r.norm_squared() {
            (x, r, aux) = (xt, rt, at);
        }
    }
    NewtonSolution {
        x,
        aux,
        residual: r.amax(),
        iterations,
        evaluations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1, Matrix2, Vector1, Vector2};

    /// Rosenbrock's gradient system and a coupled exponential system converge to the known roots.
    #[test]
    fn converges_on_known_systems() {
        let sol = solve(
            |x: &Vector2<f64>| (Vector2::new(10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]), ()),
            |x, _| Matrix2::new(-20.0 * x[0], 10.0, -1.0, 0.0),
            Vector2::new(-1.2, 1.0),
            &NewtonOptions::default(),
        )
        .unwrap();
        assert!((sol.x[0] - 1.0).abs() < 1e-10 && (sol.x[1] - 1.0).abs() < 1e-10);
        let sol = solve(
            |x: &Vector2<f64>| {
                let r = Vector2::new(x[0].exp() - 2.0, x[0] + x[1] * x[1] * x[1] - 1.0);
                (r, x[0].exp())
            },
            |x, ex: &f64| Matrix2::new(*ex, 0.0, 1.0, 3.0 * x[1] * x[1]),
            Vector2::new(0.0, 0.5),
            &NewtonOptions::default(),
        )
        .unwrap();
        // The polishing step leaves the root accurate to rounding, not to the tolerance.
        assert!((sol.x[0] - 2f64.ln()).abs() < 1e-15);
        assert!((sol.x[1] - (1.0 - 2f64.ln()).cbrt()).abs() < 1e-15);
        // The by-products are those of the evaluation at the root returned.
        assert_eq!(sol.aux, sol.x[0].exp());
    }

    #[test]
    fn reports_failure() {
        let err = solve(
            |x: &Vector1<f64>| (Vector1::new(x[0] * x[0] + 1.0), ()),
            |x, _| Matrix1::new(2.0 * x[0]),
            Vector1::new(0.5),
            &NewtonOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(
            err,
            NewtonError::LineSearch { .. }
                | NewtonError::MaxIterations { .. }
                | NewtonError::Singular { .. }
        ));
    }
}
