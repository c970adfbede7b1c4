//! The distribution figure of the report under uncertainty (MODEL.md §7.4): the empirical
//! cumulative distribution of the annual fuel saved and of the NPV over the uncertain samples,
//! one panel each, for the optimum and — under the robust objective — the nominal optimum on
//! the same samples.

use std::path::Path;

use super::figure::{render, Colour, Draw, Figure, Marker, Panel, Series, SeriesStyle, Stroke};
use crate::optimise::robust::Assessed;
use crate::optimise::Outcome;
use crate::outdir::atomic::OutputError;

/// The empirical distribution function of `values` as a staircase: each sorted value x_(i)
/// rises from i/n to (i + 1)/n.
fn staircase(values: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    let mut x = Vec::with_capacity(2 * v.len());
    let mut y = Vec::with_capacity(2 * v.len());
    for (i, &xi) in v.iter().enumerate() {
        x.extend([xi, xi]);
        y.extend([i as f64 / n, (i + 1) as f64 / n]);
    }
    (x, y)
}

/// The series of one design's values, solid (the reported optimum) or dashed.
fn cdf_series(label: &str, values: &[f64], colour: usize, solid: bool) -> Series {
    let (x, y) = staircase(values);
    Series {
        label: label.to_string(),
        x,
        y,
        style: SeriesStyle {
            draw: Draw::Styled(
                if solid { Stroke::Solid } else { Stroke::Dashed },
                Marker::None,
            ),
            colour: Colour::Palette(colour),
        },
    }
}

/// Writes `uncertainty_cdf` into `dir`; returns its `(stem, caption)`, nothing without
/// `[uncertainty]`.
pub fn cdf_figure(outcome: &Outcome, dir: &Path) -> Result<Vec<(String, String)>, OutputError> {
    let Some(a) = &outcome.uncertainty else {
        return Ok(Vec::new());
    };
    let mut designs: Vec<(&str, &Assessed)> = Vec::new();
    match &a.nominal_optimum {
        Some(n) => {
            designs.push(("robust optimum", &a.optimum));
            designs.push(("nominal optimum", n));
        }
        None => designs.push(("optimum", &a.optimum)),
    }
    let panel = |title: &str,
                 x_label: &str,
                 pick: fn(&crate::optimise::robust::SampleOutcome) -> f64,
                 nominal: f64| {
        let mut series: Vec<Series> = designs
            .iter()
            .enumerate()
            .map(|(k, (label, d))| {
                let v: Vec<f64> = d.distribution.outcomes.iter().map(pick).collect();
                cdf_series(label, &v, k, k == 0)
            })
            .collect();
        // Where the nominal inputs put the optimum: the point value the distribution replaces.
        series.push(Series {
            label: format!("{} at the nominal inputs", designs[0].0),
            x: vec![nominal],
            y: vec![0.0],
            style: SeriesStyle {
                draw: Draw::Events,
                colour: Colour::Rgb(90, 90, 90),
            },
        });
        Panel {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: "probability of a smaller value [-]".to_string(),
            series,
            y_range: Some((0.0, 1.0)),
            x_range: None,
        }
    };
    let best = &outcome.best;
    let fig = Figure {
        title: format!(
            "Distribution of the {} over {} uncertain samples\nuncertain: {} (the same samples for every design)",
            designs
                .iter()
                .map(|(l, _)| *l)
                .collect::<Vec<_>>()
                .join(" and the "),
            a.samples.samples.len(),
            a.samples.names.join(", ")
        ),
        panels: vec![
            panel(
                "annual fuel saved",
                "fuel saved [t/yr]",
                |o| o.fuel_saved_t,
                best.fuel_saved_t,
            ),
            panel(
                "net present value",
                "NPV [kUSD]",
                |o| o.npv_usd / 1e3,
                best.npv_usd / 1e3,
            ),
        ],
        layout: (1, 2),
        size: (1500, 700),
    };
    render(&fig, dir, "uncertainty_cdf")?;
    Ok(vec![(
        "uncertainty_cdf".into(),
        "Cumulative distribution of the annual fuel saved and the NPV over the uncertain samples"
            .into(),
    )])
}
