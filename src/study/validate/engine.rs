//! `[engine]`, `[air_distribution]` and `[assist]` (MODEL.md §1.7–§1.9.4).

use super::*;

pub(super) const PIPE_LENGTH_M: KeySpec = KeySpec::new(
    "pipe_length_m",
    1.0,
    1000.0,
    "m",
    "pipe length",
    Scale::Same,
);
pub(super) const VALVE_TIME_CONSTANT_S: KeySpec = KeySpec::new(
    "valve_time_constant_s",
    0.01,
    60.0,
    "s",
    "valve actuator time constant",
    Scale::Same,
);
pub(in crate::study) const INJECTOR_EFFECTIVE_AREA_M2: KeySpec = KeySpec::new(
    "injector_effective_area_m2",
    0.0001,
    1.0,
    "m2",
    "effective injector area",
    Scale::Same,
);
pub(in crate::study) const MOTOR_EFFICIENCY: KeySpec = KeySpec::new(
    "motor_efficiency",
    0.3,
    1.0,
    "",
    "motor and converter efficiency",
    Scale::Same,
);
pub(super) const ASTATIC_KP_W_PER_PA: KeySpec = KeySpec::new(
    "astatic_kp_w_per_pa",
    0.0,
    1000.0,
    "W/Pa",
    "astatic PI proportional gain",
    Scale::Same,
);
pub(super) const ASTATIC_KI_W_PER_PA_S: KeySpec = KeySpec::new(
    "astatic_ki_w_per_pa_s",
    0.0,
    1000.0,
    "W/(Pa s)",
    "astatic PI integral gain",
    Scale::Same,
);

pub(super) const BORE_M: KeySpec =
    KeySpec::new("bore_m", 0.2, 1.1, "m", "cylinder bore", Scale::Same);
pub(super) const STROKE_M: KeySpec =
    KeySpec::new("stroke_m", 0.5, 4.0, "m", "piston stroke", Scale::Same);
