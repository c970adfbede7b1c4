//! `airlube sweep`: many designs over the study's profile (optionally with transient checks and
//! uncertain inputs), one shard of it per run; see [`crate::sweep`].

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::args::{MethodArg, SweepArgs};
use super::output::{emit, json_out, CliError};
use super::{load_study_and_profile, require_sailable_bins};
use crate::design::Design;
use crate::evaluate::evaluate;
use crate::outdir::{OutDir, Publish};
use crate::profile::Profile;
use crate::study::overrides::Override;
use crate::study::Study;
use crate::sweep::merge::{spec_hash, write_shard, ShardRecord};
use crate::sweep::robust::{designs, robust, summary_json, DesignView};
use crate::sweep::spec::{parse_grid, parse_vary, DesignSet, SweepSpec};
use crate::sweep::write_results;
use crate::sweep::{check_work, cost, run, Shard};
use crate::work::BUDGET;

/// The sweep spec of `args` for `study` over `profile`, bounded.
fn build_spec(args: &SweepArgs, study: &Study, profile: &Profile) -> Result<SweepSpec, String> {
    let designs = match (&args.design_grid, args.samples, args.method) {
        (Some(g), _, _) => DesignSet::Grid(parse_grid(g, study)?),
        (None, Some(n), Some(m)) => {
            let free = crate::optimise::problem::DesignMap::with_supply(
                study,
                study.design.assist_law.start,
                study.design.air_supply.start,
            )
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
        "design {}: {} law, {}; capital {:.0} USD\n  fuel saved mean {:.1} t/yr (P10 {:.1}, P90 {:.1}); NPV mean {:.0} USD (P10 {:.0}, P90 {:.0}); transients {}",
        v.design, v.assist_law, v.variables_text(),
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

/// The checked arguments of `sweep`: the study and profile, this run's shard of the spec, and
/// the claimed output folder.
struct SweepRun {
    /// The study.
    study: Study,
    /// The voyage profile.
    prof: Profile,
    /// Where the profile was read.
    profile_path: PathBuf,
    /// This run's part of the sweep.
    shard: Shard,
    /// What the sweep evaluates.
    spec: SweepSpec,
    /// The claimed `--out` folder.
    claimed: OutDir,
}

/// Loads the study and profile of `args` and checks the shard, the spec and its amount of work,
/// then claims the output folder.
fn check(args: &SweepArgs, sets: &[Override]) -> Result<SweepRun, CliError> {
    let (study, prof, profile_path) =
        load_study_and_profile(&args.study, args.profile.as_deref(), sets)?;
    let shard = Shard::parse(&args.shard).map_err(CliError::input)?;
    let spec = build_spec(args, &study, &prof)
        .map_err(|e| CliError::Input(format!("{}: {e}", args.study.display())))?;
    check_work(&spec, shard).map_err(CliError::input)?;
    cost(&spec, shard, &study, &prof)
        .check(&BUDGET, args.allow_long)
        .map_err(|e| CliError::Input(format!("{}: sweep: {e}", args.study.display())))?;
    let claimed = OutDir::claim(&args.out, &[&args.study, &profile_path], "sweep", false)
        .map_err(CliError::Refused)?;
    Ok(SweepRun {
        study,
        prof,
        profile_path,
        shard,
        spec,
        claimed,
    })
}

/// Runs `airlube sweep`.
pub(super) fn sweep_cmd(args: &SweepArgs, sets: &[Override]) -> Result<ExitCode, CliError> {
    use std::io::IsTerminal;

    let SweepRun {
        study,
        prof,
        profile_path,
        shard,
        spec,
        mut claimed,
    } = check(args, sets)?;
    let hashes = (
        crate::report::provenance::sha256_file(&args.study),
        crate::report::provenance::sha256_file(&profile_path),
    );
    let overrides = sets
        .iter()
        .map(|o| format!("{}={}", o.key, o.value))
        .collect();
    let record = spec.record(&study, &prof, hashes, overrides);
    let hash = spec_hash(&record).map_err(CliError::compute)?;
    let start = evaluate(&study.plant, &prof, &Design::start(&study), spec.policy);
    require_sailable_bins(&start, &profile_path)?;
    let mine = shard.designs(spec.design_count()).count();
    let bar = if !args.quiet && !args.json && std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(mine as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let rows = run(&study, &prof, &spec, shard, &|| bar.inc(1));
    bar.finish_and_clear();
    if rows.len() != mine * spec.uncertain_samples {
        return Err(CliError::compute("the sweep lost rows: internal error"));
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
    claimed
        .publish(Publish::Replace, |stage| {
            if whole {
                write_results(&record, &hash, &rows, stage)
            } else {
                write_shard(&shard_record, &rows, stage)
            }
        })
        .map_err(CliError::Write)?;
    let text = match (whole, args.json) {
        (true, true) => json_out(&summary_json(&record, &hash, &rows))?,
        (true, false) => summary_text(&rows, &args.out),
        (false, true) => json_out(&shard_record)?,
        (false, false) => format!(
            "shard {}/{}: {} designs written to {}; combine the shards with `airlube merge --out DIR SHARD_DIR...`\n",
            shard.index,
            shard.count,
            mine,
            args.out.display()
        ),
    };
    emit(&text)?;
    Ok(ExitCode::SUCCESS)
}
