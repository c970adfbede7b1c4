//! Phase two of a study file: range checks and unit conversion of the raw structs into the SI
//! parameters of `crate::params` (MODEL.md §3), the design space and the scenarios (MODEL.md §4.5).

pub(super) mod control;
mod design;
pub(super) mod engine;
mod scenarios;
pub(super) mod settings;
pub(super) mod ship;

use std::path::Path;

use control::{controllers, limits};
use design::{design, gain_space};
use engine::{air_distribution, assist, engine};
use scenarios::scenarios;
use settings::{economics, fuel, optimiser};
use ship::{als_drag, environment, hull, propeller};

use toml::Spanned;

use super::condition::RELATIVE_ROTATIVE_EFFICIENCY;
use super::input::{format_number, Bound, Checker, InputError, Interval, KeySpec, Scale};
use super::raw::{
    RawAirDistribution, RawAlsDrag, RawAssist, RawControllers, RawDesign, RawEconomics, RawEngine,
    RawEnvironment, RawFuel, RawHull, RawLaw, RawLimits, RawOptimiser, RawPropeller, RawScenario,
    RawStudy, RawVar,
};
use super::{
    ControlMode, DesignSpace, DesignVar, Economics, Fuel, LawChoice, Objective, OptimiserSettings,
    Scenario, ScenarioKind, Study,
};
use crate::model::assist::AssistLaw;
use crate::model::hull::{fit_range, wetted_surface};
use crate::model::propeller::{EAR_RANGE, PD_RANGE, Z_RANGE};
use crate::params::gains::GAINS;
use crate::params::{
    AirDistribution, AlsDrag, Assist, Controllers, Engine, Environment, Hull, Limits,
    LoadingCondition, Plant, Propeller,
};
use crate::study::Policy;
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
pub(super) const G_PER_KWH_PER_KG_PER_J: f64 = 3.6e9;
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
    let limits = limits(&raw.limits, &c.table("limits"), &design)?;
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
    super::plausibility::check(&plant, &raw, c)?;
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
    })
}

/// Every numeric study key declared as a [`KeySpec`], by table (`[table]`, its keys in file
/// order): the study-key reference `docs/STUDY_KEYS.md` is generated from it, and every range is
/// refused just outside both ends.
#[cfg(test)]
const DECLARED_KEYS: [(&str, &[&KeySpec]); 10] = [
    (
        "environment",
        &[
            &ship::AMBIENT_PRESSURE_PA,
            &ship::AMBIENT_TEMPERATURE_K,
            &ship::SEA_WATER_TEMPERATURE_K,
            &ship::GRAVITY_M_PER_S2,
            &ship::SEA_WATER_DENSITY_KG_PER_M3,
            &ship::SEA_WATER_VISCOSITY_M2_PER_S,
            &ship::AIR_DENSITY_KG_PER_M3,
        ],
    ),
    (
        "hull",
        &[
            &ship::LENGTH_PP_M,
            &ship::BEAM_M,
            &ship::CORRELATION_ALLOWANCE,
            &ship::FROUDE_REF,
            &ship::WIND_DRAG_COEFFICIENT,
            &ship::ADDED_MASS_FRACTION,
        ],
    ),
    (
        "als_drag",
        &[&ship::MAX_DRAG_REDUCTION, &ship::SATURATION_THICKNESS_M],
    ),
    (
        "propeller",
        &[
            &ship::DIAMETER_M,
            &ship::EXPANDED_AREA_RATIO,
            &ship::PITCH_RATIO,
            &ship::SHAFT_EFFICIENCY,
            &ship::ROTATING_INERTIA_KG_M2,
        ],
    ),
    (
        "engine",
        &[
            &engine::BORE_M,
            &engine::STROKE_M,
            &engine::MCR_SPEED_RPM,
            &engine::MCR_POWER_KW,
            &engine::IMEP_MCR_BAR,
            &engine::FUEL_LHV_MJ_PER_KG,
            &engine::INDICATED_EFFICIENCY,
            &engine::FMEP_CONSTANT_BAR,
            &engine::FMEP_SPEED_BAR,
            &engine::FMEP_RACK_BAR,
            &engine::AFR_ZERO,
            &engine::AFR_SCALE,
            &engine::MIN_RELATIVE_EFFICIENCY,
            &engine::HEAT_LOSS_FRACTION,
            &engine::REFERENCE_TEMPERATURE_K,
            &engine::SCAVENGE_TEMPERATURE_K,
            &engine::SCAVENGE_RECEIVER_VOLUME_M3,
            &engine::EXHAUST_RECEIVER_VOLUME_M3,
            &engine::CYLINDER_FLOW_AREA_M2,
            &engine::TURBINE_FLOW_AREA_M2,
            &engine::COMPRESSOR_EFFICIENCY,
            &engine::TURBINE_EFFICIENCY,
            &engine::COOLER_PRESSURE_DROP_MCR_PA,
            &engine::TURBOCHARGER_TIME_CONSTANT_S,
            &engine::MAX_FUEL_RACK,
            &engine::NOMINAL_AIR_FLOW_KG_PER_S,
        ],
    ),
    (
        "air_distribution",
        &[
            &engine::PIPE_LENGTH_M,
            &engine::VALVE_TIME_CONSTANT_S,
            &engine::INJECTOR_EFFECTIVE_AREA_M2,
        ],
    ),
    (
        "assist",
        &[
            &engine::MOTOR_EFFICIENCY,
            &engine::ASTATIC_KP_W_PER_PA,
            &engine::ASTATIC_KI_W_PER_PA_S,
        ],
    ),
    (
        "controllers",
        &[
            &control::GOVERNOR_KP,
            &control::GOVERNOR_KI_PER_S,
            &control::GOVERNOR_KD_S,
            &control::DERIVATIVE_FILTER_S,
            &control::ANTI_WINDUP_S,
            &control::VALVE_KP,
            &control::VALVE_KI_PER_S,
            &control::SPEED_KP,
            &control::SPEED_KI_PER_S,
        ],
    ),
    (
        "limits",
        &[
            &control::MIN_AFR,
            &control::MAX_EXHAUST_TEMPERATURE_K,
            &control::MAX_SCAVENGE_DEFICIT_PA,
            &control::MAX_PIPE_VELOCITY_M_PER_S,
            &control::MIN_AFR_TRANSIENT,
            &control::MAX_SCAVENGE_DIP_TRANSIENT_PA,
            &control::MAX_SETTLING_TIME_S,
            &control::MAX_ADVANCE_RATIO,
        ],
    ),
    (
        "economics",
        &[
            &settings::FUEL_PRICE_USD_PER_T,
            &settings::FIXED_COST_USD,
            &settings::ASSIST_COST_USD_PER_KW,
            &settings::DISCOUNT_RATE,
        ],
    ),
];

