//! `airlube optimise`: the ALS design with the highest net fuel saving (or NPV) over the
//! profile, subject to the transient checks, explored around ([`crate::optimise::explore`]) and
//! written as a report.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::args::OptimiseArgs;
use super::output::{emit, json_out, message, printable, warn_all, CliError};
use super::{load_study_and_profile, progress, require_sailable_bins, EXIT_LIMIT};
use crate::design::Design;
use crate::evaluate::evaluate;
use crate::optimise::explore::around_optimum;
use crate::optimise::transient_check::TransientChecks;
use crate::optimise::Outcome;
use crate::outdir::{OutDir, Publish};
use crate::profile::Profile;
use crate::report::exploration::Exploration;
use crate::report::optimise_report::{codesign_sentence, summary_json, verdict, write_report};
use crate::report::provenance::Provenance;
use crate::study::overrides::Override;
use crate::study::Study;
use crate::work::BUDGET;

/// The checked arguments of `optimise`: the study with the command-line settings applied, its
/// profile, and the claimed report folder.
struct OptimiseRun {
    /// The study, with `--seed`, `--objective`, `--policy` and `--fixed-gains` applied.
    study: Study,
    /// The voyage profile.
    prof: Profile,
    /// Where the profile was read.
    profile_path: PathBuf,
    /// The report folder (`--out`, default `reports/<study name>`).
    out: PathBuf,
    /// The claimed report folder.
    claimed: OutDir,
}

/// Loads the study and profile of `a`, applies the command-line settings and claims the report
/// folder.
fn check(a: &OptimiseArgs, sets: &[Override]) -> Result<OptimiseRun, CliError> {
    let (mut study, prof, profile_path) =
        load_study_and_profile(&a.study, a.profile.as_deref(), sets)?;
    if let Some(seed) = a.seed {
        study.optimiser.seed = seed;
    }
    if let Some(objective) = a.objective {
        study.optimiser.objective = objective.into();
    }
    if let Some(q) = a.quantile {
        study.optimiser.quantile = q;
    }
    if study.optimiser.objective == crate::study::Objective::Robust && study.uncertainty.is_none() {
        return Err(CliError::Input(format!(
            "--objective robust: {} declares no [uncertainty] inputs to be robust against",
            a.study.display()
        )));
    }
    if let Some(policy) = a.policy {
        study.optimiser.policy = policy.into();
    }
    if a.fixed_gains {
        study.design.gains = [None; 4];
    }
    crate::optimise::robust::check_work(&study).map_err(CliError::Input)?;
    crate::optimise::cost::cost(&study, &prof)
        .check(&BUDGET, a.allow_long)
        .map_err(|e| CliError::Input(format!("{}: {e}", a.study.display())))?;
    // The default folder is reports/<name>, relative to the working directory; `reports` is
    // created if missing. A study name is an identifier (validated), never a path.
    let (out, default_out) = match &a.out {
        Some(o) => (o.clone(), false),
        None => (PathBuf::from("reports").join(&study.name), true),
    };
    let claimed = OutDir::claim(&out, &[&a.study, &profile_path], "optimise", default_out)
        .map_err(CliError::Refused)?;
    Ok(OptimiseRun {
        study,
        prof,
        profile_path,
        out,
        claimed,
    })
}

