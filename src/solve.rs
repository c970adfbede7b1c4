//! Numerical solvers: bracketed scalar roots, damped Newton and the stiff integrator, with the
//! quantiles, the seeded random stream and the Sobol sequence of the searches and samplers.
//! They live in the workspace's leaf crate `airlube_numerics`, which cannot name this crate, so
//! the compiler keeps them pure numerics (the plant's steady solve is [`crate::plant::steady`]);
//! this module re-exports them under their paths in the domain crate.

pub use airlube_numerics::{newton, ode, quantile, rng, scalar, sobol};

/// The root of `f` on [lo, hi], where f changes sign, by 200 halvings (to the last bit): the
/// independent reference the model's scalar solves are tested against. Returns the end of the
/// final bracket on the side of `hi`.
#[cfg(test)]
pub(crate) fn bisection(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let negative_at_lo = f(lo) < 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) < 0.0) == negative_at_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}
