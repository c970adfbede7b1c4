//! Phase two of a study file: range checks and unit conversion of the raw structs into the SI
//! parameters of `crate::params` (MODEL.md §3), the design space and the scenarios (MODEL.md §4.5).

use std::path::Path;

use toml::Spanned;

use super::condition::RELATIVE_ROTATIVE_EFFICIENCY;
use super::input::{format_number, Bound, Checker, InputError, Interval};
use super::raw::{
    RawAirDistribution, RawAlsDrag, RawAssist, RawControllers, RawDesign, RawEconomics, RawEngine,
    RawEnvironment, RawFuel, RawHull, RawLaw, RawLimits, RawOptimiser, RawPropeller, RawScenario,
    RawStudy, RawVar,
};
use super::{
    ControlMode, DesignSpace, DesignVar, Economics, Fuel, LawChoice, Objective, OptimiserSettings,
    Scenario, ScenarioKind, Study,
};
use crate::design::GAINS;
use crate::evaluate::Policy;
use crate::model::assist::AssistLaw;
use crate::model::hull::{fit_range, wetted_surface};
use crate::model::propeller::{EAR_RANGE, PD_RANGE, Z_RANGE};
use crate::params::{
    AirDistribution, AlsDrag, Assist, Controllers, Engine, Environment, Hull, Limits,
    LoadingCondition, Plant, Propeller,
};
use crate::units::{kn_to_mps, mps_to_kn};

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
/// Largest magnitude of the correlation allowance C_A (ITTC values are of order ±5e-4).
const MAX_CORRELATION_ALLOWANCE: f64 = 1e-3;
/// Smallest air-covered area [m²]: a smaller one cannot host an injector row.
const MIN_COVERED_AREA_M2: f64 = 1.0;
/// Range of the number of cylinders of a two-stroke main engine (4 to 14 in production; 3 for
/// the smallest).
const CYLINDERS: (f64, f64) = (3.0, 14.0);
/// Largest pipe roughness as a fraction of the smallest design pipe diameter
/// (`design.d_pipe_m.min`): ε/d = 0.01 is far rougher than any commercial pipe (steel
/// ≈ 4.5e-5 m) and well inside the Moody chart (ε/d ≤ 0.05) on which the Colebrook–White
/// friction factor (MODEL.md §1.8.6, §5.2) rests; at 1e300 m the friction factor degenerates and
/// the pipe pressure drop read 0.
const MAX_RELATIVE_ROUGHNESS: f64 = 0.01;
/// Range of the fuel-to-electricity efficiency of the gensets that power the assist, which sets
/// the range of `genset_sfoc_g_per_kwh` = 3.6e9/(η LHV): 0.2 (a small, part-loaded set) to 0.6
/// (beyond any diesel genset), i.e. about 140–420 g/kWh for marine diesel oil.
const GENSET_EFFICIENCY: (f64, f64) = (0.2, 0.6);
/// Lowest engine speed reference, as a fraction of n_MCR (dead slow is about 0.25).
const MIN_SPEED_REFERENCE: f64 = 0.1;
/// Highest engine speed reference, as a fraction of n_MCR (overspeed trips near 1.1–1.2).
const MAX_SPEED_REFERENCE: f64 = 1.2;
/// Largest bleed fraction a scenario may command, as the design bleed limit's domain: bleeding
/// more than half the engine's air leaves no scavenge margin.
const MAX_SCENARIO_BLEED: f64 = 0.5;
/// CO₂ of pure carbon, 44/12 kg per kg: no fuel emits more.
const MAX_CARBON_FACTOR: f64 = 44.0 / 12.0;
/// Range of the number of pipe nodes N of the method of lines (MODEL.md §1.8.4). The upper limit
/// bounds the run time of a transient, whose work grows with N: the Radau IIA integrator factors
/// the banded pipe block and the Schur complement of the 11 lumped states (src/solve/ode/linear.rs),
/// O(N) per factorisation, and each finite-difference Jacobian costs a fixed number of right-hand
/// sides of O(N) each. Measured on a 2-core CI-class machine, the reference study's 600 s
/// switch-on and switch-off at constant ship speed takes 0.21 s of CPU at N = 200 (about 10,600
/// right-hand sides, 56 Jacobians); 200 nodes are far finer than the pipe's acoustics need.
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
/// Range of the number of grid points per axis of the design maps: at 40, the six maps of four
/// free variables hold 6 × 40² = 9,600 designs.
const MAP_POINTS: (f64, f64) = (3.0, 40.0);
/// Worst-case design evaluations of one assist law's search,
/// E = particles × (iterations + 1) + 6 × nelder_mead_iterations + 15 × surrogate_iterations
/// (a Nelder–Mead iteration evaluates at most d + 2 = 6 points for the d = 4 design variables, a
/// surrogate iteration at most its (d + 1)(d + 2)/2 = 15-point design of experiments). The cap
/// is E ≤ 12,000 per law: a design over the shipped 19-bin profile takes about 5 ms on 2 cores
/// (583 in 2.9 s), so two laws take at most about 2 minutes, plus under a minute for the design
/// maps (9,600 designs at 40 points); the shipped study's E is 741. The time grows with the
/// profile's bins (at most 10,000).
pub(super) const MAX_SEARCH_EVALUATIONS: usize = 12_000;

