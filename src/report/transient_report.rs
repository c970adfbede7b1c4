//! Figures of transient runs (MODEL.md §4.5) in the manner of the paper's Figs. 12–14 —
//! constant engine speed (mode N) in the upper row, constant ship speed (mode V) in the lower,
//! droop and astatic overlaid. The runs' tables are [`super::transient_table`]'s.

use std::path::Path;

use super::figure::{
    min_span_range, render, Colour, Draw, Figure, Marker, Panel, Series, SeriesStyle, Stroke,
};
use crate::model::assist::AssistLaw;
use crate::model::control::ControlMode;
use crate::outdir::atomic::OutputError;
use crate::params::Plant;
use crate::transient::{Run, TransientLimit};
use crate::units::mps_to_kn;

/// What the figures of a set of runs say about them beyond the runs themselves: the loading
/// condition of each scenario, the design and the plant's limits drawn as bands.
#[derive(Debug, Clone, PartialEq)]
pub struct SetInfo {
    /// `(scenario name, loading condition)` of every run.
    pub conditions: Vec<(String, String)>,
    /// The design in a few words (assist rating, gains), for the titles.
    pub design: String,
    /// Engine speed at MCR n_MCR [1/min] (for the transient speed-deviation band).
    pub n_mcr_rpm: f64,
    /// Maximum transient relative engine-speed deviation |n − n_ref|/n_MCR [-] (MODEL.md §4.5).
    pub dn_max_tr: f64,
    /// Maximum fuel-rack index F_max [-].
    pub f_max: f64,
    /// Assist rating W_as,max \[kW\].
    pub w_as_max_kw: f64,
    /// Blower rating W_bl,max \[kW\] (MODEL.md §7.2).
    pub w_bl_max_kw: f64,
    /// Minimum transient air–fuel ratio [-] (MODEL.md §4.5).
    pub afr_min_tr: f64,
    /// Maximum exhaust receiver temperature T_exh,max [°C].
    pub t_exh_max_c: f64,
    /// Largest transient scavenge-pressure dip ΔP_s,max,tr \[bar\] (MODEL.md §4.5).
    pub dps_max_tr_bar: f64,
    /// Largest steady scavenge-pressure deficit ΔP_s,max \[bar\] (MODEL.md §4.3).
    pub dps_max_bar: f64,
    /// Longest settling time t_settle,max \[s\] (MODEL.md §4.5).
    pub t_settle_max: f64,
}

impl SetInfo {
    /// The limits of `plant` with the given scenario conditions and design description; `plant`
    /// is the one simulated (for an optimum: the study's plant with the optimum applied, so the
    /// assist limit is the optimum's own rating).
    pub fn new(plant: &Plant, conditions: Vec<(String, String)>, design: String) -> Self {
        SetInfo {
            conditions,
            design,
            n_mcr_rpm: 60.0 * plant.engine.n_mcr,
            dn_max_tr: plant.limits.dn_max_tr,
            f_max: plant.engine.f_max,
            w_as_max_kw: plant.assist.w_as_max / 1e3,
            w_bl_max_kw: plant.blower.rating / 1e3,
            afr_min_tr: plant.limits.afr_min_tr,
            t_exh_max_c: plant.limits.t_exh_max - 273.15,
            dps_max_tr_bar: plant.limits.dps_max_tr / 1e5,
            dps_max_bar: plant.limits.dps_max / 1e5,
            t_settle_max: plant.limits.t_settle_max,
        }
    }

    /// The loading condition of scenario `name` ("" if not listed).
    fn condition(&self, name: &str) -> &str {
        self.conditions
            .iter()
            .find(|(n, _)| n == name)
            .map_or("", |(_, c)| c.as_str())
    }
}

