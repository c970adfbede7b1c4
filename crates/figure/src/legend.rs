//! Legends: measured boxes placed where they hide no data.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{overlap, Chart, PixRect};
use super::backend::{de, DrawResult, Nudge};
use super::fonts::{font, px, text_size};
use super::marks::Look;
use super::{Stroke, MISSING_GREY};

/// The sample drawn left of a legend entry's text.
#[derive(Debug, Clone, Copy)]
pub(super) enum Sample {
    /// A series: its line and marker.
    Series(Look),
    /// A filled swatch (bar groups).
    Swatch(RGBColor),
    /// A limit: a dashed line over a light band.
    Band(Look),
    /// Hatched grey (heat-map cells without a value).
    Hatched,
    /// No sample: a line of explanation (e.g. what a cell label means).
    Note,
}

/// Where a legend goes.
#[derive(Debug, Clone, Copy)]
pub(super) enum Placement {
    /// Inside the plot at a corner.
    Corner(Corner),
    /// Right of the plot, top-aligned (the chart was laid out with room for it).
    Outside,
    /// Above the plot, right-aligned (the chart was laid out with room for it).
    Above,
}

/// A corner of the plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Corner {
    /// Top right.
    UpperRight,
    /// Top left.
    UpperLeft,
    /// Bottom right.
    LowerRight,
    /// Bottom left.
    LowerLeft,
}

/// Corners tried for the legend, in order of preference.
pub(super) const CORNERS: [Corner; 4] = [
    Corner::UpperRight,
    Corner::UpperLeft,
    Corner::LowerRight,
    Corner::LowerLeft,
];

/// What a legend must not hide, in pixels of the plotting area.
#[derive(Debug, Clone, Default)]
pub(super) struct Obstacles {
    /// Data: series and markers, bars.
    pub(super) data: Vec<PixRect>,
    /// Reference lines: limits and events.
    pub(super) references: Vec<PixRect>,
}

/// How much of each kind of obstacle a legend box hides [px²].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Hidden {
    /// Of the data.
    pub(super) data: i64,
    /// Of the reference lines.
    pub(super) references: i64,
}

impl Hidden {
    /// Nothing hidden.
    fn none(self) -> bool {
        self.data == 0 && self.references == 0
    }
}

/// A legend: entries and box geometry in pixels.
pub(super) struct Legend {
    /// Entries: text and sample.
    entries: Vec<(String, Sample)>,
    /// Label font.
    font: TextStyle<'static>,
    /// Label font size in pixels.
    size: f64,
    /// Box width.
    w: i32,
    /// Box height.
    h: i32,
    /// Width of the sample column.
    sample: i32,
    /// Inner margin.
    margin: i32,
    /// Height of one entry.
    row: i32,
    /// Distance kept from the plot's edges and from data.
    gap: i32,
}

impl Legend {
    /// The legend for these entries (entries with empty text are dropped); `None` if none is
    /// left.
    pub(super) fn measure<DB: DrawingBackend>(
        area: &DrawingArea<DB, Shift>,
        entries: Vec<(String, Sample)>,
        s: f64,
    ) -> DrawResult<Option<Self>> {
        let entries: Vec<(String, Sample)> =
            entries.into_iter().filter(|(t, _)| !t.is_empty()).collect();
        if entries.is_empty() {
            return Ok(None);
        }
        let size = 16.0 * s;
        let font = font(size, false);
        let mut widest = 0;
        for (t, _) in &entries {
            widest = widest.max(text_size(area, t, &font)?.0);
        }
        let sample = px(s, 30.0);
        let margin = px(s, 8.0);
        let row = (1.4 * size).round() as i32;
        Ok(Some(Legend {
            w: 2 * margin + sample + px(s, 8.0) + widest,
            h: 2 * margin + row * entries.len() as i32,
            entries,
            font,
            size,
            sample,
            margin,
            row,
            gap: px(s, 6.0),
        }))
    }

    /// The box at `corner` of a plotting area of `dims`, relative to the plotting area.
    pub(super) fn rect(&self, corner: Corner, (aw, ah): (u32, u32)) -> PixRect {
        let (aw, ah) = (aw as i32, ah as i32);
        let x = match corner {
            Corner::UpperLeft | Corner::LowerLeft => self.gap,
            Corner::UpperRight | Corner::LowerRight => aw - self.w - self.gap,
        };
        let y = match corner {
            Corner::UpperLeft | Corner::UpperRight => self.gap,
            Corner::LowerLeft | Corner::LowerRight => ah - self.h - self.gap,
        };
        (x, y, x + self.w, y + self.h)
    }

