//! Tornado charts: horizontal bars of an output's change per parameter, sorted by effect.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{drawable_range, extent, pix_rect, tick_count, Axis, Chart, Frame};
use super::backend::{de, DrawResult, Nudge, Plot};
use super::fonts::{px, scale, titled};
use super::legend::{Legend, Obstacles, Sample};
use super::{Colour, Tornado};

/// Colour of the low bars (blue) and the high bars (orange).
const LOW: Colour = Colour::Palette(0);
/// Colour of the high bars.
const HIGH: Colour = Colour::Palette(1);

/// A bar: its value, its data-space corners and its colour.
type Bar = (f64, [(f64, f64); 2], Colour);

/// Half the height of a bar, in rows.
const HALF: f64 = 0.38;

impl Plot for Tornado {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn check(&self) -> Result<(), String> {
        if self.rows.is_empty() {
            return Err("tornado chart has no rows".to_string());
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, nudge: Nudge) -> DrawResult {
        let s = scale(self.size);
        root.fill(&WHITE).map_err(de)?;
        let pad = px(s, 10.0);
        let area = root.margin(pad, pad, pad, pad);
        let body = titled(&area, &self.title, 28.0 * s, px(s, 4.0), nudge)?;
        let rows = self.sorted_rows();
        let n = rows.len();
        // Row k (largest effect first) sits at height n − 1 − k.
        let names: Vec<String> = rows.iter().rev().map(|r| r.label.clone()).collect();
        let ya = Axis::categories(&names);
        let finite = rows
            .iter()
            .flat_map(|r| [r.low, r.high])
            .filter(|v| v.is_finite());
        let (lo, hi) = extent(finite.chain([0.0])).unwrap_or((0.0, 0.0));
        let (lo, hi) = if hi > lo { (lo, hi) } else { (-1.0, 1.0) };
        let m = 0.06 * (hi - lo);
        let xr = (lo - m, hi + m);
        drawable_range("value", xr)?;

        let frame = Frame::new(s, nudge, &self.value_label, "");
        let (bw, _) = body.dim_in_pixel();
        let bars: Vec<Bar> = rows
            .iter()
            .enumerate()
            .flat_map(|(k, r)| {
                let y = (n - 1 - k) as f64;
                [
                    (r.low, [(0.0, y), (r.low, y + HALF)], LOW),
                    (r.high, [(0.0, y - HALF), (r.high, y)], HIGH),
                ]
            })
            .filter(|(v, _, _)| v.is_finite())
            .collect();
        let entries = vec![
            (self.low_label.clone(), Sample::Swatch(LOW.rgb())),
            (self.high_label.clone(), Sample::Swatch(HIGH.rgb())),
        ];
        let legend = Legend::measure(&body, entries, s)?;
        let build = |xr: (f64, f64), extra: (i32, i32)| {
            let nx = tick_count(bw.saturating_sub(extra.0.max(0) as u32), 90.0, s);
            frame.build(&body, Axis::numeric(xr.0, xr.1, nx), ya.clone(), extra)
        };
        let obstacles = |c: &Chart<'_, DB>| Obstacles {
            data: bars
                .iter()
                .map(|(_, [a, b], _)| pix_rect(c, *a, *b))
                .collect(),
            references: Vec::new(),
        };
        let (mut chart, _, place) = match &legend {
            None => (build(xr, (0, 0))?, xr, None),
            Some(lg) => {
                let (chart, xr, place) = lg.fit(xr, None, build, obstacles)?;
                (chart, xr, Some(place))
            }
        };
        frame.mesh(&mut chart, true, false)?;
        let plot = chart.plotting_area();
        for (_, rect, colour) in &bars {
            plot.draw(&Rectangle::new(*rect, colour.rgb().filled()))
                .map_err(de)?;
        }
        plot.draw(&PathElement::new(
            vec![(0.0, -0.5), (0.0, n as f64 - 0.5)],
            BLACK.stroke_width(px(s, 2.0).max(1) as u32),
        ))
        .map_err(de)?;
        if let (Some(lg), Some(place)) = (legend, place) {
            lg.draw(&body, &chart, place, nudge)?;
        }
        Ok(())
    }
}
