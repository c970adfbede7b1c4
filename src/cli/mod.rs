//! Command-line interface (clap): `airlube steady | …`. Thin: it parses arguments, loads the study,
//! calls the library and prints. Exit codes: 0 success, 2 bad input (arguments, study or profile
//! file, output directory), 3 the computation failed (e.g. a point that does not converge, a
//! thread pool that cannot start), 1 output errors, 4 a broken limit under `--strict`
//! (`simulate`, `optimise`).
//!
//! Every byte printed goes through [`emit`], whose failure is an exit code, never a panic: a
//! closed pipe ends the run quietly with exit 1 (ripgrep-style), any other write error (a full
//! disk, `/dev/full`) is exit 1 with a message. Messages on standard error ignore their own
//! write errors: there is nowhere left to report them.

mod merge;
mod sweep;

use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

mod calibrate;

use crate::design::Design;
use crate::evaluate::{evaluate, Policy};
use crate::model::assist::AssistLaw;
use crate::plant::Ship;
use crate::report::evaluation::{summary_json, write_evaluation};
use crate::report::{OutDir, Publish};
use crate::solve::steady::{solve_pair, Mode, PointRequest, SteadyPoint, Validity};
use crate::study;
use crate::study::overrides::Override;
use crate::units::kn_to_mps;

mod new;
mod progress;

/// Exit code for bad input (arguments, study or profile files).
pub const EXIT_INPUT: u8 = 2;
/// Exit code for an output that could not be written.
pub const EXIT_OUTPUT: u8 = 1;
/// Exit code for a computation that failed (non-converged point, integrator stop).
pub const EXIT_COMPUTE: u8 = 3;
/// Exit code of `--strict` when a limit fails: a transient key-figure limit (`simulate`), or
/// the optimum's transient checks, or no feasible ALS design (`optimise`).
pub const EXIT_LIMIT: u8 = 4;
/// Largest `--speed-kn` accepted: beyond any merchant ship (the resistance method's own validity
/// is checked by the solver).
const MAX_SPEED_KN: f64 = 40.0;
/// Largest `--engine-rpm` accepted: beyond any low- or medium-speed propulsion engine (the
/// engine's own n_max is checked by the solver).
const MAX_ENGINE_RPM: f64 = 1000.0;
/// Most worker threads accepted from `--threads` or `RAYON_NUM_THREADS`: far more than the
/// parallelism of one evaluation (tens of profile bins, tens of particles), and few enough that
/// starting them takes milliseconds.
pub const MAX_THREADS: usize = 256;

#[derive(Debug, Parser)]
#[command(
    name = "airlube",
    version,
    about = "Air lubrication system trade studies for ships whose ALS air comes from the main engine's turbocharger"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Change a study key without editing the file, e.g. `--set engine.mcr_power_kw=8500` or
    /// `--set condition.laden.draft_m=13.5` (repeatable, at most 64; validated exactly like the
    /// file; recorded in the report's provenance).
    #[arg(long = "set", value_name = "KEY=VALUE", global = true, value_parser = parse_set)]
    set: Vec<Override>,
}

