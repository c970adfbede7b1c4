//! Phase two of a study file: range checks and unit conversion of the raw structs into the SI
//! parameters of `crate::params` (MODEL.md §3), the design space and the scenarios (MODEL.md §4.5).

use std::collections::BTreeMap;
use std::path::Path;

use toml::Spanned;

use super::input::{format_number, Bound, Checker, InputError, Interval};
use super::raw::{
    RawAirDistribution, RawAlsDrag, RawAssist, RawCondition, RawControllers, RawDesign,
    RawEconomics, RawEngine, RawEnvironment, RawFuel, RawHull, RawLaw, RawLimits, RawOptimiser,
    RawPropeller, RawScenario, RawStudy, RawVar, Text,
};
use super::{
    ControlMode, DesignSpace, DesignVar, Economics, Fuel, LawChoice, Objective, OptimiserSettings,
    Scenario, ScenarioKind, Study,
};
use crate::evaluate::Policy;
use crate::model::assist::AssistLaw;
use crate::model::hull::{fit_condition, wetted_surface};
use crate::model::propeller::{EAR_RANGE, PD_RANGE, Z_RANGE};
use crate::params::{
    AirDistribution, AlsDrag, Assist, Controllers, Engine, Environment, Hull, Limits,
    LoadingCondition, Plant, Propeller,
};
use crate::units::kn_to_mps;

/// Seconds per minute: rpm → rev/s.
const S_PER_MIN: f64 = 60.0;
/// W per kW.
const W_PER_KW: f64 = 1e3;
/// Pa per bar (MODEL.md §0.1).
const PA_PER_BAR: f64 = 1e5;
/// J/kg per MJ/kg.
const J_PER_MJ: f64 = 1e6;
/// g/kWh per kg/J: J per kWh (3.6e6) × g per kg (1e3).
const G_PER_KWH_PER_KG_PER_J: f64 = 3.6e9;
/// Largest draft accepted, as a fraction of L_pp: the study has no depth key (for bulk carriers
/// D ≈ 0.09 L_pp and T < D).
const MAX_DRAFT_PER_LPP: f64 = 0.1;
/// Largest magnitude of the correlation allowance C_A (ITTC values are of order ±5e-4).
const MAX_CORRELATION_ALLOWANCE: f64 = 1e-3;
/// Upper limit of the relative rotative efficiency η_R (single-screw ships reach ≈ 1.05).
const MAX_RELATIVE_ROTATIVE_EFFICIENCY: f64 = 1.1;
/// CO₂ of pure carbon, 44/12 kg per kg: no fuel emits more.
const MAX_CARBON_FACTOR: f64 = 44.0 / 12.0;
/// Range of the number of pipe nodes N of the method of lines (MODEL.md §1.8.4). The upper limit
/// bounds the run time of a transient: the Radau IIA integrator factors a dense complex matrix of
/// the 11 + 2 (N − 1) states, O(N³) per factorisation. Measured on a 2-core CI-class machine, one
/// 600 s scenario of the reference study at N = 20, 60, 100, 150, 200 takes 0.04, 0.2, 0.5, 1.1,
/// 1.5 s switching on at constant engine speed, and 0.15, 0.8, 3.5, 9, 22 s switching on and off
/// (tests/reliability_outputs.rs, `pipe_node_timings`); at N = 500 the switch-on took 19 s and
/// the switch-off would take several minutes.
const PIPE_NODES: (f64, f64) = (3.0, 200.0);
/// Shortest window after a set-point change that a scenario must simulate [s]: the key figures
/// are evaluated on the 0.1 s output grid, so a window needs samples.
const MIN_SCENARIO_WINDOW_S: f64 = 1.0;
/// Longest scenario [s] (one day): the 0.1 s output grid of every signal is kept in memory.
const MAX_SCENARIO_END_S: f64 = 86_400.0;
/// Range of the economic life [yr], whole years.
const LIFE_YR: (f64, f64) = (1.0, 60.0);
/// Largest optimiser seed: below 2⁵³, so every accepted seed is exact as a TOML number.
const MAX_SEED: f64 = 1e15;
/// Range of the number of particles of the particle swarm.
const PARTICLES: (f64, f64) = (4.0, 200.0);
/// Range of the number of particle-swarm generations.
const ITERATIONS: (f64, f64) = (1.0, 500.0);
/// Range of the number of Nelder–Mead iterations.
const NELDER_MEAD_ITERATIONS: (f64, f64) = (0.0, 2000.0);
/// Range of the number of surrogate trust-region iterations.
const SURROGATE_ITERATIONS: (f64, f64) = (0.0, 500.0);
/// Range of the number of grid points per axis of the design maps.
const MAP_POINTS: (f64, f64) = (3.0, 40.0);

