//! Axes: data extents and margins, tick values and their format, the chart frame (label
//! areas, mesh) and pixel geometry of data boxes.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::VPos;

use super::backend::{de, DrawResult, Nudge};
use super::fonts::{font, px, text_size};
use super::{Draw, Series, GRID_GREY};

/// `(low, high)` of the values, or `None` if there are none.
pub(super) fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// The extent widened by 5 % of its span on each side; a single value is widened by 5 % of its
/// magnitude (±1 for zero); no values give `(0, 1)`.
pub(super) fn padded(ext: Option<(f64, f64)>) -> (f64, f64) {
    match ext {
        None => (0.0, 1.0),
        Some((lo, hi)) if hi > lo => {
            let m = 0.05 * (hi - lo);
            (lo - m, hi + m)
        }
        Some((v, _)) => {
            let m = if v == 0.0 { 1.0 } else { 0.05 * v.abs() };
            (v - m, v + m)
        }
    }
}

/// A value axis of at least `min_frac` of the values' mean magnitude in span, centred on them, for
/// `series` (data, set points and limits; events are ignored) whose ordinates span less: a
/// near-constant trace (an engine speed held by its governor) then shows as near-constant instead
/// of as noise blown up to the panel's height. `None` (an automatic axis) for series spanning
/// more, for values centred on zero and for no finite value.
pub fn min_span_range(series: &[Series], min_frac: f64) -> Option<(f64, f64)> {
    let ys = series.iter().flat_map(|se| {
        let finite = se.y.iter().copied().filter(|v| v.is_finite());
        match se.style.draw {
            Draw::Events => finite.take(0),
            Draw::UpperLimit | Draw::LowerLimit => finite.take(1),
            Draw::Line | Draw::Points | Draw::LineAndPoints | Draw::Styled(..) => {
                finite.take(usize::MAX)
            }
        }
    });
    let (lo, hi) = extent(ys)?;
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * min_frac * mid.abs();
    (hi - lo < 2.0 * half).then_some((mid - half, mid + half))
}

/// Checks that a range can be drawn (finite, non-empty, finite span).
pub(super) fn drawable_range(what: &str, (lo, hi): (f64, f64)) -> DrawResult {
    if lo.is_finite() && hi.is_finite() && (hi - lo).is_finite() && hi > lo {
        Ok(())
    } else {
        Err(format!("{what} range {lo}..{hi} cannot be drawn"))
    }
}

/// How tick values are printed: a fixed number of decimals, in plain or scientific notation.
#[derive(Debug, Clone, Copy)]
pub(super) struct TickFormat {
    /// Digits after the decimal point (of the mantissa, in scientific notation).
    decimals: usize,
    /// Scientific notation, for magnitudes ≥ 1e6 or < 1e-3.
    scientific: bool,
}

impl TickFormat {
    /// The fewest decimals that print every tick to within 1e-6 of the tick spacing.
    pub(super) fn for_ticks(ticks: &[f64]) -> Self {
        let mag = ticks.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        let scientific = mag >= 1e6 || (mag > 0.0 && mag < 1e-3);
        let spacing = ticks
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(f64::INFINITY, f64::min);
        let tol = if spacing.is_finite() && spacing > 0.0 {
            1e-6 * spacing
        } else {
            1e-6 * mag.max(f64::MIN_POSITIVE)
        };
        let decimals = (0..=12)
            .find(|&decimals| {
                let f = TickFormat {
                    decimals,
                    scientific,
                };
                ticks.iter().all(|&t| {
                    f.format(t)
                        .parse::<f64>()
                        .is_ok_and(|p| (p - t).abs() <= tol)
                })
            })
            .unwrap_or(12);
        TickFormat {
            decimals,
            scientific,
        }
    }

    /// `v` printed; values that print as zero print as `0`.
    pub(super) fn format(self, v: f64) -> String {
        let s = if self.scientific {
            format!("{:.*e}", self.decimals, v)
        } else {
            format!("{:.*}", self.decimals, v)
        };
        if s.parse::<f64>() == Ok(0.0) {
            "0".to_string()
        } else {
            s
        }
    }
}

