//! The robust-design view of a sweep: per design, the mean, P10 and P90 of the annual fuel saved
//! and of the NPV over its uncertain samples, and the design that maximises the P10 saving. Every
//! number is a function of the rows alone (in design, sample order), so a merged sweep gives the
//! same view as an unsharded one.

use std::path::Path;

use serde::Serialize;

use super::rows::Row;
use super::spec::SpecRecord;
use crate::design::VARIABLES;
use crate::report::table::{frame, write_table, Column};
use crate::report::OutputError;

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

/// The `p`-quantile (0 ≤ p ≤ 1) of `values` by linear interpolation between order statistics
/// (Hyndman & Fan 1996, definition 7: h = (n − 1) p, the default of R and NumPy); `None` if empty.
pub fn quantile(values: &[f64], p: f64) -> Option<f64> {
    let mut x = values.to_vec();
    x.sort_by(f64::total_cmp);
    let h = (x.len().checked_sub(1)? as f64) * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(x.len() - 1);
    Some(x[lo] + (h - lo as f64) * (x[hi] - x[lo]))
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
    /// Design values in file units ([`VARIABLES`] order).
    pub d_pipe_m: f64,
    /// Bleed limit [-].
    pub bleed_limit: f64,
    /// Assist rating [kW].
    pub assist_rating_kw: f64,
    /// Droop gain [W/Pa].
    pub droop_gain_w_per_pa: f64,
    /// Assist law.
    pub assist_law: String,
    /// Capital cost [USD].
    pub capital_usd: f64,
    /// Annual fuel saved [t/yr].
    pub fuel_saved_t_per_yr: Spread,
    /// NPV [USD].
    pub npv_usd: Spread,
    /// Mean profile net saving [-].
    pub net_saving_mean: f64,
    /// Transient checks at the nominal inputs.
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
                d_pipe_m: r.values[0],
                bleed_limit: r.values[1],
                assist_rating_kw: r.values[2],
                droop_gain_w_per_pa: r.values[3],
                assist_law: r.assist_law.clone(),
                capital_usd: r.capital_usd,
                fuel_saved_t_per_yr: spread(&saved).unwrap_or(empty),
                npv_usd: spread(&npv).unwrap_or(empty),
                net_saving_mean: spread(&net).map_or(0.0, |s| s.mean),
                transients: r.transients.clone(),
            }
        })
        .collect()
}

impl DesignView {
    fn values(&self) -> [f64; 4] {
        [
            self.d_pipe_m,
            self.bleed_limit,
            self.assist_rating_kw,
            self.droop_gain_w_per_pa,
        ]
    }
}

/// The robust design: among the designs whose transient checks did not fail, the largest P10 of
/// the annual fuel saved; ties go to the smaller capital cost, then to the lexicographically
/// smaller design values ([`VARIABLES`] order). `None` if no design is feasible.
pub fn robust(views: &[DesignView]) -> Option<&DesignView> {
    views
        .iter()
        .filter(|v| !v.transients.starts_with("failed"))
        .max_by(|a, b| {
            a.fuel_saved_t_per_yr
                .p10
                .total_cmp(&b.fuel_saved_t_per_yr.p10)
                .then(b.capital_usd.total_cmp(&a.capital_usd))
                .then_with(|| {
                    let (x, y) = (a.values(), b.values());
                    (0..4)
                        .map(|i| y[i].total_cmp(&x[i]))
                        .find(|o| o.is_ne())
                        .unwrap_or(std::cmp::Ordering::Equal)
                })
        })
}

/// The summary object (`summary.json`): the spec and its hash, the counts, and the robust design.
pub fn summary_json(spec: &SpecRecord, spec_hash: &str, rows: &[Row]) -> serde_json::Value {
    let views = designs(rows);
    let feasible = views
        .iter()
        .filter(|v| !v.transients.starts_with("failed"))
        .count();
    serde_json::json!({
        "spec_hash": spec_hash,
        "spec": spec,
        "designs": views.len(),
        "uncertain_samples": spec.uncertain_samples,
        "rows": rows.len(),
        "feasible_designs": feasible,
        "criterion": "largest P10 of fuel_saved_t_per_yr among designs not failing transients; ties: smaller capital_usd, then smaller design values in order d_pipe_m, bleed_limit, assist_rating_kw, droop_gain_w_per_pa",
        "robust_design": robust(&views),
    })
}

/// Writes the sweep's results into `dir`: `samples.{csv,parquet}` (every row),
/// `designs.{csv,parquet}` (the per-design view), the figure `robust.{png,svg}`
/// ([`super::figure`]) and `summary.json`.
pub fn write_results(
    spec: &SpecRecord,
    spec_hash: &str,
    rows: &[Row],
    dir: &Path,
) -> Result<(), OutputError> {
    super::rows::write_rows(rows, dir, "samples")?;
    let views = designs(rows);
    let f = |name: &str, get: fn(&DesignView) -> f64| {
        Column::F64(name.to_string(), views.iter().map(get).collect())
    };
    let mut cols = Vec::new();
    let getters: [fn(&DesignView) -> f64; 4] = [
        |v| v.d_pipe_m,
        |v| v.bleed_limit,
        |v| v.assist_rating_kw,
        |v| v.droop_gain_w_per_pa,
    ];
    for (var, get) in VARIABLES.iter().zip(getters) {
        cols.push(f(var.column, get));
    }
    cols.push(Column::Str(
        "assist_law".into(),
        views.iter().map(|v| v.assist_law.clone()).collect(),
    ));
    cols.extend([
        f("capital_usd", |v| v.capital_usd),
        f("fuel_saved_t_per_yr_mean", |v| v.fuel_saved_t_per_yr.mean),
        f("fuel_saved_t_per_yr_p10", |v| v.fuel_saved_t_per_yr.p10),
        f("fuel_saved_t_per_yr_p90", |v| v.fuel_saved_t_per_yr.p90),
        f("npv_usd_mean", |v| v.npv_usd.mean),
        f("npv_usd_p10", |v| v.npv_usd.p10),
        f("npv_usd_p90", |v| v.npv_usd.p90),
        f("net_saving_frac_mean", |v| v.net_saving_mean),
    ]);
    cols.push(Column::Str(
        "transients".into(),
        views.iter().map(|v| v.transients.clone()).collect(),
    ));
    let mut df = frame(cols)?;
    let index: Vec<u64> = views.iter().map(|v| v.design).collect();
    df.insert_column(0, polars::prelude::Column::new("design".into(), index))
        .map_err(|e| OutputError::Frame {
            message: crate::report::atomic::one_line(&e.to_string()),
        })?;
    write_table(&mut df, dir, "designs")?;
    super::figure::write_robust_figure(&views, !spec.vary.is_empty(), dir)?;
    let path = crate::report::atomic::output_path(dir, "summary", "json")?;
    let text = crate::report::atomic::json_text(&path, &summary_json(spec, spec_hash, rows))?;
    crate::report::write_atomic(&path, format!("{text}\n").as_bytes())
        .map_err(|source| OutputError::Io { path, source })
}
