//! Outputs of a profile evaluation (MODEL.md §4.4): the per-bin table with every §4.1 field of the
//! baseline and ALS points, per-condition and total aggregates (polars `group_by`), the JSON
//! summary and the figures.

use std::path::Path;

use polars::prelude::{DataFrame, NamedFrom, Series as PlSeries};
use serde::Serialize;
use serde_json::Value;

use super::emissions_section::EmissionsJson;
use super::provenance::Provenance;
use super::ship_section::ShipJson;
use super::table::serialize::{columns, nullable_f64};
use super::table::{frame, write_table_with_metadata, Column};
use crate::design::Design;
use crate::evaluate::aggregate::{per_condition, totals, Totals};
use crate::evaluate::{BinResult, Evaluation};
use crate::outdir::atomic::{json_text, write_atomic, OutputError};
use crate::plant::steady::{Limit, SteadyPoint};
use crate::profile::Profile;
use crate::study::Study;
use crate::units::S_PER_H;

/// Column name of each MODEL.md §4.1 field in the report tables: the field with its unit
/// (`_frac` a fraction, `_nd` another dimensionless number; text and flags carry none). The
/// JSON outputs keep the bare §4.1 names.
const POINT_COLUMNS: [(&str, &str); 50] = [
    ("cond", "cond"),
    ("mode", "mode"),
    ("assist", "assist"),
    ("beta", "beta_frac"),
    ("G_als", "G_als_kg_per_s"),
    ("V_s", "V_s_m_per_s"),
    ("V_kn", "V_kn"),
    ("n_e", "n_e_rev_per_s"),
    ("rpm", "n_rpm"),
    ("J", "J_nd"),
    ("K_T", "K_T_nd"),
    ("K_Q", "K_Q_nd"),
    ("T_p", "T_p_n"),
    ("Q_p", "Q_p_n_m"),
    ("R_t", "R_t_n"),
    ("C_r", "C_r_frac"),
    ("t_a", "t_a_m"),
    ("Q_e", "Q_e_n_m"),
    ("P_B", "P_B_w"),
    ("load", "load_frac"),
    ("F_p", "F_p_nd"),
    ("P_s", "P_s_pa"),
    ("P_c", "P_c_pa"),
    ("P_exh", "P_exh_pa"),
    ("T_exh", "T_exh_k"),
    ("G_a", "G_a_kg_per_s"),
    ("G_c", "G_c_kg_per_s"),
    ("G_f", "G_f_kg_per_s"),
    ("G_exh", "G_exh_kg_per_s"),
    ("AFR", "AFR_nd"),
    ("eta_c", "eta_c_nd"),
    ("IMEP", "IMEP_pa"),
    ("FMEP", "FMEP_pa"),
    ("W_T", "W_T_w"),
    ("W_c", "W_c_w"),
    ("W_as", "W_as_w"),
    ("W_el", "W_el_w"),
    ("SFOC", "SFOC_g_per_kwh"),
    ("G_gen", "G_gen_kg_per_s"),
    ("FOC_total", "FOC_total_kg_per_s"),
    ("P_out", "P_out_pa"),
    ("P_N", "P_N_pa"),
    ("P_bp", "P_bp_pa"),
    ("u_v", "u_v_frac"),
    ("u_pipe_max", "u_pipe_max_m_per_s"),
    ("net_saving", "net_saving_frac"),
    ("P_ref", "P_ref_pa"),
    ("feasible", "feasible"),
    ("violated", "violated"),
    ("status", "status"),
];

/// The table column of §4.1 field `key` ([`POINT_COLUMNS`]); a field without an entry is an
/// error, so a new field cannot reach a table without its unit.
fn point_column_name(key: &str) -> Result<&'static str, OutputError> {
    POINT_COLUMNS
        .iter()
        .find(|(k, _)| *k == key)
        .map(|(_, c)| *c)
        .ok_or_else(|| OutputError::Frame {
            message: format!("steady-point field {key:?} has no table column name with its unit"),
        })
}

