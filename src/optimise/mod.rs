//! Design optimisation (issue: `airlube optimise`): which pipe diameter, bleed limit, assist rating
//! and droop gain give the highest annual net fuel saving (or NPV) over the operating profile,
//! subject to the steady operating policy and the transient checks of MODEL.md §4.5.
//!
//! # Algorithm
//! The objective is a staircase: every profile bin's ALS is on or off (its ALS point feasible
//! and saving, or not), so the annual saving is a sum of smooth terms switched by feasibility
//! boundaries, with jumps where a bin switches — and transient limits cut it further. A
//! population search lands in a basin that depends on its seed; this one does not:
//!
//! 1. **One search per assist law** of the study's choices (the droop gain is not a variable of
//!    the astatic law) on the unit box of the free variables, by [`search::multistart`]: a
//!    fixed Halton start set (the seed only permutes its submission order), compass searches
//!    from the best start of each basin in lock-step, basin bookkeeping (searches that meet
//!    stop), and a polish of the best basin (Nelder–Mead, fine axis scans over the steps of the
//!    staircase, a last compass search at a fine step).
//! 2. **Transient checks only where they matter** ([`gate::GatedObjective`]). Steady
//!    evaluations cost milliseconds, a transient check about half a second: a design is checked
//!    only when it would beat the incumbent, only if no earlier failed check dominates it (at
//!    least as much bleed, no more droop gain or rating, same demanding bin), and only once
//!    (cached). The law's best is confirmed by a real check at the end
//!    ([`gate::GatedObjective::confirm_best`]).
//! 3. **Tie-break on capital** (fuel objective): among designs within [`TIE_TOLERANCE`]
//!    (relative) of the best annual saving, the one with the lowest capital cost is reported.
//!    The assist rating only enters the steady model as a constraint, and the pipe diameter
//!    mostly through its constraints, so the saving is flat in both above what the ON bins need
//!    and any rating above that was arbitrary. From the cheapest design within the tolerance
//!    ([`lowest_capital`]) the pipe is reduced by bisection while the saving stays within the
//!    tolerance, then the blower flow (when free) to the smallest set point with the same
//!    objective (a blower saturated at its rating delivers the same flow above it, so any set
//!    point on that plateau was arbitrary), then the rating is set to the largest assist power
//!    of the bins the ALS runs
//!    in (the smallest that keeps every one of them on). The result is checked in transients
//!    (where the rating clips the assist command); if it fails, ratings between it and the
//!    law's best are tried in ascending order.
//!
//! Deterministic and independent of the seed; bit-identical whatever the thread count (batches
//! are evaluated in parallel and read back in batch order; all decisions are sequential).

pub mod cost;
pub mod explore;
pub mod gains;
pub mod gate;
pub mod limit_prices;
pub mod problem;
pub mod robust;
pub use airlube_numerics::search;
mod tie_break;
pub mod transient_check;

use std::time::Instant;

use serde::Serialize;

use crate::design::{Design, Source, VARIABLES};
use crate::evaluate::Evaluation;
use crate::model::assist::AssistLaw;
use crate::model::blower::AirSupply;
use crate::profile::Profile;
use crate::study::{Objective as Goal, Study};
use gate::GatedObjective;
use problem::{DesignKpis, DesignMap, PlantObjective};
use search::{
    Eval, HistoryEntry, MultiStartSettings, NmSettings, Objective, PsoSettings, SearchError,
    SearchSettings, SurrogateSettings,
};
use tie_break::smallest_where;

/// Relative tolerance of the capital tie-break: designs whose annual saving is within this
/// fraction (0.05 %) of the best are treated as equal, and the cheapest is reported.
pub const TIE_TOLERANCE: f64 = 5e-4;

/// Bisection steps of each reduction of the tie-break, the pipe diameter's and the blower flow's
/// (range / 2¹⁰).
pub const PIPE_BISECTIONS: usize = 10;

/// The search of one assist law and air supply.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawSearch {
    /// Air supply (MODEL.md §7.2, §7.3).
    #[serde(serialize_with = "by_name")]
    pub air_supply: AirSupply,
    /// Assist law (`none` for the blower, which has no assist).
    #[serde(serialize_with = "by_name")]
    pub law: AssistLaw,
    /// Free variable names.
    pub free: Vec<String>,
    /// Best-so-far history.
    pub history: Vec<HistoryEntry>,
    /// Objective evaluations (designs evaluated over the profile).
    pub evaluations: usize,
    /// The law's best design, or why there is none.
    pub best: Option<DesignKpis>,
    /// Why the search found nothing, if so.
    pub failure: Option<String>,
}

