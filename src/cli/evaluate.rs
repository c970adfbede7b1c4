//! `airlube evaluate`: the study's start design over a voyage operating profile (MODEL.md §4.4).

use std::process::ExitCode;

use super::args::EvaluateArgs;
use super::output::{emit, json_out, warn_all, CliError};
use super::{claim_out, load_study_and_profile, require_sailable_bins};
use crate::design::Design;
use crate::evaluate::evaluate;
use crate::outdir::Publish;
use crate::report::evaluation::{summary_json, summary_text, write_evaluation};
use crate::report::provenance::Provenance;
use crate::study::overrides::Override;

/// Runs `airlube evaluate`.
pub(super) fn evaluate_cmd(a: &EvaluateArgs, sets: &[Override]) -> Result<ExitCode, CliError> {
    let path = a.study.as_path();
    let (study, prof, profile_path) = load_study_and_profile(path, a.profile.as_deref(), sets)?;
    let mut claimed = claim_out(a.out.as_deref(), &[path, &profile_path], "evaluate")?;
    let design = Design::start(&study);
    let eval = evaluate(&study.plant, &prof, &design, a.policy.into());
    require_sailable_bins(&eval, &profile_path)?;
    warn_all(&eval);
    if let Some(dir) = claimed.as_mut() {
        dir.publish(Publish::Replace, |stage| {
            let provenance =
                Provenance::collect(None, &[("study", path), ("profile", &profile_path)]);
            write_evaluation(&study, &prof, &eval, Some(&provenance), stage)
        })
        .map_err(CliError::Write)?;
    }
    let text = if a.json {
        json_out(&summary_json(&study, &prof, &eval))?
    } else {
        summary_text(&study, &prof, &eval)
    };
    emit(&text)?;
    Ok(ExitCode::SUCCESS)
}
