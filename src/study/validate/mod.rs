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
use engine::{air_distribution, assist, blower, engine};
use scenarios::scenarios;
use settings::{economics, fuel, optimiser};
use ship::{als_drag, environment, hull, propeller};

use toml::Spanned;

use super::input::{format_number, Bound, Checker, InputError, Interval, KeySpec, Scale};
use super::raw::{
    RawAirDistribution, RawAlsDrag, RawAssist, RawBlower, RawControllers, RawDesign, RawEconomics,
    RawEngine, RawEnvironment, RawFuel, RawHull, RawLaw, RawLimits, RawOptimiser, RawPropeller,
    RawScenario, RawStudy, RawVar,
};
use super::{
    ControlMode, DesignSpace, DesignVar, Economics, Fuel, LawChoice, Objective, OptimiserSettings,
    Scenario, ScenarioKind, Study, SupplyChoice,
};
use crate::model::assist::AssistLaw;
use crate::model::blower::AirSupply;
use crate::model::hull::{speed_range, wetted_surface};
use crate::params::air::*;
use crate::params::blower::*;
use crate::params::control::*;
use crate::params::engine::*;
use crate::params::gains::GAINS;
use crate::params::ship::*;
use crate::params::{
    AirDistribution, AlsDrag, Assist, Blower, Controllers, Engine, Environment, Hull, Limits,
    LoadingCondition, Plant, Propeller,
};
use crate::study::{Policy, MAX_SEED};
use crate::units::{kn_to_mps, mps_to_kn, G_PER_KWH_PER_KG_PER_J, S_PER_MIN, W_PER_KW};

/// Largest bleed fraction a scenario may command, as the design bleed limit's domain: bleeding
/// more than half the engine's air leaves no scavenge margin.
const MAX_SCENARIO_BLEED: f64 = BLEED_LIMIT.hi;
/// CO₂ of pure carbon, 44/12 kg per kg: no fuel emits more.
const MAX_CARBON_FACTOR: f64 = 44.0 / 12.0;
/// Shortest window after a set-point change that a scenario must simulate [s]: the key figures
/// are evaluated on the 0.1 s output grid, so a window needs samples.
const MIN_SCENARIO_WINDOW_S: f64 = 1.0;
/// Longest scenario [s] (one day): the 0.1 s output grid of every signal is kept in memory.
const MAX_SCENARIO_END_S: f64 = 86_400.0;
/// Range of the economic life [yr], whole years.
const LIFE_YR: (f64, f64) = (1.0, 60.0);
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
    let blower = blower(raw.blower.as_ref(), &c.table("blower"), &design)?;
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
    let mut economics = economics(&raw.economics, &c.table("economics"))?;
    let optimiser = optimiser(&raw.optimiser, &c.table("optimiser"))?;
    let regulation = match &raw.regulation {
        Some(r) => Some(super::regulation::regulation(
            r,
            &c.table("regulation"),
            &conditions,
            &fuel.name,
        )?),
        None => None,
    };
    super::regulation::penalty_into_npv(regulation.as_ref(), &mut economics);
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
        blower,
        controllers,
        limits,
    };
    // Every value passed its key's check above; the plant's own validation re-checks the same
    // declarations and the ranges across tables, so that a study and a plant a workflow changed
    // are held to one set of ranges.
    plant
        .validate()
        .map_err(|e| InputError::from_param(path, e))?;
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
        uncertainty: None,
    })
}

