//! Quasi-steady evaluation of one design over a voyage operating profile (MODEL.md §4.4).
//!
//! Every profile bin (condition, speed, hours, resistance margin) gets its β = 0 baseline point and
//! its ALS point (mode V, the design's assist law). The operating policy decides whether the ALS
//! runs in the bin; the time-weighted totals give the annual fuel and the net saving. Bins are
//! independent and solved in parallel (rayon) from deterministic starting points, so the numbers do
//! not depend on the thread count; a bin whose cold start fails is retried by continuation from its
//! nearest converged neighbour along the speed axis (a sequential, ordered pass). The baselines do
//! not depend on the design and are solved once per plant and profile ([`Baselines`]).
//!
//! The design's air supply (MODEL.md §7.2, §7.3) decides the ALS point: the bleed at the policy's
//! bleed fraction with the assist law, the dedicated blower at its flow set point (both
//! policies: the blower's speed sets its flow, there is no bleed limit to search), or for the
//! hybrid both, of which the feasible one that saves more runs.

pub mod aggregate;

use rayon::prelude::*;
use serde::Serialize;

use crate::design::Design;
use crate::model::assist::AssistLaw;
use crate::model::blower::AirSupply;
use crate::params::spec::ParamError;
use crate::params::{LoadingCondition, Plant};
use crate::plant::steady::{
    net_saving, solve_blower_point, solve_point, solve_point_from, EngineState, Limit, Mode,
    PointRequest, SteadyError, SteadyPoint,
};
use crate::plant::Ship;
use crate::profile::Profile;
use crate::study::Policy;

/// The result of one profile bin.
#[derive(Debug, Clone, PartialEq)]
pub struct BinResult {
    /// Profile condition name.
    pub condition: String,
    /// Ship speed \[kn\].
    pub speed_kn: f64,
    /// Hours per year \[h\].
    pub hours: f64,
    /// Resistance margin of the bin [-].
    pub resistance_margin: f64,
    /// β = 0 point, or why it could not be solved.
    pub baseline: Result<SteadyPoint, SteadyError>,
    /// The ALS point at the policy's bleed fraction (or the blower's point, MODEL.md §7.2), or
    /// why none; `None` when the design has no bleed (β_lim = 0) or no blower flow, or the
    /// baseline failed.
    pub als: Option<Result<SteadyPoint, SteadyError>>,
    /// Whether the policy runs the ALS in this bin.
    pub als_on: bool,
    /// Flow fraction of the ALS point [-]: the bleed fraction β, or the blower's set point β_bl.
    pub beta: f64,
    /// The air source of `als`: the bleed or the blower (for the hybrid, the source that runs,
    /// or the bleed when neither does).
    pub source: AirSupply,
    /// The blower of `als` delivers less than its set point: its rating binds (§7.2).
    pub blower_saturated: bool,
    /// For the hybrid (§7.3), the other source's point, which does not run here.
    pub other: Option<Box<SourcePoint>>,
    /// The envelope limits (MODEL.md §4.3 items 4, 5, 10, 11) the β = 0 baseline breaks; empty
    /// when the ship can sail the bin. A bin outside the envelope gets no ALS point, and its
    /// hours are reported separately, not summed into the fuel totals. An unsolved baseline
    /// breaks `converged`.
    pub outside_envelope: Vec<Limit>,
}

/// One source's ALS point of a bin (the hybrid's alternative, MODEL.md §7.3).
#[derive(Debug, Clone, PartialEq)]
pub struct SourcePoint {
    /// Bleed or blower.
    pub source: AirSupply,
    /// Its flow fraction (β or β_bl) [-].
    pub beta: f64,
    /// The point, or why none.
    pub point: Result<SteadyPoint, SteadyError>,
    /// Blower only: the rating binds.
    pub saturated: bool,
}

