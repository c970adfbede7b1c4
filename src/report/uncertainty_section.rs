//! The optimisation report under uncertainty (MODEL.md §7.4): the odds that lead the verdict,
//! the JSON `robust` object, the "Under uncertainty" section (the optimum and the nominal
//! optimum side by side on the same samples) and the `uncertainty_samples` table, one row per
//! sample with every uncertain input's value, so that anyone can re-evaluate a sample.

use std::path::Path;

use serde::Serialize;

use super::table::{frame, write_table_with_metadata, Column};
use crate::design::Design;
use crate::optimise::robust::{Assessed, Assessment, Summary};
use crate::optimise::Outcome;
use crate::outdir::atomic::OutputError;
use crate::params::spec::format_number;
use crate::study::{Objective, Study};

/// `x` rounded to a whole number with thousands separators.
fn thousands(x: f64) -> String {
    super::bins_section::group_thousands(&format!("{x:.0}"))
}

/// The odds that lead the verdict: "over 64 uncertain samples the optimum saves P10/P50/P90
/// 61.2/88.0/104.3 t/yr of fuel; NPV > 0 with probability 3 % (P50 NPV −700,000 USD; P50
/// break-even fuel price 1,390 USD/t)."; `None` without `[uncertainty]`.
pub fn odds(outcome: &Outcome) -> Option<String> {
    let a = outcome.uncertainty.as_ref()?;
    let s = &a.optimum.summary;
    let price = s
        .break_even_fuel_price_usd_per_t_p50
        .map_or("none: the median sample saves no fuel".into(), |p| {
            format!("{} USD/t", thousands(p))
        });
    Some(format!(
        "over {} uncertain samples the optimum saves P10/P50/P90 {:.1}/{:.1}/{:.1} t/yr of fuel; NPV > 0 with probability {:.0} % (NPV P10/P50/P90 {}/{}/{} USD; P50 break-even fuel price {price}).",
        s.samples,
        s.fuel_saved_t_per_yr_p10,
        s.fuel_saved_t_per_yr_p50,
        s.fuel_saved_t_per_yr_p90,
        100.0 * s.probability_npv_positive,
        thousands(s.npv_usd_p10),
        thousands(s.npv_usd_p50),
        thousands(s.npv_usd_p90),
    ))
}

/// One design's figures on the samples, the design and the sample defining its quantile.
#[derive(Debug, Serialize)]
struct AssessedJson<'a> {
    #[serde(flatten)]
    summary: &'a Summary,
    design: &'a Design,
    quantile_sample: usize,
}

/// One design's figures and design as JSON.
fn assessed_json(a: &Assessed) -> AssessedJson<'_> {
    AssessedJson {
        summary: &a.summary,
        design: &a.design,
        quantile_sample: a.distribution.defining,
    }
}

/// One uncertain input: its name, study key and distribution.
#[derive(Debug, Serialize)]
struct InputJson<'a> {
    name: &'a str,
    key: &'a str,
    distribution: &'a str,
}

/// The JSON `robust` object ([`robust_json`]).
#[derive(Debug, Serialize)]
pub struct RobustJson<'a> {
    #[serde(flatten)]
    optimum: AssessedJson<'a>,
    objective: &'static str,
    quantity: &'static str,
    inputs: Vec<InputJson<'a>>,
    nominal_optimum: AssessedJson<'a>,
}

/// The JSON `robust` object: the optimum's figures on the samples (`quantile`, `samples`,
/// `fuel_saved_t_per_yr_p10/_p50/_p90`, `npv_usd_p10/_p50/_p90`, `probability_npv_positive`,
/// …), the inputs, and `nominal_optimum` — the optimum of the quantity at the nominal inputs on
/// the same samples (the optimum itself unless the objective is robust); `None` without
/// `[uncertainty]`.
pub fn robust_json<'a>(study: &Study, outcome: &'a Outcome) -> Option<RobustJson<'a>> {
    let a = outcome.uncertainty.as_ref()?;
    let inputs = a
        .samples
        .names
        .iter()
        .zip(&a.samples.keys)
        .zip(&a.samples.distributions)
        .map(|((name, key), distribution)| InputJson {
            name,
            key,
            distribution,
        })
        .collect();
    Some(RobustJson {
        optimum: assessed_json(&a.optimum),
        objective: study.optimiser.objective.name(),
        quantity: a.samples.quantity.name(),
        inputs,
        nominal_optimum: assessed_json(a.nominal_optimum.as_ref().unwrap_or(&a.optimum)),
    })
}