/// Every numeric study key declared as a [`KeySpec`], by table (`[table]`, its keys in file
/// order), with the dotted suffix a refusal test sets (`""`, or `.min` for a design variable's
/// bounds): the study-key reference `docs/STUDY_KEYS.md` is generated from it, and every range
/// is refused just outside both ends. The plant's tables are their structs'
/// [`Ranged::FIELDS`](crate::params::spec::Ranged::FIELDS), the design domains those of
/// `crate::params`, the economics keys `settings`'. A normal uncertain input is truncated to its
/// key's range from here (`super::uncertainty`).
pub(super) fn declared_keys() -> Vec<(&'static str, &'static str, Vec<&'static KeySpec>)> {
    use crate::params::spec::Ranged;
    fn of<T: Ranged>(table: &'static str) -> (&'static str, &'static str, Vec<&'static KeySpec>) {
        (table, "", T::FIELDS.iter().map(|f| f.spec).collect())
    }
    vec![
        of::<Environment>("environment"),
        of::<Hull>("hull"),
        of::<LoadingCondition>("condition.laden"),
        of::<AlsDrag>("als_drag"),
        of::<Propeller>("propeller"),
        of::<Engine>("engine"),
        of::<AirDistribution>("air_distribution"),
        of::<Assist>("assist"),
        of::<Blower>("blower"),
        of::<Controllers>("controllers"),
        of::<Limits>("limits"),
        ("design", ".min", design::DOMAINS.to_vec()),
        (
            "economics",
            "",
            vec![
                &settings::FUEL_PRICE_USD_PER_T,
                &settings::FIXED_COST_USD,
                &settings::ASSIST_COST_USD_PER_KW,
                &settings::DISCOUNT_RATE,
            ],
        ),
        (
            "regulation",
            "",
            vec![
                &super::regulation::DEADWEIGHT_T,
                &super::regulation::CARBON_PRICE_USD_PER_T_CO2,
                &super::regulation::ETS_SHARE,
                &super::regulation::FUELEU_ENERGY_SHARE,
                &super::regulation::USD_PER_EUR,
            ],
        ),
    ]
}

