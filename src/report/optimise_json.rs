//! The JSON summary of an optimisation (`summary.json` and the `--json` output of `optimise`),
//! typed: every key in its place, every number checked finite when written
//! ([`crate::outdir::atomic::json_text`]). Built by
//! [`super::optimise_report::summary_json`], which adds the verdict.

use serde::Serialize;

use super::emissions_section::{emissions_json, EmissionsJson};
use super::exploration::Exploration;
use super::provenance::Provenance;
use super::regulation_section::{regulation_json, RegulationJson};
use super::ship_section::{ship_json, ShipJson};
use super::supply_section::{supplies_json, SuppliesJson};
use super::uncertainty_section::{robust_json, RobustJson};
use crate::design::Design;
use crate::optimise::limit_prices::LimitPrice;
use crate::optimise::transient_check::{TransientChecks, TransientFailure};
use crate::optimise::{LawSearch, Outcome};
use crate::profile::Profile;
use crate::study::Study;
use crate::transient::KeyFigures;

/// The JSON summary of an optimisation: the optimum and its figures, its transient checks, the
/// start, the searches, emissions and regulatory credit, then what the run computed besides
/// (limit prices, the study gains' checks, provenance: each only when computed), the resistance
/// section, the exclusions, the supplies compared and the robust figures (each only when there
/// is more than one supply, or `[uncertainty]`).
#[derive(Debug, Serialize)]
pub struct OptimiseJson<'a> {
    study: &'a str,
    profile: &'a str,
    design: &'a Design,
    objective: &'static str,
    policy: &'static str,
    net_saving_frac: f64,
    fuel_saved_t_per_yr: f64,
    npv_usd: f64,
    payback_yr: Option<f64>,
    capital_usd: f64,
    economic: bool,
    break_even_fuel_price_usd_per_t: Option<f64>,
    verdict: String,
    als_on_h_per_yr: f64,
    bound_active: &'a [String],
    transient_checks: Option<ChecksJson<'a>>,
    start: StartJson<'a>,
    searches: Vec<SearchJson<'a>>,
    emissions: Option<EmissionsJson>,
    regulatory_credit: Option<RegulationJson<'a>>,
    evaluations: usize,
    wall_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    limit_prices: Option<&'a [LimitPrice]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    study_gains_transients: Option<GainsChecksJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    provenance: Option<&'a Provenance>,
    resistance: ShipJson<'a>,
    excluded: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    air_supplies: Option<SuppliesJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    robust: Option<RobustJson<'a>>,
}

/// The optimum's transient checks: the bin checked, each run's bin, the outcome and the runs'
/// key figures.
#[derive(Debug, Serialize)]
struct ChecksJson<'a> {
    condition: &'a str,
    #[serde(rename = "V_kn")]
    v_kn: f64,
    run_bins: Vec<RunBinJson<'a>>,
    passed: bool,
    violated: &'a [TransientFailure],
    runs: &'a [KeyFigures],
}

/// The bin one transient run sailed.
#[derive(Debug, Serialize)]
struct RunBinJson<'a> {
    run: &'a str,
    condition: &'a str,
    #[serde(rename = "V_kn")]
    v_kn: f64,
}

/// The outcome of the transient checks with the study's own gains.
#[derive(Debug, Serialize)]
struct GainsChecksJson<'a> {
    passed: bool,
    violated: &'a [TransientFailure],
}

/// The start design and its figures.
#[derive(Debug, Serialize)]
struct StartJson<'a> {
    design: &'a Design,
    net_saving_frac: f64,
    fuel_saved_t_per_yr: f64,
    npv_usd: f64,
}

/// One search (an air supply and assist law): its free variables, cost and best fuel saving
/// (`null` if it found no design), or why it failed.
#[derive(Debug, Serialize)]
struct SearchJson<'a> {
    air_supply: &'static str,
    assist_law: &'static str,
    free: &'a [String],
    evaluations: usize,
    best_fuel_saved_t_per_yr: Option<f64>,
    failure: Option<&'a str>,
}

/// The transient checks `c` as JSON.
fn checks_json(c: &TransientChecks) -> ChecksJson<'_> {
    ChecksJson {
        condition: &c.condition,
        v_kn: c.speed_kn,
        run_bins: c
            .runs
            .iter()
            .zip(&c.run_bins)
            .map(|(f, b)| RunBinJson {
                run: &f.scenario,
                condition: &b.0,
                v_kn: b.1,
            })
            .collect(),
        passed: c.passed,
        violated: &c.violated,
        runs: &c.runs,
    }
}

/// The search `s` as JSON.
fn search_json(s: &LawSearch) -> SearchJson<'_> {
    SearchJson {
        air_supply: s.air_supply.name(),
        assist_law: s.law.name(),
        free: &s.free,
        evaluations: s.evaluations,
        best_fuel_saved_t_per_yr: s.best.as_ref().map(|b| b.fuel_saved_t),
        failure: s.failure.as_deref(),
    }
}

/// The JSON summary of the optimisation `outcome` of `study` on `profile`, with the run's
/// exploration `ex` and the report's `verdict`.
pub fn optimise_json<'a>(
    study: &'a Study,
    profile: &'a Profile,
    outcome: &'a Outcome,
    ex: &'a Exploration,
    verdict: String,
) -> OptimiseJson<'a> {
    let b = &outcome.best;
    OptimiseJson {
        study: &study.name,
        profile: &profile.name,
        design: &b.design,
        objective: study.optimiser.objective.name(),
        policy: study.optimiser.policy.label(),
        net_saving_frac: b.net_saving,
        fuel_saved_t_per_yr: b.fuel_saved_t,
        npv_usd: b.npv_usd,
        payback_yr: b.payback_yr,
        capital_usd: b.capital_usd,
        economic: b.npv_usd >= 0.0 && b.fuel_saved_t > 0.0,
        break_even_fuel_price_usd_per_t: study
            .economics
            .break_even_fuel_price(b.capital_usd, b.fuel_saved_t),
        verdict,
        als_on_h_per_yr: b.als_on_hours,
        bound_active: &outcome.bound_active,
        transient_checks: ex.checks.as_ref().map(checks_json),
        start: StartJson {
            design: &outcome.start.design,
            net_saving_frac: outcome.start.net_saving,
            fuel_saved_t_per_yr: outcome.start.fuel_saved_t,
            npv_usd: outcome.start.npv_usd,
        },
        searches: outcome.searches.iter().map(search_json).collect(),
        emissions: emissions_json(
            study,
            &outcome.best_eval,
            Some((b.capital_usd, b.fuel_saved_t)),
        ),
        regulatory_credit: ex.regulatory.as_ref().map(regulation_json),
        evaluations: outcome.evaluations,
        wall_s: outcome.wall_s,
        limit_prices: ex.limit_prices.as_ref().map(|lp| lp.prices.as_slice()),
        study_gains_transients: ex.study_gains_checks.as_ref().map(|c| GainsChecksJson {
            passed: c.passed,
            violated: &c.violated,
        }),
        provenance: ex.provenance.as_ref(),
        resistance: ship_json(study),
        excluded: outcome.best_eval.exclusions(),
        air_supplies: supplies_json(outcome, &study.optimiser),
        robust: robust_json(study, outcome),
    }
}
