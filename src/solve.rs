//! Numerical solvers: bracketed scalar roots, damped Newton and the stiff integrator, with the
//! quantiles, the seeded random stream and the Sobol sequence of the searches and samplers.
//! They live in the workspace's leaf crate `airlube_numerics`, which cannot name this crate, so
//! the compiler keeps them pure numerics (the plant's steady solve is [`crate::plant::steady`]);
//! this module re-exports them under their paths in the domain crate.

pub use airlube_numerics::{newton, ode, quantile, rng, scalar, sobol};