/// The whole study.
pub(super) fn study(raw: RawStudy, c: &Checker<'_>, path: &Path) -> Result<Study, InputError> {
    let head = c.table("study");
    let name = head.non_empty("name", &raw.study.name, "study name")?;
    let description = raw
        .study
        .description
        .map(Spanned::into_inner)
        .unwrap_or_default();
    let profile = match &raw.study.profile {
        Some(p) => {
            let file = head.non_empty(
                "profile",
                p,
                "operating profile file, relative to the study",
            )?;
            Some(path.parent().unwrap_or(Path::new("")).join(file))
        }
        None => None,
    };

    let design = design(&raw.design, &c.table("design"))?;
    let env = environment(&raw.environment, &c.table("environment"))?;
    let hull = hull(&raw.hull, &c.table("hull"))?;
    let conditions = conditions(&raw.condition, c, &env, &hull)?;
    let als_drag = als_drag(&raw.als_drag, &c.table("als_drag"), &hull, &conditions)?;
    let propeller = propeller(&raw.propeller, &c.table("propeller"))?;
    let engine = engine(&raw.engine, &c.table("engine"))?;
    let air = air_distribution(&raw.air_distribution, &c.table("air_distribution"), &design)?;
    let assist = assist(&raw.assist, &c.table("assist"), &design, &engine)?;
    let controllers = controllers(&raw.controllers, &c.table("controllers"), &engine)?;
    let (limits, j_max) = limits(&raw.limits, &c.table("limits"), &design)?;
    let fuel = fuel(&raw.fuel, &c.table("fuel"))?;
    let economics = economics(&raw.economics, &c.table("economics"))?;
    let optimiser = optimiser(&raw.optimiser, &c.table("optimiser"))?;
    let scenarios = scenarios(&raw.scenario, c, &conditions)?;

    Ok(Study {
        name,
        path: path.to_path_buf(),
        description,
        plant: Plant {
            env,
            hull,
            conditions,
            als_drag,
            propeller,
            engine,
            air,
            assist,
            controllers,
            limits,
        },
        design,
        profile,
        fuel,
        economics,
        optimiser,
        scenarios,
        j_max,
    })
}

/// `[environment]` (MODEL.md §1.1).
fn environment(r: &RawEnvironment, c: &Checker<'_>) -> Result<Environment, InputError> {
    Ok(Environment {
        p_a: c.positive(
            "ambient_pressure_pa",
            &r.ambient_pressure_pa,
            "Pa",
            "absolute ambient pressure",
        )?,
        t_a: c.positive(
            "ambient_temperature_k",
            &r.ambient_temperature_k,
            "K",
            "ambient air temperature",
        )?,
        t_w: c.positive(
            "sea_water_temperature_k",
            &r.sea_water_temperature_k,
            "K",
            "sea-water temperature",
        )?,
        g: c.positive(
            "gravity_m_per_s2",
            &r.gravity_m_per_s2,
            "m/s2",
            "gravitational acceleration",
        )?,
        rho_w: c.positive(
            "sea_water_density_kg_per_m3",
            &r.sea_water_density_kg_per_m3,
            "kg/m3",
            "sea-water density",
        )?,
        nu_w: c.positive(
            "sea_water_viscosity_m2_per_s",
            &r.sea_water_viscosity_m2_per_s,
            "m2/s",
            "sea-water kinematic viscosity",
        )?,
        rho_air_amb: c.positive(
            "air_density_kg_per_m3",
            &r.air_density_kg_per_m3,
            "kg/m3",
            "ambient air density",
        )?,
    })
}

/// `[hull]` (MODEL.md §1.4.1, §1.3).
fn hull(r: &RawHull, c: &Checker<'_>) -> Result<Hull, InputError> {
    Ok(Hull {
        l_pp: c.positive(
            "length_pp_m",
            &r.length_pp_m,
            "m",
            "length between perpendiculars",
        )?,
        beam: c.positive("beam_m", &r.beam_m, "m", "moulded breadth")?,
        c_a: c.in_range(
            "correlation_allowance",
            &r.correlation_allowance,
            -MAX_CORRELATION_ALLOWANCE,
            MAX_CORRELATION_ALLOWANCE,
            "",
            "correlation allowance C_A",
        )?,
        fn_ref: c.positive(
            "froude_ref",
            &r.froude_ref,
            "",
            "Froude number of the wave coefficient",
        )?,
        c_da: c.at_least(
            "wind_drag_coefficient",
            &r.wind_drag_coefficient,
            0.0,
            "",
            "wind drag coefficient C_DA",
        )?,
        m_add: c.fraction_closed_open(
            "added_mass_fraction",
            &r.added_mass_fraction,
            "surge added-mass fraction",
        )?,
    })
}

