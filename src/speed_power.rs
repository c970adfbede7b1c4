//! `airlube resistance`: the resistance breakdown of a loading condition's method at one speed
//! and its calm-water speed–power table (MODEL.md §1.4, §4.6), printed and, with `--out`, written
//! as a table (CSV, Parquet) and a figure (PNG, SVG). SI inside; kN, kW, kn and 1/min only in the
//! printed text and the figure.

use std::path::Path;

use polars::prelude::DataFrame;
use serde::Serialize;

use crate::model::hull::{breakdown, speed_range, total_resistance};
use crate::model::resistance::holtrop_mennen::froude_number;
use crate::model::resistance::{Breakdown, Method};
use crate::outdir::OutputError;
use crate::plant::Ship;
use crate::report::table::frame_of;
use crate::report::table::serialize::nullable_f64;
use crate::report::{
    render, write_table_with_metadata, Colour, Draw, Figure, Panel, Series, SeriesStyle,
};
use crate::study::input::format_number;
use crate::study::plausibility::at_speed_against;
use crate::units::{kn_to_mps, mps_to_kn};

/// Most rows of a `--speeds` table.
pub const MAX_ROWS: usize = 1000;

/// The speeds \[kn\] of `spec` = `a:b:step` (a > 0, b ≥ a, step > 0, at most [`MAX_ROWS`] rows,
/// b ≤ `max_kn`); `Err` says what is allowed.
pub fn parse_speeds(spec: &str, max_kn: f64) -> Result<Vec<f64>, String> {
    let parts: Vec<Option<f64>> = spec.split(':').map(|p| p.trim().parse().ok()).collect();
    let allowed = format!(
        "--speeds {}: allowed: a:b:step in kn with 0 < a ≤ b ≤ {max_kn} and step > 0, at most \
         {MAX_ROWS} speeds",
        crate::outdir::atomic::clip(spec)
    );
    let [Some(a), Some(b), Some(step)] = parts[..] else {
        return Err(allowed);
    };
    let ok = a > 0.0 && a <= b && b <= max_kn && step > 0.0;
    let count = ((b - a) / step + 1e-9).floor() + 1.0;
    if !(ok && count <= MAX_ROWS as f64) {
        return Err(allowed);
    }
    Ok((0..count as usize).map(|i| a + step * i as f64).collect())
}

/// `Err` with the reason if ship speed `v` [m/s] is outside the method's stated range (the
/// Froude number limit of a Holtrop–Mennen variant, MODEL.md §1.4.4; a table's speeds, §1.4.5).
pub fn method_range(ship: &Ship<'_>, v: f64) -> Result<(), String> {
    if let Method::Regression = &ship.cond.method {
        let (lo, hi) = speed_range(ship.cond);
        if v < lo * (1.0 - 1e-12) || v > hi * (1.0 + 1e-12) {
            return Err(format!(
                "{} kn: outside the resistance regression of condition {:?}, which covers {}–{} kn (MODEL.md §1.4.2)",
                format_number(mps_to_kn(v)),
                ship.cond.name,
                format_number(mps_to_kn(lo)),
                format_number(mps_to_kn(hi))
            ));
        }
    }
    if let Method::Table { .. } = &ship.cond.method {
        let (lo, hi) = speed_range(ship.cond);
        // Within rounding of the kn → m/s conversion of the table's own speeds.
        if v < lo * (1.0 - 1e-12) || v > hi * (1.0 + 1e-12) {
            return Err(format!(
                "{} kn: outside the resistance table of condition {:?}, {}–{} kn",
                format_number(mps_to_kn(v)),
                ship.cond.name,
                format_number(mps_to_kn(lo)),
                format_number(mps_to_kn(hi))
            ));
        }
    }
    if let Method::HoltropMennen { hull, .. } = &ship.cond.method {
        let fr = froude_number(&ship.plant.env, hull, v);
        let max = hull.variant.max_froude();
        if fr > max {
            return Err(format!(
                "{} kn: Froude number {fr:.3} above {} of Holtrop–Mennen variant {:?}",
                format_number(mps_to_kn(v)),
                format_number(max),
                hull.variant.name()
            ));
        }
    }
    Ok(())
}

