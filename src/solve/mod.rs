//! Numerical solvers: bracketed scalar roots, damped Newton and the stiff integrator, with the
//! quantiles, the seeded random stream and the Sobol sequence of the searches and samplers. Pure
//! numerics: nothing here knows the plant (the plant's steady solve is [`crate::plant::steady`]).

pub mod newton;
pub mod ode;
pub mod quantile;
pub mod rng;
pub mod scalar;
pub mod sobol;
