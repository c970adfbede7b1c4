//! Figures of the optimisation report: convergence, design maps per assist law, Pareto fronts
//! (fuel saved vs assist rating and vs capital cost), saving per speed bin, sensitivity tornados,
//! the optimum's transient checks and the price of each binding limit.

use std::path::Path;

use super::digits::round4;
use super::evaluation_figures::{
    condition_names, design_tag, label_key, saving_figure, saving_series, short,
};
use super::exploration::Exploration;
use super::figure::{
    render, render_heatmap_with, render_tornado, Colour, Draw, Figure, Heatmap, MapExtras, MapMark,
    Marker, Series, SeriesStyle, Stroke, Tornado, TornadoRow,
};
use super::supply_section;
use super::transient_report::{write_figures, SetInfo};
use crate::design::{Design, N_VARIABLES, VARIABLES};
use crate::model::assist::AssistLaw;
use crate::model::blower::AirSupply;
use crate::optimise::explore::{objective_label, DesignGrid, Sensitivity};
use crate::optimise::problem::DesignKpis;
use crate::optimise::{search_label, Outcome};
use crate::outdir::atomic::OutputError;
use crate::study::Study;
use crate::transient::Run;

/// Short symbols and units of the design variables, for titles.
const SYMBOLS: [(&str, &str); N_VARIABLES] = [
    ("d_p", "m"),
    ("β_lim", "-"),
    ("W_as,max", "kW"),
    ("K_d", "W/Pa"),
    ("β_bl", "-"),
    ("W_bl,max", "kW"),
];

/// A series of one style.
fn series(label: &str, x: Vec<f64>, y: Vec<f64>, draw: Draw, colour: Colour) -> Series {
    Series {
        label: label.into(),
        x,
        y,
        style: SeriesStyle { draw, colour },
    }
}

/// Colour and marker of an assist law, the same in every figure.
fn law_look(supply: AirSupply, law: AssistLaw) -> (Colour, Marker) {
    match (supply, law) {
        (AirSupply::Blower, _) => (Colour::Palette(1), Marker::Square),
        (AirSupply::Hybrid, AssistLaw::Droop) => (Colour::Palette(4), Marker::Diamond),
        (AirSupply::Hybrid, _) => (Colour::Palette(5), Marker::Ring),
        (AirSupply::Bleed, AssistLaw::Droop) => (Colour::Palette(0), Marker::Circle),
        (AirSupply::Bleed, _) => (Colour::Palette(2), Marker::Triangle),
    }
}

/// The name of a search in the figures: "droop law" in a bleed-only study, the search's label
/// ("bleed/droop", "blower", "hybrid/astatic") where the study compares air supplies.
fn group_name(outcome: &Outcome, supply: AirSupply, law: AssistLaw) -> String {
    if supply_section::compares(outcome) {
        search_label(supply, law)
    } else {
        format!("{} law", law.name())
    }
}

/// A design map's stem part: the law in a bleed-only study ("droop"), else the supply and law
/// ("blower", "hybrid_droop").
fn map_tag(supply: AirSupply, law: AssistLaw) -> String {
    match supply {
        AirSupply::Bleed => law.name().to_string(),
        AirSupply::Blower => supply.name().to_string(),
        AirSupply::Hybrid => format!("{}_{}", supply.name(), law.name()),
    }
}

/// The design's variables as `[d_p, β_lim, W_as,max, K_d]` in display units.
fn display(d: &Design) -> [f64; N_VARIABLES] {
    let v = d.values();
    std::array::from_fn(|i| VARIABLES[i].display(v[i]))
}

