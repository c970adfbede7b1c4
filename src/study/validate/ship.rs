//! `[environment]`, `[hull]`, `[als_drag]` and `[propeller]` (MODEL.md §1.1–§1.6).

use super::*;

pub(super) const AMBIENT_PRESSURE_PA: KeySpec = KeySpec::new(
    "ambient_pressure_pa",
    80000.0,
    110000.0,
    "Pa",
    "absolute ambient pressure",
    Scale::Same,
);
pub(super) const AMBIENT_TEMPERATURE_K: KeySpec = KeySpec::new(
    "ambient_temperature_k",
    250.0,
    330.0,
    "K",
    "ambient air temperature",
    Scale::Same,
);
pub(super) const SEA_WATER_TEMPERATURE_K: KeySpec = KeySpec::new(
    "sea_water_temperature_k",
    270.0,
    310.0,
    "K",
    "sea-water temperature",
    Scale::Same,
);
pub(super) const GRAVITY_M_PER_S2: KeySpec = KeySpec::new(
    "gravity_m_per_s2",
    9.7,
    9.9,
    "m/s2",
    "gravitational acceleration",
    Scale::Same,
);
pub(super) const SEA_WATER_DENSITY_KG_PER_M3: KeySpec = KeySpec::new(
    "sea_water_density_kg_per_m3",
    990.0,
    1050.0,
    "kg/m3",
    "sea-water density",
    Scale::Same,
);
pub(super) const SEA_WATER_VISCOSITY_M2_PER_S: KeySpec = KeySpec::new(
    "sea_water_viscosity_m2_per_s",
    5.0e-7,
    2.0e-6,
    "m2/s",
    "sea-water kinematic viscosity",
    Scale::Same,
);
pub(super) const AIR_DENSITY_KG_PER_M3: KeySpec = KeySpec::new(
    "air_density_kg_per_m3",
    1.0,
    1.5,
    "kg/m3",
    "ambient air density",
    Scale::Same,
);
pub(super) const LENGTH_PP_M: KeySpec = KeySpec::new(
    "length_pp_m",
    50.0,
    450.0,
    "m",
    "length between perpendiculars",
    Scale::Same,
);
pub(super) const BEAM_M: KeySpec =
    KeySpec::new("beam_m", 5.0, 80.0, "m", "moulded breadth", Scale::Same);
pub(super) const CORRELATION_ALLOWANCE: KeySpec = KeySpec::new(
    "correlation_allowance",
    -MAX_CORRELATION_ALLOWANCE,
    MAX_CORRELATION_ALLOWANCE,
    "",
    "correlation allowance C_A",
    Scale::Same,
);
pub(super) const FROUDE_REF: KeySpec = KeySpec::new(
    "froude_ref",
    0.05,
    0.5,
    "",
    "Froude number of the wave coefficient",
    Scale::Same,
);
pub(super) const WIND_DRAG_COEFFICIENT: KeySpec = KeySpec::new(
    "wind_drag_coefficient",
    0.0,
    2.0,
    "",
    "wind drag coefficient C_DA",
    Scale::Same,
);
pub(super) const ADDED_MASS_FRACTION: KeySpec = KeySpec::new(
    "added_mass_fraction",
    0.0,
    0.5,
    "",
    "surge added-mass fraction",
    Scale::Same,
);
pub(in crate::study) const MAX_DRAG_REDUCTION: KeySpec = KeySpec::new(
    "max_drag_reduction",
    0.0,
    1.0,
    "",
    "maximum local friction reduction",
    Scale::Same,
);
pub(in crate::study) const SATURATION_THICKNESS_M: KeySpec = KeySpec::new(
    "saturation_thickness_m",
    0.0001,
    0.05,
    "m",
    "air-layer saturation thickness",
    Scale::Same,
);
pub(super) const DIAMETER_M: KeySpec = KeySpec::new(
    "diameter_m",
    1.0,
    12.0,
    "m",
    "propeller diameter",
    Scale::Same,
);
pub(super) const EXPANDED_AREA_RATIO: KeySpec = KeySpec::new(
    "expanded_area_ratio",
    EAR_RANGE.0,
    EAR_RANGE.1,
    "",
    "expanded area ratio A_E/A_0, Wageningen B-series range",
    Scale::Same,
);
pub(super) const PITCH_RATIO: KeySpec = KeySpec::new(
    "pitch_ratio",
    PD_RANGE.0,
    PD_RANGE.1,
    "",
    "pitch ratio P/D, Wageningen B-series range",
    Scale::Same,
);
pub(super) const SHAFT_EFFICIENCY: KeySpec = KeySpec::new(
    "shaft_efficiency",
    0.9,
    1.0,
    "",
    "shaft-line efficiency",
    Scale::Same,
);
pub(super) const ROTATING_INERTIA_KG_M2: KeySpec = KeySpec::new(
    "rotating_inertia_kg_m2",
    1000.0,
    10000000.0,
    "kg m2",
    "rotating inertia of engine, shaft and propeller",
    Scale::Same,
);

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
        blades: c.integer(
            "blades",
            &r.blades,
            Interval::closed(Z_RANGE.0, Z_RANGE.1),
            "number of blades Z, Wageningen B-series range",
        )?,
        ear: c.spec(&EXPANDED_AREA_RATIO, &r.expanded_area_ratio)?,
        pitch_ratio: c.spec(&PITCH_RATIO, &r.pitch_ratio)?,
        eta_r: c.within(
            "relative_rotative_efficiency",
            &r.relative_rotative_efficiency,
            Interval::closed(
                RELATIVE_ROTATIVE_EFFICIENCY.0,
                RELATIVE_ROTATIVE_EFFICIENCY.1,
            ),
            "",
            "relative rotative efficiency eta_R; may exceed 1 behind a single-screw hull",
        )?,
        eta_s: c.spec(&SHAFT_EFFICIENCY, &r.shaft_efficiency)?,
        inertia: c.spec(&ROTATING_INERTIA_KG_M2, &r.rotating_inertia_kg_m2)?,
    })
}
