//! Physical components, one module each. Every function takes and returns SI values.

pub mod assist;
pub mod control;
pub mod engine;
pub mod friction;
pub mod gas;
pub mod hull;
pub mod injector;
pub mod pipe;
pub mod propeller;
pub mod valve;
