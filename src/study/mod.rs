//! Study files: the reference vessel data sheet of MODEL.md §3 (regrouped, units in the key names),
//! the optimiser's design space, economics and settings, and the transient scenarios of
//! MODEL.md §4.5.
//!
//! Two phases, ripgrep-style: the TOML text is deserialized into raw serde structs that mirror the
//! file (`raw.rs`, unknown keys refused, every value with its byte span), then validated once into
//! SI parameters (`validate.rs`) — a [`Study`] holding the [`Plant`] the physics sees. Every
//! refusal is an [`InputError`] naming file, line, key, value and the allowed range.
//!
//! Conversions at this boundary (MODEL.md §0.1): rpm → rev/s (÷ 60), kW → W (× 1e3),
//! bar → Pa (× 1e5), MJ/kg → J/kg (× 1e6), g/kWh → kg/J (÷ 3.6e9), kn → m/s (× 1852/3600),
//! USD/kW → USD/W (÷ 1e3). Prices stay in USD and fuel masses in t.

mod condition;
mod holtrop_mennen;
pub mod input;
pub mod overrides;
pub mod plausibility;
pub mod ranges;
mod raw;
mod regulation;
pub mod uncertainty;
mod validate;
mod variables;

use std::path::{Path, PathBuf};

pub use input::InputError;
pub(crate) use variables::for_each_design_variable;

use serde::Serialize;

use crate::model::assist::AssistLaw;
use crate::model::blower::AirSupply;
pub use crate::model::control::ControlMode;
use crate::params::Plant;

/// How the ALS is run in a bin (MODEL.md §4.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Policy {
    /// Reference policy: ALS at β = β_lim, ON iff that point is feasible and saves fuel.
    #[serde(rename = "reference")]
    Reference,
    /// Richer policy: the largest feasible β ≤ β_lim per bin (bounded 1-D search), ON iff it saves.
    #[serde(rename = "best-bleed")]
    BestBleed,
}

impl Policy {
    /// The label used in every output.
    pub fn label(self) -> &'static str {
        match self {
            Policy::Reference => "reference",
            Policy::BestBleed => "best-bleed",
        }
    }
}

/// A validated study: the plant at the design start point, the design space around it, the
/// economics and settings of the optimiser, the operating profile to evaluate and the transient
/// scenarios (MODEL.md §3, §4.4, §4.5).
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
    /// Prices and cost model of the economic objective (`[economics]`).
    pub economics: Economics,
    /// Objective, operating policy and search budgets of the optimiser (`[optimiser]`).
    pub optimiser: OptimiserSettings,
    /// Ship type, size, year and carbon price of the emissions and regulation report
    /// (`[regulation]`, optional; [`crate::emissions`]).
    pub regulation: Option<Regulation>,
    /// Transient scenarios (MODEL.md §4.5), in file order.
    pub scenarios: Vec<Scenario>,
    /// The uncertain inputs and their samples (`[uncertainty]`, MODEL.md §7.4; optional).
    pub uncertainty: Option<uncertainty::Uncertainty>,
}

impl Study {
    /// What the study accepts but a user must know, one line each (MODEL.md §7.1): every
    /// particular of a Holtrop–Mennen condition outside the method's statistical data, as
    /// `condition ballast: Holtrop–Mennen outside its data: B/T = 5.680, the method's data 2.1–4`.
    /// Printed once by every command that reads the study, and listed by the reports under
    /// "outside the method's data".
    pub fn warnings(&self) -> Vec<String> {
        self.plant
            .conditions
            .iter()
            .flat_map(|c| {
                crate::model::hull::outside_method_data(c)
                    .into_iter()
                    .map(move |o| format!("condition {}: {o}", c.name))
            })
            .collect()
    }
}

/// Generates [`DesignSpace`] from the declarations of [`for_each_design_variable!`]: a
/// [`DesignVar`] per continuous variable, the assist-law choice after the required ones.
macro_rules! design_space {
    (
        required: [$({
            raw: $raw:ident,
            space: $space:ident,
            space_doc: $space_doc:literal,
            $($rest:tt)*
        })*]
        optional: [$({
            raw: $optional_raw:ident,
            default: $default:expr,
            space: $optional:ident,
            space_doc: $optional_doc:literal,
            $($more:tt)*
        })*]
    ) => {
        /// The optimiser's design variables (MODEL.md §3, "Design variables of the optimiser and
        /// bounds"). The plant of a [`Study`] is built with their `start` values.
        #[derive(Debug, Clone, PartialEq)]
        pub struct DesignSpace {
            $(
                #[doc = $space_doc]
                pub $space: DesignVar,
            )*
            /// Assist law (MODEL.md §1.9.4).
            pub assist_law: LawChoice,
            $(
                #[doc = $optional_doc]
                pub $optional: DesignVar,
            )*
            /// Air supplies (MODEL.md §7.2, §7.3); bleed only when the study does not declare it.
            pub air_supply: SupplyChoice,
            /// Bounds of the controller gains the optimiser may retune, in
            /// [`crate::params::gains::GAINS`] order (start: the `[controllers]` value); `None`
            /// keeps that gain at its `[controllers]` value.
            pub gains: [Option<DesignVar>; 4],
        }
    };
}

