//! Line / point figures: panels of series on a grid, lines clipped to the axes.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{
    drawable_range, extent, padded, pix_rect, tick_count, Axis, Chart, Frame, PixRect,
};
use super::backend::{de, DrawResult, Nudge, Plot};
use super::fonts::{px, scale, titled, titled_block};
use super::legend::{Legend, Obstacles, Placement, Sample, BAND_ALPHA};
use super::marks::{steps, Look};
use super::{Draw, Figure, Marker, Panel, Stroke};

impl Plot for Figure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn check(&self) -> Result<(), String> {
        let (rows, cols) = self.layout;
        if rows == 0 || cols == 0 {
            return Err(format!("layout {rows}×{cols} has no cells"));
        }
        if self.panels.len() > rows * cols {
            return Err(format!(
                "{} panels do not fit a {rows}×{cols} layout",
                self.panels.len()
            ));
        }
        for (i, p) in self.panels.iter().enumerate() {
            for se in &p.series {
                if se.x.len() != se.y.len() {
                    return Err(format!(
                        "panel {i} ({:?}), series {:?}: {} x values but {} y values",
                        p.title,
                        se.label,
                        se.x.len(),
                        se.y.len()
                    ));
                }
            }
            if let Some(r) = p.y_range {
                drawable_range(&format!("panel {i} ({:?}): y", p.title), r)?;
            }
            if let Some(r) = p.x_range {
                drawable_range(&format!("panel {i} ({:?}): x", p.title), r)?;
            }
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, nudge: Nudge) -> DrawResult {
        let s = scale(self.size);
        root.fill(&WHITE).map_err(de)?;
        let body = titled(root, &self.title, 28.0 * s, px(s, 10.0), nudge)?;
        let cells = body.split_evenly(self.layout);
        // Every panel reserves as many title lines as the longest, so plots stay aligned.
        let lines = self
            .panels
            .iter()
            .map(|p| p.title.lines().count())
            .max()
            .unwrap_or(0);
        for (panel, cell) in self.panels.iter().zip(&cells) {
            draw_panel(cell, panel, s, nudge, lines)?;
        }
        Ok(())
    }
}

