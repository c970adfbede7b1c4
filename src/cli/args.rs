//! The command line as clap parses it: [`Cli`], its [`Command`]s with one argument struct each,
//! and the value enums. Nothing here is checked beyond clap's own rules; each command's module
//! checks its arguments once, before any work.

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::model::assist::AssistLaw;
use crate::study::overrides::Override;
use crate::study::{Policy, MAX_SEED};

// The parsed command line (no doc comment: clap would read it as the about text).
#[derive(Debug, Parser)]
#[command(
    name = "airlube",
    version,
    about = "Air lubrication system trade studies for ships whose ALS air comes from the main engine's turbocharger"
)]
pub(super) struct Cli {
    // The command to run.
    #[command(subcommand)]
    pub(super) command: Command,
    /// Change a study key without editing the file, e.g. `--set engine.mcr_power_kw=8500` or
    /// `--set condition.laden.draft_m=13.5` (repeatable, at most 64; validated exactly like the
    /// file; recorded in the report's provenance).
    #[arg(long = "set", value_name = "KEY=VALUE", global = true, value_parser = parse_set)]
    pub(super) set: Vec<Override>,
}

/// clap's parser of one `--set` (its form only; the study validates the value).
fn parse_set(arg: &str) -> Result<Override, String> {
    Override::parse(arg).map_err(|e| e.to_string())
}