/// The method of `ship`'s condition, for output (`holtrop_mennen 1982`).
fn method_label(ship: &Ship<'_>) -> String {
    match &ship.cond.method {
        Method::HoltropMennen { hull, .. } => format!("holtrop_mennen {}", hull.variant.name()),
        m @ Method::Regression | m @ Method::Table { .. } => m.name().to_string(),
    }
}

/// The breakdown of `ship`'s method at `v` [m/s].
pub fn at(ship: &Ship<'_>, v: f64) -> Breakdown {
    breakdown(&ship.plant.env, &ship.plant.hull, ship.cond, v)
}

/// The resistance the plant's steady points use at `v` [m/s], R_t = (1 + m_sea) R_calm
/// (MODEL.md §7.1): the method's R_total times the sea margin for Holtrop–Mennen and tables, the
/// P19 cubic for the regression method.
pub fn plant_resistance(ship: &Ship<'_>, v: f64) -> f64 {
    total_resistance(&ship.plant.env, &ship.plant.hull, ship.cond, v)
}

/// The JSON object of a resistance breakdown ([`breakdown_json`]), SI.
#[derive(Debug, Serialize)]
#[allow(non_snake_case)]
pub struct BreakdownJson<'a> {
    sea_margin: f64,
    R_t: f64,
    cond: &'a str,
    method: String,
    V_kn: f64,
    V: f64,
    R_total: f64,
    R_F: f64,
    one_plus_k1: f64,
    R_W: f64,
    R_APP: f64,
    R_B: f64,
    R_TR: f64,
    R_A: f64,
    R_wind: f64,
    C_F: f64,
    P_E: f64,
    w: f64,
    t: f64,
    eta_R: f64,
}

/// The breakdown `b` at `v` [m/s] as one JSON object, SI: `R_total`, `R_F`, `one_plus_k1`,
/// `R_W`, `R_APP`, `R_B`, `R_TR`, `R_A`, `R_wind` \[N\], `C_F` [-], with the condition, method,
/// speed (`V_kn`, `V` m/s), effective power `P_E` \[W\], the condition's `w`, `t`, `eta_R`, its
/// `sea_margin` [-] and the plant's resistance `R_t` \[N\] ([`plant_resistance`]).
pub fn breakdown_json<'a>(ship: &Ship<'a>, b: &Breakdown, v: f64) -> BreakdownJson<'a> {
    BreakdownJson {
        sea_margin: ship.cond.sea_margin,
        R_t: plant_resistance(ship, v),
        cond: &ship.cond.name,
        method: method_label(ship),
        V_kn: mps_to_kn(v),
        V: v,
        R_total: b.r_total,
        R_F: b.r_f,
        one_plus_k1: b.one_plus_k1,
        R_W: b.r_w,
        R_APP: b.r_app,
        R_B: b.r_b,
        R_TR: b.r_tr,
        R_A: b.r_a,
        R_wind: b.r_wind,
        C_F: b.c_f,
        P_E: b.r_total * v,
        w: ship.cond.wake,
        t: ship.cond.thrust_deduction,
        eta_R: ship.cond.eta_r,
    }
}