    /// The corner hiding the least of `obstacles` — data first, then reference lines (limits,
    /// events) — and how much of each it hides.
    pub(super) fn best<DB: DrawingBackend>(
        &self,
        chart: &Chart<'_, DB>,
        obstacles: &Obstacles,
    ) -> (Corner, Hidden) {
        let dims = chart.plotting_area().dim_in_pixel();
        let g = self.gap;
        let hidden =
            |r: PixRect, of: &[PixRect]| -> i64 { of.iter().map(|&o| overlap(o, r)).sum() };
        let score = |c: Corner| {
            let r = self.rect(c, dims);
            let r = (r.0 - g, r.1 - g, r.2 + g, r.3 + g);
            (
                c,
                Hidden {
                    data: hidden(r, &obstacles.data),
                    references: hidden(r, &obstacles.references),
                },
            )
        };
        // The least hidden corner, the first in `CORNERS` order on ties.
        CORNERS[1..]
            .iter()
            .map(|&c| score(c))
            .fold(score(CORNERS[0]), |best, next| {
                if (next.1.data, next.1.references) < (best.1.data, best.1.references) {
                    next
                } else {
                    best
                }
            })
    }

    /// The high end of a value axis over `lo..` that leaves room for the legend above `top` (the
    /// highest datum), or `None` if the legend would take more than half of the plot's height.
    pub(super) fn headroom<DB: DrawingBackend>(
        &self,
        chart: &Chart<'_, DB>,
        lo: f64,
        top: f64,
    ) -> Option<f64> {
        let (_, ah) = chart.plotting_area().dim_in_pixel();
        let f = f64::from(self.h + 3 * self.gap) / f64::from(ah.max(1));
        (f < 0.65 && top > lo).then(|| (top - f * lo) / (1.0 - f))
    }

    /// Lays out a chart so that the legend hides nothing: in a free corner; else, for an
    /// automatic value axis (`auto_top` is the highest datum), with the axis extended upwards;
    /// else right of the plot if the plot keeps at least half its width, or above it if it keeps
    /// at least 60 % of its height (a full-height event line crosses every corner of a narrow
    /// panel), whichever takes the smaller share of the plot; else in a corner that hides only reference lines, of the chart as laid
    /// out or extended upwards; else in the corner hiding least. `build(y_range, (extra_right,
    /// extra_top))` lays out the chart with that much more margin.
    pub(super) fn fit<'a, DB, B, O>(
        &self,
        yr: (f64, f64),
        auto_top: Option<f64>,
        build: B,
        obstacles: O,
    ) -> DrawResult<(Chart<'a, DB>, (f64, f64), Placement)>
    where
        DB: DrawingBackend + 'a,
        B: Fn((f64, f64), (i32, i32)) -> DrawResult<Chart<'a, DB>>,
        O: Fn(&Chart<'a, DB>) -> Obstacles,
    {
        let chart = build(yr, (0, 0))?;
        let (corner, hidden) = self.best(&chart, &obstacles(&chart));
        if hidden.none() {
            return Ok((chart, yr, Placement::Corner(corner)));
        }
        let mut taller = None;
        if let Some(hi) = auto_top.and_then(|top| self.headroom(&chart, yr.0, top)) {
            let t = build((yr.0, hi), (0, 0))?;
            let (c, h) = self.best(&t, &obstacles(&t));
            if h.none() {
                return Ok((t, (yr.0, hi), Placement::Corner(c)));
            }
            taller = Some((t, (yr.0, hi), c, h));
        }
        // Right of or above the plot, whichever takes the smaller share of it.
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let (extra, band) = (self.w + 2 * self.gap, self.h + self.gap);
        let (outside, above) = (2 * extra <= pw as i32, 5 * band <= 2 * ph as i32);
        let wider = i64::from(extra) * i64::from(ph) > i64::from(band) * i64::from(pw);
        if outside && !(above && wider) {
            return Ok((build(yr, (extra, 0))?, yr, Placement::Outside));
        }
        if above {
            return Ok((build(yr, (0, band))?, yr, Placement::Above));
        }
        if hidden.data == 0 {
            return Ok((chart, yr, Placement::Corner(corner)));
        }
        if let Some((t, yr_t, c, h)) = taller {
            if h.data == 0 {
                return Ok((t, yr_t, Placement::Corner(c)));
            }
        }
        Ok((chart, yr, Placement::Corner(corner)))
    }

    /// Draws the legend of `chart` (laid out on `area`) at `place`.
    pub(super) fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        chart: &Chart<'_, DB>,
        place: Placement,
        nudge: Nudge,
    ) -> DrawResult {
        let base = area.get_base_pixel();
        let plot = chart.plotting_area().get_base_pixel();
        let (pw, _) = chart.plotting_area().dim_in_pixel();
        let (dx, dy) = (plot.0 - base.0, plot.1 - base.1);
        let corner = match place {
            Placement::Corner(c) => {
                let r = self.rect(c, chart.plotting_area().dim_in_pixel());
                (r.0 + dx, r.1 + dy)
            }
            Placement::Outside => (dx + pw as i32 + 2 * self.gap, dy),
            Placement::Above => (dx + pw as i32 - self.w, dy - self.h - self.gap),
        };
        self.draw_at(area, corner, nudge)
    }

    /// Width and height of the box in pixels.
    pub(super) fn dims(&self) -> (i32, i32) {
        (self.w, self.h)
    }

    /// Draws the legend with its top-left corner at `(x0, y0)` of `area`.
    pub(super) fn draw_at<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (x0, y0): (i32, i32),
        nudge: Nudge,
    ) -> DrawResult {
        let (x1, y1) = (x0 + self.w, y0 + self.h);
        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], WHITE.filled()))
            .map_err(de)?;
        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))
            .map_err(de)?;
        let text = self.font.pos(Pos::new(HPos::Left, VPos::Center));
        let sx = x0 + self.margin;
        for (i, (label, sample)) in self.entries.iter().enumerate() {
            let cy = y0 + self.margin + self.row * i as i32 + self.row / 2;
            self.sample(area, *sample, (sx, cy))?;
            let tx = sx + self.sample + self.margin;
            area.draw_text(label, &text, (tx, cy + nudge.dy(self.size, VPos::Center)))
                .map_err(de)?;
        }
        Ok(())
    }

    /// Draws one sample with its left end at `(sx, cy)` (vertically centred).
    fn sample<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        sample: Sample,
        (sx, cy): (i32, i32),
    ) -> DrawResult {
        let half = self.row / 3;
        let ex = sx + self.sample;
        match sample {
            Sample::Series(look) => {
                stroke_sample(area, look, (sx, ex), cy, half)?;
                if let Some(m) = look.marker((sx + self.sample / 2, cy)) {
                    area.draw(&m).map_err(de)?;
                }
            }
            Sample::Swatch(colour) => {
                area.draw(&Rectangle::new(
                    [(sx, cy - half), (ex, cy + half)],
                    colour.filled(),
                ))
                .map_err(de)?;
            }
            Sample::Band(look) => {
                area.draw(&Rectangle::new(
                    [(sx, cy - half), (ex, cy)],
                    look.colour.mix(BAND_ALPHA).filled(),
                ))
                .map_err(de)?;
                stroke_sample(area, look, (sx, ex), cy, half)?;
            }
            Sample::Hatched => {
                hatch_box(area, (sx, cy - half, ex, cy + half), px_hatch(self.size))?;
            }
            Sample::Note => {}
        }
        Ok(())
    }
}