/// A law or supply serialized by its study name.
fn by_name<T: std::fmt::Debug + Named, S: serde::Serializer>(
    v: &T,
    s: S,
) -> Result<S::Ok, S::Error> {
    s.serialize_str(v.name())
}

/// What has a study name.
trait Named {
    fn name(&self) -> &'static str;
}

impl Named for AssistLaw {
    fn name(&self) -> &'static str {
        AssistLaw::name(*self)
    }
}

impl Named for AirSupply {
    fn name(&self) -> &'static str {
        AirSupply::name(*self)
    }
}

impl LawSearch {
    /// "bleed/droop", "blower", "hybrid/astatic": the search's supply and law, as reports name it.
    pub fn label(&self) -> String {
        search_label(self.air_supply, self.law)
    }
}

/// The searches of a study (MODEL.md §7.2, §7.3): for each air supply of its choices, one per
/// assist law for the bleed and the hybrid, and one for the blower alone (no assist).
pub fn searches_of(study: &Study) -> Vec<(AirSupply, AssistLaw)> {
    let laws = &study.design.assist_law.choices;
    study
        .design
        .air_supply
        .choices
        .iter()
        .flat_map(|&supply| match supply {
            AirSupply::Blower => vec![(supply, AssistLaw::None)],
            AirSupply::Bleed | AirSupply::Hybrid => laws.iter().map(|&law| (supply, law)).collect(),
        })
        .collect()
}

/// The name of the search of `supply` with assist law `law`: "bleed/droop", "blower" (which has
/// no assist), "hybrid/astatic".
pub fn search_label(supply: AirSupply, law: AssistLaw) -> String {
    if supply == AirSupply::Blower {
        supply.name().to_string()
    } else {
        format!("{}/{}", supply.name(), law.name())
    }
}

/// Everything the optimisation found.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The optimum.
    pub best: DesignKpis,
    /// Its profile evaluation.
    pub best_eval: Evaluation,
    /// The study's start design, evaluated the same way.
    pub start: DesignKpis,
    /// The start design's profile evaluation.
    pub start_eval: Evaluation,
    /// Per-law searches.
    pub searches: Vec<LawSearch>,
    /// The best design of each air supply of the study's choices, in their order (MODEL.md
    /// §7.2, §7.3): the optimum itself for its own supply, the best of its searches for the
    /// others; a supply whose searches found nothing is left out.
    pub supplies: Vec<SupplyBest>,
    /// Every design evaluated, all laws, in order.
    pub evaluated: Vec<DesignKpis>,
    /// Free variables of the optimum that sit on a bound.
    pub bound_active: Vec<String>,
    /// Total objective evaluations.
    pub evaluations: usize,
    /// Wall time of the search \[s\].
    pub wall_s: f64,
    /// The optimum (and, for the robust objective, the nominal optimum) on the study's
    /// uncertain samples, when the study declares `[uncertainty]` (MODEL.md §7.4).
    pub uncertainty: Option<robust::Assessment>,
}

/// The best design of one air supply, with its profile evaluation (the comparison of the
/// supplies, MODEL.md §7.2, §7.3).
#[derive(Debug, Clone)]
pub struct SupplyBest {
    /// The supply.
    pub supply: AirSupply,
    /// Its best design.
    pub best: DesignKpis,
    /// That design's profile evaluation.
    pub eval: Evaluation,
}