/// The breakdown `b` at `v` [m/s] as a table, forces in kN.
pub fn breakdown_text(ship: &Ship<'_>, b: &Breakdown, v: f64) -> String {
    let kn = |x: f64| format!("{:.2} kN", x / 1e3);
    let rows = [
        ("condition", ship.cond.name.clone()),
        ("method", method_label(ship)),
        ("ship speed", format!("{:.4} kn", mps_to_kn(v))),
        ("friction coefficient C_F", format!("{:.6}", b.c_f)),
        ("form factor 1 + k1", format!("{:.4}", b.one_plus_k1)),
        ("friction R_F", kn(b.r_f)),
        ("appendages R_APP", kn(b.r_app)),
        ("wave R_W", kn(b.r_w)),
        ("bulb R_B", kn(b.r_b)),
        ("transom R_TR", kn(b.r_tr)),
        ("correlation R_A", kn(b.r_a)),
        ("wind R_wind", kn(b.r_wind)),
        ("total R_total", kn(b.r_total)),
        (
            "effective power P_E",
            format!("{:.1} kW", b.r_total * v / 1e3),
        ),
        ("wake fraction w", format!("{:.4}", ship.cond.wake)),
        (
            "thrust deduction t",
            format!("{:.4}", ship.cond.thrust_deduction),
        ),
        (
            "rel. rotative efficiency eta_R",
            format!("{:.4}", ship.cond.eta_r),
        ),
        (
            "sea margin m_sea",
            format!("{:.1} %", 100.0 * ship.cond.sea_margin),
        ),
        (
            match ship.cond.method {
                Method::Regression => "plant R_t (P19, with m_sea)",
                Method::HoltropMennen { .. } | Method::Table { .. } => "plant R_t (with m_sea)",
            },
            kn(plant_resistance(ship, v)),
        ),
    ];
    rows.iter()
        .map(|(k, v)| format!("{k:<32}{v:>22}\n"))
        .collect()
}

/// The calm-water resistance R_total \[N\] of `ship` and of `other` (another condition of the
/// study) at each of `speeds_kn`, with the difference other/ship − 1 [-]: e.g. Holtrop–Mennen
/// against a model-test table.
pub fn comparison(
    ship: &Ship<'_>,
    other: &Ship<'_>,
    speeds_kn: &[f64],
) -> Vec<(f64, f64, f64, f64)> {
    speeds_kn
        .iter()
        .map(|&kn| {
            let v = kn_to_mps(kn);
            let (a, b) = (at(ship, v).r_total, at(other, v).r_total);
            (kn, a, b, b / a - 1.0)
        })
        .collect()
}

/// [`comparison`] as a text table (kn, kN, %).
pub fn comparison_text(ship: &Ship<'_>, other: &Ship<'_>, speeds_kn: &[f64]) -> String {
    let mut out = format!(
        "calm-water resistance, condition {} ({}) against {} ({})\n{:>8} {:>12} {:>12} {:>9}\n",
        ship.cond.name,
        method_label(ship),
        other.cond.name,
        method_label(other),
        "V [kn]",
        format!("{} [kN]", ship.cond.name),
        format!("{} [kN]", other.cond.name),
        "diff [%]"
    );
    for (kn, a, b, d) in comparison(ship, other, speeds_kn) {
        out += &format!(
            "{kn:>8.2} {:>14.1} {:>14.1} {:>+9.1}\n",
            a / 1e3,
            b / 1e3,
            100.0 * d
        );
    }
    out
}

/// One speed of [`comparison_json`], SI.
#[derive(Debug, Serialize)]
#[allow(non_snake_case)]
pub struct ComparisonJson<'a> {
    cond: &'a str,
    compare: &'a str,
    V_kn: f64,
    R_total: f64,
    R_total_compare: f64,
    difference: f64,
}

/// [`comparison`] as a JSON array of objects, SI (`V_kn`, `R_total`, `R_total_compare` \[N\],
/// `difference` [-]).
pub fn comparison_json<'a>(
    ship: &Ship<'a>,
    other: &Ship<'a>,
    speeds_kn: &[f64],
) -> Vec<ComparisonJson<'a>> {
    comparison(ship, other, speeds_kn)
        .into_iter()
        .map(|(kn, a, b, d)| ComparisonJson {
            cond: &ship.cond.name,
            compare: &other.cond.name,
            V_kn: kn,
            R_total: a,
            R_total_compare: b,
            difference: d,
        })
        .collect()
}

/// One row of the calm-water speed–power table (β = 0, MODEL.md §4.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedPower {
    /// Ship speed V_s [m/s].
    pub speed: f64,
    /// The method's total resistance R_total \[N\].
    pub r_total: f64,
    /// Effective power P_E = R_total V \[W\].
    pub p_e: f64,
    /// The self-propulsion point against R_total: propeller speed [rev/s], advance ratio J [-]
    /// and delivered power P_D \[W\]; `None` where no J in (0, J₀) carries R_total.
    pub propeller: Option<(f64, f64, f64)>,
    /// Brake power over P_MCR, P_D/(η_s P_MCR) [-].
    pub mcr_fraction: Option<f64>,
}