impl SourcePoint {
    /// Whether the policy would run this source (feasible and saving, MODEL.md §4.4).
    fn runs(&self) -> bool {
        matches!(&self.point, Ok(p) if p.feasible && p.net_saving > 0.0)
    }

    /// The point's net saving, −∞ if it was not solved.
    fn saving(&self) -> f64 {
        self.point
            .as_ref()
            .map_or(f64::NEG_INFINITY, |p| p.net_saving)
    }
}

impl BinResult {
    /// Whether the bin's baseline is outside the engine envelope (§4.3).
    pub fn is_outside_envelope(&self) -> bool {
        !self.outside_envelope.is_empty()
    }

    /// Net fuel saving of the bin as operated (0 when the ALS is off) [-].
    pub fn net_saving(&self) -> f64 {
        match (&self.als, self.als_on) {
            (Some(Ok(p)), true) => p.net_saving,
            _ => 0.0,
        }
    }

    /// Net saving the ALS point would give if switched on, whether or not the policy runs it.
    pub fn als_saving(&self) -> Option<f64> {
        match &self.als {
            Some(Ok(p)) => Some(p.net_saving),
            _ => None,
        }
    }

    /// "converged" if both points were solved, else the first failure's reason; a bin whose
    /// solved baseline breaks the envelope is "outside the engine envelope (limits)".
    pub fn status(&self) -> String {
        match (&self.baseline, &self.als) {
            (Err(e), _) => format!("baseline: {e}"),
            (Ok(_), _) if self.is_outside_envelope() => format!(
                "outside the engine envelope ({})",
                Limit::names(&self.outside_envelope).join(", ")
            ),
            (Ok(_), Some(Err(e))) => format!("ALS point: {e}"),
            (Ok(_), Some(Ok(a))) if !a.status.is_converged() => a.status.to_string(),
            (Ok(b), _) => b.status.to_string(),
        }
    }

    /// Violated constraints of the ALS point (or [`Limit::Converged`] if it failed).
    pub fn violated(&self) -> Vec<Limit> {
        match &self.als {
            Some(Ok(p)) => p.violated.clone(),
            Some(Err(_)) => vec![Limit::Converged],
            None => Vec::new(),
        }
    }

    /// Main-engine fuel flow as operated [kg/s] (baseline when OFF); `None` if not solved or
    /// outside the engine envelope (such a bin is not in the fuel totals).
    pub fn engine_fuel(&self) -> Option<f64> {
        if self.is_outside_envelope() {
            return None;
        }
        let base = self.baseline.as_ref().ok()?;
        Some(match (&self.als, self.als_on) {
            (Some(Ok(p)), true) => p.G_f,
            _ => base.G_f,
        })
    }

    /// Genset fuel flow as operated [kg/s].
    pub fn genset_fuel(&self) -> f64 {
        match (&self.als, self.als_on) {
            (Some(Ok(p)), true) => p.G_gen,
            _ => 0.0,
        }
    }
}

/// One design evaluated over one profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Operating policy used.
    pub policy: Policy,
    /// The design.
    pub design: Design,
    /// Per-bin results, in profile order.
    pub bins: Vec<BinResult>,
}

impl Evaluation {
    /// One warning per bin outside the engine envelope (MODEL.md §4.3): the ship cannot sail it,
    /// so it gets no ALS credit and its hours are not in the fuel totals.
    pub fn warnings(&self) -> Vec<String> {
        self.bins
            .iter()
            .filter(|b| b.is_outside_envelope())
            .map(|b| {
                format!(
                    "{} {:.1} kn ({} h/yr) is outside the engine envelope: the β = 0 baseline breaks {}; no ALS credit, hours not in the fuel totals",
                    b.condition,
                    b.speed_kn,
                    b.hours,
                    Limit::names(&b.outside_envelope).join(", ")
                )
            })
            .collect()
    }
}

