//! Phase one of a study file: serde structs that mirror the TOML layout key for key (MODEL.md §3,
//! regrouped). Unknown keys are refused everywhere; every leaf keeps its byte span so that
//! validation (phase two, `validate.rs`) can report the line of a value it refuses. Values are in
//! the units of their key names, not yet SI.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

use super::variables::for_each_design_variable;

/// A number with its span in the file.
pub(super) type Num = Spanned<f64>;
/// A string with its span in the file.
pub(super) type Text = Spanned<String>;

/// The whole study file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawStudy {
    pub study: RawHeader,
    pub environment: RawEnvironment,
    pub hull: RawHull,
    pub condition: Spanned<BTreeMap<Text, RawCondition>>,
    pub als_drag: RawAlsDrag,
    pub propeller: RawPropeller,
    pub engine: RawEngine,
    pub air_distribution: RawAirDistribution,
    pub assist: RawAssist,
    #[serde(default)]
    pub blower: Option<RawBlower>,
    pub controllers: RawControllers,
    pub limits: RawLimits,
    pub fuel: RawFuel,
    pub design: RawDesign,
    pub economics: RawEconomics,
    pub optimiser: RawOptimiser,
    #[serde(default)]
    pub regulation: Option<RawRegulation>,
    #[serde(default)]
    pub scenario: Vec<RawScenario>,
    #[serde(default)]
    pub uncertainty: Option<Spanned<RawUncertainty>>,
}

/// The top-level table names, for messages.
pub(super) const TABLES: &str = "study, environment, hull, condition, als_drag, propeller, \
    engine, air_distribution, assist, blower, controllers, limits, fuel, design, economics, optimiser, \
    regulation, scenario, uncertainty";

/// `[study]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawHeader {
    pub name: Text,
    #[serde(default)]
    pub description: Option<Text>,
    #[serde(default)]
    pub profile: Option<Text>,
}

/// `[environment]` (MODEL.md §1.1).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawEnvironment {
    pub ambient_pressure_pa: Num,
    pub ambient_temperature_k: Num,
    pub sea_water_temperature_k: Num,
    pub gravity_m_per_s2: Num,
    pub sea_water_density_kg_per_m3: Num,
    pub sea_water_viscosity_m2_per_s: Num,
    pub air_density_kg_per_m3: Num,
}

/// `[hull]` (MODEL.md §1.4.1).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawHull {
    pub length_pp_m: Num,
    pub beam_m: Num,
    pub correlation_allowance: Num,
    pub froude_ref: Num,
    pub wind_drag_coefficient: Num,
    pub added_mass_fraction: Num,
}

/// `[condition.<name>]` (MODEL.md §3, `_laden` / `_ballast` keys; §1.4 resistance methods).
///
/// `method` (default `"regression"`) picks the resistance method; which of the optional keys are
/// required depends on it (checked in `validate.rs`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCondition {
    #[serde(default)]
    pub method: Option<Text>,
    #[serde(default)]
    pub draft_m: Option<Num>,
    #[serde(default)]
    pub block_coefficient: Option<Num>,
    #[serde(default)]
    pub form_factor: Option<Num>,
    #[serde(default)]
    pub wave_coefficient_ref: Option<Num>,
    pub transverse_area_m2: Num,
    #[serde(default)]
    pub wake_fraction: Option<Num>,
    #[serde(default)]
    pub thrust_deduction: Option<Num>,
    #[serde(default)]
    pub relative_rotative_efficiency: Option<Num>,
    #[serde(default)]
    pub sea_margin: Option<Num>,
    #[serde(default)]
    pub holtrop_mennen: Option<Spanned<RawHoltropMennen>>,
    #[serde(default)]
    pub table: Option<Spanned<RawResistanceTable>>,
}

/// `[condition.<name>.holtrop_mennen]`: principal particulars for Holtrop–Mennen (MODEL.md
/// §1.4.4); the breadth is `[hull] beam_m`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawHoltropMennen {
    pub variant: Text,
    pub length_wl_m: Num,
    pub draft_fore_m: Num,
    pub draft_aft_m: Num,
    pub displacement_m3: Num,
    pub lcb_percent_lwl: Num,
    pub midship_coefficient: Num,
    pub waterplane_coefficient: Num,
    pub bulb_area_m2: Num,
    pub bulb_centre_height_m: Num,
    pub transom_area_m2: Num,
    pub appendage_area_m2: Num,
    pub appendage_form_factor: Num,
    pub stern_coefficient: Num,
    #[serde(default)]
    pub wetted_surface_m2: Option<Num>,
    #[serde(default)]
    pub half_entrance_angle_deg: Option<Num>,
    pub service_speed_kn: Num,
    pub min_speed_kn: Num,
    pub max_speed_kn: Num,
}