pub(super) const MCR_SPEED_RPM: KeySpec = KeySpec::new(
    "mcr_speed_rpm",
    50.0,
    300.0,
    "rpm",
    "engine speed at MCR",
    Scale::Per(S_PER_MIN),
);
pub(super) const MCR_POWER_KW: KeySpec = KeySpec::new(
    "mcr_power_kw",
    500.0,
    100000.0,
    "kW",
    "brake power at MCR",
    Scale::Times(W_PER_KW),
);
pub(super) const IMEP_MCR_BAR: KeySpec = KeySpec::new(
    "imep_mcr_bar",
    5.0,
    30.0,
    "bar",
    "IMEP at full rack",
    Scale::Times(PA_PER_BAR),
);
pub(super) const FUEL_LHV_MJ_PER_KG: KeySpec = KeySpec::new(
    "fuel_lhv_mj_per_kg",
    18.0,
    50.0,
    "MJ/kg",
    "fuel lower heating value",
    Scale::Times(J_PER_MJ),
);
pub(in crate::study) const INDICATED_EFFICIENCY: KeySpec = KeySpec::new(
    "indicated_efficiency",
    0.3,
    0.7,
    "",
    "nominal indicated efficiency",
    Scale::Same,
);
pub(super) const FMEP_CONSTANT_BAR: KeySpec = KeySpec::new(
    "fmep_constant_bar",
    0.0,
    3.0,
    "bar",
    "constant FMEP term",
    Scale::Times(PA_PER_BAR),
);
pub(super) const FMEP_SPEED_BAR: KeySpec = KeySpec::new(
    "fmep_speed_bar",
    0.0,
    3.0,
    "bar",
    "speed-squared FMEP term",
    Scale::Times(PA_PER_BAR),
);
pub(super) const FMEP_RACK_BAR: KeySpec = KeySpec::new(
    "fmep_rack_bar",
    0.0,
    3.0,
    "bar",
    "fuel-rack FMEP term",
    Scale::Times(PA_PER_BAR),
);
pub(super) const AFR_ZERO: KeySpec = KeySpec::new(
    "afr_zero",
    5.0,
    20.0,
    "",
    "air-fuel ratio of zero combustion efficiency",
    Scale::Same,
);
pub(super) const AFR_SCALE: KeySpec = KeySpec::new(
    "afr_scale",
    0.5,
    30.0,
    "",
    "air-fuel ratio scale of the combustion efficiency",
    Scale::Same,
);
pub(super) const MIN_RELATIVE_EFFICIENCY: KeySpec = KeySpec::new(
    "min_relative_efficiency",
    0.01,
    1.0,
    "",
    "floor of the relative thermal efficiency",
    Scale::Same,
);
pub(super) const HEAT_LOSS_FRACTION: KeySpec = KeySpec::new(
    "heat_loss_fraction",
    0.0,
    0.3,
    "",
    "heat-loss fraction of the fuel energy",
    Scale::Same,
);
pub(super) const REFERENCE_TEMPERATURE_K: KeySpec = KeySpec::new(
    "reference_temperature_k",
    250.0,
    330.0,
    "K",
    "reference temperature of the cylinder energy balance",
    Scale::Same,
);
pub(super) const SCAVENGE_TEMPERATURE_K: KeySpec = KeySpec::new(
    "scavenge_temperature_k",
    280.0,
    350.0,
    "K",
    "scavenge-air temperature",
    Scale::Same,
);
pub(super) const SCAVENGE_RECEIVER_VOLUME_M3: KeySpec = KeySpec::new(
    "scavenge_receiver_volume_m3",
    0.1,
    100.0,
    "m3",
    "scavenge receiver volume",
    Scale::Same,
);
pub(super) const EXHAUST_RECEIVER_VOLUME_M3: KeySpec = KeySpec::new(
    "exhaust_receiver_volume_m3",
    0.1,
    100.0,
    "m3",
    "exhaust receiver volume",
    Scale::Same,
);
pub(super) const CYLINDER_FLOW_AREA_M2: KeySpec = KeySpec::new(
    "cylinder_flow_area_m2",
    0.0001,
    1.0,
    "m2",
    "effective flow area of the cylinders",
    Scale::Same,
);
pub(super) const TURBINE_FLOW_AREA_M2: KeySpec = KeySpec::new(
    "turbine_flow_area_m2",
    0.0001,
    1.0,
    "m2",
    "effective flow area of the turbine",
    Scale::Same,
);
pub(in crate::study) const COMPRESSOR_EFFICIENCY: KeySpec = KeySpec::new(
    "compressor_efficiency",
    0.3,
    1.0,
    "",
    "compressor isentropic efficiency",
    Scale::Same,
);
pub(in crate::study) const TURBINE_EFFICIENCY: KeySpec = KeySpec::new(
    "turbine_efficiency",
    0.3,
    1.0,
    "",
    "turbine isentropic efficiency",
    Scale::Same,
);
pub(super) const COOLER_PRESSURE_DROP_MCR_PA: KeySpec = KeySpec::new(
    "cooler_pressure_drop_mcr_pa",
    0.0,
    20000.0,
    "Pa",
    "charge-air cooler pressure drop at MCR",
    Scale::Same,
);
pub(super) const TURBOCHARGER_TIME_CONSTANT_S: KeySpec = KeySpec::new(
    "turbocharger_time_constant_s",
    0.1,
    60.0,
    "s",
    "turbocharger power lag",
    Scale::Same,
);
pub(super) const MAX_FUEL_RACK: KeySpec = KeySpec::new(
    "max_fuel_rack",
    1.0,
    1.5,
    "",
    "maximum fuel-rack index; 1 is the MCR rack",
    Scale::Same,
);
pub(super) const NOMINAL_AIR_FLOW_KG_PER_S: KeySpec = KeySpec::new(
    "nominal_air_flow_kg_per_s",
    0.5,
    300.0,
    "kg/s",
    "nominal engine air flow",
    Scale::Same,
);