/// An axis with explicit tick positions and tick labels, used for every axis here (numeric,
/// categorical, cell centres), so label widths are known before the chart is laid out.
#[derive(Debug, Clone)]
pub(super) struct Axis {
    /// Low end of the range.
    pub(super) lo: f64,
    /// High end of the range.
    pub(super) hi: f64,
    /// Tick positions.
    pub(super) ticks: Vec<f64>,
    /// Tick labels, one per tick.
    pub(super) labels: Vec<String>,
    /// Logarithmic: positions map by log10 (`lo` > 0).
    pub(super) log: bool,
}

impl Axis {
    /// A numeric axis over `lo..hi` with at most `max_ticks` "nice" ticks (plotters' choice).
    /// A tick that plotters leaves out although it lies on the axis (its key points can stop one
    /// step short of either end) is added back, so the top of a panel always carries a label.
    pub(super) fn numeric(lo: f64, hi: f64, max_ticks: usize) -> Self {
        let mut ticks = RangedCoordf64::from(lo..hi).key_points(max_ticks.max(2));
        if let [a, b, ..] = ticks[..] {
            let step = b - a;
            if !(step > 0.0 && step.is_finite()) {
                return Axis::labelled(lo, hi, ticks);
            }
            let tol = 1e-9 * (hi - lo).abs();
            // Multiples of the step, as plotters places its own.
            let at = |k: f64| k * step;
            let mut k = ((ticks[ticks.len() - 1]) / step).round() + 1.0;
            while at(k) <= hi + tol && ticks.len() < 2 * max_ticks.max(2) {
                ticks.push(at(k));
                k += 1.0;
            }
            let mut k = (ticks[0] / step).round() - 1.0;
            while at(k) >= lo - tol && ticks.len() < 2 * max_ticks.max(2) {
                ticks.insert(0, at(k));
                k -= 1.0;
            }
        }
        Axis::labelled(lo, hi, ticks)
    }

    /// An axis over `lo..hi` with these ticks, labelled in their common format.
    fn labelled(lo: f64, hi: f64, ticks: Vec<f64>) -> Self {
        let f = TickFormat::for_ticks(&ticks);
        let labels = ticks.iter().map(|&t| f.format(t)).collect();
        Axis {
            lo,
            hi,
            ticks,
            labels,
            log: false,
        }
    }