/// `[condition.<name>.table]`: a speed–resistance (or effective power) table from model tests or
/// sea trials (MODEL.md §1.4.5); exactly one of `resistance_kn` and `effective_power_kw`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawResistanceTable {
    pub speed_kn: Spanned<Vec<Num>>,
    #[serde(default)]
    pub resistance_kn: Option<Spanned<Vec<Num>>>,
    #[serde(default)]
    pub effective_power_kw: Option<Spanned<Vec<Num>>>,
}

/// `[als_drag]` (MODEL.md §1.4.3).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAlsDrag {
    pub covered_area_m2: Num,
    pub max_drag_reduction: Num,
    pub saturation_thickness_m: Num,
}

/// `[propeller]` (MODEL.md §1.2, §1.5).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPropeller {
    pub diameter_m: Num,
    pub blades: Num,
    pub expanded_area_ratio: Num,
    pub pitch_ratio: Num,
    pub relative_rotative_efficiency: Num,
    pub shaft_efficiency: Num,
    pub rotating_inertia_kg_m2: Num,
}

/// `[engine]` (MODEL.md §1.7).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawEngine {
    pub cylinders: Num,
    pub bore_m: Num,
    pub stroke_m: Num,
    pub mcr_speed_rpm: Num,
    pub mcr_power_kw: Num,
    pub imep_mcr_bar: Num,
    pub fuel_lhv_mj_per_kg: Num,
    pub indicated_efficiency: Num,
    pub part_load_efficiency_curvature: Option<Num>,
    pub fmep_constant_bar: Num,
    pub fmep_speed_bar: Num,
    pub fmep_rack_bar: Num,
    pub afr_zero: Num,
    pub afr_scale: Num,
    pub min_relative_efficiency: Num,
    pub heat_loss_fraction: Num,
    pub reference_temperature_k: Num,
    pub scavenge_temperature_k: Num,
    pub scavenge_receiver_volume_m3: Num,
    pub exhaust_receiver_volume_m3: Num,
    pub cylinder_flow_area_m2: Num,
    pub turbine_flow_area_m2: Num,
    pub compressor_efficiency: Num,
    pub turbine_efficiency: Num,
    pub cooler_pressure_drop_mcr_pa: Num,
    pub turbocharger_time_constant_s: Num,
    pub max_fuel_rack: Num,
    pub nominal_air_flow_kg_per_s: Num,
}

/// `[air_distribution]` (MODEL.md §1.8); the pipe diameter is a design variable.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAirDistribution {
    pub pipe_length_m: Num,
    pub pipe_roughness_m: Num,
    pub pipe_nodes: Num,
    pub valve_discharge_coefficient: Num,
    pub valve_discharge_slope: Num,
    pub valve_time_constant_s: Num,
    pub injector_effective_area_m2: Num,
}

/// `[assist]` (MODEL.md §1.9.4, §1.10); rating and droop gain are design variables.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAssist {
    pub motor_efficiency: Num,
    pub genset_sfoc_g_per_kwh: Num,
    pub astatic_kp_w_per_pa: Num,
    pub astatic_ki_w_per_pa_s: Num,
}

/// `[blower]` (optional, MODEL.md §7.2): each key defaults to its §7.2 value when absent; flow
/// and rating are design variables.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawBlower {
    #[serde(default)]
    pub isentropic_efficiency: Option<Num>,
    #[serde(default)]
    pub motor_efficiency: Option<Num>,
    #[serde(default)]
    pub max_pressure_ratio: Option<Num>,
    #[serde(default)]
    pub lag_time_constant_s: Option<Num>,
    #[serde(default)]
    pub cost_usd_per_kw: Option<Num>,
}

/// `[controllers]` (MODEL.md §1.9).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawControllers {
    pub governor_kp: Num,
    pub governor_ki_per_s: Num,
    pub governor_kd_s: Num,
    pub derivative_filter_s: Num,
    pub anti_windup_s: Num,
    pub valve_kp: Num,
    pub valve_ki_per_s: Num,
    pub speed_kp: Num,
    pub speed_ki_per_s: Num,
    pub min_speed_rpm: Num,
    pub max_speed_rpm: Num,
    pub scavenge_limiter: bool,
}

/// `[limits]` (MODEL.md §4.3, §4.5); the bleed limit is a design variable.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLimits {
    pub min_afr: Num,
    pub max_exhaust_temperature_k: Num,
    pub max_scavenge_deficit_pa: Num,
    pub max_pipe_velocity_m_per_s: Num,
    pub max_advance_ratio: Num,
    pub min_afr_transient: Num,
    pub max_scavenge_dip_transient_pa: Num,
    pub max_speed_deviation_transient: Num,
    pub max_settling_time_s: Num,
    #[serde(default)]
    pub design_margin: Option<BTreeMap<Text, Num>>,
}