for_each_design_variable!(design_space);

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

/// The discrete design variable "air supply" (MODEL.md §7.2, §7.3).
#[derive(Debug, Clone, PartialEq)]
pub struct SupplyChoice {
    /// Supply of the start design; one of `choices`.
    pub start: AirSupply,
    /// Supplies the optimiser searches (non-empty, no repeats, in file order).
    pub choices: Vec<AirSupply>,
}

/// The fuel of the main engine and the gensets.
#[derive(Debug, Clone, PartialEq)]
pub struct Fuel {
    /// Fuel name, e.g. `MDO`.
    pub name: String,
    /// CO₂ emitted per mass of fuel burnt C_F [t CO₂/t fuel = kg/kg].
    pub carbon_factor: f64,
}

/// The ship's data for the IMO CII and the EU ETS (`[regulation]`; [`crate::emissions`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Regulation {
    /// CII ship type (MEPC.353(78), Table 1).
    pub ship_type: crate::cii::ShipType,
    /// Deadweight DWT \[t\], in [1000, 500000]: the CII capacity (MEPC.352(78), §4.2).
    pub deadweight_t: f64,
    /// Year of the CII rating, in [2023, 2030] (the years of MEPC.338(76) and MEPC.400(83));
    /// also the first year of the economic life for the FuelEU penalty avoided.
    pub cii_year: u16,
    /// EU ETS allowance price [USD/t CO₂], in [0, 1000].
    pub carbon_price_per_t_co2: f64,
    /// Share of the ship's CO₂ under the EU ETS [-], in [0, 1]: the voyage coverage (1 within
    /// the EU, 0.5 into or out of it) × the phase-in of the year (0.4 for 2024, 0.7 for 2025,
    /// 1 from 2026).
    pub ets_share: f64,
    /// The study condition of the EEXI/EEDI reference point, the capacity (fully loaded)
    /// condition (`eexi_condition`; default the condition of deepest draft).
    pub eexi_condition: String,
    /// The FuelEU Maritime fuel of Annex II (`fueleu_fuel`; default the one `[fuel] name`
    /// names, [`crate::fueleu::Fuel::from_fuel_name`]); `None` when neither names one: no
    /// FuelEU balance is computed.
    pub fueleu_fuel: Option<crate::fueleu::Fuel>,
    /// Share of the energy used in the scope of FuelEU Maritime [-], in [0, 1]
    /// (`fueleu_energy_share`; Article 2(1): all of it on voyages between EU ports and at berth,
    /// half on voyages into or out of the EU; default `ets_share`, which from 2026, with the ETS
    /// phase-in at 100 %, is the same voyage coverage).
    pub fueleu_energy_share: f64,
    /// Exchange rate [USD/EUR], in [0.5, 2] (`usd_per_eur`, default 1.10): the FuelEU penalty is
    /// in EUR, every other price in USD.
    pub usd_per_eur: f64,
    /// Whether the NPV includes the FuelEU penalty the ALS avoids (`fueleu_penalty_in_npv`,
    /// default false).
    pub fueleu_penalty_in_npv: bool,
}

