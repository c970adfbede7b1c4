//! Heat maps: cells coloured by value (viridis), optional cell text, a colour bar and the grey
//! swatch for cells without a value.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{
    drawable_range, extent, padded, pix_rect, tick_count, Axis, Chart, Frame, TICK_PX,
};
use super::backend::{de, DrawResult, Nudge, Plot};
use super::fonts::{fit_box, fit_size, font, px, scale, text_size, titled};
use super::{Heatmap, MISSING_GREY};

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

/// Viridis (matplotlib's samples at eighths, interpolated linearly) at `t` in 0..=1. (plotters'
/// own colour maps need its `colormaps` feature, which this crate does not enable.)
pub(super) fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 82, 139),
        (44, 113, 142),
        (33, 145, 140),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let u = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (u.floor() as usize).min(STOPS.len() - 2);
    let f = u - k as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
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

impl Plot for Heatmap {
    fn size(&self) -> (u32, u32) {
        self.size
    }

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

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, nudge: Nudge) -> DrawResult {
        let s = scale(self.size);
        root.fill(&WHITE).map_err(de)?;
        let pad = px(s, 10.0);
        let area = root.margin(pad, pad, pad, pad);
        let body = titled(&area, &self.title, 28.0 * s, px(s, 4.0), nudge)?;
        let (bw, bh) = body.dim_in_pixel();

        let (vlo, vhi) = self.value_range();
        drawable_range("value", (vlo, vhi))?;
        let frame = Frame::new(s, nudge, &self.x_label, &self.y_label);
        let ny = tick_count(bh, 42.0, s);
        let bar = ColourBar::measure(self, &body, &frame, Axis::numeric(vlo, vhi, ny))?;
        let (main, side) = body.split_horizontally(bw as i32 - bar.side_w);

        let ex = cell_edges(&self.x);
        let ey = cell_edges(&self.y);
        let (mw, _) = main.dim_in_pixel();
        let xa = Axis::centres(ex[0], ex[ex.len() - 1], &self.x, tick_count(mw, 80.0, s));
        let ya = Axis::centres(ey[0], ey[ey.len() - 1], &self.y, ny);
        let mut chart = frame.build(&main, xa, ya, 0)?;
        let edges = (ex.as_slice(), ey.as_slice());
        self.draw_cells(&chart, edges, (vlo, vhi))?;
        frame.mesh(&mut chart, false, false)?;
        self.draw_labels(&chart, edges, (vlo, vhi), s, nudge)?;
        bar.draw(self, &side, &chart, &frame, (vlo, vhi))
    }
}

impl Heatmap {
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

    /// The cell at `(ix, iy)`'s fill: viridis over `(vlo, vhi)`, grey without a finite value.
    fn fill(&self, ix: usize, iy: usize, (vlo, vhi): (f64, f64)) -> RGBColor {
        self.values[iy][ix]
            .filter(|v| v.is_finite())
            .map_or(MISSING_GREY, |v| viridis((v - vlo) / (vhi - vlo)))
    }

    /// Every cell as `(ix, iy)`, row by row.
    fn cells(&self) -> impl Iterator<Item = (usize, usize)> + Clone {
        let nx = self.x.len();
        (0..self.y.len()).flat_map(move |iy| (0..nx).map(move |ix| (ix, iy)))
    }