    /// A logarithmic axis over `lo..hi` (0 < lo < hi), ticked at 1, 2 and 5 × 10ᵏ (only the
    /// decades when that gives more than `max_ticks`; and 1–9 × 10ᵏ when fewer than three
    /// 1-2-5 ticks fall inside).
    pub(super) fn log(lo: f64, hi: f64, max_ticks: usize) -> Self {
        let decades = |mantissas: &[f64]| -> Vec<f64> {
            let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
            (k0..=k1)
                .flat_map(|k| mantissas.iter().map(move |m| m * 10f64.powi(k)))
                .filter(|t| *t >= lo * (1.0 - 1e-9) && *t <= hi * (1.0 + 1e-9))
                .collect()
        };
        let mut ticks = decades(&[1.0, 2.0, 5.0]);
        if ticks.len() > max_ticks.max(2) {
            ticks = decades(&[1.0]);
        } else if ticks.len() < 3 {
            ticks = decades(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        }
        let labels = ticks
            .iter()
            .map(|&t| TickFormat::for_ticks(&[t]).format(t))
            .collect();
        Axis {
            lo,
            hi,
            ticks,
            labels,
            log: true,
        }
    }

    /// Where `v` lies along the axis, 0 at `lo` and 1 at `hi` (by log10 on a log axis).
    pub(super) fn fraction(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// Categories at 0, 1, …, n − 1 over −0.5..n − 0.5, labelled by name.
    pub(super) fn categories(names: &[String]) -> Self {
        Axis {
            lo: -0.5,
            hi: names.len() as f64 - 0.5,
            ticks: (0..names.len()).map(|i| i as f64).collect(),
            labels: names.to_vec(),
            log: false,
        }
    }

    /// The label of the tick at `v`.
    pub(super) fn label(&self, v: f64) -> String {
        let tol = 1e-9 * (self.hi - self.lo);
        self.ticks
            .iter()
            .position(|t| (t - v).abs() <= tol)
            .map(|i| self.labels[i].clone())
            .unwrap_or_default()
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = self.fraction(*value);
        let length = f64::from(limit.1 - limit.0);
        limit.0 + (length * t + 1e-3).floor() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // plotters asks twice: with a "light" hint for the fine grid, which these figures do not
        // draw, and with a "bold" one for the ticks and their labels.
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// A chart over two [`Axis`].
pub(super) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Fonts and label-area sizes shared by every chart of a figure.
pub(super) struct Frame<'t> {
    /// Text scale.
    pub(super) s: f64,
    /// Text correction of the backend.
    pub(super) nudge: Nudge,
    /// Tick label size of the horizontal axis, in pixels.
    pub(super) x_tick_size: f64,
    /// Tick label size of the vertical axis, in pixels.
    pub(super) y_tick_size: f64,
    /// Axis label font.
    pub(super) desc: TextStyle<'static>,
    /// Horizontal axis label.
    pub(super) x_desc: String,
    /// Vertical axis label.
    pub(super) y_desc: String,
    /// Ties the frame to the labels it was made for.
    _text: std::marker::PhantomData<&'t str>,
}

/// Tick label size at scale 1, in pixels.
pub(super) const TICK_PX: f64 = 16.0;

/// Axis label size at scale 1, in pixels.
pub(super) const DESC_PX: f64 = 19.0;

impl<'t> Frame<'t> {
    /// Fonts at scale `s` for the given axis labels.
    pub(super) fn new(s: f64, nudge: Nudge, x_desc: &'t str, y_desc: &'t str) -> Self {
        Frame {
            s,
            nudge,
            x_tick_size: TICK_PX * s,
            y_tick_size: TICK_PX * s,
            desc: font(DESC_PX * s, false),
            x_desc: x_desc.to_string(),
            y_desc: y_desc.to_string(),
            _text: std::marker::PhantomData,
        }
    }

    /// Tick mark length; plotters puts tick labels at twice this from the axis.
    pub(super) fn tick_len(&self) -> i32 {
        px(self.s, 5.0)
    }

    /// Height of the label area under the plot: ticks, tick labels, axis label.
    pub(super) fn x_area(&self) -> i32 {
        let desc = if self.x_desc.is_empty() {
            0
        } else {
            px(self.s, 8.0 + DESC_PX * 1.15)
        };
        2 * self.tick_len() + (self.x_tick_size * 1.15).round() as i32 + desc + px(self.s, 4.0)
    }

    /// Width of a vertical axis' label area for these tick labels and axis label.
    pub(super) fn y_area<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        labels: &[String],
        y_desc: &str,
    ) -> DrawResult<i32> {
        let style = font(self.y_tick_size, false);
        let mut widest = 0;
        for l in labels {
            widest = widest.max(text_size(area, l, &style)?.0);
        }
        let desc = if y_desc.is_empty() {
            0
        } else {
            px(self.s, 10.0 + DESC_PX * 1.15)
        };
        Ok(2 * self.tick_len() + widest + desc + px(self.s, 4.0))
    }

    /// Margins around the chart (top, bottom, left, right).
    pub(super) fn margins(&self) -> (i32, i32, i32, i32) {
        (
            px(self.s, 12.0),
            px(self.s, 4.0),
            px(self.s, 4.0),
            px(self.s, 24.0),
        )
    }

    /// Lays out a chart on `area` (draws nothing), with `extra` = `(right, top)` more pixels of
    /// margin on the right and at the top (room for a legend).
    pub(super) fn build<'a, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
        x: Axis,
        y: Axis,
        (extra_right, extra_top): (i32, i32),
    ) -> DrawResult<Chart<'a, DB>> {
        let (top, bottom, left, right) = self.margins();
        let y_area = self.y_area(area, &y.labels, &self.y_desc)?;
        ChartBuilder::on(area)
            .margin_top(top + extra_top.max(0))
            .margin_bottom(bottom)
            .margin_left(left)
            .margin_right(right.max(extra_right))
            .x_label_area_size(self.x_area())
            .y_label_area_size(y_area)
            .build_cartesian_2d(x, y)
            .map_err(de)
    }

