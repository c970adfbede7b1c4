//! airlube — early-phase trade studies of ship air lubrication systems (ALS) fed from the main
//! engine's turbocharger.
//!
//! The physics follows the project's specification `docs/MODEL.md` (derived from "Assessment of
//! Propulsion System Integration via Process Modeling"); "MODEL.md §x" and the paper's equation
//! numbers (Pn) in doc comments refer to it.
//! Modules, in layers bottom up (ARCHITECTURE.md: a module uses only lower layers; docs/MODEL.md
//! sections in brackets):
//! * 0 — [`units`] (conversions at the file boundary), [`solve`] (pure numerics: scalar roots,
//!   damped Newton, the stiff integrator), [`cii`] (the IMO CII data of the resolutions),
//!   [`fueleu`] (FuelEU Maritime limits, Annex II factors, balance and penalty), [`work`] (the
//!   work budget of one run) and [`outdir`] (the transactional output folder: claim, atomic
//!   writes, publish);
//! * 1 — [`params`] (validated SI parameter types with their declared ranges) and [`eexi`] (the
//!   IMO EEDI/EEXI data and attained index, which use the ship types of `cii`);
//! * 2 — [`model`]: one module per physical component, pure functions of SI values (§1);
//! * 3 — [`plant`]: the assembled plant, the one set of balance equations (§1.12), its dynamics
//!   (§1.11) and its steady solve with the point record and limits (§1.12, §4.1, §4.3);
//! * 4 — [`study`]: study files, raw serde structs → validated `params::Plant`, `--set`
//!   overrides (§3);
//! * 5 — [`profile`] (voyage profiles, §4.4), [`design`] (a point of the design space and the
//!   plant it makes), [`transient`] (transient scenarios as constraint checks, §4.5);
//! * 6 — [`evaluate`]: a design over a profile (§4.4);
//! * 7 — [`emissions`] (CO₂, CII and EU ETS over a profile), [`optimise`] (the design
//!   optimisation with its transient gate and limit prices), [`regulation`] (the regulatory
//!   credit of a design: EEXI/EEDI P_eff, CII path 2026–2030, FuelEU Maritime);
//! * 8 — [`report`]: tables, figures and reports;
//! * 9 — [`speed_power`] (resistance breakdowns and speed–power tables, §1.4), [`sweep`] (design
//!   and uncertainty sweeps, shards and their merge), [`calibrate`] (the engine fitted to a
//!   shop-test table, the pitch to a design point, §1.13), [`particulars`] (a complete study from
//!   a ship's principal particulars);
//! * 10 — [`cli`]: the command line.

#![warn(missing_docs)]
// A failure is an error value, never a panic: no `unwrap`/`expect` outside tests (clippy.toml
// allows them in `#[cfg(test)]` code). A match on one of the crate's enums names every variant
// (no `_ =>`), so a new variant is handled wherever the enum is matched; the few wildcard arms
// left are on other crates' enums and say so.
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::wildcard_enum_match_arm
)]

pub mod calibrate;
pub mod cii;
pub mod cli;
pub mod design;
pub mod eexi;
pub mod emissions;
pub mod evaluate;
pub mod fueleu;
pub mod model;
pub mod optimise;
pub mod outdir;
pub mod params;
pub mod particulars;
pub mod plant;
pub mod profile;
pub mod regulation;
pub mod report;
pub mod solve;
pub mod speed_power;
pub mod study;
pub mod sweep;
pub mod transient;
pub mod units;
pub mod work;
