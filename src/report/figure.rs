//! Figures: line/point panels, grouped bar charts and heat maps, each written as `stem.png` and
//! `stem.svg` from the same drawing code (generic over the plotters backend).
//!
//! Everything here is data-driven: callers hand over numbers, labels (axis labels carry their
//! units, e.g. `"ship speed [kn]"`) and colours; nothing knows about the plant.
//!
//! * Non-finite values never fail a render. A NaN or infinite point of a [`Series`] is skipped
//!   and breaks its line (so a point whose neighbours are both non-finite draws nothing in
//!   [`Draw::Line`] style); a panel without any finite point is drawn empty with the note
//!   "no finite data". A non-finite bar is not drawn. A non-finite heat-map value is drawn like a
//!   missing one (grey).
//! * Axis ranges are automatic, with a 5 % margin on each side (bar charts keep zero on the value
//!   axis and add the margin away from it); [`Panel::y_range`] fixes a panel's value axis, and
//!   data outside it is clipped.
//! * Legends (white box, black border) go where they hide no data: a free corner of the plot;
//!   else, for an automatic value axis, a corner freed by extending the axis upwards (if the
//!   legend takes at most 40 % of the height); else right of the plot; else (a plot too narrow
//!   for that) the corner hiding least.
//! * Text is sized for a 1200 × 800 figure (figure titles 28 px and panel titles 24 px, bold;
//!   axis labels 19 px; tick labels and legends 16 px) and scaled with the figure's size (×0.75
//!   to ×3).
//! * PNG text is rasterised from the embedded DejaVu Sans (registered once as "sans-serif");
//!   SVG text is drawn by the viewer's own sans-serif font, so its widths can differ slightly.
//! * PNG files are encoded by plotters' bitmap encoder from an in-memory RGB buffer into a
//!   temporary `.png` file beside the target, then renamed over it; SVG is built in memory and
//!   written with [`write_atomic`].

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontDesc, FontFamily, FontStyle};

use super::atomic::{one_line, output_path, replace_with, write_atomic, OutputError};

/// The Tableau 10 palette, indexed by [`Colour::Palette`].
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Fill of heat-map cells without a (finite) value.
const MISSING_GREY: RGBColor = RGBColor(200, 200, 200);

/// Grid lines.
const GRID_GREY: RGBColor = RGBColor(225, 225, 225);

/// A colour: an entry of the built-in Tableau 10 palette or an explicit RGB triple.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colour {
    /// Palette entry `i % 10` of Tableau 10 (blue, orange, green, red, purple, brown, pink, grey,
    /// olive, cyan).
    Palette(usize),
    /// An explicit colour.
    Rgb(u8, u8, u8),
}

impl Colour {
    /// The plotters colour.
    fn rgb(self) -> RGBColor {
        match self {
            Colour::Palette(i) => PALETTE[i % PALETTE.len()],
            Colour::Rgb(r, g, b) => RGBColor(r, g, b),
        }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Draw {
    /// A line through the points, in order.
    Line,
    /// A marker at each point.
    Points,
    /// A line and a marker at each point.
    LineAndPoints,
}

impl Draw {
    /// Whether a line is drawn.
    fn line(self) -> bool {
        matches!(self, Draw::Line | Draw::LineAndPoints)
    }

    /// Whether markers are drawn.
    fn points(self) -> bool {
        matches!(self, Draw::Points | Draw::LineAndPoints)
    }
}

/// The look of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeriesStyle {
    /// Line, markers or both.
    pub draw: Draw,
    /// Line and marker colour.
    pub colour: Colour,
}

/// One data series of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text; an empty label gives no legend entry.
    pub label: String,
    /// Abscissae (same length as `y`).
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// How it is drawn.
    pub style: SeriesStyle,
}

/// One plot of a [`Figure`].
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Title above the plot (may be empty).
    pub title: String,
    /// Horizontal axis label, with its unit, e.g. `"ship speed [kn]"`.
    pub x_label: String,
    /// Vertical axis label, with its unit.
    pub y_label: String,
    /// The data.
    pub series: Vec<Series>,
    /// A fixed value-axis range `(low, high)`; `None` for automatic.
    pub y_range: Option<(f64, f64)>,
}

/// A figure of panels on a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title above all panels (may be empty).
    pub title: String,
    /// Panels, filling the grid row by row; fewer than `rows × cols` leaves cells blank.
    pub panels: Vec<Panel>,
    /// Grid `(rows, cols)`.
    pub layout: (usize, usize),
    /// Image size `(width, height)` in pixels.
    pub size: (u32, u32),
}

impl Figure {
    /// A figure of one panel without its own title: axis labels with units, the series, the size.
    pub fn single(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
        size: (u32, u32),
    ) -> Self {
        Figure {
            title: title.into(),
            panels: vec![Panel {
                title: String::new(),
                x_label: x_label.into(),
                y_label: y_label.into(),
                series,
                y_range: None,
            }],
            layout: (1, 1),
            size,
        }
    }
}

/// One group of a [`BarChart`]: a value for every category, drawn in one colour.
#[derive(Debug, Clone, PartialEq)]
pub struct BarGroup {
    /// Legend text, e.g. `"baseline"`; an empty label gives no legend entry.
    pub label: String,
    /// One value per category, in the order of [`BarChart::categories`].
    pub values: Vec<f64>,
    /// Bar colour.
    pub colour: Colour,
}

