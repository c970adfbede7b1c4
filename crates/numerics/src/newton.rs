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
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSolution<const N: usize> {
    /// The root.
    pub x: SVector<f64, N>,
    /// Which of the caller's two slots holds the by-products of the residual evaluation at the
    /// root (a caller that needs the quantities the residuals were computed from need not
    /// evaluate them again, nor move them).
    pub root: usize,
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

/// The caller's two slots of by-products, one for the current point and one for a trial point:
/// accepting the trial swaps their roles instead of moving them.
struct Slots<'s, A> {
    slots: &'s mut [A; 2],
    cur: usize,
}

impl<A> Slots<'_, A> {
    fn current(&self) -> &A {
        &self.slots[self.cur]
    }

    fn current_mut(&mut self) -> &mut A {
        &mut self.slots[self.cur]
    }

    fn trial_mut(&mut self) -> &mut A {
        &mut self.slots[1 - self.cur]
    }

    /// The trial point becomes the current one.
    fn accept(&mut self) {
        self.cur = 1 - self.cur;
    }
}

/// A Jacobian factorised by Gaussian elimination with partial pivoting: the eliminated upper
/// triangle, the multipliers below it (each where its step left it), the reciprocals of the
/// pivots and the row swaps, so that the same matrix can solve for a second right-hand side (the
/// chord polish of [`solve`]). The back substitution multiplies by the reciprocals: a step then
/// waits on no division, the factorisation on one per column.
struct Factored<const N: usize> {
    lu: SMatrix<f64, N, N>,
    inverse_pivots: [f64; N],
    pivots: [usize; N],
}

impl<const N: usize> Factored<N> {
    /// An empty factorisation, to be overwritten by [`Factored::factor`].
    fn empty() -> Self {
        Factored {
            lu: SMatrix::zeros(),
            inverse_pivots: [0.0; N],
            pivots: [0; N],
        }
    }

    /// Factorises `jac` in place of the factorisation held; an exactly zero pivot is a singular
    /// Jacobian.
    fn factor(&mut self, jac: SMatrix<f64, N, N>, iteration: usize) -> Result<(), NewtonError> {
        if !finite(&jac) {
            return Err(NewtonError::NotFinite { iteration });
        }
        self.lu = jac;
        let (jac, pivots, inverse) = (&mut self.lu, &mut self.pivots, &mut self.inverse_pivots);
        for k in 0..N {
            // The largest |entry| of the column on or below the diagonal, the last of equals
            // (the entries are finite, checked above).
            let mut p = k;
            for i in k + 1..N {
                if jac[(i, k)].abs() >= jac[(p, k)].abs() {
                    p = i;
                }
            }
            if jac[(p, k)] == 0.0 {
                return Err(NewtonError::Singular { iteration });
            }
            pivots[k] = p;
            if p != k {
                for j in k..N {
                    jac.swap((k, j), (p, j));
                }
            }
            inverse[k] = 1.0 / jac[(k, k)];
            for i in k + 1..N {
                let f = jac[(i, k)] * inverse[k];
                for j in k + 1..N {
                    jac[(i, j)] -= f * jac[(k, j)];
                }
                jac[(i, k)] = f;
            }
        }
        Ok(())
    }

    /// The Newton step −J⁻¹ r.
    fn step(&self, r: &SVector<f64, N>, iteration: usize) -> Result<SVector<f64, N>, NewtonError> {
        let lu = &self.lu;
        let mut b = -r;
        for k in 0..N {
            b.swap_rows(k, self.pivots[k]);
            for i in k + 1..N {
                b[i] -= lu[(i, k)] * b[k];
            }
        }
        for k in (0..N).rev() {
            let s: f64 = (k + 1..N).map(|j| lu[(k, j)] * b[j]).sum();
            b[k] = (b[k] - s) * self.inverse_pivots[k];
        }
        if finite(&b) {
            Ok(b)
        } else {
            Err(NewtonError::Singular { iteration })
        }
    }
}

