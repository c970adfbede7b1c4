//! Two-stroke main engine and turbocharger parameters (MODEL.md §1.7, §3 `[engine]`), with the
//! declared range of each study key they are read from.

use super::spec::{Field, KeySpec, ParamError, Ranged, Rule, Scale};
use crate::units::{J_PER_MJ, PA_PER_BAR, S_PER_MIN, W_PER_KW};

/// Range of the number of cylinders of a two-stroke main engine (4 to 14 in production; 3 for
/// the smallest).
pub const CYLINDERS: (f64, f64) = (3.0, 14.0);
/// Allowed part-load efficiency curvature κ (`[engine] part_load_efficiency_curvature`): at 0.5
/// the indicated efficiency at the peak rack is 3 % above the MCR value and φ stays above 0.75
/// down to zero rack (§1.7.8).
pub const EFFICIENCY_CURVATURE: (f64, f64) = (0.0, 0.5);

/// `[engine] cylinders`: a whole number in [`CYLINDERS`].
pub const CYLINDER_COUNT: Rule = Rule::count(
    "cylinders",
    CYLINDERS.0,
    CYLINDERS.1,
    "number of cylinders of a two-stroke main engine",
);
/// `[engine] part_load_efficiency_curvature` (optional, 0 when absent): in
/// [`EFFICIENCY_CURVATURE`].
pub const PART_LOAD_CURVATURE: Rule = Rule::closed(
    "part_load_efficiency_curvature",
    EFFICIENCY_CURVATURE.0,
    EFFICIENCY_CURVATURE.1,
    "",
    "part-load indicated-efficiency curvature kappa (MODEL.md §1.7.8)",
);

/// Two-stroke mean-value engine with turbocharger (MODEL.md §1.7, §3 `[engine]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// Number of cylinders z_c [-].
    pub cylinders: f64,
    /// Bore \[m\].
    pub bore: f64,
    /// Stroke \[m\].
    pub stroke: f64,
    /// Speed at MCR n_MCR [rev/s].
    pub n_mcr: f64,
    /// Brake power at MCR P_MCR \[W\].
    pub p_mcr: f64,
    /// Indicated mean effective pressure at full rack IMEP_MCR \[Pa\].
    pub imep_mcr: f64,
    /// Lower heating value of the fuel LHV [J/kg].
    pub lhv: f64,
    /// Nominal indicated efficiency η_i0 [-].
    pub eta_i0: f64,
    /// Part-load efficiency curvature κ [-] of φ(F_p) (§1.7.8); 0: none.
    pub eta_curv: f64,
    /// Constant friction mean effective pressure FMEP_0 \[Pa\].
    pub fmep_0: f64,
    /// Speed-squared FMEP coefficient FMEP_n \[Pa\].
    pub fmep_n: f64,
    /// Load FMEP coefficient FMEP_F \[Pa\].
    pub fmep_f: f64,
    /// Air–fuel ratio at which combustion efficiency vanishes AFR_0 [-].
    pub afr_0: f64,
    /// Air–fuel ratio scale of the combustion efficiency AFR_s [-].
    pub afr_s: f64,
    /// Floor of the relative thermal efficiency η_c,min [-].
    pub eta_c_min: f64,
    /// Heat-loss fraction of the fuel energy ξ_w [-].
    pub xi_w: f64,
    /// Reference temperature of the cylinder energy balance T_ref \[K\].
    pub t_ref: f64,
    /// Scavenge-air temperature after the cooler T_s \[K\].
    pub t_s: f64,
    /// Scavenge receiver volume V_ar \[m³\].
    pub v_ar: f64,
    /// Exhaust receiver volume V_er \[m³\].
    pub v_er: f64,
    /// Effective flow area of the cylinders μA_e \[m²\].
    pub mu_a_e: f64,
    /// Effective flow area of the turbine μA_T \[m²\].
    pub mu_a_t: f64,
    /// Compressor isentropic efficiency η_ic [-].
    pub eta_ic: f64,
    /// Turbine isentropic efficiency η_iT [-].
    pub eta_it: f64,
    /// Charge-air cooler pressure drop at MCR flow ΔP_cool,MCR \[Pa\].
    pub dp_cool_mcr: f64,
    /// Turbocharger power lag τ_tc \[s\].
    pub tau_tc: f64,
    /// Maximum fuel-rack index F_max [-].
    pub f_max: f64,
    /// Nominal (MCR) engine air flow G_nom [kg/s]; base of the bleed fraction.
    pub g_nom: f64,
}

