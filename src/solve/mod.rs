//! Numerical solvers: bracketed scalar roots, damped Newton, the steady-state plant solve and the
//! stiff integrator.

pub mod newton;
pub mod ode;
pub mod scalar;
pub mod steady;
