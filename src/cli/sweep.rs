//! `airlube sweep`: many designs over the study's profile (optionally with transient checks and
//! uncertain inputs), one shard of it per run; see [`crate::sweep`].

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use super::{
    compute_error, emit_then, input_error, load_study_and_profile, output_error,
    require_sailable_bins, PolicyArg,
};
use crate::design::Design;
use crate::evaluate::evaluate;
use crate::report::{OutDir, Publish};
use crate::solve::steady::Validity;
use crate::study::overrides::Override;
use crate::sweep::merge::{spec_hash, write_shard, ShardRecord};
use crate::sweep::robust::{designs, robust, summary_json, write_results, DesignView};
use crate::sweep::spec::{parse_grid, parse_vary, DesignSet, SweepSpec};
use crate::sweep::{check_work, run, Shard};

/// Sampling method of `--samples`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Unscrambled Sobol' points (Joe–Kuo direction numbers).
    Sobol,
    /// Latin hypercube from the seed.
    Lhs,
}

/// Arguments of `airlube sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Study file (TOML).
    study: PathBuf,
    /// Profile file overriding the study's `[study] profile`.
    #[arg(long)]
    profile: Option<PathBuf>,
    /// Grid over design variables: KEY=lo:hi:count,… (keys d_pipe_m, bleed_limit,
    /// assist_rating_kw, droop_gain_w_per_pa; within the study's [design] ranges).
    #[arg(long, conflicts_with = "samples", required_unless_present = "samples")]
    design_grid: Option<String>,
    /// Number of sampled designs over the free design variables.
    #[arg(long, requires = "method")]
    samples: Option<usize>,
    /// Sampling method of --samples.
    #[arg(long, value_enum, requires = "samples")]
    method: Option<MethodArg>,
    /// Uncertain input KEY=lo:hi, uniform (keys max_drag_reduction, saturation_thickness_m,
    /// hours_scale, fuel_price_usd_per_t); repeatable.
    #[arg(long)]
    vary: Vec<String>,
    /// Uncertain samples per design M, 1–1000 (default 16 with --vary, else 1).
    #[arg(long)]
    uncertain_samples: Option<usize>,
    /// Check every design's transients (MODEL.md §4.5) at its most demanding ALS-on bin.
    #[arg(long)]
    transients: bool,
    /// Operating policy (overrides `[optimiser] policy`).
    #[arg(long, value_enum)]
    policy: Option<PolicyArg>,
    /// This run's part of the sweep, K/N: the designs i with i mod N = K.
    #[arg(long, default_value = "0/1")]
    shard: String,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Print the summary (or, for a shard of several, its record) as JSON.
    #[arg(long)]
    json: bool,
    /// Worker threads, 1–256 (default: all cores, or RAYON_NUM_THREADS). Results do not
    /// depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Seed of the Latin hypercubes (overrides `[optimiser] seed`).
    #[arg(long)]
    seed: Option<u64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// The sweep spec of `args` for `study` over `profile`, bounded.
fn build_spec(
    args: &SweepArgs,
    study: &crate::study::Study,
    profile: &crate::profile::Profile,
) -> Result<SweepSpec, String> {
    let designs = match (&args.design_grid, args.samples, args.method) {
        (Some(g), _, _) => DesignSet::Grid(parse_grid(g, study)?),
        (None, Some(n), Some(m)) => {
            let free =
                crate::optimise::problem::DesignMap::new(study, study.design.assist_law.start)
                    .free
                    .len();
            if free == 0 {
                return Err(format!(
                    "--samples: {}: every [design] variable is fixed; nothing to sample",
                    study.path.display()
                ));
            }
            match m {
                MethodArg::Sobol => DesignSet::Sobol(n),
                MethodArg::Lhs => DesignSet::Lhs(n),
            }
        }
        _ => return Err("give --design-grid SPEC or --samples N --method sobol|lhs".into()),
    };
    let vary = args
        .vary
        .iter()
        .map(|v| parse_vary(v, profile))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, v) in vary.iter().enumerate() {
        if vary[..i].iter().any(|w| w.input == v.input) {
            return Err(format!("--vary {}: the input appears twice", args.vary[i]));
        }
    }
    let spec = SweepSpec {
        uncertain_samples: args
            .uncertain_samples
            .unwrap_or(if vary.is_empty() { 1 } else { 16 }),
        designs,
        vary,
        seed: args.seed.unwrap_or(study.optimiser.seed),
        transients: args.transients,
        policy: args.policy.map_or(study.optimiser.policy, Into::into),
    };
    spec.check_counts()?;
    Ok(spec)
}

