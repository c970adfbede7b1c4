//! The colour bar right of a heat map, with the legend of its hatched cells and marks below it.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::VPos;

use super::axes::{Axis, Chart, Frame};
use super::backend::{de, DrawResult};
use super::fonts::{font, px};
use super::legend::{Legend, Sample};
use super::marks::Look;
use super::{Heatmap, MapExtras};

/// The colour bar: its axis, the widths of the side strip and the legend under the bar.
pub(super) struct ColourBar {
    /// Value axis of the bar.
    axis: Axis,
    /// Bar width.
    bar_w: i32,
    /// Gap between the map and the bar.
    gap: i32,
    /// Width of the bar's tick labels and value label.
    labels_w: i32,
    /// Width of the whole side strip.
    pub(super) side_w: i32,
    /// Legend of the hatched cells and the marks, under the bar.
    legend: Option<Legend>,
}

impl ColourBar {
    /// Measures the side strip: gap, bar, ticks, tick labels, value label; wide enough for the
    /// legend of hatched cells (`map.missing_label`, if any cell has no value) and marks (at
    /// most a third of `body`'s width).
    pub(super) fn measure<DB: DrawingBackend>(
        map: &Heatmap,
        body: &DrawingArea<DB, Shift>,
        frame: &Frame,
        axis: Axis,
        looks: &[Look],
        extras: &MapExtras,
    ) -> DrawResult<Self> {
        let s = frame.s;
        let (bw, _) = body.dim_in_pixel();
        let bar_w = px(s, 28.0);
        let gap = px(s, 24.0);
        let labels_w = frame.y_area(body, &axis.labels, &map.value_label)?;
        let mut entries = Vec::new();
        if !map.missing_label.is_empty() && cells_missing(map) {
            entries.push((map.missing_label.clone(), Sample::Hatched));
        }
        for (m, look) in extras.marks.iter().zip(looks) {
            entries.push((m.label.clone(), Sample::Series(*look)));
        }
        for line in &extras.label_key {
            entries.push((line.clone(), Sample::Note));
        }
        let legend = Legend::measure(body, entries, s)?;
        let legend_w = legend.as_ref().map_or(0, |l| l.dims().0 + px(s, 4.0));
        let side_w = (gap + bar_w + labels_w + px(s, 8.0))
            .max(gap + legend_w)
            .min(bw as i32 / 3);
        Ok(ColourBar {
            axis,
            bar_w,
            gap,
            labels_w,
            side_w,
            legend,
        })
    }

    /// Draws the bar on `side`, aligned with the top of the plot and shortened to leave room
    /// for the legend, which ends level with the plot's bottom.
    pub(super) fn draw<DB: DrawingBackend>(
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
        let legend_h = self
            .legend
            .as_ref()
            .map_or(0, |l| l.dims().1 + px(frame.s, 16.0));
        let bottom = side_top + side_h as i32 - plot_y.end + legend_h;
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
                    log: false,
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
        let value_label = &map.value_label;
        if !value_label.is_empty() {
            mesh.y_desc(value_label.as_str());
        }
        mesh.draw().map_err(de)?;
        if let Some(lg) = &self.legend {
            let y0 = plot_y.end - side_top - lg.dims().1;
            lg.draw_at(side, (self.gap, y0), frame.nudge)?;
        }
        Ok(())
    }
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

/// Whether any cell of `map` is drawn grey.
pub(super) fn cells_missing(map: &Heatmap) -> bool {
    map.values
        .iter()
        .flatten()
        .any(|v| !v.is_some_and(f64::is_finite))
}