/// `[engine]` (MODEL.md §1.7).
pub(super) fn engine(r: &RawEngine, c: &Checker<'_>) -> Result<Engine, InputError> {
    Ok(Engine {
        cylinders: c.integer(
            "cylinders",
            &r.cylinders,
            Interval::closed(CYLINDERS.0, CYLINDERS.1),
            "number of cylinders of a two-stroke main engine",
        )?,
        bore: c.spec(&BORE_M, &r.bore_m)?,
        stroke: c.spec(&STROKE_M, &r.stroke_m)?,
        n_mcr: c.spec(&MCR_SPEED_RPM, &r.mcr_speed_rpm)?,
        p_mcr: c.spec(&MCR_POWER_KW, &r.mcr_power_kw)?,
        imep_mcr: c.spec(&IMEP_MCR_BAR, &r.imep_mcr_bar)?,
        lhv: c.spec(&FUEL_LHV_MJ_PER_KG, &r.fuel_lhv_mj_per_kg)?,
        eta_i0: c.spec(&INDICATED_EFFICIENCY, &r.indicated_efficiency)?,
        eta_curv: match &r.part_load_efficiency_curvature {
            Some(v) => c.in_range(
                "part_load_efficiency_curvature",
                v,
                crate::model::engine::EFFICIENCY_CURVATURE.0,
                crate::model::engine::EFFICIENCY_CURVATURE.1,
                "",
                "part-load indicated-efficiency curvature kappa (MODEL.md §1.7.8)",
            )?,
            None => 0.0,
        },
        fmep_0: c.spec(&FMEP_CONSTANT_BAR, &r.fmep_constant_bar)?,
        fmep_n: c.spec(&FMEP_SPEED_BAR, &r.fmep_speed_bar)?,
        fmep_f: c.spec(&FMEP_RACK_BAR, &r.fmep_rack_bar)?,
        afr_0: c.spec(&AFR_ZERO, &r.afr_zero)?,
        afr_s: c.spec(&AFR_SCALE, &r.afr_scale)?,
        eta_c_min: c.spec(&MIN_RELATIVE_EFFICIENCY, &r.min_relative_efficiency)?,
        xi_w: c.spec(&HEAT_LOSS_FRACTION, &r.heat_loss_fraction)?,
        t_ref: c.spec(&REFERENCE_TEMPERATURE_K, &r.reference_temperature_k)?,
        t_s: c.spec(&SCAVENGE_TEMPERATURE_K, &r.scavenge_temperature_k)?,
        v_ar: c.spec(&SCAVENGE_RECEIVER_VOLUME_M3, &r.scavenge_receiver_volume_m3)?,
        v_er: c.spec(&EXHAUST_RECEIVER_VOLUME_M3, &r.exhaust_receiver_volume_m3)?,
        mu_a_e: c.spec(&CYLINDER_FLOW_AREA_M2, &r.cylinder_flow_area_m2)?,
        mu_a_t: c.spec(&TURBINE_FLOW_AREA_M2, &r.turbine_flow_area_m2)?,
        eta_ic: c.spec(&COMPRESSOR_EFFICIENCY, &r.compressor_efficiency)?,
        eta_it: c.spec(&TURBINE_EFFICIENCY, &r.turbine_efficiency)?,
        dp_cool_mcr: c.spec(&COOLER_PRESSURE_DROP_MCR_PA, &r.cooler_pressure_drop_mcr_pa)?,
        tau_tc: c.spec(
            &TURBOCHARGER_TIME_CONSTANT_S,
            &r.turbocharger_time_constant_s,
        )?,
        f_max: c.spec(&MAX_FUEL_RACK, &r.max_fuel_rack)?,
        g_nom: c.spec(&NOMINAL_AIR_FLOW_KG_PER_S, &r.nominal_air_flow_kg_per_s)?,
    })
}

