//! The comparison of the air supplies in the optimisation report (MODEL.md §7.2, §7.3): per
//! supply its best design, fuel saved, capital, NPV and hours on; per bin which source runs and
//! why; the verdict's sentence naming the best supply and its lead; the figure of the saving per
//! speed bin of each supply's optimum. A study with one supply (bleed only) gets none of it.

use std::path::Path;

use serde::Serialize;

use super::evaluation_figures::{condition_names, design_tag, saving_figure, saving_series};
use super::figure::{render, Colour, Figure, Marker, Panel, Series};
use crate::design::Design;
use crate::evaluate::BinResult;
use crate::model::blower::AirSupply;
use crate::optimise::{Outcome, SupplyBest, TIE_TOLERANCE};
use crate::outdir::atomic::OutputError;
use crate::plant::steady::{Limit, SteadyError, SteadyPoint};
use crate::study::{Objective as Goal, OptimiserSettings};

/// Whether the report compares supplies: the study searched more than one.
pub fn compares(outcome: &Outcome) -> bool {
    outcome.supplies.len() > 1
}

/// The supplies, the optimum's first (it won, after the capital tie-break among designs within
/// the tie tolerance of the best), then the others by their objective (the earlier in the
/// study's order on ties).
fn ranked(outcome: &Outcome, goal: Goal) -> Vec<&SupplyBest> {
    let won = outcome.best.design.air_supply;
    let mut r: Vec<&SupplyBest> = outcome.supplies.iter().collect();
    r.sort_by(|a, b| {
        (b.supply == won)
            .cmp(&(a.supply == won))
            .then(b.best.objective(goal).total_cmp(&a.best.objective(goal)))
    });
    r
}

/// A value of the objective with its unit: "100.0 t/yr", "-642,182 USD", or for the robust
/// objective its quantity's unit and quantile: "91.3 t/yr at P10".
fn objective_text(o: &OptimiserSettings, v: f64) -> String {
    let text = match o.nominal_objective() {
        Goal::NetPresentValue => format!("{} USD", thousands(v)),
        Goal::FuelSaving | Goal::Robust => format!("{v:.1} t/yr"),
    };
    if o.objective == Goal::Robust {
        format!("{text} at P{:.0}", 100.0 * o.quantile)
    } else {
        text
    }
}

/// `x` rounded to a whole number with thousands separators.
fn thousands(x: f64) -> String {
    super::bins_section::group_thousands(&format!("{x:.0}"))
}

/// The verdict's sentence on the supplies: which is best and by how much it beats each other
/// one on the objective; `None` with one supply.
pub fn verdict_sentence(outcome: &Outcome, o: &OptimiserSettings) -> Option<String> {
    if !compares(outcome) {
        return None;
    }
    let goal = o.objective;
    let r = ranked(outcome, goal);
    let best = r[0];
    let lead = best.best.objective(goal);
    let (level, behind): (Vec<&&SupplyBest>, Vec<&&SupplyBest>) = r[1..]
        .iter()
        .partition(|other| (lead - other.best.objective(goal)).abs() <= TIE_TOLERANCE * lead.abs());
    let behind: Vec<String> = behind
        .iter()
        .map(|other| {
            format!(
                "the {} by {} ({})",
                other.supply,
                objective_text(o, lead - other.best.objective(goal)),
                objective_text(o, other.best.objective(goal))
            )
        })
        .collect();
    let level: Vec<String> = level
        .iter()
        .map(|other| {
            format!(
                "level with the {} within {:.2} % ({}) at {} USD less capital",
                other.supply,
                100.0 * TIE_TOLERANCE,
                objective_text(o, other.best.objective(goal)),
                thousands(other.best.capital_usd - best.best.capital_usd)
            )
        })
        .collect();
    let mut text = format!(
        "Of the air supplies the {} is best ({})",
        best.supply,
        objective_text(o, lead)
    );
    if !level.is_empty() {
        text.push_str(&format!(", {}", level.join(" and ")));
    }
    if !behind.is_empty() {
        text.push_str(&format!(", ahead of {}", behind.join(" and ")));
    }
    text.push('.');
    Some(text)
}