/// Solves r(x) = 0 from `x0`.
///
/// `residual` returns r(x) and writes any by-products `A` of its evaluation into the slot it is
/// given; `jacobian` gets x and those by-products and returns ∂r/∂x. The caller's two `slots`
/// alternate between the current point and the trial one, so accepting a step moves no
/// by-products, and the solution names the slot that holds those of the root (the other holds
/// those of another evaluation, or what the caller left there if there was none).
///
/// Each iteration takes the Newton step and halves it (up to 30 times) until ‖r‖₂ decreases
/// (Armijo, c = 1e-4). Once max |r_i| ≤ `tol`, one more step is taken, unless max |r_i| ≤
/// `polish_above` already, and kept if it does not increase ‖r‖₂: Newton converges
/// quadratically, so the returned root is then accurate to rounding rather than to `tol`,
/// whatever the starting point.
/// That polishing step reuses the factorised Jacobian of the last iteration (a chord step) when
/// the last iteration was a full step whose contraction predicts a residual far below rounding
/// after it (see `polish_step`), and evaluates a fresh Jacobian otherwise.
pub fn solve<const N: usize, A, R, J>(
    mut residual: R,
    mut jacobian: J,
    x0: SVector<f64, N>,
    opts: &NewtonOptions,
    slots: &mut [A; 2],
) -> Result<NewtonSolution<N>, NewtonError>
where
    R: FnMut(&SVector<f64, N>, &mut A) -> SVector<f64, N>,
    J: FnMut(&SVector<f64, N>, &A) -> SMatrix<f64, N, N>,
{
    let mut x = x0;
    // By-products of the current point in slot `cur`, of a trial point in the other.
    let mut slots = Slots { slots, cur: 0 };
    let mut r = residual(&x, slots.current_mut());
    let mut evaluations = 1;
    if !finite(&r) {
        return Err(NewtonError::NotFinite { iteration: 0 });
    }
    // The factorisation of the last iteration's Jacobian, and max |r_i| before that iteration
    // when it took the full step.
    let mut factored = Factored::empty();
    let mut full_from = None;
    for iteration in 0..opts.max_iter {
        let rmax = r.amax();
        if rmax <= opts.tol {
            let polish = (rmax > opts.polish_above).then(|| {
                let last = (&mut factored, full_from);
                polish_step(&mut jacobian, (&x, &r, slots.current()), last, iteration)
            });
            return Ok(polished(
                &mut residual,
                (x, r, &mut slots),
                polish,
                iteration,
                evaluations,
            ));
        }
        factored.factor(jacobian(&x, slots.current()), iteration)?;
        let step = factored.step(&r, iteration)?;
        let norm0 = r.norm_squared();
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let xt = x + step * lambda;
            let rt = residual(&xt, slots.trial_mut());
            evaluations += 1;
            if finite(&rt) && rt.norm_squared() <= (1.0 - 2e-4 * lambda) * norm0 {
                (x, r) = (xt, rt);
                slots.accept();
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
        full_from = (lambda == 1.0).then_some(rmax);
    }
    let rmax = r.amax();
    if rmax <= opts.tol {
        let polish = (rmax > opts.polish_above).then(|| {
            let last = (&mut factored, full_from);
            polish_step(
                &mut jacobian,
                (&x, &r, slots.current()),
                last,
                opts.max_iter,
            )
        });
        return Ok(polished(
            &mut residual,
            (x, r, &mut slots),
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

/// Largest residual r_k²/r_{k−1} predicted after a chord polish for it to be taken (scaled
/// residuals, rounding about 1e-16): a root then independent of the path to it, as with a
/// fresh Newton step.
const CHORD_RESIDUAL: f64 = 1e-20;

/// The polishing step at the converged point `(x, r, aux)`. `factored` holds the factorised
/// Jacobian of the iteration that led there, and `full_from` max |r_i| before it if that
/// iteration took the full step.
/// Near the root the step with that Jacobian (a chord step) contracts the residual by about as
/// much as the last step did, r_k/r_{k−1} (the Jacobian's change is of the size of the step), so
/// it leaves about r_k²/r_{k−1}; when that is below [`CHORD_RESIDUAL`], four orders below the
/// rounding of an order-one residual, the chord step lands on the same rounded root as a Newton
/// step would and is taken, otherwise a Newton step with a fresh Jacobian.
fn polish_step<const N: usize, A, J>(
    jacobian: &mut J,
    (x, r, aux): (&SVector<f64, N>, &SVector<f64, N>, &A),
    (factored, full_from): (&mut Factored<N>, Option<f64>),
    iteration: usize,
) -> Result<SVector<f64, N>, NewtonError>
where
    J: FnMut(&SVector<f64, N>, &A) -> SMatrix<f64, N, N>,
{
    let rmax = r.amax();
    let chord = full_from.is_some_and(|before| rmax * rmax <= CHORD_RESIDUAL * before);
    if !chord {
        factored.factor(jacobian(x, aux), iteration)?;
    }
    factored.step(r, iteration)
}

/// The converged solution `(x, r, aux)` after the polishing step `step`, if any (kept only if it
/// does not increase ‖r‖₂; a failed step leaves the converged point).
fn polished<const N: usize, A, R>(
    residual: &mut R,
    converged: (SVector<f64, N>, SVector<f64, N>, &mut Slots<'_, A>),
    step: Option<Result<SVector<f64, N>, NewtonError>>,
    iterations: usize,
    evaluations: usize,
) -> NewtonSolution<N>
where
    R: FnMut(&SVector<f64, N>, &mut A) -> SVector<f64, N>,
{
    let ((mut x, mut r, slots), mut evaluations) = (converged, evaluations);
    if let Some(Ok(step)) = step {
        let xt = x + step;
        let rt = residual(&xt, slots.trial_mut());
        evaluations += 1;
        if finite(&rt) && rt.norm_squared() <= r.norm_squared() {
            (x, r) = (xt, rt);
            slots.accept();
        }
    }
    NewtonSolution {
        x,
        root: slots.cur,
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
            |x: &Vector2<f64>, _: &mut ()| Vector2::new(10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]),
            |x, _| Matrix2::new(-20.0 * x[0], 10.0, -1.0, 0.0),
            Vector2::new(-1.2, 1.0),
            &NewtonOptions::default(),
            &mut [(); 2],
        )
        .unwrap();
        assert!((sol.x[0] - 1.0).abs() < 1e-10 && (sol.x[1] - 1.0).abs() < 1e-10);
        let mut exps = [f64::NAN; 2];
        let sol = solve(
            |x: &Vector2<f64>, ex: &mut f64| {
                *ex = x[0].exp();
                Vector2::new(*ex - 2.0, x[0] + x[1] * x[1] * x[1] - 1.0)
            },
            |x, ex: &f64| Matrix2::new(*ex, 0.0, 1.0, 3.0 * x[1] * x[1]),
            Vector2::new(0.0, 0.5),
            &NewtonOptions::default(),
            &mut exps,
        )
        .unwrap();
        // The polishing step leaves the root accurate to rounding, not to the tolerance.
        assert!((sol.x[0] - 2f64.ln()).abs() < 1e-15);
        assert!((sol.x[1] - (1.0 - 2f64.ln()).cbrt()).abs() < 1e-15);
        // The slot named holds the by-products of the evaluation at the root returned.
        assert_eq!(exps[sol.root], sol.x[0].exp());
    }

    /// The factorisation solves J s = −r to rounding for a matrix that needs row swaps (a zero
    /// leading entry), and solves a second right-hand side with the same factors.
    #[test]
    fn factorisation_solves_and_is_reused() {
        let jac = nalgebra::Matrix4::new(
            0.0, 2.0, 1.0, -1.0, //
            3.0, 1.0, 0.0, 2.0, //
            1.0, -1.0, 4.0, 0.5, //
            2.0, 0.5, -2.0, 1.0,
        );
        let mut factored = Factored::empty();
        factored.factor(jac, 0).unwrap();
        for r in [
            nalgebra::Vector4::new(1.0, -2.0, 0.5, 3.0),
            nalgebra::Vector4::new(-0.3, 0.7, 2.0, -1.1),
        ] {
            let step = factored.step(&r, 0).unwrap();
            assert!((jac * step + r).amax() <= 1e-14, "{:?}", jac * step + r);
        }
        let singular = nalgebra::Matrix2::new(1.0, 2.0, 2.0, 4.0);
        let mut f2 = Factored::empty();
        assert!(matches!(
            f2.factor(singular, 3),
            Err(NewtonError::Singular { iteration: 3 })
        ));
    }

    /// After a full step that contracted the residual far enough, the polishing step reuses that
    /// step's factorised Jacobian (no Jacobian is evaluated for it) and still leaves the root
    /// accurate to rounding: x³ + x = 3 from 200 starts on [0.5, 3], among which some converge
    /// with a residual above `polish_above` (so they polish), and every one ends with a residual
    /// within `polish_above` and as close to the root (Brent's method to 4 ε) as that implies.
    #[test]
    fn polish_reuses_the_last_factorisation() {
        let f = |x: f64| x * x * x + x - 3.0;
        let hi = crate::scalar::brent(f, 1.0, 2.0, 0.0).unwrap();
        let mut chord_polishes = 0;
        for i in 0..200 {
            let start = 0.5 + 2.5 * f64::from(i) / 200.0;
            let mut jacobians = 0;
            let sol = solve(
                |x: &Vector1<f64>, _: &mut ()| Vector1::new(f(x[0])),
                |x, _| {
                    jacobians += 1;
                    Matrix1::new(3.0 * x[0] * x[0] + 1.0)
                },
                Vector1::new(start),
                &NewtonOptions::default(),
                &mut [(); 2],
            )
            .unwrap();
            let polished = sol.evaluations == sol.iterations + 2;
            chord_polishes += usize::from(polished && jacobians == sol.iterations);
            // |r| ≤ polish_above, and the slope is above 5 at the root.
            assert!(sol.residual <= 1e-14, "start {start}: {sol:?}");
            assert!(
                5.0 * (sol.x[0] - hi).abs() <= 1e-14,
                "start {start}: {sol:?}"
            );
        }
        assert!(
            chord_polishes > 0,
            "no start polished with the last factorisation"
        );
    }

    #[test]
    fn reports_failure() {
        let err = solve(
            |x: &Vector1<f64>, _: &mut ()| Vector1::new(x[0] * x[0] + 1.0),
            |x, _| Matrix1::new(2.0 * x[0]),
            Vector1::new(0.5),
            &NewtonOptions::default(),
            &mut [(); 2],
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
