//! The limit-price figure (`limit_prices`): the annual fuel gained by relaxing each limit that
//! may bind at the optimum by 10 % ([`crate::optimise::limit_prices`]).

use std::path::Path;

use super::evaluation_figures::limit_meaning;
use super::figure::{render_bars, BarChart, BarGroup, Colour};
use crate::optimise::limit_prices::{LimitPrice, LimitPrices};
use crate::outdir::atomic::OutputError;

/// The short label of a limit-price row: the limit and, for a transient limit, its first run.
fn limit_label(p: &LimitPrice) -> String {
    // A steady limit in words (the table gives its output name), a transient one by name.
    let name = match p.limit.as_str() {
        "valve_pressure_proxy_injector_area" => "injector area (valve_pressure)".to_string(),
        other if p.kind == "transient" => other.to_string(),
        other => limit_meaning(other).to_string(),
    };
    // The bar carries the value; a transient limit names its run, a steady one nothing more.
    let first = p.location.split("; ").next().unwrap_or_default();
    match first.split(", ").nth(1) {
        Some(run) if p.kind == "transient" => {
            format!("{name} ({})", run.split(':').next().unwrap_or(run))
        }
        _ => name.to_string(),
    }
}

/// Bar chart of the fuel gained by relaxing each limit that may bind by 10 % (relaxable ones
/// only); `None` when none is.
pub fn limit_prices_figure(
    lp: &LimitPrices,
    dir: &Path,
) -> Result<Option<(String, String)>, OutputError> {
    let rows: Vec<_> = lp
        .prices
        .iter()
        .filter(|p| p.relaxed_to.is_some())
        .collect();
    if rows.is_empty() {
        return Ok(None);
    }
    render_bars(
        &BarChart {
            title: format!(
                "Price of each limit that may bind: fuel gained by relaxing it by 10 % (optimum {:.1} t/yr)\nsteady limits within 10 % of binding, the tightest transient limit and those that rejected a better design;\na 0 bar: relaxing that limit gains nothing (another limit holds the optimum)",
                lp.reference_fuel_saved_t_per_yr
            ),
            x_label: "limit relaxed by 10 % (where it binds)".into(),
            y_label: "annual fuel gained [t/yr]".into(),
            categories: rows.iter().map(|p| limit_label(p)).collect(),
            groups: vec![BarGroup {
                label: String::new(),
                values: rows.iter().map(|p| p.fuel_gain_t_per_yr).collect(),
                colour: Colour::Palette(2),
            }],
            size: (1100, 700),
        },
        dir,
        "limit_prices",
    )?;
    Ok(Some((
        "limit_prices".into(),
        "Price of each limit within 10 % of binding: annual fuel gained if it is relaxed by 10 %"
            .into(),
    )))
}