/// Runs `airlube optimise`. No feasible design is exit 3 (exit 4 under `--strict`); under
/// `--strict` an optimum that fails its transient checks is exit 4, after the report.
pub(super) fn optimise_cmd(a: &OptimiseArgs, sets: &[Override]) -> Result<ExitCode, CliError> {
    let mut run = check(a, sets)?;
    let (study, prof) = (&run.study, &run.prof);
    let start = Design::start(study);
    let start_eval = evaluate(&study.plant, prof, &start, study.optimiser.policy);
    require_sailable_bins(&start_eval, &run.profile_path)?;
    if !a.json && !a.quiet {
        warn_all(&start_eval);
    }
    let bar = progress::spinner(progress::shown(a.quiet || a.json));
    let progress = |msg: &str| bar.set_message(msg.to_string());
    let outcome = match crate::optimise::optimise(study, prof, &progress) {
        Ok(o) => o,
        Err(e) => {
            bar.finish_and_clear();
            if a.json {
                emit(&json_out(&Failed {
                    status: e.to_string(),
                    design: None,
                })?)?;
            }
            if a.strict {
                message(format!("--strict: {e}"));
                return Ok(ExitCode::from(EXIT_LIMIT));
            }
            return Err(e.into());
        }
    };
    // The design maps, the sensitivity and the limit prices are of the nominal quantity (a
    // robust objective's quantile per map cell would cost a profile evaluation per sample).
    let mut nominal = study.clone();
    nominal.optimiser.objective = study.optimiser.nominal_objective();
    let around = around_optimum(&nominal, prof, &outcome, &progress)?;
    let ex = Exploration {
        maps: around.maps,
        rating_sweep: around.rating_sweep,
        pareto: around.pareto,
        sensitivity: around.sensitivity,
        transient_sets: around.transient_sets,
        checks: around.checks,
        study_gains_checks: around.study_gains_checks,
        limit_prices: Some(around.limit_prices),
        regulatory: crate::regulation::RegulatoryCredit::of(study, &outcome.best_eval),
        provenance: Some(Provenance::collect(
            Some(study.optimiser.seed),
            &[
                ("study", a.study.as_path()),
                ("profile", run.profile_path.as_path()),
            ],
        )),
    };
    bar.set_message(printable(
        &format!("writing the report to {}", run.out.display()),
        false,
    ));
    let written = run.claimed.publish(Publish::Replace, |stage| {
        write_report(study, prof, &outcome, &ex, stage)
    });
    bar.finish_and_clear();
    written.map_err(CliError::Write)?;
    let text = if a.json {
        json_out(&summary_json(study, prof, &outcome, &ex))?
    } else {
        optimise_text(study, prof, &outcome, &ex, &run.out)
    };
    let code = strict_code(a.strict, ex.checks.as_ref());
    emit(&text)?;
    Ok(code)
}

/// The `--json` output of an optimisation that found no design: why, and no design (`null`).
#[derive(serde::Serialize)]
struct Failed {
    status: String,
    design: Option<Design>,
}

/// The exit code of `optimise`: [`EXIT_LIMIT`] under `--strict` when the optimum's transient
/// `checks` fail or there are none (no profile bin runs the ALS: no feasible ALS design), saying
/// why, else success.
fn strict_code(strict: bool, checks: Option<&TransientChecks>) -> ExitCode {
    match checks {
        _ if !strict => ExitCode::SUCCESS,
        Some(c) if c.passed => ExitCode::SUCCESS,
        Some(c) => {
            message(format!(
                "--strict: the optimum breaks transient limits: {}",
                c.violations(", ")
            ));
            ExitCode::from(EXIT_LIMIT)
        }
        None => {
            message("--strict: no feasible ALS design: the optimum never runs the ALS");
            ExitCode::from(EXIT_LIMIT)
        }
    }
}

/// "  controller gains K_pV …, K_iV … (retuned; study: …)" when the optimum's gains differ from
/// the start design's, else `None`.
fn gains_line(d: &Design, start: &Design) -> Option<String> {
    if d.gains == start.gains {
        return None;
    }
    let list = |g: &crate::params::gains::Gains| {
        crate::params::gains::GAINS
            .iter()
            .map(|v| v.show(g))
            .collect::<Vec<_>>()
            .join(", ")
    };
    Some(format!(
        "  controller gains retuned: {} (study: {})",
        list(&d.gains),
        list(&start.gains)
    ))
}

/// The optimum's design lines: its air supply where the study compares supplies, then its
/// assist law (where it has the bleed) and variables.
fn design_lines(t: &mut String, outcome: &Outcome) {
    use std::fmt::Write as _;
    let d = &outcome.best.design;
    if crate::report::supply_section::compares(outcome) {
        let _ = writeln!(t, "  air supply {}", d.air_supply);
    }
    if d.air_supply.has_bleed() {
        let _ = writeln!(
            t,
            "  assist law {}, {}",
            d.assist_law.name(),
            d.variables_text()
        );
    } else {
        let _ = writeln!(t, "  {}", d.variables_text());
    }
}

