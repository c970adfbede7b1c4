//! The accepted range, in SI, of each study value a workflow changes after validation (the
//! one-at-a-time sensitivity steps of `optimise::explore`, the uncertain inputs a sweep's
//! `--vary` may sample, the limits relaxed by `optimise::limit_prices`), taken from the declarations the validation itself checks against: a changed study stays one a study file could state, so the
//! physics is never evaluated outside the ranges validation guards (an efficiency above 1, an
//! air-covered area larger than the wetted surface).

use super::validate::{settings, ship::covered_area_bounds};
use crate::params::air::{
    genset_sfoc_bounds_g_per_kwh, INJECTOR_EFFECTIVE_AREA_M2, MOTOR_EFFICIENCY,
};
use crate::params::control::{
    MAX_EXHAUST_TEMPERATURE_K, MAX_PIPE_VELOCITY_M_PER_S, MAX_SCAVENGE_DEFICIT_PA,
    MAX_SCAVENGE_DIP_TRANSIENT_PA, MAX_SETTLING_TIME_S, MAX_SPEED_DEVIATION_TRANSIENT, MIN_AFR,
    MIN_AFR_TRANSIENT,
};
use crate::params::engine::{COMPRESSOR_EFFICIENCY, INDICATED_EFFICIENCY, TURBINE_EFFICIENCY};
use crate::params::ship::{MAX_DRAG_REDUCTION, SATURATION_THICKNESS_M};
use crate::params::Plant;
use crate::units::G_PER_KWH_PER_KG_PER_J;

/// A closed range [lo, hi] in SI.
pub type Range = (f64, f64);

/// Maximum local friction reduction DR_max [-] (`[als_drag] max_drag_reduction`, §1.4.3).
pub fn max_drag_reduction() -> Range {
    MAX_DRAG_REDUCTION.si_range()
}

/// Air-layer saturation thickness t_0 \[m\] (`[als_drag] saturation_thickness_m`, §1.4.3).
pub fn saturation_thickness() -> Range {
    SATURATION_THICKNESS_M.si_range()
}

/// Air-covered area A_cov \[m²\] of `plant` (`[als_drag] covered_area_m2`, §1.4.3): at least
/// 1 m², at most L_pp B and the wetted surface of every loading condition.
pub fn covered_area(plant: &Plant) -> Range {
    covered_area_bounds(&plant.hull, &plant.conditions)
}

/// Nominal indicated efficiency η_i0 [-] (`[engine] indicated_efficiency`, §1.6).
pub fn indicated_efficiency() -> Range {
    INDICATED_EFFICIENCY.si_range()
}

/// Compressor isentropic efficiency η_ic [-] (`[engine] compressor_efficiency`, §1.7).
pub fn compressor_efficiency() -> Range {
    COMPRESSOR_EFFICIENCY.si_range()
}

/// Turbine isentropic efficiency η_iT [-] (`[engine] turbine_efficiency`, §1.7).
pub fn turbine_efficiency() -> Range {
    TURBINE_EFFICIENCY.si_range()
}

/// Assist motor and converter efficiency η_el [-] (`[assist] motor_efficiency`, §1.9.4).
pub fn motor_efficiency() -> Range {
    MOTOR_EFFICIENCY.si_range()
}

/// Genset SFOC [kg/J] for fuel of lower heating value `lhv` [J/kg] (`[assist]
/// genset_sfoc_g_per_kwh`, §1.10): 1/(η LHV) for a genset efficiency η in [0.2, 0.6].
pub fn genset_sfoc(lhv: f64) -> Range {
    let (lo, hi) = genset_sfoc_bounds_g_per_kwh(lhv);
    (lo / G_PER_KWH_PER_KG_PER_J, hi / G_PER_KWH_PER_KG_PER_J)
}

/// Fuel price [USD/t] (`[economics] fuel_price_usd_per_t`).
pub fn fuel_price() -> Range {
    settings::FUEL_PRICE_USD_PER_T.si_range()
}

/// Effective injector area (C_d A)_inj \[m²\] (`[air_distribution] injector_effective_area_m2`).
pub fn injector_effective_area() -> Range {
    INJECTOR_EFFECTIVE_AREA_M2.si_range()
}

/// Steady minimum air–fuel ratio AFR_min [-] (`[limits] min_afr`, §4.3).
pub fn min_afr() -> Range {
    MIN_AFR.si_range()
}

/// Maximum exhaust receiver temperature T_exh,max \[K\] (`[limits] max_exhaust_temperature_k`).
pub fn max_exhaust_temperature() -> Range {
    MAX_EXHAUST_TEMPERATURE_K.si_range()
}

/// Maximum steady scavenge-pressure deficit ΔP_s,max \[Pa\] (`[limits] max_scavenge_deficit_pa`).
pub fn max_scavenge_deficit() -> Range {
    MAX_SCAVENGE_DEFICIT_PA.si_range()
}

/// Maximum pipe air velocity u_max [m/s] (`[limits] max_pipe_velocity_m_per_s`).
pub fn max_pipe_velocity() -> Range {
    MAX_PIPE_VELOCITY_M_PER_S.si_range()
}

/// Transient minimum air–fuel ratio [-] (`[limits] min_afr_transient`, §4.5).
pub fn min_afr_transient() -> Range {
    MIN_AFR_TRANSIENT.si_range()
}

/// Maximum transient scavenge-pressure dip \[Pa\] (`[limits] max_scavenge_dip_transient_pa`).
pub fn max_scavenge_dip() -> Range {
    MAX_SCAVENGE_DIP_TRANSIENT_PA.si_range()
}

/// Maximum transient speed deviation max |n − n_ref|/n_MCR [-] (`[limits]
/// max_speed_deviation_transient`).
pub fn max_speed_deviation() -> Range {
    MAX_SPEED_DEVIATION_TRANSIENT.si_range()
}

/// Maximum settling time \[s\] (`[limits] max_settling_time_s`).
pub fn max_settling_time() -> Range {
    MAX_SETTLING_TIME_S.si_range()
}
