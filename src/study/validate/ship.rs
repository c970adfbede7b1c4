//! `[environment]`, `[hull]`, `[als_drag]` and `[propeller]` (MODEL.md §1.1–§1.6).

use super::*;

/// `[environment]` (MODEL.md §1.1).
pub(super) fn environment(r: &RawEnvironment, c: &Checker<'_>) -> Result<Environment, InputError> {
    Ok(Environment {
        p_a: c.spec(&AMBIENT_PRESSURE_PA, &r.ambient_pressure_pa)?,
        t_a: c.spec(&AMBIENT_TEMPERATURE_K, &r.ambient_temperature_k)?,
        t_w: c.spec(&SEA_WATER_TEMPERATURE_K, &r.sea_water_temperature_k)?,
        g: c.spec(&GRAVITY_M_PER_S2, &r.gravity_m_per_s2)?,
        rho_w: c.spec(&SEA_WATER_DENSITY_KG_PER_M3, &r.sea_water_density_kg_per_m3)?,
        nu_w: c.spec(
            &SEA_WATER_VISCOSITY_M2_PER_S,
            &r.sea_water_viscosity_m2_per_s,
        )?,
        rho_air_amb: c.spec(&AIR_DENSITY_KG_PER_M3, &r.air_density_kg_per_m3)?,
    })
}

/// `[hull]` (MODEL.md §1.4.1, §1.3).
pub(super) fn hull(r: &RawHull, c: &Checker<'_>) -> Result<Hull, InputError> {
    Ok(Hull {
        l_pp: c.spec(&LENGTH_PP_M, &r.length_pp_m)?,
        beam: c.spec(&BEAM_M, &r.beam_m)?,
        c_a: c.spec(&CORRELATION_ALLOWANCE, &r.correlation_allowance)?,
        fn_ref: c.spec(&FROUDE_REF, &r.froude_ref)?,
        c_da: c.spec(&WIND_DRAG_COEFFICIENT, &r.wind_drag_coefficient)?,
        m_add: c.spec(&ADDED_MASS_FRACTION, &r.added_mass_fraction)?,
    })
}

/// Accepted air-covered area A_cov [m²]: at least [`MIN_COVERED_AREA_M2`], at most L_pp B and
/// the wetted surface of every loading condition (MODEL.md §1.4.3).
pub(in crate::study) fn covered_area_bounds(
    hull: &Hull,
    conditions: &[LoadingCondition],
) -> (f64, f64) {
    let wetted = conditions
        .iter()
        .map(|cond| wetted_surface(hull, cond))
        .fold(hull.l_pp * hull.beam, f64::min);
    (MIN_COVERED_AREA_M2, wetted)
}

/// `[als_drag]` (MODEL.md §1.4.3).
pub(super) fn als_drag(
    r: &RawAlsDrag,
    c: &Checker<'_>,
    hull: &Hull,
    conditions: &[LoadingCondition],
) -> Result<AlsDrag, InputError> {
    let (lo, hi) = covered_area_bounds(hull, conditions);
    Ok(AlsDrag {
        a_cov: c.within(
            "covered_area_m2",
            &r.covered_area_m2,
            Interval {
                lo: Bound::Closed(lo),
                hi: Bound::Closed(hi),
            },
            "m2",
            "air-covered bottom; at least 1 m2, at most L_pp B and every wetted surface",
        )?,
        dr_max: c.spec(&MAX_DRAG_REDUCTION, &r.max_drag_reduction)?,
        t_0: c.spec(&SATURATION_THICKNESS_M, &r.saturation_thickness_m)?,
    })
}

/// `[propeller]` (MODEL.md §1.2, §1.5): Wageningen B-series within its regression's range.
pub(super) fn propeller(r: &RawPropeller, c: &Checker<'_>) -> Result<Propeller, InputError> {
    Ok(Propeller {
        diameter: c.spec(&DIAMETER_M, &r.diameter_m)?,
        blades: c.rule(&BLADE_COUNT, &r.blades)?,
        ear: c.spec(&EXPANDED_AREA_RATIO, &r.expanded_area_ratio)?,
        pitch_ratio: c.spec(&PITCH_RATIO, &r.pitch_ratio)?,
        eta_r: c.spec(
            &PROPELLER_RELATIVE_ROTATIVE_EFFICIENCY,
            &r.relative_rotative_efficiency,
        )?,
        eta_s: c.spec(&SHAFT_EFFICIENCY, &r.shaft_efficiency)?,
        inertia: c.spec(&ROTATING_INERTIA_KG_M2, &r.rotating_inertia_kg_m2)?,
    })
}
