//! Design sweeps: many designs evaluated over the study's operating profile (MODEL.md §4.4),
//! optionally with the transient checks of §4.5 and under uncertain inputs, split into shards
//! that run anywhere and merge into exactly the result of one unsharded run.
//!
//! * Designs ([`spec::DesignSet`]): a full-factorial grid over the `[design]` variables, or
//!   Sobol' ([`crate::solve::sobol`]) or Latin-hypercube ([`lhs`]) samples of the free ones; the assist law and
//!   the controller gains are the study's start values.
//! * Uncertain inputs ([`spec::Vary`]): DR_max, t_0 (the §1.4.3 closure), a factor on the
//!   profile hours and the fuel price, each uniform on a range, sampled by one Latin hypercube of
//!   M points shared by every design (common random numbers).
//! * Evaluation: the β = 0 baselines of the profile do not depend on the design nor on DR_max and
//!   t_0 (no air, no drag reduction), so they are solved once per run
//!   ([`crate::evaluate::Baselines`]); each design is evaluated against them with
//!   [`crate::evaluate::evaluate_with_baselines`] once per (DR_max, t_0) sample, or once in all
//!   when neither varies. The hours factor scales the bins' hours of that evaluation and the fuel
//!   price enters the NPV only. The transient checks of a design are the optimiser's
//!   (`optimise::problem::transient_checks` at its most demanding ALS-on bin at the nominal
//!   inputs — or in the first uncertain sample where the ALS runs, if it never does at the
//!   nominal ones — on the nominal plant with the study's gains), run for every design — never inferred by the optimiser gate's dominance
//!   screen, whose answer would depend on which designs a shard happened to check before.
//! * Shards ([`Shard`]): design i belongs to shard i mod N. Each design's numbers depend on the
//!   design and the spec only (deterministic solves from the same baselines), so the union of
//!   the shards' rows is the unsharded run's rows, whatever the thread count.

pub mod figure;
pub mod lhs;
pub mod merge;
pub mod robust;
pub mod rows;
pub mod spec;

use rayon::prelude::*;

use crate::design::Design;
use crate::evaluate::aggregate::totals;
use crate::evaluate::{evaluate_with_baselines, Baselines, Evaluation};
use crate::model::control::ControlMode;
use crate::optimise::transient_check::{check_bins, checks_at};
use crate::params::Plant;
use crate::profile::Profile;
use crate::study::Study;
use crate::transient::ScenarioSpec;
use crate::work::Estimate;
use rows::Row;
use spec::{InputSample, SpecRecord, SweepSpec};

/// Most points on one grid axis.
pub const MAX_GRID_COUNT: usize = 10_000;
/// Most designs in one sweep (all shards).
pub const MAX_DESIGNS: usize = 1_000_000;
/// Most uncertain samples per design.
pub const MAX_UNCERTAIN_SAMPLES: usize = 1_000;
/// Most result rows (designs × uncertain samples) in one sweep: what `merge` holds in memory.
pub const MAX_ROWS: usize = 2_000_000;
/// Most profile evaluations in one shard: at about 0.25 ms (reference policy) to 0.6 ms
/// (best-bleed) per evaluation of the shipped profile on one core, at most 2–5 minutes per core.
/// Larger sweeps are split into shards.
pub const MAX_EVALUATIONS_PER_SHARD: usize = 500_000;
/// Most transient checks (two 600 s runs each, about 25 ms) in one shard: about a minute on two
/// cores.
pub const MAX_TRANSIENT_CHECKS_PER_SHARD: usize = 2_000;
/// Most shards of one sweep.
pub const MAX_SHARDS: usize = 10_000;