/// The study's own design (pipe, assist power and gains) in a few words, for the titles of
/// `simulate`'s transients: they run the study as written (the start design, each scenario's
/// bleed fraction β), not an optimum.
pub fn plant_design_tag(plant: &Plant) -> String {
    let a = &plant.assist;
    format!(
        "study's design: d_p {:.3} m, W_as,max {:.0} kW, K_d {:.3} W/Pa, K_pa {:.3} W/Pa, K_ia {:.3} W/(Pa s)",
        plant.air.diameter,
        a.w_as_max / 1e3,
        a.k_d,
        a.k_pa,
        a.k_ia
    )
}

/// A limit of a quantity, drawn as a band; the name is its symbol in MODEL.md §4.3/§4.5.
#[derive(Debug, Clone, Copy)]
enum Limit {
    /// No limit drawn.
    None,
    /// An upper limit at a fixed value, with its name.
    Upper(f64, &'static str),
    /// A lower limit at a fixed value, with its name.
    Lower(f64, &'static str),
    /// The engine-speed band n_ref(0) ± dn_max_tr·n_MCR (mode N only).
    SpeedBand,
    /// The scavenge-pressure limits below P_ref = P_s(0) \[bar\]: the transient dip
    /// P_ref − ΔP_s,max,tr (§4.5) and the steady deficit P_ref − ΔP_s,max (§4.3, which the
    /// settled pressure must keep).
    Scavenge,
}

/// A set point of a quantity, drawn as a thin dashed line.
#[derive(Debug, Clone, Copy)]
enum SetPoint {
    /// None.
    None,
    /// The engine-speed reference n_ref [1/min] (mode N).
    EngineSpeed,
    /// The initial ship speed (mode V) [kn].
    ShipSpeed,
    /// The settling target P_s,ss of §4.5, drawn as each run's settling band
    /// ([`settling_series`]) [bar].
    SettlingTarget,
}

/// One quantity of a figure panel: label with its unit in brackets, how to get it from a run,
/// its limit (from the limits and the mode's runs) and its set point.
struct Quantity {
    label: &'static str,
    get: fn(&Run) -> Vec<f64>,
    limit: fn(&SetInfo, &[&Run]) -> Limit,
    set_point: SetPoint,
}

impl Quantity {
    /// The unit of the label (`"ship speed [kn]"` → `kn`).
    fn unit(&self) -> &'static str {
        self.label
            .rsplit_once('[')
            .and_then(|(_, u)| u.strip_suffix(']'))
            .unwrap_or("")
    }
}

fn mode_title(mode: ControlMode) -> &'static str {
    match mode {
        ControlMode::EngineSpeed => "constant engine speed (mode N)",
        ControlMode::ShipSpeed => "constant ship speed (mode V)",
    }
}

/// The colour and stroke of a run: its assist law's, or for a blower run the blower's.
fn run_style(r: &Run) -> (usize, Stroke) {
    if r.blower {
        (1, Stroke::Dashed)
    } else {
        law_style(r.spec.law)
    }
}

/// What supplied a run's air, for its legend: the assist law of the bleed, or "blower".
fn run_source(r: &Run) -> &'static str {
    if r.blower {
        "blower"
    } else {
        r.spec.law.name()
    }
}

/// Colour and dash of a law's runs: droop solid blue, astatic dashed red, none dotted grey.
fn law_style(law: AssistLaw) -> (usize, Stroke) {
    match law {
        AssistLaw::Droop => (0, Stroke::Solid),
        AssistLaw::Astatic => (3, Stroke::Dashed),
        AssistLaw::None => (7, Stroke::Dashed),
    }
}

/// A series drawn with the given stroke, no markers.
fn line(label: String, x: &[f64], y: Vec<f64>, colour: usize, stroke: Stroke) -> Series {
    Series {
        label,
        x: x.to_vec(),
        y,
        style: SeriesStyle {
            draw: Draw::Styled(stroke, Marker::None),
            colour: Colour::Palette(colour),
        },
    }
}

/// A reference series (limit or events) in black or grey.
fn reference(label: String, x: Vec<f64>, y: Vec<f64>, draw: Draw, colour: Colour) -> Series {
    Series {
        label,
        x,
        y,
        style: SeriesStyle { draw, colour },
    }
}