/// clap's parser of one `--set` (its form only; the study validates the value).
fn parse_set(arg: &str) -> Result<Override, String> {
    Override::parse(arg).map_err(|e| e.to_string())
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum LawArg {
    None,
    Droop,
    Astatic,
}

impl From<LawArg> for AssistLaw {
    fn from(a: LawArg) -> Self {
        match a {
            LawArg::None => AssistLaw::None,
            LawArg::Droop => AssistLaw::Droop,
            LawArg::Astatic => AssistLaw::Astatic,
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum PolicyArg {
    Reference,
    BestBleed,
}

impl From<PolicyArg> for Policy {
    fn from(p: PolicyArg) -> Self {
        match p {
            PolicyArg::Reference => Policy::Reference,
            PolicyArg::BestBleed => Policy::BestBleed,
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ObjectiveArg {
    Fuel,
    Npv,
}

impl From<ObjectiveArg> for crate::study::Objective {
    fn from(o: ObjectiveArg) -> Self {
        match o {
            ObjectiveArg::Fuel => crate::study::Objective::FuelSaving,
            ObjectiveArg::Npv => crate::study::Objective::NetPresentValue,
        }
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate many designs (a grid, or Sobol'/Latin-hypercube samples) over the profile,
    /// optionally with transient checks and uncertain inputs; one shard K/N per run.
    Sweep(sweep::SweepArgs),
    /// Combine the shard folders of one sweep into the results of the unsharded run.
    Merge(merge::MergeArgs),
    /// Find the ALS design with the highest net fuel saving (or NPV) over the profile, subject to
    /// the transient checks, and write the report.
    Optimise {
        /// Study file (TOML).
        study: PathBuf,
        /// Profile file overriding the study's `[study] profile`.
        #[arg(long)]
        profile: Option<PathBuf>,
        /// Report directory (default `reports/<study name>`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print a JSON summary on stdout.
        #[arg(long)]
        json: bool,
        /// Worker threads, 1–256 (default: all cores, or RAYON_NUM_THREADS). Results do not
        /// depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Random seed of the searches (overrides `[optimiser] seed`).
        #[arg(long)]
        seed: Option<u64>,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
        /// What to maximise (overrides `[optimiser] objective`): annual fuel saving or NPV.
        #[arg(long, value_enum)]
        objective: Option<ObjectiveArg>,
        /// Operating policy (overrides `[optimiser] policy`).
        #[arg(long, value_enum)]
        policy: Option<PolicyArg>,
        /// Keep every controller gain at its `[controllers]` value (no control co-design, even
        /// where `[design]` gives gain bounds).
        #[arg(long)]
        fixed_gains: bool,
        /// Exit 4 when the optimum fails its transient checks or no design runs the ALS
        /// feasibly (the report is still written).
        #[arg(long)]
        strict: bool,
    },
    /// Fit the engine's tuned parameters to a shop-test load table (and the propeller pitch to a
    /// design point) and write the calibrated study as a new file (MODEL.md §1.13).
    Calibrate {
        /// Study file (TOML).
        study: PathBuf,
        /// Load table (CSV): load_pct, speed_rpm, power_kw and measured columns.
        #[arg(long)]
        engine_data: PathBuf,
        /// New study file (must not exist).
        #[arg(long)]
        out: PathBuf,
        /// Fit the pitch ratio so that CONDITION:SPEED_KN:PCT_MCR lies on the propeller curve.
        #[arg(long)]
        design_point: Option<String>,
        /// Folder for the measured-vs-model figures and calibration.json.
        #[arg(long)]
        report: Option<PathBuf>,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Run transient scenarios of the study (MODEL.md §4.5) as constraint checks.
    Simulate {
        /// Study file (TOML).
        study: PathBuf,
        /// Scenario name (a `[[scenario]]` of the study).
        #[arg(long, conflicts_with = "all", required_unless_present = "all")]
        scenario: Option<String>,
        /// Run every scenario of the study.
        #[arg(long)]
        all: bool,
        /// Output directory for time series, key figures and figures.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the key figures as JSON (one object; an array with --all).
        #[arg(long)]
        json: bool,
        /// Exit 4 when a run breaks a transient limit (the outputs are still written).
        #[arg(long)]
        strict: bool,
    },
    /// Evaluate the study's start design over a voyage operating profile (MODEL.md §4.4).
    Evaluate {
        /// Study file (TOML).
        study: PathBuf,
        /// Profile file overriding the study's `[study] profile`.
        #[arg(long)]
        profile: Option<PathBuf>,
        /// Operating policy.
        #[arg(long, value_enum, default_value = "reference")]
        policy: PolicyArg,
        /// Output directory for tables and figures.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print a JSON summary on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Resistance breakdown of a condition's method at one speed, or its calm-water speed–power
    /// table (MODEL.md §1.4, §4.6).
    Resistance {
        /// Study file (TOML).
        study: PathBuf,
        /// Loading condition defined in the study.
        #[arg(long)]
        condition: String,
        /// Ship speed [kn]: the breakdown of the method at this speed.
        #[arg(
            long,
            conflicts_with = "speeds",
            required_unless_present = "speeds",
            allow_negative_numbers = true
        )]
        speed_kn: Option<f64>,
        /// Speeds a:b:step [kn]: effective power, delivered power and % MCR on the propeller
        /// curve.
        #[arg(long)]
        speeds: Option<String>,
        /// Output directory for the speed–power table (CSV, Parquet) and figure (PNG, SVG);
        /// with --speeds only.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print JSON (SI keys) instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Write a complete study from a short particulars file (ship type, dimensions, drafts, C_B,
    /// design speed, engine, propeller); never replaces a file.
    New {
        /// Particulars file (TOML).
        #[arg(long)]
        particulars: PathBuf,
        /// The study file to write (must not exist; its folder must).
        #[arg(long)]
        out: PathBuf,
    },
    /// Solve one steady operating point of the plant (MODEL.md §1.12).
    Steady {
        /// Study file (TOML).
        study: PathBuf,
        /// Loading condition defined in the study (e.g. laden, ballast).
        #[arg(long)]
        condition: String,
        /// Ship speed [kn] (mode V).
        #[arg(
            long,
            conflicts_with = "engine_rpm",
            required_unless_present = "engine_rpm",
            allow_negative_numbers = true
        )]
        speed_kn: Option<f64>,
        /// Engine speed [1/min] (mode N).
        #[arg(long, allow_negative_numbers = true)]
        engine_rpm: Option<f64>,
        /// Bleed fraction β of the nominal engine air flow G_nom [-].
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        bleed_fraction: f64,
        /// Assist law.
        #[arg(long, value_enum, default_value = "droop")]
        assist: LawArg,
        /// Print one JSON object (MODEL.md §4.1 field names) instead of a table.
        #[arg(long)]
        json: bool,
    },
}

/// Runs the CLI on `args` and returns the process exit code.
pub fn run<I: IntoIterator<Item = OsString>>(args: I) -> ExitCode {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            // Help and version go to stdout, usage errors to stderr; a failed write of either
            // has nowhere to be reported.
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { EXIT_INPUT } else { 0 });
        }
    };
    let threads = match &cli.command {
        Command::Optimise { threads, .. } => *threads,
        Command::Sweep(a) => a.threads,
        _ => None,
    };
    match thread_pool(threads) {
        Ok(pool) => pool.install(|| dispatch(cli.command, &cli.set)),
        Err(code) => code,
    }
}

/// Runs one parsed command.
fn dispatch(command: Command, sets: &[Override]) -> ExitCode {
    match command {
        Command::Sweep(args) => sweep::sweep_cmd(&args, sets),
        Command::Merge(args) => match no_overrides(sets, "merge", "it reads no study, only shard folders") {
            Ok(()) => merge::merge_cmd(&args),
            Err(code) => code,
        },
        Command::Optimise {
            study,
            profile,
            out,
            json,
            threads: _,
            seed,
            quiet,
            objective,
            policy,
            fixed_gains,
            strict,
        } => {
            let opts = OptimiseArgs {
                profile,
                out,
                json,
                seed,
                quiet,
                objective: objective.map(Into::into),
                policy: policy.map(Into::into),
                fixed_gains,
                strict,
            };
            optimise_cmd(&study, &opts, sets)
        }
        Command::Calibrate {
            study,
            engine_data,
            out,
            design_point,
            report,
            json,
        } => match no_overrides(
            sets,
            "calibrate",
            "the calibrated study is written from the study file's own text; edit the file, or --set on the calibrated study",
        ) {
            Ok(()) => calibrate::calibrate_cmd(&calibrate::CalibrateArgs {
                study,
                engine_data,
                out,
                design_point,
                report,
                json,
            }),
            Err(code) => code,
        },
        Command::Simulate {
            study,
            scenario,
            all,
            out,
            json,
            strict,
        } => simulate_cmd(
            &study,
            scenario.as_deref(),
            all,
            out.as_deref(),
            (json, strict),
            sets,
        ),
        Command::Evaluate {
            study,
            profile,
            policy,
            out,
            json,
        } => evaluate_cmd(
            &study,
            profile.as_deref(),
            policy.into(),
            out.as_deref(),
            json,
            sets,
        ),
        Command::Resistance {
            study,
            condition,
            speed_kn,
            speeds,
            out,
            json,
        } => resistance_cmd(
            &study,
            &condition,
            (speed_kn, speeds.as_deref()),
            out.as_deref(),
            json,
            sets,
        ),
        Command::New { particulars, out } => match no_overrides(sets, "new", "it reads no study, only a particulars file") {
            Ok(()) => new::new_cmd(&particulars, &out),
            Err(code) => code,
        },
        Command::Steady {
            study,
            condition,
            speed_kn,
            engine_rpm,
            bleed_fraction,
            assist,
            json,
        } => steady(
            &study,
            &condition,
            (speed_kn, engine_rpm),
            bleed_fraction,
            assist.into(),
            json,
            sets,
        ),
    }
}

/// Refuses `--set` on a command it would not reach (exit 2) rather than ignoring it; `why`
/// completes "`--set` does not apply to `airlube COMMAND`: …".
fn no_overrides(sets: &[Override], command: &str, why: &str) -> Result<(), ExitCode> {
    if sets.is_empty() {
        Ok(())
    } else {
        Err(input_error(format!(
            "--set does not apply to `airlube {command}`: {why}"
        )))
    }
}

/// Starts a rayon pool with `threads` workers (else `RAYON_NUM_THREADS`, else the number
/// of cores), each bounded by [`MAX_THREADS`]: a count out of range is exit 2, a pool that cannot
/// start (threads refused by the system) exit 3 — never a panic in the first parallel loop.
fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, ExitCode> {
    let from_env = match std::env::var_os("RAYON_NUM_THREADS") {
        None => None,
        Some(v) => match v.to_str().and_then(|t| t.trim().parse::<usize>().ok()) {
            // rayon reads 0 as "the default".
            Some(0) => None,
            Some(n) if n <= MAX_THREADS => Some(n),
            _ => {
                return Err(input_error(format!(
                    "RAYON_NUM_THREADS={}: allowed: a whole number 0–{MAX_THREADS} (0: all cores)",
                    crate::report::atomic::clip(&v.to_string_lossy())
                )))
            }
        },
    };
    let n = match threads {
        Some(n) if (1..=MAX_THREADS).contains(&n) => n,
        Some(n) => {
            return Err(input_error(format!(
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
        .map_err(|e| {
            message(format!("cannot start {n} worker threads: {e}"));
            ExitCode::from(EXIT_COMPUTE)
        })
}

/// Writes one line to standard error, ignoring a failure (nowhere is left to report it).
fn message(msg: impl std::fmt::Display) {
    let _ = writeln!(std::io::stderr().lock(), "airlube: {msg}");
}

/// Writes `text` to standard output and flushes it. A closed pipe is a quiet exit 1; any other
/// write error is exit 1 with a message.
fn emit(text: &str) -> Result<(), ExitCode> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(ExitCode::from(EXIT_OUTPUT)),
        Err(e) => Err(output_error(format!(
            "cannot write to standard output: {e}"
        ))),
    }
}

/// [`emit`] followed by the exit code `code` on success.
fn emit_then(text: &str, code: ExitCode) -> ExitCode {
    match emit(text) {
        Ok(()) => code,
        Err(c) => c,
    }
}

fn input_error(msg: impl std::fmt::Display) -> ExitCode {
    message(msg);
    ExitCode::from(EXIT_INPUT)
}

/// An output that could not be written: exit code 1.
fn output_error(msg: impl std::fmt::Display) -> ExitCode {
    message(msg);
    ExitCode::from(EXIT_OUTPUT)
}

/// A computation that could not be completed: exit code 3.
fn compute_error(msg: impl std::fmt::Display) -> ExitCode {
    message(msg);
    ExitCode::from(EXIT_COMPUTE)
}

/// Claims the output folder `out` (if given) before any work, refusing a bad one as input
/// (exit 2); `inputs` are the files read, whose folders may not be overwritten.
fn claim_out(
    out: Option<&Path>,
    inputs: &[&Path],
    command: &str,
) -> Result<Option<OutDir>, ExitCode> {
    match out {
        Some(dir) => OutDir::claim(dir, inputs, command, false)
            .map(Some)
            .map_err(input_error),
        None => Ok(None),
    }
}

/// Exit 3 if no bin of the profile is inside the engine envelope (MODEL.md §4.3: every β = 0
/// baseline unsolved or beyond the engine's limits): every total would be zero.
fn require_sailable_bins(
    eval: &crate::evaluate::Evaluation,
    profile: &Path,
) -> Result<(), ExitCode> {
    if eval.bins.iter().any(|b| !b.is_outside_envelope()) {
        return Ok(());
    }
    let first = eval.bins.first().map_or("no bins".to_string(), |b| {
        format!("{} {:.1} kn: {}", b.condition, b.speed_kn, b.status())
    });
    Err(compute_error(format!(
        "{}: no bin of the profile is inside the engine envelope (first: {first}); nothing to evaluate",
        profile.display()
    )))
}

/// Prints the evaluation's warnings (bins outside the engine envelope) on standard error.
fn warn_all(eval: &crate::evaluate::Evaluation) {
    for w in eval.warnings() {
        message(format!("warning: {w}"));
    }
}

/// `airlube resistance`: the breakdown of the condition's resistance method at `speed_kn`, or
/// the speed–power table at the speeds of `speeds` (`a:b:step`), also written into `out`.
fn resistance_cmd(
    path: &Path,
    condition: &str,
    (speed_kn, speeds): (Option<f64>, Option<&str>),
    out: Option<&Path>,
    json: bool,
    sets: &[Override],
) -> ExitCode {
    use crate::speed_power as sp;

    let study = match study::load_with(path, sets) {
        Ok(s) => s,
        Err(e) => return input_error(e),
    };
    let ship = match Ship::new(&study.plant, condition) {
        Ok(s) => s,
        Err(e) => return input_error(format!("{}: --condition: {e}", path.display())),
    };
    let speeds_kn = match (speed_kn, speeds) {
        (Some(v), _) if v > 0.0 && v <= MAX_SPEED_KN => vec![v],
        (Some(v), _) => {
            return input_error(format!(
                "--speed-kn {}: allowed: 0 < V ≤ {MAX_SPEED_KN} kn",
                crate::study::input::format_number(v)
            ))
        }
        (None, Some(spec)) => match sp::parse_speeds(spec, MAX_SPEED_KN) {
            Ok(v) => v,
            Err(e) => return input_error(e),
        },
        (None, None) => return input_error("give --speed-kn or --speeds"),
    };
    if let Some(e) = speeds_kn
        .iter()
        .find_map(|&v| sp::method_range(&ship, kn_to_mps(v)).err())
    {
        return input_error(format!("{}: {e}", path.display()));
    }
    if out.is_some() && speeds.is_none() {
        return input_error("--out: allowed only with --speeds (the speed–power table and figure)");
    }
    let mut claimed = match claim_out(out, &[path], "resistance") {
        Ok(c) => c,
        Err(code) => return code,
    };
    let text = if speeds.is_some() {
        let rows = sp::table(&ship, &speeds_kn);
        if let Some(dir) = claimed.as_mut() {
            let written = dir.publish(Publish::Replace, |stage| {
                sp::write_outputs(&ship, &rows, stage)
            });
            if let Err(e) = written {
                return output_error(e);
            }
        }
        if json {
            format!("{}\n", sp::table_json(&rows))
        } else {
            sp::table_text(&ship, &rows)
        }
    } else {
        let v = kn_to_mps(speeds_kn[0]);
        let b = sp::at(&ship, v);
        if json {
            format!("{}\n", sp::breakdown_json(&ship, &b, v))
        } else {
            sp::breakdown_text(&ship, &b, v)
        }
    };
    emit_then(&text, ExitCode::SUCCESS)
}

fn steady(
    path: &std::path::Path,
    condition: &str,
    (speed_kn, engine_rpm): (Option<f64>, Option<f64>),
    beta: f64,
    law: AssistLaw,
    json: bool,
    sets: &[Override],
) -> ExitCode {
    let study = match study::load_with(path, sets) {
        Ok(s) => s,
        Err(e) => return input_error(e),
    };
    let ship = match Ship::new(&study.plant, condition) {
        Ok(s) => s,
        Err(e) => return input_error(format!("{}: --condition: {e}", path.display())),
    };
    let num = crate::study::input::format_number;
    let mode = match (speed_kn, engine_rpm) {
        (Some(v), _) if v > 0.0 && v <= MAX_SPEED_KN => Mode::ShipSpeed(kn_to_mps(v)),
        (Some(v), _) => {
            return input_error(format!(
                "--speed-kn {}: allowed: 0 < V ≤ {MAX_SPEED_KN} kn",
                num(v)
            ))
        }
        (None, Some(r)) if r > 0.0 && r <= MAX_ENGINE_RPM => Mode::EngineSpeed(r / 60.0),
        (None, Some(r)) => {
            return input_error(format!(
                "--engine-rpm {}: allowed: 0 < n ≤ {MAX_ENGINE_RPM} 1/min",
                num(r)
            ))
        }
        (None, None) => return input_error("give --speed-kn or --engine-rpm"),
    };
    if !(0.0..1.0).contains(&beta) {
        return input_error(format!(
            "--bleed-fraction {}: allowed: 0 ≤ β < 1",
            num(beta)
        ));
    }
    if let Err(e) = within_envelope(&ship, mode) {
        return input_error(format!("{}: {e}", path.display()));
    }
    let req = PointRequest { mode, beta, law };
    let validity = Validity { j_max: study.j_max };
    match solve_pair(&ship, &req, None, &validity) {
        Ok(pair) => {
            let text = if json {
                match serde_json::to_string(&pair.point) {
                    Ok(s) => s + "\n",
                    Err(e) => return output_error(e),
                }
            } else {
                steady_table(&pair.point)
            };
            emit_then(&text, ExitCode::SUCCESS)
        }
        Err(e) => {
            if json {
                let obj = serde_json::json!({
                    "cond": condition,
                    "mode": mode.label(),
                    "assist": law.name(),
                    "beta": beta,
                    "feasible": false,
                    "violated": ["converged"],
                    "status": e.to_string(),
                });
                emit_then(&format!("{obj}\n"), ExitCode::from(EXIT_COMPUTE))
            } else {
                compute_error(format!("point not solved: {e}"))
            }
        }
    }
}

/// Refuses, in the user's terms, a requested speed the model cannot stand behind: a ship speed
/// outside the condition's resistance method (its regression range, table or Froude limit), an
/// engine speed above the engine's highest speed n_max (MODEL.md §4.3 item 5).
fn within_envelope(ship: &Ship<'_>, mode: Mode) -> Result<(), String> {
    match mode {
        Mode::ShipSpeed(v) => crate::speed_power::method_range(ship, v),
        Mode::EngineSpeed(n) if n > ship.plant.controllers.n_max * (1.0 + 1e-12) => Err(format!(
            "the engine cannot reach {} rpm: its highest speed n_max is {} rpm",
            crate::study::input::format_number(n * 60.0),
            crate::study::input::format_number(ship.plant.controllers.n_max * 60.0)
        )),
        Mode::EngineSpeed(_) => Ok(()),
    }
}

/// A readable table of one steady point, with units.
pub fn steady_table(p: &SteadyPoint) -> String {
    let fmt_u = |u: Option<f64>| {
        u.map_or("none (no opening passes the flow)".to_string(), |u| {
            format!("{u:.4}")
        })
    };
    let rows: Vec<(&str, String, &str)> = vec![
        ("condition", p.cond.clone(), ""),
        ("mode / assist", format!("{} / {}", p.mode, p.assist), ""),
        ("status", p.status.clone(), ""),
        ("bleed fraction β", format!("{:.4}", p.beta), "-"),
        ("ALS air flow G_als", format!("{:.4}", p.G_als), "kg/s"),
        ("ship speed", format!("{:.4}", p.V_kn), "kn"),
        ("engine speed", format!("{:.3}", p.rpm), "1/min"),
        ("advance ratio J", format!("{:.5}", p.J), "-"),
        ("K_T / K_Q", format!("{:.6} / {:.7}", p.K_T, p.K_Q), "-"),
        ("thrust T_p", format!("{:.1}", p.T_p / 1e3), "kN"),
        ("resistance R_t", format!("{:.1}", p.R_t / 1e3), "kN"),
        ("resistance ratio C_r", format!("{:.6}", p.C_r), "-"),
        ("air layer t_a", format!("{:.3}", p.t_a * 1e3), "mm"),
        ("engine torque Q_e", format!("{:.1}", p.Q_e / 1e3), "kN m"),
        ("brake power P_B", format!("{:.2}", p.P_B / 1e3), "kW"),
        ("load P_B/P_MCR", format!("{:.2}", p.load * 100.0), "%"),
        ("fuel rack F_p", format!("{:.6}", p.F_p), "-"),
        (
            "scavenge pressure P_s",
            format!("{:.4}", p.P_s / 1e5),
            "bar",
        ),
        (
            "compressor outlet P_c",
            format!("{:.4}", p.P_c / 1e5),
            "bar",
        ),
        (
            "exhaust receiver P_exh",
            format!("{:.4}", p.P_exh / 1e5),
            "bar",
        ),
        ("exhaust temperature T_exh", format!("{:.2}", p.T_exh), "K"),
        (
            "air flow G_a / G_c",
            format!("{:.4} / {:.4}", p.G_a, p.G_c),
            "kg/s",
        ),
        ("fuel flow G_f", format!("{:.5}", p.G_f), "kg/s"),
        ("air-fuel ratio AFR", format!("{:.3}", p.AFR), "-"),
        (
            "turbine / compressor power",
            format!("{:.1} / {:.1}", p.W_T / 1e3, p.W_c / 1e3),
            "kW",
        ),
        (
            "assist power W_as (el.)",
            format!("{:.1} ({:.1})", p.W_as / 1e3, p.W_el / 1e3),
            "kW",
        ),
        ("SFOC", format!("{:.3}", p.SFOC), "g/kWh"),
        ("genset fuel G_gen", format!("{:.5}", p.G_gen), "kg/s"),
        ("total fuel FOC", format!("{:.5}", p.FOC_total), "kg/s"),
        ("valve outlet P_bp", format!("{:.4}", p.P_bp / 1e5), "bar"),
        ("pipe outlet P_N", format!("{:.4}", p.P_N / 1e5), "bar"),
        ("valve opening u_v", fmt_u(p.u_v), "-"),
        (
            "pipe outlet velocity",
            format!("{:.2}", p.u_pipe_max),
            "m/s",
        ),
        (
            "net fuel saving",
            format!("{:.3}", p.net_saving * 100.0),
            "%",
        ),
        ("feasible", p.feasible.to_string(), ""),
        (
            "violated",
            if p.violated.is_empty() {
                "-".into()
            } else {
                p.violated.join(", ")
            },
            "",
        ),
    ];
    let mut out = String::new();
    for (name, value, unit) in rows {
        let line = format!("{name:<28} {value:>22} {unit}");
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// Loads the study and its profile (the `--profile` override first).
fn load_study_and_profile(
    path: &Path,
    profile: Option<&Path>,
    sets: &[Override],
) -> Result<(study::Study, crate::profile::Profile, PathBuf), ExitCode> {
    let study = study::load_with(path, sets).map_err(input_error)?;
    let profile_path = match (profile, &study.profile) {
        (Some(p), _) => p.to_path_buf(),
        (None, Some(p)) => p.clone(),
        (None, None) => {
            return Err(input_error(format!(
                "{}: the study names no profile ([study] profile); give --profile FILE",
                path.display()
            )))
        }
    };
    let prof = crate::profile::load(&profile_path, &study.plant).map_err(input_error)?;
    Ok((study, prof, profile_path))
}

fn evaluate_cmd(
    path: &Path,
    profile: Option<&Path>,
    policy: Policy,
    out: Option<&Path>,
    json: bool,
    sets: &[Override],
) -> ExitCode {
    let (study, prof, profile_path) = match load_study_and_profile(path, profile, sets) {
        Ok(x) => x,
        Err(code) => return code,
    };
    let mut claimed = match claim_out(out, &[path, &profile_path], "evaluate") {
        Ok(c) => c,
        Err(code) => return code,
    };
    let design = Design::start(&study);
    let validity = Validity { j_max: study.j_max };
    let eval = evaluate(&study.plant, &prof, &design, policy, &validity);
    if let Err(code) = require_sailable_bins(&eval, &profile_path) {
        return code;
    }
    warn_all(&eval);
    if let Some(dir) = claimed.as_mut() {
        let written = dir.publish(Publish::Replace, |stage| {
            let provenance = crate::report::provenance::Provenance::collect(
                None,
                &[("study", path), ("profile", &profile_path)],
            );
            write_evaluation(&study, &prof, &eval, &validity, Some(&provenance), stage)
        });
        if let Err(e) = written {
            return output_error(e);
        }
    }
    let text = if json {
        format!("{}\n", summary_json(&study, &prof, &eval))
    } else {
        crate::report::evaluation::summary_text(&study, &prof, &eval)
    };
    emit_then(&text, ExitCode::SUCCESS)
}

fn simulate_cmd(
    path: &Path,
    scenario: Option<&str>,
    all: bool,
    out: Option<&Path>,
    (json, strict): (bool, bool),
    sets: &[Override],
) -> ExitCode {
    use rayon::prelude::*;
    let study = match study::load_with(path, sets) {
        Ok(s) => s,
        Err(e) => return input_error(e),
    };
    let mut claimed = match claim_out(out, &[path], "simulate") {
        Ok(c) => c,
        Err(code) => return code,
    };
    let chosen: Vec<&study::Scenario> = if all {
        study.scenarios.iter().collect()
    } else {
        let name = scenario.unwrap_or_default();
        match study.scenarios.iter().find(|s| s.name == name) {
            Some(s) => vec![s],
            None => {
                let known: Vec<&str> = study.scenarios.iter().map(|s| s.name.as_str()).collect();
                return input_error(format!(
                    "--scenario {name}: not in {} (defined: {})",
                    path.display(),
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ));
            }
        }
    };
    if chosen.is_empty() {
        return input_error(format!(
            "{}: the study defines no [[scenario]]",
            path.display()
        ));
    }
    let validity = Validity { j_max: study.j_max };
    let bar = progress::counter(progress::shown(json), chosen.len() as u64, "scenarios");
    let results: Vec<Result<crate::transient::Run, String>> = chosen
        .par_iter()
        .map(|sc| {
            let ship = Ship::new(&study.plant, &sc.condition).map_err(|e| e.to_string())?;
            let run = crate::transient::run(
                &ship,
                &crate::transient::ScenarioSpec::from_study(sc),
                &validity,
            )
            .map_err(|e| format!("{}: {e}", sc.name));
            bar.inc(1);
            bar.set_message(sc.name.clone());
            run
        })
        .collect();
    bar.finish_and_clear();
    let mut failed = false;
    let mut figures = Vec::new();
    let mut runs = Vec::new();
    for r in results {
        match r {
            Ok(run) => {
                match serde_json::to_value(&run.figures) {
                    Ok(v) => figures.push(v),
                    Err(e) => return output_error(format!("{}: {e}", run.spec.name)),
                }
                runs.push(run);
            }
            Err(e) => {
                message(format!("scenario {e}"));
                failed = true;
            }
        }
    }
    if let Some(dir) = claimed.as_mut() {
        let written = dir.publish(Publish::Merge, |stage| {
            for run in &runs {
                crate::report::transient_report::write_run(run, stage)?;
            }
            let on: Vec<&crate::transient::Run> =
                runs.iter().filter(|r| r.spec.t_off.is_none()).collect();
            let onoff: Vec<&crate::transient::Run> =
                runs.iter().filter(|r| r.spec.t_off.is_some()).collect();
            let info = crate::report::transient_report::SetInfo::new(
                &study.plant,
                chosen
                    .iter()
                    .map(|s| (s.name.clone(), s.condition.clone()))
                    .collect(),
                crate::report::transient_report::plant_design_tag(&study.plant),
            );
            for (set, prefix) in [(on, "switch_on"), (onoff, "switch_off")] {
                crate::report::transient_report::write_figures(&set, &info, prefix, stage)?;
            }
            Ok(())
        });
        if let Err(e) = written {
            return output_error(e);
        }
    }
    let text = if json {
        if all {
            format!("{}\n", serde_json::Value::Array(figures))
        } else {
            figures
                .into_iter()
                .next()
                .map_or(String::new(), |f| format!("{f}\n"))
        }
    } else {
        runs.iter()
            .map(|run| crate::transient::figures_text(&run.figures))
            .collect()
    };
    let broken: Vec<String> = runs
        .iter()
        .filter(|r| !r.figures.passed)
        .map(|r| format!("{}: {}", r.spec.name, r.figures.violated.join(", ")))
        .collect();
    let code = if failed {
        ExitCode::from(EXIT_COMPUTE)
    } else if strict && !broken.is_empty() {
        message(format!(
            "--strict: transient limits broken: {}",
            broken.join("; ")
        ));
        ExitCode::from(EXIT_LIMIT)
    } else {
        ExitCode::SUCCESS
    };
    emit_then(&text, code)
}

struct OptimiseArgs {
    profile: Option<PathBuf>,
    out: Option<PathBuf>,
    json: bool,
    seed: Option<u64>,
    quiet: bool,
    objective: Option<crate::study::Objective>,
    policy: Option<Policy>,
    fixed_gains: bool,
    strict: bool,
}

fn optimise_cmd(path: &Path, args: &OptimiseArgs, sets: &[Override]) -> ExitCode {
    use crate::optimise::{explore, problem};
    use crate::report::optimise_report::{summary_json, write_report, Exploration};

    let (mut study, prof, profile_path) =
        match load_study_and_profile(path, args.profile.as_deref(), sets) {
            Ok(x) => x,
            Err(code) => return code,
        };
    if let Some(seed) = args.seed {
        study.optimiser.seed = seed;
    }
    if let Some(objective) = args.objective {
        study.optimiser.objective = objective;
    }
    if let Some(policy) = args.policy {
        study.optimiser.policy = policy;
    }
    if args.fixed_gains {
        study.design.gains = [None; 4];
    }
    // The default folder is reports/<name>, relative to the working directory; `reports` is
    // created if missing. A study name is an identifier (validated), never a path.
    let (out, default_out) = match &args.out {
        Some(o) => (o.clone(), false),
        None => (PathBuf::from("reports").join(&study.name), true),
    };
    let mut claimed = match OutDir::claim(&out, &[path, &profile_path], "optimise", default_out) {
        Ok(c) => c,
        Err(e) => return input_error(e),
    };
    let validity = Validity { j_max: study.j_max };
    let start_eval = evaluate(
        &study.plant,
        &prof,
        &Design::start(&study),
        study.optimiser.policy,
        &validity,
    );
    if let Err(code) = require_sailable_bins(&start_eval, &profile_path) {
        return code;
    }
    if !args.json && !args.quiet {
        warn_all(&start_eval);
    }
    let bar = progress::spinner(progress::shown(args.quiet || args.json));
    let progress = |msg: &str| bar.set_message(msg.to_string());
    let outcome = match crate::optimise::optimise(&study, &prof, &progress) {
        Ok(o) => o,
        Err(e) => {
            bar.finish_and_clear();
            if args.json {
                let obj = serde_json::json!({ "status": e.to_string(), "design": null });
                if let Err(code) = emit(&format!("{obj}\n")) {
                    return code;
                }
            }
            if args.strict {
                message(format!("--strict: {e}"));
                return ExitCode::from(EXIT_LIMIT);
            }
            return compute_error(e);
        }
    };
    let map = problem::DesignMap::new(&study, outcome.best.design.assist_law);
    let points = study.optimiser.map_points;
    bar.set_message(format!(
        "exploring around the optimum: {} design maps of {points}×{points} cells, rating sweep, sensitivity",
        {
            let k = map.free.len();
            k * k.saturating_sub(1) / 2
        },
    ));
    let best = outcome.best.design;
    let maps: Vec<explore::DesignGrid> = outcome
        .searches
        .iter()
        .filter_map(|s| s.best.as_ref().map(|b| (s.law, b.design)))
        // The optimum's law is mapped around the optimum itself (after the tie-break to the
        // cheapest design of equal saving and the gain choice), the other laws around their best.
        .map(|(law, d)| (law, if law == best.assist_law { best } else { d }))
        .flat_map(|(law, d)| {
            let m = problem::DesignMap::new(&study, law);
            explore::design_maps(&study, &prof, &m, &d, points)
        })
        .collect();
    let rating_sweep = explore::rating_sweep(&study, &prof, &map, &best, 2 * points);
    let mut candidates = outcome.evaluated.clone();
    candidates.extend(rating_sweep.iter().cloned());
    let pareto = explore::pareto_front(&candidates);
    let sensitivity = explore::sensitivity(&study, &prof, &map, &best);
    bar.set_message("transient checks of the optimum");
    let bin = problem::demanding_bin(&outcome.best_eval, &prof);
    let (transient_runs, checks) = match bin {
        Some(b) => {
            let runs: Vec<crate::transient::Run> =
                problem::transient_runs(&study, &prof, &best, b, &validity)
                    .into_iter()
                    .filter_map(Result::ok)
                    .collect();
            let checks = problem::transient_checks(&study, &prof, &best, b, &validity);
            (runs, Some(checks))
        }
        None => (Vec::new(), None),
    };
    let study_gains = outcome.start.design.gains;
    let study_gains_checks = match bin {
        Some(b) if best.gains != study_gains => {
            let with_study_gains = crate::design::Design {
                gains: study_gains,
                ..best
            };
            Some(problem::transient_checks(
                &study,
                &prof,
                &with_study_gains,
                b,
                &validity,
            ))
        }
        _ => None,
    };
    bar.set_message("pricing the binding limits (each relaxed by 10 %)");
    let limit_prices =
        crate::optimise::limit_prices::limit_prices(&study, &prof, &outcome, checks.as_ref());
    let ex = Exploration {
        maps,
        rating_sweep,
        pareto,
        sensitivity,
        transient_runs,
        checks,
        study_gains_checks,
        limit_prices: Some(limit_prices),
        provenance: Some(crate::report::provenance::Provenance::collect(
            Some(study.optimiser.seed),
            &[("study", path), ("profile", &profile_path)],
        )),
    };
    bar.set_message(format!("writing the report to {}", out.display()));
    let written = claimed.publish(Publish::Replace, |stage| {
        write_report(&study, &prof, &outcome, &ex, stage)
    });
    bar.finish_and_clear();
    if let Err(e) = written {
        return output_error(e);
    }
    let text = if args.json {
        format!("{}\n", summary_json(&study, &prof, &outcome, &ex))
    } else {
        optimise_text(&study, &prof, &outcome, &ex, &out)
    };
    emit_then(&text, strict_code(args.strict, ex.checks.as_ref()))
}

/// The exit code of `optimise`: [`EXIT_LIMIT`] under `--strict` when the optimum's transient
/// `checks` fail or there are none (no profile bin runs the ALS: no feasible ALS design), else
/// success.
fn strict_code(
    strict: bool,
    checks: Option<&crate::optimise::problem::TransientChecks>,
) -> ExitCode {
    match checks {
        _ if !strict => ExitCode::SUCCESS,
        Some(c) if c.passed => ExitCode::SUCCESS,
        Some(c) => {
            message(format!(
                "--strict: the optimum breaks transient limits: {}",
                c.violated.join(", ")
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
fn gains_line(d: &crate::design::Design, start: &crate::design::Design) -> Option<String> {
    if d.gains == start.gains {
        return None;
    }
    let list = |g: &crate::design::Gains| {
        crate::design::GAINS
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

/// The terminal summary of an optimisation.
fn optimise_text(
    study: &study::Study,
    prof: &crate::profile::Profile,
    outcome: &crate::optimise::Outcome,
    ex: &crate::report::optimise_report::Exploration,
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
    let _ = writeln!(
        t,
        "  assist law {}, pipe diameter {:.3} m, bleed limit {:.4}, assist rating {:.1} kW, droop gain {:.2} W/Pa",
        d.assist_law.name(),
        d.d_pipe_m,
        d.bleed_limit,
        d.assist_rating_w / 1e3,
        d.droop_gain_w_per_pa
    );
    if let Some(line) = gains_line(d, &outcome.start.design) {
        let _ = writeln!(t, "{line}");
        if let Some(c) = &ex.study_gains_checks {
            let _ = writeln!(
                t,
                "  with the study's gains this design {}",
                crate::report::optimise_report::codesign_sentence(c)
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
    let _ = writeln!(
        t,
        "  verdict: {}",
        crate::report::optimise_report::verdict(study, outcome)
    );
    let _ = writeln!(t, "  start design: {}", outcome.start.status);
    if !outcome.bound_active.is_empty() {
        let _ = writeln!(t, "  on a bound: {}", outcome.bound_active.join(", "));
    }
    let _ = match &ex.checks {
        Some(c) if c.passed => writeln!(
            t,
            "  transient checks at {} {:.1} kn: all limits hold",
            c.condition, c.speed_kn
        ),
        Some(c) => writeln!(t, "  transient checks: violated {}", c.violated.join(", ")),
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