/// Opacity of a limit's band.
pub(super) const BAND_ALPHA: f64 = 0.12;

/// Hatch spacing for a legend of text size `size`.
fn px_hatch(size: f64) -> i32 {
    (0.45 * size).round().max(4.0) as i32
}

/// A legend's line sample for `look` from `sx` to `ex` at height `cy` (steps rise by `half`).
fn stroke_sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    look: Look,
    (sx, ex): (i32, i32),
    cy: i32,
    half: i32,
) -> DrawResult {
    let style = look.line();
    match look.stroke {
        Stroke::None => Ok(()),
        Stroke::Solid => area
            .draw(&PathElement::new(vec![(sx, cy), (ex, cy)], style))
            .map_err(de),
        Stroke::Dashed => area
            .draw(&DashedPathElement::new(
                vec![(sx, cy), (ex, cy)],
                6,
                4,
                style,
            ))
            .map_err(de),
        Stroke::Steps => {
            let m = (sx + ex) / 2;
            let h = half / 2;
            area.draw(&PathElement::new(
                vec![(sx, cy + h), (m, cy + h), (m, cy - h), (ex, cy - h)],
                style,
            ))
            .map_err(de)
        }
    }
}

/// Grey box `(x0, y0, x1, y1)` with dark diagonal hatching every `step` pixels and a black edge.
pub(super) fn hatch_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x0, y0, x1, y1): PixRect,
    step: i32,
) -> DrawResult {
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], MISSING_GREY.filled()))
        .map_err(de)?;
    for (a, b) in hatch_lines((x0, y0, x1, y1), step) {
        area.draw(&PathElement::new(vec![a, b], HATCH_INK.stroke_width(1)))
            .map_err(de)?;
    }
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))
        .map_err(de)
}

/// Colour of hatch lines.
pub(super) const HATCH_INK: RGBColor = RGBColor(110, 110, 110);

/// Diagonal hatch segments (lower left to upper right) across a pixel box, `step` apart.
pub(super) fn hatch_lines((x0, y0, x1, y1): PixRect, step: i32) -> Vec<((i32, i32), (i32, i32))> {
    let (w, h) = (x1 - x0, y1 - y0);
    let step = step.max(2);
    let mut out = Vec::new();
    let mut k = step;
    while k < w + h {
        // The line x + (y1 - y) = k from the lower-left corner, clipped to the box.
        let a = if k <= h {
            (x0, y1 - k)
        } else {
            (x0 + k - h, y0)
        };
        let b = if k <= w {
            (x0 + k, y1)
        } else {
            (x1, y1 - (k - w))
        };
        out.push((a, b));
        k += step;
    }
    out
}
