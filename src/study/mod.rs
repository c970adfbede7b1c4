//! Study files: the reference vessel data sheet of MODEL.md §3 (regrouped, units in the key names),
//! the optimiser's design space and the transient scenarios of MODEL.md §4.5.
//!
//! Two phases, ripgrep-style: the TOML text is deserialized into raw serde structs that mirror the
//! file (`raw.rs`, unknown keys refused, every value with its byte span), then validated once into
//! SI parameters (`validate.rs`) — a [`Study`] holding the [`Plant`] the physics sees. Every
//! refusal is an [`InputError`] naming file, line, key, value and the allowed range.
//!
//! Conversions at this boundary (MODEL.md §0.1): rpm → rev/s (÷ 60), kW → W (× 1e3),
//! bar → Pa (× 1e5), MJ/kg → J/kg (× 1e6), g/kWh → kg/J (÷ 3.6e9), kn → m/s (× 1852/3600).

pub mod input;
mod raw;
mod validate;

use std::path::{Path, PathBuf};

pub use input::InputError;

use crate::model::assist::AssistLaw;
pub use crate::model::control::ControlMode;
use crate::params::Plant;

/// A validated study: the plant at the design start point, the design space around it, the
/// operating profile to evaluate and the transient scenarios (MODEL.md §3, §4.4, §4.5).
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// Study name (`[study] name`).
    pub name: String,
    /// The study file, as given to [`load`] or [`parse`].
    pub path: PathBuf,
    /// Free-text description (`[study] description`, empty if absent).
    pub description: String,
    /// The plant, SI (MODEL.md §3), built with the `start` values of the design variables; the
    /// resistance regression k of every loading condition is fitted (MODEL.md §1.4.2).
    pub plant: Plant,
    /// The optimiser's design variables.
    pub design: DesignSpace,
    /// Operating profile file (MODEL.md §4.4), resolved against the study file's directory; not
    /// opened here.
    pub profile: Option<PathBuf>,
    /// The fuel burnt by the main engine and the gensets.
    pub fuel: Fuel,
    /// Transient scenarios (MODEL.md §4.5), in file order.
    pub scenarios: Vec<Scenario>,
    /// Highest propeller advance ratio J in scope of the B-series model (MODEL.md §1.5, §4.3 item
    /// 10) [-]; to move into `params::Limits`.
    pub j_max: f64,
}

/// The optimiser's design variables (MODEL.md §3, "Design variables of the optimiser and
/// bounds"). The plant of a [`Study`] is built with their `start` values.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSpace {
    /// Pipe (and valve bore) diameter d_p [m] (MODEL.md §1.8).
    pub d_pipe: DesignVar,
    /// Bleed limit β_lim [-] (MODEL.md §4.3 item 8, §4.4).
    pub bleed_limit: DesignVar,
    /// Assist rating W_as,max [W] (MODEL.md §1.9.4).
    pub assist_rating: DesignVar,
    /// Droop gain K_d [W/Pa] (MODEL.md §1.9.4).
    pub droop_gain: DesignVar,
    /// Assist law (MODEL.md §1.9.4).
    pub assist_law: LawChoice,
}

/// A continuous design variable, SI: start value and bounds, min ≤ start ≤ max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignVar {
    /// Value used for the plant and as the optimiser's starting point.
    pub start: f64,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Pinned at `start`: the optimiser does not move it.
    pub fixed: bool,
}

/// The discrete design variable "assist law" (MODEL.md §1.9.4).
#[derive(Debug, Clone, PartialEq)]
pub struct LawChoice {
    /// Law of the start design; one of `choices`.
    pub start: AssistLaw,
    /// Laws the optimiser may choose from (non-empty, no repeats, in file order).
    pub choices: Vec<AssistLaw>,
}

/// The fuel of the main engine and the gensets.
#[derive(Debug, Clone, PartialEq)]
pub struct Fuel {
    /// Fuel name, e.g. `MDO`.
    pub name: String,
    /// CO₂ emitted per mass of fuel burnt C_F [t CO₂/t fuel = kg/kg].
    pub carbon_factor: f64,
}

/// What a transient scenario does to the ALS set point (MODEL.md §4.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScenarioKind {
    /// G_set steps 0 → β G_nom at t_on.
    SwitchOn,
    /// As [`ScenarioKind::SwitchOn`], then G_set → 0 at t_off.
    SwitchOff,
}

impl ScenarioKind {
    /// The name used in study files and outputs.
    pub fn name(self) -> &'static str {
        match self {
            ScenarioKind::SwitchOn => "switch-on",
            ScenarioKind::SwitchOff => "switch-off",
        }
    }
}

/// One transient scenario (MODEL.md §4.5), SI: it starts from the β = 0 steady state at
/// `condition` and `speed`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Unique name within the study.
    pub name: String,
    /// Switch-on, or switch-on then switch-off.
    pub kind: ScenarioKind,
    /// Constant engine speed or constant ship speed.
    pub mode: ControlMode,
    /// Assist law (droop or astatic).
    pub assist: AssistLaw,
    /// Name of a loading condition of the plant.
    pub condition: String,
    /// Initial ship speed V_s [m/s].
    pub speed: f64,
    /// Bleed fraction β of G_nom commanded at t_on [-].
    pub bleed_fraction: f64,
    /// Switch-on time t_on [s].
    pub t_on: f64,
    /// Switch-off time t_off [s]; `Some` exactly for [`ScenarioKind::SwitchOff`].
    pub t_off: Option<f64>,
    /// End of the run [s].
    pub t_end: f64,
}

/// Reads and validates the study file `path`.
///
/// Errors: the file is missing or unreadable, not UTF-8, not TOML, has unknown or missing keys or
/// values of the wrong type, or a value outside its physical range (see [`parse`]).
pub fn load(path: &Path) -> Result<Study, InputError> {
    let text = input::read_text(path, "study file")?;
    parse(&text, path)
}

/// Validates the study `text`; `path` names it in errors and is the base of the relative
/// `profile` path (MODEL.md §3 data, §4.4 profile, §4.5 scenarios).
pub fn parse(text: &str, path: &Path) -> Result<Study, InputError> {
    let raw: raw::RawStudy = input::deserialize(
        text,
        path,
        &format!("study file with the tables {}", raw::TABLES),
    )?;
    validate::study(raw, &input::Checker::new(path, text), path)
}
