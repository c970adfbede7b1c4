//! Grouped bar charts.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{drawable_range, extent, pix_rect, tick_count, Axis, Chart, Frame, TICK_PX};
use super::backend::{de, DrawResult, Nudge, Plot};
use super::fonts::{fit_size, font, px, scale, short_number, text_size, titled};
use super::legend::{Legend, Obstacles, Sample};
use super::BarChart;

/// Bar charts of at most this many bars label each bar with its value.
const MAX_VALUE_LABELS: usize = 12;

impl Plot for BarChart {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn check(&self) -> Result<(), String> {
        if self.categories.is_empty() {
            return Err("bar chart has no categories".to_string());
        }
        if self.groups.is_empty() {
            return Err("bar chart has no groups".to_string());
        }
        for g in &self.groups {
            if g.values.len() != self.categories.len() {
                return Err(format!(
                    "bar group {:?} has {} values for {} categories",
                    g.label,
                    g.values.len(),
                    self.categories.len()
                ));
            }
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, nudge: Nudge) -> DrawResult {
        let s = scale(self.size);
        root.fill(&WHITE).map_err(de)?;
        let pad = px(s, 10.0);
        let area = root.margin(pad, pad, pad, pad);
        let body = titled(&area, &self.title, 28.0 * s, px(s, 4.0), nudge)?;

        let n = self.categories.len();
        let (yr, hi) = self.value_range()?;

        let mut frame = Frame::new(s, nudge, &self.x_label, &self.y_label);
        // Category names shrink (to 10 px at scale 1) to fit their slot.
        let (bw, bh) = body.dim_in_pixel();
        let slot = (0.85 * f64::from(bw) / n as f64) as i32;
        let tick = font(frame.x_tick_size, false);
        let mut widest = (0, "");
        for c in &self.categories {
            widest = widest.max((text_size(&body, c, &tick)?.0, c.as_str()));
        }
        frame.x_tick_size = fit_size(&body, widest.1, (TICK_PX * s, 10.0 * s), false, slot)?;
        let ny = tick_count(bh, 42.0, s);
        let entries = self
            .groups
            .iter()
            .map(|g| (g.label.clone(), Sample::Swatch(g.colour.rgb())))
            .collect();
        let legend = Legend::measure(&body, entries, s)?;

        let xa = Axis::categories(&self.categories);
        let gw = self.slot_width();
        let bar = |i: usize, g: usize, v: f64| self.bar_rect(i, g, v, gw);
        // A bar and its value label (above a positive bar, below a negative one) are obstacles
        // of the legend alike.
        let label_px = (TICK_PX * s + 4.0 * s).ceil() as i32;
        let bars = |chart: &Chart<'_, DB>| Obstacles {
            data: self
                .groups
                .iter()
                .enumerate()
                .flat_map(|(g, grp)| {
                    grp.values
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.is_finite())
                        .map(move |(i, &v)| (bar(i, g, v), v))
                })
                .map(|([a, b], v)| {
                    let (x0, y0, x1, y1) = pix_rect(chart, a, b);
                    if v < 0.0 {
                        (x0, y0, x1, y1 + label_px)
                    } else {
                        (x0, y0 - label_px, x1, y1)
                    }
                })
                .collect(),
            references: Vec::new(),
        };
        let build = |yr: (f64, f64), extra: (i32, i32)| {
            frame.build(&body, xa.clone(), Axis::numeric(yr.0, yr.1, ny), extra)
        };
        let (mut chart, yr, place) = match &legend {
            None => (build(yr, (0, 0))?, yr, None),
            Some(lg) => {
                let (chart, yr, place) = lg.fit(yr, Some(hi), build, bars)?;
                (chart, yr, Some(place))
            }
        };
        frame.mesh(&mut chart, false, true)?;

