//! `airlube merge --out DIR SHARD_DIR...` (or `airlube merge OUT SHARD_DIR...`): combines the
//! shards of one sweep into the results of the unsharded run; see [`crate::sweep::merge`].

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::args::MergeArgs;
use super::output::{emit, json_out, CliError};
use crate::outdir::resolved_path;
use crate::outdir::{OutDir, Publish};
use crate::sweep::merge::{merge, records};
use crate::sweep::robust::summary_json;
use crate::sweep::write_results;

/// Refuses an output folder that is a shard folder or lies inside one (a shard folder inside
/// the output folder is refused by the claim, as an input inside an output).
fn refuse_overlap(out: &Path, dirs: &[PathBuf]) -> Result<(), CliError> {
    let target = resolved_path(out);
    for d in dirs {
        let shard = resolved_path(d);
        if target.starts_with(&shard) {
            let how = if target == shard { "is" } else { "lies inside" };
            return Err(CliError::Input(format!(
                "merge: the output folder {} {how} the shard folder {}: give a folder of its own",
                out.display(),
                d.display()
            )));
        }
    }
    Ok(())
}

/// Runs `airlube merge`.
pub(super) fn merge_cmd(args: &MergeArgs) -> Result<ExitCode, CliError> {
    let (out, dirs) = args.out_and_shards().map_err(CliError::Input)?;
    refuse_overlap(out, dirs)?;
    let inputs: Vec<&Path> = dirs.iter().map(PathBuf::as_path).collect();
    // Every shard is checked (records, hashes, rows, finite values) before the output folder is
    // claimed, so a refused merge creates nothing; reading the shards is the whole of its work.
    let shards = records(&inputs).map_err(CliError::input)?;
    let merged = merge(&inputs, &shards).map_err(CliError::input)?;
    let mut claimed = OutDir::claim_own(out, &inputs, "merge").map_err(CliError::Refused)?;
    claimed
        .publish(Publish::Replace, |stage| {
            write_results(&merged.spec, &merged.spec_hash, &merged.rows, stage)
        })
        .map_err(CliError::Write)?;
    let text = if args.json {
        json_out(&summary_json(&merged.spec, &merged.spec_hash, &merged.rows))?
    } else {
        format!(
            "merged {} shards.\n{}",
            merged.shards,
            super::sweep::summary_text(&merged.rows, out)
        )
    };
    emit(&text)?;
    Ok(ExitCode::SUCCESS)
}
