//! airlube — early-phase trade studies of ship air lubrication systems (ALS) fed from the main
//! engine's turbocharger.
//!
//! The physics follows the project's specification `docs/MODEL.md` (derived from "Assessment of
//! Propulsion System Integration via Process Modeling"); "MODEL.md §x" and the paper's equation
//! numbers (Pn) in doc comments refer to it.
//! Modules, roughly bottom up (docs/MODEL.md sections in brackets):
//! * [`units`] — unit conversions at the file boundary;
//! * [`model`] — one module per physical component, pure functions of SI values (§1);
//! * [`params`] — validated SI parameters of the plant;
//! * [`plant`] — the assembled plant: the one set of balance equations (rates) used by both
//!   solvers (§1.12);
//! * [`dynamics`] — the state vector of the transient model and its right-hand side (§1.11);
//! * [`solve`] — scalar and Newton solvers, the steady-state solve, the stiff integrator;
//! * [`study`] — study files: raw serde structs → validated [`params::Plant`], `--set`
//!   overrides (§3);
//! * [`profile`] — voyage profiles (§4.4);
//! * [`design`] — a point of the design space and the plant it makes;
//! * [`evaluate`] — a design over a profile (§4.4);
//! * [`transient`] — transient scenarios as constraint checks (§4.5);
//! * [`emissions`] — CO₂, the IMO CII and the EU ETS over a profile;
//! * [`speed_power`] — resistance breakdowns and speed–power tables (§1.4);
//! * [`optimise`] — the design optimisation with its transient gate and limit prices;
//! * [`sweep`] — design and uncertainty sweeps, shards and their merge;
//! * [`calibrate`] — the engine fitted to a shop-test table, the pitch to a design point (§1.13);
//! * [`particulars`] — a complete study from a ship's principal particulars;
//! * [`report`] — output folders, tables, figures and reports;
//! * [`cli`] — the command line.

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