/// `[condition.<name>]`, with the resistance regression k fitted (MODEL.md §1.4.2); `root` is the
/// checker of the top level.
fn conditions(
    table: &Spanned<BTreeMap<Text, RawCondition>>,
    root: &Checker<'_>,
    env: &Environment,
    hull: &Hull,
) -> Result<Vec<LoadingCondition>, InputError> {
    if table.get_ref().is_empty() {
        return Err(root.key_error(
            "condition",
            table.span(),
            "at least one loading condition [condition.<name>] (e.g. laden, ballast)",
        ));
    }
    let parent = root.table("condition");
    let max_draft = MAX_DRAFT_PER_LPP * hull.l_pp;
    table
        .get_ref()
        .iter()
        .map(|(name, r)| {
            parent.non_empty(name.get_ref(), name, "loading condition name")?;
            let c = parent.table(name.get_ref());
            let mut cond = LoadingCondition {
                name: name.get_ref().clone(),
                draft: c.within(
                    "draft_m",
                    &r.draft_m,
                    Interval {
                        lo: Bound::Open(0.0),
                        hi: Bound::Closed(max_draft),
                    },
                    "m",
                    "even-keel draft; at most 0.1 length_pp_m, as the study has no depth key",
                )?,
                c_b: c.within(
                    "block_coefficient",
                    &r.block_coefficient,
                    Interval {
                        lo: Bound::Open(0.3),
                        hi: Bound::Closed(1.0),
                    },
                    "",
                    "block coefficient C_b",
                )?,
                form_k: c.fraction_closed_open(
                    "form_factor",
                    &r.form_factor,
                    "form factor k of 1 + k",
                )?,
                c_w_ref: c.at_least(
                    "wave_coefficient_ref",
                    &r.wave_coefficient_ref,
                    0.0,
                    "",
                    "residual resistance coefficient at froude_ref",
                )?,
                a_t: c.positive(
                    "transverse_area_m2",
                    &r.transverse_area_m2,
                    "m2",
                    "transverse area above water",
                )?,
                wake: c.fraction_closed_open(
                    "wake_fraction",
                    &r.wake_fraction,
                    "Taylor wake fraction w",
                )?,
                thrust_deduction: c.fraction_closed_open(
                    "thrust_deduction",
                    &r.thrust_deduction,
                    "thrust deduction fraction t_p",
                )?,
                k: [0.0; 3],
            };
            cond.k = fit_condition(env, hull, &cond).map_err(|e| {
                parent.key_error(
                    name.get_ref(),
                    name.span(),
                    format!("data from which the resistance regression (P19) can be fitted ({e})"),
                )
            })?;
            Ok(cond)
        })
        .collect()
}

/// `[als_drag]` (MODEL.md §1.4.3).
fn als_drag(
    r: &RawAlsDrag,
    c: &Checker<'_>,
    hull: &Hull,
    conditions: &[LoadingCondition],
) -> Result<AlsDrag, InputError> {
    let wetted = conditions
        .iter()
        .map(|cond| wetted_surface(hull, cond))
        .fold(hull.l_pp * hull.beam, f64::min);
    Ok(AlsDrag {
        a_cov: c.within(
            "covered_area_m2",
            &r.covered_area_m2,
            Interval {
                lo: Bound::Open(0.0),
                hi: Bound::Closed(wetted),
            },
            "m2",
            "air-covered bottom; at most L_pp B and every wetted surface",
        )?,
        dr_max: c.in_range(
            "max_drag_reduction",
            &r.max_drag_reduction,
            0.0,
            1.0,
            "",
            "maximum local friction reduction",
        )?,
        t_0: c.positive(
            "saturation_thickness_m",
            &r.saturation_thickness_m,
            "m",
            "air-layer saturation thickness",
        )?,
    })
}

/// `[propeller]` (MODEL.md §1.2, §1.5): Wageningen B-series within its regression's range.
fn propeller(r: &RawPropeller, c: &Checker<'_>) -> Result<Propeller, InputError> {
    Ok(Propeller {
        diameter: c.positive("diameter_m", &r.diameter_m, "m", "propeller diameter")?,
        blades: c.integer(
            "blades",
            &r.blades,
            Interval::closed(Z_RANGE.0, Z_RANGE.1),
            "number of blades Z, Wageningen B-series range",
        )?,
        ear: c.in_range(
            "expanded_area_ratio",
            &r.expanded_area_ratio,
            EAR_RANGE.0,
            EAR_RANGE.1,
            "",
            "expanded area ratio A_E/A_0, Wageningen B-series range",
        )?,
        pitch_ratio: c.in_range(
            "pitch_ratio",
            &r.pitch_ratio,
            PD_RANGE.0,
            PD_RANGE.1,
            "",
            "pitch ratio P/D, Wageningen B-series range",
        )?,
        eta_r: c.within(
            "relative_rotative_efficiency",
            &r.relative_rotative_efficiency,
            Interval {
                lo: Bound::Open(0.0),
                hi: Bound::Closed(MAX_RELATIVE_ROTATIVE_EFFICIENCY),
            },
            "",
            "relative rotative efficiency eta_R; may exceed 1 behind a single-screw hull",
        )?,
        eta_s: c.fraction_open_closed(
            "shaft_efficiency",
            &r.shaft_efficiency,
            "shaft-line efficiency",
        )?,
        inertia: c.positive(
            "rotating_inertia_kg_m2",
            &r.rotating_inertia_kg_m2,
            "kg m2",
            "rotating inertia of engine, shaft and propeller",
        )?,
    })
}

