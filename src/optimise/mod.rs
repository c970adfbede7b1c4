//! Design optimisation.

pub mod search;