/// Asserts that every key of `keys` in `[table]` of the shipped study (with `suffix` appended)
/// is refused just below its lower and just above its upper end, the message naming the key and
/// what it is.
#[cfg(test)]
fn refused_outside_ranges(table: &str, suffix: &str, keys: &[&KeySpec]) {
    use crate::study::overrides::Override;
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
    for spec in keys {
        let step = 1e-3 * spec.hi.abs().max(1e-3);
        for x in [spec.lo - step, spec.hi + step] {
            let key = format!("{table}.{}{suffix}", spec.key);
            let set = Override::parse(&format!("{key}={x}")).expect("override");
            let err = crate::study::load_with(&study, &[set])
                .expect_err("outside the range")
                .to_string();
            assert!(
                err.contains(&key) && err.contains(spec.what),
                "{key} = {x}: {err}"
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{declared_keys, refused_outside_ranges};
    use crate::params::spec::{Field, Ranged};
    use crate::params::Plant;
    use crate::study::input::Scale;

    /// Every declared key is refused just below its lower and just above its upper end.
    #[test]
    fn every_declared_key_is_refused_outside_its_range() {
        for (table, suffix, keys) in declared_keys() {
            refused_outside_ranges(table, suffix, &keys);
        }
    }

    /// Pushes each field of the `T` that `part` picks from the shipped study's plant just
    /// outside both ends of its declared range and asserts that [`Plant::validate`] refuses it,
    /// naming the field's key; the unchanged plant validates.
    fn plant_refuses_fields<T: Ranged>(part: fn(&mut Plant) -> &mut T, table: &str) {
        let study = crate::study::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml"),
        )
        .expect("shipped study");
        assert_eq!(study.plant.validate(), Ok(()));
        for field in T::FIELDS {
            let Field { spec, set, .. } = field;
            let step = 1e-3 * spec.hi.abs().max(1e-3);
            for x in [spec.lo - step, spec.hi + step] {
                let mut plant = study.plant.clone();
                set(part(&mut plant), spec.to_si(x));
                let err = plant.validate().expect_err("outside the range");
                assert_eq!(err.key, format!("{table}.{}", spec.key), "{err}");
                assert!(err.allowed.contains(spec.what), "{err}");
            }
        }
    }

    /// [`Plant::validate`] refuses every declared field of every parameter struct just outside
    /// its range: the table-driven counterpart, on the plant, of the study file's refusals.
    #[test]
    fn plant_validation_refuses_every_declared_field() {
        plant_refuses_fields(|p| &mut p.env, "environment");
        plant_refuses_fields(|p| &mut p.hull, "hull");
        plant_refuses_fields(
            |p| {
                let laden = p.conditions.iter_mut().find(|c| c.name == "laden");
                laden.expect("laden condition")
            },
            "condition.laden",
        );
        plant_refuses_fields(|p| &mut p.als_drag, "als_drag");
        plant_refuses_fields(|p| &mut p.propeller, "propeller");
        plant_refuses_fields(|p| &mut p.engine, "engine");
        plant_refuses_fields(|p| &mut p.air, "air_distribution");
        plant_refuses_fields(|p| &mut p.assist, "assist");
        plant_refuses_fields(|p| &mut p.controllers, "controllers");
        plant_refuses_fields(|p| &mut p.limits, "limits");
    }

    /// [`Plant::validate`] refuses each range that depends on other values (counts, design
    /// domains, roughness, valve slope, speed references, SFOC, draft, covered area), naming
    /// the key.
    #[test]
    fn plant_validation_refuses_dependent_ranges() {
        let study = crate::study::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml"),
        )
        .expect("shipped study");
        type Change = fn(&mut Plant);
        let cases: [(Change, &str); 16] = [
            (|p| p.engine.cylinders = 6.5, "engine.cylinders"),
            (|p| p.engine.cylinders = 15.0, "engine.cylinders"),
            (
                |p| p.engine.eta_curv = 0.6,
                "engine.part_load_efficiency_curvature",
            ),
            (|p| p.propeller.blades = 8.0, "propeller.blades"),
            (|p| p.air.nodes = 201, "air_distribution.pipe_nodes"),
            (|p| p.air.diameter = 2.5, "design.d_pipe_m"),
            (
                |p| p.air.roughness = 0.02 * p.air.diameter,
                "air_distribution.pipe_roughness_m",
            ),
            (
                |p| p.air.mu_v1 = 1.0,
                "air_distribution.valve_discharge_slope",
            ),
            (|p| p.assist.w_as_max = 2.1e7, "design.assist_rating_kw"),
            (|p| p.assist.k_d = 0.0, "design.droop_gain_w_per_pa"),
            (
                |p| p.assist.sfoc_gen *= 10.0,
                "assist.genset_sfoc_g_per_kwh",
            ),
            (|p| p.limits.beta_lim = 0.6, "design.bleed_limit"),
            (
                |p| p.controllers.n_min = p.engine.n_mcr,
                "controllers.min_speed_rpm",
            ),
            (
                |p| p.controllers.n_max = 1.3 * p.engine.n_mcr,
                "controllers.max_speed_rpm",
            ),
            (|p| p.conditions[0].draft = 0.5, "draft_m"),
            (
                |p| p.als_drag.a_cov = 2.0 * p.hull.l_pp * p.hull.beam,
                "als_drag.covered_area_m2",
            ),
        ];
        for (change, key) in cases {
            let mut plant = study.plant.clone();
            change(&mut plant);
            let err = plant.validate().expect_err(key);
            assert!(err.key.ends_with(key), "{key}: {err}");
        }
    }

    /// The reference of every declared key, as `docs/STUDY_KEYS.md` holds it.
    fn reference() -> String {
        let mut m = String::from(
            "# Study keys with fixed ranges\n\n\
             Generated from the key declarations of `src/params/` (`KeySpec`, each parameter \
             struct's `Ranged::FIELDS`) and of `src/study/validate/settings.rs` by \
             `cargo test --release --lib study_key_reference` (with `AIRLUBE_BLESS=1` to rewrite \
             it); the same declarations check every value of a study file and every plant a \
             design or a sensitivity step changes, and a test refuses each range just outside both \
             ends. Keys whose range depends on other values (speed references, the pipe \
             roughness, the valve slope, drafts, the covered area, the genset SFOC, scenario \
             times) name their range in the refusal. Under `[design]` are the domains of the \
             design variables' `min`, `max` and `start`.\n",
        );
        for (table, _, keys) in declared_keys() {
            let table = table.replace("condition.laden", "condition.<name>");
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
                    k.key,
                    k.lo,
                    k.hi,
                    k.what.replace('|', "\\|")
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
