//! `airlube merge OUT DIR...`: combines the shards of one sweep into the results of the
//! unsharded run; see [`crate::sweep::merge`].

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::args::MergeArgs;
use super::output::{emit, CliError};
use crate::report::{OutDir, Publish};
use crate::sweep::merge::{merge, records};
use crate::sweep::robust::{summary_json, write_results};

/// Runs `airlube merge`.
pub(super) fn merge_cmd(args: &MergeArgs) -> Result<ExitCode, CliError> {
    let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    };
    if let Some(d) = args.dirs.iter().find(|d| same(d, &args.out)) {
        return Err(CliError::Input(format!(
            "merge: OUT {} is also a shard folder ({}): give a new folder",
            args.out.display(),
            d.display()
        )));
    }
    let inputs: Vec<&Path> = args.dirs.iter().map(PathBuf::as_path).collect();
    let shards = records(&inputs).map_err(CliError::input)?;
    let mut claimed =
        OutDir::claim(&args.out, &inputs, "merge", false).map_err(CliError::Refused)?;
    let merged = merge(&inputs, &shards).map_err(CliError::input)?;
    claimed
        .publish(Publish::Replace, |stage| {
            write_results(&merged.spec, &merged.spec_hash, &merged.rows, stage)
        })
        .map_err(CliError::Write)?;
    let text = if args.json {
        format!(
            "{}\n",
            summary_json(&merged.spec, &merged.spec_hash, &merged.rows)
        )
    } else {
        format!(
            "merged {} shards.\n{}",
            merged.shards,
            super::sweep::summary_text(&merged.rows, &args.out)
        )
    };
    emit(&text)?;
    Ok(ExitCode::SUCCESS)
}