/// The economic model of the optimiser (`[economics]`): capital cost of the installation, and the
/// value of the fuel it saves over its life. Prices in USD, fuel masses in t, SI otherwise.
#[derive(Debug, Clone, PartialEq)]
pub struct Economics {
    /// Fuel price [USD/t], in [100, 5000] (bunker prices have stayed within 150–1500).
    pub fuel_price_per_t: f64,
    /// Fixed capital cost of injectors, valve, controls and installation \[USD\], in [0, 1e8].
    pub fixed_cost: f64,
    /// Installed pipe cost per metre of pipe, c(d) = c₀ + c₁ d + c₂ d² with d in m: the
    /// coefficients [c₀ USD/m in [0, 1e5], c₁ USD/m² in [0, 1e6], c₂ USD/m³ in [0, 1e6]].
    pub pipe_cost_per_m: [f64; 3],
    /// Cost of assist motor and converter per W of rating [USD/W] (the file's USD/kW, in
    /// [0, 10000], ÷ 1e3).
    pub assist_cost_per_w: f64,
    /// Discount rate r per year [-], in [0, 0.3].
    pub discount_rate: f64,
    /// Economic life n \[yr\], a whole number in [1, 60].
    pub life_yr: f64,
    /// Present value over the life of the FuelEU Maritime penalty that one tonne per year of
    /// fuel saved avoids, u [USD per t/yr]: 0 unless `[regulation] fueleu_penalty_in_npv`
    /// (then `crate::study` sets it from the penalty of each year of the life, starting in
    /// `cii_year`, Annex IV of Regulation (EU) 2023/1805). It adds u ΔF to the NPV.
    pub penalty_avoided_pv_per_t: f64,
}

impl Economics {
    /// Capital cost \[USD\] of a design with pipe length L = `pipe_length_m` \[m\], pipe diameter
    /// d = `d_pipe_m` \[m\] and assist rating W = `assist_rating_w` \[W\]:
    /// C = C_fixed + L (c₀ + c₁ d + c₂ d²) + c_as W.
    pub fn capital_cost(&self, pipe_length_m: f64, d_pipe_m: f64, assist_rating_w: f64) -> f64 {
        let [c0, c1, c2] = self.pipe_cost_per_m;
        let pipe_per_m = c0 + d_pipe_m * (c1 + d_pipe_m * c2);
        self.fixed_cost + pipe_length_m * pipe_per_m + self.assist_cost_per_w * assist_rating_w
    }

    /// Annuity (present-value) factor \[yr\] of a saving paid at the end of each year of the life n
    /// at the discount rate r: a = Σ_{y=1..n} (1 + r)^−y = (1 − (1 + r)^−n) / r, and a = n for
    /// r = 0. Evaluated as −expm1(−n ln(1 + r)) / r, accurate for small r.
    pub fn annuity_factor(&self) -> f64 {
        let r = self.discount_rate;
        if r == 0.0 {
            self.life_yr
        } else {
            -(-self.life_yr * r.ln_1p()).exp_m1() / r
        }
    }

    /// Net present value \[USD\] of a design of capital cost C = `capital` \[USD\] that saves
    /// ΔF = `fuel_saved_t_per_yr` [t/yr] of fuel: NPV = −C + p_F ΔF a (+ u ΔF with the FuelEU
    /// penalty avoided, [`Economics::penalty_avoided_pv_per_t`]), with the fuel price p_F and
    /// the [`annuity factor`](Economics::annuity_factor) a.
    pub fn npv(&self, capital: f64, fuel_saved_t_per_yr: f64) -> f64 {
        let fuel = -capital + self.fuel_price_per_t * fuel_saved_t_per_yr * self.annuity_factor();
        if self.penalty_avoided_pv_per_t == 0.0 {
            fuel
        } else {
            fuel + self.penalty_avoided_pv_per_t * fuel_saved_t_per_yr
        }
    }

    /// Break-even fuel price [USD/t] of a design of capital cost C = `capital` \[USD\] that saves
    /// ΔF = `fuel_saved_t_per_yr` [t/yr]: the p_F at which NPV = 0, p* = C / (ΔF a) (from
    /// [`Economics::npv`]); `None` when the design saves no fuel (no price makes it pay).
    /// With the FuelEU penalty avoided u ΔF in the NPV, p* = max(0, C − u ΔF) / (ΔF a).
    pub fn break_even_fuel_price(&self, capital: f64, fuel_saved_t_per_yr: f64) -> Option<f64> {
        let per_price = fuel_saved_t_per_yr * self.annuity_factor();
        let capital = if self.penalty_avoided_pv_per_t == 0.0 {
            capital
        } else {
            (capital - self.penalty_avoided_pv_per_t * fuel_saved_t_per_yr).max(0.0)
        };
        (per_price > 0.0).then(|| capital / per_price)
    }

