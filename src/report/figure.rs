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
//! * Legends sit in the corner of the plot that hides the fewest data; when every corner would
//!   hide some, the automatic value axis is extended upwards to make room (white box, black
//!   border).
//! * Text is sized for a 1200 × 800 figure (titles 26 px, panel titles 22 px, axis labels 18 px,
//!   tick labels and legends 16 px) and scaled with the figure's size.
//! * PNG text is rasterised from the embedded DejaVu Sans; SVG text is drawn by the viewer's own
//!   sans-serif font, so its widths can differ slightly.

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::chart::SeriesAnno;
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
    /// Category names along the horizontal axis.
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
    /// Draws onto `root` (the whole image).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

/// Result of drawing code; the error is plotters' message.
type DrawResult<T = ()> = Result<T, String>;

/// Formats a plotters error as one line.
fn de<E: std::fmt::Display>(e: E) -> String {
    one_line(&e.to_string())
}

/// Largest image side accepted, in pixels.
const MAX_SIDE: u32 = 16_384;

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
        plot.draw(&root)
            .and_then(|()| root.present().map_err(de))
            .map_err(|message| OutputError::Draw {
                path: png_path.clone(),
                message,
            })?;
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        plot.draw(&root)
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

/// The largest size from `size` down to `min` (1 px steps) at which `text` is at most `max_w`
/// wide; `min` if none is.
fn fit_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
    min: f64,
    bold: bool,
    max_w: i32,
) -> DrawResult<TextStyle<'static>> {
    let mut size = size;
    loop {
        let style = font(size, bold);
        if size <= min || text_size(area, text, &style)?.0 <= max_w {
            return Ok(style);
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
) -> DrawResult<DrawingArea<DB, Shift>> {
    if text.is_empty() {
        return Ok(area.clone());
    }
    let (aw, _) = area.dim_in_pixel();
    let style = fit_width(area, text, size, 0.6 * size, true, aw as i32 - 2 * pad)?;
    area.draw_text(
        text,
        &style.pos(Pos::new(HPos::Center, VPos::Top)),
        (aw as i32 / 2, pad),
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
    /// Tick label font.
    tick: TextStyle<'static>,
    /// Axis label font.
    desc: TextStyle<'static>,
    /// Horizontal axis label.
    x_desc: &'t str,
    /// Vertical axis label.
    y_desc: &'t str,
}

impl<'t> Frame<'t> {
    /// Fonts at scale `s` for the given axis labels.
    fn new(s: f64, x_desc: &'t str, y_desc: &'t str) -> Self {
        Frame {
            s,
            tick: font(16.0 * s, false),
            desc: font(18.0 * s, false),
            x_desc,
            y_desc,
        }
    }

    /// Tick mark length; plotters puts tick labels at twice this from the axis.
    fn tick_len(&self) -> i32 {
        px(self.s, 5.0)
    }

    /// Height of the label area under the plot: ticks, tick labels, axis label.
    fn x_area(&self, x_desc: &str) -> i32 {
        let desc = if x_desc.is_empty() {
            0
        } else {
            px(self.s, 8.0 + 18.0 * 1.15)
        };
        2 * self.tick_len() + px(self.s, 16.0 * 1.15) + desc + px(self.s, 4.0)
    }

    /// Width of the label area beside the plot for these tick labels and axis label.
    fn y_area<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        labels: &[String],
        y_desc: &str,
    ) -> DrawResult<i32> {
        let mut widest = 0;
        for l in labels {
            widest = widest.max(text_size(area, l, &self.tick)?.0);
        }
        let desc = if y_desc.is_empty() {
            0
        } else {
            px(self.s, 10.0 + 18.0 * 1.15)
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

    /// Lays out a chart on `area` (draws nothing).
    fn build<'a, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
        x: Axis,
        y: Axis,
    ) -> DrawResult<Chart<'a, DB>> {
        let (top, bottom, left, right) = self.margins();
        let y_area = self.y_area(area, &y.labels, self.y_desc)?;
        ChartBuilder::on(area)
            .margin_top(top)
            .margin_bottom(bottom)
            .margin_left(left)
            .margin_right(right)
            .x_label_area_size(self.x_area(self.x_desc))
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
            .label_style(self.tick.clone())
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

/// Legend box geometry, in pixels, as plotters lays it out.
struct Legend {
    /// Label font.
    font: TextStyle<'static>,
    /// Box width.
    w: i32,
    /// Box height.
    h: i32,
    /// Width reserved for the sample (line, marker, swatch) left of the text.
    sample: i32,
    /// Inner margin.
    margin: i32,
}

/// Corners tried for the legend, in order of preference.
const CORNERS: [SeriesLabelPosition; 4] = [
    SeriesLabelPosition::UpperRight,
    SeriesLabelPosition::UpperLeft,
    SeriesLabelPosition::LowerRight,
    SeriesLabelPosition::LowerLeft,
];

impl Legend {
    /// The legend for these labels (empty labels have no entry); `None` if there is no entry.
    fn measure<DB: DrawingBackend>(
        area: &DrawingArea<DB, Shift>,
        labels: &[&str],
        s: f64,
    ) -> DrawResult<Option<Self>> {
        let labels: Vec<&str> = labels.iter().copied().filter(|l| !l.is_empty()).collect();
        if labels.is_empty() {
            return Ok(None);
        }
        let font = font(16.0 * s, false);
        let mut widest = 0;
        let mut last_h = 0;
        for l in &labels {
            let (w, h) = text_size(area, l, &font)?;
            widest = widest.max(w);
            last_h = h;
        }
        // plotters' multi-line text: lines 1.25 × font size apart.
        let text_h = ((labels.len() - 1) as f64 * 1.25 * 16.0 * s).round() as i32 + last_h;
        let sample = px(s, 34.0);
        let margin = px(s, 8.0);
        Ok(Some(Legend {
            font,
            w: widest + sample + 2 * margin,
            h: text_h + 2 * margin,
            sample,
            margin,
        }))
    }

    /// The box at `corner` of a plotting area of `dims` (plotters' placement).
    fn rect(&self, corner: &SeriesLabelPosition, (aw, ah): (u32, u32)) -> PixRect {
        let (aw, ah) = (aw as i32, ah as i32);
        let x = match corner {
            SeriesLabelPosition::UpperLeft | SeriesLabelPosition::LowerLeft => 5,
            _ => aw - self.w - 5,
        };
        let y = match corner {
            SeriesLabelPosition::UpperLeft | SeriesLabelPosition::UpperRight => 5,
            _ => ah - self.h - 5,
        };
        (x, y, x + self.w, y + self.h)
    }

    /// The corner hiding the least of `obstacles`, and how much it hides.
    fn best<DB: DrawingBackend>(
        &self,
        chart: &Chart<'_, DB>,
        obstacles: &[PixRect],
    ) -> (SeriesLabelPosition, i64) {
        let dims = chart.plotting_area().dim_in_pixel();
        CORNERS
            .into_iter()
            .map(|c| {
                let r = self.rect(&c, dims);
                let cost = obstacles.iter().map(|&o| overlap(o, r)).sum();
                (c, cost)
            })
            .min_by_key(|(_, cost)| *cost)
            .expect("four corners")
    }

    /// The high end of a value axis over `lo..` that leaves room for the legend above `top` (the
    /// highest datum), or `None` if the legend would need more than 60 % of the height.
    fn headroom<DB: DrawingBackend>(&self, chart: &Chart<'_, DB>, lo: f64, top: f64) -> Option<f64> {
        let (_, ah) = chart.plotting_area().dim_in_pixel();
        let f = f64::from(self.h + 5 + LEGEND_GAP) / f64::from(ah.max(1));
        (f < 0.6 && top > lo).then(|| (top - f * lo) / (1.0 - f))
    }

    /// Draws the legend of `chart`'s labelled series at `corner`.
    fn draw<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut Chart<'a, DB>,
        corner: SeriesLabelPosition,
    ) -> DrawResult {
        chart
            .configure_series_labels()
            .position(corner)
            .legend_area_size(self.sample)
            .margin(self.margin)
            .label_font(self.font.clone())
            .background_style(WHITE.filled())
            .border_style(BLACK)
            .draw()
            .map_err(de)
    }
}

/// Gap kept between the legend and the data below it when making headroom, in pixels.
const LEGEND_GAP: i32 = 10;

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

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let s = scale(self.size);
        root.fill(&WHITE).map_err(de)?;
        let body = titled(root, &self.title, 26.0 * s, px(s, 10.0))?;
        let cells = body.split_evenly(self.layout);
        for (panel, cell) in self.panels.iter().zip(&cells) {
            draw_panel(cell, panel, s)?;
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

/// Labels a drawn series and gives it its legend sample: a line, a marker, or both, `len`
/// pixels wide.
fn label_series<'a, DB: DrawingBackend + 'a>(
    anno: &mut SeriesAnno<'a, DB>,
    label: &str,
    draw: Draw,
    (line, marker): (ShapeStyle, ShapeStyle),
    radius: i32,
    len: i32,
) {
    let anno = anno.label(label);
    match draw {
        Draw::Line => {
            anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], line));
        }
        Draw::Points => {
            anno.legend(move |(x, y)| Circle::new((x + len / 2, y), radius, marker));
        }
        Draw::LineAndPoints => {
            anno.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (len, 0)], line)
                    + Circle::new((len / 2, 0), radius, marker)
            });
        }
    }
}