/// `[air_distribution]` (MODEL.md §1.8), with the pipe diameter from the design start.
pub(super) fn air_distribution(
    r: &RawAirDistribution,
    c: &Checker<'_>,
    design: &DesignSpace,
) -> Result<AirDistribution, InputError> {
    let mu_v0 = c.in_range(
        "valve_discharge_coefficient",
        &r.valve_discharge_coefficient,
        0.1,
        1.0,
        "",
        "valve discharge coefficient mu_v0 at r = 1",
    )?;
    Ok(AirDistribution {
        length: c.spec(&PIPE_LENGTH_M, &r.pipe_length_m)?,
        diameter: design.d_pipe.start,
        roughness: c.in_range(
            "pipe_roughness_m",
            &r.pipe_roughness_m,
            0.0,
            MAX_RELATIVE_ROUGHNESS * design.d_pipe.min,
            "m",
            "absolute wall roughness; 0 is hydraulically smooth, at most 1 % of the lower bound \
             design.d_pipe_m.min (rougher than any commercial pipe)",
        )?,
        // In range [3, 200] and whole, so the conversion is exact.
        nodes: c.integer(
            "pipe_nodes",
            &r.pipe_nodes,
            Interval::closed(PIPE_NODES.0, PIPE_NODES.1),
            "pipe nodes N of the method of lines; at most 200, far finer than the pipe's \
             acoustics need (the transient's work grows with N)",
        )? as usize,
        mu_v0,
        mu_v1: c.within(
            "valve_discharge_slope",
            &r.valve_discharge_slope,
            Interval {
                lo: Bound::Open(-mu_v0),
                hi: Bound::Closed(1.0 - mu_v0),
            },
            "",
            "slope mu_v1 of mu_v0 + mu_v1 (1 - r); keeps the discharge coefficient in (0, 1]",
        )?,
        tau_v: c.spec(&VALVE_TIME_CONSTANT_S, &r.valve_time_constant_s)?,
        cda_inj: c.spec(&INJECTOR_EFFECTIVE_AREA_M2, &r.injector_effective_area_m2)?,
    })
}

/// Accepted genset SFOC [g/kWh] for fuel of lower heating value `lhv` [J/kg]: 3.6e9/(η LHV)
/// for a fuel-to-electricity efficiency η in [`GENSET_EFFICIENCY`] (MODEL.md §1.10).
pub(in crate::study) fn genset_sfoc_bounds_g_per_kwh(lhv: f64) -> (f64, f64) {
    let sfoc_at = |eta: f64| G_PER_KWH_PER_KG_PER_J / (eta * lhv);
    (sfoc_at(GENSET_EFFICIENCY.1), sfoc_at(GENSET_EFFICIENCY.0))
}

/// `[assist]` (MODEL.md §1.9.4, §1.10), with rating and droop gain from the design start.
pub(super) fn assist(
    r: &RawAssist,
    c: &Checker<'_>,
    design: &DesignSpace,
    engine: &Engine,
) -> Result<Assist, InputError> {
    let (lo, hi) = genset_sfoc_bounds_g_per_kwh(engine.lhv);
    let sfoc = c.in_range(
        "genset_sfoc_g_per_kwh",
        &r.genset_sfoc_g_per_kwh,
        lo,
        hi,
        "g/kWh",
        "genset SFOC; 3.6e9/(eta LHV) for a genset efficiency eta in [0.2, 0.6]",
    )?;
    Ok(Assist {
        w_as_max: design.assist_rating.start,
        eta_el: c.spec(&MOTOR_EFFICIENCY, &r.motor_efficiency)?,
        sfoc_gen: sfoc / G_PER_KWH_PER_KG_PER_J,
        k_d: design.droop_gain.start,
        k_pa: c.spec(&ASTATIC_KP_W_PER_PA, &r.astatic_kp_w_per_pa)?,
        k_ia: c.spec(&ASTATIC_KI_W_PER_PA_S, &r.astatic_ki_w_per_pa_s)?,
    })
}