        for (g, grp) in self.groups.iter().enumerate() {
            let colour = grp.colour.rgb();
            chart
                .draw_series(
                    grp.values
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.is_finite())
                        .map(|(i, &v)| Rectangle::new(bar(i, g, v), colour.filled())),
                )
                .map_err(de)?;
        }
        if yr.0 < 0.0 {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(-0.5, 0.0), (n as f64 - 0.5, 0.0)],
                    BLACK.stroke_width(1),
                )))
                .map_err(de)?;
        }
        if (0..n).map(|i| self.present(i).len()).sum::<usize>() <= MAX_VALUE_LABELS {
            self.value_labels(&body, &chart, &bar, s, nudge)?;
        }
        if let (Some(lg), Some(place)) = (legend, place) {
            lg.draw(&body, &chart, place, nudge)?;
        }
        Ok(())
    }
}

impl BarChart {
    /// The groups with a bar in category `i`: those with a finite value there (a NaN takes no
    /// slot).
    fn present(&self, i: usize) -> Vec<usize> {
        (0..self.groups.len())
            .filter(|&g| self.groups[g].values[i].is_finite())
            .collect()
    }

    /// The value axis: the finite values and zero, 5 % margin beyond the data's sign; and the
    /// highest value (or zero).
    fn value_range(&self) -> DrawResult<((f64, f64), f64)> {
        let finite = self
            .groups
            .iter()
            .flat_map(|g| g.values.iter().copied())
            .filter(|v| v.is_finite());
        let (vmin, vmax) = extent(finite).unwrap_or((0.0, 0.0));
        let (lo, hi) = (vmin.min(0.0), vmax.max(0.0));
        let (lo, hi) = if hi > lo { (lo, hi) } else { (0.0, 1.0) };
        let m = 0.05 * (hi - lo);
        let yr = (
            if lo < 0.0 { lo - m } else { lo },
            if hi > 0.0 { hi + m } else { hi },
        );
        drawable_range("value", yr)?;
        Ok((yr, hi))
    }

    /// The width of one bar's slot: as wide as the fullest category allows, at most half a
    /// category.
    fn slot_width(&self) -> f64 {
        let most = (0..self.categories.len())
            .map(|i| self.present(i).len())
            .max()
            .unwrap_or(1)
            .max(1);
        (0.8 / most as f64).min(0.5)
    }

    /// The corners of group `g`'s bar of value `v` in category `i`: a category's bars side by
    /// side, centred on it, in slots of `gw`.
    fn bar_rect(&self, i: usize, g: usize, v: f64, gw: f64) -> [(f64, f64); 2] {
        let here = self.present(i);
        let k = here.iter().position(|&h| h == g).unwrap_or(0);
        let x0 = i as f64 - 0.5 * gw * here.len() as f64 + k as f64 * gw;
        [(x0 + 0.04 * gw, 0.0), (x0 + 0.96 * gw, v)]
    }

    /// Writes each bar's value at its end (above a positive bar, below a negative one), so a
    /// zero bar reads as a zero, not as a gap; `bar` gives a bar's corners.
    fn value_labels<DB: DrawingBackend>(
        &self,
        body: &DrawingArea<DB, Shift>,
        chart: &Chart<'_, DB>,
        bar: &dyn Fn(usize, usize, f64) -> [(f64, f64); 2],
        s: f64,
        nudge: Nudge,
    ) -> DrawResult {
        let style = font(TICK_PX * s, false);
        let base = body.get_base_pixel();
        for (g, grp) in self.groups.iter().enumerate() {
            for (i, &v) in grp.values.iter().enumerate().filter(|(_, v)| v.is_finite()) {
                let [a, b] = bar(i, g, v);
                let (x, y) = chart.backend_coord(&(0.5 * (a.0 + b.0), v));
                let (vpos, dy) = if v < 0.0 {
                    (VPos::Top, px(s, 4.0))
                } else {
                    (VPos::Bottom, -px(s, 4.0))
                };
                body.draw_text(
                    &short_number(v),
                    &style.pos(Pos::new(HPos::Center, vpos)),
                    (x - base.0, y - base.1 + dy + nudge.dy(TICK_PX * s, vpos)),
                )
                .map_err(de)?;
            }
        }
        Ok(())
    }
}
