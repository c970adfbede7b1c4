//! The robust-design view of a sweep: per design, the mean, P10 and P90 of the annual fuel saved
//! and of the NPV over its uncertain samples, and the design that maximises the P10 saving. Every
//! number is a function of the rows alone (in design, sample order), so a merged sweep gives the
//! same view as an unsharded one.

use std::path::Path;

use serde::Serialize;

use super::rows::Row;
use super::spec::SpecRecord;
use crate::design::{variables_text, VariableColumns, N_VARIABLES, VARIABLES};
use crate::model::blower::AirSupply;
use crate::outdir::OutputError;
use crate::report::table::serialize::nullable_bool;
use crate::report::table::{frame_of, write_table_with_metadata};
use crate::solve::quantile::quantile;

/// Mean, P10 and P90 of one quantity over the uncertain samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Arithmetic mean (summed in sample order).
    pub mean: f64,
    /// 10th percentile.
    pub p10: f64,
    /// 90th percentile.
    pub p90: f64,
}

/// The mean, P10 and P90 of `values` (`None` if empty).
pub fn spread(values: &[f64]) -> Option<Spread> {
    Some(Spread {
        mean: values.iter().sum::<f64>() / values.len() as f64,
        p10: quantile(values, 0.1)?,
        p90: quantile(values, 0.9)?,
    })
}

/// One design of the sweep with its spreads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignView {
    /// Design index.
    pub design: u64,
    /// Design values in file units, under their table column names (which carry the unit).
    #[serde(flatten)]
    pub values: VariableColumns,
    /// Assist law.
    pub assist_law: String,
    /// Capital cost \[USD\].
    pub capital_usd: f64,
    /// Annual fuel saved [t/yr].
    pub fuel_saved_t_per_yr: Spread,
    /// NPV \[USD\].
    pub npv_usd: Spread,
    /// Mean profile net saving [-].
    #[serde(rename = "net_saving_frac_mean")]
    pub net_saving_mean: f64,
    /// Whether the transient checks at the nominal inputs held (null: none were run).
    pub transients_passed: Option<bool>,
    /// The transient checks at the nominal inputs, in words.
    pub transients: String,
}

/// The per-design views of `rows` (sorted by design, then sample; each design's rows together).
pub fn designs(rows: &[Row]) -> Vec<DesignView> {
    rows.chunk_by(|a, b| a.design == b.design)
        .map(|g| {
            let r = &g[0];
            let saved: Vec<f64> = g.iter().map(|r| r.fuel_saved_t).collect();
            let npv: Vec<f64> = g.iter().map(|r| r.npv_usd).collect();
            let net: Vec<f64> = g.iter().map(|r| r.net_saving).collect();
            let empty = Spread {
                mean: 0.0,
                p10: 0.0,
                p90: 0.0,
            };
            DesignView {
                design: r.design,
                values: VariableColumns(r.values.0),
                assist_law: r.assist_law.clone(),
                capital_usd: r.capital_usd,
                fuel_saved_t_per_yr: spread(&saved).unwrap_or(empty),
                npv_usd: spread(&npv).unwrap_or(empty),
                net_saving_mean: spread(&net).map_or(0.0, |s| s.mean),
                transients_passed: r.transients_passed,
                transients: r.transients.clone(),
            }
        })
        .collect()
}

impl DesignView {
    /// The design values in file units, in [`VARIABLES`](crate::design::VARIABLES) order.
    fn values(&self) -> [f64; N_VARIABLES] {
        self.values.0
    }

    /// The design values in running text ([`variables_text`]), those of the bleed and assist
    /// (a sweep's designs keep the blower's values at their start).
    pub fn variables_text(&self) -> String {
        variables_text(&self.values.0, AirSupply::Bleed)
    }
}

/// One row of the sweep's `designs` table: a design and the spreads of its samples.
#[derive(Serialize, Default)]
struct DesignRow<'a> {
    design: u64,
    #[serde(flatten)]
    variables: VariableColumns,
    assist_law: &'a str,
    capital_usd: f64,
    fuel_saved_t_per_yr_mean: f64,
    fuel_saved_t_per_yr_p10: f64,
    fuel_saved_t_per_yr_p90: f64,
    npv_usd_mean: f64,
    npv_usd_p10: f64,
    npv_usd_p90: f64,
    net_saving_frac_mean: f64,
    #[serde(serialize_with = "nullable_bool")]
    transients_passed: Option<bool>,
    transient_verdict: &'a str,
}