impl Evaluation {
    /// The hours left out of the fuel totals and why, one sentence, or `None` if every bin is
    /// in them (MODEL.md §4.4): "700 h/yr of 5800 excluded from the fuel totals: outside the
    /// engine envelope, the β = 0 baseline breaks max_load (laden 15.0 kn); …".
    pub fn exclusions(&self) -> Option<String> {
        let out: Vec<&BinResult> = self
            .bins
            .iter()
            .filter(|b| b.is_outside_envelope())
            .collect();
        if out.is_empty() {
            return None;
        }
        let hours: f64 = out.iter().map(|b| b.hours).sum();
        let total: f64 = self.bins.iter().map(|b| b.hours).sum();
        let mut by_reason: Vec<(String, Vec<String>)> = Vec::new();
        for b in &out {
            let reason = if b.baseline.is_err() {
                "the β = 0 baseline could not be solved".to_string()
            } else {
                format!(
                    "the β = 0 baseline breaks {}",
                    Limit::names(&b.outside_envelope).join(", ")
                )
            };
            let bin = format!("{} {:.1} kn", b.condition, b.speed_kn);
            match by_reason.iter_mut().find(|(r, _)| *r == reason) {
                Some((_, bins)) => bins.push(bin),
                None => by_reason.push((reason, vec![bin])),
            }
        }
        let why: Vec<String> = by_reason
            .into_iter()
            .map(|(r, bins)| format!("{r} ({})", bins.join(", ")))
            .collect();
        Some(format!(
            "{hours:.0} h/yr of {total:.0} excluded from the fuel totals: outside the engine \
             envelope, {}",
            why.join("; ")
        ))
    }
}

/// A bin to solve: its condition (with the margin applied to the resistance) and speed.
struct BinTask<'p> {
    condition: &'p str,
    cond: LoadingCondition,
    speed_kn: f64,
    speed: f64,
    hours: f64,
    margin: f64,
}

/// The loading condition of a bin: its sea margin is the bin's, R_t = (1 + m_sea) R_calm
/// (MODEL.md §7.1; the weather and fouling addition is not reduced by the air layer: R_F stays
/// that of the calm-water hull).
pub fn with_margin(cond: &LoadingCondition, margin: f64) -> LoadingCondition {
    LoadingCondition {
        sea_margin: margin,
        ..cond.clone()
    }
}

/// Largest bleed fraction ≤ β_lim whose point is feasible, by bisection on [0, β_lim] to
/// 1e-4 β_lim (feasibility is taken as monotone in β: more bleed, less margin everywhere).
/// Each probe continues along the β-branch from the highest feasible probe so far (at first the
/// baseline), so the bisection walks the branch once instead of from β = 0 at every probe.
fn best_bleed(
    ship: &Ship,
    speed: f64,
    law: AssistLaw,
    base: &SteadyPoint,
) -> (f64, Result<SteadyPoint, SteadyError>) {
    let beta_lim = ship.plant.limits.beta_lim;
    let request = |beta: f64| PointRequest {
        mode: Mode::ShipSpeed(speed),
        beta,
        law,
    };
    let with_saving = |p: Result<SteadyPoint, SteadyError>| {
        p.map(|mut p| {
            p.net_saving = net_saving(base, &p);
            p
        })
    };
    let top = with_saving(solve_point(
        ship,
        &request(beta_lim),
        Some(base.P_s),
        Some(&base.engine_state),
    ));
    if matches!(&top, Ok(p) if p.feasible) {
        return (beta_lim, top);
    }
    let (mut lo, mut hi) = (0.0, beta_lim);
    let mut best: Option<(f64, SteadyPoint)> = None;
    while hi - lo > 1e-4 * beta_lim {
        let mid = 0.5 * (lo + hi);
        let from = best.as_ref().map_or(base, |(_, p)| p);
        match with_saving(solve_point_from(ship, &request(mid), Some(base.P_s), from)) {
            Ok(p) if p.feasible => {
                lo = mid;
                best = Some((mid, p));
            }
            _ => hi = mid,
        }
    }
    match best {
        Some((b, p)) => (b, Ok(p)),
        None => (beta_lim, top),
    }
}