/// `[engine]` (MODEL.md §1.7).
fn engine(r: &RawEngine, c: &Checker<'_>) -> Result<Engine, InputError> {
    Ok(Engine {
        cylinders: c.integer(
            "cylinders",
            &r.cylinders,
            Interval::at_least(1.0),
            "number of cylinders",
        )?,
        bore: c.positive("bore_m", &r.bore_m, "m", "cylinder bore")?,
        stroke: c.positive("stroke_m", &r.stroke_m, "m", "piston stroke")?,
        n_mcr: c.positive(
            "mcr_speed_rpm",
            &r.mcr_speed_rpm,
            "rpm",
            "engine speed at MCR",
        )? / S_PER_MIN,
        p_mcr: c.positive("mcr_power_kw", &r.mcr_power_kw, "kW", "brake power at MCR")? * W_PER_KW,
        imep_mcr: c.positive("imep_mcr_bar", &r.imep_mcr_bar, "bar", "IMEP at full rack")?
            * PA_PER_BAR,
        lhv: c.positive(
            "fuel_lhv_mj_per_kg",
            &r.fuel_lhv_mj_per_kg,
            "MJ/kg",
            "fuel lower heating value",
        )? * J_PER_MJ,
        eta_i0: c.fraction_open_closed(
            "indicated_efficiency",
            &r.indicated_efficiency,
            "nominal indicated efficiency",
        )?,
        fmep_0: c.at_least(
            "fmep_constant_bar",
            &r.fmep_constant_bar,
            0.0,
            "bar",
            "constant FMEP term",
        )? * PA_PER_BAR,
        fmep_n: c.at_least(
            "fmep_speed_bar",
            &r.fmep_speed_bar,
            0.0,
            "bar",
            "speed-squared FMEP term",
        )? * PA_PER_BAR,
        fmep_f: c.at_least(
            "fmep_rack_bar",
            &r.fmep_rack_bar,
            0.0,
            "bar",
            "fuel-rack FMEP term",
        )? * PA_PER_BAR,
        afr_0: c.positive(
            "afr_zero",
            &r.afr_zero,
            "",
            "air-fuel ratio of zero combustion efficiency",
        )?,
        afr_s: c.positive(
            "afr_scale",
            &r.afr_scale,
            "",
            "air-fuel ratio scale of the combustion efficiency",
        )?,
        eta_c_min: c.fraction_open_closed(
            "min_relative_efficiency",
            &r.min_relative_efficiency,
            "floor of the relative thermal efficiency",
        )?,
        xi_w: c.fraction_closed_open(
            "heat_loss_fraction",
            &r.heat_loss_fraction,
            "heat-loss fraction of the fuel energy",
        )?,
        t_ref: c.positive(
            "reference_temperature_k",
            &r.reference_temperature_k,
            "K",
            "reference temperature of the cylinder energy balance",
        )?,
        t_s: c.positive(
            "scavenge_temperature_k",
            &r.scavenge_temperature_k,
            "K",
            "scavenge-air temperature",
        )?,
        v_ar: c.positive(
            "scavenge_receiver_volume_m3",
            &r.scavenge_receiver_volume_m3,
            "m3",
            "scavenge receiver volume",
        )?,
        v_er: c.positive(
            "exhaust_receiver_volume_m3",
            &r.exhaust_receiver_volume_m3,
            "m3",
            "exhaust receiver volume",
        )?,
        mu_a_e: c.positive(
            "cylinder_flow_area_m2",
            &r.cylinder_flow_area_m2,
            "m2",
            "effective flow area of the cylinders",
        )?,
        mu_a_t: c.positive(
            "turbine_flow_area_m2",
            &r.turbine_flow_area_m2,
            "m2",
            "effective flow area of the turbine",
        )?,
        eta_ic: c.fraction_open_closed(
            "compressor_efficiency",
            &r.compressor_efficiency,
            "compressor isentropic efficiency",
        )?,
        eta_it: c.fraction_open_closed(
            "turbine_efficiency",
            &r.turbine_efficiency,
            "turbine isentropic efficiency",
        )?,
        dp_cool_mcr: c.at_least(
            "cooler_pressure_drop_mcr_pa",
            &r.cooler_pressure_drop_mcr_pa,
            0.0,
            "Pa",
            "charge-air cooler pressure drop at MCR",
        )?,
        tau_tc: c.positive(
            "turbocharger_time_constant_s",
            &r.turbocharger_time_constant_s,
            "s",
            "turbocharger power lag",
        )?,
        f_max: c.at_least(
            "max_fuel_rack",
            &r.max_fuel_rack,
            1.0,
            "",
            "maximum fuel-rack index; 1 is the MCR rack",
        )?,
        g_nom: c.positive(
            "nominal_air_flow_kg_per_s",
            &r.nominal_air_flow_kg_per_s,
            "kg/s",
            "nominal engine air flow",
        )?,
    })
}

