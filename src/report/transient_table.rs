//! Tables of transient runs (MODEL.md §4.5): each run's time series (CSV + Parquet, units in
//! the column names) and its key figures (JSON).

use std::path::Path;

use serde::Serialize;

use super::table::{frame_of, write_table_with_metadata};
use crate::outdir::atomic::{json_text, write_atomic, OutputError};
use crate::transient::Run;
use crate::units::mps_to_kn;

/// One sample of a run's `<scenario>_series` table, units in the column names.
#[derive(Serialize, Default)]
struct SeriesRow {
    t_s: f64,
    n_rpm: f64,
    n_ref_rpm: f64,
    #[serde(rename = "V_s_kn")]
    v_s_kn: f64,
    #[serde(rename = "P_s_pa")]
    p_s_pa: f64,
    #[serde(rename = "P_exh_pa")]
    p_exh_pa: f64,
    #[serde(rename = "T_exh_k")]
    t_exh_k: f64,
    #[serde(rename = "W_c_w")]
    w_c_w: f64,
    #[serde(rename = "W_T_w")]
    w_t_w: f64,
    #[serde(rename = "W_as_w")]
    w_as_w: f64,
    #[serde(rename = "W_bl_w")]
    w_bl_w: f64,
    #[serde(rename = "F_p_nd")]
    f_p_nd: f64,
    #[serde(rename = "G_f_kg_per_s")]
    g_f_kg_per_s: f64,
    #[serde(rename = "G_a_kg_per_s")]
    g_a_kg_per_s: f64,
    #[serde(rename = "AFR_nd")]
    afr_nd: f64,
    u_v_frac: f64,
    #[serde(rename = "G_bp_kg_per_s")]
    g_bp_kg_per_s: f64,
    #[serde(rename = "G_set_kg_per_s")]
    g_set_kg_per_s: f64,
    #[serde(rename = "G_inj_kg_per_s")]
    g_inj_kg_per_s: f64,
    t_a_m: f64,
    #[serde(rename = "P_B_w")]
    p_b_w: f64,
}

/// Writes `dir/<scenario>_series.{csv,parquet}` (the Parquet file with the key-value metadata
/// `meta`, the run's provenance) and `dir/<scenario>_figures.json`.
pub fn write_run(run: &Run, dir: &Path, meta: &[(String, String)]) -> Result<(), OutputError> {
    let s = &run.series;
    let rows: Vec<SeriesRow> = (0..s.t.len())
        .map(|i| SeriesRow {
            t_s: s.t[i],
            n_rpm: s.n[i] * 60.0,
            n_ref_rpm: s.n_ref[i] * 60.0,
            v_s_kn: mps_to_kn(s.v_s[i]),
            p_s_pa: s.p_s[i],
            p_exh_pa: s.p_exh[i],
            t_exh_k: s.t_exh[i],
            w_c_w: s.w_c[i],
            w_t_w: s.w_t[i],
            w_as_w: s.w_as[i],
            w_bl_w: s.w_bl[i],
            f_p_nd: s.f_p[i],
            g_f_kg_per_s: s.g_f[i],
            g_a_kg_per_s: s.g_a[i],
            afr_nd: s.afr[i],
            u_v_frac: s.u_v[i],
            g_bp_kg_per_s: s.g_bp[i],
            g_set_kg_per_s: s.g_set[i],
            g_inj_kg_per_s: s.g_inj[i],
            t_a_m: s.t_a[i],
            p_b_w: s.p_b[i],
        })
        .collect();
    let mut df = frame_of(&rows)?;
    let name = &run.spec.name;
    write_table_with_metadata(&mut df, dir, &format!("{name}_series"), meta)?;
    let path = dir.join(format!("{name}_figures.json"));
    let json = json_text(&path, &run.figures)?;
    write_atomic(&path, json.as_bytes()).map_err(|source| OutputError::Io { path, source })
}