/// Why no optimum could be given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimiseError {
    /// No assist law produced a feasible design.
    #[error("no feasible design: {0}")]
    NoFeasibleDesign(String),
    /// A plant the exploration changed (a sensitivity step) is outside its declared ranges.
    #[error("a changed parameter is out of range: {0}")]
    Parameter(#[from] crate::params::spec::ParamError),
    /// An uncertain sample's study or profile is refused (MODEL.md §7.4).
    #[error(transparent)]
    Uncertainty(#[from] crate::study::InputError),
}

/// Settings of the former swarm pipeline ([`search::optimise`]) from the study's `[optimiser]`
/// table; kept for callers that run it directly. [`optimise`] uses [`multistart_settings`].
pub fn settings(study: &Study) -> SearchSettings {
    let o = &study.optimiser;
    SearchSettings {
        pso: PsoSettings {
            particles: o.particles,
            iterations: o.iterations,
            seed: o.seed,
        },
        nelder_mead: NmSettings {
            max_iter: o.nelder_mead_iterations,
            ..NmSettings::default()
        },
        surrogate: SurrogateSettings {
            max_iter: o.surrogate_iterations,
            seed: o.seed,
            ..SurrogateSettings::default()
        },
    }
}

/// Settings of the multi-start search from the study's `[optimiser]` table (the existing keys,
/// reinterpreted; their names date from the swarm):
/// * `particles × (iterations + 1)` — the swarm's evaluation budget — is the size of the
///   Halton start set;
/// * `particles / 2` (at least 1) local searches;
/// * `3 × iterations` rounds of compass search, at most (and as many for the final polish);
/// * `nelder_mead_iterations` iterations of the Nelder–Mead polish (0: none);
/// * `surrogate_iterations` is not used (the surrogate trust region is not part of this search);
/// * `seed` permutes the submission order of the start set only.
///
/// The rest are constants: basin separation 0.2, compass steps 1/8 → 1/4096 of each range, axis
/// scans of 17 points over ±1/16 of each range.
pub fn multistart_settings(study: &Study) -> (MultiStartSettings, NmSettings) {
    let o = &study.optimiser;
    (
        MultiStartSettings {
            start_points: (o.particles * (o.iterations + 1)).max(1),
            local_searches: (o.particles / 2).max(1),
            max_rounds: (3 * o.iterations).max(1),
            seed: o.seed,
            ..MultiStartSettings::default()
        },
        NmSettings {
            max_iter: o.nelder_mead_iterations,
            initial_step: 0.05,
            tol: 1e-10,
        },
    )
}

/// The steady-feasible design of `designs` with the lowest capital cost among those whose
/// objective `goal` (the annual saving, or its quantile) is at least `threshold` and that did not
/// fail a transient check; ties go to the larger objective, then to the earlier design.
pub fn lowest_capital(designs: &[DesignKpis], threshold: f64, goal: Goal) -> Option<&DesignKpis> {
    designs
        .iter()
        .filter(|k| k.objective(goal) >= threshold)
        .filter(|k| k.transient.as_ref().is_none_or(|t| t.passed))
        .filter(|k| k.status.is_feasible())
        .fold(None, |best: Option<&DesignKpis>, k| match best {
            Some(b)
                if b.capital_usd < k.capital_usd
                    || (b.capital_usd == k.capital_usd
                        && b.objective(goal) >= k.objective(goal)) =>
            {
                Some(b)
            }
            _ => Some(k),
        })
}

/// The largest assist power W_as of the bins the ALS runs in (0 if none) \[W\]: the smallest
/// rating that keeps the evaluation's ON bins on.
pub fn assist_power_needed(eval: &Evaluation) -> f64 {
    eval.bins
        .iter()
        .filter(|b| b.als_on)
        .filter_map(|b| match &b.als {
            Some(Ok(p)) => Some(p.W_as),
            _ => None,
        })
        .fold(0.0, f64::max)
}

/// The value of the design at unit-box point `x` through the law's objective (cached; `None` if
/// known to be infeasible).
fn value_at(obj: &GatedObjective, x: &[f64]) -> Option<f64> {
    match obj.evaluate_batch(&[x.to_vec()]).pop() {
        Some(Eval::Feasible(v)) if v.is_finite() => Some(v),
        _ => None,
    }
}

/// The capital tie-break of one law (fuel objective): the cheapest design of the law within
/// `threshold` of annual saving that passes its transient checks, starting from the cheapest
/// evaluated one (see the module documentation); if every reduced design fails its transient
/// checks, the cheapest evaluated design within the threshold that passed them. `None` if there
/// is none.
fn cheapest_within(obj: &GatedObjective, threshold: f64) -> Option<DesignKpis> {
    let goal = obj.plant.study.optimiser.objective;
    // A robust search's design proven not to exceed a floor at or above the threshold may
    // reach it.
    obj.resolve_above(threshold);
    let evaluated = obj.evaluated();
    let map = obj.map();
    let mut x = map.unit(&lowest_capital(&evaluated, threshold, goal)?.design);
    let good = |x: &[f64]| value_at(obj, x).is_some_and(|v| v >= threshold);
    if good(&x) {
        // Pipe: the smallest diameter (by bisection) that keeps the saving within the tolerance.
        if let Some(k) = map.free.iter().position(|&i| i == 0) {
            x[k] = smallest_where(&x, k, good);
        }
        // Blower flow: the smallest set point with the same objective (1e-12 relative). Above what
        // its rating delivers the blower is saturated (MODEL.md §7.2) and the set point changes
        // nothing and costs nothing: where on that plateau a search stopped was chance.
        let flow = |i: &usize| VARIABLES[*i].key == "blower_flow_frac";
        if let (Some(k), Some(v)) = (map.free.iter().position(flow), value_at(obj, &x)) {
            let same = |y: &[f64]| value_at(obj, y).is_some_and(|w| w >= v - 1e-12 * v.abs());
            x[k] = smallest_where(&x, k, same);
        }
        // Rating: the largest assist power of the ON bins, then ratings up to the current one
        // until one passes the transient checks.
        let mut ladder = vec![x.clone()];
        if let Some(k) = map.free.iter().position(|&i| i == 2) {
            let eval = obj.plant.evaluation(&map.design(&x));
            let b = &map.vars[2];
            let need = ((assist_power_needed(&eval) - b.min) / (b.max - b.min)).clamp(0.0, x[k]);
            let top = x[k];
            ladder = [0.0, 0.25, 0.5, 1.0]
                .iter()
                .map(|t| {
                    let mut y = x.clone();
                    y[k] = need + t * (top - need);
                    y
                })
                .collect();
            ladder.dedup();
        }
        for y in ladder {
            if good(&y) && obj.passes(&y) {
                return Some(obj.kpis(&y));
            }
        }
    }
    // No reduced design passed: the cheapest within the threshold that passed for real.
    let passed: Vec<DesignKpis> = obj
        .evaluated()
        .into_iter()
        .filter(|k| k.transient.as_ref().is_some_and(|t| t.passed))
        .collect();
    lowest_capital(&passed, threshold, goal).cloned()
}

/// The local search of the control co-design: one compass search from `r`'s best with the
/// gains retunable ([`GatedObjective::enable_tuning`]), with [`local_settings`] (the staircase
/// was polished by the search itself). The feasible set only grows when gains may be retuned, so the result is `r`
/// unless the local search finds better.
fn codesign(
    obj: &GatedObjective,
    r: search::SearchResult,
    ms: MultiStartSettings,
    nm: NmSettings,
) -> search::SearchResult {
    let (local, no_polish) = local_settings((ms, nm));
    match search::multistart(obj, local, no_polish, Some(&r.best_x)) {
        // The retuning's history continues the search's: its evaluation counts follow on.
        Ok(l) if l.best_value > r.best_value => search::SearchResult {
            evaluations: r.evaluations + l.evaluations,
            history: r
                .history
                .into_iter()
                .chain(l.history.into_iter().map(|h| search::HistoryEntry {
                    evaluation: h.evaluation + r.evaluations,
                    ..h
                }))
                .collect(),
            ..l
        },
        Ok(l) => search::SearchResult {
            evaluations: r.evaluations + l.evaluations,
            ..r
        },
        Err(_) => r,
    }
}

/// Initial compass step of a local search (fraction of each range).
pub const LOCAL_STEP: f64 = 1.0 / 16.0;

/// The settings of a local search from a known good point: one start point besides it, one
/// compass search from [`LOCAL_STEP`] down to the global search's finest step, no Nelder–Mead or
/// axis-scan polish.
pub fn local_settings(
    (ms, nm): (MultiStartSettings, NmSettings),
) -> (MultiStartSettings, NmSettings) {
    (
        MultiStartSettings {
            start_points: 1,
            local_searches: 1,
            initial_step: LOCAL_STEP,
            scan_points: 0,
            ..ms
        },
        NmSettings { max_iter: 0, ..nm },
    )
}

/// At most this many designs are checked in transients for real when confirming a law's best
/// (best first); in practice the first passes, the dominance screen having steered the search.
pub const CONFIRM_CHECKS: usize = 12;

/// How widely [`optimise_with`] searches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reach {
    /// The whole design box: the multi-start search with the study's budget.
    Global,
    /// Around the study's start design only: one compass search from it ([`local_settings`]),
    /// as when re-optimising a known optimum under a relaxed limit.
    Local,
}

