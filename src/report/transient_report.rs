//! Outputs of transient runs (MODEL.md §4.5): time series (CSV + Parquet, units in the column
//! names), key figures (JSON) and figures in the manner of the paper's Figs. 12–14 — constant
//! engine speed (mode N) in the upper row, constant ship speed (mode V) in the lower, droop and
//! astatic overlaid.

use std::path::Path;

use super::atomic::{write_atomic, OutputError};
use super::figure::{render, Colour, Draw, Figure, Panel, Series, SeriesStyle};
use super::table::{frame, write_table, Column};
use crate::model::assist::AssistLaw;
use crate::model::control::ControlMode;
use crate::transient::Run;
use crate::units::mps_to_kn;

/// Writes `dir/<scenario>_series.{csv,parquet}` and `dir/<scenario>_figures.json`.
pub fn write_run(run: &Run, dir: &Path) -> Result<(), OutputError> {
    let s = &run.series;
    let scale = |v: &[f64], f: f64| v.iter().map(|x| x * f).collect::<Vec<f64>>();
    let mut df = frame(vec![
        Column::F64("t_s".into(), s.t.clone()),
        Column::F64("n_rpm".into(), scale(&s.n, 60.0)),
        Column::F64("n_ref_rpm".into(), scale(&s.n_ref, 60.0)),
        Column::F64(
            "V_s_kn".into(),
            s.v_s.iter().map(|&v| mps_to_kn(v)).collect(),
        ),
        Column::F64("P_s_pa".into(), s.p_s.clone()),
        Column::F64("P_exh_pa".into(), s.p_exh.clone()),
        Column::F64("T_exh_k".into(), s.t_exh.clone()),
        Column::F64("W_c_w".into(), s.w_c.clone()),
        Column::F64("W_T_w".into(), s.w_t.clone()),
        Column::F64("W_as_w".into(), s.w_as.clone()),
        Column::F64("F_p_nd".into(), s.f_p.clone()),
        Column::F64("G_f_kg_per_s".into(), s.g_f.clone()),
        Column::F64("G_a_kg_per_s".into(), s.g_a.clone()),
        Column::F64("AFR_nd".into(), s.afr.clone()),
        Column::F64("u_v_frac".into(), s.u_v.clone()),
        Column::F64("G_bp_kg_per_s".into(), s.g_bp.clone()),
        Column::F64("G_set_kg_per_s".into(), s.g_set.clone()),
        Column::F64("G_inj_kg_per_s".into(), s.g_inj.clone()),
        Column::F64("t_a_m".into(), s.t_a.clone()),
        Column::F64("P_B_w".into(), s.p_b.clone()),
    ])?;
    let name = &run.spec.name;
    write_table(&mut df, dir, &format!("{name}_series"))?;
    let json = serde_json::to_string_pretty(&run.figures).unwrap_or_default();
    let path = dir.join(format!("{name}_figures.json"));
    write_atomic(&path, json.as_bytes()).map_err(|source| OutputError::Io { path, source })
}

/// One quantity of a figure panel: label with unit, and how to get it from a run.
struct Quantity {
    label: &'static str,
    get: fn(&Run) -> Vec<f64>,
}

fn line(label: String, x: &[f64], y: Vec<f64>, colour: usize) -> Series {
    Series {
        label,
        x: x.to_vec(),
        y,
        style: SeriesStyle {
            draw: Draw::Line,
            colour: Colour::Palette(colour),
        },
    }
}

fn mode_title(mode: ControlMode) -> &'static str {
    match mode {
        ControlMode::EngineSpeed => "constant engine speed",
        ControlMode::ShipSpeed => "constant ship speed",
    }
}

fn law_colour(law: AssistLaw) -> usize {
    match law {
        AssistLaw::Droop => 0,
        AssistLaw::Astatic => 3,
        AssistLaw::None => 7,
    }
}