/// The whole study.
pub(super) fn study(raw: RawStudy, c: &Checker<'_>, path: &Path) -> Result<Study, InputError> {
    let head = c.table("study");
    let name = head.identifier(
        "name",
        &raw.study.name,
        "study name, it names the default report folder reports/<name>",
    )?;
    let description = raw
        .study
        .description
        .as_ref()
        .map(|d| d.get_ref().clone())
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
    let propeller = propeller(&raw.propeller, &c.table("propeller"))?;
    let conditions = super::condition::conditions(&raw.condition, c, &env, &hull, &propeller)?;
    let als_drag = als_drag(&raw.als_drag, &c.table("als_drag"), &hull, &conditions)?;
    let engine = engine(&raw.engine, &c.table("engine"))?;
    let air = air_distribution(&raw.air_distribution, &c.table("air_distribution"), &design)?;
    let assist = assist(&raw.assist, &c.table("assist"), &design, &engine)?;
    let controllers = controllers(&raw.controllers, &c.table("controllers"), &engine)?;
    let design = DesignSpace {
        gains: gain_space(
            &raw.design,
            &c.table("design"),
            &raw.controllers,
            &c.table("controllers"),
        )?,
        ..design
    };
    let (limits, j_max) = limits(&raw.limits, &c.table("limits"), &design)?;
    let fuel = fuel(&raw.fuel, &c.table("fuel"))?;
    let economics = economics(&raw.economics, &c.table("economics"))?;
    let optimiser = optimiser(&raw.optimiser, &c.table("optimiser"))?;
    let regulation = match &raw.regulation {
        Some(r) => Some(super::regulation::regulation(r, &c.table("regulation"))?),
        None => None,
    };
    let scenarios = scenarios(&raw.scenario, c, &conditions)?;

    let plant = Plant {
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
    };
    super::plausibility::check(&plant, j_max, &raw, c)?;
    Ok(Study {
        name,
        path: path.to_path_buf(),
        description,
        plant,
        design,
        profile,
        fuel,
        economics,
        optimiser,
        regulation,
        scenarios,
        j_max,
    })
}

/// `[environment]` (MODEL.md §1.1).
fn environment(r: &RawEnvironment, c: &Checker<'_>) -> Result<Environment, InputError> {
    Ok(Environment {
        p_a: c.in_range(
            "ambient_pressure_pa",
            &r.ambient_pressure_pa,
            80000.0,
            110000.0,
            "Pa",
            "absolute ambient pressure",
        )?,
        t_a: c.in_range(
            "ambient_temperature_k",
            &r.ambient_temperature_k,
            250.0,
            330.0,
            "K",
            "ambient air temperature",
        )?,
        t_w: c.in_range(
            "sea_water_temperature_k",
            &r.sea_water_temperature_k,
            270.0,
            310.0,
            "K",
            "sea-water temperature",
        )?,
        g: c.in_range(
            "gravity_m_per_s2",
            &r.gravity_m_per_s2,
            9.7,
            9.9,
            "m/s2",
            "gravitational acceleration",
        )?,
        rho_w: c.in_range(
            "sea_water_density_kg_per_m3",
            &r.sea_water_density_kg_per_m3,
            990.0,
            1050.0,
            "kg/m3",
            "sea-water density",
        )?,
        nu_w: c.in_range(
            "sea_water_viscosity_m2_per_s",
            &r.sea_water_viscosity_m2_per_s,
            5.0e-7,
            2.0e-6,
            "m2/s",
            "sea-water kinematic viscosity",
        )?,
        rho_air_amb: c.in_range(
            "air_density_kg_per_m3",
            &r.air_density_kg_per_m3,
            1.0,
            1.5,
            "kg/m3",
            "ambient air density",
        )?,
    })
}

