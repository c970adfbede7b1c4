//! Figures of a profile evaluation (MODEL.md §4.4): profile hours, net saving per speed bin,
//! feasibility maps per condition, and the annual fuel with its differences. The saving-per-bin
//! series and the design tag are shared with the optimisation report.

use std::path::Path;

use super::figure::{
    render, render_bars, render_heatmap_with, BarChart, BarGroup, Colour, Draw, Figure, Heatmap,
    MapExtras, Marker, Panel, Series, SeriesStyle, Stroke,
};
use crate::design::{Design, VariableColumns, VARIABLES};
use crate::evaluate::aggregate::totals;
use crate::evaluate::{feasibility_map, BinResult, Evaluation};
use crate::model::blower::AirSupply;
use crate::outdir::atomic::OutputError;
use crate::plant::steady::Limit;
use crate::profile::Profile;
use crate::study::Study;

/// The design in a few words for titles: the air supply and the law (where it has the bleed:
/// "droop law", "hybrid, droop law", "blower") and the variables its law and air supply use, by
/// symbol ([`Variable::brief`](crate::design::Variable::brief)).
pub(crate) fn design_tag(d: &Design) -> String {
    let mut parts = Vec::new();
    match d.air_supply {
        AirSupply::Bleed => parts.push(format!("{} law", d.assist_law.name())),
        AirSupply::Blower => parts.push(d.air_supply.name().to_string()),
        AirSupply::Hybrid => parts.push(format!(
            "{}, {} law",
            d.air_supply.name(),
            d.assist_law.name()
        )),
    }
    parts.extend(
        VARIABLES
            .iter()
            .zip(VariableColumns::of(d).0)
            .filter(|(v, _)| v.used_by(d.assist_law) && v.used_by_supply(d.air_supply))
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

/// Series of the net saving per speed bin of one condition, as `(achieved, off)`: the achieved
/// saving of the ALS-on bins as steps over each bin with `marker` (a bin with the ALS off breaks
/// the steps, so no line crosses an on/off change); and the ALS-off bins at the saving their ALS
/// point would give — a cross where it breaks a limit (a saving that cannot be had), a ring
/// where it saves nothing — for a panel of their own. A failed ALS point is drawn as a cross
/// at 0. Empty series are dropped.
pub(crate) fn saving_series(
    eval: &Evaluation,
    condition: &str,
    prefix: &str,
    colour: Colour,
    marker: Marker,
) -> (Vec<Series>, Vec<Series>) {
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
    let off = out.split_off(
        out.iter()
            .take_while(|s| s.label.ends_with("(achieved)"))
            .count(),
    );
    (out, off)
}

/// The figure of saving per speed bin: the achieved savings (ALS-on bins) above, the ALS-off
/// bins' would-be savings below on their own scale — they cannot be had, and on one axis they
/// would dwarf the achieved steps — both over the same speeds.
pub(crate) fn saving_figure(
    title: String,
    achieved: Vec<Series>,
    off: Vec<Series>,
    speeds: &[f64],
    size: (u32, u32),
) -> Figure {
    let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut sorted = speeds.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    let half = sorted
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        .min(1.0)
        / 2.0;
    let half = if half.is_finite() { half } else { 0.5 };
    let (lo, hi) = (lo - half, hi + half);
    let pad = 0.03 * (hi - lo);
    let x_range = (lo.is_finite() && hi > lo).then_some((lo - pad, hi + pad));
    let panel = |title: &str, series: Vec<Series>| Panel {
        title: title.into(),
        x_label: "ship speed [kn]".into(),
        y_label: "net fuel saving [%]".into(),
        series,
        y_range: None,
        x_range,
    };
    let mut panels = vec![panel("as operated: ALS-on bins (achieved)", achieved)];
    if !off.is_empty() {
        panels.push(panel(
            "ALS-off bins: what the policy's ALS point would save if it ran (not to be had at its β)",
            off,
        ));
    }
    Figure {
        title,
        layout: (panels.len(), 1),
        panels,
        size,
    }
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
    let (mut achieved, mut off) = (Vec::new(), Vec::new());
    for (i, c) in condition_names(eval).iter().enumerate() {
        let (a, o) = saving_series(eval, c, c, Colour::Palette(i), Marker::Circle);
        achieved.extend(a);
        off.extend(o);
    }
    let speeds: Vec<f64> = eval.bins.iter().map(|b| b.speed_kn).collect();
    render(
        &saving_figure(
            format!(
                "Net fuel saving per speed bin ({label} policy)\n{}",
                design_tag(&eval.design)
            ),
            achieved,
            off,
            &speeds,
            (1300, 1000),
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
/// the ALS point is feasible, hatched grey naming the binding constraint where not; one colour
/// scale for every condition, so a colour is the same saving laden and in ballast.
fn feasibility_maps(
    study: &Study,
    prof: &Profile,
    eval: &Evaluation,
    dir: &Path,
) -> Result<(), OutputError> {
    let betas: Vec<f64> = (1..=12).map(|k| 0.025 * k as f64).collect();
    let maps: Vec<(Vec<f64>, Vec<Vec<crate::evaluate::MapCell>>)> = prof
        .conditions
        .iter()
        .map(|pc| {
            let sp: Vec<f64> = pc.bins.iter().map(|b| b.speed_kn).collect();
            let map = feasibility_map(&study.plant, &pc.condition, &eval.design, &sp, &betas);
            (sp, map)
        })
        .collect();
    let savings = maps
        .iter()
        .flat_map(|(_, m)| m.iter().flatten())
        .filter_map(|c| c.net_saving.map(|s| 100.0 * s))
        .filter(|v| v.is_finite());
    let range = savings
        .fold(None, |r: Option<(f64, f64)>, v| {
            Some(r.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
        })
        .filter(|(lo, hi)| hi > lo);
    for (pc, (sp, map)) in prof.conditions.iter().zip(maps) {
        let key: Vec<String> = map
            .iter()
            .flatten()
            .filter_map(|c| c.binding.clone())
            .collect();
        render_heatmap_with(
            &Heatmap {
                title: format!(
                    "{}: net saving over speed × bleed fraction ({} law, {:.0} kW assist)\none colour scale for every condition",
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
            &MapExtras {
                value_range: range,
                label_key: label_key(key.iter()),
                ..MapExtras::default()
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
    let design = design_tag(&eval.design);
    render_bars(
        &BarChart {
            title: format!(
                "Annual fuel: {:.0} t/yr baseline, {:.0} t/yr with ALS (net saving {:.2} %, {label} policy)\n{design}",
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
                "Fuel with ALS minus baseline: {:+.1} t/yr in total ({:+.2} % of {:.0} t/yr)\n{design}",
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
            // One group per consumer (NaN elsewhere: no slot), each in its colour of
            // `fuel_breakdown` (main engine blue, gensets orange, total grey): the genset
            // increase is not drawn like a saving.
            groups: vec![
                BarGroup {
                    label: "main engine (saving)".into(),
                    values: vec![t.engine_fuel_als_t - t.fuel_base_t, f64::NAN, f64::NAN],
                    colour: Colour::Palette(0),
                },
                BarGroup {
                    label: "gensets for the assist (added fuel)".into(),
                    values: vec![f64::NAN, t.genset_fuel_t, f64::NAN],
                    colour: Colour::Palette(1),
                },
                BarGroup {
                    label: "total (net)".into(),
                    values: vec![f64::NAN, f64::NAN, t.fuel_als_t - t.fuel_base_t],
                    colour: Colour::Palette(7),
                },
            ],
            size: (1100, 700),
        },
        dir,
        "fuel_difference",
    )
}

/// The limit of a §4.3 limit name; `None` for "outside_envelope" and anything else.
fn limit_of(name: &str) -> Option<Limit> {
    Limit::ALL.into_iter().find(|l| l.name() == name)
}

/// What a binding constraint (MODEL.md §4.3 limit name) means, in a few words, for the key of
/// a map's cell labels ([`short`]).
pub(crate) fn limit_meaning(name: &str) -> &'static str {
    let Some(limit) = limit_of(name) else {
        return if name == "outside_envelope" {
            "outside the envelope"
        } else {
            "point not solved"
        };
    };
    match limit {
        Limit::AfrMin => "AFR below AFR_min",
        Limit::TExhMax => "T_exh above T_exh,max",
        Limit::ScavengeDeficit => "scavenge pressure too low",
        Limit::TorqueLimit => "engine torque limit",
        Limit::PowerLimit => "engine power limit",
        Limit::Overspeed => "engine above n_max",
        Limit::ValvePressure => "no pressure drop left for the valve",
        Limit::ValveOpening => "valve fully open",
        Limit::PipeVelocity => "pipe velocity too high",
        Limit::BleedLimit => "bleed above β_lim",
        Limit::AssistNegative => "assist would brake",
        Limit::AssistRating => "assist at its rating",
        Limit::Converged => "point not solved",
        Limit::AdvanceRatio => "J outside the B-series",
        Limit::FuelRack => "fuel rack above F_max",
        Limit::Underspeed => "engine below n_min",
        Limit::BlowerPressureRatio => "blower above its pressure ratio",
    }
}

/// One legend line per distinct cell label of these binding limits: `"<label>: <meaning>"`, in
/// order of first appearance.
pub(crate) fn label_key<'a>(limits: impl Iterator<Item = &'a String>) -> Vec<String> {
    let mut key: Vec<String> = Vec::new();
    for l in limits {
        let line = format!("{}: {}", short(l), limit_meaning(l));
        if !key.contains(&line) {
            key.push(line);
        }
    }
    key
}

/// Short label of a binding constraint (MODEL.md §4.3 limit names) for a map cell.
pub(crate) fn short(name: &str) -> &str {
    let Some(limit) = limit_of(name) else {
        return if name == "outside_envelope" {
            "envelope"
        } else {
            "fail"
        };
    };
    match limit {
        Limit::AfrMin => "AFR",
        Limit::TExhMax => "T exh",
        Limit::ScavengeDeficit => "dPs",
        Limit::TorqueLimit => "torque",
        Limit::PowerLimit => "power",
        Limit::Overspeed => "n max",
        Limit::ValvePressure => "valve dp",
        Limit::ValveOpening => "valve",
        Limit::PipeVelocity => "u pipe",
        Limit::BleedLimit => "beta lim",
        Limit::AssistNegative => "W_as<0",
        Limit::AssistRating => "W_as max",
        Limit::Converged => "fail",
        Limit::AdvanceRatio => "J",
        Limit::FuelRack => "F max",
        Limit::Underspeed => "n min",
        Limit::BlowerPressureRatio => "pi bl",
    }
}
