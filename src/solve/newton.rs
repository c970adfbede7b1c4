//! Damped Newton's method with a finite-difference Jacobian and a backtracking line search, on
//! nalgebra (the §1.12 engine balance). Residuals are expected scaled to order one.

use nalgebra::{DMatrix, DVector};

/// Settings of the Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Convergence: max |r_i| ≤ `tol` (scaled residuals, MODEL.md §0.4 asks ≤ 1e-9).
    pub tol: f64,
    /// Iteration budget.
    pub max_iter: usize,
    /// Relative finite-difference increment of the Jacobian columns.
    pub fd_step: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            tol: 1e-11,
            max_iter: 60,
            fd_step: 1e-7,
        }
    }
}

/// A converged Newton solve.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonSolution {
    /// The root.
    pub x: DVector<f64>,
    /// max |r_i| at the root.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Residual evaluations, Jacobian columns included.
    pub evaluations: usize,
}

/// Why Newton stopped without a root.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NewtonError {
    /// The residual function refused the point (non-finite or outside the model).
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

fn max_abs(v: &DVector<f64>) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn finite(v: &DVector<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Solves r(x) = 0 from `x0`. Each iteration builds a forward-difference Jacobian, takes the Newton
/// step and halves it (up to 30 times) until ‖r‖₂ decreases (Armijo, c = 1e-4).
pub fn solve<F: FnMut(&DVector<f64>) -> DVector<f64>>(
    mut residual: F,
    x0: DVector<f64>,
    opts: &NewtonOptions,
) -> Result<NewtonSolution, NewtonError> {
    let n = x0.len();
    let mut x = x0;
    let mut r = residual(&x);
    let mut evaluations = 1;
    if !finite(&r) {
        return Err(NewtonError::NotFinite { iteration: 0 });
    }
    for iteration in 0..opts.max_iter {
        let rmax = max_abs(&r);
        if rmax <= opts.tol {
            return Ok(NewtonSolution {
                x,
                residual: rmax,
                iterations: iteration,
                evaluations,
            });
        }
        let mut jac = DMatrix::zeros(n, n);
        for j in 0..n {
            let h = opts.fd_step * x[j].abs().max(1.0);
            let mut xp = x.clone();
            xp[j] += h;
            let rp = residual(&xp);
            evaluations += 1;
            if !finite(&rp) {
                return Err(NewtonError::NotFinite { iteration });
            }
            jac.set_column(j, &((rp - &r) / h));
        }
        let step = jac
            .lu()
            .solve(&(-&r))
            .ok_or(NewtonError::Singular { iteration })?;
        let norm0 = r.norm_squared();
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..30 {
            let xt = &x + &step * lambda;
            let rt = residual(&xt);
            evaluations += 1;
            if finite(&rt) && rt.norm_squared() <= (1.0 - 2e-4 * lambda) * norm0 {
                accepted = Some((xt, rt));
                break;
            }
            lambda *= 0.5;
        }
        match accepted {
            Some((xt, rt)) => {
                x = xt;
                r = rt;
            }
            None => {
                return Err(NewtonError::LineSearch {
                    iteration,
                    residual: rmax,
                })
            }
        }
    }
    let rmax = max_abs(&r);
    if rmax <= opts.tol {
        return Ok(NewtonSolution {
            x,
            residual: rmax,
            iterations: opts.max_iter,
            evaluations,
        });
    }
    Err(NewtonError::MaxIterations {
        iterations: opts.max_iter,
        residual: rmax,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's gradient system and a coupled exponential system converge to the known roots.
    #[test]
    fn converges_on_known_systems() {
        let sol = solve(
            |x| DVector::from_vec(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]),
            DVector::from_vec(vec![-1.2, 1.0]),
            &NewtonOptions::default(),
        )
        .unwrap();
        assert!((sol.x[0] - 1.0).abs() < 1e-10 && (sol.x[1] - 1.0).abs() < 1e-10);
        let sol = solve(
            |x| DVector::from_vec(vec![x[0].exp() - 2.0, x[0] + x[1] * x[1] * x[1] - 1.0]),
            DVector::from_vec(vec![0.0, 0.5]),
            &NewtonOptions::default(),
        )
        .unwrap();
        assert!((sol.x[0] - 2f64.ln()).abs() < 1e-11);
        assert!((sol.x[1] - (1.0 - 2f64.ln()).cbrt()).abs() < 1e-9);
    }

    #[test]
    fn reports_failure() {
        let err = solve(
            |x| DVector::from_vec(vec![x[0] * x[0] + 1.0]),
            DVector::from_vec(vec![0.5]),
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