/// A grouped bar chart: for each category, one bar per group side by side (a histogram is one
/// group over bin categories).
#[derive(Debug, Clone, PartialEq)]
pub struct BarChart {
    /// Title (may be empty).
    pub title: String,
    /// Category axis label, e.g. `"consumer"`.
    pub x_label: String,
    /// Value axis label, with its unit, e.g. `"fuel [t/day]"`.
    pub y_label: String,
    /// Category names along the horizontal axis; they shrink (down to 10 px) to fit their
    /// slot, so keep them short when there are many.
    pub categories: Vec<String>,
    /// The groups.
    pub groups: Vec<BarGroup>,
    /// Image size `(width, height)` in pixels.
    pub size: (u32, u32),
}

/// A heat map over an `x × y` grid of cells, coloured by value (viridis) with a colour bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Title (may be empty).
    pub title: String,
    /// Horizontal axis label, with its unit.
    pub x_label: String,
    /// Vertical axis label, with its unit.
    pub y_label: String,
    /// Colour-bar label, with its unit, e.g. `"net saving [%]"`.
    pub value_label: String,
    /// Cell centres along the horizontal axis, strictly increasing.
    pub x: Vec<f64>,
    /// Cell centres along the vertical axis, strictly increasing.
    pub y: Vec<f64>,
    /// `values[iy][ix]` for the cell at `(x[ix], y[iy])`; `None` (or a non-finite value) is drawn
    /// grey.
    pub values: Vec<Vec<Option<f64>>>,
    /// Optional per-cell text, same shape as `values`; an empty string draws nothing. The text is
    /// shrunk and wrapped at spaces to fit its cell.
    pub labels: Option<Vec<Vec<String>>>,
    /// Legend text under the colour bar for the grey cells, e.g. `"infeasible"`; empty for none.
    pub missing_label: String,
    /// Image size `(width, height)` in pixels.
    pub size: (u32, u32),
}

/// Renders `fig` to `dir/stem.png` and `dir/stem.svg`, each replaced atomically.
pub fn render(fig: &Figure, dir: &Path, stem: &str) -> Result<(), OutputError> {
    write_png_svg(fig, dir, stem)
}

/// Renders a grouped bar chart to `dir/stem.png` and `dir/stem.svg`, each replaced atomically.
pub fn render_bars(chart: &BarChart, dir: &Path, stem: &str) -> Result<(), OutputError> {
    write_png_svg(chart, dir, stem)
}

/// Renders a heat map to `dir/stem.png` and `dir/stem.svg`, each replaced atomically.
pub fn render_heatmap(map: &Heatmap, dir: &Path, stem: &str) -> Result<(), OutputError> {
    write_png_svg(map, dir, stem)
}

// ---------------------------------------------------------------------------------------------
// Output

/// Something drawable on any plotters backend.
trait Plot {
    /// Image size in pixels.
    fn size(&self) -> (u32, u32);
    /// Checks the data's shape; the message says what is wrong.
    fn check(&self) -> Result<(), String>;
    /// Draws onto `root` (the whole image), nudging text by `nudge`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, nudge: Nudge) -> DrawResult;
}

/// Vertical correction of text drawn by plotters 0.3.7's `ab_glyph` rasteriser (PNG): it puts
/// glyphs about a fifth of the font size higher than their anchor asks, where an SVG viewer
/// puts them right. Text drawn here is moved down by this fraction of its size; tick labels of
/// vertical axes too (plotters' label offset); horizontal-axis tick labels and the rotated axis
/// labels cannot be moved, and end up a few pixels closer to their axis, which is harmless.
#[derive(Debug, Clone, Copy)]
struct Nudge(f64);

impl Nudge {
    /// For the bitmap (PNG) backend.
    const PNG: Nudge = Nudge(0.2);
    /// For the SVG backend.
    const SVG: Nudge = Nudge(0.0);

    /// Pixels to move text of `size` pixels anchored at `v` down.
    fn dy(self, size: f64, v: VPos) -> i32 {
        let f = match v {
            VPos::Top => 0.75,
            VPos::Center => 1.0,
            VPos::Bottom => 0.35,
        };
        (self.0 * f * size).round() as i32
    }
}

/// Result of drawing code; the error is plotters' message.
type DrawResult<T = ()> = Result<T, String>;

/// Formats a plotters error as one line.
fn de<E: std::fmt::Display>(e: E) -> String {
    one_line(&e.to_string())
}

/// Largest image side accepted, in pixels.
const MAX_SIDE: u32 = 8_192;

/// Smallest image side accepted, in pixels.
const MIN_SIDE: u32 = 100;