/// Columns of §4.1 fields for a list of points, prefixed (`base_`, `als_`) and named with their
/// units ([`POINT_COLUMNS`]); a missing point gives nulls. The field list and order come from
/// the point record itself; numbers are `f64`, flags booleans, lists `;`-joined text.
// Matches another crate's enum: its other variants are all handled alike.
#[allow(clippy::wildcard_enum_match_arm)]
fn point_columns(
    prefix: &str,
    points: &[Option<&SteadyPoint>],
) -> Result<Vec<Column>, OutputError> {
    let mut values = Vec::with_capacity(points.len());
    for p in points {
        values.push(match p {
            Some(p) => match serde_json::to_value(p) {
                Ok(Value::Object(m)) => Some(m),
                Ok(_) => None,
                Err(e) => {
                    return Err(OutputError::Frame {
                        message: format!("steady point: {e}"),
                    })
                }
            },
            None => None,
        });
    }
    let Some(template) = values.iter().flatten().next().cloned() else {
        return Ok(Vec::new());
    };
    let field = |key: &str| -> Vec<Option<&Value>> {
        values
            .iter()
            .map(|m| m.as_ref().and_then(|m| m.get(key)))
            .collect()
    };
    template
        .iter()
        .map(|(key, sample)| {
            let name = format!("{prefix}{}", point_column_name(key)?);
            Ok(match sample {
                Value::Number(_) | Value::Null => Column::OptF64(
                    name,
                    field(key)
                        .into_iter()
                        .map(|v| v.and_then(Value::as_f64))
                        .collect(),
                ),
                Value::Bool(_) => Column::OptBool(
                    name,
                    field(key)
                        .into_iter()
                        .map(|v| v.and_then(Value::as_bool))
                        .collect(),
                ),
                _ => Column::Str(
                    name,
                    field(key)
                        .into_iter()
                        .map(|v| match v {
                            Some(Value::String(s)) => s.clone(),
                            Some(Value::Array(a)) => a
                                .iter()
                                .filter_map(Value::as_str)
                                .collect::<Vec<_>>()
                                .join(";"),
                            Some(other) => other.to_string(),
                            None => String::new(),
                        })
                        .collect(),
                ),
            })
        })
        .collect()
}

/// Per-bin fuel as operated [t/yr]: (baseline, with ALS, genset part); zeros for unsolved bins.
fn bin_fuel(b: &BinResult) -> (f64, f64, f64) {
    let sec = b.hours * S_PER_H;
    match (&b.baseline, b.engine_fuel()) {
        (Ok(base), Some(engine)) => (
            sec * base.G_f / 1e3,
            sec * (engine + b.genset_fuel()) / 1e3,
            sec * b.genset_fuel() / 1e3,
        ),
        _ => (0.0, 0.0, 0.0),
    }
}

/// The bleed fraction a bin runs as operated: its ALS point's β where the policy runs the ALS,
/// 0 where it does not (no air is bled). The ALS point's own β stays in `als_beta_frac`.
pub fn operated_beta(b: &BinResult) -> f64 {
    if b.als_on {
        b.beta
    } else {
        0.0
    }
}

/// The profile part of a row of the per-bin table: the bin, the policy's outcome and the fuel
/// as operated.
#[derive(Serialize, Default)]
struct BinRow<'a> {
    condition: &'a str,
    #[serde(rename = "V_kn")]
    v_kn: f64,
    hours_h_per_yr: f64,
    resistance_margin_frac: f64,
    policy: &'a str,
    beta_frac: f64,
    als_on: bool,
    net_saving_frac: f64,
    /// Saving of the ALS point; null where no ALS point was solved.
    #[serde(serialize_with = "nullable_f64")]
    als_saving_frac: Option<f64>,
    fuel_base_t_per_yr: f64,
    fuel_als_t_per_yr: f64,
    genset_fuel_t_per_yr: f64,
    als_on_h_per_yr: f64,
    outside_envelope_h_per_yr: f64,
    /// The envelope limits the bin lies outside, `;`-joined.
    outside_envelope: &'a [Limit],
    status: String,
    /// The limits the bin's points break, `;`-joined; `binding` is the first.
    violated: Vec<Limit>,
    binding: &'static str,
}

