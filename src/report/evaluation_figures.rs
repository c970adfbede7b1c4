//! Figures of a profile evaluation (MODEL.md §4.4): profile hours, net saving per speed bin,
//! feasibility maps per condition, and the annual fuel with its differences. The saving-per-bin
//! series and the design tag are shared with the optimisation report.

use std::path::Path;

use super::atomic::OutputError;
use super::figure::{
    render, render_bars, render_heatmap, BarChart, BarGroup, Colour, Draw, Figure, Heatmap, Marker,
    Series, SeriesStyle, Stroke,
};
use crate::design::{Design, VariableColumns, VARIABLES};
use crate::evaluate::aggregate::totals;
use crate::evaluate::{feasibility_map, BinResult, Evaluation};
use crate::profile::Profile;
use crate::study::Study;

/// The design in a few words for titles: the law and the variables it uses, by symbol
/// ([`Variable::brief`](crate::design::Variable::brief)).
pub(crate) fn design_tag(d: &Design) -> String {
    let mut parts = vec![format!("{} law", d.assist_law.name())];
    parts.extend(
        VARIABLES
            .iter()
            .zip(VariableColumns::of(d).0)
            .filter(|(v, _)| v.used_by(d.assist_law))
            .map(|(v, x)| v.brief(x)),
    );
    parts.join(", ")
}

/// Condition names in order of first appearance among the bins.
pub(crate) fn condition_names(eval: &Evaluation) -> Vec<String> {
    let mut c: Vec<String> = Vec::new();
    for b in &eval.bins {
        if !c.contains(&b.condition) {
            c.push(b.condition.clone());
        }
    }
    c
}

/// The bins of `condition`, sorted by speed.
fn condition_bins<'a>(eval: &'a Evaluation, condition: &str) -> Vec<&'a BinResult> {
    let mut bins: Vec<&BinResult> = eval
        .bins
        .iter()
        .filter(|b| b.condition == condition)
        .collect();
    bins.sort_by(|a, b| a.speed_kn.total_cmp(&b.speed_kn));
    bins
}

/// Why a bin runs no ALS, as far as the figures distinguish it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Off {
    /// The ALS point breaks a limit (or could not be solved).
    Infeasible,
    /// The ALS point is feasible but saves no fuel.
    NoSaving,
}

/// Why `b` runs no ALS; `None` if it does, or has no ALS point to speak of (no bleed, or the
/// bin is outside the engine envelope).
fn off_reason(b: &BinResult) -> Option<Off> {
    if b.als_on || b.is_outside_envelope() {
        return None;
    }
    match &b.als {
        Some(Ok(p)) if p.violated.is_empty() => Some(Off::NoSaving),
        Some(_) => Some(Off::Infeasible),
        None => None,
    }
}

/// Series of the net saving per speed bin of one condition: the achieved saving of the ALS-on
/// bins as steps over each bin with `marker` (a bin with the ALS off breaks the steps, so no
/// line crosses an on/off change), then the ALS-off bins at the saving their ALS point would
/// give — a cross where it breaks a limit (never drawn as achieved), a ring where it saves
/// nothing. A failed ALS point is drawn as a cross at 0. Empty series are dropped.
pub(crate) fn saving_series(
    eval: &Evaluation,
    condition: &str,
    prefix: &str,
    colour: Colour,
    marker: Marker,
) -> Vec<Series> {
    let bins = condition_bins(eval, condition);
    let on_y = |b: &&BinResult| {
        if b.als_on {
            100.0 * b.net_saving()
        } else {
            f64::NAN
        }
    };
    let mut out = vec![Series {
        label: format!("{prefix}: ALS on (achieved)"),
        x: bins.iter().map(|b| b.speed_kn).collect(),
        y: bins.iter().map(on_y).collect(),
        style: SeriesStyle {
            draw: Draw::Styled(Stroke::Steps, marker),
            colour,
        },
    }];
    for (reason, what, shape) in [
        (
            Off::Infeasible,
            "ALS off, point breaks a limit (would-be saving)",
            Marker::Cross,
        ),
        (Off::NoSaving, "ALS off, point saves nothing", Marker::Ring),
    ] {
        let off: Vec<(f64, f64)> = bins
            .iter()
            .filter(|b| off_reason(b) == Some(reason))
            .map(|b| (b.speed_kn, 100.0 * b.als_saving().unwrap_or(0.0)))
            .collect();
        out.push(Series {
            label: format!("{prefix}: {what}"),
            x: off.iter().map(|p| p.0).collect(),
            y: off.iter().map(|p| p.1).collect(),
            style: SeriesStyle {
                draw: Draw::Styled(Stroke::None, shape),
                colour,
            },
        });
    }
    out.retain(|s| s.y.iter().any(|v| v.is_finite()));
    out
}