/// Draws `plot` into an in-memory RGB buffer and an SVG string, then writes both files.
fn write_png_svg<P: Plot>(plot: &P, dir: &Path, stem: &str) -> Result<(), OutputError> {
    let png_path = output_path(dir, stem, "png")?;
    let svg_path = output_path(dir, stem, "svg")?;
    let invalid = |message: String| OutputError::InvalidData {
        path: dir.join(stem),
        message,
    };
    let (w, h) = plot.size();
    if !(MIN_SIDE..=MAX_SIDE).contains(&w) || !(MIN_SIDE..=MAX_SIDE).contains(&h) {
        return Err(invalid(format!(
            "image size {w}×{h} px is outside {MIN_SIDE}..={MAX_SIDE} px per side"
        )));
    }
    plot.check().map_err(invalid)?;
    ensure_fonts()?;

    let mut rgb = vec![0u8; 3 * w as usize * h as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        plot.draw(&root, Nudge::PNG)
            .and_then(|()| root.present().map_err(de))
            .map_err(|message| OutputError::Draw {
                path: png_path.clone(),
                message,
            })?;
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        plot.draw(&root, Nudge::SVG)
            .and_then(|()| root.present().map_err(de))
            .map_err(|message| OutputError::Draw {
                path: svg_path.clone(),
                message,
            })?;
    }

    // plotters encodes PNG only to a file path (its `image` dependency is not re-exported), and
    // picks the format from the extension: encode to a `.png` temporary file beside the target
    // and rename it over the target.
    replace_with(
        &png_path,
        ".png",
        |source| OutputError::Io {
            path: png_path.clone(),
            source,
        },
        |tmp| {
            let mut file = BitMapBackend::new(tmp, (w, h));
            file.blit_bitmap((0, 0), (w, h), &rgb)
                .and_then(|()| file.present())
                .map_err(|e| OutputError::Draw {
                    path: png_path.clone(),
                    message: de(e),
                })
        },
    )?;
    write_atomic(&svg_path, svg.as_bytes()).map_err(|source| OutputError::Io {
        path: svg_path.clone(),
        source,
    })
}

/// Registers DejaVu Sans (regular and bold) as plotters' "sans-serif", once per process.
fn ensure_fonts() -> Result<(), OutputError> {
    static FONTS: OnceLock<Result<(), String>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            // `InvalidFont` has no `Debug`: map it to a message.
            register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "DejaVu Sans (regular) is not a valid font".to_string())?;
            register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold())
                .map_err(|_| "DejaVu Sans Bold is not a valid font".to_string())
        })
        .clone()
        .map_err(|message| OutputError::Font { message })
}

// ---------------------------------------------------------------------------------------------
// Shared layout

/// Text scale of a figure: 1 for 1200 × 800, proportional otherwise, within 0.75..=3.
fn scale((w, h): (u32, u32)) -> f64 {
    (f64::from(w) / 1200.0)
        .min(f64::from(h) / 800.0)
        .clamp(0.75, 3.0)
}

/// `v` pixels at scale `s`.
fn px(s: f64, v: f64) -> i32 {
    (v * s).round() as i32
}

/// The sans-serif font at `size` pixels.
fn font(size: f64, bold: bool) -> TextStyle<'static> {
    let style = if bold {
        FontStyle::Bold
    } else {
        FontStyle::Normal
    };
    TextStyle::from(FontDesc::new(FontFamily::SansSerif, size, style))
}

/// Width and height of `text` in `style`, in pixels.
fn text_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
) -> DrawResult<(i32, i32)> {
    let (w, h) = area.estimate_text_size(text, style).map_err(de)?;
    Ok((w as i32, h as i32))
}

/// The largest font size from `size` down to `min` (1 px steps) at which `text` is at most
/// `max_w` wide; `min` if none is.
fn fit_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    (size, min): (f64, f64),
    bold: bool,
    max_w: i32,
) -> DrawResult<f64> {
    let mut size = size.max(min);
    loop {
        if size <= min || text_size(area, text, &font(size, bold))?.0 <= max_w {
            return Ok(size);
        }
        size = (size - 1.0).max(min);
    }
}

/// Draws `text` centred at the top of `area` and returns the area below it (`area` itself for an
/// empty title). The font shrinks (to 60 %) to fit the width.
fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
    pad: i32,
    nudge: Nudge,
) -> DrawResult<DrawingArea<DB, Shift>> {
    if text.is_empty() {
        return Ok(area.clone());
    }
    let (aw, _) = area.dim_in_pixel();
    let fitted = fit_size(area, text, (size, 0.6 * size), true, aw as i32 - 2 * pad)?;
    area.draw_text(
        text,
        &font(fitted, true).pos(Pos::new(HPos::Center, VPos::Top)),
        (aw as i32 / 2, pad + nudge.dy(fitted, VPos::Top)),
    )
    .map_err(de)?;
    Ok(area.split_vertically(size.round() as i32 + 2 * pad).1)
}