/// `[engine] bore_m`.
pub const BORE_M: KeySpec = KeySpec::new("bore_m", 0.2, 1.1, "m", "cylinder bore", Scale::Same);
/// `[engine] stroke_m`.
pub const STROKE_M: KeySpec = KeySpec::new("stroke_m", 0.5, 4.0, "m", "piston stroke", Scale::Same);
/// `[engine] mcr_speed_rpm`.
pub const MCR_SPEED_RPM: KeySpec = KeySpec::new(
    "mcr_speed_rpm",
    50.0,
    300.0,
    "rpm",
    "engine speed at MCR",
    Scale::Per(S_PER_MIN),
);
/// `[engine] mcr_power_kw`.
pub const MCR_POWER_KW: KeySpec = KeySpec::new(
    "mcr_power_kw",
    500.0,
    100000.0,
    "kW",
    "brake power at MCR",
    Scale::Times(W_PER_KW),
);
/// `[engine] imep_mcr_bar`.
pub const IMEP_MCR_BAR: KeySpec = KeySpec::new(
    "imep_mcr_bar",
    5.0,
    30.0,
    "bar",
    "IMEP at full rack",
    Scale::Times(PA_PER_BAR),
);
/// `[engine] fuel_lhv_mj_per_kg`.
pub const FUEL_LHV_MJ_PER_KG: KeySpec = KeySpec::new(
    "fuel_lhv_mj_per_kg",
    18.0,
    50.0,
    "MJ/kg",
    "fuel lower heating value",
    Scale::Times(J_PER_MJ),
);
/// `[engine] indicated_efficiency`.
pub const INDICATED_EFFICIENCY: KeySpec = KeySpec::new(
    "indicated_efficiency",
    0.3,
    0.7,
    "",
    "nominal indicated efficiency",
    Scale::Same,
);
/// `[engine] fmep_constant_bar`.
pub const FMEP_CONSTANT_BAR: KeySpec = KeySpec::new(
    "fmep_constant_bar",
    0.0,
    3.0,
    "bar",
    "constant FMEP term",
    Scale::Times(PA_PER_BAR),
);
/// `[engine] fmep_speed_bar`.
pub const FMEP_SPEED_BAR: KeySpec = KeySpec::new(
    "fmep_speed_bar",
    0.0,
    3.0,
    "bar",
    "speed-squared FMEP term",
    Scale::Times(PA_PER_BAR),
);
/// `[engine] fmep_rack_bar`.
pub const FMEP_RACK_BAR: KeySpec = KeySpec::new(
    "fmep_rack_bar",
    0.0,
    3.0,
    "bar",
    "fuel-rack FMEP term",
    Scale::Times(PA_PER_BAR),
);
/// `[engine] afr_zero`.
pub const AFR_ZERO: KeySpec = KeySpec::new(
    "afr_zero",
    5.0,
    20.0,
    "",
    "air-fuel ratio of zero combustion efficiency",
    Scale::Same,
);
/// `[engine] afr_scale`.
pub const AFR_SCALE: KeySpec = KeySpec::new(
    "afr_scale",
    0.5,
    30.0,
    "",
    "air-fuel ratio scale of the combustion efficiency",
    Scale::Same,
);
/// `[engine] min_relative_efficiency`.
pub const MIN_RELATIVE_EFFICIENCY: KeySpec = KeySpec::new(
    "min_relative_efficiency",
    0.01,
    1.0,
    "",
    "floor of the relative thermal efficiency",
    Scale::Same,
);
/// `[engine] heat_loss_fraction`.
pub const HEAT_LOSS_FRACTION: KeySpec = KeySpec::new(
    "heat_loss_fraction",
    0.0,
    0.3,
    "",
    "heat-loss fraction of the fuel energy",
    Scale::Same,
);
/// `[engine] reference_temperature_k`.
pub const REFERENCE_TEMPERATURE_K: KeySpec = KeySpec::new(
    "reference_temperature_k",
    250.0,
    330.0,
    "K",
    "reference temperature of the cylinder energy balance",
    Scale::Same,
);
/// `[engine] scavenge_temperature_k`.
pub const SCAVENGE_TEMPERATURE_K: KeySpec = KeySpec::new(
    "scavenge_temperature_k",
    280.0,
    350.0,
    "K",
    "scavenge-air temperature",
    Scale::Same,
);
/// `[engine] scavenge_receiver_volume_m3`.
pub const SCAVENGE_RECEIVER_VOLUME_M3: KeySpec = KeySpec::new(
    "scavenge_receiver_volume_m3",
    0.1,
    100.0,
    "m3",
    "scavenge receiver volume",
    Scale::Same,
);
/// `[engine] exhaust_receiver_volume_m3`.
pub const EXHAUST_RECEIVER_VOLUME_M3: KeySpec = KeySpec::new(
    "exhaust_receiver_volume_m3",
    0.1,
    100.0,
    "m3",
    "exhaust receiver volume",
    Scale::Same,
);
/// `[engine] cylinder_flow_area_m2`.
pub const CYLINDER_FLOW_AREA_M2: KeySpec = KeySpec::new(
    "cylinder_flow_area_m2",
    0.0001,
    1.0,
    "m2",
    "effective flow area of the cylinders",
    Scale::Same,
);
/// `[engine] turbine_flow_area_m2`.
pub const TURBINE_FLOW_AREA_M2: KeySpec = KeySpec::new(
    "turbine_flow_area_m2",
    0.0001,
    1.0,
    "m2",
    "effective flow area of the turbine",
    Scale::Same,
);
/// `[engine] compressor_efficiency`.
pub const COMPRESSOR_EFFICIENCY: KeySpec = KeySpec::new(
    "compressor_efficiency",
    0.3,
    1.0,
    "",
    "compressor isentropic efficiency",
    Scale::Same,
);
/// `[engine] turbine_efficiency`.
pub const TURBINE_EFFICIENCY: KeySpec = KeySpec::new(
    "turbine_efficiency",
    0.3,
    1.0,
    "",
    "turbine isentropic efficiency",
    Scale::Same,
);
/// `[engine] cooler_pressure_drop_mcr_pa`.
pub const COOLER_PRESSURE_DROP_MCR_PA: KeySpec = KeySpec::new(
    "cooler_pressure_drop_mcr_pa",
    0.0,
    20000.0,
    "Pa",
    "charge-air cooler pressure drop at MCR",
    Scale::Same,
);
/// `[engine] turbocharger_time_constant_s`.
pub const TURBOCHARGER_TIME_CONSTANT_S: KeySpec = KeySpec::new(
    "turbocharger_time_constant_s",
    0.1,
    60.0,
    "s",
    "turbocharger power lag",
    Scale::Same,
);
/// `[engine] max_fuel_rack`.
pub const MAX_FUEL_RACK: KeySpec = KeySpec::new(
    "max_fuel_rack",
    1.0,
    1.5,
    "",
    "maximum fuel-rack index; 1 is the MCR rack",
    Scale::Same,
);
/// `[engine] nominal_air_flow_kg_per_s`.
pub const NOMINAL_AIR_FLOW_KG_PER_S: KeySpec = KeySpec::new(
    "nominal_air_flow_kg_per_s",
    0.5,
    300.0,
    "kg/s",
    "nominal engine air flow",
    Scale::Same,
);