/// One line per supply for the terminal and the markdown list: design, fuel saved, capital, NPV,
/// hours on.
pub fn supply_lines(outcome: &Outcome) -> Vec<String> {
    outcome
        .supplies
        .iter()
        .map(|s| {
            let k = &s.best;
            format!(
                "{}: {} — {:.1} t/yr ({:.3} %), capital {:.0} USD, NPV {:.0} USD, ALS on {:.0} h/yr",
                s.supply,
                design_text(s),
                k.fuel_saved_t,
                100.0 * k.net_saving,
                k.capital_usd,
                k.npv_usd,
                k.als_on_hours
            )
        })
        .collect()
}

/// A supply's best design in words: the law where it has the assist, then its variables.
fn design_text(s: &SupplyBest) -> String {
    let d = &s.best.design;
    if s.supply.has_bleed() {
        format!("{} law, {}", d.assist_law.name(), d.variables_text())
    } else {
        d.variables_text()
    }
}

/// Why a source of a bin runs or not, in words: "saves 3.21 %", "valve_pressure", "saves no
/// fuel", "not solved".
fn why(point: Option<&Result<SteadyPoint, SteadyError>>) -> String {
    match point {
        Some(Ok(p)) if !p.violated.is_empty() => Limit::names(&p.violated).join(", "),
        Some(Ok(p)) if p.net_saving <= 0.0 => "saves no fuel".into(),
        Some(Ok(p)) => format!("saves {:.2} %", 100.0 * p.net_saving),
        Some(Err(_)) => "not solved".into(),
        None => "no ALS air".into(),
    }
}

/// Which source runs in `b` and why, for the supply `supply`'s optimum.
pub fn bin_source_text(supply: AirSupply, b: &BinResult) -> String {
    if b.is_outside_envelope() {
        return "outside the engine envelope".into();
    }
    let this = why(b.als.as_ref());
    let lead = if b.als_on {
        format!("{} on, {this}", b.source)
    } else {
        format!("off: {this}")
    };
    match (&b.other, supply) {
        (Some(o), AirSupply::Hybrid) => format!("{lead}; {}: {}", o.source, why(Some(&o.point))),
        _ => lead,
    }
}

/// The markdown section: the comparison table and, per bin, which source runs and why.
pub fn supplies_md(outcome: &Outcome, o: &OptimiserSettings) -> String {
    if !compares(outcome) {
        return String::new();
    }
    let mut m = String::from(
        "\n## Air supplies compared\n\nThe best design of each air supply (MODEL.md §7.2, §7.3), each from its own searches; the hybrid fits both sources on one pipe and runs, per bin, the feasible one that saves more.\n\n| air supply | best design | fuel saved [t/yr] | net saving [%] | capital [USD] | NPV [USD] | ALS on [h/yr] |\n|---|---|---|---|---|---|---|\n",
    );
    for s in &outcome.supplies {
        let k = &s.best;
        m.push_str(&format!(
            "| {} | {} | {:.1} | {:.3} | {} | {} | {:.0} |\n",
            s.supply,
            design_text(s),
            k.fuel_saved_t,
            100.0 * k.net_saving,
            thousands(k.capital_usd),
            thousands(k.npv_usd),
            k.als_on_hours
        ));
    }
    if let Some(v) = verdict_sentence(outcome, o) {
        m.push_str(&format!("\n{v}\n"));
    }
    m.push_str("\nPer bin, which source runs at each supply's optimum and why (the limit an ALS point breaks, or its saving):\n\n| condition | speed [kn] | hours [h/yr] |");
    for s in &outcome.supplies {
        m.push_str(&format!(" {} |", s.supply));
    }
    m.push_str("\n|---|---|---|");
    m.push_str(&"---|".repeat(outcome.supplies.len()));
    m.push('\n');
    let first = &outcome.supplies[0].eval;
    for (i, b) in first.bins.iter().enumerate() {
        m.push_str(&format!(
            "| {} | {:.1} | {:.0} |",
            b.condition, b.speed_kn, b.hours
        ));
        for s in &outcome.supplies {
            let text = s
                .eval
                .bins
                .get(i)
                .map_or(String::new(), |b| bin_source_text(s.supply, b));
            m.push_str(&format!(" {text} |"));
        }
        m.push('\n');
    }
    m
}

/// The comparison for summary.json (`air_supplies`, [`supplies_json`]): one object per
/// supply, the best supply and the verdict's sentence.
#[derive(Debug, Serialize)]
pub struct SuppliesJson<'a> {
    supplies: Vec<SupplyJson<'a>>,
    best: &'static str,
    verdict: Option<String>,
}

