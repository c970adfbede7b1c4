//! Command-line interface (clap): `airlube steady | …`. Thin: clap parses the arguments
//! (`args`), each command's module checks them once (arguments, input files, the output
//! folder) into its validated arguments, then one function per command runs the library and
//! prints, returning `Result<ExitCode, CliError>`; [`run`] prints a `CliError` and maps it to
//! the exit code, in one place. Exit codes: 0 success, 2 bad input (arguments, study or profile
//! file, output directory), 3 the computation failed (e.g. a point that does not converge, a
//! thread pool that cannot start), 1 output errors, 4 a broken limit under `--strict`
//! (`simulate`, `optimise`): a run that ended with a verdict returns its code as a success.
//!
//! Every byte printed goes through `output::emit`: a closed pipe ends the run quietly with exit 1
//! (ripgrep-style), any other write error (a full disk, `/dev/full`) is exit 1 with a message.
//! Messages on standard error ignore their own write errors: there is nowhere left to report
//! them.

mod args;
mod calibrate;
mod evaluate;
mod merge;
mod new;
mod optimise;
mod output;
mod progress;
mod simulate;
mod steady;
mod sweep;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;

use args::{Cli, Command};
use output::CliError;

use crate::outdir::OutDir;
use crate::study;
use crate::study::overrides::Override;

pub use steady::steady_table;

/// Exit code for bad input (arguments, study or profile files).
pub const EXIT_INPUT: u8 = 2;
/// Exit code for an output that could not be written.
pub const EXIT_OUTPUT: u8 = 1;
/// Exit code for a computation that failed (non-converged point, integrator stop).
pub const EXIT_COMPUTE: u8 = 3;
/// Exit code of `--strict` when a limit fails: a transient key-figure limit (`simulate`), or
/// the optimum's transient checks, or no feasible ALS design (`optimise`).
pub const EXIT_LIMIT: u8 = 4;
/// Most worker threads accepted from `--threads` or `RAYON_NUM_THREADS`: far more than the
/// parallelism of one evaluation (tens of profile bins, tens of particles), and few enough that
/// starting them takes milliseconds.
pub const MAX_THREADS: usize = crate::work::MAX_THREADS;

/// Runs the CLI on `args` and returns the process exit code.
pub fn run<I: IntoIterator<Item = OsString>>(args: I) -> ExitCode {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => return ExitCode::from(clap_exit(&e)),
    };
    let result = thread_pool(cli.command.threads())
        .and_then(|pool| pool.install(|| dispatch(cli.command, &cli.set)));
    // The one place where an error is printed and mapped to its exit code.
    match result {
        Ok(code) => code,
        Err(e) => {
            let code = e.exit_code();
            if !matches!(e, CliError::BrokenPipe) {
                output::message(&e);
            }
            ExitCode::from(code)
        }
    }
}

/// Prints what clap stopped with — help or version on standard output, a usage error (which
/// may quote an argument: its control characters are escaped) on standard error — and returns
/// the exit code: 0 for help and version, 2 for a usage error, 1 when the help or version could
/// not be written (a full disk, `/dev/full`, a closed pipe).
fn clap_exit(e: &clap::Error) -> u8 {
    let text = e.render().to_string();
    if e.use_stderr() {
        use std::io::Write;
        let _ = std::io::stderr()
            .lock()
            .write_all(output::printable(&text, true).as_bytes());
        return EXIT_INPUT;
    }
    match output::emit(&text) {
        Ok(()) => 0,
        Err(CliError::BrokenPipe) => EXIT_OUTPUT,
        Err(err) => {
            output::message(&err);
            EXIT_OUTPUT
        }
    }
}

/// Runs one parsed command.
fn dispatch(command: Command, sets: &[Override]) -> Result<ExitCode, CliError> {
    match command {
        Command::Sweep(a) => sweep::sweep_cmd(&a, sets),
        Command::Merge(a) => {
            no_overrides(sets, "merge", "it reads no study, only shard folders")?;
            merge::merge_cmd(&a)
        }
        Command::Optimise(a) => optimise::optimise_cmd(&a, sets),
        Command::Calibrate(a) => {
            no_overrides(
                sets,
                "calibrate",
                "the calibrated study is written from the study file's own text; edit the file, or --set on the calibrated study",
            )?;
            calibrate::calibrate_cmd(&a)
        }
        Command::Simulate(a) => simulate::simulate_cmd(&a, sets),
        Command::Evaluate(a) => evaluate::evaluate_cmd(&a, sets),
        Command::Resistance(a) => steady::resistance_cmd(&a, sets),
        Command::New(a) => {
            no_overrides(sets, "new", "it reads no study, only a particulars file")?;
            new::new_cmd(&a)
        }
        Command::Steady(a) => steady::steady_cmd(&a, sets),
    }
}

