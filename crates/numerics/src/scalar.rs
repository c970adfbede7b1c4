//! Bracketed scalar root finding (Brent's method), for the propeller–hull balance (§1.12 step 1),
//! and the stopping test of the model's scalar Newton iterations.

/// Why a bracketed solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BracketError {
    /// f(lo) and f(hi) have the same sign: no root is bracketed.
    #[error("no sign change on [{lo}, {hi}] (f = {f_lo:.4e}, {f_hi:.4e})")]
    NotBracketed {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// f(lo).
        f_lo: f64,
        /// f(hi).
        f_hi: f64,
    },
    /// The function returned a non-finite value.
    #[error("function not finite at x = {0}")]
    NotFinite(f64),
    /// No convergence within the iteration budget.
    #[error("no convergence in {0} iterations")]
    MaxIterations(usize),
}

/// Root of `f` on [lo, hi] by Brent's method (inverse quadratic interpolation, secant and
/// bisection), to |Δx| ≤ rtol |x| + 4 ε |x|.
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    lo: f64,
    hi: f64,
    rtol: f64,
) -> Result<f64, BracketError> {
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (f(a), f(b));
    if !fa.is_finite() {
        return Err(BracketError::NotFinite(a));
    }
    if !fb.is_finite() {
        return Err(BracketError::NotFinite(b));
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(BracketError::NotBracketed {
            lo,
            hi,
            f_lo: fa,
            f_hi: fb,
        });
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    const MAX_ITER: usize = 200;
    for _ in 0..MAX_ITER {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * rtol * b.abs().max(f64::MIN_POSITIVE);
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = d;
            }
        } else {
            d = m;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(BracketError::NotFinite(b));
        }
    }
    Err(BracketError::MaxIterations(MAX_ITER))
}

/// Whether a scalar Newton iteration has converged to `rtol` after `step` led to the iterate
/// `x`, given the step before it (`None` at the first). Either the step itself is within
/// `rtol` |x| (the plain test, which bounds the error before the step), or the iteration is
/// plainly in its quadratic regime — |step| ≤ 1e-4 |x| and at most a hundredth of the step
/// before — and the next step that quadratic convergence predicts, K step² with
/// K = |step|/|previous|², is within `rtol` |x|: the error left after this step is then within
/// the tolerance, and the iteration that would only confirm it is saved. (The root is simple in
/// every use, f′ ≠ 0, so Newton converges quadratically near it.)
pub fn newton_converged(step: f64, previous: Option<f64>, x: f64, rtol: f64) -> bool {
    let (size, scale) = (step.abs(), x.abs());
    if size <= rtol * scale {
        return true;
    }
    match previous {
        Some(before) if size <= 1e-4 * scale && size <= 1e-2 * before.abs() => {
            let ratio = size / before.abs();
            ratio * ratio * size <= rtol * scale
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stopping test. Newton on x² = 2 from 1.5 takes the steps 8.3e-2, 2.5e-3, 2.1e-6,
    /// 1.6e-12, 1.6e-16 (hand computed). At rtol 1e-10 the prediction after the third step,
    /// (2.1e-6/2.5e-3)² 2.1e-6 ≈ 1.6e-12, is within the tolerance: it stops there, with the
    /// error 1.6e-12 that was predicted, one step before the plain test. At rtol 1e-13 it stops
    /// after the fourth with x = √2 to the last place, one step before the plain test. The
    /// prediction is not used at the first step, outside the quadratic regime, or for a linear
    /// convergence.
    #[test]
    fn newton_stopping_test() {
        assert!(newton_converged(1e-14, None, 1.0, 1e-13));
        assert!(!newton_converged(1e-9, None, 1.0, 1e-13));
        assert!(!newton_converged(1e-7, Some(2e-7), 1.0, 1e-13));
        assert!(!newton_converged(1e-3, Some(1.0), 1.0, 1e-13));
        let newton = |rtol: f64| {
            let (mut x, mut previous, mut iterations) = (1.5_f64, None, 0);
            loop {
                let step = (x * x - 2.0) / (2.0 * x);
                x -= step;
                iterations += 1;
                if newton_converged(step, previous, x, rtol) {
                    return (x, iterations);
                }
                previous = Some(step);
            }
        };
        let root = std::f64::consts::SQRT_2;
        let (x, iterations) = newton(1e-10);
        assert_eq!(iterations, 3);
        assert!((x - root).abs() <= 1e-10 * root && (x - root).abs() > 1e-12);
        let (x, iterations) = newton(1e-13);
        assert_eq!(iterations, 4);
        assert!((x - root).abs() <= f64::EPSILON * root);
    }

    #[test]
    fn finds_known_roots() {
        let r = brent(|x| x * x - 2.0, 0.0, 2.0, 1e-14).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
        let r = brent(|x| x.cos() - x, 0.0, 1.0, 1e-14).unwrap();
        assert!((r - 0.739_085_133_215_160_6).abs() < 1e-14);
        // A flat-then-steep function that defeats plain secant.
        let r = brent(|x: f64| (x - 0.3).powi(3), 0.0, 4.0, 1e-12).unwrap();
        assert!((r - 0.3).abs() < 1e-4);
    }

    #[test]
    fn reports_missing_bracket() {
        assert!(matches!(
            brent(|x| x * x + 1.0, -1.0, 1.0, 1e-12),
            Err(BracketError::NotBracketed { .. })
        ));
        assert!(matches!(
            brent(
                |x| if x > 0.5 { f64::NAN } else { x - 1.0 },
                0.0,
                1.0,
                1e-12
            ),
            Err(BracketError::NotFinite(_))
        ));
    }
}