    /// Simple (undiscounted) payback time \[yr\] of a design of capital cost C = `capital` \[USD\]
    /// that saves ΔF = `fuel_saved_t_per_yr` [t/yr]: C / (p_F ΔF); `None` when the annual saving
    /// p_F ΔF is not positive (the design never pays back).
    /// With the FuelEU penalty avoided in the NPV, its mean u/a per year adds to p_F ΔF.
    pub fn payback_yr(&self, capital: f64, fuel_saved_t_per_yr: f64) -> Option<f64> {
        let price = if self.penalty_avoided_pv_per_t == 0.0 {
            self.fuel_price_per_t
        } else {
            self.fuel_price_per_t + self.penalty_avoided_pv_per_t / self.annuity_factor()
        };
        let annual = price * fuel_saved_t_per_yr;
        (annual > 0.0).then(|| capital / annual)
    }
}

/// What the optimiser maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Objective {
    /// Annual net fuel saving over the operating profile [t/yr].
    FuelSaving,
    /// Net present value of the installation \[USD\] ([`Economics::npv`]).
    NetPresentValue,
    /// A quantile of the annual fuel saving or of the NPV over the uncertain samples
    /// (MODEL.md §7.4: [`OptimiserSettings::quantity`], [`OptimiserSettings::quantile`]).
    Robust,
}

impl Objective {
    /// The name used in study files and outputs: `fuel`, `npv` or `robust`.
    pub fn name(self) -> &'static str {
        match self {
            Objective::FuelSaving => "fuel",
            Objective::NetPresentValue => "npv",
            Objective::Robust => "robust",
        }
    }
}

/// Default quantile of the robust objective: P10.
pub const DEFAULT_QUANTILE: f64 = 0.1;

/// Range of the robust objective's quantile: P5 to P95 (with the default 64 samples P5 still
/// rests on three samples below it).
pub const QUANTILE_RANGE: (f64, f64) = (0.05, 0.95);

/// Settings of the optimiser (`[optimiser]`): objective, operating policy of the profile
/// evaluation, random seed and the budgets of the search methods.
///
/// Besides each count's own range, the worst-case design evaluations of one assist law's search,
/// particles × (iterations + 1) + 6 × nelder_mead_iterations + 15 × surrogate_iterations, must
/// not exceed 12,000: at about 5 ms per design over the shipped 19-bin profile on 2 cores, the
/// worst allowed study searches two laws in about 2 minutes, and its design maps (at most
/// 6 × 40² designs) take under one more.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimiserSettings {
    /// What the optimiser maximises.
    pub objective: Objective,
    /// Operating policy of the profile evaluation (MODEL.md §4.4).
    pub policy: Policy,
    /// Seed of the random numbers of the search methods; the search is deterministic for a given
    /// seed. At most 10¹⁵, so that the file's number is exact.
    pub seed: u64,
    /// Particles of the particle swarm, in [4, 200].
    pub particles: usize,
    /// Generations of the particle swarm, in [1, 500].
    pub iterations: usize,
    /// Iterations of the Nelder–Mead polish, in [0, 2000] (0: no polish).
    pub nelder_mead_iterations: usize,
    /// Iterations of the surrogate trust-region refinement, in [0, 500] (0: none).
    pub surrogate_iterations: usize,
    /// Grid points per axis of the design maps, in [3, 40].
    pub map_points: usize,
    /// Candidate controller-gain sets of the control co-design besides the study's own, in
    /// [0, 64] (default 16; unused when no gain is free in `[design]`).
    pub gain_candidates: usize,
    /// The quantity whose quantile the robust objective maximises: [`Objective::FuelSaving`]
    /// or [`Objective::NetPresentValue`] (`quantity = "fuel" | "npv"`, default fuel).
    pub quantity: Objective,
    /// The quantile of the robust objective, in [`QUANTILE_RANGE`] (default
    /// [`DEFAULT_QUANTILE`]).
    pub quantile: f64,
}

impl OptimiserSettings {
    /// The nominal objective: the objective itself, or for [`Objective::Robust`] its quantity
    /// at the nominal inputs (what the design maps, the sensitivity and the limit prices show).
    pub fn nominal_objective(&self) -> Objective {
        match self.objective {
            Objective::Robust => self.quantity,
            o @ Objective::FuelSaving | o @ Objective::NetPresentValue => o,
        }
    }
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
    /// Switch-on time t_on \[s\].
    pub t_on: f64,
    /// Switch-off time t_off \[s\]; `Some` exactly for [`ScenarioKind::SwitchOff`].
    pub t_off: Option<f64>,
    /// End of the run \[s\].
    pub t_end: f64,
}

/// Most loading conditions (`[condition.<name>]`) of a study: every condition is fitted
/// (MODEL.md §1.4.2) and every profile bin refers to one; real studies have two or three.
pub const MAX_CONDITIONS: usize = 16;

