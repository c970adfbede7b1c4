//! airlube — early-phase trade studies of ship air lubrication systems (ALS) fed from the main
//! engine's turbocharger.
//!
//! The physics follows the project's specification `docs/MODEL.md` (derived from "Assessment of
//! Propulsion System Integration via Process Modeling"); "MODEL.md §x" and the paper's equation
//! numbers (Pn) in doc comments refer to it.
//! Layers, bottom up:
//! * [`model`] — one module per physical component, pure functions of SI values;
//! * [`plant`] — the assembled plant: the one set of balance equations (rates) used by both solvers;
//! * [`solve`] — scalar and Newton solvers, the steady-state solve, the stiff integrator;
//! * [`study`] — study files: raw serde structs → validated [`params::Plant`];
//! * [`params`] — validated SI parameters.

#![warn(missing_docs)]

pub mod calibrate;
pub mod cli;
pub mod design;
pub mod dynamics;
pub mod emissions;
pub mod evaluate;
pub mod model;
pub mod optimise;
pub mod params;
pub mod particulars;
pub mod plant;
pub mod profile;
pub mod report;
pub mod solve;
pub mod speed_power;
pub mod study;
pub mod sweep;
pub mod transient;
pub mod units;