/// Writes every figure of the report into `dir`; returns `(stem, caption)` per figure, in the
/// order of the report.
pub(crate) fn figures(
    study: &Study,
    outcome: &Outcome,
    ex: &Exploration,
    dir: &Path,
) -> Result<Vec<(String, String)>, OutputError> {
    let mut list: Vec<(String, String)> = Vec::new();
    list.push(convergence(study, outcome, dir)?);
    list.extend(design_maps(study, outcome, &ex.maps, dir)?);
    list.extend(pareto(outcome, ex, dir)?);
    list.push(saving_vs_speed(outcome, dir)?);
    list.extend(super::uncertainty_figures::cdf_figure(outcome, dir)?);
    list.extend(super::supply_section::saving_by_supply(outcome, dir)?);
    list.extend(tornados(outcome, &ex.sensitivity, dir)?);
    // The runs simulate the optimum's plant: its limits (the assist rating above all) are the
    // ones drawn. One figure set per bin checked (the hybrid's sources sail different bins, each
    // against its own limits and set points).
    let plant = outcome
        .best
        .design
        .apply(&study.plant)
        .map_err(|e| OutputError::InvalidData {
            path: dir.join("optimum_transient"),
            message: format!("the optimum's plant: {e}"),
        })?;
    for set in &ex.transient_sets {
        let runs: Vec<&Run> = set.runs.iter().collect();
        let info = SetInfo::new(
            &plant,
            runs.iter()
                .map(|r| (r.spec.name.clone(), set.condition.clone()))
                .collect(),
            format!(
                "optimum: {}",
                design_tag(&outcome.best.design).replace(", K_d", "; K_d")
            ),
        );
        for (stem, title) in write_figures(&runs, &info, "optimum_transient", dir)? {
            list.push((stem, format!("Optimum's transient check: {title}")));
        }
    }
    if let Some(lp) = &ex.limit_prices {
        list.extend(super::limit_prices_figure::limit_prices_figure(lp, dir)?);
    }
    Ok(list)
}

/// Convergence history per law: best feasible objective against designs evaluated.
fn convergence(
    study: &Study,
    outcome: &Outcome,
    dir: &Path,
) -> Result<(String, String), OutputError> {
    let conv: Vec<Series> = outcome
        .searches
        .iter()
        .map(|s| {
            let (colour, marker) = law_look(s.air_supply, s.law);
            series(
                &group_name(outcome, s.air_supply, s.law),
                s.history.iter().map(|h| h.evaluation as f64).collect(),
                s.history.iter().map(|h| h.best_value).collect(),
                Draw::Styled(Stroke::Solid, marker),
                colour,
            )
        })
        .collect();
    let starts: Vec<String> = outcome
        .searches
        .iter()
        .filter_map(|s| {
            s.history.first().map(|h| {
                format!(
                    "{} {}",
                    group_name(outcome, s.air_supply, s.law),
                    h.evaluation
                )
            })
        })
        .collect();
    let title = format!(
        "Convergence: best feasible design so far (start set → local searches → polish)\neach curve starts once its search's space-filling start set is evaluated ({} designs)",
        starts.join(", ")
    );
    render(
        &Figure::single(
            title,
            "designs evaluated over the profile [-]",
            objective_label(study.optimiser.objective),
            conv,
            (1200, 700),
        ),
        dir,
        "convergence",
    )?;
    Ok((
        "convergence".into(),
        "Convergence history of the searches".into(),
    ))
}

/// The colour scale shared by all maps: the extent of their feasible cells.
fn shared_range(maps: &[DesignGrid]) -> Option<(f64, f64)> {
    let mut it = maps.iter().flat_map(|g| {
        g.values
            .iter()
            .flatten()
            .zip(g.infeasible.iter().flatten())
            .filter(|(v, lim)| v.is_finite() && lim.is_none())
            .map(|(v, _)| *v)
    });
    let first = it.next()?;
    let (lo, hi) = it.fold((first, first), |(lo, hi), v| (lo.min(v), hi.max(v)));
    (hi > lo).then_some((lo, hi))
}

/// Design maps of every law searched: one colour scale, infeasible cells hatched with their
/// binding limit, the law's best design and the start design marked, the fixed variables in the
/// title.
fn design_maps(
    study: &Study,
    outcome: &Outcome,
    maps: &[DesignGrid],
    dir: &Path,
) -> Result<Vec<(String, String)>, OutputError> {
    let range = shared_range(maps);
    let mut list = Vec::new();
    for g in maps {
        let stem = format!(
            "map_{}_{}_{}",
            map_tag(g.supply, g.law),
            VARIABLES[g.x_var].key,
            VARIABLES[g.y_var].key
        );
        let (map, extras) = map_figure(study, outcome, g, range);
        render_heatmap_with(&map, &extras, dir, &stem)?;
        let group = group_name(outcome, g.supply, g.law);
        list.push((
            stem,
            format!(
                "Design map ({group}): {} × {}",
                VARIABLES[g.x_var].label, VARIABLES[g.y_var].label
            ),
        ));
    }
    Ok(list)
}