/// Draws one panel into `cell`.
fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    s: f64,
) -> DrawResult {
    let pad = px(s, 8.0);
    let area = cell.margin(pad, pad, pad, pad);
    let body = titled(&area, &panel.title, 22.0 * s, px(s, 4.0))?;
    let runs: Vec<Vec<Vec<(f64, f64)>>> = panel
        .series
        .iter()
        .map(|se| finite_runs(&se.x, &se.y))
        .collect();
    let points = || runs.iter().flatten().flatten();
    let x_data = extent(points().map(|p| p.0));
    let y_data = extent(points().map(|p| p.1));
    let xr = padded(x_data);
    let mut yr = panel.y_range.unwrap_or_else(|| padded(y_data));
    drawable_range("x", xr)?;
    drawable_range("y", yr)?;

    let frame = Frame::new(s, &panel.x_label, &panel.y_label);
    let (bw, bh) = body.dim_in_pixel();
    let nx = tick_count(bw, 110.0, s);
    let ny = tick_count(bh, 55.0, s);
    let labels: Vec<&str> = panel.series.iter().map(|se| se.label.as_str()).collect();
    let legend = Legend::measure(&body, &labels, s)?;

    let mut chart = frame.build(
        &body,
        Axis::numeric(xr.0, xr.1, nx),
        Axis::numeric(yr.0, yr.1, ny),
    )?;
    if let (Some(lg), None, Some((_, top))) = (&legend, panel.y_range, y_data) {
        let hidden = lg.best(&chart, &series_obstacles(&chart, &runs, xr, yr)).1;
        if hidden > 0 {
            if let Some(hi) = lg.headroom(&chart, yr.0, top) {
                yr.1 = hi;
                chart = frame.build(
                    &body,
                    Axis::numeric(xr.0, xr.1, nx),
                    Axis::numeric(yr.0, yr.1, ny),
                )?;
            }
        }
    }
    frame.mesh(&mut chart, true, true)?;

    let width = px(s, 2.0).max(1) as u32;
    let radius = px(s, 4.0).max(2);
    for (se, runs) in panel.series.iter().zip(&runs) {
        let colour = se.style.colour.rgb();
        let line = colour.stroke_width(width);
        let marker = colour.filled();
        let sample = legend.as_ref().map_or(0, |lg| lg.sample - px(s, 6.0));
        // Lines first, markers on top; the legend entry goes with whichever is drawn first.
        let mut labelled = se.label.is_empty();
        if se.style.draw.line() {
            let lines: Vec<Vec<(f64, f64)>> = runs
                .iter()
                .flat_map(|r| clip_polyline(r, xr, yr))
                .collect();
            let anno = chart
                .draw_series(lines.into_iter().map(|l| PathElement::new(l, line)))
                .map_err(de)?;
            if !labelled {
                label_series(anno, &se.label, se.style.draw, (line, marker), radius, sample);
                labelled = true;
            }
        }
        if se.style.draw.points() {
            let dots: Vec<(f64, f64)> = runs
                .iter()
                .flatten()
                .copied()
                .filter(|p| inside(*p, xr, yr))
                .collect();
            let anno = chart
                .draw_series(dots.into_iter().map(|p| Circle::new(p, radius, marker)))
                .map_err(de)?;
            if !labelled {
                label_series(anno, &se.label, se.style.draw, (line, marker), radius, sample);
            }
        }
    }

    if y_data.is_none() {
        let centre = ((xr.0 + xr.1) / 2.0, (yr.0 + yr.1) / 2.0);
        let style = frame
            .desc
            .clone()
            .pos(Pos::new(HPos::Center, VPos::Center));
        chart
            .plotting_area()
            .draw(&Text::new("no finite data", centre, style))
            .map_err(de)?;
    }
    if let Some(lg) = legend {
        let obstacles = series_obstacles(&chart, &runs, xr, yr);
        let (corner, _) = lg.best(&chart, &obstacles);
        lg.draw(&mut chart, corner)?;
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

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let s = scale(self.size);
        root.fill(&WHITE).map_err(de)?;
        let pad = px(s, 10.0);
        let area = root.margin(pad, pad, pad, pad);
        let body = titled(&area, &self.title, 26.0 * s, px(s, 4.0))?;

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
        let lo = if lo < 0.0 { lo - m } else { lo };
        let mut yr = (lo, if hi > 0.0 { hi + m } else { hi });
        drawable_range("value", yr)?;

        let mut frame = Frame::new(s, &self.x_label, &self.y_label);
        // Category names shrink (to 10 px at scale 1) to fit their slot.
        let (bw, bh) = body.dim_in_pixel();
        let slot = (0.9 * f64::from(bw) / n as f64) as i32;
        let widest = self
            .categories
            .iter()
            .max_by_key(|c| c.chars().count())
            .map_or("", String::as_str);
        frame.tick = fit_width(&body, widest, 16.0 * s, 10.0 * s, false, slot)?;
        let ny = tick_count(bh, 55.0, s);
        let labels: Vec<&str> = self.groups.iter().map(|g| g.label.as_str()).collect();
        let legend = Legend::measure(&body, &labels, s)?;

        let xa = Axis::categories(&self.categories);
        let mut chart = frame.build(&body, xa.clone(), Axis::numeric(yr.0, yr.1, ny))?;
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
        if let Some(lg) = &legend {
            if lg.best(&chart, &bars(&chart)).1 > 0 {
                if let Some(new_hi) = lg.headroom(&chart, yr.0, hi) {
                    yr.1 = new_hi;
                    chart = frame.build(&body, xa, Axis::numeric(yr.0, yr.1, ny))?;
                }
            }
        }
        frame.mesh(&mut chart, false, true)?;

        for (g, grp) in self.groups.iter().enumerate() {
            let colour = grp.colour.rgb();
            let anno = chart
                .draw_series(
                    grp.values
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.is_finite())
                        .map(|(i, &v)| Rectangle::new(bar(i, g, v), colour.filled())),
                )
                .map_err(de)?;
            if !grp.label.is_empty() {
                let (len, half) = (
                    legend.as_ref().map_or(0, |lg| lg.sample - px(s, 8.0)),
                    px(s, 6.0),
                );
                anno.label(grp.label.as_str()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - half), (x + len, y + half)], colour.filled())
                });
            }
        }
        if yr.0 < 0.0 {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(-0.5, 0.0), (n as f64 - 0.5, 0.0)],
                    BLACK.stroke_width(1),
                )))
                .map_err(de)?;
        }
        if let Some(lg) = legend {
            let (corner, _) = lg.best(&chart, &bars(&chart));
            lg.draw(&mut chart, corner)?;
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

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let s = scale(self.size);
        root.fill(&WHITE).map_err(de)?;
        let pad = px(s, 10.0);
        let area = root.margin(pad, pad, pad, pad);
        let body = titled(&area, &self.title, 26.0 * s, px(s, 4.0))?;
        let (bw, bh) = body.dim_in_pixel();

        let value = |ix: usize, iy: usize| self.values[iy][ix].filter(|v| v.is_finite());
        let (vlo, vhi) = match extent(self.values.iter().flatten().flatten().copied().filter(|v| v.is_finite())) {
            Some((a, b)) if b > a => (a, b),
            other => padded(other),
        };
        drawable_range("value", (vlo, vhi))?;
        let colour = |v: f64| viridis((v - vlo) / (vhi - vlo));

        // Colour bar on the right: gap, bar, ticks, tick labels, value label.
        let frame = Frame::new(s, &self.x_label, &self.y_label);
        let ny = tick_count(bh, 55.0, s);
        let bar_axis = Axis::numeric(vlo, vhi, ny);
        let bar_w = px(s, 28.0);
        let gap = px(s, 24.0);
        let bar_labels = frame.y_area(&body, &bar_axis.labels, &self.value_label)?;
        let side_w = gap + bar_w + bar_labels + px(s, 8.0);
        let (main, side) = body.split_horizontally(bw as i32 - side_w);

        let ex = cell_edges(&self.x);
        let ey = cell_edges(&self.y);
        let (mw, _) = main.dim_in_pixel();
        let xa = Axis::centres(ex[0], ex[ex.len() - 1], &self.x, tick_count(mw, 90.0, s));
        let ya = Axis::centres(ey[0], ey[ey.len() - 1], &self.y, ny);
        let mut chart = frame.build(&main, xa, ya)?;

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
                let style = style
                    .color(&ink)
                    .pos(Pos::new(HPos::Center, VPos::Center));
                let step = 1.15 * size;
                let y0 = f64::from(r.1 + r.3) / 2.0 - step * (lines.len() as f64 - 1.0) / 2.0;
                for (k, line) in lines.iter().enumerate() {
                    let y = (y0 + k as f64 * step).round() as i32;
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
            .margin_right(px(s, 8.0))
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
            .label_style(frame.tick.clone())
            .axis_desc_style(frame.desc.clone())
            .set_all_tick_mark_size(frame.tick_len())
            .axis_style(BLACK);
        if !self.value_label.is_empty() {
            mesh.y_desc(self.value_label.as_str());
        }
        mesh.draw().map_err(de)?;

        // Grey swatch and its meaning under the colour bar, if any cell is grey.
        let any_missing = cells_missing(self);
        if any_missing && !self.missing_label.is_empty() {
            let sw = px(s, 16.0);
            let x0 = gap;
            let y0 = plot_y.end - side_top + frame.x_area("") / 2 - sw / 2;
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
            let style = fit_width(&side, &self.missing_label, 16.0 * s, 10.0 * s, false, room)?
                .pos(Pos::new(HPos::Left, VPos::Center));
            side.draw_text(
                &self.missing_label,
                &style,
                (x0 + sw + px(s, 6.0), y0 + sw / 2),
            )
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
