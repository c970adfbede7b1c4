//! The sweep's figure (`robust.png`, `robust.svg`): per design, the annual fuel saved under input
//! uncertainty — P10, mean and P90, joined by a line per design — against its capital cost, with
//! the robust design starred and designs that fail their transient checks crossed. A function of the per-design view alone, so
//! a merged sweep draws the same figure as an unsharded one.

use std::path::Path;

use super::robust::{robust, DesignView};
use crate::outdir::OutputError;
use crate::report::figure::{self, Colour, Draw, Figure, Marker, Series, SeriesStyle, Stroke};

/// Most designs drawn: beyond it the figure shows those of the largest P10 saving (and says so in
/// its title), so that a sweep of 10⁶ designs still gives an image of a few hundred kB.
pub const MAX_DRAWN_DESIGNS: usize = 2_000;

fn points(label: &str, marker: Marker, colour: Colour, pts: &[(f64, f64)]) -> Series {
    Series {
        label: label.into(),
        x: pts.iter().map(|p| p.0).collect(),
        y: pts.iter().map(|p| p.1).collect(),
        style: SeriesStyle {
            draw: Draw::Styled(Stroke::None, marker),
            colour,
        },
    }
}

/// The designs drawn: all of them, or the [`MAX_DRAWN_DESIGNS`] of the largest P10 saving (ties
/// to the lower design index), in design order.
fn drawn(views: &[DesignView]) -> Vec<&DesignView> {
    let mut v: Vec<&DesignView> = views.iter().collect();
    if v.len() > MAX_DRAWN_DESIGNS {
        v.sort_by(|a, b| {
            b.fuel_saved_t_per_yr
                .p10
                .total_cmp(&a.fuel_saved_t_per_yr.p10)
                .then(a.design.cmp(&b.design))
        });
        v.truncate(MAX_DRAWN_DESIGNS);
        v.sort_by_key(|d| d.design);
    }
    v
}

/// Draws the figure of `views` into `dir` as `robust.png` and `robust.svg`; `uncertain` says
/// whether the inputs were varied (otherwise P10 = mean = P90 and only the mean is drawn).
pub fn write_robust_figure(
    views: &[DesignView],
    uncertain: bool,
    dir: &Path,
) -> Result<(), OutputError> {
    let shown = drawn(views);
    let kusd = |v: &DesignView| v.capital_usd / 1e3;
    let (ok, failed): (Vec<&DesignView>, Vec<&DesignView>) = shown
        .iter()
        .partition(|v| v.transients_passed != Some(false));
    let at = |set: &[&DesignView], q: fn(&DesignView) -> f64| -> Vec<(f64, f64)> {
        set.iter().map(|v| (kusd(v), q(v))).collect()
    };
    let mut series = Vec::new();
    if uncertain {
        // One vertical line per design from its P10 to its P90 (NaN breaks the line between
        // designs), under the markers: the three values of a design read as one.
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for v in &ok {
            let q = &v.fuel_saved_t_per_yr;
            x.extend([kusd(v), kusd(v), f64::NAN]);
            y.extend([q.p10, q.p90, f64::NAN]);
        }
        series.push(Series {
            label: "P10–P90 of one design".into(),
            x,
            y,
            style: SeriesStyle {
                draw: Draw::Line,
                colour: Colour::Rgb(170, 170, 170),
            },
        });
        series.push(points(
            "P10",
            Marker::Triangle,
            Colour::Palette(3),
            &at(&ok, |v| v.fuel_saved_t_per_yr.p10),
        ));
        series.push(points(
            "P90",
            Marker::Square,
            Colour::Palette(2),
            &at(&ok, |v| v.fuel_saved_t_per_yr.p90),
        ));
    }
    series.push(points(
        "mean",
        Marker::Circle,
        Colour::Palette(0),
        &at(&ok, |v| v.fuel_saved_t_per_yr.mean),
    ));
    if !failed.is_empty() {
        series.push(points(
            "fails transients (mean)",
            Marker::Cross,
            Colour::Rgb(0, 0, 0),
            &at(&failed, |v| v.fuel_saved_t_per_yr.mean),
        ));
    }
    if let Some(r) = robust(views) {
        series.push(points(
            "robust design (largest P10)",
            Marker::Star,
            Colour::Rgb(0, 0, 0),
            &[(kusd(r), r.fuel_saved_t_per_yr.p10)],
        ));
    }
    let head = if shown.len() < views.len() {
        format!(
            "Fuel saved under input uncertainty: the {} of {} designs with the largest P10",
            shown.len(),
            views.len()
        )
    } else {
        format!(
            "Fuel saved under input uncertainty: {} designs",
            views.len()
        )
    };
    // What a reader cannot see: designs of one capital cost share a column, a design whose ALS
    // never runs saves 0, and how a tie of P10 is broken.
    let title = format!(
        "{head}\ndesigns of equal capital share a column; at 0 t/yr the ALS never runs; \
         ★: the largest P10 (ties: the lower capital)"
    );
    let fig = Figure::single(
        title,
        "capital cost [kUSD]",
        "annual fuel saved [t/yr]",
        series,
        (1000, 650),
    );
    figure::render(&fig, dir, "robust")
}
