//! Numerical solvers: bracketed scalar roots, damped Newton and the steady-state plant solve.

pub mod newton;
pub mod scalar;
pub mod steady;