/// The terminal summary of an optimisation.
fn optimise_text(
    study: &Study,
    prof: &Profile,
    outcome: &Outcome,
    ex: &Exploration,
    out: &Path,
) -> String {
    use std::fmt::Write as _;
    let b = &outcome.best;
    let d = &b.design;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "optimum ({} objective, {} policy) over {} ({:.0} h/yr):",
        study.optimiser.objective.name(),
        study.optimiser.policy.label(),
        prof.name,
        prof.total_hours()
    );
    if let Some(x) = outcome.best_eval.exclusions() {
        let _ = writeln!(t, "  {x}");
    }
    design_lines(&mut t, outcome);
    if let Some(line) = gains_line(d, &outcome.start.design) {
        let _ = writeln!(t, "{line}");
        if let Some(c) = &ex.study_gains_checks {
            let _ = writeln!(
                t,
                "  with the study's gains this design {}",
                codesign_sentence(c)
            );
        }
    }
    let _ = writeln!(
        t,
        "  net fuel saving {:.3} % = {:.1} t/yr (start design: {:.3} % = {:.1} t/yr); ALS on {:.0} h/yr",
        100.0 * b.net_saving,
        b.fuel_saved_t,
        100.0 * outcome.start.net_saving,
        outcome.start.fuel_saved_t,
        b.als_on_hours
    );
    let _ = writeln!(
        t,
        "  capital {:.0} USD, NPV {:.0} USD, payback {}",
        b.capital_usd,
        b.npv_usd,
        b.payback_yr
            .map_or("never".to_string(), |p| format!("{p:.2} yr"))
    );
    if crate::report::supply_section::compares(outcome) {
        let _ = writeln!(t, "  best design of each air supply:");
        for line in crate::report::supply_section::supply_lines(outcome) {
            let _ = writeln!(t, "    {line}");
        }
    }
    let _ = writeln!(
        t,
        "  verdict: {}",
        verdict(study, outcome, ex.regulatory.as_ref())
    );
    if let Some(n) = outcome
        .uncertainty
        .as_ref()
        .and_then(|u| u.nominal_optimum.as_ref())
    {
        let s = &n.summary;
        let _ = writeln!(
            t,
            "  nominal optimum ({} law, {}) on the same samples: P10/P50/P90 {:.1}/{:.1}/{:.1} t/yr; NPV > 0 with probability {:.0} %",
            n.design.assist_law.name(),
            n.design.variables_text(),
            s.fuel_saved_t_per_yr_p10,
            s.fuel_saved_t_per_yr_p50,
            s.fuel_saved_t_per_yr_p90,
            100.0 * s.probability_npv_positive
        );
    }
    let _ = writeln!(t, "  start design: {}", outcome.start.status);
    if !outcome.bound_active.is_empty() {
        let _ = writeln!(t, "  on a bound: {}", outcome.bound_active.join(", "));
    }
    let _ = match &ex.checks {
        Some(c) if c.passed => writeln!(
            t,
            "  transient checks at {}: all limits hold",
            c.bins_text()
        ),
        Some(c) => writeln!(t, "  transient checks: violated {}", c.violations(", ")),
        None => writeln!(t, "  the ALS never runs: no transient to check"),
    };
    let _ = writeln!(
        t,
        "  {} designs evaluated in {:.1} s; report in {}",
        outcome.evaluations,
        outcome.wall_s,
        out.display()
    );
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `--json` object of an optimisation without a design writes what the `json!` object it
    /// replaces wrote, byte for byte.
    #[test]
    fn failed_object_keeps_its_keys() {
        let failed = Failed {
            status: "no feasible design".into(),
            design: None,
        };
        let was = serde_json::json!({ "status": "no feasible design", "design": null });
        assert_eq!(
            super::super::output::json_out(&failed).unwrap(),
            format!("{was}\n")
        );
    }
}