/// `[hull]` (MODEL.md §1.4.1, §1.3).
fn hull(r: &RawHull, c: &Checker<'_>) -> Result<Hull, InputError> {
    Ok(Hull {
        l_pp: c.in_range(
            "length_pp_m",
            &r.length_pp_m,
            50.0,
            450.0,
            "m",
            "length between perpendiculars",
        )?,
        beam: c.in_range("beam_m", &r.beam_m, 5.0, 80.0, "m", "moulded breadth")?,
        c_a: c.in_range(
            "correlation_allowance",
            &r.correlation_allowance,
            -MAX_CORRELATION_ALLOWANCE,
            MAX_CORRELATION_ALLOWANCE,
            "",
            "correlation allowance C_A",
        )?,
        fn_ref: c.in_range(
            "froude_ref",
            &r.froude_ref,
            0.05,
            0.5,
            "",
            "Froude number of the wave coefficient",
        )?,
        c_da: c.in_range(
            "wind_drag_coefficient",
            &r.wind_drag_coefficient,
            0.0,
            2.0,
            "",
            "wind drag coefficient C_DA",
        )?,
        m_add: c.in_range(
            "added_mass_fraction",
            &r.added_mass_fraction,
            0.0,
            0.5,
            "",
            "surge added-mass fraction",
        )?,
    })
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
                lo: Bound::Closed(MIN_COVERED_AREA_M2),
                hi: Bound::Closed(wetted),
            },
            "m2",
            "air-covered bottom; at least 1 m2, at most L_pp B and every wetted surface",
        )?,
        dr_max: c.in_range(
            "max_drag_reduction",
            &r.max_drag_reduction,
            0.0,
            1.0,
            "",
            "maximum local friction reduction",
        )?,
        t_0: c.in_range(
            "saturation_thickness_m",
            &r.saturation_thickness_m,
            0.0001,
            0.05,
            "m",
            "air-layer saturation thickness",
        )?,
    })
}