/// The speed–power rows of `ship` at `speeds_kn`.
pub fn table(ship: &Ship<'_>, speeds_kn: &[f64]) -> Vec<SpeedPower> {
    let eta_s = ship.plant.propeller.eta_s;
    speeds_kn
        .iter()
        .map(|&kn| {
            let v = kn_to_mps(kn);
            let r_total = at(ship, v).r_total;
            let p = at_speed_against(ship, v, r_total);
            SpeedPower {
                speed: v,
                r_total,
                p_e: r_total * v,
                propeller: p.map(|p| (p.n, p.j, p.p_d)),
                mcr_fraction: p.map(|p| p.p_d / eta_s / ship.plant.engine.p_mcr),
            }
        })
        .collect()
}

/// The rows as a text table (kn, kN, kW, 1/min, %).
pub fn table_text(ship: &Ship<'_>, rows: &[SpeedPower]) -> String {
    let mut out = format!(
        "condition {} ({}), calm water, propeller curve at beta = 0\n{:>8} {:>11} {:>11} {:>11} \
         {:>9} {:>7} {:>8}\n",
        ship.cond.name,
        method_label(ship),
        "V [kn]",
        "R_T [kN]",
        "P_E [kW]",
        "P_D [kW]",
        "n [rpm]",
        "J",
        "% MCR"
    );
    for r in rows {
        let (prop, pct) = match (r.propeller, r.mcr_fraction) {
            (Some((n, j, p_d)), Some(f)) => (
                format!("{:>11.1} {:>9.2} {:>7.4}", p_d / 1e3, 60.0 * n, j),
                format!("{:>8.1}", 100.0 * f),
            ),
            _ => (
                format!("{:>11} {:>9} {:>7}", "-", "-", "-"),
                format!("{:>8}", "-"),
            ),
        };
        out += &format!(
            "{:>8.2} {:>11.2} {:>11.1} {prop} {pct}\n",
            mps_to_kn(r.speed),
            r.r_total / 1e3,
            r.p_e / 1e3
        );
    }
    out
}

/// One row of [`table_json`], SI (`null` where no self-propulsion point exists).
#[derive(Debug, Serialize)]
#[allow(non_snake_case)]
pub struct SpeedPowerJson {
    V_kn: f64,
    V: f64,
    R_total: f64,
    P_E: f64,
    P_D: Option<f64>,
    n: Option<f64>,
    J: Option<f64>,
    mcr_fraction: Option<f64>,
}

/// The rows as a JSON array of objects, SI (`V_kn`, `V`, `R_total`, `P_E`, `P_D`, `n`, `J`,
/// `mcr_fraction`; `null` where no self-propulsion point exists).
pub fn table_json(rows: &[SpeedPower]) -> Vec<SpeedPowerJson> {
    rows.iter()
        .map(|r| SpeedPowerJson {
            V_kn: mps_to_kn(r.speed),
            V: r.speed,
            R_total: r.r_total,
            P_E: r.p_e,
            P_D: r.propeller.map(|p| p.2),
            n: r.propeller.map(|p| p.0),
            J: r.propeller.map(|p| p.1),
            mcr_fraction: r.mcr_fraction,
        })
        .collect()
}

/// One row of the `speed_power` table (SI except the named units; empty where no
/// self-propulsion point exists).
#[derive(Serialize, Default)]
struct TableRow<'a> {
    condition: &'a str,
    #[serde(rename = "V_kn")]
    v_kn: f64,
    #[serde(rename = "R_total_n")]
    r_total_n: f64,
    #[serde(rename = "P_E_w")]
    p_e_w: f64,
    #[serde(rename = "P_D_w", serialize_with = "nullable_f64")]
    p_d_w: Option<f64>,
    #[serde(serialize_with = "nullable_f64")]
    n_rpm: Option<f64>,
    #[serde(rename = "J_nd", serialize_with = "nullable_f64")]
    j: Option<f64>,
    #[serde(rename = "mcr_frac", serialize_with = "nullable_f64")]
    mcr_fraction: Option<f64>,
}