/// `(low, high)` of the values, or `None` if there are none.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// The extent widened by 5 % of its span on each side; a single value is widened by 5 % of its
/// magnitude (±1 for zero); no values give `(0, 1)`.
fn padded(ext: Option<(f64, f64)>) -> (f64, f64) {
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

/// Checks that a range can be drawn (finite, non-empty, finite span).
fn drawable_range(what: &str, (lo, hi): (f64, f64)) -> DrawResult {
    if lo.is_finite() && hi.is_finite() && (hi - lo).is_finite() && hi > lo {
        Ok(())
    } else {
        Err(format!("{what} range {lo}..{hi} cannot be drawn"))
    }
}

/// How tick values are printed: a fixed number of decimals, in plain or scientific notation.
#[derive(Debug, Clone, Copy)]
struct TickFormat {
    /// Digits after the decimal point (of the mantissa, in scientific notation).
    decimals: usize,
    /// Scientific notation, for magnitudes ≥ 1e6 or < 1e-3.
    scientific: bool,
}

impl TickFormat {
    /// The fewest decimals that print every tick to within 1e-6 of the tick spacing.
    fn for_ticks(ticks: &[f64]) -> Self {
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
    fn format(self, v: f64) -> String {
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
struct Axis {
    /// Low end of the range.
    lo: f64,
    /// High end of the range.
    hi: f64,
    /// Tick positions.
    ticks: Vec<f64>,
    /// Tick labels, one per tick.
    labels: Vec<String>,
}

impl Axis {
    /// A numeric axis over `lo..hi` with at most `max_ticks` "nice" ticks (plotters' choice).
    fn numeric(lo: f64, hi: f64, max_ticks: usize) -> Self {
        let ticks = RangedCoordf64::from(lo..hi).key_points(max_ticks.max(2));
        let f = TickFormat::for_ticks(&ticks);
        let labels = ticks.iter().map(|&t| f.format(t)).collect();
        Axis {
            lo,
            hi,
            ticks,
            labels,
        }
    }

    /// Categories at 0, 1, …, n − 1 over −0.5..n − 0.5, labelled by name.
    fn categories(names: &[String]) -> Self {
        Axis {
            lo: -0.5,
            hi: names.len() as f64 - 0.5,
            ticks: (0..names.len()).map(|i| i as f64).collect(),
            labels: names.to_vec(),
        }
    }

    /// Ticks at the given cell centres over `lo..hi`, keeping every k-th so there are at most
    /// `max_ticks`.
    fn centres(lo: f64, hi: f64, centres: &[f64], max_ticks: usize) -> Self {
        let k = centres.len().div_ceil(max_ticks.max(1)).max(1);
        let ticks: Vec<f64> = centres.iter().copied().step_by(k).collect();
        let f = TickFormat::for_ticks(&ticks);
        let labels = ticks.iter().map(|&t| f.format(t)).collect();
        Axis {
            lo,
            hi,
            ticks,
            labels,
        }
    }

    /// The label of the tick at `v`.
    fn label(&self, v: f64) -> String {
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
        let t = (value - self.lo) / (self.hi - self.lo);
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
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Fonts and label-area sizes shared by every chart of a figure.
struct Frame<'t> {
    /// Text scale.
    s: f64,
    /// Text correction of the backend.
    nudge: Nudge,
    /// Tick label size of the horizontal axis, in pixels.
    x_tick_size: f64,
    /// Tick label size of the vertical axis, in pixels.
    y_tick_size: f64,
    /// Axis label font.
    desc: TextStyle<'static>,
    /// Horizontal axis label.
    x_desc: &'t str,
    /// Vertical axis label.
    y_desc: &'t str,
}

/// Tick label size at scale 1, in pixels.
const TICK_PX: f64 = 16.0;

/// Axis label size at scale 1, in pixels.
const DESC_PX: f64 = 19.0;

impl<'t> Frame<'t> {
    /// Fonts at scale `s` for the given axis labels.
    fn new(s: f64, nudge: Nudge, x_desc: &'t str, y_desc: &'t str) -> Self {
        Frame {
            s,
            nudge,
            x_tick_size: TICK_PX * s,
            y_tick_size: TICK_PX * s,
            desc: font(DESC_PX * s, false),
            x_desc,
            y_desc,
        }
    }

    /// Tick mark length; plotters puts tick labels at twice this from the axis.
    fn tick_len(&self) -> i32 {
        px(self.s, 5.0)
    }

    /// Height of the label area under the plot: ticks, tick labels, axis label.
    fn x_area(&self) -> i32 {
        let desc = if self.x_desc.is_empty() {
            0
        } else {
            px(self.s, 8.0 + DESC_PX * 1.15)
        };
        2 * self.tick_len() + (self.x_tick_size * 1.15).round() as i32 + desc + px(self.s, 4.0)
    }

    /// Width of a vertical axis' label area for these tick labels and axis label.
    fn y_area<DB: DrawingBackend>(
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
    fn margins(&self) -> (i32, i32, i32, i32) {
        (
            px(self.s, 12.0),
            px(self.s, 4.0),
            px(self.s, 4.0),
            px(self.s, 24.0),
        )
    }

    /// Lays out a chart on `area` (draws nothing), with `extra_right` more pixels of margin on
    /// the right (room for a legend).
    fn build<'a, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
        x: Axis,
        y: Axis,
        extra_right: i32,
    ) -> DrawResult<Chart<'a, DB>> {
        let (top, bottom, left, right) = self.margins();
        let y_area = self.y_area(area, &y.labels, self.y_desc)?;
        ChartBuilder::on(area)
            .margin_top(top)
            .margin_bottom(bottom)
            .margin_left(left)
            .margin_right(right.max(extra_right))
            .x_label_area_size(self.x_area())
            .y_label_area_size(y_area)
            .build_cartesian_2d(x, y)
            .map_err(de)
    }

    /// Draws axes, tick labels, axis labels and (optionally) the grid of `chart`.
    fn mesh<DB: DrawingBackend>(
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
            mesh.x_desc(self.x_desc);
        }
        if !self.y_desc.is_empty() {
            mesh.y_desc(self.y_desc);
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
fn tick_count(pixels: u32, spacing: f64, s: f64) -> usize {
    ((f64::from(pixels) / (spacing * s)) as usize).clamp(2, 12)
}

/// A pixel rectangle `(x0, y0, x1, y1)`, inclusive, relative to the plotting area.
type PixRect = (i32, i32, i32, i32);

/// Pixel rectangle of a data-space box (corners in either order) relative to the plotting area.
fn pix_rect<DB: DrawingBackend>(chart: &Chart<'_, DB>, a: (f64, f64), b: (f64, f64)) -> PixRect {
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
fn overlap(a: PixRect, b: PixRect) -> i64 {
    let w = i64::from(a.2.min(b.2) - a.0.max(b.0) + 1).max(0);
    let h = i64::from(a.3.min(b.3) - a.1.max(b.1) + 1).max(0);
    w * h
}

/// The sample drawn left of a legend entry's text.
#[derive(Debug, Clone, Copy)]
enum Sample {
    /// A series: line, markers or both, in its styles.
    Series(Draw, ShapeStyle, ShapeStyle, i32),
    /// A filled swatch (bar groups).
    Swatch(RGBColor),
}

/// Where a legend goes.
#[derive(Debug, Clone, Copy)]
enum Placement {
    /// Inside the plot at a corner.
    Corner(Corner),
    /// Right of the plot, top-aligned (the chart was laid out with room for it).
    Outside,
}

/// A corner of the plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Corner {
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
const CORNERS: [Corner; 4] = [
    Corner::UpperRight,
    Corner::UpperLeft,
    Corner::LowerRight,
    Corner::LowerLeft,
];

/// A legend: entries and box geometry in pixels.
struct Legend {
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
    fn measure<DB: DrawingBackend>(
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
    fn rect(&self, corner: Corner, (aw, ah): (u32, u32)) -> PixRect {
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

    /// The corner hiding the least of `obstacles`, and how much it hides.
    fn best<DB: DrawingBackend>(
        &self,
        chart: &Chart<'_, DB>,
        obstacles: &[PixRect],
    ) -> (Corner, i64) {
        let dims = chart.plotting_area().dim_in_pixel();
        let g = self.gap;
        CORNERS
            .into_iter()
            .map(|c| {
                let r = self.rect(c, dims);
                let r = (r.0 - g, r.1 - g, r.2 + g, r.3 + g);
                (c, obstacles.iter().map(|&o| overlap(o, r)).sum())
            })
            .min_by_key(|&(_, cost)| cost)
            .expect("four corners")
    }

    /// The high end of a value axis over `lo..` that leaves room for the legend above `top` (the
    /// highest datum), or `None` if the legend would take more than 40 % of the plot's height.
    fn headroom<DB: DrawingBackend>(
        &self,
        chart: &Chart<'_, DB>,
        lo: f64,
        top: f64,
    ) -> Option<f64> {
        let (_, ah) = chart.plotting_area().dim_in_pixel();
        let f = f64::from(self.h + 3 * self.gap) / f64::from(ah.max(1));
        (f < 0.4 && top > lo).then(|| (top - f * lo) / (1.0 - f))
    }

    /// Lays out a chart so that the legend hides no data: in a free corner; else, for an
    /// automatic value axis (`auto_top` is the highest datum), with the axis extended upwards;
    /// else right of the plot if the plot keeps at least half its width; else in the corner
    /// hiding least. `build(y_range, extra_right_margin)` lays out the chart.
    fn fit<'a, DB, B, O>(
        &self,
        yr: (f64, f64),
        auto_top: Option<f64>,
        build: B,
        obstacles: O,
    ) -> DrawResult<(Chart<'a, DB>, (f64, f64), Placement)>
    where
        DB: DrawingBackend + 'a,
        B: Fn((f64, f64), i32) -> DrawResult<Chart<'a, DB>>,
        O: Fn(&Chart<'a, DB>) -> Vec<PixRect>,
    {
        let chart = build(yr, 0)?;
        let (corner, hidden) = self.best(&chart, &obstacles(&chart));
        if hidden == 0 {
            return Ok((chart, yr, Placement::Corner(corner)));
        }
        if let Some(hi) = auto_top.and_then(|top| self.headroom(&chart, yr.0, top)) {
            let taller = build((yr.0, hi), 0)?;
            let (c, hidden) = self.best(&taller, &obstacles(&taller));
            if hidden == 0 {
                return Ok((taller, (yr.0, hi), Placement::Corner(c)));
            }
        }
        let extra = self.w + 2 * self.gap;
        if 2 * extra <= chart.plotting_area().dim_in_pixel().0 as i32 {
            return Ok((build(yr, extra)?, yr, Placement::Outside));
        }
        Ok((chart, yr, Placement::Corner(corner)))
    }

    /// Draws the legend of `chart` (laid out on `area`) at `place`.
    fn draw<DB: DrawingBackend>(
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
        let (x0, y0, x1, y1) = match place {
            Placement::Corner(c) => {
                let r = self.rect(c, chart.plotting_area().dim_in_pixel());
                (r.0 + dx, r.1 + dy, r.2 + dx, r.3 + dy)
            }
            Placement::Outside => {
                let x = dx + pw as i32 + 2 * self.gap;
                (x, dy, x + self.w, dy + self.h)
            }
        };
        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], WHITE.filled()))
            .map_err(de)?;
        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))
            .map_err(de)?;
        let text = self.font.pos(Pos::new(HPos::Left, VPos::Center));
        let sx = x0 + self.margin;
        for (i, (label, sample)) in self.entries.iter().enumerate() {
            let cy = y0 + self.margin + self.row * i as i32 + self.row / 2;
            match *sample {
                Sample::Series(draw, line, marker, radius) => {
                    if draw.line() {
                        area.draw(&PathElement::new(
                            vec![(sx, cy), (sx + self.sample, cy)],
                            line,
                        ))
                        .map_err(de)?;
                    }
                    if draw.points() {
                        area.draw(&Circle::new((sx + self.sample / 2, cy), radius, marker))
                            .map_err(de)?;
                    }
                }
                Sample::Swatch(colour) => {
                    let half = self.row / 3;
                    area.draw(&Rectangle::new(
                        [(sx, cy - half), (sx + self.sample, cy + half)],
                        colour.filled(),
                    ))
                    .map_err(de)?;
                }
            }
            let tx = sx + self.sample + self.margin;
            area.draw_text(label, &text, (tx, cy + nudge.dy(self.size, VPos::Center)))
                .map_err(de)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Line / point figures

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
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, nudge: Nudge) -> DrawResult {
        let s = scale(self.size);
        root.fill(&WHITE).map_err(de)?;
        let body = titled(root, &self.title, 28.0 * s, px(s, 10.0), nudge)?;
        let cells = body.split_evenly(self.layout);
        for (panel, cell) in self.panels.iter().zip(&cells) {
            draw_panel(cell, panel, s, nudge)?;
        }
        Ok(())
    }
}

/// The runs of consecutive finite points of a series.
fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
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
fn clip_segment(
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
fn clip_polyline(run: &[(f64, f64)], xr: (f64, f64), yr: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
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
fn inside(p: (f64, f64), (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> bool {
    (x0..=x1).contains(&p.0) && (y0..=y1).contains(&p.1)
}

/// Pixel footprints of a panel's data for legend placement: markers, and samples every few
/// pixels along the lines.
fn series_obstacles<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    runs: &[Vec<Vec<(f64, f64)>>],
    xr: (f64, f64),
    yr: (f64, f64),
) -> Vec<PixRect> {
    let mut out = Vec::new();
    for run in runs.iter().flatten() {
        for p in run.iter().filter(|p| inside(**p, xr, yr)) {
            let r = pix_rect(chart, *p, *p);
            out.push((r.0 - 4, r.1 - 4, r.2 + 4, r.3 + 4));
        }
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

/// Draws one panel into `cell`.
fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    s: f64,
    nudge: Nudge,
) -> DrawResult {
    let pad = px(s, 8.0);
    let area = cell.margin(pad, pad, pad, pad);
    let body = titled(&area, &panel.title, 24.0 * s, px(s, 4.0), nudge)?;
    let runs: Vec<Vec<Vec<(f64, f64)>>> = panel
        .series
        .iter()
        .map(|se| finite_runs(&se.x, &se.y))
        .collect();
    let points = || runs.iter().flatten().flatten();
    let x_data = extent(points().map(|p| p.0));
    let y_data = extent(points().map(|p| p.1));
    let xr = padded(x_data);
    let yr = panel.y_range.unwrap_or_else(|| padded(y_data));
    drawable_range("x", xr)?;
    drawable_range("y", yr)?;

    let frame = Frame::new(s, nudge, &panel.x_label, &panel.y_label);
    let (bw, bh) = body.dim_in_pixel();
    let ny = tick_count(bh, 42.0, s);
    let width = px(s, 2.0).max(1) as u32;
    let radius = px(s, 4.0).max(2);
    let styles: Vec<(ShapeStyle, ShapeStyle)> = panel
        .series
        .iter()
        .map(|se| {
            let c = se.style.colour.rgb();
            (c.stroke_width(width), c.filled())
        })
        .collect();
    let entries = panel
        .series
        .iter()
        .zip(&styles)
        .map(|(se, &(line, marker))| {
            (
                se.label.clone(),
                Sample::Series(se.style.draw, line, marker, radius),
            )
        })
        .collect();
    let legend = Legend::measure(&body, entries, s)?;

    let build = |yr: (f64, f64), extra: i32| {
        let nx = tick_count(bw.saturating_sub(extra.max(0) as u32), 80.0, s);
        frame.build(
            &body,
            Axis::numeric(xr.0, xr.1, nx),
            Axis::numeric(yr.0, yr.1, ny),
            extra,
        )
    };
    let (mut chart, yr, place) = match &legend {
        None => (build(yr, 0)?, yr, None),
        Some(lg) => {
            let auto_top = y_data.filter(|_| panel.y_range.is_none()).map(|d| d.1);
            let obstacles = |c: &Chart<'_, DB>| series_obstacles(c, &runs, xr, yr);
            let (chart, yr, place) = lg.fit(yr, auto_top, build, obstacles)?;
            (chart, yr, Some(place))
        }
    };
    frame.mesh(&mut chart, true, true)?;

    for ((se, runs), &(line, marker)) in panel.series.iter().zip(&runs).zip(&styles) {
        // Lines first, markers on top.
        if se.style.draw.line() {
            let lines: Vec<Vec<(f64, f64)>> =
                runs.iter().flat_map(|r| clip_polyline(r, xr, yr)).collect();
            chart
                .draw_series(lines.into_iter().map(|l| PathElement::new(l, line)))
                .map_err(de)?;
        }
        if se.style.draw.points() {
            let dots: Vec<(f64, f64)> = runs
                .iter()
                .flatten()
                .copied()
                .filter(|p| inside(*p, xr, yr))
                .collect();
            chart
                .draw_series(dots.into_iter().map(|p| Circle::new(p, radius, marker)))
                .map_err(de)?;
        }
    }

    if y_data.is_none() {
        let (x, y) = chart.backend_coord(&((xr.0 + xr.1) / 2.0, (yr.0 + yr.1) / 2.0));
        let base = body.get_base_pixel();
        let style = frame.desc.pos(Pos::new(HPos::Center, VPos::Center));
        let dy = nudge.dy(19.0 * s, VPos::Center);
        body.draw_text("no finite data", &style, (x - base.0, y - base.1 + dy))
            .map_err(de)?;
    }
    if let (Some(lg), Some(place)) = (legend, place) {
        lg.draw(&body, &chart, place, nudge)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Bar charts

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
        let finite = || {
            self.groups
                .iter()
                .flat_map(|g| g.values.iter().copied())
                .filter(|v| v.is_finite())
        };
        let (vmin, vmax) = extent(finite()).unwrap_or((0.0, 0.0));
        let (lo, hi) = (vmin.min(0.0), vmax.max(0.0));
        let (lo, hi) = if hi > lo { (lo, hi) } else { (0.0, 1.0) };
        let m = 0.05 * (hi - lo);
        let yr = (
            if lo < 0.0 { lo - m } else { lo },
            if hi > 0.0 { hi + m } else { hi },
        );
        drawable_range("value", yr)?;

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
        let gw = 0.8 / self.groups.len() as f64;
        let bar = |i: usize, g: usize, v: f64| {
            let x0 = i as f64 - 0.4 + g as f64 * gw;
            [(x0, 0.0), (x0 + 0.92 * gw, v)]
        };
        let bars = |chart: &Chart<'_, DB>| -> Vec<PixRect> {
            self.groups
                .iter()
                .enumerate()
                .flat_map(|(g, grp)| {
                    grp.values
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.is_finite())
                        .map(move |(i, &v)| bar(i, g, v))
                })
                .map(|[a, b]| pix_rect(chart, a, b))
                .collect()
        };
        let build = |yr: (f64, f64), extra: i32| {
            frame.build(&body, xa.clone(), Axis::numeric(yr.0, yr.1, ny), extra)
        };
        let (mut chart, yr, place) = match &legend {
            None => (build(yr, 0)?, yr, None),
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
        if let (Some(lg), Some(place)) = (legend, place) {
            lg.draw(&body, &chart, place, nudge)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Heat maps

/// Cell edges for strictly increasing centres: midpoints between neighbours, and half a
/// neighbour spacing beyond the ends (±0.5 for a single centre).
fn cell_edges(c: &[f64]) -> Vec<f64> {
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
fn viridis(t: f64) -> RGBColor {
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
fn text_colour(bg: RGBColor) -> RGBColor {
    let l = 0.2126 * f64::from(bg.0) + 0.7152 * f64::from(bg.1) + 0.0722 * f64::from(bg.2);
    if l > 140.0 {
        BLACK
    } else {
        WHITE
    }
}

/// `text` broken at spaces into lines at most `max_w` wide in `style` (a single word wider than
/// that stays on its own line).
fn wrap<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
    max_w: i32,
) -> DrawResult<Vec<String>> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        if let Some(last) = lines.last_mut() {
            let joined = format!("{last} {word}");
            if text_size(area, &joined, style)?.0 <= max_w {
                *last = joined;
                continue;
            }
        }
        lines.push(word.to_string());
    }
    Ok(lines)
}

/// The largest font from `size` down to `min` at which `text`, wrapped, fits `max_w × max_h`,
/// with its lines; the smallest size if nothing fits.
fn fit_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    (size, min): (f64, f64),
    (max_w, max_h): (i32, i32),
) -> DrawResult<(TextStyle<'static>, f64, Vec<String>)> {
    let mut size = size.max(min);
    loop {
        let style = font(size, false);
        let lines = wrap(area, text, &style, max_w)?;
        let mut fits = (lines.len() as f64 * 1.15 * size) <= f64::from(max_h);
        for l in &lines {
            fits &= text_size(area, l, &style)?.0 <= max_w;
        }
        if fits || size <= min {
            return Ok((style, size, lines));
        }
        size = (size - 1.0).max(min);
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

        let value = |ix: usize, iy: usize| self.values[iy][ix].filter(|v| v.is_finite());
        let (vlo, vhi) = match extent(
            self.values
                .iter()
                .flatten()
                .flatten()
                .copied()
                .filter(|v| v.is_finite()),
        ) {
            Some((a, b)) if b > a => (a, b),
            other => padded(other),
        };
        drawable_range("value", (vlo, vhi))?;
        let colour = |v: f64| viridis((v - vlo) / (vhi - vlo));

        // Colour bar on the right: gap, bar, ticks, tick labels, value label.
        let frame = Frame::new(s, nudge, &self.x_label, &self.y_label);
        let ny = tick_count(bh, 42.0, s);
        let bar_axis = Axis::numeric(vlo, vhi, ny);
        let bar_w = px(s, 28.0);
        let gap = px(s, 24.0);
        let bar_labels = frame.y_area(&body, &bar_axis.labels, &self.value_label)?;
        // The grey swatch's legend goes under the bar: make room for its text.
        let swatch = px(s, 16.0);
        let missing_legend = !self.missing_label.is_empty() && cells_missing(self);
        let missing_w = if missing_legend {
            let w = text_size(&body, &self.missing_label, &font(TICK_PX * s, false))?.0;
            gap + swatch + px(s, 6.0) + w + px(s, 8.0)
        } else {
            0
        };
        let side_w = (gap + bar_w + bar_labels + px(s, 8.0))
            .max(missing_w)
            .min(bw as i32 / 3);
        let (main, side) = body.split_horizontally(bw as i32 - side_w);

        let ex = cell_edges(&self.x);
        let ey = cell_edges(&self.y);
        let (mw, _) = main.dim_in_pixel();
        let xa = Axis::centres(ex[0], ex[ex.len() - 1], &self.x, tick_count(mw, 80.0, s));
        let ya = Axis::centres(ey[0], ey[ey.len() - 1], &self.y, ny);
        let mut chart = frame.build(&main, xa, ya, 0)?;

        let cells = (0..self.y.len()).flat_map(|iy| (0..self.x.len()).map(move |ix| (ix, iy)));
        let fill = |ix: usize, iy: usize| value(ix, iy).map_or(MISSING_GREY, colour);
        chart
            .draw_series(cells.clone().map(|(ix, iy)| {
                Rectangle::new(
                    [(ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1])],
                    fill(ix, iy).filled(),
                )
            }))
            .map_err(de)?;
        if self.x.len() * self.y.len() <= 2500 {
            chart
                .draw_series(cells.clone().map(|(ix, iy)| {
                    Rectangle::new(
                        [(ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1])],
                        WHITE.stroke_width(1),
                    )
                }))
                .map_err(de)?;
        }
        frame.mesh(&mut chart, false, false)?;

        if let Some(labels) = &self.labels {
            let plot = chart.plotting_area().strip_coord_spec();
            for (ix, iy) in cells {
                let text = labels[iy][ix].trim();
                if text.is_empty() {
                    continue;
                }
                let r = pix_rect(&chart, (ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1]));
                let (cw, ch) = (r.2 - r.0, r.3 - r.1);
                let (style, size, lines) = fit_box(
                    &plot,
                    text,
                    (15.0 * s, 9.0 * s),
                    (cw - px(s, 6.0), ch - px(s, 4.0)),
                )?;
                let ink = text_colour(fill(ix, iy));
                let style = style.color(&ink).pos(Pos::new(HPos::Center, VPos::Center));
                let step = 1.15 * size;
                let y0 = f64::from(r.1 + r.3) / 2.0 - step * (lines.len() as f64 - 1.0) / 2.0;
                for (k, line) in lines.iter().enumerate() {
                    let y = (y0 + k as f64 * step).round() as i32 + nudge.dy(size, VPos::Center);
                    plot.draw_text(line, &style, ((r.0 + r.2) / 2, y))
                        .map_err(de)?;
                }
            }
        }

        // The colour bar, aligned with the plot's vertical extent.
        let (_, plot_y) = chart.plotting_area().get_pixel_range();
        let side_top = side.get_base_pixel().1;
        let (_, side_h) = side.dim_in_pixel();
        let top = plot_y.start - side_top;
        let bottom = side_top + side_h as i32 - plot_y.end;
        let mut bar = ChartBuilder::on(&side)
            .margin_left(gap)
            .margin_top(top)
            .margin_bottom(bottom)
            .margin_right((side_w - gap - bar_w - bar_labels).max(0))
            .right_y_label_area_size(bar_labels)
            .build_cartesian_2d(
                Axis {
                    lo: 0.0,
                    hi: 1.0,
                    ticks: Vec::new(),
                    labels: Vec::new(),
                },
                bar_axis.clone(),
            )
            .map_err(de)?;
        let steps = 256;
        let dv = (vhi - vlo) / f64::from(steps);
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
        let bar_ticks = bar_axis.ticks.len().max(1);
        let y_fmt = move |v: &f64| bar_axis.label(*v);
        let mut mesh = bar.configure_mesh();
        mesh.disable_mesh()
            .disable_x_axis()
            .y_labels(bar_ticks)
            .y_label_formatter(&y_fmt)
            .y_label_style(font(frame.y_tick_size, false))
            .y_label_offset(nudge.dy(frame.y_tick_size, VPos::Center))
            .axis_desc_style(frame.desc.clone())
            .set_all_tick_mark_size(frame.tick_len())
            .axis_style(BLACK);
        if !self.value_label.is_empty() {
            mesh.y_desc(self.value_label.as_str());
        }
        mesh.draw().map_err(de)?;

        // Grey swatch and its meaning under the colour bar, if any cell is grey.
        if missing_legend {
            let sw = swatch;
            let x0 = gap;
            let y0 = plot_y.end - side_top + 2 * frame.tick_len();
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
                &side,
                &self.missing_label,
                (TICK_PX * s, 10.0 * s),
                false,
                room,
            )?;
            let style = font(size, false).pos(Pos::new(HPos::Left, VPos::Center));
            let y = y0 + sw / 2 + nudge.dy(size, VPos::Center);
            side.draw_text(&self.missing_label, &style, (x0 + sw + px(s, 6.0), y))
                .map_err(de)?;
        }
        Ok(())
    }
}

/// Whether any cell of `map` is drawn grey.
fn cells_missing(map: &Heatmap) -> bool {
    map.values
        .iter()
        .flatten()
        .any(|v| !v.is_some_and(f64::is_finite))
}