/// The β = 0 baseline of one bin, warm-started from `warm` if given.
fn solve_baseline(
    task: &BinTask,
    plant: &Plant,
    warm: Option<&EngineState>,
) -> Result<SteadyPoint, SteadyError> {
    let ship = Ship::with_condition(plant, &task.cond)?;
    let base_req = PointRequest {
        mode: Mode::ShipSpeed(task.speed),
        beta: 0.0,
        law: AssistLaw::None,
    };
    solve_point(&ship, &base_req, None, warm)
}

/// The profile's bins (condition with the bin's resistance margin, speed, hours), in order.
fn tasks(profile: &Profile) -> Vec<BinTask<'_>> {
    profile
        .conditions
        .iter()
        .flat_map(|pc| {
            pc.bins.iter().map(move |b| BinTask {
                condition: &pc.name,
                cond: with_margin(&pc.condition, b.resistance_margin),
                speed_kn: b.speed_kn,
                speed: b.speed,
                hours: b.hours,
                margin: b.resistance_margin,
            })
        })
        .collect()
}

/// The β = 0 baselines of every bin of a profile (MODEL.md §4.4), in profile order.
///
/// A baseline has no bleed and no assist, so it does not depend on the design variables (pipe,
/// bleed limit, assist rating and gain act only through the ALS point): an optimiser solves the
/// baselines of its plant once and evaluates every design against them
/// ([`evaluate_with_baselines`]). Bins are solved in parallel from deterministic starts; a bin
/// whose cold start fails is retried by continuation from its nearest converged neighbour of
/// the same condition (closest speed, the lower on ties), a sequential pass in profile order.
#[derive(Debug, Clone)]
pub struct Baselines {
    points: Vec<Result<SteadyPoint, SteadyError>>,
}

impl Baselines {
    /// Solves the baselines of `profile` on `plant`.
    pub fn solve(plant: &Plant, profile: &Profile) -> Baselines {
        let tasks = tasks(profile);
        let mut points: Vec<Result<SteadyPoint, SteadyError>> = tasks
            .par_iter()
            .map(|t| solve_baseline(t, plant, None))
            .collect();
        for i in 0..points.len() {
            if points[i].is_ok() {
                continue;
            }
            let donor = (0..points.len())
                .filter(|&j| j != i && tasks[j].condition == tasks[i].condition)
                .filter_map(|j| points[j].as_ref().ok().map(|p| (j, p.engine_state)))
                .min_by(|(a, _), (b, _)| {
                    let da = (tasks[*a].speed - tasks[i].speed).abs();
                    let db = (tasks[*b].speed - tasks[i].speed).abs();
                    da.total_cmp(&db)
                        .then(tasks[*a].speed.total_cmp(&tasks[*b].speed))
                });
            if let Some((_, warm)) = donor {
                let retry = solve_baseline(&tasks[i], plant, Some(&warm));
                if retry.is_ok() {
                    points[i] = retry;
                }
            }
        }
        Baselines { points }
    }
}