/// The rows as the `speed_power` table (`condition`, `V_kn`, `R_total_n`, `P_E_w`, `P_D_w`,
/// `n_rpm`, `J_nd`, `mcr_frac`: each column's unit in its name, as in every table).
pub fn table_frame(ship: &Ship<'_>, rows: &[SpeedPower]) -> Result<DataFrame, OutputError> {
    let table: Vec<TableRow<'_>> = rows
        .iter()
        .map(|r| TableRow {
            condition: &ship.cond.name,
            v_kn: mps_to_kn(r.speed),
            r_total_n: r.r_total,
            p_e_w: r.p_e,
            p_d_w: r.propeller.map(|p| p.2),
            n_rpm: r.propeller.map(|p| 60.0 * p.0),
            j: r.propeller.map(|p| p.1),
            mcr_fraction: r.mcr_fraction,
        })
        .collect();
    frame_of(&table)
}

/// The speed–power figure of the rows: effective and delivered power \[kW\] (left) and brake
/// power in % MCR on the calm-water propeller curve (right) against ship speed.
pub fn figure(ship: &Ship<'_>, rows: &[SpeedPower]) -> Figure {
    let line = |label: &str, pts: Vec<(f64, f64)>, colour: usize| Series {
        label: label.to_string(),
        x: pts.iter().map(|p| p.0).collect(),
        y: pts.iter().map(|p| p.1).collect(),
        style: SeriesStyle {
            draw: Draw::LineAndPoints,
            colour: Colour::Palette(colour),
        },
    };
    let kn = |r: &SpeedPower| mps_to_kn(r.speed);
    let p_e = rows.iter().map(|r| (kn(r), r.p_e / 1e3)).collect();
    let p_d = rows
        .iter()
        .filter_map(|r| r.propeller.map(|p| (kn(r), p.2 / 1e3)))
        .collect();
    let mcr = rows
        .iter()
        .filter_map(|r| r.mcr_fraction.map(|f| (kn(r), 100.0 * f)))
        .collect();
    let ends = rows
        .first()
        .zip(rows.last())
        .map_or(Vec::new(), |(a, b)| vec![(kn(a), 100.0), (kn(b), 100.0)]);
    let mcr_line = Series {
        label: "MCR (100 %)".into(),
        x: ends.iter().map(|p| p.0).collect(),
        y: ends.iter().map(|p| p.1).collect(),
        style: SeriesStyle {
            draw: Draw::Line,
            colour: Colour::Palette(7),
        },
    };
    let panel = |title: &str, y_label: &str, series: Vec<Series>| Panel {
        title: title.to_string(),
        x_label: "ship speed [kn]".into(),
        y_label: y_label.to_string(),
        series,
        y_range: None,
        x_range: None,
    };
    Figure {
        title: format!(
            "Calm-water speed–power, condition {} ({}), β = 0",
            ship.cond.name,
            method_label(ship)
        ),
        panels: vec![
            panel(
                "effective and delivered power",
                "power [kW]",
                vec![
                    line("effective power P_E", p_e, 0),
                    line("delivered power P_D", p_d, 1),
                ],
            ),
            panel(
                "brake power on the propeller curve",
                "brake power P_D/η_s [% MCR]",
                vec![line("brake power on the propeller curve", mcr, 2), mcr_line],
            ),
        ],
        layout: (1, 2),
        size: (1400, 650),
    }
}

/// Writes `speed_power.csv`/`.parquet` and `speed_power.png`/`.svg` of the rows into `dir` (a
/// staging folder of [`crate::outdir::OutDir::publish`]); the Parquet file carries `meta`, the
/// run's provenance (`Provenance::key_values`), like every other table.
pub fn write_outputs(
    ship: &Ship<'_>,
    rows: &[SpeedPower],
    dir: &Path,
    meta: &[(String, String)],
) -> Result<(), OutputError> {
    let mut df = table_frame(ship, rows)?;
    write_table_with_metadata(&mut df, dir, "speed_power", meta)?;
    render(&figure(ship, rows), dir, "speed_power")
}