/// The heat map of design grid `g` on the colour scale `range`: its cells tile the variables'
/// domains (the study's bounds, in display units), so the plotted area is the design space.
pub fn map_figure(
    study: &Study,
    outcome: &Outcome,
    g: &DesignGrid,
    range: Option<(f64, f64)>,
) -> (Heatmap, MapExtras) {
    // The maps are of the nominal quantity (for the robust objective too).
    let ylab = objective_label(study.optimiser.nominal_objective());
    let best = (
        outcome.best.design.air_supply,
        outcome.best.design.assist_law,
    );
    let optimum = (g.supply, g.law) == best;
    let bounds = |v: usize| {
        let b = (VARIABLES[v].space)(&study.design);
        let (lo, hi) = (VARIABLES[v].display(b.min), VARIABLES[v].display(b.max));
        // The centres are rounded display values: the domain holds them whatever the rounding.
        let c = if v == g.x_var { &g.x } else { &g.y };
        let (c0, c1) = (c.first(), c.last());
        Some((c0.map_or(lo, |c| lo.min(*c)), c1.map_or(hi, |c| hi.max(*c))))
    };
    let map = Heatmap {
        title: map_title(outcome, g, optimum),
        x_label: axis_label(VARIABLES[g.x_var].label, g.log_axes.0),
        y_label: axis_label(VARIABLES[g.y_var].label, g.log_axes.1),
        value_label: ylab.into(),
        x: g.x.clone(),
        y: g.y.clone(),
        values: g
            .values
            .iter()
            .zip(&g.infeasible)
            .map(|(r, l)| {
                r.iter()
                    .zip(l)
                    .map(|(v, l)| l.is_none().then_some(*v))
                    .collect()
            })
            .collect(),
        labels: Some(
            g.infeasible
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|l| l.as_deref().map(short).unwrap_or("").to_string())
                        .collect()
                })
                .collect(),
        ),
        missing_label: "ALS runs in no bin: limit named".into(),
        size: (1250, 850),
    };
    let extras = MapExtras {
        value_range: range,
        marks: map_marks(outcome, g, optimum),
        log_axes: g.log_axes,
        label_key: label_key(g.infeasible.iter().flatten().flatten()),
        domain: (bounds(g.x_var), bounds(g.y_var)),
    };
    (map, extras)
}

/// The title of map `g`: its search, the variables held and where, the span of its own cells
/// (the colour scale is shared by every map, so close values look alike) and, on a blower-rating
/// axis, that a rating below its flow set point's power caps the flow (MODEL.md §7.2).
fn map_title(outcome: &Outcome, g: &DesignGrid, optimum: bool) -> String {
    let fixed = g
        .fixed
        .iter()
        .map(|&(v, x)| {
            let unit = match SYMBOLS[v].1 {
                "-" => String::new(),
                u => format!(" {u}"),
            };
            format!("{} = {}{unit}", SYMBOLS[v].0, round4(x))
        })
        .collect::<Vec<_>>()
        .join(", ");
    let group = group_name(outcome, g.supply, g.law);
    let held = if fixed.is_empty() {
        String::new()
    } else {
        let at = if optimum {
            "the optimum"
        } else {
            "the law's best"
        };
        format!("\n{fixed} held at {at}")
    };
    let own = match shared_range(std::slice::from_ref(g)) {
        Some((lo, hi)) => format!(
            "\ncells {}–{} here, on the colour bar of all maps",
            round4(lo),
            round4(hi)
        ),
        None => String::new(),
    };
    let rating_note = if [g.x_var, g.y_var]
        .iter()
        .any(|&v| VARIABLES[v].key == "blower_rating_kw")
    {
        "; a blower rating below its flow's power caps the flow (saturated)"
    } else {
        ""
    };
    // A ★ on an edge of the map that is a bound of its variable's domain says so.
    let bounds: Vec<String> = [g.x_var, g.y_var]
        .iter()
        .filter(|_| optimum)
        .filter_map(|&v| {
            let key = VARIABLES[v].key;
            outcome.bound_active.iter().find_map(|b| {
                let side = b.strip_prefix(key)?.trim();
                let side = side.strip_prefix('(')?.strip_suffix(')')?;
                Some(format!("★ on the {side} bound of {}", SYMBOLS[v].0))
            })
        })
        .collect();
    let bound_note = if bounds.is_empty() {
        String::new()
    } else {
        format!("; {}", bounds.join(", "))
    };
    format!(
        "Design map, {group}{}; steady evaluation{held}{own}{rating_note}{bound_note}",
        if optimum { " (optimum's search)" } else { "" }
    )
}

/// A map axis's label, "(log scale)" added to a logarithmic one (a variable spanning decades).
fn axis_label(label: &str, log: bool) -> String {
    if log {
        format!("{label} (log scale)")
    } else {
        label.to_string()
    }
}