    /// Fills the cells and (for at most 2 500 cells) outlines them in white.
    fn draw_cells<DB: DrawingBackend>(
        &self,
        chart: &Chart<'_, DB>,
        (ex, ey): (&[f64], &[f64]),
        vr: (f64, f64),
    ) -> DrawResult {
        let area = chart.plotting_area();
        for (ix, iy) in self.cells() {
            area.draw(&Rectangle::new(
                [(ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1])],
                self.fill(ix, iy, vr).filled(),
            ))
            .map_err(de)?;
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

/// The colour bar right of the map: its axis and the widths of the side strip.
struct ColourBar {
    /// Text scale.
    s: f64,
    /// Value axis of the bar.
    axis: Axis,
    /// Bar width.
    bar_w: i32,
    /// Gap between the map and the bar.
    gap: i32,
    /// Width of the bar's tick labels and value label.
    labels_w: i32,
    /// Width of the whole side strip.
    side_w: i32,
    /// Side of the grey swatch.
    swatch: i32,
    /// Whether the grey swatch and its text are drawn under the bar.
    missing_legend: bool,
}

impl ColourBar {
    /// Measures the side strip: gap, bar, ticks, tick labels, value label; wide enough for the
    /// grey swatch's text (at most a third of `body`'s width).
    fn measure<DB: DrawingBackend>(
        map: &Heatmap,
        body: &DrawingArea<DB, Shift>,
        frame: &Frame,
        axis: Axis,
    ) -> DrawResult<Self> {
        let s = frame.s;
        let (bw, _) = body.dim_in_pixel();
        let bar_w = px(s, 28.0);
        let gap = px(s, 24.0);
        let labels_w = frame.y_area(body, &axis.labels, &map.value_label)?;
        // The grey swatch's legend goes under the bar: make room for its text.
        let swatch = px(s, 16.0);
        let missing_legend = !map.missing_label.is_empty() && cells_missing(map);
        let missing_w = if missing_legend {
            let w = text_size(body, &map.missing_label, &font(TICK_PX * s, false))?.0;
            gap + swatch + px(s, 6.0) + w + px(s, 8.0)
        } else {
            0
        };
        let side_w = (gap + bar_w + labels_w + px(s, 8.0))
            .max(missing_w)
            .min(bw as i32 / 3);
        Ok(ColourBar {
            s,
            axis,
            bar_w,
            gap,
            labels_w,
            side_w,
            swatch,
            missing_legend,
        })
    }

    /// Draws the bar on `side`, aligned with the plot's vertical extent, then the grey swatch.
    fn draw<DB: DrawingBackend>(
        &self,
        map: &Heatmap,
        side: &DrawingArea<DB, Shift>,
        chart: &Chart<'_, DB>,
        frame: &Frame,
        (vlo, vhi): (f64, f64),
    ) -> DrawResult {
        let (_, plot_y) = chart.plotting_area().get_pixel_range();
        let side_top = side.get_base_pixel().1;
        let (_, side_h) = side.dim_in_pixel();
        let top = plot_y.start - side_top;
        let bottom = side_top + side_h as i32 - plot_y.end;
        let mut bar = ChartBuilder::on(side)
            .margin_left(self.gap)
            .margin_top(top)
            .margin_bottom(bottom)
            .margin_right((self.side_w - self.gap - self.bar_w - self.labels_w).max(0))
            .right_y_label_area_size(self.labels_w)
            .build_cartesian_2d(
                Axis {
                    lo: 0.0,
                    hi: 1.0,
                    ticks: Vec::new(),
                    labels: Vec::new(),
                },
                self.axis.clone(),
            )
            .map_err(de)?;
        let steps = 256;
        let dv = (vhi - vlo) / f64::from(steps);
        let colour = |v: f64| viridis((v - vlo) / (vhi - vlo));
        bar.draw_series((0..steps).map(|k| {
            let v0 = vlo + f64::from(k) * dv;
            Rectangle::new([(0.0, v0), (1.0, v0 + dv)], colour(v0 + 0.5 * dv).filled())
        }))
        .map_err(de)?;
        bar.draw_series(std::iter::once(Rectangle::new(
            [(0.0, vlo), (1.0, vhi)],
            BLACK.stroke_width(1),
        )))
        .map_err(de)?;
        let bar_axis = self.axis.clone();
        let bar_ticks = bar_axis.ticks.len().max(1);
        let y_fmt = move |v: &f64| bar_axis.label(*v);
        let mut mesh = bar.configure_mesh();
        mesh.disable_mesh()
            .disable_x_axis()
            .y_labels(bar_ticks)
            .y_label_formatter(&y_fmt)
            .y_label_style(font(frame.y_tick_size, false))
            .y_label_offset(frame.nudge.dy(frame.y_tick_size, VPos::Center))
            .axis_desc_style(frame.desc.clone())
            .set_all_tick_mark_size(frame.tick_len())
            .axis_style(BLACK);
        if !map.value_label.is_empty() {
            mesh.y_desc(map.value_label.as_str());
        }
        mesh.draw().map_err(de)?;
        if self.missing_legend {
            let y0 = plot_y.end - side_top + 2 * frame.tick_len();
            self.draw_missing(map, side, y0, frame.nudge)?;
        }
        Ok(())
    }

    /// The grey swatch and its meaning at height `y0` under the colour bar.
    fn draw_missing<DB: DrawingBackend>(
        &self,
        map: &Heatmap,
        side: &DrawingArea<DB, Shift>,
        y0: i32,
        nudge: Nudge,
    ) -> DrawResult {
        let s = self.s;
        let sw = self.swatch;
        let x0 = self.gap;
        side.draw(&Rectangle::new(
            [(x0, y0), (x0 + sw, y0 + sw)],
            MISSING_GREY.filled(),
        ))
        .map_err(de)?;
        side.draw(&Rectangle::new(
            [(x0, y0), (x0 + sw, y0 + sw)],
            BLACK.stroke_width(1),
        ))
        .map_err(de)?;
        let (side_w, _) = side.dim_in_pixel();
        let room = side_w as i32 - x0 - sw - px(s, 6.0) - px(s, 4.0);
        let size = fit_size(
            side,
            &map.missing_label,
            (TICK_PX * s, 10.0 * s),
            false,
            room,
        )?;
        let style = font(size, false).pos(Pos::new(HPos::Left, VPos::Center));
        let y = y0 + sw / 2 + nudge.dy(size, VPos::Center);
        side.draw_text(&map.missing_label, &style, (x0 + sw + px(s, 6.0), y))
            .map_err(de)
    }
}

/// Whether any cell of `map` is drawn grey.
pub(super) fn cells_missing(map: &Heatmap) -> bool {
    map.values
        .iter()
        .flatten()
        .any(|v| !v.is_some_and(f64::is_finite))
}
