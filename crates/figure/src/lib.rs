//! airlube's figure toolkit, a leaf crate of the workspace: line/point panels, grouped bar
//! charts, tornado charts and heat maps, each drawn as a PNG image and an SVG text from the same
//! drawing code (generic over the plotters backend). Submodules: `backend` (PNG/SVG drawing),
//! `fonts` (text), `glyphs` (PNG glyph placement), `axes` (ticks, frame), `legend`, `marks`
//! (markers, strokes), `line`, `bars`, `tornado`, `heatmap` and `colour_bar`.
//!
//! Everything here is data-driven: callers hand over numbers, labels (axis labels carry their
//! units, e.g. `"ship speed [kn]"`) and colours; nothing knows about the plant, and the compiler
//! keeps it so (this crate cannot name `airlube`, which depends on it). Nothing here writes a
//! file either: a figure is drawn into memory ([`Drawn`]) and the caller stores it (airlube's
//! report writes both files atomically into its output folder).
//!
//! * Non-finite values never fail a render. A NaN or infinite point of a [`Series`] is skipped
//!   and breaks its line (so a point whose neighbours are both non-finite draws nothing in
//!   [`Draw::Line`] style); a panel without any finite point is drawn empty with the note
//!   "no finite data". A non-finite bar is not drawn. A non-finite heat-map value is drawn like a
//!   missing one (grey, hatched).
//! * Series are drawn as lines (solid, dashed or steps over each point's bin) with markers
//!   ([`Draw::Styled`]); [`Draw::Events`] draws dashed vertical lines, [`Draw::UpperLimit`] and
//!   [`Draw::LowerLimit`] a dashed limit with a light band beyond it. Markers are drawn over
//!   every line, in series order, so the last series is on top.
//! * Heat-map axes carry round ticks over the cells' span; [`draw_heatmap_with`] adds a shared
//!   colour scale and marked points.
//! * Text is drawn as given: a subscript keeps its underscore in every text (`K_d`, `β_lim`,
//!   `W_as,max`) — Unicode has subscript forms of only some letters (none of b, c, d, f, g, q,
//!   w, y, z or capitals), and a mix of both styles in one report reads worse than either.
//! * Axis ranges are automatic, with a 5 % margin on each side (bar charts keep zero on the value
//!   axis and add the margin away from it); [`Panel::y_range`] fixes a panel's value axis, and
//!   data outside it is clipped.
//! * Legends (white box, black border) go where they hide no data, no limit and no event line
//!   (over the plot's whole height): a free corner of the plot; else, for an automatic value
//!   axis, a corner freed by extending the axis upwards (if the legend takes at most half the
//!   height); else right of the plot; else above it; else (a plot too small for that) the corner
//!   hiding least, with the event lines crossing it drawn again over it.
//! * [`min_span_range`] gives a near-constant quantity a value axis of a minimum span.
//! * Text is sized for a 1200 × 800 figure (figure titles 28 px and panel titles 24 px, bold;
//!   axis labels 19 px; tick labels and legends 16 px) and scaled with the figure's size (×0.75
//!   to ×3). A figure's title keeps 3 % of the width free on each side (a line shrinks to fit,
//!   down to 60 %, then wraps).
//! * PNG text is rasterised from the embedded DejaVu Sans (registered once as "sans-serif"),
//!   each glyph at its own outline bounds (`glyphs`: plotters' rasteriser drops side bearings);
//!   SVG text is drawn by the viewer's own sans-serif font, so its widths can differ slightly.
//! * The PNG is drawn into an in-memory RGB buffer and encoded by plotters' bitmap encoder into
//!   the file the caller names ([`Drawn::encode_png`]: plotters encodes only to a path, whose
//!   extension picks the format); the SVG is built in memory ([`Drawn::svg`]).

#![warn(missing_docs)]
// A failure is an error value, never a panic: no `unwrap`/`expect` outside tests (the
// workspace's clippy.toml allows them in `#[cfg(test)]` code), and a match on one of the crate's
// enums names every variant.
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::wildcard_enum_match_arm
)]

mod axes;
mod backend;
mod bars;
mod colour_bar;
mod fonts;
mod glyphs;
mod heatmap;
mod legend;
mod line;
mod marks;
mod tornado;

use plotters::style::RGBColor;

pub use axes::min_span_range;
use backend::draw_png_svg;
pub use backend::{Drawn, FigureError, Format};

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

    /// The colour half-way to white (a light companion of a series, e.g. its band).
    pub fn pale(self) -> Colour {
        let RGBColor(r, g, b) = self.rgb();
        let mix = |c: u8| u8::try_from((u16::from(c) + 255) / 2).unwrap_or(u8::MAX);
        Colour::Rgb(mix(r), mix(g), mix(b))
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
    /// A line of the given stroke and the given marker at each point.
    Styled(Stroke, Marker),
    /// Events: a dashed vertical line across the plot at each abscissa (the ordinates are
    /// ignored and do not enter the value axis).
    Events,
    /// An upper limit: a dashed horizontal line at the first ordinate across the whole plot and a
    /// light band above it (the abscissae are ignored).
    UpperLimit,
    /// A lower limit: as [`Draw::UpperLimit`], with the band below the line.
    LowerLimit,
}

/// The line of a [`Draw::Styled`] series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// No line.
    None,
    /// A solid line through the points.
    Solid,
    /// A dashed line through the points.
    Dashed,
    /// Steps: a horizontal segment over each point's bin (half-way to its neighbours), joined
    /// by vertical risers; a non-finite point breaks the steps.
    Steps,
}