/// Refuses `--set` on a command it would not reach (exit 2) rather than ignoring it; `why`
/// completes "`--set` does not apply to `airlube COMMAND`: …".
fn no_overrides(sets: &[Override], command: &str, why: &str) -> Result<(), CliError> {
    if sets.is_empty() {
        Ok(())
    } else {
        Err(CliError::Input(format!(
            "--set does not apply to `airlube {command}`: {why}"
        )))
    }
}

/// Starts a rayon pool with `threads` workers (else `RAYON_NUM_THREADS`, else the number
/// of cores), each bounded by [`MAX_THREADS`]: a count out of range is exit 2, a pool that cannot
/// start (threads refused by the system) exit 3 — never a panic in the first parallel loop.
fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, CliError> {
    let from_env = match std::env::var_os("RAYON_NUM_THREADS") {
        None => None,
        Some(v) => match v.to_str().and_then(|t| t.trim().parse::<usize>().ok()) {
            // rayon reads 0 as "the default".
            Some(0) => None,
            Some(n) if n <= MAX_THREADS => Some(n),
            _ => {
                return Err(CliError::Input(format!(
                    "RAYON_NUM_THREADS={}: allowed: a whole number 0–{MAX_THREADS} (0: all cores)",
                    crate::outdir::atomic::clip(&v.to_string_lossy())
                )))
            }
        },
    };
    let n = match threads {
        Some(n) if (1..=MAX_THREADS).contains(&n) => n,
        Some(n) => {
            return Err(CliError::Input(format!(
                "--threads {n}: allowed: 1–{MAX_THREADS}"
            )))
        }
        None => from_env.unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map_or(1, |p| p.get())
                .min(MAX_THREADS)
        }),
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|source| CliError::Threads { threads: n, source })
}

/// Claims the output folder `out` (if given) before any work, refusing a bad one as input
/// (exit 2); `inputs` are the files read, whose folders may not be overwritten.
fn claim_out(
    out: Option<&Path>,
    inputs: &[&Path],
    command: &str,
) -> Result<Option<OutDir>, CliError> {
    match out {
        Some(dir) => OutDir::claim(dir, inputs, command, false)
            .map(Some)
            .map_err(CliError::Refused),
        None => Ok(None),
    }
}

/// Loads the study with the overrides `sets` and prints its warnings (MODEL.md §7.1) on standard
/// error, once.
fn load_study(path: &Path, sets: &[Override]) -> Result<study::Study, CliError> {
    let study = study::load_with(path, sets)?;
    for w in study.warnings() {
        output::message(format!("warning: {}: {w}", path.display()));
    }
    Ok(study)
}

/// Loads the study and its profile (the `--profile` override first), with the profile's path.
fn load_study_and_profile(
    path: &Path,
    profile: Option<&Path>,
    sets: &[Override],
) -> Result<(study::Study, crate::profile::Profile, PathBuf), CliError> {
    let study = load_study(path, sets)?;
    let profile_path = match (profile, &study.profile) {
        (Some(p), _) => p.to_path_buf(),
        (None, Some(p)) => p.clone(),
        (None, None) => {
            return Err(CliError::Input(format!(
                "{}: the study names no profile ([study] profile); give --profile FILE",
                path.display()
            )))
        }
    };
    let prof = crate::profile::load(&profile_path, &study.plant)?;
    Ok((study, prof, profile_path))
}

/// Exit 3 if no bin of the profile is inside the engine envelope (MODEL.md §4.3: every β = 0
/// baseline unsolved or beyond the engine's limits): every total would be zero.
fn require_sailable_bins(
    eval: &crate::evaluate::Evaluation,
    profile: &Path,
) -> Result<(), CliError> {
    if eval.bins.iter().any(|b| !b.is_outside_envelope()) {
        return Ok(());
    }
    let first = eval.bins.first().map_or("no bins".to_string(), |b| {
        format!("{} {:.1} kn: {}", b.condition, b.speed_kn, b.status())
    });
    Err(CliError::Compute(format!(
        "{}: no bin of the profile is inside the engine envelope (first: {first}); nothing to evaluate",
        profile.display()
    )))
}