/// The marks of map `g`: the start design (if of the map's law) and the law's best design —
/// for the optimum's law the optimum itself (after the tie-break to the cheapest design of equal
/// saving, so it can differ from the search's best).
fn map_marks(outcome: &Outcome, g: &DesignGrid, optimum: bool) -> Vec<MapMark> {
    let law_best = if optimum {
        Some(outcome.best.design)
    } else {
        outcome
            .searches
            .iter()
            .find(|s| (s.air_supply, s.law) == (g.supply, g.law))
            .and_then(|s| s.best.as_ref())
            .map(|b| b.design)
    };
    let mut marks = Vec::new();
    let st = &outcome.start.design;
    if (st.air_supply, st.assist_law) == (g.supply, g.law) {
        let st = display(&outcome.start.design);
        marks.push(MapMark {
            label: "start design".into(),
            x: st[g.x_var],
            y: st[g.y_var],
            marker: Marker::Diamond,
            colour: Colour::Rgb(255, 255, 255),
        });
    }
    if let Some(b) = law_best {
        let b = display(&b);
        marks.push(MapMark {
            label: if optimum {
                "optimum".into()
            } else {
                format!("best {} design", group_name(outcome, g.supply, g.law))
            },
            x: b[g.x_var],
            y: b[g.y_var],
            marker: Marker::Star,
            colour: Colour::Palette(3),
        });
    }
    marks
}

/// Non-dominated designs of (fuel saved ↑, capital cost ↓), sorted by capital cost.
fn capital_front<'a>(designs: &[&'a DesignKpis]) -> Vec<&'a DesignKpis> {
    let mut front: Vec<&DesignKpis> = designs
        .iter()
        .copied()
        .filter(|d| {
            !designs.iter().any(|o| {
                o.capital_usd <= d.capital_usd
                    && o.fuel_saved_t >= d.fuel_saved_t
                    && (o.capital_usd < d.capital_usd || o.fuel_saved_t > d.fuel_saved_t)
            })
        })
        .collect();
    front.sort_by(|a, b| a.capital_usd.total_cmp(&b.capital_usd));
    front.dedup_by(|a, b| a.capital_usd == b.capital_usd);
    front
}

/// One marker series of evaluated designs per search (supply and law), against `x_of`.
fn law_series(
    outcome: &Outcome,
    groups: &[(AirSupply, AssistLaw)],
    passed: &[&DesignKpis],
    x_of: &dyn Fn(&DesignKpis) -> f64,
) -> Vec<Series> {
    groups
        .iter()
        .map(|&(supply, law)| {
            let (colour, marker) = law_look(supply, law);
            let mine: Vec<&&DesignKpis> = passed
                .iter()
                .filter(|k| (k.design.air_supply, k.design.assist_law) == (supply, law))
                .collect();
            series(
                &format!("evaluated, {}", group_name(outcome, supply, law)),
                mine.iter().map(|k| x_of(k)).collect(),
                mine.iter().map(|k| k.fuel_saved_t).collect(),
                Draw::Styled(Stroke::None, marker),
                colour,
            )
        })
        .collect()
}