    /// Draws axes, tick labels, axis labels and (optionally) the grid of `chart`.
    pub(super) fn mesh<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<'_, DB>,
        x_grid: bool,
        y_grid: bool,
    ) -> DrawResult {
        let x_axis = chart.as_coord_spec().x_spec().clone();
        let y_axis = chart.as_coord_spec().y_spec().clone();
        let (nx, ny) = (x_axis.ticks.len().max(1), y_axis.ticks.len().max(1));
        let x_fmt = move |v: &f64| x_axis.label(*v);
        let y_fmt = move |v: &f64| y_axis.label(*v);
        let mut mesh = chart.configure_mesh();
        mesh.x_labels(nx)
            .y_labels(ny)
            .max_light_lines(0)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .x_label_style(font(self.x_tick_size, false))
            .y_label_style(font(self.y_tick_size, false))
            .y_label_offset(self.nudge.dy(self.y_tick_size, VPos::Center))
            .axis_desc_style(self.desc.clone())
            .set_all_tick_mark_size(self.tick_len())
            .bold_line_style(GRID_GREY)
            .axis_style(BLACK);
        if !self.x_desc.is_empty() {
            mesh.x_desc(self.x_desc.as_str());
        }
        if !self.y_desc.is_empty() {
            mesh.y_desc(self.y_desc.as_str());
        }
        if !x_grid {
            mesh.disable_x_mesh();
        }
        if !y_grid {
            mesh.disable_y_mesh();
        }
        mesh.draw().map_err(de)
    }
}

/// Number of ticks that fits `pixels` at one tick per `spacing` pixels (at scale `s`).
pub(super) fn tick_count(pixels: u32, spacing: f64, s: f64) -> usize {
    ((f64::from(pixels) / (spacing * s)) as usize).clamp(2, 12)
}

/// A pixel rectangle `(x0, y0, x1, y1)`, inclusive, relative to the plotting area.
pub(super) type PixRect = (i32, i32, i32, i32);

/// Pixel rectangle of a data-space box (corners in either order) relative to the plotting area.
pub(super) fn pix_rect<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    a: (f64, f64),
    b: (f64, f64),
) -> PixRect {
    let base = chart.plotting_area().get_base_pixel();
    let (ax, ay) = chart.backend_coord(&a);
    let (bx, by) = chart.backend_coord(&b);
    (
        ax.min(bx) - base.0,
        ay.min(by) - base.1,
        ax.max(bx) - base.0,
        ay.max(by) - base.1,
    )
}

/// Overlap of two inclusive rectangles in pixels (a degenerate rectangle inside counts 1).
pub(super) fn overlap(a: PixRect, b: PixRect) -> i64 {
    let w = i64::from(a.2.min(b.2) - a.0.max(b.0) + 1).max(0);
    let h = i64::from(a.3.min(b.3) - a.1.max(b.1) + 1).max(0);
    w * h
}

#[cfg(test)]
mod tests {
    use super::min_span_range;
    use crate::{Colour, Draw, Series, SeriesStyle};

    fn series(y: &[f64], draw: Draw) -> Series {
        Series {
            label: String::new(),
            x: (0..y.len()).map(|i| i as f64).collect(),
            y: y.to_vec(),
            style: SeriesStyle {
                draw,
                colour: Colour::Palette(0),
            },
        }
    }

    /// A governed speed 102.92–103.07 1/min gets a ±1 % axis around its middle; a trace spanning
    /// more than 2 %, values about zero and a flat zero keep the automatic axis; an event's
    /// abscissa does not count, a limit does.
    #[test]
    fn a_near_constant_trace_gets_a_minimum_span() {
        let held = series(&[103.07, 102.92, 103.0], Draw::Line);
        let (lo, hi) = min_span_range(std::slice::from_ref(&held), 0.02).unwrap();
        let mid = 0.5 * (103.07 + 102.92);
        assert!((lo - 0.99 * mid).abs() < 1e-9 && (hi - 1.01 * mid).abs() < 1e-9);
        let event = series(&[0.0], Draw::Events);
        assert_eq!(min_span_range(&[held.clone(), event], 0.02), Some((lo, hi)));
        let limit = series(&[110.0, f64::NAN], Draw::UpperLimit);
        assert_eq!(min_span_range(&[held, limit], 0.02), None);
        assert_eq!(
            min_span_range(&[series(&[92.0, 96.0], Draw::Line)], 0.02),
            None
        );
        assert_eq!(
            min_span_range(&[series(&[-1e-3, 1e-3], Draw::Line)], 0.02),
            None
        );
        assert_eq!(
            min_span_range(&[series(&[0.0, 0.0], Draw::Line)], 0.02),
            None
        );
        assert_eq!(
            min_span_range(&[series(&[f64::NAN], Draw::Line)], 0.02),
            None
        );
    }
}