/// Assist law of `steady --assist` (variants undocumented: clap would list their docs in the help).
#[derive(Debug, Clone, Copy, ValueEnum)]
pub(super) enum LawArg {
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

/// Air supply of `steady --air-supply` (MODEL.md §7.2; variants undocumented, as for
/// [`LawArg`]): the hybrid is a per-bin choice between the two, not a point of its own.
#[derive(Debug, Clone, Copy, PartialEq, ValueEnum)]
pub(super) enum SupplyArg {
    Bleed,
    Blower,
}

/// Operating policy of `--policy` (variants undocumented, as for [`LawArg`]).
#[derive(Debug, Clone, Copy, ValueEnum)]
pub(super) enum PolicyArg {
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

/// Objective of `optimise --objective` (variants undocumented, as for [`LawArg`]).
#[derive(Debug, Clone, Copy, ValueEnum)]
pub(super) enum ObjectiveArg {
    Fuel,
    Npv,
    Robust,
}

impl From<ObjectiveArg> for crate::study::Objective {
    fn from(o: ObjectiveArg) -> Self {
        match o {
            ObjectiveArg::Fuel => crate::study::Objective::FuelSaving,
            ObjectiveArg::Npv => crate::study::Objective::NetPresentValue,
            ObjectiveArg::Robust => crate::study::Objective::Robust,
        }
    }
}

/// Sampling method of `sweep --samples`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Unscrambled Sobol' points (Joe–Kuo direction numbers).
    Sobol,
    /// Latin hypercube from the seed.
    Lhs,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate many designs (a grid, or Sobol'/Latin-hypercube samples) over the profile,
    /// optionally with transient checks and uncertain inputs; one shard K/N per run.
    Sweep(SweepArgs),
    /// Combine the shard folders of one sweep into the results of the unsharded run.
    Merge(MergeArgs),
    /// Find the ALS design with the highest net fuel saving (or NPV) over the profile, subject to
    /// the transient checks, and write the report.
    Optimise(OptimiseArgs),
    /// Fit the engine's tuned parameters to a shop-test load table (and the propeller pitch to a
    /// design point) and write the calibrated study as a new file (MODEL.md §1.13).
    Calibrate(CalibrateArgs),
    /// Run transient scenarios of the study (MODEL.md §4.5) as constraint checks.
    Simulate(SimulateArgs),
    /// Evaluate the study's start design over a voyage operating profile (MODEL.md §4.4).
    Evaluate(EvaluateArgs),
    /// Resistance breakdown of a condition's method at one speed, or its calm-water speed–power
    /// table (MODEL.md §1.4, §4.6).
    Resistance(ResistanceArgs),
    /// Write a complete study from a short particulars file (ship type, dimensions, drafts, C_B,
    /// design speed, engine, propeller); never replaces a file.
    New(NewArgs),
    /// Solve one steady operating point of the plant (MODEL.md §1.12).
    Steady(SteadyArgs),
}

impl Command {
    /// The command's `--threads`, if it has the option and it was given.
    pub fn threads(&self) -> Option<usize> {
        match self {
            Command::Optimise(a) => a.threads,
            Command::Sweep(a) => a.threads,
            Command::Merge(_)
            | Command::Calibrate(_)
            | Command::Simulate(_)
            | Command::Evaluate(_)
            | Command::Resistance(_)
            | Command::New(_)
            | Command::Steady(_) => None,
        }
    }
}

/// Arguments of `airlube sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Profile file overriding the study's `[study] profile`.
    #[arg(long)]
    pub profile: Option<PathBuf>,
    /// Grid over design variables: KEY=lo:hi:count,… (keys d_pipe_m, bleed_limit,
    /// assist_rating_kw, droop_gain_w_per_pa; within the study's [design] ranges).
    #[arg(long, conflicts_with = "samples", required_unless_present = "samples")]
    pub design_grid: Option<String>,
    /// Number of sampled designs over the free design variables.
    #[arg(long, requires = "method")]
    pub samples: Option<usize>,
    /// Sampling method of --samples.
    #[arg(long, value_enum, requires = "samples")]
    pub method: Option<MethodArg>,
    /// Uncertain input KEY=lo:hi, uniform (keys max_drag_reduction, saturation_thickness_m,
    /// hours_scale, fuel_price_usd_per_t); repeatable.
    #[arg(long)]
    pub vary: Vec<String>,
    /// Uncertain samples per design M, 1–1000 (default 16 with --vary, else 1).
    #[arg(long)]
    pub uncertain_samples: Option<usize>,
    /// Check every design's transients (MODEL.md §4.5) at its most demanding ALS-on bin.
    #[arg(long)]
    pub transients: bool,
    /// Operating policy (overrides `[optimiser] policy`).
    #[arg(long, value_enum)]
    pub policy: Option<PolicyArg>,
    /// This run's part of the sweep, K/N: the designs i with i mod N = K.
    #[arg(long, default_value = "0/1")]
    pub shard: String,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Print the summary (or, for a shard of several, its record) as JSON.
    #[arg(long)]
    pub json: bool,
    /// Worker threads, 1–256 (default: all cores, or RAYON_NUM_THREADS). Results do not
    /// depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Seed of the Latin hypercubes, 0–10¹⁵ (overrides `[optimiser] seed`).
    #[arg(long, value_parser = clap::value_parser!(u64).range(..=MAX_SEED))]
    pub seed: Option<u64>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Run even when the estimated work exceeds the budget of one run (10 min on 2 cores, 2 GB
    /// held, 2 GB written), which is otherwise refused before any work.
    #[arg(long)]
    pub allow_long: bool,
}

/// Arguments of `airlube merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Output directory of the merged results: new, empty, or an earlier merge's.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Output directories of the shards (`airlube sweep --shard K/N --out DIR`), all N of them.
    /// Without `--out` the first one is the output directory (the older form
    /// `airlube merge OUT DIR...`).
    #[arg(required = true, value_name = "SHARD_DIR")]
    pub dirs: Vec<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

impl MergeArgs {
    /// The output directory and the shard directories: `--out` and every positional one, or —
    /// without `--out` — the first positional one and the rest.
    pub fn out_and_shards(&self) -> Result<(&Path, &[PathBuf]), String> {
        match (&self.out, self.dirs.split_first()) {
            (Some(out), _) => Ok((out, &self.dirs)),
            (None, Some((out, shards))) if !shards.is_empty() => Ok((out, shards)),
            (None, _) => Err(
                "merge: give the output folder with --out DIR and the shard folders after it"
                    .into(),
            ),
        }
    }
}

/// Arguments of `airlube optimise`.
#[derive(Debug, Args)]
pub struct OptimiseArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Profile file overriding the study's `[study] profile`.
    #[arg(long)]
    pub profile: Option<PathBuf>,
    /// Report directory (default `reports/<study name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
    /// Worker threads, 1–256 (default: all cores, or RAYON_NUM_THREADS). Results do not
    /// depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Random seed of the searches, 0–10¹⁵ (overrides `[optimiser] seed`).
    #[arg(long, value_parser = clap::value_parser!(u64).range(..=MAX_SEED))]
    pub seed: Option<u64>,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
    /// What to maximise (overrides `[optimiser] objective`): annual fuel saving, NPV, or
    /// (robust) a quantile of `[optimiser] quantity` over the study's `[uncertainty]` samples.
    #[arg(long, value_enum)]
    pub objective: Option<ObjectiveArg>,
    /// Quantile of the robust objective, 0.05–0.95 (overrides `[optimiser] quantile`; default
    /// 0.1, P10).
    #[arg(long, value_parser = quantile_arg)]
    pub quantile: Option<f64>,
    /// Operating policy (overrides `[optimiser] policy`).
    #[arg(long, value_enum)]
    pub policy: Option<PolicyArg>,
    /// Keep every controller gain at its `[controllers]` value (no control co-design, even
    /// where `[design]` gives gain bounds).
    #[arg(long)]
    pub fixed_gains: bool,
    /// Exit 4 when the optimum fails its transient checks or no design runs the ALS
    /// feasibly (the report is still written).
    #[arg(long)]
    pub strict: bool,
    /// Run even when the estimated work exceeds the budget of one run (10 min on 2 cores, 2 GB
    /// held, 2 GB written), which is otherwise refused before any work.
    #[arg(long)]
    pub allow_long: bool,
}

/// Parses `--quantile`: a number in [`crate::study::QUANTILE_RANGE`].
fn quantile_arg(text: &str) -> Result<f64, String> {
    let (lo, hi) = crate::study::QUANTILE_RANGE;
    match text.trim().parse::<f64>() {
        Ok(q) if (lo..=hi).contains(&q) => Ok(q),
        _ => Err(format!("allowed: a number in [{lo}, {hi}] (0.1: P10)")),
    }
}

/// Arguments of `airlube calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Load table (CSV): load_pct, speed_rpm, power_kw and measured columns.
    #[arg(long)]
    pub engine_data: PathBuf,
    /// New study file (must not exist).
    #[arg(long)]
    pub out: PathBuf,
    /// Fit the pitch ratio so that CONDITION:SPEED_KN:PCT_MCR lies on the propeller curve.
    #[arg(long)]
    pub design_point: Option<String>,
    /// Folder for the measured-vs-model figures and calibration.json.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `airlube simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Scenario name (a `[[scenario]]` of the study).
    #[arg(long, conflicts_with = "all", required_unless_present = "all")]
    pub scenario: Option<String>,
    /// Run every scenario of the study.
    #[arg(long)]
    pub all: bool,
    /// Output directory for time series, key figures and figures.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the key figures as JSON (one object; an array with --all).
    #[arg(long)]
    pub json: bool,
    /// Exit 4 when a run breaks a transient limit (the outputs are still written).
    #[arg(long)]
    pub strict: bool,
    /// Run even when the estimated work exceeds the budget of one run (10 min on 2 cores, 2 GB
    /// held, 2 GB written), which is otherwise refused before any work.
    #[arg(long)]
    pub allow_long: bool,
}