impl<'a> BinRow<'a> {
    fn of(b: &'a BinResult, policy: &'a str) -> BinRow<'a> {
        let (fuel_base, fuel_als, genset_fuel) = bin_fuel(b);
        let violated = b.violated();
        BinRow {
            condition: &b.condition,
            v_kn: b.speed_kn,
            hours_h_per_yr: b.hours,
            resistance_margin_frac: b.resistance_margin,
            policy,
            beta_frac: operated_beta(b),
            als_on: b.als_on,
            net_saving_frac: b.net_saving(),
            als_saving_frac: b.als_saving(),
            fuel_base_t_per_yr: fuel_base,
            fuel_als_t_per_yr: fuel_als,
            genset_fuel_t_per_yr: genset_fuel,
            als_on_h_per_yr: if b.als_on { b.hours } else { 0.0 },
            outside_envelope_h_per_yr: if b.is_outside_envelope() {
                b.hours
            } else {
                0.0
            },
            outside_envelope: &b.outside_envelope,
            status: b.status(),
            binding: violated.first().map_or("", |l| l.name()),
            violated,
        }
    }
}

/// The per-bin table: profile data, policy outcome, fuel as operated (`BinRow`), and every
/// §4.1 field of the baseline (`base_…`) and ALS (`als_…`) points.
pub fn bin_table(eval: &Evaluation) -> Result<DataFrame, OutputError> {
    bin_table_with(eval, Vec::new())
}

/// [`bin_table`] with `extra` columns (one value per bin) after the point columns, e.g. the
/// optimum's margins to its limits ([`super::margins_section::margin_columns`]).
pub fn bin_table_with(eval: &Evaluation, extra: Vec<Column>) -> Result<DataFrame, OutputError> {
    let bins = &eval.bins;
    let policy = eval.policy.label();
    let rows: Vec<BinRow<'_>> = bins.iter().map(|b| BinRow::of(b, policy)).collect();
    let mut cols = columns(&rows)?;
    let base: Vec<Option<&SteadyPoint>> = bins.iter().map(|b| b.baseline.as_ref().ok()).collect();
    let als: Vec<Option<&SteadyPoint>> = bins
        .iter()
        .map(|b| b.als.as_ref().and_then(|a| a.as_ref().ok()))
        .collect();
    cols.extend(point_columns("base_", &base)?);
    cols.extend(point_columns("als_", &als)?);
    cols.extend(extra);
    frame(cols)
}

/// Per-condition sums of the bin table with polars `group_by`, and the derived net saving; the
/// last row (`condition` = "total") sums all conditions. Rows in first-appearance order.
pub fn condition_table(bins: &DataFrame) -> Result<DataFrame, OutputError> {
    let err = |e: polars::error::PolarsError| OutputError::Frame {
        message: e.to_string().replace('\n', " "),
    };
    let sums = [
        "hours_h_per_yr",
        "fuel_base_t_per_yr",
        "fuel_als_t_per_yr",
        "genset_fuel_t_per_yr",
        "als_on_h_per_yr",
        "outside_envelope_h_per_yr",
    ];
    // Eager group_by: polars without its `lazy` feature (kept out for build time, DEPS.md) marks
    // it deprecated; it is the documented eager aggregation of this version.
    #[allow(deprecated)]
    let grouped = bins
        .group_by_stable(["condition"])
        .map_err(err)?
        .select(sums)
        .sum()
        .map_err(err)?;
    let mut out = grouped;
    for name in sums {
        out.rename(&format!("{name}_sum"), name.into())
            .map_err(err)?;
    }
    let mut total_cols: Vec<polars::prelude::Column> =
        vec![PlSeries::new("condition".into(), ["total"]).into()];
    for name in sums {
        let col = bins.column(name).map_err(err)?.f64().map_err(err)?;
        let s: f64 = (0..col.len()).filter_map(|i| col.get(i)).sum();
        total_cols.push(PlSeries::new(name.into(), [s]).into());
    }
    let total = DataFrame::new(1, total_cols).map_err(err)?;
    let mut out = out.vstack(&total).map_err(err)?;
    let base = out
        .column("fuel_base_t_per_yr")
        .map_err(err)?
        .f64()
        .map_err(err)?
        .clone();
    let als = out
        .column("fuel_als_t_per_yr")
        .map_err(err)?
        .f64()
        .map_err(err)?
        .clone();
    let saving: Vec<f64> = (0..base.len())
        .map(|i| match (base.get(i), als.get(i)) {
            (Some(b), Some(a)) if b > 0.0 => 1.0 - a / b,
            _ => 0.0,
        })
        .collect();
    out.with_column(polars::prelude::Column::new(
        "net_saving_frac".into(),
        saving,
    ))
    .map_err(err)?;
    Ok(out)
}

/// The per-condition totals of an evaluation as one JSON object keyed by condition, in the
/// profile's order.
#[derive(Debug)]
struct PerCondition(Vec<(String, Totals)>);