/// A row of the side-by-side table.
fn row(label: &str, s: &Summary) -> String {
    format!(
        "| {label} | {:.1} | {:.1} | {:.1} | {} | {} | {} | {:.0} | {} |\n",
        s.fuel_saved_t_per_yr_p10,
        s.fuel_saved_t_per_yr_p50,
        s.fuel_saved_t_per_yr_p90,
        thousands(s.npv_usd_p10),
        thousands(s.npv_usd_p50),
        thousands(s.npv_usd_p90),
        100.0 * s.probability_npv_positive,
        s.break_even_fuel_price_usd_per_t_p50
            .map_or("never".into(), |p| format!("{p:.0}"))
    )
}

/// The summary.md section "Under uncertainty"; empty without `[uncertainty]`.
pub fn uncertainty_md(study: &Study, outcome: &Outcome) -> String {
    let Some(a) = &outcome.uncertainty else {
        return String::new();
    };
    let s = &a.samples;
    let mut m = format!(
        "\n## Under uncertainty (MODEL.md §7.4)\n\n{} samples of {} uncertain inputs (scrambled Sobol' points, the same for every design); per sample and bin the operating policy decides again whether the ALS runs.\n\n| input | key | distribution |\n|---|---|---|\n",
        s.samples.len(),
        s.names.len()
    );
    for ((n, k), d) in s.names.iter().zip(&s.keys).zip(&s.distributions) {
        m.push_str(&format!("| {n} | `{k}` | {d} |\n"));
    }
    m.push_str("\n| design | fuel saved P10 [t/yr] | P50 | P90 | NPV P10 [USD] | P50 | P90 | P(NPV > 0) [%] | P50 break-even fuel price [USD/t] |\n|---|---|---|---|---|---|---|---|---|\n");
    let robust = study.optimiser.objective == Objective::Robust;
    let label = if robust {
        format!(
            "robust optimum (P{:.0} of {})",
            100.0 * s.quantile,
            s.quantity.name()
        )
    } else {
        "optimum".to_string()
    };
    m.push_str(&row(&label, &a.optimum.summary));
    if let Some(n) = &a.nominal_optimum {
        m.push_str(&row("nominal optimum", &n.summary));
        m.push_str(&format!(
            "\nThe nominal optimum (the best {} at the nominal inputs): {} law, {}. ",
            s.quantity.name(),
            n.design.assist_law.name(),
            n.design.variables_text()
        ));
        m.push_str(&format!(
            "The robust optimum's transient checks were run at the nominal inputs and at sample {} (the one that defines its P{:.0}: {}).\n",
            a.optimum.distribution.defining,
            100.0 * s.quantile,
            describe(a, a.optimum.distribution.defining)
        ));
    }
    m.push_str("\nEvery sample is a row of `uncertainty_samples.csv` (the inputs' values and, per design, fuel saved, NPV and hours with the ALS on).\n");
    m
}

/// `name = value, …` of sample `i`.
fn describe(a: &Assessment, i: usize) -> String {
    a.samples
        .names
        .iter()
        .zip(&a.samples.samples[i].draw)
        .map(|(n, &x)| format!("{n} = {}", format_number(x)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Writes `uncertainty_samples` (CSV and Parquet) into `dir`: the sample index, each input's
/// value under its key (file units), and for the optimum and the nominal optimum the annual fuel
/// saved, the NPV and the hours with the ALS on. Nothing without `[uncertainty]`.
pub fn write_samples_table(
    outcome: &Outcome,
    dir: &Path,
    meta: &[(String, String)],
) -> Result<(), OutputError> {
    let Some(a) = &outcome.uncertainty else {
        return Ok(());
    };
    let samples = &a.samples.samples;
    let mut cols = vec![Column::U64(
        "sample".into(),
        (0..samples.len() as u64).collect(),
    )];
    for (j, key) in a.samples.keys.iter().enumerate() {
        cols.push(Column::F64(
            key.clone(),
            samples.iter().map(|s| s.draw[j]).collect(),
        ));
    }
    let nominal = a.nominal_optimum.as_ref().unwrap_or(&a.optimum);
    for (prefix, d) in [("optimum", &a.optimum), ("nominal_optimum", nominal)] {
        let o = &d.distribution.outcomes;
        cols.push(Column::F64(
            format!("{prefix}_fuel_saved_t_per_yr"),
            o.iter().map(|x| x.fuel_saved_t).collect(),
        ));
        cols.push(Column::F64(
            format!("{prefix}_npv_usd"),
            o.iter().map(|x| x.npv_usd).collect(),
        ));
        cols.push(Column::F64(
            format!("{prefix}_als_on_h_per_yr"),
            o.iter().map(|x| x.als_on_hours).collect(),
        ));
    }
    let mut df = frame(cols)?;
    write_table_with_metadata(&mut df, dir, "uncertainty_samples", meta)
}