/// The marker of a [`Draw::Styled`] series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// No marker.
    None,
    /// A filled circle.
    Circle,
    /// A filled square.
    Square,
    /// A filled upward triangle.
    Triangle,
    /// A filled diamond.
    Diamond,
    /// An open circle (ring).
    Ring,
    /// A diagonal cross.
    Cross,
    /// A filled five-pointed star, drawn larger (for an optimum).
    Star,
}

impl Draw {
    /// The stroke and marker of a data series (limits and events: their line only).
    fn look(self) -> (Stroke, Marker) {
        match self {
            Draw::Line => (Stroke::Solid, Marker::None),
            Draw::Points => (Stroke::None, Marker::Circle),
            Draw::LineAndPoints => (Stroke::Solid, Marker::Circle),
            Draw::Styled(stroke, marker) => (stroke, marker),
            Draw::Events | Draw::UpperLimit | Draw::LowerLimit => (Stroke::Dashed, Marker::None),
        }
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
    /// A fixed horizontal range `(low, high)` (e.g. shared by panels stacked over one
    /// abscissa); `None` for automatic.
    pub x_range: Option<(f64, f64)>,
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
                x_range: None,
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

/// One parameter of a [`Tornado`]: the change of the output at its low and high value.
#[derive(Debug, Clone, PartialEq)]
pub struct TornadoRow {
    /// Row label, e.g. `"max. friction reduction DR_max = 0.30 [-]"`.
    pub label: String,
    /// Change of the output at the low value (non-finite: no bar).
    pub low: f64,
    /// Change of the output at the high value.
    pub high: f64,
}

/// A tornado chart: one row per parameter, horizontal bars of the output's change at the low
/// and high value, rows sorted by effect (largest `max(|low|, |high|)` on top; rows without a
/// finite change last, in their given order).
#[derive(Debug, Clone, PartialEq)]
pub struct Tornado {
    /// Title (may be empty).
    pub title: String,
    /// Horizontal axis label, with its unit, e.g. `"change of fuel saved [t/yr]"`.
    pub value_label: String,
    /// The rows, in any order.
    pub rows: Vec<TornadoRow>,
    /// Legend text of the low bars, e.g. `"parameter −20 %"`.
    pub low_label: String,
    /// Legend text of the high bars.
    pub high_label: String,
    /// Image size `(width, height)` in pixels.
    pub size: (u32, u32),
}

impl Tornado {
    /// The rows sorted by effect, largest first (the order drawn top to bottom).
    pub fn sorted_rows(&self) -> Vec<&TornadoRow> {
        let effect = |r: &TornadoRow| {
            [r.low, r.high]
                .into_iter()
                .filter(|v| v.is_finite())
                .map(f64::abs)
                .fold(f64::NAN, f64::max)
        };
        let mut rows: Vec<&TornadoRow> = self.rows.iter().collect();
        rows.sort_by(|a, b| {
            let (ea, eb) = (effect(a), effect(b));
            match (ea.is_nan(), eb.is_nan()) {
                (false, false) => eb.total_cmp(&ea),
                (a_nan, b_nan) => a_nan.cmp(&b_nan),
            }
        });
        rows
    }
}

/// A marked point of a heat map (e.g. the optimum or the start design), with a legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct MapMark {
    /// Legend text.
    pub label: String,
    /// Horizontal position (data units of the map's axis).
    pub x: f64,
    /// Vertical position.
    pub y: f64,
    /// Marker shape.
    pub marker: Marker,
    /// Marker colour (drawn with a black outline over the cells).
    pub colour: Colour,
}

/// A range `(low, high)` of an axis, in data units.
pub type Span = (f64, f64);

/// Additions to a [`Heatmap`]: a fixed colour scale (shared by a set of maps) and marked points.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MapExtras {
    /// The colour scale's `(low, high)`; `None` for the map's own value range. Values outside
    /// are drawn in the end colours.
    pub value_range: Option<(f64, f64)>,
    /// Points marked on top of the cells, listed in the legend under the colour bar.
    pub marks: Vec<MapMark>,
    /// Logarithmic `(horizontal, vertical)` axes, for variables spanning decades: cell edges at
    /// the geometric means of neighbouring centres, ticks at 1, 2, 5 × 10ᵏ (centres must be
    /// positive).
    pub log_axes: (bool, bool),
    /// Legend lines under the colour bar explaining the cell labels, e.g.
    /// `"valve dp: valve pressure P_bp ≥ P_s"`; empty for none.
    pub label_key: Vec<String>,
    /// The domains `(horizontal, vertical)` the cells tile, e.g. a design variable's bounds:
    /// the outer cells end at the domain's ends instead of half a spacing beyond the outer
    /// centres, so the plotted area is the domain. `None` for the centres' own span; a domain
    /// must hold every centre.
    pub domain: (Option<Span>, Option<Span>),
}

/// Draws `fig` as a PNG image and an SVG text.
pub fn draw(fig: &Figure) -> Result<Drawn, FigureError> {
    draw_png_svg(fig)
}

/// Draws a grouped bar chart as a PNG image and an SVG text.
pub fn draw_bars(chart: &BarChart) -> Result<Drawn, FigureError> {
    draw_png_svg(chart)
}

/// Draws a tornado chart as a PNG image and an SVG text.
pub fn draw_tornado(chart: &Tornado) -> Result<Drawn, FigureError> {
    draw_png_svg(chart)
}

/// Draws a heat map as a PNG image and an SVG text.
pub fn draw_heatmap(map: &Heatmap) -> Result<Drawn, FigureError> {
    draw_heatmap_with(map, &MapExtras::default())
}

/// Draws a heat map with a fixed colour scale and marked points as a PNG image and an SVG text.
pub fn draw_heatmap_with(map: &Heatmap, extras: &MapExtras) -> Result<Drawn, FigureError> {
    draw_png_svg(&heatmap::WithExtras { map, extras })
}