/// One supply's best design and its figures, with its per-bin sources.
#[derive(Debug, Serialize)]
struct SupplyJson<'a> {
    air_supply: &'static str,
    design: &'a Design,
    fuel_saved_t_per_yr: f64,
    net_saving_frac: f64,
    capital_usd: f64,
    npv_usd: f64,
    als_on_h_per_yr: f64,
    bins: Vec<SupplyBinJson<'a>>,
}

/// Which source runs in one bin of a supply's best design (`null` when the ALS is off), and
/// why.
#[derive(Debug, Serialize)]
struct SupplyBinJson<'a> {
    condition: &'a str,
    #[serde(rename = "V_kn")]
    v_kn: f64,
    als_on: bool,
    source: Option<&'static str>,
    why: String,
}

/// The comparison for summary.json: one object per supply, with its per-bin sources; `None`
/// when the study searched one supply.
pub fn supplies_json<'a>(outcome: &'a Outcome, o: &OptimiserSettings) -> Option<SuppliesJson<'a>> {
    if !compares(outcome) {
        return None;
    }
    let supplies = outcome
        .supplies
        .iter()
        .map(|s| {
            let k = &s.best;
            SupplyJson {
                air_supply: s.supply.name(),
                design: &k.design,
                fuel_saved_t_per_yr: k.fuel_saved_t,
                net_saving_frac: k.net_saving,
                capital_usd: k.capital_usd,
                npv_usd: k.npv_usd,
                als_on_h_per_yr: k.als_on_hours,
                bins: s
                    .eval
                    .bins
                    .iter()
                    .map(|b| SupplyBinJson {
                        condition: &b.condition,
                        v_kn: b.speed_kn,
                        als_on: b.als_on,
                        source: b.als_on.then(|| b.source.name()),
                        why: bin_source_text(s.supply, b),
                    })
                    .collect(),
            }
        })
        .collect();
    Some(SuppliesJson {
        supplies,
        best: ranked(outcome, o.objective)[0].supply.name(),
        verdict: verdict_sentence(outcome, o),
    })
}

/// The figure `saving_by_supply`: the net saving per speed bin of each supply's optimum, one
/// panel per condition (steps over the ALS-on bins; why a bin is off is the per-bin table's); `None` with one
/// supply.
pub fn saving_by_supply(
    outcome: &Outcome,
    dir: &Path,
) -> Result<Option<(String, String)>, OutputError> {
    if !compares(outcome) {
        return Ok(None);
    }
    let markers = [Marker::Square, Marker::Circle, Marker::Triangle];
    let speeds: Vec<f64> = outcome.best_eval.bins.iter().map(|b| b.speed_kn).collect();
    let names = condition_names(&outcome.best_eval);
    let panels: Vec<Panel> = names
        .iter()
        .map(|c| {
            let achieved: Vec<Series> = outcome
                .supplies
                .iter()
                .enumerate()
                .flat_map(|(j, s)| {
                    let (a, _) = saving_series(
                        &s.eval,
                        c,
                        &format!("{} optimum", s.supply),
                        Colour::Palette(j),
                        markers[j % markers.len()],
                    );
                    a
                })
                .collect();
            let mut panel = saving_figure(String::new(), achieved, Vec::new(), &speeds, (0, 0))
                .panels
                .remove(0);
            panel.title = format!("{c}: net fuel saving of the ALS-on bins");
            panel
        })
        .collect();
    // Each curve is a different design, sized for the whole profile: say which, so that a
    // crossing (one supply's optimum better in some bins, another's in others) is read as such.
    let designs: Vec<String> = outcome
        .supplies
        .iter()
        .map(|s| {
            // The tag names the blower and the hybrid itself, not the bleed.
            let tag = design_tag(&s.best.design);
            if tag.starts_with(s.supply.name()) {
                tag
            } else {
                format!("{}: {tag}", s.supply)
            }
        })
        .collect();
    render(
        &Figure {
            title: format!(
                "Net fuel saving per speed bin at each air supply's optimum\neach curve is its supply's own optimum, sized for the whole profile (so the curves may cross):\n{}",
                designs.join("\n")
            ),
            layout: (panels.len().max(1), 1),
            panels,
            size: (1300, 500 * names.len().max(1) as u32 + 100 + 30 * designs.len() as u32),
        },
        dir,
        "saving_by_supply",
    )?;
    Ok(Some((
        "saving_by_supply".into(),
        "Saving vs speed at the optimum of each air supply, one panel per condition (steps over the ALS-on bins; where the hybrid runs one source its step lies on that source's; why a bin is off: the per-bin table)".into(),
    )))
}
