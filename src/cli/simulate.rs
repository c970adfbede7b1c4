//! `airlube simulate`: transient scenarios of the study (MODEL.md §4.5) as constraint checks,
//! with their time series, key figures and figures.

use std::path::Path;
use std::process::ExitCode;

use rayon::prelude::*;

use super::args::SimulateArgs;
use super::output::{emit, json_out, message, CliError};
use super::{claim_out, progress, EXIT_COMPUTE, EXIT_LIMIT};
use crate::outdir::{OutDir, OutputError, Publish};
use crate::plant::Ship;
use crate::report::provenance::Provenance;
use crate::report::transient_report::{plant_design_tag, write_figures, SetInfo};
use crate::report::transient_table::write_run;
use crate::study::overrides::Override;
use crate::study::{Scenario, Study};
use crate::transient::{figures_text, Run, ScenarioSpec, TransientLimit};
use crate::work::BUDGET;

/// The checked arguments of `simulate`: the scenarios to run and the claimed output folder.
struct SimulateRun<'s> {
    /// The scenarios chosen (`--scenario NAME`, or every one with `--all`).
    chosen: Vec<&'s Scenario>,
    /// The claimed `--out` folder.
    out: Option<OutDir>,
}

/// Checks the arguments of `simulate` against `study`: the scenario (or, with `--all`, that
/// the study has any), their cost against the work budget (unless `--allow-long`), then the
/// output folder.
fn check<'s>(a: &SimulateArgs, study: &'s Study) -> Result<SimulateRun<'s>, CliError> {
    let path = &a.study;
    let chosen: Vec<&Scenario> = if a.all {
        study.scenarios.iter().collect()
    } else {
        let name = a.scenario.as_deref().unwrap_or_default();
        match study.scenarios.iter().find(|s| s.name == name) {
            Some(s) => vec![s],
            None => {
                let known: Vec<&str> = study.scenarios.iter().map(|s| s.name.as_str()).collect();
                return Err(CliError::Input(format!(
                    "--scenario {name}: not in {} (defined: {})",
                    path.display(),
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                )));
            }
        }
    };
    if chosen.is_empty() {
        return Err(CliError::Input(format!(
            "{}: the study defines no [[scenario]]",
            path.display()
        )));
    }
    let specs: Vec<ScenarioSpec> = chosen.iter().map(|s| ScenarioSpec::from_study(s)).collect();
    crate::transient::cost_of_all(&specs, study.plant.air.nodes)
        .check(&BUDGET, a.allow_long)
        .map_err(|e| CliError::Input(format!("{}: simulate: {e}", path.display())))?;
    let out = claim_out(a.out.as_deref(), &[path], "simulate")?;
    Ok(SimulateRun { chosen, out })
}

/// Runs the `chosen` scenarios in parallel (a progress bar unless `quiet`); a failed run is its
/// message `NAME: error`.
fn run_scenarios(study: &Study, chosen: &[&Scenario], quiet: bool) -> Vec<Result<Run, String>> {
    let bar = progress::counter(progress::shown(quiet), chosen.len() as u64, "scenarios");
    let results = chosen
        .par_iter()
        .map(|sc| {
            let ship = Ship::new(&study.plant, &sc.condition).map_err(|e| e.to_string())?;
            let run = crate::transient::run(&ship, &ScenarioSpec::from_study(sc))
                .map_err(|e| format!("{}: {e}", sc.name));
            bar.inc(1);
            bar.set_message(sc.name.clone());
            run
        })
        .collect();
    bar.finish_and_clear();
    results
}

/// Writes every run's time series (its Parquet file with the run's provenance) and key figures,
/// and the figures of the switch-on and switch-off sets, into `stage`.
fn write_outputs(
    study: &Study,
    study_path: &Path,
    chosen: &[&Scenario],
    runs: &[Run],
    stage: &Path,
) -> Result<(), OutputError> {
    let meta = Provenance::collect(None, &[("study", study_path)]).key_values();
    for run in runs {
        write_run(run, stage, &meta)?;
    }
    let on: Vec<&Run> = runs.iter().filter(|r| r.spec.t_off.is_none()).collect();
    let onoff: Vec<&Run> = runs.iter().filter(|r| r.spec.t_off.is_some()).collect();
    let info = SetInfo::new(
        &study.plant,
        chosen
            .iter()
            .map(|s| (s.name.clone(), s.condition.clone()))
            .collect(),
        plant_design_tag(&study.plant),
    );
    for (set, prefix) in [(on, "switch_on"), (onoff, "switch_off")] {
        write_figures(&set, &info, prefix, stage)?;
    }
    Ok(())
}

/// Runs `airlube simulate`. A scenario that fails is reported and the others still written
/// (exit 3); under `--strict` a broken transient limit is exit 4, after the outputs.
pub(super) fn simulate_cmd(a: &SimulateArgs, sets: &[Override]) -> Result<ExitCode, CliError> {
    let study = super::load_study(&a.study, sets)?;
    let mut checked = check(a, &study)?;
    let chosen = &checked.chosen;
    let mut failed = false;
    let mut runs = Vec::new();
    for r in run_scenarios(&study, chosen, a.json) {
        match r {
            Ok(run) => runs.push(run),
            Err(e) => {
                message(format!("scenario {e}"));
                failed = true;
            }
        }
    }
    if let Some(dir) = checked.out.as_mut() {
        dir.publish(Publish::Merge, |stage| {
            write_outputs(&study, &a.study, chosen, &runs, stage)
        })
        .map_err(CliError::Write)?;
    }
    let text = if !a.json {
        runs.iter().map(|run| figures_text(&run.figures)).collect()
    } else if a.all {
        let figures: Vec<_> = runs.iter().map(|run| &run.figures).collect();
        json_out(&figures)?
    } else {
        runs.first()
            .map_or(Ok(String::new()), |run| json_out(&run.figures))?
    };
    let code = verdict(&runs, failed, a.strict);
    emit(&text)?;
    Ok(code)
}

/// The exit code of a completed `simulate`: [`EXIT_COMPUTE`] when a scenario `failed`, else
/// under `strict` [`EXIT_LIMIT`] (saying which limits) when a run breaks a transient limit, else
/// success.
fn verdict(runs: &[Run], failed: bool, strict: bool) -> ExitCode {
    let broken: Vec<String> = runs
        .iter()
        .filter(|r| !r.figures.passed)
        .map(|r| {
            let names = TransientLimit::names(&r.figures.violated);
            format!("{}: {}", r.spec.name, names.join(", "))
        })
        .collect();
    if failed {
        ExitCode::from(EXIT_COMPUTE)
    } else if strict && !broken.is_empty() {
        message(format!(
            "--strict: transient limits broken: {}",
            broken.join("; ")
        ));
        ExitCode::from(EXIT_LIMIT)
    } else {
        ExitCode::SUCCESS
    }
}