/// `[fuel]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFuel {
    pub name: Text,
    pub carbon_factor_t_co2_per_t: Num,
}

/// `[regulation]` (optional): ship type, deadweight, CII year, EU ETS data, and the EEXI
/// condition and FuelEU Maritime data (optional keys).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRegulation {
    pub ship_type: Text,
    pub deadweight_t: Num,
    pub cii_year: Num,
    pub carbon_price_usd_per_t_co2: Num,
    pub ets_share: Num,
    pub eexi_condition: Option<Text>,
    pub fueleu_fuel: Option<Text>,
    pub fueleu_energy_share: Option<Num>,
    pub usd_per_eur: Option<Num>,
    pub fueleu_penalty_in_npv: Option<bool>,
}

/// Generates [`RawDesign`] from the declarations of [`for_each_design_variable!`]: a required
/// `RawVar` per required variable, then `assist_law`, then an `Option<RawVar>` per optional
/// variable, under the variables' study keys, in the file's key order.
macro_rules! raw_design {
    (
        required: [$({ raw: $raw:ident, $($rest:tt)* })*]
        optional: [$({ raw: $optional:ident, $($more:tt)* })*]
    ) => {
        /// `[design]`: the optimiser variables.
        #[derive(Debug, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(super) struct RawDesign {
            $(pub $raw: RawVar,)*
            pub assist_law: RawLaw,
            $(
                #[serde(default)]
                pub $optional: Option<RawVar>,
            )*
            #[serde(default)]
            pub air_supply: Option<RawLaw>,
            pub speed_kp: Option<RawGainRange>,
            pub speed_ki_per_s: Option<RawGainRange>,
            pub valve_kp: Option<RawGainRange>,
            pub valve_ki_per_s: Option<RawGainRange>,
        }
    };
}

for_each_design_variable!(raw_design);

/// Bounds `{ min, max }` of a retunable controller gain (its start is the `[controllers]` value).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGainRange {
    pub min: Num,
    pub max: Num,
}

/// One continuous design variable `{ start, min, max, fixed }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawVar {
    pub start: Num,
    pub min: Num,
    pub max: Num,
    #[serde(default)]
    pub fixed: bool,
}

/// A discrete design variable `{ start, choices }`: `assist_law`, `air_supply`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLaw {
    pub start: Text,
    pub choices: Spanned<Vec<Text>>,
}

/// `[economics]`: the economic objective of the optimiser, prices in USD.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawEconomics {
    pub fuel_price_usd_per_t: Num,
    pub fixed_cost_usd: Num,
    pub pipe_cost_usd_per_m: RawPipeCost,
    pub assist_cost_usd_per_kw: Num,
    pub discount_rate: Num,
    pub life_yr: Num,
}

/// The installed pipe cost per metre of pipe
/// `pipe_cost_usd_per_m = { constant, per_m_diameter, per_m2_diameter }`, a quadratic in the
/// pipe diameter in m.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPipeCost {
    pub constant: Num,
    pub per_m_diameter: Num,
    pub per_m2_diameter: Num,
}

/// `[optimiser]`: objective, operating policy and the budgets of the search methods.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOptimiser {
    pub objective: Text,
    pub policy: Text,
    pub seed: Num,
    pub particles: Num,
    pub iterations: Num,
    pub nelder_mead_iterations: Num,
    pub surrogate_iterations: Num,
    pub map_points: Num,
    pub gain_candidates: Option<Num>,
    #[serde(default)]
    pub quantity: Option<Text>,
    #[serde(default)]
    pub quantile: Option<Num>,
}

/// `[uncertainty]` (MODEL.md §7.4): the number of samples and the uncertain inputs.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawUncertainty {
    #[serde(default)]
    pub samples: Option<Num>,
    #[serde(default)]
    pub input: Vec<RawUncertainInput>,
}

/// One `[[uncertainty.input]]`: a named study key and its distribution (file unit).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawUncertainInput {
    pub name: Text,
    pub key: Text,
    pub distribution: Text,
    #[serde(default)]
    pub lo: Option<Num>,
    #[serde(default)]
    pub mode: Option<Num>,
    #[serde(default)]
    pub hi: Option<Num>,
    #[serde(default)]
    pub mean: Option<Num>,
    #[serde(default)]
    pub sd: Option<Num>,
}

/// One `[[scenario]]` (MODEL.md §4.5).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    pub name: Text,
    pub kind: Text,
    pub mode: Text,
    pub assist: Text,
    pub condition: Text,
    pub speed_kn: Num,
    pub bleed_fraction: Num,
    pub t_on_s: Num,
    #[serde(default)]
    pub t_off_s: Option<Num>,
    pub t_end_s: Num,
}