/// `[air_distribution]` (MODEL.md §1.8), with the pipe diameter from the design start.
fn air_distribution(
    r: &RawAirDistribution,
    c: &Checker<'_>,
    design: &DesignSpace,
) -> Result<AirDistribution, InputError> {
    let mu_v0 = c.fraction_open_closed(
        "valve_discharge_coefficient",
        &r.valve_discharge_coefficient,
        "valve discharge coefficient mu_v0 at r = 1",
    )?;
    Ok(AirDistribution {
        length: c.positive("pipe_length_m", &r.pipe_length_m, "m", "pipe length")?,
        diameter: design.d_pipe.start,
        roughness: c.at_least(
            "pipe_roughness_m",
            &r.pipe_roughness_m,
            0.0,
            "m",
            "absolute wall roughness; 0 is hydraulically smooth",
        )?,
        // In range [3, 200] and whole, so the conversion is exact.
        nodes: c.integer(
            "pipe_nodes",
            &r.pipe_nodes,
            Interval::closed(PIPE_NODES.0, PIPE_NODES.1),
            "pipe nodes N of the method of lines; at most 200 because the transient solver's \
             dense Jacobian grows as N³ (a 600 s scenario takes up to ~20 s at N = 200)",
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
        tau_v: c.positive(
            "valve_time_constant_s",
            &r.valve_time_constant_s,
            "s",
            "valve actuator time constant",
        )?,
        cda_inj: c.positive(
            "injector_effective_area_m2",
            &r.injector_effective_area_m2,
            "m2",
            "effective injector area",
        )?,
    })
}

/// `[assist]` (MODEL.md §1.9.4, §1.10), with rating and droop gain from the design start.
fn assist(
    r: &RawAssist,
    c: &Checker<'_>,
    design: &DesignSpace,
    engine: &Engine,
) -> Result<Assist, InputError> {
    // A genset cannot turn more than the fuel's heating value into electricity.
    let min_sfoc = G_PER_KWH_PER_KG_PER_J / engine.lhv;
    let sfoc = c.within(
        "genset_sfoc_g_per_kwh",
        &r.genset_sfoc_g_per_kwh,
        Interval {
            lo: Bound::Open(min_sfoc),
            hi: Bound::Unbounded,
        },
        "g/kWh",
        "genset SFOC; above 3.6e9/LHV, i.e. efficiency below 100 %",
    )?;
    Ok(Assist {
        w_as_max: design.assist_rating.start,
        eta_el: c.fraction_open_closed(
            "motor_efficiency",
            &r.motor_efficiency,
            "motor and converter efficiency",
        )?,
        sfoc_gen: sfoc / G_PER_KWH_PER_KG_PER_J,
        k_d: design.droop_gain.start,
        k_pa: c.at_least(
            "astatic_kp_w_per_pa",
            &r.astatic_kp_w_per_pa,
            0.0,
            "W/Pa",
            "astatic PI proportional gain",
        )?,
        k_ia: c.at_least(
            "astatic_ki_w_per_pa_s",
            &r.astatic_ki_w_per_pa_s,
            0.0,
            "W/(Pa s)",
            "astatic PI integral gain",
        )?,
    })
}

/// `[controllers]` (MODEL.md §1.9); speed references need n_min < n_MCR < n_max.
fn controllers(
    r: &RawControllers,
    c: &Checker<'_>,
    engine: &Engine,
) -> Result<Controllers, InputError> {
    let n_mcr_rpm = engine.n_mcr * S_PER_MIN;
    let n_min = c.within(
        "min_speed_rpm",
        &r.min_speed_rpm,
        Interval {
            lo: Bound::Open(0.0),
            hi: Bound::Open(n_mcr_rpm),
        },
        "rpm",
        "lowest engine speed reference; below engine.mcr_speed_rpm",
    )?;
    let n_max = c.within(
        "max_speed_rpm",
        &r.max_speed_rpm,
        Interval {
            lo: Bound::Open(n_mcr_rpm),
            hi: Bound::Unbounded,
        },
        "rpm",
        "highest engine speed reference; above engine.mcr_speed_rpm",
    )?;
    Ok(Controllers {
        k_pn: c.at_least(
            "governor_kp",
            &r.governor_kp,
            0.0,
            "",
            "governor proportional gain, per unit speed error",
        )?,
        k_in: c.at_least(
            "governor_ki_per_s",
            &r.governor_ki_per_s,
            0.0,
            "1/s",
            "governor integral gain",
        )?,
        k_dn: c.at_least(
            "governor_kd_s",
            &r.governor_kd_s,
            0.0,
            "s",
            "governor derivative gain",
        )?,
        tau_d: c.positive(
            "derivative_filter_s",
            &r.derivative_filter_s,
            "s",
            "derivative filter time constant",
        )?,
        t_aw: c.positive(
            "anti_windup_s",
            &r.anti_windup_s,
            "s",
            "anti-windup time constant",
        )?,
        k_pv: c.at_least(
            "valve_kp",
            &r.valve_kp,
            0.0,
            "",
            "bypass-valve proportional gain, per unit of G_nom",
        )?,
        k_iv: c.at_least(
            "valve_ki_per_s",
            &r.valve_ki_per_s,
            0.0,
            "1/s",
            "bypass-valve integral gain",
        )?,
        k_pvs: c.at_least(
            "speed_kp",
            &r.speed_kp,
            0.0,
            "",
            "ship-speed proportional gain",
        )?,
        k_ivs: c.at_least(
            "speed_ki_per_s",
            &r.speed_ki_per_s,
            0.0,
            "1/s",
            "ship-speed integral gain",
        )?,
        n_min: n_min / S_PER_MIN,
        n_max: n_max / S_PER_MIN,
        scavenge_limiter: r.scavenge_limiter,
    })
}

/// `[limits]` (MODEL.md §4.3, §4.5) and J_max, with the bleed limit from the design start.
fn limits(
    r: &RawLimits,
    c: &Checker<'_>,
    design: &DesignSpace,
) -> Result<(Limits, f64), InputError> {
    let limits = Limits {
        afr_min: c.positive("min_afr", &r.min_afr, "", "minimum steady air-fuel ratio")?,
        t_exh_max: c.positive(
            "max_exhaust_temperature_k",
            &r.max_exhaust_temperature_k,
            "K",
            "maximum exhaust receiver temperature",
        )?,
        dps_max: c.positive(
            "max_scavenge_deficit_pa",
            &r.max_scavenge_deficit_pa,
            "Pa",
            "maximum steady scavenge-pressure deficit",
        )?,
        u_pipe_max: c.positive(
            "max_pipe_velocity_m_per_s",
            &r.max_pipe_velocity_m_per_s,
            "m/s",
            "maximum air velocity in the pipe",
        )?,
        beta_lim: design.bleed_limit.start,
        afr_min_tr: c.positive(
            "min_afr_transient",
            &r.min_afr_transient,
            "",
            "minimum transient air-fuel ratio",
        )?,
        dps_max_tr: c.positive(
            "max_scavenge_dip_transient_pa",
            &r.max_scavenge_dip_transient_pa,
            "Pa",
            "maximum transient scavenge-pressure dip",
        )?,
        dn_max_tr: c.within(
            "max_speed_deviation_transient",
            &r.max_speed_deviation_transient,
            Interval::UNIT_OPEN_CLOSED,
            "",
            "maximum transient |n - n_ref|/n_MCR",
        )?,
        t_settle_max: c.positive(
            "max_settling_time_s",
            &r.max_settling_time_s,
            "s",
            "maximum settling time",
        )?,
    };
    let j_max = c.positive(
        "max_advance_ratio",
        &r.max_advance_ratio,
        "",
        "highest propeller advance ratio J in scope",
    )?;
    Ok((limits, j_max))
}

/// `[fuel]`.
fn fuel(r: &RawFuel, c: &Checker<'_>) -> Result<Fuel, InputError> {
    Ok(Fuel {
        name: c.non_empty("name", &r.name, "fuel name")?,
        carbon_factor: c.within(
            "carbon_factor_t_co2_per_t",
            &r.carbon_factor_t_co2_per_t,
            Interval {
                lo: Bound::Open(0.0),
                hi: Bound::Closed(MAX_CARBON_FACTOR),
            },
            "t CO2/t",
            "fuel carbon factor; at most 44/12 (pure carbon)",
        )?,
    })
}

/// `[economics]`: prices and cost coefficients in USD, assist cost converted to USD/W.
fn economics(r: &RawEconomics, c: &Checker<'_>) -> Result<Economics, InputError> {
    let pipe = c.table("pipe_cost_usd_per_m");
    let p = &r.pipe_cost_usd_per_m;
    Ok(Economics {
        fuel_price_per_t: c.positive(
            "fuel_price_usd_per_t",
            &r.fuel_price_usd_per_t,
            "USD/t",
            "fuel price",
        )?,
        fixed_cost: c.at_least(
            "fixed_cost_usd",
            &r.fixed_cost_usd,
            0.0,
            "USD",
            "fixed cost of injectors, valve, controls and installation",
        )?,
        pipe_cost_per_m: [
            pipe.at_least(
                "constant",
                &p.constant,
                0.0,
                "USD/m",
                "pipe cost per metre, constant term",
            )?,
            pipe.at_least(
                "per_m_diameter",
                &p.per_m_diameter,
                0.0,
                "USD/m2",
                "pipe cost per metre, term per m of diameter",
            )?,
            pipe.at_least(
                "per_m2_diameter",
                &p.per_m2_diameter,
                0.0,
                "USD/m3",
                "pipe cost per metre, term per m2 of diameter",
            )?,
        ],
        assist_cost_per_w: c.at_least(
            "assist_cost_usd_per_kw",
            &r.assist_cost_usd_per_kw,
            0.0,
            "USD/kW",
            "assist motor and converter cost per kW of rating",
        )? / W_PER_KW,
        discount_rate: c.fraction_closed_open(
            "discount_rate",
            &r.discount_rate,
            "discount rate per year",
        )?,
        life_yr: c.integer(
            "life_yr",
            &r.life_yr,
            Interval::closed(LIFE_YR.0, LIFE_YR.1),
            "economic life in whole years",
        )?,
    })
}

/// `[optimiser]`: objective and policy by name, whole-number seed and budgets.
fn optimiser(r: &RawOptimiser, c: &Checker<'_>) -> Result<OptimiserSettings, InputError> {
    let objectives = [Objective::FuelSaving, Objective::NetPresentValue].map(|o| (o.name(), o));
    let policies = [Policy::Reference, Policy::BestBleed].map(|p| (p.label(), p));
    // Every count below is a whole number within a small closed range (the seed within
    // [0, 1e15]), so the conversions from f64 are exact.
    let count = |key: &str, value: &Spanned<f64>, (lo, hi): (f64, f64), what: &str| {
        c.integer(key, value, Interval::closed(lo, hi), what)
            .map(|n| n as usize)
    };
    Ok(OptimiserSettings {
        objective: c.choice(
            "objective",
            &r.objective,
            &objectives,
            "fuel: annual net fuel saving, npv: net present value",
        )?,
        policy: c.choice(
            "policy",
            &r.policy,
            &policies,
            "operating policy of the profile evaluation",
        )?,
        seed: c.integer(
            "seed",
            &r.seed,
            Interval::closed(0.0, MAX_SEED),
            "random seed of the search methods",
        )? as u64,
        particles: count(
            "particles",
            &r.particles,
            PARTICLES,
            "particles of the particle swarm",
        )?,
        iterations: count(
            "iterations",
            &r.iterations,
            ITERATIONS,
            "particle-swarm generations",
        )?,
        nelder_mead_iterations: count(
            "nelder_mead_iterations",
            &r.nelder_mead_iterations,
            NELDER_MEAD_ITERATIONS,
            "Nelder-Mead iterations; 0: no polish",
        )?,
        surrogate_iterations: count(
            "surrogate_iterations",
            &r.surrogate_iterations,
            SURROGATE_ITERATIONS,
            "surrogate trust-region iterations; 0: none",
        )?,
        map_points: count(
            "map_points",
            &r.map_points,
            MAP_POINTS,
            "grid points per axis of the design maps",
        )?,
    })
}

/// `[design]`: bounds inside each variable's physical domain, min ≤ start ≤ max.
fn design(r: &RawDesign, c: &Checker<'_>) -> Result<DesignSpace, InputError> {
    Ok(DesignSpace {
        d_pipe: design_var(
            &r.d_pipe_m,
            &c.table("d_pipe_m"),
            Interval::POSITIVE,
            1.0,
            "m",
            "pipe diameter",
        )?,
        bleed_limit: design_var(
            &r.bleed_limit,
            &c.table("bleed_limit"),
            Interval::UNIT_CLOSED_OPEN,
            1.0,
            "",
            "bleed limit, fraction of G_nom",
        )?,
        assist_rating: design_var(
            &r.assist_rating_kw,
            &c.table("assist_rating_kw"),
            Interval::at_least(0.0),
            W_PER_KW,
            "kW",
            "assist rating",
        )?,
        droop_gain: design_var(
            &r.droop_gain_w_per_pa,
            &c.table("droop_gain_w_per_pa"),
            Interval::POSITIVE,
            1.0,
            "W/Pa",
            "droop gain",
        )?,
        assist_law: law_choice(&r.assist_law, &c.table("assist_law"))?,
    })
}

/// One continuous design variable; `scale` converts the file's unit to SI.
fn design_var(
    r: &RawVar,
    c: &Checker<'_>,
    domain: Interval,
    scale: f64,
    unit: &str,
    what: &str,
) -> Result<DesignVar, InputError> {
    let min = c.within(
        "min",
        &r.min,
        domain,
        unit,
        &format!("lower bound of the {what}"),
    )?;
    c.within(
        "max",
        &r.max,
        domain,
        unit,
        &format!("upper bound of the {what}"),
    )?;
    let max = c.at_least(
        "max",
        &r.max,
        min,
        unit,
        &format!("upper bound of the {what}; not below min"),
    )?;
    let start = c.in_range(
        "start",
        &r.start,
        min,
        max,
        unit,
        &format!("start value of the {what}; between min and max"),
    )?;
    Ok(DesignVar {
        start: start * scale,
        min: min * scale,
        max: max * scale,
        fixed: r.fixed,
    })
}

/// The assist-law choice: non-empty, no repeats, start among the choices.
fn law_choice(r: &RawLaw, c: &Checker<'_>) -> Result<LawChoice, InputError> {
    let laws = [AssistLaw::None, AssistLaw::Droop, AssistLaw::Astatic].map(|l| (l.name(), l));
    if r.choices.get_ref().is_empty() {
        return Err(c.error_at(
            "choices",
            r.choices.span(),
            "a non-empty array of assist laws (\"none\", \"droop\", \"astatic\")",
        ));
    }
    let mut choices = Vec::new();
    for item in r.choices.get_ref() {
        let law = c.choice("choices", item, &laws, "assist law")?;
        if choices.contains(&law) {
            return Err(c.error_at("choices", item.span(), "each assist law at most once"));
        }
        choices.push(law);
    }
    let listed: Vec<(&str, AssistLaw)> = choices.iter().map(|l| (l.name(), *l)).collect();
    let start = c.choice("start", &r.start, &listed, "start law; one of the choices")?;
    Ok(LawChoice { start, choices })
}

/// The `[[scenario]]` entries (MODEL.md §4.5).
fn scenarios(
    raw: &[RawScenario],
    c: &Checker<'_>,
    conditions: &[LoadingCondition],
) -> Result<Vec<Scenario>, InputError> {
    let mut out: Vec<Scenario> = Vec::with_capacity(raw.len());
    for (i, r) in raw.iter().enumerate() {
        let c = c.element("scenario", i);
        let name = c.non_empty("name", &r.name, "scenario name")?;
        if let Some(j) = out.iter().position(|s| s.name == name) {
            return Err(c.error_at(
                "name",
                r.name.span(),
                format!("a unique name (scenario[{j}] is also called {name:?})"),
            ));
        }
        let kinds = [ScenarioKind::SwitchOn, ScenarioKind::SwitchOff].map(|k| (k.name(), k));
        let kind = c.choice("kind", &r.kind, &kinds, "scenario kind")?;
        let modes = [ControlMode::EngineSpeed, ControlMode::ShipSpeed].map(|m| (m.name(), m));
        let mode = c.choice(
            "mode",
            &r.mode,
            &modes,
            "n: constant engine speed, v: constant ship speed",
        )?;
        let laws = [AssistLaw::Droop, AssistLaw::Astatic].map(|l| (l.name(), l));
        let assist = c.choice("assist", &r.assist, &laws, "assist law")?;
        let names: Vec<(&str, &str)> = conditions
            .iter()
            .map(|k| (k.name.as_str(), k.name.as_str()))
            .collect();
        let condition = c.choice(
            "condition",
            &r.condition,
            &names,
            "a loading condition of [condition]",
        )?;
        let speed = kn_to_mps(c.positive("speed_kn", &r.speed_kn, "kn", "initial ship speed")?);
        let bleed_fraction = c.fraction_closed_open(
            "bleed_fraction",
            &r.bleed_fraction,
            "bleed fraction of G_nom at t_on",
        )?;
        let t_on = c.at_least("t_on_s", &r.t_on_s, 0.0, "s", "switch-on time")?;
        let t_off = match (kind, &r.t_off_s) {
            (ScenarioKind::SwitchOn, None) => None,
            (ScenarioKind::SwitchOn, Some(t)) => {
                return Err(c.error_at(
                    "t_off_s",
                    t.span(),
                    "absent for kind = \"switch-on\" (only switch-off scenarios switch off)",
                ))
            }
            (ScenarioKind::SwitchOff, None) => {
                return Err(c.key_error(
                    "t_off_s",
                    r.kind.span(),
                    format!(
                        "required for kind = \"switch-off\": > t_on_s = {} s",
                        format_number(t_on)
                    ),
                ))
            }
            (ScenarioKind::SwitchOff, Some(t)) => Some(c.within(
                "t_off_s",
                t,
                Interval {
                    lo: Bound::Closed(t_on + MIN_SCENARIO_WINDOW_S),
                    hi: Bound::Closed(MAX_SCENARIO_END_S - MIN_SCENARIO_WINDOW_S),
                },
                "s",
                "switch-off time; at least 1 s after t_on_s, so the switch-on has samples",
            )?),
        };
        let t_end = c.within(
            "t_end_s",
            &r.t_end_s,
            Interval {
                lo: Bound::Closed(t_off.unwrap_or(t_on) + MIN_SCENARIO_WINDOW_S),
                hi: Bound::Closed(MAX_SCENARIO_END_S),
            },
            "s",
            if t_off.is_some() {
                "end of the run; at least 1 s after t_off_s and at most one day (the 0.1 s output grid is kept in memory)"
            } else {
                "end of the run; at least 1 s after t_on_s and at most one day (the 0.1 s output grid is kept in memory)"
            },
        )?;
        out.push(Scenario {
            name,
            kind,
            mode,
            assist,
            condition: condition.to_string(),
            speed,
            bleed_fraction,
            t_on,
            t_off,
            t_end,
        });
    }
    Ok(out)
}