/// Runs the optimisation of `study` over `profile`; `progress` is told each law as it starts and
/// the evaluation count after every batch.
///
/// When the study declares `[uncertainty]` (MODEL.md §7.4) the optimum is evaluated on its
/// samples ([`robust`]); for the robust objective the search maximises the quantile over them,
/// and the optimum of the same quantity at the nominal inputs is searched too and evaluated on
/// the same samples, beside it.
pub fn optimise(
    study: &Study,
    profile: &Profile,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<Outcome, OptimiseError> {
    let t0 = Instant::now();
    let samples = robust::SampleSet::build(study, profile)?;
    let mut outcome = optimise_on(study, profile, progress, samples)?;
    outcome.wall_s = t0.elapsed().as_secs_f64();
    Ok(outcome)
}

/// [`optimise`] on the given samples of the study's `[uncertainty]` (`None`: the study declares
/// none), e.g. [`robust::SampleSet::exhaustive`] ones.
pub fn optimise_on(
    study: &Study,
    profile: &Profile,
    progress: &(dyn Fn(&str) + Sync),
    samples: Option<robust::SampleSet>,
) -> Result<Outcome, OptimiseError> {
    let t0 = Instant::now();
    let Some(samples) = samples else {
        return search(study, profile, progress, Reach::Global, None);
    };
    let nominal = if study.optimiser.objective == Goal::Robust {
        let mut s = study.clone();
        s.optimiser.objective = s.optimiser.quantity;
        progress("searching the optimum at the nominal inputs");
        Some(search(&s, profile, progress, Reach::Global, None)?)
    } else {
        None
    };
    let mut outcome = search(study, profile, progress, Reach::Global, Some(&samples))?;
    progress("evaluating the optimum on the uncertain samples");
    let nominal_design = nominal.as_ref().map(|n| n.best.design);
    outcome.uncertainty = Some(robust::Assessment::new(
        samples,
        &outcome.best.design,
        nominal_design.as_ref(),
    ));
    outcome.wall_s = t0.elapsed().as_secs_f64();
    Ok(outcome)
}

/// [`optimise`] over the given reach, without the report's evaluation on the uncertain samples
/// (the robust objective still searches on them).
pub fn optimise_with(
    study: &Study,
    profile: &Profile,
    progress: &(dyn Fn(&str) + Sync),
    reach: Reach,
) -> Result<Outcome, OptimiseError> {
    if study.optimiser.objective == Goal::Robust {
        let samples = robust::SampleSet::build(study, profile)?;
        search(study, profile, progress, reach, samples.as_ref())
    } else {
        search(study, profile, progress, reach, None)
    }
}

/// The study's start design over the profile, with its transient checks where the ALS runs.
fn evaluate_start(
    study: &Study,
    profile: &Profile,
    samples: Option<&robust::SampleSet>,
    start_design: &Design,
) -> (DesignKpis, Evaluation) {
    let start_obj = PlantObjective::new(
        study,
        profile,
        DesignMap::with_supply(study, start_design.assist_law, start_design.air_supply),
    )
    .with_samples(samples);
    let (start, start_eval) = start_obj.steady_kpis(start_design);
    if transient_check::check_bins(&start_eval, profile).is_empty() {
        return (start, start_eval);
    }
    let checks = start_obj.check(start_design, &start_eval, start.robust.as_ref());
    (problem::with_checks(start, checks), start_eval)
}

/// The search of [`optimise_with`]; a robust search evaluates every design on `samples`.
fn search(
    study: &Study,
    profile: &Profile,
    progress: &(dyn Fn(&str) + Sync),
    reach: Reach,
    samples: Option<&robust::SampleSet>,
) -> Result<Outcome, OptimiseError> {
    let samples = samples.filter(|_| study.optimiser.objective == Goal::Robust);
    let t0 = Instant::now();
    let goal = study.optimiser.objective;
    let start_design = Design::start(study);
    let (start, start_eval) = evaluate_start(study, profile, samples, &start_design);
    let (ms, nm) = match reach {
        Reach::Global => multistart_settings(study),
        Reach::Local => local_settings(multistart_settings(study)),
    };
    let mut searches = Vec::new();
    let mut objectives: Vec<GatedObjective> = Vec::new();
    let mut best: Option<(DesignKpis, usize)> = None;
    for (supply, law) in searches_of(study) {
        let from = match supply {
            AirSupply::Hybrid => hybrid_start(&start_design, &searches, law),
            AirSupply::Bleed | AirSupply::Blower => start_design,
        };
        let (entry, obj) = search_law(
            (study, profile, samples),
            progress,
            (supply, law),
            &from,
            (ms, nm),
        );
        if let Some(k) = &entry.best {
            let better = best
                .as_ref()
                .is_none_or(|(b, _)| k.objective(goal) > b.objective(goal));
            if better {
                best = Some((k.clone(), objectives.len()));
            }
        }
        searches.push(entry);
        objectives.push(obj);
    }
    let Some((mut best, mut best_law)) = best else {
        let why = searches
            .iter()
            .filter_map(|s| s.failure.as_ref().map(|f| format!("{}: {f}", s.label())))
            .collect::<Vec<_>>()
            .join("; ");
        return Err(OptimiseError::NoFeasibleDesign(why));
    };
    if goal == Goal::FuelSaving
        || (goal == Goal::Robust && study.optimiser.quantity == Goal::FuelSaving)
    {
        progress("choosing the cheapest design of equal saving");
        let top = best.objective(goal);
        let threshold = top - TIE_TOLERANCE * top.abs();
        for (i, obj) in objectives.iter().enumerate() {
            if let Some(k) = cheapest_within(obj, threshold) {
                let cheaper = k.capital_usd < best.capital_usd
                    || (k.capital_usd == best.capital_usd
                        && k.objective(goal) > best.objective(goal));
                if cheaper {
                    best = k;
                    best_law = i;
                }
            }
        }
    }
    if objectives[best_law].tuner.is_active() {
        progress("choosing the optimum's controller gains");
        best = objectives[best_law].canonical_gains(best);
    }
    let mut evaluated = Vec::new();
    for (entry, obj) in searches.iter_mut().zip(&objectives) {
        let all = obj.evaluated();
        entry.evaluations = all.len();
        evaluated.extend(all);
    }
    let map = objectives[best_law].map().clone();
    let best_eval = objectives[best_law].plant.evaluation(&best.design);
    let bound_active = map.bounds_active(&map.unit(&best.design));
    let supplies = supply_bests(study, &searches, &objectives, (&best, &best_eval));
    Ok(Outcome {
        supplies,
        evaluations: evaluated.len(),
        best,
        best_eval,
        start,
        start_eval,
        searches,
        evaluated,
        bound_active,
        wall_s: t0.elapsed().as_secs_f64(),
        uncertainty: None,
    })
}

/// The best design of each supply of the study (see [`Outcome::supplies`]): `optimum` for its
/// own supply, the best (by the objective, the earlier search on ties) of the searches of each
/// other supply.
fn supply_bests(
    study: &Study,
    searches: &[LawSearch],
    objectives: &[GatedObjective],
    optimum: (&DesignKpis, &Evaluation),
) -> Vec<SupplyBest> {
    let goal = study.optimiser.objective;
    study
        .design
        .air_supply
        .choices
        .iter()
        .filter_map(|&supply| {
            if supply == optimum.0.design.air_supply {
                return Some(SupplyBest {
                    supply,
                    best: optimum.0.clone(),
                    eval: optimum.1.clone(),
                });
            }
            let (k, i) = searches
                .iter()
                .enumerate()
                .filter(|(_, s)| s.air_supply == supply)
                .filter_map(|(i, s)| s.best.as_ref().map(|k| (k, i)))
                .fold(
                    None,
                    |best: Option<(&DesignKpis, usize)>, (k, i)| match best {
                        Some((b, _)) if b.objective(goal) >= k.objective(goal) => best,
                        _ => Some((k, i)),
                    },
                )?;
            let eval = objectives[i].plant.evaluation(&k.design);
            Some(SupplyBest {
                supply,
                best: k.clone(),
                eval,
            })
        })
        .collect()
}

/// The start of a hybrid search of assist law `law`: the bleed variables of the bleed search's
/// best design of that law and the blower variables of the blower search's best, on the larger
/// of their pipes — a designer fits both optimised sources on one pipe first, and a start that
/// holds both optima lets the search keep the better source of every bin (MODEL.md §7.3). A
/// source not yet searched (or that found nothing) keeps the study's start values. The gains
/// are those a source's optimum was retuned to (the blower's first: its flow loop and the
/// speed loop it disturbs are what the co-design retunes), else the study's; the hybrid's own
/// co-design retunes them again around its best.
fn hybrid_start(start: &Design, searches: &[LawSearch], law: AssistLaw) -> Design {
    let best_of = |supply: AirSupply, law: Option<AssistLaw>| {
        searches
            .iter()
            .filter(|s| s.air_supply == supply && law.is_none_or(|l| s.law == l))
            .find_map(|s| s.best.as_ref().map(|k| k.design))
    };
    let bleed = best_of(AirSupply::Bleed, Some(law));
    let blower = best_of(AirSupply::Blower, None);
    let mut d = *start;
    for v in &VARIABLES {
        let of = |best: Option<Design>| best.map(|b| (v.get)(&b));
        let value = match v.source {
            Source::Bleed => of(bleed),
            Source::Blower => of(blower),
            // Shared by both sources (the pipe): the bleed optimum's, widened to the blower's.
            Source::Any => {
                let shared = of(bleed).unwrap_or((v.get)(start));
                Some(of(blower).map_or(shared, |x| shared.max(x)))
            }
        };
        if let Some(x) = value {
            (v.set)(&mut d, x);
        }
    }
    let bleed_gains = bleed.map(|b| b.gains);
    let blower_gains = blower.map(|b| b.gains);
    d.gains = [blower_gains, bleed_gains]
        .into_iter()
        .flatten()
        .find(|g| *g != start.gains)
        .unwrap_or(start.gains);
    d
}

/// The search of one assist law from the start design (the multi-start, or the start design
/// alone when no variable is free), with the controller gains retuned around its best when the
/// study frees them; the best design confirmed by its transient checks.
fn search_law<'a>(
    (study, profile, samples): (&'a Study, &'a Profile, Option<&'a robust::SampleSet>),
    progress: &'a (dyn Fn(&str) + Sync),
    (supply, law): (AirSupply, AssistLaw),
    start_design: &Design,
    (ms, nm): (MultiStartSettings, NmSettings),
) -> (LawSearch, GatedObjective<'a>) {
    let map = DesignMap {
        gains: start_design.gains,
        ..DesignMap::with_supply(study, law, supply)
    };
    let mut entry = LawSearch {
        air_supply: supply,
        law,
        free: map
            .free
            .iter()
            .map(|&i| VARIABLES[i].key.to_string())
            .collect(),
        history: Vec::new(),
        evaluations: 0,
        best: None,
        failure: None,
    };
    progress(&format!("searching {}", entry.label()));
    let obj = GatedObjective::new(study, profile, map.clone())
        .with_samples(samples)
        .with_progress(progress);
    let start_x = map.unit(&Design {
        assist_law: law,
        air_supply: supply,
        ..*start_design
    });
    let result: Result<search::SearchResult, SearchError> = if map.free.is_empty() {
        match obj.evaluate_batch(std::slice::from_ref(&start_x)).pop() {
            Some(Eval::Feasible(v)) => Ok(search::SearchResult {
                best_x: start_x.clone(),
                best_value: v,
                evaluations: 1,
                history: Vec::new(),
            }),
            _ => Err(SearchError::NoFeasiblePoint { evaluations: 1 }),
        }
    } else {
        search::multistart(&obj, ms, nm, Some(&start_x))
    };
    let result = match result {
        Ok(r) if obj.tuner.is_active() => {
            progress(&format!(
                "{}: retuning the controller gains around the best design",
                entry.label()
            ));
            obj.enable_tuning();
            Ok(codesign(&obj, r, ms, nm))
        }
        other => other,
    };
    match result {
        Ok(r) => {
            let kpis = obj.confirm_best(CONFIRM_CHECKS);
            if kpis.is_none() {
                entry.failure = Some("no design passed the transient checks".into());
            }
            entry.history = r.history;
            entry.best = kpis;
        }
        Err(e) => entry.failure = Some(e.to_string()),
    }
    (entry, obj)
}
