//! The reports' "Ship and resistance" section: per loading condition the resistance method the
//! plant uses (MODEL.md §7.1: the P19 cubic only for the regression method), its sea margin and
//! the margins of the profile's bins, and every particular outside the method's statistical
//! data ("outside the method's data", §7.1).

use serde::Serialize;

use crate::model::resistance::Method;
use crate::params::LoadingCondition;
use crate::profile::{Profile, ProfileCondition};
use crate::study::Study;

/// The method of `c` as the plant uses it, in words.
fn method_text(c: &LoadingCondition) -> String {
    match &c.method {
        Method::Regression => "regression (§1.4.1, its P19 cubic)".to_string(),
        Method::HoltropMennen { hull, .. } => {
            format!("Holtrop–Mennen {} at each speed", hull.variant.name())
        }
        Method::Table { speeds, .. } => {
            format!("table of {} speeds, monotone cubic Hermite", speeds.len())
        }
    }
}

/// Lowest and highest sea margin of the bins of `pc` [-].
fn bin_margins(pc: &ProfileCondition) -> (f64, f64) {
    let m = pc.bins.iter().map(|b| b.resistance_margin);
    (
        m.clone().fold(f64::INFINITY, f64::min),
        m.fold(f64::NEG_INFINITY, f64::max),
    )
}

/// A margin range as percentages (`0 %`, `10–15 %`).
fn margin_text(lo: f64, hi: f64) -> String {
    if lo == hi {
        format!("{:.0} %", 100.0 * lo)
    } else {
        format!("{:.0}–{:.0} %", 100.0 * lo, 100.0 * hi)
    }
}

/// The section in Markdown: one table row per study condition, the sea margins of the profile's
/// bins, then the study's warnings ([`Study::warnings`]) under "Outside the method's data".
pub fn ship_md(study: &Study, profile: &Profile) -> String {
    let mut m = String::from(
        "\n## Ship and resistance\n\nThe resistance each condition's steady points use, R_t = (1 + m_sea) R_calm (MODEL.md §7.1); a bin's margin replaces its condition's.\n\n| condition | method | sea margin |\n|---|---|---|\n",
    );
    for c in &study.plant.conditions {
        m.push_str(&format!(
            "| {} | {} | {} |\n",
            c.name,
            method_text(c),
            margin_text(c.sea_margin, c.sea_margin)
        ));
    }
    let bins: Vec<String> = profile
        .conditions
        .iter()
        .map(|pc| {
            let (lo, hi) = bin_margins(pc);
            format!("{} {}", pc.name, margin_text(lo, hi))
        })
        .collect();
    m.push_str(&format!(
        "\nSea margins of the profile's bins: {}.\n\nOutside the method's data: ",
        bins.join(", ")
    ));
    let warnings = study.warnings();
    if warnings.is_empty() {
        m.push_str("none.\n\n");
    } else {
        m.push_str(&format!("{}.\n\n", warnings.join("; ")));
    }
    m
}

/// The section as JSON (`summary.json` `resistance`, [`ship_json`]).
#[derive(Debug, Serialize)]
pub struct ShipJson<'a> {
    conditions: Vec<ConditionJson<'a>>,
    warnings: Vec<String>,
}

/// One condition of [`ShipJson`]: its method, sea margin and particulars outside the method's
/// data.
#[derive(Debug, Serialize)]
struct ConditionJson<'a> {
    condition: &'a str,
    method: &'static str,
    sea_margin_frac: f64,
    outside_method_data: Vec<OutsideJson>,
}

/// A particular outside the method's data, with the data's range.
#[derive(Debug, Serialize)]
struct OutsideJson {
    particular: &'static str,
    value: f64,
    data_min: f64,
    data_max: f64,
}

/// The section as JSON (`summary.json` `resistance`): per condition its method, sea margin
/// [-] and the particulars outside the method's data.
pub fn ship_json(study: &Study) -> ShipJson<'_> {
    let conditions = study
        .plant
        .conditions
        .iter()
        .map(|c| ConditionJson {
            condition: &c.name,
            method: c.method.name(),
            sea_margin_frac: c.sea_margin,
            outside_method_data: crate::model::hull::outside_method_data(c)
                .iter()
                .map(|o| OutsideJson {
                    particular: o.particular,
                    value: o.value,
                    data_min: o.range.0,
                    data_max: o.range.1,
                })
                .collect(),
        })
        .collect();
    ShipJson {
        conditions,
        warnings: study.warnings(),
    }
}