/// Asserts that every key of `keys` in `[table]` of the shipped study is refused just below its
/// lower and just above its upper end, the message naming the key and what it is.
#[cfg(test)]
fn refused_outside_ranges(table: &str, keys: &[&KeySpec]) {
    use crate::study::overrides::Override;
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
    for spec in keys {
        let step = 1e-3 * spec.hi.abs().max(1e-3);
        for x in [spec.lo - step, spec.hi + step] {
            let set = Override::parse(&format!("{table}.{}={x}", spec.key)).expect("override");
            let err = crate::study::load_with(&study, &[set])
                .expect_err("outside the range")
                .to_string();
            assert!(
                err.contains(&format!("{table}.{}", spec.key)) && err.contains(spec.what),
                "{table}.{} = {x}: {err}",
                spec.key
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{refused_outside_ranges, DECLARED_KEYS};
    use crate::study::input::Scale;

    /// Every declared key is refused just below its lower and just above its upper end.
    #[test]
    fn every_declared_key_is_refused_outside_its_range() {
        for (table, keys) in DECLARED_KEYS {
            refused_outside_ranges(table, keys);
        }
    }

    /// The reference of every declared key, as `docs/STUDY_KEYS.md` holds it.
    fn reference() -> String {
        let mut m = String::from(
            "# Study keys with fixed ranges\n\n\
             Generated from the key declarations of `src/study/validate/` (`KeySpec`) by \
             `cargo test --release --lib study_key_reference` (with `AIRLUBE_BLESS=1` to rewrite \
             it); the same declarations check every value, and a test refuses each range just \
             outside both ends. Keys whose range depends on other values (speed references, the \
             pipe roughness, design bounds, scenario times) name their range in the refusal.\n",
        );
        for (table, keys) in DECLARED_KEYS {
            m.push_str(&format!(
                "\n## [{table}]\n\n| key | lowest | highest | unit | meaning | to SI |\n|---|---|---|---|---|---|\n"
            ));
            for k in keys {
                let si = match k.scale {
                    Scale::Same => "as is".to_string(),
                    Scale::Times(f) => format!("× {f}"),
                    Scale::Per(f) => format!("÷ {f}"),
                };
                let unit = if k.unit.is_empty() { "-" } else { k.unit };
                m.push_str(&format!(
                    "| `{}` | {} | {} | {unit} | {} | {si} |\n",
                    k.key, k.lo, k.hi, k.what
                ));
            }
        }
        m
    }

    /// `docs/STUDY_KEYS.md` is the reference generated from the declarations.
    #[test]
    fn study_key_reference_is_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/STUDY_KEYS.md");
        let want = reference();
        if std::env::var_os("AIRLUBE_BLESS").is_some() {
            std::fs::write(&path, &want).expect("write docs/STUDY_KEYS.md");
        }
        let have = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            have == want,
            "docs/STUDY_KEYS.md is not the generated reference: rerun with AIRLUBE_BLESS=1"
        );
    }
}