/// Arguments of `airlube evaluate`.
#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Profile file overriding the study's `[study] profile`.
    #[arg(long)]
    pub profile: Option<PathBuf>,
    /// Operating policy.
    #[arg(long, value_enum, default_value = "reference")]
    pub policy: PolicyArg,
    /// Output directory for tables and figures.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `airlube resistance`.
#[derive(Debug, Args)]
pub struct ResistanceArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Loading condition defined in the study.
    #[arg(long)]
    pub condition: String,
    /// Ship speed [kn]: the breakdown of the method at this speed.
    #[arg(
        long,
        conflicts_with = "speeds",
        required_unless_present = "speeds",
        allow_negative_numbers = true
    )]
    pub speed_kn: Option<f64>,
    /// Speeds a:b:step [kn]: effective power, delivered power and % MCR on the propeller
    /// curve.
    #[arg(long)]
    pub speeds: Option<String>,
    /// Output directory for the speed–power table (CSV, Parquet) and figure (PNG, SVG);
    /// with --speeds only.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Another condition of the study whose calm-water resistance is compared with this one's
    /// at the --speeds (e.g. Holtrop–Mennen against a model-test table); with --speeds only.
    #[arg(long)]
    pub compare: Option<String>,
    /// Print JSON (SI keys) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `airlube new`.
#[derive(Debug, Args)]
pub struct NewArgs {
    /// Particulars file (TOML).
    #[arg(long)]
    pub particulars: PathBuf,
    /// The study file to write (must not exist; its folder must).
    #[arg(long)]
    pub out: PathBuf,
}

/// Arguments of `airlube steady`.
#[derive(Debug, Args)]
pub struct SteadyArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Loading condition defined in the study (e.g. laden, ballast).
    #[arg(long)]
    pub condition: String,
    /// Ship speed [kn] (mode V).
    #[arg(
        long,
        conflicts_with = "engine_rpm",
        required_unless_present = "engine_rpm",
        allow_negative_numbers = true
    )]
    pub speed_kn: Option<f64>,
    /// Engine speed [1/min] (mode N).
    #[arg(long, allow_negative_numbers = true)]
    pub engine_rpm: Option<f64>,
    /// Bleed fraction β of the nominal engine air flow G_nom [-].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub bleed_fraction: f64,
    /// Assist law.
    #[arg(long, value_enum, default_value = "droop")]
    pub assist: LawArg,
    /// Where the ALS air comes from: the scavenge bleed, or the dedicated electric blower
    /// (MODEL.md §7.2; --bleed-fraction and --assist then do not apply).
    #[arg(long, value_enum, default_value = "bleed")]
    pub air_supply: SupplyArg,
    /// Blower flow set point β_bl, a fraction of G_nom [-] (default: the study's
    /// `[design] blower_flow_frac` start).
    #[arg(long, allow_negative_numbers = true)]
    pub blower_flow_frac: Option<f64>,
    /// Blower shaft-power rating [kW] (default: the study's `[design] blower_rating_kw` start).
    #[arg(long, allow_negative_numbers = true)]
    pub blower_rating_kw: Option<f64>,
    /// Print one JSON object (MODEL.md §4.1 field names) instead of a table.
    #[arg(long)]
    pub json: bool,
}