/// `(low, high)` of the finite values of the series.
fn data_extent(series: &[Series]) -> Option<(f64, f64)> {
    series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// `v` with its unit (none for `-`).
fn with_unit(v: f64, unit: &str) -> String {
    match unit {
        "-" | "" => level(v),
        u => format!("{} {u}", level(v)),
    }
}

/// Limit series of one panel. A limit farther from the data than the data's own span would
/// flatten the response: it is named, with its value and unit, on the panel title's note line as
/// off scale instead of drawn.
fn limit_series(
    limit: Limit,
    unit: &str,
    runs: &[&Run],
    info: &SetInfo,
    data: &[Series],
    note: &mut Vec<String>,
) -> Vec<Series> {
    let grey = Colour::Palette(7);
    let lines: Vec<(String, Draw, f64, Colour)> = match limit {
        Limit::None => Vec::new(),
        Limit::Upper(v, name) => vec![(
            format!("upper limit {name} = {}", with_unit(v, unit)),
            Draw::UpperLimit,
            v,
            grey,
        )],
        Limit::Lower(v, name) => vec![(
            format!("lower limit {name} = {}", with_unit(v, unit)),
            Draw::LowerLimit,
            v,
            grey,
        )],
        Limit::SpeedBand => match runs.first().and_then(|r| r.series.n_ref.first()) {
            Some(&n0) => {
                let d = info.dn_max_tr * info.n_mcr_rpm;
                let n = 60.0 * n0;
                vec![
                    (
                        format!("n_ref ± {d:.2} 1/min"),
                        Draw::UpperLimit,
                        n + d,
                        grey,
                    ),
                    (String::new(), Draw::LowerLimit, n - d, grey),
                ]
            }
            None => Vec::new(),
        },
        Limit::Scavenge => match runs.first().and_then(|r| r.series.p_s.first()) {
            Some(&p_ref) => {
                let (tr, st) = (
                    p_ref / 1e5 - info.dps_max_tr_bar,
                    p_ref / 1e5 - info.dps_max_bar,
                );
                vec![
                    (
                        format!("lower limit P_ref − ΔP_s,max,tr = {}", with_unit(tr, unit)),
                        Draw::LowerLimit,
                        tr,
                        grey,
                    ),
                    (
                        format!("steady limit P_ref − ΔP_s,max = {}", with_unit(st, unit)),
                        Draw::LowerLimit,
                        st,
                        // Brown: apart from the grey limits and the purple switch-off line.
                        Colour::Palette(5),
                    ),
                ]
            }
            None => Vec::new(),
        },
    };
    let band = matches!(limit, Limit::SpeedBand);
    let Some((lo, hi)) = data_extent(data) else {
        return Vec::new();
    };
    // Limits within the panel's minimum span of the data are drawn (the axis shows them).
    let reach = (hi - lo).max(MIN_SPAN * (0.5 * (lo + hi)).abs());
    let shown = |v: f64| v >= lo - reach && v <= hi + reach;
    // A band (n_ref ± Δn) off scale on both sides is named as such, not as above.
    let band_hidden = band && lines.iter().all(|l| !shown(l.2));
    let mut out = Vec::new();
    for (label, draw, v, colour) in lines {
        if shown(v) {
            out.push(reference(label, vec![0.0], vec![v], draw, colour));
        } else if !label.is_empty() {
            let side = match (band_hidden, v > hi) {
                (true, _) => "above and below",
                (false, true) => "above",
                (false, false) => "below",
            };
            note.push(format!("{label} off scale ({side})"));
        }
    }
    out
}

/// A limit's value printed to four significant digits, without trailing zeros.
fn level(v: f64) -> String {
    super::digits::round4(v)
}

/// The switch-on and switch-off times of the runs, each distinct time once, in order.
fn event_times(runs: &[&Run]) -> (Vec<f64>, Vec<f64>) {
    let mut on: Vec<f64> = runs.iter().map(|r| r.spec.t_on).collect();
    let mut off: Vec<f64> = runs.iter().filter_map(|r| r.spec.t_off).collect();
    for v in [&mut on, &mut off] {
        v.sort_by(f64::total_cmp);
        v.dedup();
    }
    (on, off)
}

/// Times as the title prints them: "20, 320".
fn times_text(v: &[f64]) -> String {
    v.iter()
        .map(|t| format!("{t:.0}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The events of the runs (switch-on and switch-off times), one series per kind. They are the
/// same in every panel of a figure, so the figure's title names them ([`events_text`]) and the
/// panels' legends are left to the responses.
fn events(runs: &[&Run]) -> Vec<Series> {
    let (on, off) = event_times(runs);
    let mut out = vec![reference(
        String::new(),
        on.clone(),
        vec![0.0; on.len()],
        Draw::Events,
        Colour::Rgb(0, 0, 0),
    )];
    if !off.is_empty() {
        out.push(reference(
            String::new(),
            off.clone(),
            vec![0.0; off.len()],
            Draw::Events,
            Colour::Palette(4),
        ));
    }
    out
}

/// What the event lines of [`events`] are, for the figure's title.
fn events_text(runs: &[&Run]) -> String {
    let (on, off) = event_times(runs);
    let mut text = format!("black dashed: ALS switch-on t = {} s", times_text(&on));
    if !off.is_empty() {
        text.push_str(&format!(
            ", purple dashed: ALS switch-off t = {} s",
            times_text(&off)
        ));
    }
    text
}

/// The set-point series of one panel: each distinct set point of the mode's runs (the runs of
/// a hybrid's two sources sail different bins), the first named in the legend, the others
/// drawn in the same style without an entry of their own.
fn set_point(sp: SetPoint, mode: ControlMode, runs: &[&Run]) -> Vec<Series> {
    let mut out: Vec<Series> = Vec::new();
    for r in runs {
        let (label, y): (&str, Vec<f64>) = match (sp, mode) {
            (SetPoint::EngineSpeed, ControlMode::EngineSpeed) => (
                "set point n_ref",
                r.series.n_ref.iter().map(|n| 60.0 * n).collect(),
            ),
            (SetPoint::ShipSpeed, ControlMode::ShipSpeed) => (
                "set point V_ref",
                vec![mps_to_kn(r.spec.speed); r.series.t.len()],
            ),
            _ => return out,
        };
        if out.iter().any(|s| s.y == y && s.x == r.series.t) {
            continue;
        }
        out.push(Series {
            label: if out.is_empty() {
                label.into()
            } else {
                String::new()
            },
            x: r.series.t.clone(),
            y,
            style: SeriesStyle {
                draw: Draw::Styled(Stroke::Dashed, Marker::None),
                colour: Colour::Rgb(90, 90, 90),
            },
        });
    }
    out
}

/// The settling bands of each run of a panel of P_s [bar] (MODEL.md §4.5): ±1 % of the steady
/// state at the window's final set points P_s,ss over each judged window — from t_on to t_off
/// and from t_off to the end for a switch-on-and-off run, from t_on to the end otherwise — in a
/// pale shade of the run's colour, and the deadlines t_on/t_off + t_settle,max as event lines.
/// A window without a settling target draws no band. The series carry no legend entries (the
/// panel's legend would cover the response): `note` gets the line that names them.
fn settling_series(runs: &[&Run], info: &SetInfo, note: &mut Vec<String>) -> Vec<Series> {
    let mut out = Vec::new();
    let mut deadlines: Vec<f64> = Vec::new();
    for r in runs {
        let last = (
            r.spec.t_off.unwrap_or(r.spec.t_on),
            r.spec.t_end,
            &r.figures,
        );
        let first = r
            .switch_on
            .as_ref()
            .zip(r.spec.t_off)
            .map(|(f, t_off)| (r.spec.t_on, t_off, f));
        let (colour, _) = run_style(r);
        for (t0, t1, f) in first.into_iter().chain([last]) {
            let Some(p_ss) = f.P_s_target else {
                continue;
            };
            for band in [1.01, 0.99] {
                out.push(Series {
                    label: String::new(),
                    x: vec![t0, t1],
                    y: vec![band * p_ss / 1e5; 2],
                    style: SeriesStyle {
                        draw: Draw::Styled(Stroke::Dashed, Marker::None),
                        colour: Colour::Palette(colour).pale(),
                    },
                });
            }
            deadlines.push(t0 + info.t_settle_max);
        }
    }
    deadlines.sort_by(f64::total_cmp);
    deadlines.dedup();
    if !deadlines.is_empty() {
        note.push(format!(
            "pale: ±1 % band of P_s,ss; olive: deadline t = {} s",
            deadlines
                .iter()
                .map(|t| format!("{t:.0}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        out.push(reference(
            String::new(),
            deadlines.clone(),
            vec![0.0; deadlines.len()],
            Draw::Events,
            Colour::Palette(8),
        ));
    }
    out
}

/// Smallest value-axis span of a panel, as a fraction of its values' mean (±1 %): the engine
/// speed held by the governor in mode N shows as the near-constant trace it is.
const MIN_SPAN: f64 = 0.02;

/// One panel: the runs of `mode` overlaid, the events, the set point and the limit band; a
/// near-constant quantity on an axis of at least [`MIN_SPAN`].
fn panel(runs: &[&Run], mode: ControlMode, q: &Quantity, info: &SetInfo) -> Panel {
    let mine: Vec<&Run> = runs
        .iter()
        .copied()
        .filter(|r| r.spec.mode == mode)
        .collect();
    let data: Vec<Series> = mine
        .iter()
        .map(|r| {
            let (colour, stroke) = run_style(r);
            line(
                format!("{} ({})", run_source(r), r.spec.name),
                &r.series.t,
                (q.get)(r),
                colour,
                stroke,
            )
        })
        .collect();
    let limit = match (q.limit)(info, &mine) {
        Limit::SpeedBand if mode != ControlMode::EngineSpeed => Limit::None,
        l @ Limit::None
        | l @ Limit::Upper(..)
        | l @ Limit::Lower(..)
        | l @ Limit::SpeedBand
        | l @ Limit::Scavenge => l,
    };
    let mut note = Vec::new();
    let mut series = limit_series(limit, q.unit(), &mine, info, &data, &mut note);
    series.extend(events(&mine));
    if let SetPoint::SettlingTarget = q.set_point {
        series.extend(settling_series(&mine, info, &mut note));
    }
    series.extend(set_point(q.set_point, mode, &mine));
    series.extend(data);
    let title = if note.is_empty() {
        mode_title(mode).to_string()
    } else {
        format!("{}\n{}", mode_title(mode), note.join("\n"))
    };
    Panel {
        title,
        x_label: "time [s]".into(),
        y_label: q.label.into(),
        y_range: min_span_range(&series, MIN_SPAN),
        series,
        x_range: None,
    }
}

/// The title's description of a set: the scenarios' conditions, speeds and bleed fractions (each
/// distinct value once), and the design.
fn set_description(runs: &[&Run], info: &SetInfo) -> String {
    let mut parts: Vec<String> = Vec::new();
    for r in runs {
        // The blower's flow set point is β_bl (MODEL.md §7.2), the bleed's fraction β.
        let p = format!(
            "{} at {:.1} kn, {} {:.3}",
            info.condition(&r.spec.name),
            mps_to_kn(r.spec.speed),
            if r.blower { "β_bl" } else { "β" },
            r.spec.beta
        );
        if !parts.contains(&p) {
            parts.push(p);
        }
    }
    // The design on a line of its own: with two sources (the hybrid) the line would not fit;
    // then each run's verdict on the §4.5 limits, so a failure is read, not guessed.
    let verdicts: Vec<String> = runs.iter().map(|r| verdict(r)).collect();
    format!(
        "{}\n{}\n{}; {}",
        parts.join(" / "),
        info.design,
        events_text(runs),
        verdicts.join("; ")
    )
}

/// A run's verdict on the transient limits (MODEL.md §4.5), over its switch-on window and, for a
/// switch-on-and-off run, its switch-off window: "onoff_v_droop FAILED (settling_time)".
fn verdict(r: &Run) -> String {
    let mut violated: Vec<TransientLimit> = Vec::new();
    for f in r.switch_on.iter().chain([&r.figures]) {
        for &l in &f.violated {
            if !violated.contains(&l) {
                violated.push(l);
            }
        }
    }
    if violated.is_empty() {
        format!("{} passed", r.spec.name)
    } else {
        format!(
            "{} FAILED ({})",
            r.spec.name,
            TransientLimit::names(&violated).join(", ")
        )
    }
}

/// A figure of the quantities (columns) × the control modes present (rows: N above V), with
/// every run of that mode overlaid (droop solid vs astatic dashed).
fn figure(
    runs: &[&Run],
    title: &str,
    quantities: &[Quantity],
    info: &SetInfo,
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
            panels.push(panel(runs, *mode, q, info));
        }
    }
    render(
        &Figure {
            title: format!("{title}: {}", set_description(runs, info)),
            panels,
            layout: (modes.len(), quantities.len()),
            size: (700 * quantities.len() as u32, 540 * modes.len() as u32 + 80),
        },
        dir,
        stem,
    )
}

/// The stem of a set's figures: `<prefix>_<scenario names joined by '-'>`, so that runs of
/// other scenarios written later into the same folder do not replace them; with more than four
/// scenarios, the first two and the count of the others.
pub fn set_stem(runs: &[&Run], prefix: &str) -> String {
    let names: Vec<&str> = runs.iter().map(|r| r.spec.name.as_str()).collect();
    let joined = if names.len() <= 4 {
        names.join("-")
    } else {
        format!("{}-and-{}-more", names[..2].join("-"), names.len() - 2)
    };
    format!("{prefix}_{joined}")
}

/// The four figure kinds of a set: file-name suffix, title and caption.
pub const FIGURE_KINDS: [(&str, &str); 4] = [
    ("speed_airlayer", "Ship speed and air-layer thickness"),
    ("valve_assist", "Bypass valve and turbocharger assist"),
    ("engine", "Engine speed, fuel rack and fuel consumption"),
    (
        "turbocharger",
        "Turbocharger power, scavenge pressure, air–fuel ratio and exhaust temperature",
    ),
];

/// Title of the second figure kind when the dedicated blower supplies the air of every run: the
/// bleed valve stays shut and the assist idle there, so the figure shows the blower instead.
pub const BLOWER_KIND_TITLE: &str = "Blower flow and power";

/// The quantities of the second figure kind for blower runs: the flow it delivers into the pipe
/// and its shaft power against its rating (MODEL.md §7.2).
fn blower_quantities() -> Vec<Quantity> {
    vec![
        Quantity {
            label: "blower flow G_bl [kg/s]",
            get: |r| r.series.g_bp.clone(),
            limit: |_, _| Limit::None,
            set_point: SetPoint::None,
        },
        Quantity {
            label: "blower shaft power W_bl [kW]",
            get: |r| r.series.w_bl.iter().map(|w| w / 1e3).collect(),
            limit: |i, _| Limit::Upper(i.w_bl_max_kw, "W_bl,max"),
            set_point: SetPoint::None,
        },
    ]
}

/// The quantities of each figure kind, in the order of [`FIGURE_KINDS`].
fn quantity_sets() -> [Vec<Quantity>; 4] {
    let none = |_: &SetInfo, _: &[&Run]| Limit::None;
    [
        vec![
            Quantity {
                label: "ship speed [kn]",
                get: |r| r.series.v_s.iter().map(|&v| mps_to_kn(v)).collect(),
                limit: none,
                set_point: SetPoint::ShipSpeed,
            },
            Quantity {
                label: "air-layer thickness [mm]",
                get: |r| r.series.t_a.iter().map(|t| t * 1e3).collect(),
                limit: none,
                set_point: SetPoint::None,
            },
        ],
        vec![
            Quantity {
                label: "valve opening u_v [-]",
                get: |r| r.series.u_v.clone(),
                limit: none,
                set_point: SetPoint::None,
            },
            Quantity {
                label: "ALS air flow G_bp [kg/s]",
                get: |r| r.series.g_bp.clone(),
                limit: none,
                set_point: SetPoint::None,
            },
            Quantity {
                label: "assist power W_as [kW]",
                get: |r| r.series.w_as.iter().map(|w| w / 1e3).collect(),
                limit: |i, _| Limit::Upper(i.w_as_max_kw, "W_as,max"),
                set_point: SetPoint::None,
            },
        ],
        vec![
            Quantity {
                label: "engine speed [1/min]",
                get: |r| r.series.n.iter().map(|n| n * 60.0).collect(),
                limit: |_, _| Limit::SpeedBand,
                set_point: SetPoint::EngineSpeed,
            },
            Quantity {
                label: "fuel rack F_p [-]",
                get: |r| r.series.f_p.clone(),
                limit: |i, _| Limit::Upper(i.f_max, "F_max"),
                set_point: SetPoint::None,
            },
            Quantity {
                label: "main-engine fuel flow [kg/h]",
                get: |r| r.series.g_f.iter().map(|g| g * 3600.0).collect(),
                limit: none,
                set_point: SetPoint::None,
            },
        ],
        vec![
            Quantity {
                label: "turbine power W_T [kW]",
                get: |r| r.series.w_t.iter().map(|w| w / 1e3).collect(),
                limit: none,
                set_point: SetPoint::None,
            },
            Quantity {
                label: "scavenge pressure P_s [bar]",
                get: |r| r.series.p_s.iter().map(|p| p / 1e5).collect(),
                limit: |_, _| Limit::Scavenge,
                set_point: SetPoint::SettlingTarget,
            },
            Quantity {
                label: "air–fuel ratio AFR [-]",
                get: |r| r.series.afr.clone(),
                limit: |i, _| Limit::Lower(i.afr_min_tr, "AFR_min,tr"),
                set_point: SetPoint::None,
            },
            Quantity {
                label: "exhaust temperature T_exh [°C]",
                get: |r| r.series.t_exh.iter().map(|t| t - 273.15).collect(),
                limit: |i, _| Limit::Upper(i.t_exh_max_c, "T_exh,max"),
                set_point: SetPoint::None,
            },
        ],
    ]
}

/// Writes the four figure sets for `runs` under `dir/<stem>_*.{png,svg}` with
/// `stem = set_stem(runs, prefix)`: ship speed and air layer; valve and assist; engine speed,
/// rack and fuel; turbocharger power, scavenge pressure, AFR and exhaust temperature. Returns
/// the stems written with their titles (none for no runs).
pub fn write_figures(
    runs: &[&Run],
    info: &SetInfo,
    prefix: &str,
    dir: &Path,
) -> Result<Vec<(String, String)>, OutputError> {
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    let stem = set_stem(runs, prefix);
    let mut sets = quantity_sets();
    let mut kinds = FIGURE_KINDS;
    if runs.iter().all(|r| r.blower) {
        sets[1] = blower_quantities();
        kinds[1].1 = BLOWER_KIND_TITLE;
    }
    let mut written = Vec::new();
    for ((suffix, title), quantities) in kinds.iter().zip(&sets) {
        let name = format!("{stem}_{suffix}");
        figure(runs, title, quantities, info, dir, &name)?;
        written.push((name, (*title).to_string()));
    }
    Ok(written)
}
