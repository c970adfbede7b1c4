//! airlube's numerics, a leaf crate of the workspace that knows nothing of ships: bracketed
//! scalar roots, damped Newton and the stiff Radau IIA integrator with its banded and block
//! linear algebra, the quantiles, the seeded random stream and the Sobol sequence of the
//! samplers, and the plant-agnostic searches over the unit box. The compiler keeps it free of
//! domain knowledge: it cannot name the `airlube` crate, which depends on it (the plant's steady
//! solve is `airlube::plant::steady`, the design search `airlube::optimise`).

#![warn(missing_docs)]
// A failure is an error value, never a panic: no `unwrap`/`expect` outside tests (the
// workspace's clippy.toml allows them in `#[cfg(test)]` code), and a match on one of the crate's
// enums names every variant.
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::wildcard_enum_match_arm
)]

pub mod newton;
pub mod ode;
pub mod quantile;
pub mod rng;
pub mod scalar;
pub mod search;
pub mod sobol;