/// The evaluated designs that passed (or were not given) their transient checks, those that
/// failed one, and the searches (supply, law) of the passed ones in order of appearance; on the
/// assist-rating axis (`rating_axis`) without the blower's designs, which have no assist.
fn evaluated_groups(
    outcome: &Outcome,
    rating_axis: bool,
) -> (
    Vec<&DesignKpis>,
    Vec<&DesignKpis>,
    Vec<(AirSupply, AssistLaw)>,
) {
    let shown = outcome
        .evaluated
        .iter()
        .filter(|k| !rating_axis || k.design.air_supply.has_bleed());
    let (failed, passed): (Vec<&DesignKpis>, Vec<&DesignKpis>) =
        shown.partition(|k| k.transient.as_ref().is_some_and(|t| !t.passed));
    let mut groups: Vec<(AirSupply, AssistLaw)> = Vec::new();
    for k in &passed {
        let g = (k.design.air_supply, k.design.assist_law);
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    (passed, failed, groups)
}

/// Pareto figures: fuel saved against the assist rating and against the capital cost; laws in
/// colour and marker, transient failures crossed, the start design and (on top) the optimum.
fn pareto(
    outcome: &Outcome,
    ex: &Exploration,
    dir: &Path,
) -> Result<Vec<(String, String)>, OutputError> {
    let rating = |k: &DesignKpis| k.design.assist_rating_w / 1e3;
    let capital = |k: &DesignKpis| k.capital_usd / 1e3;
    let mut list = Vec::new();
    for (stem, x_label, x_of, what) in [
        (
            "pareto",
            "assist rating W_as,max [kW]",
            &rating as &dyn Fn(&DesignKpis) -> f64,
            "assist rating",
        ),
        (
            "pareto_capital",
            "capital cost [kUSD]",
            &capital as &dyn Fn(&DesignKpis) -> f64,
            "capital cost",
        ),
    ] {
        let (passed, failed, groups) = evaluated_groups(outcome, stem == "pareto");
        let mut s = law_series(outcome, &groups, &passed, x_of);
        s.push(series(
            "failed a transient check",
            failed.iter().map(|k| x_of(k)).collect(),
            failed.iter().map(|k| k.fuel_saved_t).collect(),
            Draw::Styled(Stroke::None, Marker::Cross),
            Colour::Rgb(0, 0, 0),
        ));
        if stem == "pareto" {
            s.push(series(
                "rating sweep at the optimum",
                ex.rating_sweep.iter().map(rating).collect(),
                ex.rating_sweep.iter().map(|k| k.fuel_saved_t).collect(),
                Draw::Styled(Stroke::Dashed, Marker::None),
                Colour::Palette(1),
            ));
        }
        let front: Vec<&DesignKpis> = if stem == "pareto" {
            ex.pareto.iter().collect()
        } else {
            capital_front(&passed)
        };
        s.push(series(
            "Pareto front (transient-failed designs excluded)",
            front.iter().map(|k| x_of(k)).collect(),
            front.iter().map(|k| k.fuel_saved_t).collect(),
            Draw::Styled(Stroke::Solid, Marker::None),
            Colour::Rgb(0, 0, 0),
        ));
        s.push(series(
            "start design",
            vec![x_of(&outcome.start)],
            vec![outcome.start.fuel_saved_t],
            Draw::Styled(Stroke::None, Marker::Diamond),
            Colour::Rgb(0, 0, 0),
        ));
        s.push(series(
            "optimum",
            vec![x_of(&outcome.best)],
            vec![outcome.best.fuel_saved_t],
            Draw::Styled(Stroke::None, Marker::Star),
            Colour::Palette(3),
        ));
        render(
            &Figure::single(
                format!(
                    "Fuel saving vs {what}: evaluated designs per search and Pareto front\nthe front joins the designs that pass their transient checks (×: failed one, cannot be had); at 0 t/yr the ALS never runs{}",
                    if stem == "pareto" {
                        "; the blower has no assist and is not shown"
                    } else {
                        ""
                    }
                ),
                x_label,
                "annual fuel saved [t/yr]",
                s,
                (1200, 750),
            ),
            dir,
            stem,
        )?;
        list.push((
            stem.to_string(),
            format!("Pareto front of fuel saving vs {what}"),
        ));
    }
    Ok(list)
}

/// Saving per speed bin, optimum (circles, steps) vs start design (squares).
fn saving_vs_speed(outcome: &Outcome, dir: &Path) -> Result<(String, String), OutputError> {
    let (mut achieved, mut off) = (Vec::new(), Vec::new());
    for (i, c) in condition_names(&outcome.best_eval).iter().enumerate() {
        for (eval, what, marker, shade) in [
            (&outcome.best_eval, "optimum", Marker::Circle, 0),
            (&outcome.start_eval, "start design", Marker::Square, 1),
        ] {
            let (a, o) = saving_series(
                eval,
                c,
                &format!("{c}, {what}"),
                Colour::Palette(2 * i + shade),
                marker,
            );
            achieved.extend(a);
            off.extend(o);
        }
    }
    let speeds: Vec<f64> = outcome.best_eval.bins.iter().map(|b| b.speed_kn).collect();
    render(
        &saving_figure(
            "Net fuel saving per speed bin: optimum vs start design".into(),
            achieved,
            off,
            &speeds,
            (1300, 1050),
        ),
        dir,
        "saving_vs_speed",
    )?;
    Ok((
        "saving_vs_speed".into(),
        "Saving vs speed: optimum vs start design (steps over ALS-on bins; off bins marked by why)"
            .into(),
    ))
}

/// A sensitivity row's label: name, study value and unit, step.
fn sens_label(s: &Sensitivity) -> String {
    let unit = if s.unit == "-" {
        String::new()
    } else {
        format!(" {}", s.unit)
    };
    format!(
        "{} = {}{unit} ({})",
        s.parameter,
        round4(s.base_value),
        s.step_text()
    )
}

/// The notes a tornado needs to be read right, as a line under its title: parameters whose bars
/// are identical (they enter the model only as a product, as DR_max and A_cov do in the drag
/// reduction DR_max · A_cov/S of MODEL.md §1.2), and parameters that lower the saving both ways
/// (the saving is a staircase over the bins, §4.4: a step that switches a bin's ALS off loses
/// that bin's saving whichever way the parameter moves).
fn tornado_notes(rows: &[TornadoRow]) -> String {
    // The parameter's symbol: the last word of its name (`max. friction reduction DR_max`).
    let name = |r: &TornadoRow| {
        let full = r.label.split(" = ").next().unwrap_or(&r.label);
        full.rsplit(' ').next().unwrap_or(full).to_string()
    };
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12);
    let mut notes = Vec::new();
    let mut paired: Vec<usize> = Vec::new();
    for (i, a) in rows.iter().enumerate() {
        if paired.contains(&i) || !(a.low != 0.0 || a.high != 0.0) {
            continue;
        }
        let twins: Vec<usize> = (i + 1..rows.len())
            .filter(|&j| same(a.low, rows[j].low) && same(a.high, rows[j].high))
            .collect();
        if !twins.is_empty() {
            let mut names = vec![name(a)];
            names.extend(twins.iter().map(|&j| name(&rows[j])));
            paired.extend(twins);
            let joined = names.join(" and ");
            // Which product: the drag reduction's, or the NPV's fuel value.
            let product = if joined.contains("DR") {
                " (DR_max · A_cov/S)"
            } else if joined.contains("hours") || joined.contains("price") {
                " (the fuel saved per year times its price)"
            } else {
                ""
            };
            notes.push(format!(
                "{joined} give identical bars: they enter the model only as a product{product}"
            ));
        }
    }
    let both: Vec<String> = rows
        .iter()
        .filter(|r| r.low < 0.0 && r.high < 0.0)
        .map(name)
        .collect();
    if !both.is_empty() {
        notes.push(format!(
            "{} lower{} the saving both ways: the optimum sits on an edge of the on/off staircase of the bins, where a step either way can switch a bin's ALS off",
            both.join(", "),
            if both.len() == 1 { "s" } else { "" }
        ));
    }
    notes.join("; ")
}