/// A figure of two quantities (columns) × the control modes present (rows: N above V), with every
/// run of that mode overlaid (droop vs astatic).
fn figure(
    runs: &[&Run],
    title: &str,
    quantities: &[Quantity],
    dir: &Path,
    stem: &str,
) -> Result<(), OutputError> {
    let modes: Vec<ControlMode> = [ControlMode::EngineSpeed, ControlMode::ShipSpeed]
        .into_iter()
        .filter(|m| runs.iter().any(|r| r.spec.mode == *m))
        .collect();
    let mut panels = Vec::new();
    for mode in &modes {
        for q in quantities {
            let series = runs
                .iter()
                .filter(|r| r.spec.mode == *mode)
                .map(|r| {
                    line(
                        format!("{} ({})", r.spec.law.name(), r.spec.name),
                        &r.series.t,
                        (q.get)(r),
                        law_colour(r.spec.law),
                    )
                })
                .collect();
            panels.push(Panel {
                title: mode_title(*mode).to_string(),
                x_label: "time [s]".into(),
                y_label: q.label.into(),
                series,
                y_range: None,
            });
        }
    }
    render(
        &Figure {
            title: title.into(),
            panels,
            layout: (modes.len(), quantities.len()),
            size: (650 * quantities.len() as u32, 450 * modes.len() as u32 + 80),
        },
        dir,
        stem,
    )
}

/// Writes the four figure sets for `runs` under `dir/<prefix>_*.{png,svg}`:
/// ship speed and air layer; valve and assist; engine speed, rack and fuel; turbocharger power and
/// scavenge pressure.
pub fn write_figures(runs: &[&Run], prefix: &str, dir: &Path) -> Result<(), OutputError> {
    if runs.is_empty() {
        return Ok(());
    }
    let what = runs
        .iter()
        .map(|r| r.spec.name.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    let title = |t: &str| format!("{t} — {what}");
    figure(
        runs,
        &title("Ship speed and air-layer thickness"),
        &[
            Quantity {
                label: "ship speed [kn]",
                get: |r| r.series.v_s.iter().map(|&v| mps_to_kn(v)).collect(),
            },
            Quantity {
                label: "air-layer thickness [mm]",
                get: |r| r.series.t_a.iter().map(|t| t * 1e3).collect(),
            },
        ],
        dir,
        &format!("{prefix}_speed_airlayer"),
    )?;
    figure(
        runs,
        &title("Bypass valve and turbocharger assist"),
        &[
            Quantity {
                label: "valve opening u_v [-]",
                get: |r| r.series.u_v.clone(),
            },
            Quantity {
                label: "ALS air flow G_bp [kg/s]",
                get: |r| r.series.g_bp.clone(),
            },
            Quantity {
                label: "assist power W_as [kW]",
                get: |r| r.series.w_as.iter().map(|w| w / 1e3).collect(),
            },
        ],
        dir,
        &format!("{prefix}_valve_assist"),
    )?;
    figure(
        runs,
        &title("Engine speed, fuel rack and fuel consumption"),
        &[
            Quantity {
                label: "engine speed [1/min]",
                get: |r| r.series.n.iter().map(|n| n * 60.0).collect(),
            },
            Quantity {
                label: "fuel rack F_p [-]",
                get: |r| r.series.f_p.clone(),
            },
            Quantity {
                label: "fuel flow [kg/h]",
                get: |r| r.series.g_f.iter().map(|g| g * 3600.0).collect(),
            },
        ],
        dir,
        &format!("{prefix}_engine"),
    )?;
    figure(
        runs,
        &title("Turbocharger power and scavenge pressure"),
        &[
            Quantity {
                label: "turbine power W_T [kW]",
                get: |r| r.series.w_t.iter().map(|w| w / 1e3).collect(),
            },
            Quantity {
                label: "scavenge pressure P_s [bar]",
                get: |r| r.series.p_s.iter().map(|p| p / 1e5).collect(),
            },
        ],
        dir,
        &format!("{prefix}_turbocharger"),
    )?;
    Ok(())
}