impl Ranged for Engine {
    const FIELDS: &'static [Field<Self>] = &[
        Field {
            spec: &BORE_M,
            get: |x| x.bore,
            set: |x, v| x.bore = v,
        },
        Field {
            spec: &STROKE_M,
            get: |x| x.stroke,
            set: |x, v| x.stroke = v,
        },
        Field {
            spec: &MCR_SPEED_RPM,
            get: |x| x.n_mcr,
            set: |x, v| x.n_mcr = v,
        },
        Field {
            spec: &MCR_POWER_KW,
            get: |x| x.p_mcr,
            set: |x, v| x.p_mcr = v,
        },
        Field {
            spec: &IMEP_MCR_BAR,
            get: |x| x.imep_mcr,
            set: |x, v| x.imep_mcr = v,
        },
        Field {
            spec: &FUEL_LHV_MJ_PER_KG,
            get: |x| x.lhv,
            set: |x, v| x.lhv = v,
        },
        Field {
            spec: &INDICATED_EFFICIENCY,
            get: |x| x.eta_i0,
            set: |x, v| x.eta_i0 = v,
        },
        Field {
            spec: &FMEP_CONSTANT_BAR,
            get: |x| x.fmep_0,
            set: |x, v| x.fmep_0 = v,
        },
        Field {
            spec: &FMEP_SPEED_BAR,
            get: |x| x.fmep_n,
            set: |x, v| x.fmep_n = v,
        },
        Field {
            spec: &FMEP_RACK_BAR,
            get: |x| x.fmep_f,
            set: |x, v| x.fmep_f = v,
        },
        Field {
            spec: &AFR_ZERO,
            get: |x| x.afr_0,
            set: |x, v| x.afr_0 = v,
        },
        Field {
            spec: &AFR_SCALE,
            get: |x| x.afr_s,
            set: |x, v| x.afr_s = v,
        },
        Field {
            spec: &MIN_RELATIVE_EFFICIENCY,
            get: |x| x.eta_c_min,
            set: |x, v| x.eta_c_min = v,
        },
        Field {
            spec: &HEAT_LOSS_FRACTION,
            get: |x| x.xi_w,
            set: |x, v| x.xi_w = v,
        },
        Field {
            spec: &REFERENCE_TEMPERATURE_K,
            get: |x| x.t_ref,
            set: |x, v| x.t_ref = v,
        },
        Field {
            spec: &SCAVENGE_TEMPERATURE_K,
            get: |x| x.t_s,
            set: |x, v| x.t_s = v,
        },
        Field {
            spec: &SCAVENGE_RECEIVER_VOLUME_M3,
            get: |x| x.v_ar,
            set: |x, v| x.v_ar = v,
        },
        Field {
            spec: &EXHAUST_RECEIVER_VOLUME_M3,
            get: |x| x.v_er,
            set: |x, v| x.v_er = v,
        },
        Field {
            spec: &CYLINDER_FLOW_AREA_M2,
            get: |x| x.mu_a_e,
            set: |x, v| x.mu_a_e = v,
        },
        Field {
            spec: &TURBINE_FLOW_AREA_M2,
            get: |x| x.mu_a_t,
            set: |x, v| x.mu_a_t = v,
        },
        Field {
            spec: &COMPRESSOR_EFFICIENCY,
            get: |x| x.eta_ic,
            set: |x, v| x.eta_ic = v,
        },
        Field {
            spec: &TURBINE_EFFICIENCY,
            get: |x| x.eta_it,
            set: |x, v| x.eta_it = v,
        },
        Field {
            spec: &COOLER_PRESSURE_DROP_MCR_PA,
            get: |x| x.dp_cool_mcr,
            set: |x, v| x.dp_cool_mcr = v,
        },
        Field {
            spec: &TURBOCHARGER_TIME_CONSTANT_S,
            get: |x| x.tau_tc,
            set: |x, v| x.tau_tc = v,
        },
        Field {
            spec: &MAX_FUEL_RACK,
            get: |x| x.f_max,
            set: |x, v| x.f_max = v,
        },
        Field {
            spec: &NOMINAL_AIR_FLOW_KG_PER_S,
            get: |x| x.g_nom,
            set: |x, v| x.g_nom = v,
        },
    ];

    fn table(&self) -> String {
        "engine".to_string()
    }

    /// The number of cylinders, a whole number in [`CYLINDERS`], and the part-load curvature κ
    /// in [`EFFICIENCY_CURVATURE`] (0 when the study gives none).
    fn dependent(&self) -> Result<(), ParamError> {
        CYLINDER_COUNT.check("engine", self.cylinders)?;
        PART_LOAD_CURVATURE.check("engine", self.eta_curv)
    }
}