/// The runs of consecutive finite points of a series.
pub(super) fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            run.push((a, b));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// Parameters `(t0, t1)` of the part of segment `p`–`q` inside the box (Liang–Barsky), if any.
pub(super) fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<(f64, f64)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (pk, qk) in [
        (-dx, p.0 - x0),
        (dx, x1 - p.0),
        (-dy, p.1 - y0),
        (dy, y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// The parts of a polyline inside the box, as polylines.
pub(super) fn clip_polyline(
    run: &[(f64, f64)],
    xr: (f64, f64),
    yr: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let at = |p: (f64, f64), q: (f64, f64), t: f64| (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in run.windows(2) {
        let (p, q) = (w[0], w[1]);
        match clip_segment(p, q, xr, yr) {
            Some((t0, t1)) => {
                // A segment that starts inside continues the current polyline.
                if t0 > 0.0 || cur.is_empty() {
                    if cur.len() >= 2 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(if t0 > 0.0 { at(p, q, t0) } else { p });
                }
                cur.push(if t1 < 1.0 { at(p, q, t1) } else { q });
                if t1 < 1.0 {
                    out.push(std::mem::take(&mut cur));
                }
            }
            None => {
                if cur.len() >= 2 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Whether `p` lies in the box.
pub(super) fn inside(p: (f64, f64), (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> bool {
    (x0..=x1).contains(&p.0) && (y0..=y1).contains(&p.1)
}

/// Pixel footprints of a panel's data for legend placement: markers, and samples every few
/// pixels along the lines.
pub(super) fn series_obstacles<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    lines: &[Vec<Vec<(f64, f64)>>],
    dots: &[Vec<(f64, f64)>],
    xr: (f64, f64),
    yr: (f64, f64),
) -> Vec<PixRect> {
    let mut out = Vec::new();
    for p in dots.iter().flatten().filter(|p| inside(**p, xr, yr)) {
        let r = pix_rect(chart, *p, *p);
        out.push((r.0 - 4, r.1 - 4, r.2 + 4, r.3 + 4));
    }
    for run in lines.iter().flatten() {
        for line in clip_polyline(run, xr, yr) {
            for w in line.windows(2) {
                let a = pix_rect(chart, w[0], w[0]);
                let b = pix_rect(chart, w[1], w[1]);
                let len = f64::from((b.0 - a.0).abs() + (b.1 - a.1).abs());
                let n = (len / 4.0).ceil().max(1.0) as i32;
                for k in 0..=n {
                    let x = a.0 + (b.0 - a.0) * k / n;
                    let y = a.1 + (b.1 - a.1) * k / n;
                    out.push((x, y, x, y));
                }
            }
        }
    }
    out
}

/// A panel's series resolved for drawing: the looks, the lines (in data space, before
/// clipping) and the marker positions, plus the data extents.
struct Resolved {
    /// Look of each series.
    looks: Vec<Look>,
    /// Polylines of each series (steps expanded; limits and events become lines once the axes
    /// are known, so they are empty here).
    lines: Vec<Vec<Vec<(f64, f64)>>>,
    /// Marker positions of each series.
    dots: Vec<Vec<(f64, f64)>>,
    /// Extent of the abscissae of data and events.
    x_data: Option<(f64, f64)>,
    /// Extent of the ordinates of data and limits.
    y_data: Option<(f64, f64)>,
}

impl Resolved {
    /// Resolves `panel`'s series at scale `s`.
    fn new(panel: &Panel, s: f64) -> Self {
        let width = px(s, 2.0).max(1) as u32;
        let radius = px(s, 4.0).max(2);
        let mut looks = Vec::new();
        let (mut lines, mut dots) = (Vec::new(), Vec::new());
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for se in &panel.series {
            let (stroke, marker) = se.style.draw.look();
            looks.push(Look {
                stroke,
                marker,
                colour: se.style.colour.rgb(),
                width,
                radius,
                outline: false,
            });
            let runs = finite_runs(&se.x, &se.y);
            match se.style.draw {
                Draw::Events => {
                    xs.extend(se.x.iter().copied().filter(|v| v.is_finite()));
                    lines.push(Vec::new());
                    dots.push(Vec::new());
                    continue;
                }
                Draw::UpperLimit | Draw::LowerLimit => {
                    ys.extend(se.y.iter().copied().filter(|v| v.is_finite()).take(1));
                    lines.push(Vec::new());
                    dots.push(Vec::new());
                    continue;
                }
                Draw::Line | Draw::Points | Draw::LineAndPoints | Draw::Styled(..) => {}
            }
            for p in runs.iter().flatten() {
                xs.push(p.0);
                ys.push(p.1);
            }
            let line: Vec<Vec<(f64, f64)>> = match stroke {
                Stroke::None => Vec::new(),
                Stroke::Steps => runs.iter().map(|r| steps(r)).collect(),
                Stroke::Solid | Stroke::Dashed => runs.clone(),
            };
            if stroke == Stroke::Steps {
                for l in &line {
                    xs.extend(l.iter().map(|p| p.0));
                }
            }
            lines.push(line);
            dots.push(if marker == Marker::None {
                Vec::new()
            } else {
                runs.into_iter().flatten().collect()
            });
        }
        Resolved {
            looks,
            lines,
            dots,
            x_data: extent(xs.into_iter()),
            y_data: extent(ys.into_iter()),
        }
    }

    /// The limit lines of `panel` across the axes' box and its event lines over the vertical
    /// range `yr` of the chart (legend obstacles: a legend covers no data, no limit and no event
    /// line, in head room made for it too).
    fn reference_lines(
        &self,
        panel: &Panel,
        xr: (f64, f64),
        yr: (f64, f64),
    ) -> Vec<Vec<(f64, f64)>> {
        let mut out: Vec<Vec<(f64, f64)>> = panel
            .series
            .iter()
            .filter(|se| matches!(se.style.draw, Draw::UpperLimit | Draw::LowerLimit))
            .filter_map(|se| se.y.iter().copied().find(|v| v.is_finite()))
            .map(|y| vec![(xr.0, y), (xr.1, y)])
            .collect();
        out.extend(
            panel
                .series
                .iter()
                .filter(|se| se.style.draw == Draw::Events)
                .flat_map(|se| se.x.iter().copied().filter(|v| v.is_finite()))
                .map(|x| vec![(x, yr.0), (x, yr.1)]),
        );
        out
    }
}

/// Draws one panel into `cell`.
fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    s: f64,
    nudge: Nudge,
    title_lines: usize,
) -> DrawResult {
    let pad = px(s, 8.0);
    let area = cell.margin(pad, pad, pad, pad);
    // A panel's title is centred in its cell: only the figure's title keeps the side margin.
    let title = (24.0 * s, px(s, 4.0), 0.0);
    let body = titled_block(&area, &panel.title, title, nudge, title_lines)?;
    let res = Resolved::new(panel, s);
    let xr = panel.x_range.unwrap_or_else(|| padded(res.x_data));
    let yr = panel.y_range.unwrap_or_else(|| padded(res.y_data));
    drawable_range("x", xr)?;
    drawable_range("y", yr)?;

    let frame = Frame::new(s, nudge, &panel.x_label, &panel.y_label);
    let (bw, bh) = body.dim_in_pixel();
    let ny = tick_count(bh, 42.0, s);
    let entries = panel
        .series
        .iter()
        .zip(&res.looks)
        .map(|(se, &look)| {
            let sample = match se.style.draw {
                Draw::UpperLimit | Draw::LowerLimit => Sample::Band(look),
                Draw::Line
                | Draw::Points
                | Draw::LineAndPoints
                | Draw::Styled(..)
                | Draw::Events => Sample::Series(look),
            };
            (se.label.clone(), sample)
        })
        .collect();
    let legend = Legend::measure(&body, entries, s)?;

    // Whole-number abscissae (years, counts) get at most one tick per unit: no "2026.5".
    let whole = panel
        .series
        .iter()
        .flat_map(|se| &se.x)
        .all(|x| x.fract() == 0.0);
    let units = (xr.1 - xr.0).floor().max(1.0) as usize + 1;
    let build = |yr: (f64, f64), extra: (i32, i32)| {
        let nx = tick_count(bw.saturating_sub(extra.0.max(0) as u32), 80.0, s);
        let nx = if whole { nx.min(units) } else { nx };
        frame.build(
            &body,
            Axis::numeric(xr.0, xr.1, nx),
            Axis::numeric(yr.0, yr.1, ny),
            extra,
        )
    };
    let (mut chart, yr, place) = match &legend {
        None => (build(yr, (0, 0))?, yr, None),
        Some(lg) => {
            let auto_top = res.y_data.filter(|_| panel.y_range.is_none()).map(|d| d.1);
            // Event lines are obstacles over the whole height they are drawn at (in head room
            // made for the legend too).
            let obstacles = |c: &Chart<'_, DB>| {
                let r = c.as_coord_spec().y_spec().range();
                let cyr = (r.start, r.end);
                let refs = vec![res.reference_lines(panel, xr, cyr)];
                Obstacles {
                    data: series_obstacles(c, &res.lines, &res.dots, xr, cyr),
                    references: series_obstacles(c, &refs, &[], xr, cyr),
                }
            };
            let (chart, yr, place) = lg.fit(yr, auto_top, build, obstacles)?;
            (chart, yr, Some(place))
        }
    };
    frame.mesh(&mut chart, true, true)?;
    draw_references(&chart, panel, &res.looks, xr, yr, None)?;
    draw_data(&chart, &res, xr, yr)?;

    if res.y_data.is_none() {
        let (x, y) = chart.backend_coord(&((xr.0 + xr.1) / 2.0, (yr.0 + yr.1) / 2.0));
        let base = body.get_base_pixel();
        let style = frame.desc.pos(Pos::new(HPos::Center, VPos::Center));
        let dy = nudge.dy(19.0 * s, VPos::Center);
        body.draw_text("no finite data", &style, (x - base.0, y - base.1 + dy))
            .map_err(de)?;
    }
    if let (Some(lg), Some(place)) = (legend, place) {
        lg.draw(&body, &chart, place, nudge)?;
        // A legend that could go nowhere clear of the event lines does not hide them: those
        // crossing it are drawn again, over it.
        if let Placement::Corner(c) = place {
            let r = lg.rect(c, chart.plotting_area().dim_in_pixel());
            draw_references(&chart, panel, &res.looks, xr, yr, Some(r))?;
        }
    }
    Ok(())
}

/// Draws the limits (band, then dashed line) and events (dashed vertical lines) of `panel`; with
/// `crossing` (a box in pixels of the plotting area), only the event lines crossing it.
fn draw_references<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    panel: &Panel,
    looks: &[Look],
    xr: (f64, f64),
    yr: (f64, f64),
    crossing: Option<PixRect>,
) -> DrawResult {
    let area = chart.plotting_area();
    let dash = |l: Vec<(f64, f64)>, look: &Look| {
        let w = look.width.max(2);
        DashedPathElement::new(l, 3 * w, 2 * w, look.line())
    };
    for (se, look) in panel.series.iter().zip(looks) {
        let first = se.y.iter().copied().find(|v| v.is_finite());
        match (se.style.draw, first) {
            (Draw::UpperLimit | Draw::LowerLimit, Some(y))
                if y >= yr.0 && y <= yr.1 && crossing.is_none() =>
            {
                let (lo, hi) = if se.style.draw == Draw::UpperLimit {
                    (y, yr.1)
                } else {
                    (yr.0, y)
                };
                let band = look.colour.mix(BAND_ALPHA).filled();
                area.draw(&Rectangle::new([(xr.0, lo), (xr.1, hi)], band))
                    .map_err(de)?;
                area.draw(&dash(vec![(xr.0, y), (xr.1, y)], look))
                    .map_err(de)?;
            }
            (Draw::Events, _) => {
                let crosses = |x: f64| {
                    let px = pix_rect(chart, (x, yr.0), (x, yr.0)).0;
                    crossing.is_none_or(|r| px >= r.0 && px <= r.2)
                };
                for &x in
                    se.x.iter()
                        .filter(|x| x.is_finite() && **x >= xr.0 && **x <= xr.1 && crosses(**x))
                {
                    area.draw(&dash(vec![(x, yr.0), (x, yr.1)], look))
                        .map_err(de)?;
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// Draws the data series: all lines first, then the markers on top.
fn draw_data<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    res: &Resolved,
    xr: (f64, f64),
    yr: (f64, f64),
) -> DrawResult {
    let area = chart.plotting_area();
    for (runs, look) in res.lines.iter().zip(&res.looks) {
        for l in runs.iter().flat_map(|r| clip_polyline(r, xr, yr)) {
            if look.stroke == Stroke::Dashed {
                let w = look.width.max(2);
                area.draw(&DashedPathElement::new(l, 4 * w, 3 * w, look.line()))
                    .map_err(de)?;
            } else {
                area.draw(&PathElement::new(l, look.line())).map_err(de)?;
            }
        }
    }
    for (dots, look) in res.dots.iter().zip(&res.looks) {
        for p in dots.iter().filter(|p| inside(**p, xr, yr)) {
            if let Some(m) = look.marker(*p) {
                area.draw(&m).map_err(de)?;
            }
        }
    }
    Ok(())
}