/// One line about a design view.
fn view_line(v: &DesignView) -> String {
    format!(
        "design {}: pipe {:.4} m, bleed limit {:.4}, assist {:.1} kW, droop {:.2} W/Pa ({}); capital {:.0} USD\n  fuel saved mean {:.1} t/yr (P10 {:.1}, P90 {:.1}); NPV mean {:.0} USD (P10 {:.0}, P90 {:.0}); transients {}",
        v.design, v.d_pipe_m, v.bleed_limit, v.assist_rating_kw, v.droop_gain_w_per_pa, v.assist_law,
        v.capital_usd, v.fuel_saved_t_per_yr.mean, v.fuel_saved_t_per_yr.p10, v.fuel_saved_t_per_yr.p90,
        v.npv_usd.mean, v.npv_usd.p10, v.npv_usd.p90, v.transients
    )
}

/// The terminal summary of a whole sweep (`rows` of every design).
pub(super) fn summary_text(rows: &[crate::sweep::rows::Row], out: &Path) -> String {
    let views = designs(rows);
    let robust_line = robust(&views).map_or(
        "no design passes its transient checks: no robust design".to_string(),
        view_line,
    );
    format!(
        "{} designs × {} uncertain samples; results in {}\nrobust design (largest P10 fuel saving):\n{robust_line}\n",
        views.len(),
        rows.len() / views.len().max(1),
        out.display()
    )
}

/// Runs `airlube sweep`.
pub fn sweep_cmd(args: &SweepArgs, sets: &[Override]) -> ExitCode {
    use std::io::IsTerminal;

    let (study, prof, profile_path) =
        match load_study_and_profile(&args.study, args.profile.as_deref(), sets) {
            Ok(x) => x,
            Err(code) => return code,
        };
    let shard = match Shard::parse(&args.shard) {
        Ok(s) => s,
        Err(e) => return input_error(e),
    };
    let spec = match build_spec(args, &study, &prof) {
        Ok(s) => s,
        Err(e) => return input_error(format!("{}: {e}", args.study.display())),
    };
    if let Err(e) = check_work(&spec, shard) {
        return input_error(e);
    }
    let mut claimed = match OutDir::claim(&args.out, &[&args.study, &profile_path], "sweep", false)
    {
        Ok(c) => c,
        Err(e) => return input_error(e),
    };
    let hashes = (
        crate::report::provenance::sha256_file(&args.study),
        crate::report::provenance::sha256_file(&profile_path),
    );
    let overrides = sets
        .iter()
        .map(|o| format!("{}={}", o.key, o.value))
        .collect();
    let record = spec.record(&study, &prof, hashes, overrides);
    let hash = spec_hash(&record);
    let validity = Validity { j_max: study.j_max };
    let start = evaluate(
        &study.plant,
        &prof,
        &Design::start(&study),
        spec.policy,
        &validity,
    );
    if let Err(code) = require_sailable_bins(&start, &profile_path) {
        return code;
    }
    let mine = shard.designs(spec.design_count()).count();
    let bar = if !args.quiet && !args.json && std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(mine as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let rows = run(&study, &prof, &spec, shard, &|| bar.inc(1));
    bar.finish_and_clear();
    if rows.len() != mine * spec.uncertain_samples {
        return compute_error("the sweep lost rows: internal error");
    }
    let shard_record = ShardRecord {
        format: crate::sweep::merge::FORMAT.into(),
        spec_hash: hash.clone(),
        spec: record.clone(),
        shard: shard.index,
        shards: shard.count,
        designs: spec.design_count(),
        rows: rows.len(),
    };
    let whole = shard.count == 1;
    let written = claimed.publish(Publish::Replace, |stage| {
        write_shard(&shard_record, &rows, stage)?;
        if whole {
            write_results(&record, &hash, &rows, stage)?;
        }
        Ok(())
    });
    if let Err(e) = written {
        return output_error(e);
    }
    let text = match (whole, args.json) {
        (true, true) => format!("{}\n", summary_json(&record, &hash, &rows)),
        (true, false) => summary_text(&rows, &args.out),
        (false, true) => format!("{}\n", serde_json::to_string(&shard_record).unwrap_or_default()),
        (false, false) => format!(
            "shard {}/{}: {} designs written to {}; combine the shards with `airlube merge OUT DIR...`\n",
            shard.index,
            shard.count,
            mine,
            args.out.display()
        ),
    };
    emit_then(&text, ExitCode::SUCCESS)
}