impl<'a> DesignRow<'a> {
    fn of(v: &'a DesignView) -> DesignRow<'a> {
        DesignRow {
            design: v.design,
            variables: VariableColumns(v.values()),
            assist_law: &v.assist_law,
            capital_usd: v.capital_usd,
            fuel_saved_t_per_yr_mean: v.fuel_saved_t_per_yr.mean,
            fuel_saved_t_per_yr_p10: v.fuel_saved_t_per_yr.p10,
            fuel_saved_t_per_yr_p90: v.fuel_saved_t_per_yr.p90,
            npv_usd_mean: v.npv_usd.mean,
            npv_usd_p10: v.npv_usd.p10,
            npv_usd_p90: v.npv_usd.p90,
            net_saving_frac_mean: v.net_saving_mean,
            transients_passed: v.transients_passed,
            transient_verdict: &v.transients,
        }
    }
}

/// The robust design: among the designs whose transient checks did not fail, the largest P10 of
/// the annual fuel saved; ties go to the smaller capital cost, then to the lexicographically
/// smaller design values ([`VARIABLES`] order). `None` if no design is feasible.
pub fn robust(views: &[DesignView]) -> Option<&DesignView> {
    views
        .iter()
        .filter(|v| v.transients_passed != Some(false))
        .max_by(|a, b| {
            a.fuel_saved_t_per_yr
                .p10
                .total_cmp(&b.fuel_saved_t_per_yr.p10)
                .then(b.capital_usd.total_cmp(&a.capital_usd))
                .then_with(|| {
                    let (x, y) = (a.values(), b.values());
                    (0..N_VARIABLES)
                        .map(|i| y[i].total_cmp(&x[i]))
                        .find(|o| o.is_ne())
                        .unwrap_or(std::cmp::Ordering::Equal)
                })
        })
}

/// The summary object of a sweep ([`summary_json`]).
#[derive(Debug, Serialize)]
pub struct SweepSummary<'a> {
    spec_hash: &'a str,
    spec: &'a SpecRecord,
    designs: usize,
    uncertain_samples: usize,
    rows: usize,
    feasible_designs: usize,
    criterion: String,
    robust_design: Option<DesignView>,
}

/// The summary object (`summary.json`): the spec and its hash, the counts, and the robust design.
pub fn summary_json<'a>(
    spec: &'a SpecRecord,
    spec_hash: &'a str,
    rows: &[Row],
) -> SweepSummary<'a> {
    let views = designs(rows);
    let feasible = views
        .iter()
        .filter(|v| v.transients_passed != Some(false))
        .count();
    SweepSummary {
        spec_hash,
        spec,
        designs: views.len(),
        uncertain_samples: spec.uncertain_samples,
        rows: rows.len(),
        feasible_designs: feasible,
        criterion: format!(
            "largest P10 of fuel_saved_t_per_yr among designs not failing transients; ties: \
             smaller capital_usd, then smaller design values in order {}",
            VARIABLES.map(|v| v.column).join(", ")
        ),
        robust_design: robust(&views).cloned(),
    }
}

/// Writes the sweep's tables into `dir`: `samples.{csv,parquet}` (every row),
/// `designs.{csv,parquet}` (the per-design view) and `summary.json`; returns the per-design view
/// for the figure (`super::write_results`).
pub fn write_tables(
    spec: &SpecRecord,
    spec_hash: &str,
    rows: &[Row],
    dir: &Path,
) -> Result<Vec<DesignView>, OutputError> {
    let meta = spec.key_values(spec_hash);
    super::rows::write_rows(rows, dir, "samples", &meta)?;
    let views = designs(rows);
    let table: Vec<DesignRow<'_>> = views.iter().map(DesignRow::of).collect();
    let mut df = frame_of(&table)?;
    write_table_with_metadata(&mut df, dir, "designs", &meta)?;
    let path = crate::outdir::atomic::output_path(dir, "summary", "json")?;
    let text = crate::outdir::atomic::json_text(&path, &summary_json(spec, spec_hash, rows))?;
    crate::outdir::write_atomic(&path, format!("{text}\n").as_bytes())
        .map_err(|source| OutputError::Io { path, source })?;
    Ok(views)
}