/// The ALS point of one bin against its solved baseline, by `policy`, on `plant` (the design's
/// plant, or why the design's values were refused: then the ALS point is that error), from the
/// design's air supply (MODEL.md §7.2, §7.3).
fn solve_bin(
    task: &BinTask,
    plant: Result<&Plant, &ParamError>,
    design: &Design,
    policy: Policy,
    baseline: &Result<SteadyPoint, SteadyError>,
) -> BinResult {
    let mut result = BinResult {
        condition: task.condition.to_string(),
        speed_kn: task.speed_kn,
        hours: task.hours,
        resistance_margin: task.margin,
        baseline: baseline.clone(),
        als: None,
        als_on: false,
        beta: 0.0,
        source: match design.air_supply {
            AirSupply::Blower => AirSupply::Blower,
            AirSupply::Bleed | AirSupply::Hybrid => AirSupply::Bleed,
        },
        blower_saturated: false,
        other: None,
        outside_envelope: vec![Limit::Converged],
    };
    let Ok(base) = baseline else {
        return result;
    };
    result.outside_envelope = base.envelope_violations();
    let supply = design.air_supply;
    let bleed = supply.has_bleed() && design.bleed_limit > 0.0;
    let blower = supply.has_blower() && design.blower_flow_frac > 0.0;
    if !(bleed || blower) || !result.outside_envelope.is_empty() {
        return result;
    }
    let ship = match plant.map(|p| Ship::with_condition(p, &task.cond)) {
        Ok(Ok(s)) => s,
        Ok(Err(e)) => {
            result.als = Some(Err(SteadyError::from(e)));
            return result;
        }
        Err(e) => {
            result.als = Some(Err(SteadyError::from(e.clone())));
            return result;
        }
    };
    let bleed_point = bleed.then(|| bleed_source(&ship, task, design, policy, base));
    let blower_point = blower.then(|| blower_source(&ship, task, design, base));
    let (chosen, other) = match (bleed_point, blower_point) {
        (Some(a), Some(b)) => {
            // §7.3: the feasible source that saves more runs (the bleed on a tie); if neither
            // runs, the bleed's point says why.
            let blower_wins = b.runs() && (!a.runs() || b.saving() > a.saving());
            if blower_wins {
                (b, Some(a))
            } else {
                (a, Some(b))
            }
        }
        (Some(a), None) | (None, Some(a)) => (a, None),
        (None, None) => return result,
    };
    result.als_on = chosen.runs();
    result.beta = chosen.beta;
    result.source = chosen.source;
    result.blower_saturated = chosen.saturated;
    result.als = Some(chosen.point);
    result.other = other.map(Box::new);
    result
}

/// The bleed's ALS point of a bin by `policy` (MODEL.md §4.4).
fn bleed_source(
    ship: &Ship,
    task: &BinTask,
    design: &Design,
    policy: Policy,
    base: &SteadyPoint,
) -> SourcePoint {
    let (beta, point) = match policy {
        Policy::Reference => {
            let req = PointRequest {
                mode: Mode::ShipSpeed(task.speed),
                beta: design.bleed_limit,
                law: design.assist_law,
            };
            let p =
                solve_point(ship, &req, Some(base.P_s), Some(&base.engine_state)).map(|mut p| {
                    p.net_saving = net_saving(base, &p);
                    p
                });
            (design.bleed_limit, p)
        }
        Policy::BestBleed => best_bleed(ship, task.speed, design.assist_law, base),
    };
    SourcePoint {
        source: AirSupply::Bleed,
        beta,
        point,
        saturated: false,
    }
}

/// The blower's ALS point of a bin at the design's flow set point (MODEL.md §7.2).
fn blower_source(ship: &Ship, task: &BinTask, design: &Design, base: &SteadyPoint) -> SourcePoint {
    let mode = Mode::ShipSpeed(task.speed);
    let b = solve_blower_point(ship, mode, design.blower_flow_frac, base);
    let saturated = b.as_ref().is_ok_and(|b| b.blower_saturated);
    SourcePoint {
        source: AirSupply::Blower,
        beta: design.blower_flow_frac,
        point: b.map(|b| b.point),
        saturated,
    }
}

/// Evaluates `design` over `profile` with `policy` (MODEL.md §4.4).
pub fn evaluate(plant: &Plant, profile: &Profile, design: &Design, policy: Policy) -> Evaluation {
    let baselines = Baselines::solve(plant, profile);
    evaluate_with_baselines(plant, profile, design, policy, &baselines)
}

