//! `airlube merge OUT DIR...`: combines the shards of one sweep into the results of the
//! unsharded run; see [`crate::sweep::merge`].

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;

use super::{emit_then, input_error, output_error};
use crate::report::{OutDir, Publish};
use crate::sweep::merge::{merge, records};
use crate::sweep::robust::{summary_json, write_results};

/// Arguments of `airlube merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Output directory of the merged results.
    out: PathBuf,
    /// Output directories of the shards (`airlube sweep --shard K/N --out DIR`), all N of them.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `airlube merge`.
pub fn merge_cmd(args: &MergeArgs) -> ExitCode {
    let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    };
    if let Some(d) = args.dirs.iter().find(|d| same(d, &args.out)) {
        return input_error(format!(
            "merge: OUT {} is also a shard folder ({}): give a new folder",
            args.out.display(),
            d.display()
        ));
    }
    let inputs: Vec<&Path> = args.dirs.iter().map(PathBuf::as_path).collect();
    let shards = match records(&inputs) {
        Ok(r) => r,
        Err(e) => return input_error(e),
    };
    let mut claimed = match OutDir::claim(&args.out, &inputs, "merge", false) {
        Ok(c) => c,
        Err(e) => return input_error(e),
    };
    let merged = match merge(&inputs, &shards) {
        Ok(m) => m,
        Err(e) => return input_error(e),
    };
    let written = claimed.publish(Publish::Replace, |stage| {
        write_results(&merged.spec, &merged.spec_hash, &merged.rows, stage)
    });
    if let Err(e) = written {
        return output_error(e);
    }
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
    emit_then(&text, ExitCode::SUCCESS)
}