/// Writes the evaluation's figures into `dir`.
pub(crate) fn write_figures(
    study: &Study,
    prof: &Profile,
    eval: &Evaluation,
    dir: &Path,
) -> Result<(), OutputError> {
    profile_hours(prof, eval, dir)?;
    let label = eval.policy.label();
    let mut series = Vec::new();
    for (i, c) in condition_names(eval).iter().enumerate() {
        series.extend(saving_series(
            eval,
            c,
            c,
            Colour::Palette(i),
            Marker::Circle,
        ));
    }
    render(
        &Figure::single(
            format!(
                "Net fuel saving per speed bin ({label} policy); {}",
                design_tag(&eval.design)
            ),
            "ship speed [kn]",
            "net fuel saving [%]",
            series,
            (1300, 750),
        ),
        dir,
        "saving_vs_speed",
    )?;
    feasibility_maps(study, prof, eval, dir)?;
    fuel_breakdown(study, eval, dir)
}

/// Bar chart of the profile's hours per speed bin and condition.
fn profile_hours(prof: &Profile, eval: &Evaluation, dir: &Path) -> Result<(), OutputError> {
    let mut speeds: Vec<f64> = eval.bins.iter().map(|b| b.speed_kn).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let groups: Vec<BarGroup> = prof
        .conditions
        .iter()
        .enumerate()
        .map(|(i, c)| BarGroup {
            label: c.name.clone(),
            values: speeds
                .iter()
                .map(|v| {
                    eval.bins
                        .iter()
                        .filter(|b| b.condition == c.name && b.speed_kn == *v)
                        .map(|b| b.hours)
                        .sum()
                })
                .collect(),
            colour: Colour::Palette(i),
        })
        .collect();
    render_bars(
        &BarChart {
            title: format!("Operating profile {}: hours at sea per year", prof.name),
            x_label: "ship speed [kn]".into(),
            y_label: "time at sea [h/yr]".into(),
            categories: speeds.iter().map(|v| format!("{v:.1}")).collect(),
            groups,
            size: (1200, 700),
        },
        dir,
        "profile_hours",
    )
}

/// Feasibility map per condition over speed × bleed fraction (MODEL.md §4.3): net saving where
/// the ALS point is feasible, hatched grey naming the binding constraint where not.
fn feasibility_maps(
    study: &Study,
    prof: &Profile,
    eval: &Evaluation,
    dir: &Path,
) -> Result<(), OutputError> {
    let betas: Vec<f64> = (1..=12).map(|k| 0.025 * k as f64).collect();
    for pc in &prof.conditions {
        let sp: Vec<f64> = pc.bins.iter().map(|b| b.speed_kn).collect();
        let map = feasibility_map(&study.plant, &pc.condition, &eval.design, &sp, &betas);
        render_heatmap(
            &Heatmap {
                title: format!(
                    "{}: net saving over speed × bleed fraction ({} law, {:.0} kW assist)",
                    pc.name,
                    eval.design.assist_law.name(),
                    eval.design.assist_rating_w / 1e3
                ),
                x_label: "ship speed [kn]".into(),
                y_label: "bleed fraction β [-]".into(),
                value_label: "net saving [%]".into(),
                x: sp.clone(),
                y: betas.clone(),
                values: map
                    .iter()
                    .map(|row| {
                        row.iter()
                            .map(|c| c.net_saving.map(|s| 100.0 * s))
                            .collect()
                    })
                    .collect(),
                labels: Some(
                    map.iter()
                        .map(|row| {
                            row.iter()
                                .map(|c| c.binding.as_deref().map(short).unwrap_or("").to_string())
                                .collect()
                        })
                        .collect(),
                ),
                missing_label: "infeasible (binding limit in the cell)".into(),
                size: (1300, 800),
            },
            dir,
            &format!("feasibility_{}", pc.name),
        )?;
    }
    Ok(())
}

