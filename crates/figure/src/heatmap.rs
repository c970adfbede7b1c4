//! Heat maps: cells coloured by value (viridis), optional cell text, a colour bar and the grey
//! swatch for cells without a value.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{drawable_range, extent, padded, pix_rect, tick_count, Axis, Chart, Frame};
use super::backend::{de, DrawResult, Nudge, Plot};
use super::colour_bar::{viridis, ColourBar};
use super::fonts::{fit_box, px, scale, titled};
use super::legend::{hatch_lines, HATCH_INK};
use super::marks::Look;
use super::{Heatmap, MapExtras, Stroke, MISSING_GREY};

/// Cell edges for strictly increasing centres on a linear or (`log`) logarithmic axis: the
/// midpoints in the axis' scale. The outer edges are the ends of `domain` where one is given (the
/// cells tile exactly the domain, e.g. a design variable's bounds); otherwise half a spacing
/// beyond the outer centres, except that on a linear axis whose first centre is not negative (a
/// rating, a bleed limit from 0) the first cell starts at zero: the axis shows no negative
/// values that no design can have.
pub(super) fn axis_edges(c: &[f64], log: bool, domain: Option<(f64, f64)>) -> Vec<f64> {
    let mut e = if log {
        let logs: Vec<f64> = c.iter().map(|v| v.log10()).collect();
        cell_edges(&logs)
            .into_iter()
            .map(|e| 10f64.powf(e))
            .collect()
    } else {
        let mut e = cell_edges(c);
        if c.first().is_some_and(|&c0| c0 >= 0.0) {
            e[0] = e[0].max(0.0);
        }
        e
    };
    if let Some((lo, hi)) = domain {
        let k = e.len() - 1;
        e[0] = lo;
        e[k] = hi;
    }
    e
}

/// Checks that `domain` (if any) is a drawable range holding every centre `c` (above zero on a
/// log axis).
fn check_domain(name: &str, c: &[f64], log: bool, domain: Option<(f64, f64)>) -> DrawResult {
    let Some((lo, hi)) = domain else {
        return Ok(());
    };
    drawable_range(name, (lo, hi))?;
    let inside = c.first().is_some_and(|&a| a >= lo) && c.last().is_some_and(|&b| b <= hi);
    if !inside || (log && lo <= 0.0) {
        return Err(format!(
            "heat map {name} domain {lo}..{hi} must hold every centre (and be positive on a log \
             axis)"
        ));
    }
    Ok(())
}

/// Cell edges for strictly increasing centres: midpoints between neighbours, and half a
/// neighbour spacing beyond the ends (±0.5 for a single centre).
pub(super) fn cell_edges(c: &[f64]) -> Vec<f64> {
    if c.len() == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let mut e = Vec::with_capacity(c.len() + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    let k = c.len() - 1;
    e.push(c[k] + 0.5 * (c[k] - c[k - 1]));
    e
}

/// Black or white, whichever reads better on `bg`.
pub(super) fn text_colour(bg: RGBColor) -> RGBColor {
    let l = 0.2126 * f64::from(bg.0) + 0.7152 * f64::from(bg.1) + 0.0722 * f64::from(bg.2);
    if l > 140.0 {
        BLACK
    } else {
        WHITE
    }
}

impl Heatmap {
    /// Image size in pixels.
    fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Checks the data's shape; the message says what is wrong.
    fn check(&self) -> Result<(), String> {
        for (name, c) in [("x", &self.x), ("y", &self.y)] {
            if c.is_empty() {
                return Err(format!("heat map has no {name} cells"));
            }
            if c.iter().any(|v| !v.is_finite()) || c.windows(2).any(|w| w[1] <= w[0]) {
                return Err(format!(
                    "heat map {name} centres must be finite and strictly increasing"
                ));
            }
        }
        let (nx, ny) = (self.x.len(), self.y.len());
        if self.values.len() != ny || self.values.iter().any(|r| r.len() != nx) {
            return Err(format!(
                "heat map values must be {ny} rows (y) of {nx} values (x)"
            ));
        }
        if let Some(labels) = &self.labels {
            if labels.len() != ny || labels.iter().any(|r| r.len() != nx) {
                return Err(format!(
                    "heat map labels must be {ny} rows (y) of {nx} labels (x)"
                ));
            }
        }
        let ex = cell_edges(&self.x);
        let ey = cell_edges(&self.y);
        drawable_range("x", (ex[0], ex[ex.len() - 1]))?;
        drawable_range("y", (ey[0], ey[ey.len() - 1]))
    }
}

/// A heat map with its extras, as drawn.
pub(super) struct WithExtras<'a> {
    /// The map.
    pub(super) map: &'a Heatmap,
    /// Its colour scale and marks.
    pub(super) extras: &'a MapExtras,
}