/// Largest optimiser seed, in `[optimiser] seed` and `--seed`: below 2⁵³, so every accepted
/// seed is exact as a TOML number and in JSON outputs.
pub const MAX_SEED: u64 = 1_000_000_000_000_000;

/// Most transient scenarios (`[[scenario]]`) of a study: `simulate --all` runs each (up to one
/// simulated day each), so 64 keeps the worst study within hours, the shipped one has six.
pub const MAX_SCENARIOS: usize = 64;

/// The count limits of a study file, checked on the parsed TOML before deserializing.
const COUNT_LIMITS: [input::CountLimit<'static>; 3] = [
    input::CountLimit {
        key: "condition",
        max: MAX_CONDITIONS,
        what: "loading conditions",
        why: "each is fitted and evaluated; real studies have two or three",
    },
    input::CountLimit {
        key: "scenario",
        max: MAX_SCENARIOS,
        what: "transient scenarios",
        why: "each runs up to one simulated day",
    },
    input::CountLimit {
        key: "design.assist_law.choices",
        max: 3,
        what: "assist laws",
        why: "there are three: none, droop, astatic",
    },
];

/// Reads and validates the study file `path`.
///
/// Errors: the file is missing, unreadable, not a regular file (a directory, FIFO, socket or
/// device is refused without being opened) or larger than [`input::MAX_STUDY_BYTES`] (16 MiB),
/// not UTF-8, not TOML, has unknown or missing keys or values of the wrong type, or a value
/// outside its physical range (see [`parse`]).
pub fn load(path: &Path) -> Result<Study, InputError> {
    let text = input::read_text(path, "study file", input::MAX_STUDY_BYTES)?;
    parse(&text, path)
}

/// [`load`] with the command line's `--set` overrides applied to the text before it is validated
/// ([`overrides`]); error lines are those of the file (`None` on a line an override added).
pub fn load_with(path: &Path, changes: &[overrides::Override]) -> Result<Study, InputError> {
    let text = input::read_text(path, "study file", input::MAX_STUDY_BYTES)?;
    if changes.is_empty() {
        return parse(&text, path);
    }
    let (text, added) = overrides::apply(&text, path, changes)?;
    parse(&text, path).map_err(|mut e| {
        e.line = e.line.and_then(|l| overrides::shift_line(l, &added));
        e
    })
}

/// Validates the study `text`; `path` names it in errors and is the base of the relative
/// `profile` path (MODEL.md §3 data, §4.4 profile, §4.5 scenarios).
///
/// Before the raw structs are built, at most [`MAX_CONDITIONS`] loading conditions and
/// [`MAX_SCENARIOS`] scenarios are allowed; then every numeric key must lie in its physical range
/// (each key's range is printed when it is refused), the study name must be an identifier
/// `[A-Za-z0-9_-]{1,64}` (it names the default report folder `reports/<name>`), and the optimiser
/// budgets must fit the combined budget of [`OptimiserSettings`].
pub fn parse(text: &str, path: &Path) -> Result<Study, InputError> {
    parse_as(text, path, true)
}

/// [`parse`] of the study of one uncertain sample: its `[uncertainty]` table is not validated
/// again (its values were) and the study has none.
fn parse_sample(text: &str, path: &Path) -> Result<Study, InputError> {
    parse_as(text, path, false)
}

/// [`parse`], with the `[uncertainty]` declarations validated (`declarations`) or left out.
fn parse_as(text: &str, path: &Path, declarations: bool) -> Result<Study, InputError> {
    let mut raw: raw::RawStudy = input::deserialize(
        text,
        path,
        &format!("study file with the tables {}", raw::TABLES),
        &COUNT_LIMITS,
    )?;
    let c = input::Checker::new(path, text);
    let declared = raw.uncertainty.take();
    let objective_span = raw.optimiser.objective.span();
    let mut study = validate::study(raw, &c, path)?;
    if !declarations {
        return Ok(study);
    }
    if let Some(u) = &declared {
        let table = c.table("uncertainty");
        study.uncertainty = Some(uncertainty::uncertainty(
            u.get_ref(),
            u.span(),
            &table,
            text,
            path,
            &study,
        )?);
    }
    if study.optimiser.objective == Objective::Robust && study.uncertainty.is_none() {
        return Err(c.table("optimiser").error_at(
            "objective",
            objective_span,
            "\"fuel\" or \"npv\": the robust objective needs an [uncertainty] table",
        ));
    }
    Ok(study)
}