impl Serialize for PerCondition {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(name, t)| (name, t)))
    }
}

/// One profile bin in the JSON summary of an evaluation: as operated (`beta_frac` 0 when the
/// ALS is off), what its ALS point would do, and its status.
#[derive(Debug, Serialize)]
struct BinJson<'a> {
    condition: &'a str,
    #[serde(rename = "V_kn")]
    v_kn: f64,
    hours_h_per_yr: f64,
    beta_frac: f64,
    als_beta_frac: Option<f64>,
    als_on: bool,
    net_saving_frac: f64,
    als_saving_frac: Option<f64>,
    status: String,
    outside_envelope: &'a [Limit],
    violated: Vec<Limit>,
    binding: Option<Limit>,
}

/// The JSON summary of an evaluation ([`summary_json`]; `provenance` only in `summary.json`).
#[derive(Debug, Serialize)]
pub struct EvaluationJson<'a> {
    study: &'a str,
    profile: &'a str,
    policy: &'static str,
    assist: &'static str,
    design: &'a Design,
    net_saving_frac: f64,
    fuel_base_t_per_yr: f64,
    fuel_als_t_per_yr: f64,
    engine_fuel_als_t_per_yr: f64,
    genset_fuel_t_per_yr: f64,
    fuel_saved_t_per_yr: f64,
    co2_saved_t_per_yr: f64,
    als_on_h_per_yr: f64,
    total_h_per_yr: f64,
    outside_envelope_h_per_yr: f64,
    unsolved_h_per_yr: f64,
    excluded: Option<String>,
    warnings: Vec<String>,
    resistance: ShipJson<'a>,
    emissions: Option<EmissionsJson>,
    #[serde(serialize_with = "super::regulation_section::serialize_credit")]
    regulatory_credit: Option<crate::regulation::RegulatoryCredit>,
    per_condition: PerCondition,
    bins: Vec<BinJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    provenance: Option<&'a Provenance>,
}

/// The JSON summary of an evaluation (the `--json` output and, with the provenance,
/// `summary.json`).
pub fn summary_json<'a>(
    study: &'a Study,
    prof: &'a Profile,
    eval: &'a Evaluation,
) -> EvaluationJson<'a> {
    let cf = study.fuel.carbon_factor;
    let t = totals(eval, cf);
    let bins = eval
        .bins
        .iter()
        .map(|b| {
            let violated = b.violated();
            BinJson {
                condition: &b.condition,
                v_kn: b.speed_kn,
                hours_h_per_yr: b.hours,
                beta_frac: operated_beta(b),
                als_beta_frac: b.als.as_ref().map(|_| b.beta),
                als_on: b.als_on,
                net_saving_frac: b.net_saving(),
                als_saving_frac: b.als_saving(),
                status: b.status(),
                outside_envelope: &b.outside_envelope,
                binding: violated.first().copied(),
                violated,
            }
        })
        .collect();
    EvaluationJson {
        study: &study.name,
        profile: &prof.name,
        policy: eval.policy.label(),
        assist: eval.design.assist_law.name(),
        design: &eval.design,
        net_saving_frac: t.net_saving,
        fuel_base_t_per_yr: t.fuel_base_t,
        fuel_als_t_per_yr: t.fuel_als_t,
        engine_fuel_als_t_per_yr: t.engine_fuel_als_t,
        genset_fuel_t_per_yr: t.genset_fuel_t,
        fuel_saved_t_per_yr: t.fuel_saved_t,
        co2_saved_t_per_yr: t.co2_saved_t,
        als_on_h_per_yr: t.als_on_hours,
        total_h_per_yr: t.total_hours,
        outside_envelope_h_per_yr: t.outside_envelope_hours,
        unsolved_h_per_yr: t.unsolved_hours,
        excluded: eval.exclusions(),
        warnings: eval.warnings(),
        resistance: super::ship_section::ship_json(study),
        emissions: super::emissions_section::emissions_json(study, eval, None),
        regulatory_credit: crate::regulation::RegulatoryCredit::of(study, eval),
        per_condition: PerCondition(per_condition(eval, cf)),
        bins,
        provenance: None,
    }
}