/// Annual fuel, baseline vs with ALS (zero-based bars), and the differences with ALS minus
/// baseline per consumer on their own scale (a 2 % saving is invisible on the first).
fn fuel_breakdown(study: &Study, eval: &Evaluation, dir: &Path) -> Result<(), OutputError> {
    let label = eval.policy.label();
    let t = totals(eval, study.fuel.carbon_factor);
    render_bars(
        &BarChart {
            title: format!(
                "Annual fuel: {:.0} t/yr baseline, {:.0} t/yr with ALS (net saving {:.2} %, {label} policy)",
                t.fuel_base_t,
                t.fuel_als_t,
                100.0 * t.net_saving
            ),
            x_label: "operation".into(),
            y_label: "fuel [t/yr]".into(),
            categories: vec!["baseline (no ALS)".into(), "with ALS".into()],
            groups: vec![
                BarGroup {
                    label: "main engine".into(),
                    values: vec![t.fuel_base_t, t.engine_fuel_als_t],
                    colour: Colour::Palette(0),
                },
                BarGroup {
                    label: "gensets (assist)".into(),
                    values: vec![0.0, t.genset_fuel_t],
                    colour: Colour::Palette(1),
                },
                BarGroup {
                    label: "total".into(),
                    values: vec![t.fuel_base_t, t.fuel_als_t],
                    colour: Colour::Palette(7),
                },
            ],
            size: (1100, 700),
        },
        dir,
        "fuel_breakdown",
    )?;
    render_bars(
        &BarChart {
            title: format!(
                "Fuel with ALS minus baseline: {:+.1} t/yr in total ({:+.2} % of {:.0} t/yr)",
                t.fuel_als_t - t.fuel_base_t,
                -100.0 * t.net_saving,
                t.fuel_base_t
            ),
            x_label: "consumer".into(),
            y_label: "fuel change with ALS [t/yr]".into(),
            categories: vec![
                "main engine".into(),
                "gensets (assist)".into(),
                "total".into(),
            ],
            groups: vec![BarGroup {
                label: String::new(),
                values: vec![
                    t.engine_fuel_als_t - t.fuel_base_t,
                    t.genset_fuel_t,
                    t.fuel_als_t - t.fuel_base_t,
                ],
                colour: Colour::Palette(2),
            }],
            size: (1100, 700),
        },
        dir,
        "fuel_difference",
    )
}

/// Short label of a binding constraint (MODEL.md §4.3 limit names) for a map cell.
pub(crate) fn short(name: &str) -> &str {
    match name {
        "afr_min" => "AFR",
        "t_exh_max" => "T exh",
        "scavenge_deficit" => "dPs",
        "torque_limit" => "torque",
        "power_limit" => "power",
        "overspeed" => "n max",
        "valve_pressure" => "valve dp",
        "valve_opening" => "valve",
        "pipe_velocity" => "u pipe",
        "bleed_limit" => "beta lim",
        "assist_negative" => "W_as<0",
        "assist_rating" => "W_as max",
        "advance_ratio" => "J",
        "fuel_rack" => "F max",
        "underspeed" => "n min",
        "outside_envelope" => "envelope",
        _ => "fail",
    }
}