/// `[propeller]` (MODEL.md §1.2, §1.5): Wageningen B-series within its regression's range.
fn propeller(r: &RawPropeller, c: &Checker<'_>) -> Result<Propeller, InputError> {
    Ok(Propeller {
        diameter: c.in_range(
            "diameter_m",
            &r.diameter_m,
            1.0,
            12.0,
            "m",
            "propeller diameter",
        )?,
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
            Interval::closed(
                RELATIVE_ROTATIVE_EFFICIENCY.0,
                RELATIVE_ROTATIVE_EFFICIENCY.1,
            ),
            "",
            "relative rotative efficiency eta_R; may exceed 1 behind a single-screw hull",
        )?,
        eta_s: c.in_range(
            "shaft_efficiency",
            &r.shaft_efficiency,
            0.9,
            1.0,
            "",
            "shaft-line efficiency",
        )?,
        inertia: c.in_range(
            "rotating_inertia_kg_m2",
            &r.rotating_inertia_kg_m2,
            1000.0,
            10000000.0,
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
            Interval::closed(CYLINDERS.0, CYLINDERS.1),
            "number of cylinders of a two-stroke main engine",
        )?,
        bore: c.in_range("bore_m", &r.bore_m, 0.2, 1.1, "m", "cylinder bore")?,
        stroke: c.in_range("stroke_m", &r.stroke_m, 0.5, 4.0, "m", "piston stroke")?,
        n_mcr: c.in_range(
            "mcr_speed_rpm",
            &r.mcr_speed_rpm,
            50.0,
            300.0,
            "rpm",
            "engine speed at MCR",
        )? / S_PER_MIN,
        p_mcr: c.in_range(
            "mcr_power_kw",
            &r.mcr_power_kw,
            500.0,
            100000.0,
            "kW",
            "brake power at MCR",
        )? * W_PER_KW,
        imep_mcr: c.in_range(
            "imep_mcr_bar",
            &r.imep_mcr_bar,
            5.0,
            30.0,
            "bar",
            "IMEP at full rack",
        )? * PA_PER_BAR,
        lhv: c.in_range(
            "fuel_lhv_mj_per_kg",
            &r.fuel_lhv_mj_per_kg,
            18.0,
            50.0,
            "MJ/kg",
            "fuel lower heating value",
        )? * J_PER_MJ,
        eta_i0: c.in_range(
            "indicated_efficiency",
            &r.indicated_efficiency,
            0.3,
            0.7,
            "",
            "nominal indicated efficiency",
        )?,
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
        fmep_0: c.in_range(
            "fmep_constant_bar",
            &r.fmep_constant_bar,
            0.0,
            3.0,
            "bar",
            "constant FMEP term",
        )? * PA_PER_BAR,
        fmep_n: c.in_range(
            "fmep_speed_bar",
            &r.fmep_speed_bar,
            0.0,
            3.0,
            "bar",
            "speed-squared FMEP term",
        )? * PA_PER_BAR,
        fmep_f: c.in_range(
            "fmep_rack_bar",
            &r.fmep_rack_bar,
            0.0,
            3.0,
            "bar",
            "fuel-rack FMEP term",
        )? * PA_PER_BAR,
        afr_0: c.in_range(
            "afr_zero",
            &r.afr_zero,
            5.0,
            20.0,
            "",
            "air-fuel ratio of zero combustion efficiency",
        )?,
        afr_s: c.in_range(
            "afr_scale",
            &r.afr_scale,
            0.5,
            30.0,
            "",
            "air-fuel ratio scale of the combustion efficiency",
        )?,
        eta_c_min: c.in_range(
            "min_relative_efficiency",
            &r.min_relative_efficiency,
            0.01,
            1.0,
            "",
            "floor of the relative thermal efficiency",
        )?,
        xi_w: c.in_range(
            "heat_loss_fraction",
            &r.heat_loss_fraction,
            0.0,
            0.3,
            "",
            "heat-loss fraction of the fuel energy",
        )?,
        t_ref: c.in_range(
            "reference_temperature_k",
            &r.reference_temperature_k,
            250.0,
            330.0,
            "K",
            "reference temperature of the cylinder energy balance",
        )?,
        t_s: c.in_range(
            "scavenge_temperature_k",
            &r.scavenge_temperature_k,
            280.0,
            350.0,
            "K",
            "scavenge-air temperature",
        )?,
        v_ar: c.in_range(
            "scavenge_receiver_volume_m3",
            &r.scavenge_receiver_volume_m3,
            0.1,
            100.0,
            "m3",
            "scavenge receiver volume",
        )?,
        v_er: c.in_range(
            "exhaust_receiver_volume_m3",
            &r.exhaust_receiver_volume_m3,
            0.1,
            100.0,
            "m3",
            "exhaust receiver volume",
        )?,
        mu_a_e: c.in_range(
            "cylinder_flow_area_m2",
            &r.cylinder_flow_area_m2,
            0.0001,
            1.0,
            "m2",
            "effective flow area of the cylinders",
        )?,
        mu_a_t: c.in_range(
            "turbine_flow_area_m2",
            &r.turbine_flow_area_m2,
            0.0001,
            1.0,
            "m2",
            "effective flow area of the turbine",
        )?,
        eta_ic: c.in_range(
            "compressor_efficiency",
            &r.compressor_efficiency,
            0.3,
            1.0,
            "",
            "compressor isentropic efficiency",
        )?,
        eta_it: c.in_range(
            "turbine_efficiency",
            &r.turbine_efficiency,
            0.3,
            1.0,
            "",
            "turbine isentropic efficiency",
        )?,
        dp_cool_mcr: c.in_range(
            "cooler_pressure_drop_mcr_pa",
            &r.cooler_pressure_drop_mcr_pa,
            0.0,
            20000.0,
            "Pa",
            "charge-air cooler pressure drop at MCR",
        )?,
        tau_tc: c.in_range(
            "turbocharger_time_constant_s",
            &r.turbocharger_time_constant_s,
            0.1,
            60.0,
            "s",
            "turbocharger power lag",
        )?,
        f_max: c.in_range(
            "max_fuel_rack",
            &r.max_fuel_rack,
            1.0,
            1.5,
            "",
            "maximum fuel-rack index; 1 is the MCR rack",
        )?,
        g_nom: c.in_range(
            "nominal_air_flow_kg_per_s",
            &r.nominal_air_flow_kg_per_s,
            0.5,
            300.0,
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
    let mu_v0 = c.in_range(
        "valve_discharge_coefficient",
        &r.valve_discharge_coefficient,
        0.1,
        1.0,
        "",
        "valve discharge coefficient mu_v0 at r = 1",
    )?;
    Ok(AirDistribution {
        length: c.in_range(
            "pipe_length_m",
            &r.pipe_length_m,
            1.0,
            1000.0,
            "m",
            "pipe length",
        )?,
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
        tau_v: c.in_range(
            "valve_time_constant_s",
            &r.valve_time_constant_s,
            0.01,
            60.0,
            "s",
            "valve actuator time constant",
        )?,
        cda_inj: c.in_range(
            "injector_effective_area_m2",
            &r.injector_effective_area_m2,
            0.0001,
            1.0,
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
    // SFOC = 3.6e9 / (η_gen LHV) g/kWh for a genset of fuel-to-electricity efficiency η_gen.
    let sfoc_at = |eta: f64| G_PER_KWH_PER_KG_PER_J / (eta * engine.lhv);
    let sfoc = c.in_range(
        "genset_sfoc_g_per_kwh",
        &r.genset_sfoc_g_per_kwh,
        sfoc_at(GENSET_EFFICIENCY.1),
        sfoc_at(GENSET_EFFICIENCY.0),
        "g/kWh",
        "genset SFOC; 3.6e9/(eta LHV) for a genset efficiency eta in [0.2, 0.6]",
    )?;
    Ok(Assist {
        w_as_max: design.assist_rating.start,
        eta_el: c.in_range(
            "motor_efficiency",
            &r.motor_efficiency,
            0.3,
            1.0,
            "",
            "motor and converter efficiency",
        )?,
        sfoc_gen: sfoc / G_PER_KWH_PER_KG_PER_J,
        k_d: design.droop_gain.start,
        k_pa: c.in_range(
            "astatic_kp_w_per_pa",
            &r.astatic_kp_w_per_pa,
            0.0,
            1000.0,
            "W/Pa",
            "astatic PI proportional gain",
        )?,
        k_ia: c.in_range(
            "astatic_ki_w_per_pa_s",
            &r.astatic_ki_w_per_pa_s,
            0.0,
            1000.0,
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
            lo: Bound::Closed(MIN_SPEED_REFERENCE * n_mcr_rpm),
            hi: Bound::Open(n_mcr_rpm),
        },
        "rpm",
        "lowest engine speed reference; at least 0.1 and below engine.mcr_speed_rpm",
    )?;
    let n_max = c.within(
        "max_speed_rpm",
        &r.max_speed_rpm,
        Interval {
            lo: Bound::Open(n_mcr_rpm),
            hi: Bound::Closed(MAX_SPEED_REFERENCE * n_mcr_rpm),
        },
        "rpm",
        "highest engine speed reference; above engine.mcr_speed_rpm and at most 1.2 times it",
    )?;
    Ok(Controllers {
        k_pn: c.in_range(
            "governor_kp",
            &r.governor_kp,
            0.0,
            100.0,
            "",
            "governor proportional gain, per unit speed error",
        )?,
        k_in: c.in_range(
            "governor_ki_per_s",
            &r.governor_ki_per_s,
            0.0,
            100.0,
            "1/s",
            "governor integral gain",
        )?,
        k_dn: c.in_range(
            "governor_kd_s",
            &r.governor_kd_s,
            0.0,
            10.0,
            "s",
            "governor derivative gain",
        )?,
        tau_d: c.in_range(
            "derivative_filter_s",
            &r.derivative_filter_s,
            0.01,
            10.0,
            "s",
            "derivative filter time constant",
        )?,
        t_aw: c.in_range(
            "anti_windup_s",
            &r.anti_windup_s,
            0.01,
            100.0,
            "s",
            "anti-windup time constant",
        )?,
        k_pv: c.in_range(
            "valve_kp",
            &r.valve_kp,
            0.0,
            100.0,
            "",
            "bypass-valve proportional gain, per unit of G_nom",
        )?,
        k_iv: c.in_range(
            "valve_ki_per_s",
            &r.valve_ki_per_s,
            0.0,
            100.0,
            "1/s",
            "bypass-valve integral gain",
        )?,
        k_pvs: c.in_range(
            "speed_kp",
            &r.speed_kp,
            0.0,
            100.0,
            "",
            "ship-speed proportional gain",
        )?,
        k_ivs: c.in_range(
            "speed_ki_per_s",
            &r.speed_ki_per_s,
            0.0,
            10.0,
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
        afr_min: c.in_range(
            "min_afr",
            &r.min_afr,
            10.0,
            80.0,
            "",
            "minimum steady air-fuel ratio",
        )?,
        t_exh_max: c.in_range(
            "max_exhaust_temperature_k",
            &r.max_exhaust_temperature_k,
            500.0,
            1000.0,
            "K",
            "maximum exhaust receiver temperature",
        )?,
        dps_max: c.in_range(
            "max_scavenge_deficit_pa",
            &r.max_scavenge_deficit_pa,
            100.0,
            300000.0,
            "Pa",
            "maximum steady scavenge-pressure deficit",
        )?,
        u_pipe_max: c.in_range(
            "max_pipe_velocity_m_per_s",
            &r.max_pipe_velocity_m_per_s,
            1.0,
            150.0,
            "m/s",
            "maximum air velocity in the pipe",
        )?,
        beta_lim: design.bleed_limit.start,
        afr_min_tr: c.in_range(
            "min_afr_transient",
            &r.min_afr_transient,
            10.0,
            80.0,
            "",
            "minimum transient air-fuel ratio",
        )?,
        dps_max_tr: c.in_range(
            "max_scavenge_dip_transient_pa",
            &r.max_scavenge_dip_transient_pa,
            100.0,
            300000.0,
            "Pa",
            "maximum transient scavenge-pressure dip",
        )?,
        dn_max_tr: c.within(
            "max_speed_deviation_transient",
            &r.max_speed_deviation_transient,
            Interval::closed(1e-4, 0.5),
            "",
            "maximum transient |n - n_ref|/n_MCR",
        )?,
        t_settle_max: c.in_range(
            "max_settling_time_s",
            &r.max_settling_time_s,
            1.0,
            86400.0,
            "s",
            "maximum settling time",
        )?,
    };
    let j_max = c.in_range(
        "max_advance_ratio",
        &r.max_advance_ratio,
        0.1,
        1.6,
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
        fuel_price_per_t: c.in_range(
            "fuel_price_usd_per_t",
            &r.fuel_price_usd_per_t,
            100.0,
            5000.0,
            "USD/t",
            "fuel price",
        )?,
        fixed_cost: c.in_range(
            "fixed_cost_usd",
            &r.fixed_cost_usd,
            0.0,
            100000000.0,
            "USD",
            "fixed cost of injectors, valve, controls and installation",
        )?,
        pipe_cost_per_m: [
            pipe.in_range(
                "constant",
                &p.constant,
                0.0,
                100000.0,
                "USD/m",
                "pipe cost per metre, constant term",
            )?,
            pipe.in_range(
                "per_m_diameter",
                &p.per_m_diameter,
                0.0,
                1000000.0,
                "USD/m2",
                "pipe cost per metre, term per m of diameter",
            )?,
            pipe.in_range(
                "per_m2_diameter",
                &p.per_m2_diameter,
                0.0,
                1000000.0,
                "USD/m3",
                "pipe cost per metre, term per m2 of diameter",
            )?,
        ],
        assist_cost_per_w: c.in_range(
            "assist_cost_usd_per_kw",
            &r.assist_cost_usd_per_kw,
            0.0,
            10000.0,
            "USD/kW",
            "assist motor and converter cost per kW of rating",
        )? / W_PER_KW,
        discount_rate: c.in_range(
            "discount_rate",
            &r.discount_rate,
            0.0,
            0.3,
            "",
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
    let settings = OptimiserSettings {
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
        gain_candidates: match &r.gain_candidates {
            Some(v) => count(
                "gain_candidates",
                v,
                GAIN_CANDIDATES,
                "candidate controller-gain sets of the control co-design",
            )?,
            None => DEFAULT_GAIN_CANDIDATES,
        },
    };
    let budget = search_evaluations(&settings);
    if budget > MAX_SEARCH_EVALUATIONS {
        return Err(InputError {
            value: Some(format!(
                "{} (with iterations = {}, nelder_mead_iterations = {}, surrogate_iterations = {})",
                settings.particles,
                settings.iterations,
                settings.nelder_mead_iterations,
                settings.surrogate_iterations
            )),
            ..c.error_at(
                "particles",
                r.particles.span(),
                format!(
                    "particles × (iterations + 1) + 6 nelder_mead_iterations + 15 \
                     surrogate_iterations <= {MAX_SEARCH_EVALUATIONS} design evaluations per \
                     assist law, so that a study finishes in minutes (these settings need {budget})"
                ),
            )
        });
    }
    Ok(settings)
}

/// Worst-case design evaluations of one assist law's search (see [`MAX_SEARCH_EVALUATIONS`]).
fn search_evaluations(o: &OptimiserSettings) -> usize {
    o.particles * (o.iterations + 1) + 6 * o.nelder_mead_iterations + 15 * o.surrogate_iterations
}

/// `[design]`: bounds inside each variable's physical domain, min ≤ start ≤ max, and a width
/// max − min that is either 0 or at least the variable's resolution (see [`DesignDomain`]).
fn design(r: &RawDesign, c: &Checker<'_>) -> Result<DesignSpace, InputError> {
    Ok(DesignSpace {
        d_pipe: design_var(&r.d_pipe_m, &c.table("d_pipe_m"), &D_PIPE)?,
        bleed_limit: design_var(&r.bleed_limit, &c.table("bleed_limit"), &BLEED_LIMIT)?,
        assist_rating: design_var(
            &r.assist_rating_kw,
            &c.table("assist_rating_kw"),
            &ASSIST_RATING,
        )?,
        droop_gain: design_var(
            &r.droop_gain_w_per_pa,
            &c.table("droop_gain_w_per_pa"),
            &DROOP_GAIN,
        )?,
        assist_law: law_choice(&r.assist_law, &c.table("assist_law"))?,
        gains: [None; 4],
    })
}

/// Allowed bounds of each retunable gain, in [`GAINS`] order, in the file's unit: above zero
/// (the tuning search is on a logarithmic scale, and a loop with no gain is no loop) and no
/// wider than the `[controllers]` ranges.
const GAIN_DOMAINS: [(f64, f64, &str); 4] = [
    (0.01, 100.0, "ship-speed proportional gain"),
    (1e-4, 10.0, "ship-speed integral gain"),
    (0.01, 100.0, "bypass-valve proportional gain"),
    (0.01, 100.0, "bypass-valve integral gain"),
];

/// Allowed `[optimiser] gain_candidates`: each candidate costs one transient check of every
/// design that fails with the study's gains, so more than 64 would make a search take hours.
const GAIN_CANDIDATES: (f64, f64) = (0.0, 64.0);

/// `gain_candidates` when the key is absent.
const DEFAULT_GAIN_CANDIDATES: usize = 16;

/// Largest ratio max/min of a retunable gain's bounds (four decades).
const GAIN_MAX_RATIO: f64 = 1e4;

/// The `[design]` bounds of the retunable controller gains (control co-design): each optional
/// `{ min, max }` with 0 < min ≤ max, max/min ≤ 10⁴, containing the `[controllers]` value
/// (checked against the `[controllers]` key, already validated), which is the start.
fn gain_space(
    r: &RawDesign,
    c: &Checker<'_>,
    rc: &RawControllers,
    ctrl_checker: &Checker<'_>,
) -> Result<[Option<DesignVar>; 4], InputError> {
    let ctrl_raw = [
        &rc.speed_kp,
        &rc.speed_ki_per_s,
        &rc.valve_kp,
        &rc.valve_ki_per_s,
    ];
    let raws = [
        &r.speed_kp,
        &r.speed_ki_per_s,
        &r.valve_kp,
        &r.valve_ki_per_s,
    ];
    let mut out = [None; 4];
    for (i, (raw, var)) in raws.iter().zip(GAINS).enumerate() {
        let Some(raw) = raw else { continue };
        let (lo, hi, what) = GAIN_DOMAINS[i];
        let t = c.table(var.key);
        let min = t.in_range(
            "min",
            &raw.min,
            lo,
            hi,
            var.unit,
            &format!("lower bound of the {what}"),
        )?;
        let max = t.in_range(
            "max",
            &raw.max,
            min,
            hi,
            var.unit,
            &format!("upper bound of the {what}; not below min"),
        )?;
        if max > GAIN_MAX_RATIO * min {
            return Err(t.error_at(
                "max",
                raw.max.span(),
                format!(
                    "upper bound of the {what}: at most {} × min = {} (four decades)",
                    format_number(GAIN_MAX_RATIO),
                    format_number(GAIN_MAX_RATIO * min)
                ),
            ));
        }
        // The [controllers] value is the search's start: it must lie within the bounds.
        let start = ctrl_checker.in_range(
            var.key,
            ctrl_raw[i],
            min,
            max,
            var.unit,
            &format!("{what}, within its [design] bounds: the start of the co-design search"),
        )?;
        out[i] = Some(DesignVar {
            start,
            min,
            max,
            fixed: max == min,
        });
    }
    Ok(out)
}

/// The physical domain of one continuous design variable, in the file's unit.
struct DesignDomain {
    /// Allowed range of `min`, `max` and `start`.
    range: Interval,
    /// Smallest non-zero width max − min: the optimiser scales every free variable to [0, 1],
    /// so bounds closer than this (down to one ulp apart) would be searched and mapped on a
    /// grid finer than the model can tell apart. Bounds equal to each other fix the variable
    /// (the optimiser does not move it, as with `fixed = true`); bounds closer than this but
    /// not equal are refused.
    resolution: f64,
    /// File unit → SI.
    scale: f64,
    /// Unit for messages.
    unit: &'static str,
    /// What the variable is, for messages.
    what: &'static str,
}

/// Pipe (and valve bore) diameter: 0.02–2 m, resolution 1 mm.
const D_PIPE: DesignDomain = DesignDomain {
    range: Interval {
        lo: Bound::Closed(0.02),
        hi: Bound::Closed(2.0),
    },
    resolution: 1e-3,
    scale: 1.0,
    unit: "m",
    what: "pipe diameter",
};

/// Bleed limit: 0–0.5 of G_nom (bleeding more than half the engine's air leaves no scavenge
/// margin), resolution 0.001.
const BLEED_LIMIT: DesignDomain = DesignDomain {
    range: Interval {
        lo: Bound::Closed(0.0),
        hi: Bound::Closed(0.5),
    },
    resolution: 1e-3,
    scale: 1.0,
    unit: "",
    what: "bleed limit, fraction of G_nom",
};

/// Assist rating: 0–20,000 kW (a turbocharger motor is a fraction of the largest main
/// engines' 100 MW), resolution 1 kW.
const ASSIST_RATING: DesignDomain = DesignDomain {
    range: Interval {
        lo: Bound::Closed(0.0),
        hi: Bound::Closed(20_000.0),
    },
    resolution: 1.0,
    scale: W_PER_KW,
    unit: "kW",
    what: "assist rating",
};

/// Droop gain: 0.01–1000 W/Pa (1 kW/bar to 100 MW/bar), resolution 0.01 W/Pa.
const DROOP_GAIN: DesignDomain = DesignDomain {
    range: Interval {
        lo: Bound::Closed(0.01),
        hi: Bound::Closed(1000.0),
    },
    resolution: 0.01,
    scale: 1.0,
    unit: "W/Pa",
    what: "droop gain",
};

/// One continuous design variable in its domain `d`.
fn design_var(r: &RawVar, c: &Checker<'_>, d: &DesignDomain) -> Result<DesignVar, InputError> {
    let (unit, what) = (d.unit, d.what);
    let min = c.within(
        "min",
        &r.min,
        d.range,
        unit,
        &format!("lower bound of the {what}"),
    )?;
    c.within(
        "max",
        &r.max,
        d.range,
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
    if max > min && max - min < d.resolution {
        let mut unit_sp = String::from(unit);
        if !unit_sp.is_empty() {
            unit_sp.insert(0, ' ');
        }
        return Err(c.error_at(
            "max",
            r.max.span(),
            format!(
                "upper bound of the {what}: equal to min = {} (the variable is then fixed) or at \
                 least {}{unit_sp} above it (narrower bounds cannot be searched)",
                format_number(min),
                format_number(d.resolution)
            ),
        ));
    }
    let start = c.in_range(
        "start",
        &r.start,
        min,
        max,
        unit,
        &format!("start value of the {what}; between min and max"),
    )?;
    Ok(DesignVar {
        start: start * d.scale,
        min: min * d.scale,
        max: max * d.scale,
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
        let (lo, hi) = conditions
            .iter()
            .find(|k| k.name == condition)
            .map_or((0.0, 0.0), fit_range);
        let speed = kn_to_mps(c.in_range(
            "speed_kn",
            &r.speed_kn,
            mps_to_kn(lo),
            mps_to_kn(hi),
            "kn",
            "initial ship speed; within the resistance regression's speeds (MODEL.md §1.4.2)",
        )?);
        let bleed_fraction = c.in_range(
            "bleed_fraction",
            &r.bleed_fraction,
            0.0,
            MAX_SCENARIO_BLEED,
            "",
            "bleed fraction of G_nom at t_on",
        )?;
        let t_on = c.in_range(
            "t_on_s",
            &r.t_on_s,
            0.0,
            MAX_SCENARIO_END_S - 2.0 * MIN_SCENARIO_WINDOW_S,
            "s",
            "switch-on time; leaves room for the windows after it within one day",
        )?;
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