/// As [`evaluate`], against `baselines` solved by [`Baselines::solve`] for the same `plant` and
/// `profile`.
pub fn evaluate_with_baselines(
    plant: &Plant,
    profile: &Profile,
    design: &Design,
    policy: Policy,
    baselines: &Baselines,
) -> Evaluation {
    let tasks = tasks(profile);
    let fresh;
    let baselines = if baselines.points.len() == tasks.len() {
        baselines
    } else {
        // Baselines of another profile: solve this one's rather than misalign the bins.
        fresh = Baselines::solve(plant, profile);
        &fresh
    };
    let plant = design.apply(plant);
    let bins: Vec<BinResult> = tasks
        .par_iter()
        .zip(baselines.points.par_iter())
        .map(|(t, b)| solve_bin(t, plant.as_ref(), design, policy, b))
        .collect();
    Evaluation {
        policy,
        design: *design,
        bins,
    }
}

/// One cell of a feasibility map: the ALS point at (speed, β).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapCell {
    /// Ship speed \[kn\].
    pub speed_kn: f64,
    /// Bleed fraction [-].
    pub beta: f64,
    /// Net saving of the point if it is feasible [-].
    pub net_saving: Option<f64>,
    /// The binding constraint of an infeasible point (the first violated, in §4.3 order), or the
    /// failure reason.
    pub binding: Option<String>,
}

/// Feasibility map of one profile condition over speed × bleed fraction (MODEL.md §4.3, §4.4):
/// every cell is an ALS point of the design's assist law at that β, against its own baseline.
/// Cells are independent and solved in parallel; rows are bleed fractions, columns speeds.
pub fn feasibility_map(
    plant: &Plant,
    cond: &LoadingCondition,
    design: &Design,
    speeds_kn: &[f64],
    betas: &[f64],
) -> Vec<Vec<MapCell>> {
    let plant = design.apply(plant);
    let cells: Vec<(f64, f64)> = betas
        .iter()
        .flat_map(|&b| speeds_kn.iter().map(move |&v| (v, b)))
        .collect();
    let solved: Vec<MapCell> = cells
        .par_iter()
        .map(|&(v_kn, beta)| {
            let cell = |net_saving, binding| MapCell {
                speed_kn: v_kn,
                beta,
                net_saving,
                binding,
            };
            let ship = match plant.as_ref().map(|p| Ship::with_condition(p, cond)) {
                Ok(Ok(s)) => s,
                Ok(Err(e)) => return cell(None, Some(e.to_string())),
                Err(e) => return cell(None, Some(e.to_string())),
            };
            let req = PointRequest {
                mode: Mode::ShipSpeed(crate::units::kn_to_mps(v_kn)),
                beta,
                law: design.assist_law,
            };
            match crate::plant::steady::solve_pair(&ship, &req, None) {
                Ok(pair) if !pair.baseline.envelope_violations().is_empty() => {
                    cell(None, Some("outside_envelope".into()))
                }
                Ok(pair) if pair.point.feasible => cell(Some(pair.point.net_saving), None),
                Ok(pair) => cell(None, pair.point.violated.first().map(|l| l.to_string())),
                Err(_) => cell(None, Some(Limit::Converged.name().into())),
            }
        })
        .collect();
    solved
        .chunks(speeds_kn.len().max(1))
        .map(|row| row.to_vec())
        .collect()
}

/// Cost of one profile bin of a design's evaluation against solved baselines [core-seconds]
/// (the work budget, [`crate::work`]): its ALS point by continuation from the baseline, about
/// 23 µs for the reference policy on the 2-core CI machine (`cargo bench --bench points`: a
/// 64-design sweep of the 19-bin sample profile in 27.5 ms on one thread), and twice that with
/// the bisection on β of the best-bleed policy (0.65 ms against 0.35 ms per profile,
/// `cargo bench --bench profile`); rounded up.
pub fn bin_cost_s(policy: Policy) -> f64 {
    match policy {
        Policy::Reference => 25e-6,
        Policy::BestBleed => 50e-6,
    }
}

/// Bytes of one bin's result in memory (its baseline and ALS point records, [`BinResult`]).
pub const BIN_BYTES: f64 = 2e3;