impl Plot for WithExtras<'_> {
    fn size(&self) -> (u32, u32) {
        self.map.size()
    }

    fn check(&self) -> Result<(), String> {
        self.map.check()?;
        for (name, log, c) in [
            ("x", self.extras.log_axes.0, &self.map.x),
            ("y", self.extras.log_axes.1, &self.map.y),
        ] {
            if log && c.iter().any(|v| *v <= 0.0) {
                return Err(format!(
                    "heat map {name} centres must be positive on a log axis"
                ));
            }
        }
        check_domain(
            "x",
            &self.map.x,
            self.extras.log_axes.0,
            self.extras.domain.0,
        )?;
        check_domain(
            "y",
            &self.map.y,
            self.extras.log_axes.1,
            self.extras.domain.1,
        )?;
        if let Some(r) = self.extras.value_range {
            drawable_range("colour scale", r)?;
        }
        for m in &self.extras.marks {
            if !(m.x.is_finite() && m.y.is_finite()) {
                return Err(format!(
                    "heat map mark {:?} is not at a finite point",
                    m.label
                ));
            }
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, nudge: Nudge) -> DrawResult {
        let map = self.map;
        let s = scale(map.size);
        root.fill(&WHITE).map_err(de)?;
        let pad = px(s, 10.0);
        let area = root.margin(pad, pad, pad, pad);
        let body = titled(&area, &map.title, 28.0 * s, px(s, 4.0), nudge)?;
        let (bw, bh) = body.dim_in_pixel();

        let vr = self.extras.value_range.unwrap_or_else(|| map.value_range());
        drawable_range("value", vr)?;
        let frame = Frame::new(s, nudge, &map.x_label, &map.y_label);
        let ny = tick_count(bh, 42.0, s);
        let looks = self.mark_looks(s);
        let bar = ColourBar::measure(
            map,
            &body,
            &frame,
            Axis::numeric(vr.0, vr.1, ny),
            &looks,
            self.extras,
        )?;
        let (main, side) = body.split_horizontally(bw as i32 - bar.side_w);

        let (log_x, log_y) = self.extras.log_axes;
        let (ex, ey) = map.edges(self.extras);
        let (mw, _) = main.dim_in_pixel();
        // Round ticks over the cells' span (the cell centres are rarely round numbers).
        let axis = |e: &[f64], log: bool, n: usize| {
            if log {
                Axis::log(e[0], e[e.len() - 1], n)
            } else {
                Axis::numeric(e[0], e[e.len() - 1], n)
            }
        };
        let xa = axis(&ex, log_x, tick_count(mw, 90.0, s));
        let ya = axis(&ey, log_y, ny);
        let mut chart = frame.build(&main, xa, ya, (0, 0))?;
        let edges = (ex.as_slice(), ey.as_slice());
        map.draw_cells(&chart, edges, vr, s)?;
        frame.mesh(&mut chart, false, false)?;
        map.draw_labels(&chart, edges, vr, s, nudge)?;
        for (m, look) in self.extras.marks.iter().zip(&looks) {
            if let Some(el) = look.marker((m.x, m.y)) {
                chart.plotting_area().draw(&el).map_err(de)?;
            }
        }
        bar.draw(map, &side, &chart, &frame, vr)
    }
}

impl WithExtras<'_> {
    /// The marks' looks at scale `s`: large, outlined in black.
    fn mark_looks(&self, s: f64) -> Vec<Look> {
        self.extras
            .marks
            .iter()
            .map(|m| Look {
                stroke: Stroke::None,
                marker: m.marker,
                colour: m.colour.rgb(),
                width: px(s, 2.0).max(1) as u32,
                radius: px(s, 9.0).max(4),
                outline: true,
            })
            .collect()
    }
}

impl Heatmap {
    /// The cell edges `(horizontal, vertical)` as drawn with `extras` (its log axes and
    /// domains): the plotted area runs from the first to the last edge of each.
    pub fn edges(&self, extras: &MapExtras) -> (Vec<f64>, Vec<f64>) {
        (
            axis_edges(&self.x, extras.log_axes.0, extras.domain.0),
            axis_edges(&self.y, extras.log_axes.1, extras.domain.1),
        )
    }

    /// The colour scale's `(low, high)`: the finite values' extent, padded if it is a point.
    fn value_range(&self) -> (f64, f64) {
        match extent(
            self.values
                .iter()
                .flatten()
                .flatten()
                .copied()
                .filter(|v| v.is_finite()),
        ) {
            Some((a, b)) if b > a => (a, b),
            other => padded(other),
        }
    }

    /// The cell at `(ix, iy)`'s value, if finite.
    fn value(&self, ix: usize, iy: usize) -> Option<f64> {
        self.values[iy][ix].filter(|v| v.is_finite())
    }

    /// The cell at `(ix, iy)`'s fill: viridis over `(vlo, vhi)` (clamped), grey without a
    /// finite value.
    fn fill(&self, ix: usize, iy: usize, (vlo, vhi): (f64, f64)) -> RGBColor {
        self.value(ix, iy)
            .map_or(MISSING_GREY, |v| viridis((v - vlo) / (vhi - vlo)))
    }