/// One shard K of N (`--shard K/N`): the designs i with i mod N = K.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, 0-based.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep (0/1).
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` (0 ≤ K < N ≤ [`MAX_SHARDS`]).
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {text}: expected K/N with 0 ≤ K < N ≤ {MAX_SHARDS}");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            k.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index < count && count <= MAX_SHARDS {
            Ok(Shard { index, count })
        } else {
            Err(bad())
        }
    }

    /// The indices of this shard's designs among `total`.
    pub fn designs(&self, total: usize) -> impl Iterator<Item = usize> {
        (self.index..total).step_by(self.count)
    }
}

/// The number of profile evaluations and transient checks shard `shard` of `spec` makes, or why
/// it would take too long.
pub fn check_work(spec: &SweepSpec, shard: Shard) -> Result<(usize, usize), String> {
    let mine = shard.designs(spec.design_count()).count();
    let (evaluations, checks) = work_counts(spec, shard);
    let per_design = evaluations / mine.max(1);
    if evaluations > MAX_EVALUATIONS_PER_SHARD {
        return Err(format!(
            "this shard would make {evaluations} profile evaluations ({mine} designs × {per_design}): allowed at most {MAX_EVALUATIONS_PER_SHARD} per shard (minutes, not hours); split the sweep with --shard K/N"
        ));
    }
    if checks > MAX_TRANSIENT_CHECKS_PER_SHARD {
        return Err(format!(
            "this shard would run the transient checks of {checks} designs: allowed at most {MAX_TRANSIENT_CHECKS_PER_SHARD} per shard; split the sweep with --shard K/N or drop --transients"
        ));
    }
    Ok((evaluations, checks))
}

/// Bytes of one result row in memory, with its share of the tables built from it.
const ROW_BYTES: f64 = 1_000.0;
/// Bytes written per result row and table (its CSV line and its Parquet share).
const WRITTEN_ROW_BYTES: f64 = 450.0;

/// The estimated cost of shard `shard` of `spec` on `study` over `profile` ([`crate::work`]):
/// its profile evaluations × the profile's bins, priced per bin by the policy
/// ([`crate::evaluate::bin_cost_s`]), and its transient checks (two 600 s switch-on/off runs
/// each, priced by [`crate::transient::cost`] at the study's pipe nodes); in memory the
/// evaluations of the designs in flight (at most [`crate::work::MAX_THREADS`] at once) and the
/// result rows; written, the rows of the partition (and of `samples`, for a whole sweep).
pub fn cost(spec: &SweepSpec, shard: Shard, study: &Study, profile: &Profile) -> Estimate {
    let (evaluations, checks) = work_counts(spec, shard);
    let mine = shard.designs(spec.design_count()).count();
    let bins = profile.bin_count() as f64;
    let per_design = evaluations as f64 / mine.max(1) as f64;
    let check_s = 2.0
        * crate::transient::cost(
            &ScenarioSpec {
                name: String::new(),
                mode: ControlMode::EngineSpeed,
                law: study.design.assist_law.start,
                speed: 1.0,
                beta: 0.0,
                t_on: 20.0,
                t_off: Some(320.0),
                t_end: 600.0,
            },
            study.plant.air.nodes,
        )
        .cpu_s;
    let rows = (mine * spec.uncertain_samples) as f64;
    let tables = if shard.count == 1 { 2.0 } else { 1.0 };
    let in_flight = mine.min(crate::work::MAX_THREADS) as f64;
    Estimate {
        cpu_s: evaluations as f64 * bins * crate::evaluate::bin_cost_s(spec.policy)
            + checks as f64 * check_s,
        memory_bytes: in_flight * per_design * bins * crate::evaluate::BIN_BYTES
            + tables * rows * ROW_BYTES,
        output_bytes: tables * rows * WRITTEN_ROW_BYTES,
        what: format!(
            "this shard's {evaluations} profile evaluations of {bins} bins and {checks}              transient checks"
        ),
    }
}

/// The profile evaluations and transient checks of shard `shard` of `spec`.
fn work_counts(spec: &SweepSpec, shard: Shard) -> (usize, usize) {
    let mine = shard.designs(spec.design_count()).count();
    let per_design = if spec.varies_plant() {
        spec.uncertain_samples + usize::from(spec.transients)
    } else {
        1
    };
    let checks = if spec.transients { mine } else { 0 };
    (mine.saturating_mul(per_design), checks)
}

/// The plant with the closure inputs of `s` (DR_max, t_0).
fn plant_of(study: &Study, s: &InputSample) -> Plant {
    let mut p = study.plant.clone();
    p.als_drag.dr_max = s.dr_max;
    p.als_drag.t_0 = s.t_0;
    p
}

/// `eval` with every bin's hours scaled by `factor` (the solved points do not depend on hours).
fn scaled(eval: &Evaluation, factor: f64) -> Evaluation {
    let mut e = eval.clone();
    for b in &mut e.bins {
        b.hours *= factor;
    }
    e
}

/// The transient verdict of `design`: the checks at the most demanding ALS-on bin of its
/// evaluation at the nominal inputs, or, if the ALS never runs there, of the first uncertain
/// sample's evaluation in which it runs (run on the nominal plant either way): the verdict in
/// words and whether every limit held (`None`: nothing to check).
fn transient_verdict(
    study: &Study,
    profile: &Profile,
    design: &Design,
    evals: &[&Evaluation],
) -> (String, Option<bool>) {
    let bins = evals
        .iter()
        .map(|e| check_bins(e, profile))
        .find(|b| !b.is_empty());
    match bins {
        None => ("not needed: the ALS never runs".into(), None),
        Some(bins) => {
            let c = checks_at(study, profile, design, &bins);
            if c.passed {
                ("passed".into(), Some(true))
            } else {
                (format!("failed: {}", c.violations("; ")), Some(false))
            }
        }
    }
}

/// The rows of one design: one per uncertain sample, in sample order.
fn design_rows(
    ctx: &Context<'_>,
    index: usize,
    design: &Design,
    baselines: &Baselines,
) -> Vec<Row> {
    let (study, profile, spec) = (ctx.study, ctx.profile, ctx.spec);
    let policy = spec.policy;
    let eval_with =
        |plant: &Plant| evaluate_with_baselines(plant, profile, design, policy, baselines);
    let evals: Vec<Evaluation> = if spec.varies_plant() {
        ctx.samples
            .iter()
            .map(|s| eval_with(&plant_of(study, s)))
            .collect()
    } else {
        vec![eval_with(&study.plant)]
    };
    let (transients, passed) = if spec.transients {
        let nominal = spec.varies_plant().then(|| eval_with(&study.plant));
        let order: Vec<&Evaluation> = nominal.iter().chain(&evals).collect();
        transient_verdict(study, profile, design, &order)
    } else {
        ("not checked".to_string(), None)
    };
    let econ = &study.economics;
    let capital = design.capital_usd(study);
    ctx.samples
        .iter()
        .enumerate()
        .map(|(j, s)| {
            let eval = &evals[if spec.varies_plant() { j } else { 0 }];
            let t = totals(&scaled(eval, s.hours_scale), study.fuel.carbon_factor);
            let mut e = econ.clone();
            e.fuel_price_per_t = s.fuel_price_per_t;
            Row {
                design: index as u64,
                sample: j as u64,
                values: crate::design::VariableColumns::of(design),
                assist_law: design.assist_law.name().to_string(),
                dr_max: s.dr_max,
                t_0: s.t_0,
                hours_scale: s.hours_scale,
                fuel_price_per_t: s.fuel_price_per_t,
                fuel_saved_t: t.fuel_saved_t,
                net_saving: t.net_saving,
                als_on_hours: t.als_on_hours,
                capital_usd: capital,
                npv_usd: e.npv(capital, t.fuel_saved_t),
                transients: transients.clone(),
                transients_passed: passed,
            }
        })
        .collect()
}

/// What every design of a run shares.
struct Context<'a> {
    study: &'a Study,
    profile: &'a Profile,
    spec: &'a SweepSpec,
    samples: Vec<InputSample>,
}

/// Runs shard `shard` of `spec` on `study` over `profile`: its designs in parallel (rayon), the
/// rows in design, sample order; `tick` is called once per finished design.
pub fn run(
    study: &Study,
    profile: &Profile,
    spec: &SweepSpec,
    shard: Shard,
    tick: &(dyn Fn() + Sync),
) -> Vec<Row> {
    let baselines = Baselines::solve(&study.plant, profile);
    let ctx = Context {
        study,
        profile,
        spec,
        samples: spec.input_samples(study),
    };
    let all = spec.designs(study);
    let mine: Vec<usize> = shard.designs(all.len()).collect();
    let rows: Vec<Vec<Row>> = mine
        .par_iter()
        .map(|&i| {
            let r = design_rows(&ctx, i, &all[i], &baselines);
            tick();
            r
        })
        .collect();
    rows.into_iter().flatten().collect()
}

/// Writes the sweep's results into `dir`: `samples.{csv,parquet}` (every row),
/// `designs.{csv,parquet}` (the per-design view) and `summary.json` ([`robust::write_tables`]),
/// and the figure `robust.{png,svg}` ([`figure::write_robust_figure`]).
pub fn write_results(
    spec: &SpecRecord,
    spec_hash: &str,
    rows: &[Row],
    dir: &std::path::Path,
) -> Result<(), crate::outdir::OutputError> {
    let views = robust::write_tables(spec, spec_hash, rows, dir)?;
    figure::write_robust_figure(&views, !spec.vary.is_empty(), dir)
}
