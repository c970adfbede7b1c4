//! The accepted range, in SI, of each study value a workflow changes after validation (the
//! one-at-a-time sensitivity steps of `optimise::explore`, the uncertain inputs a sweep's
//! `--vary` may sample, the limits relaxed by `optimise::limit_prices`), taken from the declarations the validation itself checks against: a changed study stays one a study file could state, so the
//! physics is never evaluated outside the ranges validation guards (an efficiency above 1, an
//! air-covered area larger than the wetted surface).

use super::validate::{control, engine, settings, ship, G_PER_KWH_PER_KG_PER_J};
use crate::params::Plant;

/// A closed range [lo, hi] in SI.
pub type Range = (f64, f64);

fn si(spec: &super::input::KeySpec) -> Range {
    (spec.to_si(spec.lo), spec.to_si(spec.hi))
}

/// Maximum local friction reduction DR_max [-] (`[als_drag] max_drag_reduction`, §1.4.3).
pub fn max_drag_reduction() -> Range {
    si(&ship::MAX_DRAG_REDUCTION)
}

/// Air-layer saturation thickness t_0 [m] (`[als_drag] saturation_thickness_m`, §1.4.3).
pub fn saturation_thickness() -> Range {
    si(&ship::SATURATION_THICKNESS_M)
}

/// Air-covered area A_cov [m²] of `plant` (`[als_drag] covered_area_m2`, §1.4.3): at least
/// 1 m², at most L_pp B and the wetted surface of every loading condition.
pub fn covered_area(plant: &Plant) -> Range {
    ship::covered_area_bounds(&plant.hull, &plant.conditions)
}

/// Nominal indicated efficiency η_i0 [-] (`[engine] indicated_efficiency`, §1.6).
pub fn indicated_efficiency() -> Range {
    si(&engine::INDICATED_EFFICIENCY)
}

/// Compressor isentropic efficiency η_ic [-] (`[engine] compressor_efficiency`, §1.7).
pub fn compressor_efficiency() -> Range {
    si(&engine::COMPRESSOR_EFFICIENCY)
}

/// Turbine isentropic efficiency η_iT [-] (`[engine] turbine_efficiency`, §1.7).
pub fn turbine_efficiency() -> Range {
    si(&engine::TURBINE_EFFICIENCY)
}

/// Assist motor and converter efficiency η_el [-] (`[assist] motor_efficiency`, §1.9.4).
pub fn motor_efficiency() -> Range {
    si(&engine::MOTOR_EFFICIENCY)
}

/// Genset SFOC [kg/J] for fuel of lower heating value `lhv` [J/kg] (`[assist]
/// genset_sfoc_g_per_kwh`, §1.10): 1/(η LHV) for a genset efficiency η in [0.2, 0.6].
pub fn genset_sfoc(lhv: f64) -> Range {
    let (lo, hi) = engine::genset_sfoc_bounds_g_per_kwh(lhv);
    (lo / G_PER_KWH_PER_KG_PER_J, hi / G_PER_KWH_PER_KG_PER_J)
}

/// Fuel price [USD/t] (`[economics] fuel_price_usd_per_t`).
pub fn fuel_price() -> Range {
    si(&settings::FUEL_PRICE_USD_PER_T)
}

/// Effective injector area (C_d A)_inj [m²] (`[air_distribution] injector_effective_area_m2`).
pub fn injector_effective_area() -> Range {
    si(&engine::INJECTOR_EFFECTIVE_AREA_M2)
}

/// Steady minimum air–fuel ratio AFR_min [-] (`[limits] min_afr`, §4.3).
pub fn min_afr() -> Range {
    si(&control::MIN_AFR)
}

/// Maximum exhaust receiver temperature T_exh,max [K] (`[limits] max_exhaust_temperature_k`).
pub fn max_exhaust_temperature() -> Range {
    si(&control::MAX_EXHAUST_TEMPERATURE_K)
}

/// Maximum steady scavenge-pressure deficit ΔP_s,max [Pa] (`[limits] max_scavenge_deficit_pa`).
pub fn max_scavenge_deficit() -> Range {
    si(&control::MAX_SCAVENGE_DEFICIT_PA)
}

/// Maximum pipe air velocity u_max [m/s] (`[limits] max_pipe_velocity_m_per_s`).
pub fn max_pipe_velocity() -> Range {
    si(&control::MAX_PIPE_VELOCITY_M_PER_S)
}

/// Transient minimum air–fuel ratio [-] (`[limits] min_afr_transient`, §4.5).
pub fn min_afr_transient() -> Range {
    si(&control::MIN_AFR_TRANSIENT)
}

/// Maximum transient scavenge-pressure dip [Pa] (`[limits] max_scavenge_dip_transient_pa`).
pub fn max_scavenge_dip() -> Range {
    si(&control::MAX_SCAVENGE_DIP_TRANSIENT_PA)
}

/// Maximum transient speed deviation max |n − n_ref|/n_MCR [-] (`[limits]
/// max_speed_deviation_transient`).
pub fn max_speed_deviation() -> Range {
    control::SPEED_DEVIATION_TRANSIENT
}

/// Maximum settling time [s] (`[limits] max_settling_time_s`).
pub fn max_settling_time() -> Range {
    si(&control::MAX_SETTLING_TIME_S)
}