    /// Every cell as `(ix, iy)`, row by row.
    fn cells(&self) -> impl Iterator<Item = (usize, usize)> + Clone {
        let nx = self.x.len();
        (0..self.y.len()).flat_map(move |iy| (0..nx).map(move |ix| (ix, iy)))
    }

    /// Fills the cells (grey and hatched without a value) and, for at most 2 500 cells, outlines
    /// them in white.
    fn draw_cells<DB: DrawingBackend>(
        &self,
        chart: &Chart<'_, DB>,
        (ex, ey): (&[f64], &[f64]),
        vr: (f64, f64),
        s: f64,
    ) -> DrawResult {
        let area = chart.plotting_area();
        for (ix, iy) in self.cells() {
            area.draw(&Rectangle::new(
                [(ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1])],
                self.fill(ix, iy, vr).filled(),
            ))
            .map_err(de)?;
        }
        let pixels = area.strip_coord_spec();
        for (ix, iy) in self
            .cells()
            .filter(|&(ix, iy)| self.value(ix, iy).is_none())
        {
            let r = pix_rect(chart, (ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1]));
            for (a, b) in hatch_lines(r, px(s, 9.0)) {
                pixels
                    .draw(&PathElement::new(vec![a, b], HATCH_INK.stroke_width(1)))
                    .map_err(de)?;
            }
        }
        if self.x.len() * self.y.len() <= 2500 {
            for (ix, iy) in self.cells() {
                area.draw(&Rectangle::new(
                    [(ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1])],
                    WHITE.stroke_width(1),
                ))
                .map_err(de)?;
            }
        }
        Ok(())
    }
    /// Writes each cell's text, shrunk and wrapped to fit, in black or white for contrast.
    fn draw_labels<DB: DrawingBackend>(
        &self,
        chart: &Chart<'_, DB>,
        (ex, ey): (&[f64], &[f64]),
        vr: (f64, f64),
        s: f64,
        nudge: Nudge,
    ) -> DrawResult {
        let Some(labels) = &self.labels else {
            return Ok(());
        };
        let plot = chart.plotting_area().strip_coord_spec();
        for (ix, iy) in self.cells() {
            let text = labels[iy][ix].trim();
            if text.is_empty() {
                continue;
            }
            let r = pix_rect(chart, (ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1]));
            let (cw, ch) = (r.2 - r.0, r.3 - r.1);
            let (style, size, lines) = fit_box(
                &plot,
                text,
                (15.0 * s, 9.0 * s),
                (cw - px(s, 6.0), ch - px(s, 4.0)),
            )?;
            let ink = text_colour(self.fill(ix, iy, vr));
            let style = style.color(&ink).pos(Pos::new(HPos::Center, VPos::Center));
            let step = 1.15 * size;
            let y0 = f64::from(r.1 + r.3) / 2.0 - step * (lines.len() as f64 - 1.0) / 2.0;
            for (k, line) in lines.iter().enumerate() {
                let y = (y0 + k as f64 * step).round() as i32 + nudge.dy(size, VPos::Center);
                plot.draw_text(line, &style, ((r.0 + r.2) / 2, y))
                    .map_err(de)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{axis_edges, check_domain};

    /// Centres 0, 100, 200 (an assist rating from 0): midpoints 50 and 150, the last edge 250,
    /// the first 0 rather than −50; a log axis 1, 10, 100 has edges at 10^±0.5 around each; with
    /// a domain the outer edges are its ends (on a log axis too), the inner ones unchanged.
    #[test]
    fn map_edges_stay_in_the_domain() {
        assert_eq!(
            axis_edges(&[0.0, 100.0, 200.0], false, None),
            [0.0, 50.0, 150.0, 250.0]
        );
        assert_eq!(axis_edges(&[-1.0, 1.0], false, None), [-2.0, 0.0, 2.0]);
        let e = axis_edges(&[1.0, 10.0, 100.0], true, None);
        for (got, want) in e.iter().zip([-0.5, 0.5, 1.5, 2.5]) {
            assert!((got.log10() - want).abs() < 1e-12, "{e:?}");
        }
        assert_eq!(
            axis_edges(&[0.25, 0.5, 0.75], false, Some((0.125, 1.0))),
            [0.125, 0.375, 0.625, 1.0]
        );
        let e = axis_edges(&[1.0, 10.0, 100.0], true, Some((1.0, 100.0)));
        assert_eq!((e[0], e[3]), (1.0, 100.0));
        assert!((e[1].log10() - 0.5).abs() < 1e-12, "{e:?}");
        assert!(check_domain("x", &[0.1, 0.6], false, Some((0.15, 0.5))).is_err());
        assert!(check_domain("x", &[1.0, 2.0], true, Some((0.0, 2.0))).is_err());
        assert!(check_domain("x", &[1.0, 2.0], true, Some((1.0, 2.0))).is_ok());
    }
}
