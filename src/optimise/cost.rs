//! The cost of an optimisation, estimated before it starts ([`crate::work`]): how many designs
//! it evaluates over the profile and how many transient checks it runs, priced per profile bin
//! ([`crate::evaluate::bin_cost_s`]) and per check ([`crate::transient::cost`] at the study's
//! pipe nodes).
//!
//! The number of designs a search evaluates is not known in advance (a local search stops when
//! its step is small enough), so it is bounded from the search settings and calibrated on the
//! shipped study: per search ([`super::searches_of`]: each air supply with each assist law it
//! uses), the start set (`particles × (iterations + 1)`), the local and final compass searches
//! (at most `3 × iterations` rounds of two polls per free variable of that supply and law, each
//! of the `particles / 2` searches and the polish) and the Nelder–Mead polish, times
//! `SEARCH_SHARE`; then the design maps (`map_points²` per pair of free variables), and the
//! limit prices (a local search per §4.3 limit that can bind) — a hybrid design counted twice,
//! as it solves every bin with both sources (MODEL.md §7.3); and once for the study, the rating
//! sweep and the sensitivity study. Transient checks are counted per search
//! (`CHECKS_PER_SEARCH`) and per search and candidate gain set of the control co-design
//! (`CODESIGN_CHECKS`). For the shipped study (five searches) the estimate is about 51 s on 2
//! cores, some four times the 14 s the whole main job takes: an upper bound, not a prediction.

use super::problem::DesignMap;
use super::{multistart_settings, searches_of};
use crate::evaluate::{bin_cost_s, BIN_BYTES};
use crate::model::blower::AirSupply;
use crate::model::control::ControlMode;
use crate::profile::Profile;
use crate::study::Study;
use crate::transient::ScenarioSpec;
use crate::work::{Estimate, MAX_THREADS};

/// Share of the bound on a search's evaluations that a search makes, at most (the shipped
/// study's searches make about a third of it; the rest is margin).
const SEARCH_SHARE: f64 = 0.6;

/// Transient checks of one search with the study's gains (the shipped study's searches run a
/// few dozen in all).
const CHECKS_PER_SEARCH: f64 = 40.0;

/// Checks of one search's control co-design per candidate gain set (a retuned check tries the
/// candidates until one passes; the retuning searches around the search's best only).
const CODESIGN_CHECKS: f64 = 8.0;

/// Local searches of the limit prices: one per §4.3 limit that can bind, and the reference.
const LIMIT_PRICE_SEARCHES: f64 = 12.0;

/// Steps of the sensitivity study (ten parameters, down and up), each a design evaluation and
/// its own baselines, all at once.
const SENSITIVITY_CASES: f64 = 40.0;

/// Bytes per design held by the optimiser (its record and cache entry).
const DESIGN_BYTES: f64 = 4e3;

/// Bytes written by the report besides its tables (figures, pages).
const REPORT_BYTES: f64 = 3e7;

/// Profile evaluations one design of `supply` costs, in units of a bleed design's: a hybrid
/// design solves every bin with both sources and keeps the one that saves more (MODEL.md §7.3).
fn supply_weight(supply: AirSupply) -> f64 {
    match supply {
        AirSupply::Bleed | AirSupply::Blower => 1.0,
        AirSupply::Hybrid => 2.0,
    }
}

/// The estimated cost of optimising `study` over `profile` ([`super::optimise`] and the
/// exploration around the optimum, [`super::explore::around_optimum`]).
pub fn cost(study: &Study, profile: &Profile) -> Estimate {
    let o = &study.optimiser;
    let (ms, nm) = multistart_settings(study);
    let bins = profile.bin_count() as f64;
    let mut designs = 0.0;
    let mut checks = 0.0;
    let gain_sets = if study.design.gains.iter().any(Option::is_some) {
        1.0 + o.gain_candidates as f64
    } else {
        0.0
    };
    for (supply, law) in searches_of(study) {
        let free = DesignMap::with_supply(study, law, supply).free.len() as f64;
        let polls = 2.0 * free * ms.max_rounds as f64;
        let bound = ms.start_points as f64
            + (ms.local_searches as f64 + 1.0) * polls
            + 2.0 * nm.max_iter as f64
            + ms.scan_points as f64 * free;
        let pairs = free * (free - 1.0) / 2.0;
        let local = polls + 1.0;
        designs += supply_weight(supply)
            * (SEARCH_SHARE * bound
                + pairs * (o.map_points * o.map_points) as f64
                + LIMIT_PRICE_SEARCHES * local);
        checks += CHECKS_PER_SEARCH + CODESIGN_CHECKS * gain_sets;
    }
    designs += 2.0 * o.map_points as f64 + SENSITIVITY_CASES;
    let check = ScenarioSpec {
        name: String::new(),
        mode: ControlMode::EngineSpeed,
        law: study.design.assist_law.start,
        speed: 1.0,
        beta: 0.0,
        t_on: 20.0,
        t_off: Some(320.0),
        t_end: 600.0,
    };
    // Designs evaluated at once: a batch (the start set is the largest) on every thread; the
    // sensitivity cases besides, each with its own baselines.
    let in_flight = ms.start_points.min(MAX_THREADS) as f64;
    let check_s = 2.0 * crate::transient::cost(&check, study.plant.air.nodes).cpu_s;
    Estimate {
        cpu_s: designs * bins * bin_cost_s(o.policy) + checks * check_s,
        memory_bytes: (in_flight + SENSITIVITY_CASES) * bins * BIN_BYTES + designs * DESIGN_BYTES,
        output_bytes: REPORT_BYTES + designs * 200.0 + bins * 2e3,
        what: format!(
            "optimise: about {designs:.0} designs over {bins} bins and {checks:.0} transient checks"
        ),
    }
}