/// Tornados of the optimum's fuel saved (parameters that can move it) and NPV.
fn tornados(
    outcome: &Outcome,
    sens: &[Sensitivity],
    dir: &Path,
) -> Result<Vec<(String, String)>, OutputError> {
    let base = outcome.best.fuel_saved_t;
    let npv = outcome.best.npv_usd;
    let fuel_rows: Vec<TornadoRow> = sens
        .iter()
        .filter(|s| s.moves_fuel)
        .map(|s| TornadoRow {
            label: match s.both_ways(base) {
                Some(why) => format!("{} — {why}", sens_label(s)),
                None => sens_label(s),
            },
            low: s.fuel_saved_low_t - base,
            high: s.fuel_saved_high_t - base,
        })
        .collect();
    let npv_rows: Vec<TornadoRow> = sens
        .iter()
        .map(|s| TornadoRow {
            label: sens_label(s),
            low: (s.npv_low_usd - npv) / 1e3,
            high: (s.npv_high_usd - npv) / 1e3,
        })
        .collect();
    let mut list = Vec::new();
    for (stem, title, label, rows, caption) in [
        (
            "sensitivity",
            format!("Sensitivity of the optimum's fuel saving ({base:.1} t/yr); the fuel price moves only the NPV"),
            "change of annual fuel saved [t/yr]",
            fuel_rows,
            "Sensitivity (tornado) of the optimum's saving",
        ),
        (
            "sensitivity_npv",
            format!("Sensitivity of the optimum's NPV ({:.0} kUSD)", npv / 1e3),
            "change of net present value [kUSD]",
            npv_rows,
            "Sensitivity (tornado) of the optimum's NPV",
        ),
    ] {
        if rows.is_empty() {
            continue;
        }
        let notes = tornado_notes(&rows);
        let title = if notes.is_empty() {
            title
        } else {
            format!("{title}\n{notes}")
        };
        render_tornado(
            &Tornado {
                title,
                value_label: label.into(),
                rows,
                low_label: "parameter lowered".into(),
                high_label: "parameter raised".into(),
                size: (1300, 800),
            },
            dir,
            stem,
        )?;
        list.push((stem.to_string(), caption.to_string()));
    }
    Ok(list)
}