/// A short readable summary for the terminal.
pub fn summary_text(study: &Study, prof: &Profile, eval: &Evaluation) -> String {
    let cf = study.fuel.carbon_factor;
    let t = totals(eval, cf);
    let d = &eval.design;
    let mut s = format!(
        "study {} on profile {} ({} bins, {:.0} h/yr), policy {}\n\
         design: {} law, {}\n\n",
        study.name,
        prof.name,
        eval.bins.len(),
        t.total_hours,
        eval.policy.label(),
        d.assist_law.name(),
        d.variables_text()
    );
    s.push_str(&format!(
        "{:<10} {:>7} {:>8} {:>4} {:>10} {:>8} {:>14}  {}\n",
        "condition",
        "V [kn]",
        "hours",
        "ALS",
        "saving [%]",
        "beta [-]",
        "if on: saving",
        "status / violated"
    ));
    let pct = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |x| format!("{:.2}", 100.0 * x));
    for b in &eval.bins {
        let v = b.violated();
        // As operated: an off bin saves nothing and bleeds nothing; what its ALS point would
        // save if switched on is in its own column, never in the saving column.
        let (saving, beta, would) = if b.als_on {
            (
                pct(Some(b.net_saving())),
                format!("{:.4}", b.beta),
                String::new(),
            )
        } else {
            ("0".to_string(), "0".to_string(), pct(b.als_saving()))
        };
        s.push_str(&format!(
            "{:<10} {:>7.1} {:>8.0} {:>4} {:>10} {:>8} {:>14}  {}{}\n",
            b.condition,
            b.speed_kn,
            b.hours,
            if b.als_on { "on" } else { "off" },
            saving,
            beta,
            would,
            b.status(),
            if v.is_empty() {
                String::new()
            } else {
                format!(" [{}]", Limit::names(&v).join(", "))
            }
        ));
    }
    for (name, ct) in per_condition(eval, cf) {
        s.push_str(&format!(
            "\n{name}: fuel {:.1} t/yr baseline, {:.1} t/yr with ALS ({:.1} t genset), saving {:.2} %, ALS on {:.0} of {:.0} h",
            ct.fuel_base_t, ct.fuel_als_t, ct.genset_fuel_t, 100.0 * ct.net_saving, ct.als_on_hours, ct.total_hours
        ));
    }
    s.push_str(&format!(
        "\n\nprofile: fuel {:.1} t/yr baseline, {:.1} t/yr with ALS (main engine {:.1} t, gensets {:.1} t)\n\
         net saving {:.2} % = {:.1} t/yr fuel, {:.1} t/yr CO2; ALS on {:.0} of {:.0} h\n",
        t.fuel_base_t,
        t.fuel_als_t,
        t.engine_fuel_als_t,
        t.genset_fuel_t,
        100.0 * t.net_saving,
        t.fuel_saved_t,
        t.co2_saved_t,
        t.als_on_hours,
        t.total_hours
    ));
    // The bins' warnings go to standard error once (`cli::output::warn_all`); the totals say
    // what they leave out.
    if let Some(x) = eval.exclusions() {
        s.push_str(&format!("{x}\n"));
    }
    s
}

/// Writes tables (CSV + Parquet), `summary.json` and the figures into `dir` (which must exist;
/// claimed through [`crate::outdir`]). Every file is replaced atomically. `provenance`, if
/// given, goes into `summary.json` and the Parquet files' key-value metadata.
pub fn write_evaluation(
    study: &Study,
    prof: &Profile,
    eval: &Evaluation,
    provenance: Option<&Provenance>,
    dir: &Path,
) -> Result<(), OutputError> {
    let meta = provenance.map(Provenance::key_values).unwrap_or_default();
    let mut bins = bin_table(eval)?;
    let mut conds = condition_table(&bins)?;
    write_table_with_metadata(&mut bins, dir, "bins", &meta)?;
    write_table_with_metadata(&mut conds, dir, "conditions", &meta)?;
    let summary = EvaluationJson {
        provenance,
        ..summary_json(study, prof, eval)
    };
    let path = dir.join("summary.json");
    let text = json_text(&path, &summary)?;
    write_atomic(&path, text.as_bytes()).map_err(|source| OutputError::Io { path, source })?;
    if let Some(c) = crate::regulation::RegulatoryCredit::of(study, eval) {
        let whose = format!(
            "the evaluated design ({})",
            super::evaluation_figures::design_tag(&eval.design)
        );
        super::regulation_section::write_regulation(&c, dir, &meta, &whose)?;
    }
    super::evaluation_figures::write_figures(study, prof, eval, dir)
}
