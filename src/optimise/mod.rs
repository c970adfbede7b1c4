//! Design optimisation (issue: `airlube optimise`): which pipe diameter, bleed limit, assist rating
//! and droop gain give the highest annual net fuel saving (or NPV) over the operating profile,
//! subject to the steady operating policy and the transient checks of MODEL.md §4.5.
//!
//! One continuous search per assist law of the study's choices (the droop gain is not a variable
//! of the astatic law): particle swarm → Nelder–Mead → quadratic-surrogate trust region
//! ([`search::optimise`]) on the unit box of the free variables; the best feasible design over
//! the laws is the optimum. Deterministic from the study's seed whatever the thread count.

pub mod explore;
pub mod problem;
pub mod search;

use std::time::Instant;

use serde::Serialize;

use crate::design::Design;
use crate::evaluate::Evaluation;
use crate::model::assist::AssistLaw;
use crate::profile::Profile;
use crate::study::Study;
use problem::{DesignKpis, DesignMap, PlantObjective};
use search::{
    HistoryEntry, NmSettings, PsoSettings, SearchError, SearchSettings, SurrogateSettings,
};

/// The search of one assist law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawSearch {
    /// Assist law.
    #[serde(serialize_with = "law_name")]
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

fn law_name<S: serde::Serializer>(law: &AssistLaw, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(law.name())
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
    /// Every design evaluated, all laws, in order.
    pub evaluated: Vec<DesignKpis>,
    /// Free variables of the optimum that sit on a bound.
    pub bound_active: Vec<String>,
    /// Total objective evaluations.
    pub evaluations: usize,
    /// Wall time of the search [s].
    pub wall_s: f64,
}

/// Why no optimum could be given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimiseError {
    /// No assist law produced a feasible design.
    #[error("no feasible design: {0}")]
    NoFeasibleDesign(String),
}

/// Search settings from the study's `[optimiser]` table.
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

/// Runs the optimisation of `study` over `profile`; `progress` is told each law as it starts and
/// the evaluation count after every batch.
pub fn optimise(
    study: &Study,
    profile: &Profile,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<Outcome, OptimiseError> {
    let t0 = Instant::now();
    let goal = study.optimiser.objective;
    let start_design = Design::start(study);
    let start_obj = PlantObjective::new(
        study,
        profile,
        DesignMap::new(study, start_design.assist_law),
    );
    let (mut start, start_eval) = start_obj.steady_kpis(&start_design);
    if let Some(bin) = problem::demanding_bin(&start_eval, profile) {
        let checks =
            problem::transient_checks(study, profile, &start_design, bin, &start_obj.validity);
        start = problem::with_checks(start, checks);
    }
    let mut searches = Vec::new();
    let mut evaluated = Vec::new();
    let mut best: Option<(DesignKpis, DesignMap)> = None;
    for &law in &study.design.assist_law.choices {
        progress(&format!("searching the {} law", law.name()));
        let map = DesignMap::new(study, law);
        let obj = PlantObjective::new(study, profile, map.clone()).with_progress(progress);
        let start_x = map.unit(&Design {
            assist_law: law,
            ..start_design
        });
        let result: Result<search::SearchResult, SearchError> = if map.free.is_empty() {
            use search::Objective;
            match obj.evaluate_batch(std::slice::from_ref(&start_x)).pop() {
                Some(search::Eval::Feasible(v)) => Ok(search::SearchResult {
                    best_x: start_x.clone(),
                    best_value: v,
                    evaluations: 1,
                    history: Vec::new(),
                }),
                _ => Err(SearchError::NoFeasiblePoint { evaluations: 1 }),
            }
        } else {
            search::optimise(&obj, settings(study), Some(&start_x))
        };
        let mut entry = LawSearch {
            law,
            free: map
                .free
                .iter()
                .map(|&i| problem::VARIABLES[i].to_string())
                .collect(),
            history: Vec::new(),
            evaluations: 0,
            best: None,
            failure: None,
        };
        match result {
            Ok(r) => {
                let design = map.design(&r.best_x);
                let kpis = obj.confirm(&design);
                if kpis.is_none() {
                    entry.failure = Some("no design passed the transient checks".into());
                }
                entry.history = r.history;
                entry.best = kpis.clone();
                if let Some(k) = kpis {
                    let better = best
                        .as_ref()
                        .is_none_or(|(b, _)| k.objective(goal) > b.objective(goal));
                    if better {
                        best = Some((k, map.clone()));
                    }
                }
            }
            Err(e) => entry.failure = Some(e.to_string()),
        }
        let all = obj.evaluated();
        entry.evaluations = all.len();
        evaluated.extend(all);
        searches.push(entry);
    }
    let Some((best, map)) = best else {
        let why = searches
            .iter()
            .filter_map(|s| s.failure.as_ref().map(|f| format!("{}: {f}", s.law.name())))
            .collect::<Vec<_>>()
            .join("; ");
        return Err(OptimiseError::NoFeasibleDesign(why));
    };
    let best_obj = PlantObjective::new(study, profile, map.clone());
    let (_, best_eval) = best_obj.steady_kpis(&best.design);
    let bound_active = map.bounds_active(&map.unit(&best.design));
    Ok(Outcome {
        evaluations: evaluated.len(),
        best,
        best_eval,
        start,
        start_eval,
        searches,
        evaluated,
        bound_active,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}
