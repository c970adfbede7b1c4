//! The report's figures: the workspace's figure toolkit (`airlube_figure`, which knows nothing of
//! ships and writes no file) draws each figure into memory, and this module writes it as
//! `stem.png` and `stem.svg` into an output folder, each replaced atomically
//! ([`crate::outdir::atomic`]): the PNG is encoded into a temporary `.png` file beside its target
//! and renamed over it, the SVG written with [`write_atomic`].

use std::path::Path;

pub use airlube_figure::{
    min_span_range, BarChart, BarGroup, Colour, Draw, Drawn, Figure, FigureError, Format, Heatmap,
    MapExtras, MapMark, Marker, Panel, Series, SeriesStyle, Span, Stroke, Tornado, TornadoRow,
};

use crate::outdir::atomic::{output_path, replace_with, write_atomic, OutputError};

/// Renders `fig` to `dir/stem.png` and `dir/stem.svg`, each replaced atomically.
pub fn render(fig: &Figure, dir: &Path, stem: &str) -> Result<(), OutputError> {
    write_png_svg(|| airlube_figure::draw(fig), dir, stem)
}

/// Renders a grouped bar chart to `dir/stem.png` and `dir/stem.svg`, each replaced atomically.
pub fn render_bars(chart: &BarChart, dir: &Path, stem: &str) -> Result<(), OutputError> {
    write_png_svg(|| airlube_figure::draw_bars(chart), dir, stem)
}

/// Renders a tornado chart to `dir/stem.png` and `dir/stem.svg`, each replaced atomically.
pub fn render_tornado(chart: &Tornado, dir: &Path, stem: &str) -> Result<(), OutputError> {
    write_png_svg(|| airlube_figure::draw_tornado(chart), dir, stem)
}

/// Renders a heat map to `dir/stem.png` and `dir/stem.svg`, each replaced atomically.
pub fn render_heatmap(map: &Heatmap, dir: &Path, stem: &str) -> Result<(), OutputError> {
    render_heatmap_with(map, &MapExtras::default(), dir, stem)
}

/// Renders a heat map with a fixed colour scale and marked points to `dir/stem.png` and
/// `dir/stem.svg`, each replaced atomically.
pub fn render_heatmap_with(
    map: &Heatmap,
    extras: &MapExtras,
    dir: &Path,
    stem: &str,
) -> Result<(), OutputError> {
    write_png_svg(|| airlube_figure::draw_heatmap_with(map, extras), dir, stem)
}

/// Checks the stem, draws the figure with `draw`, then writes the PNG and the SVG, each
/// replaced atomically; a drawing error names the file it was meant for.
fn write_png_svg(
    draw: impl FnOnce() -> Result<Drawn, FigureError>,
    dir: &Path,
    stem: &str,
) -> Result<(), OutputError> {
    let png_path = output_path(dir, stem, "png")?;
    let svg_path = output_path(dir, stem, "svg")?;
    let drawn = draw().map_err(|e| match e {
        FigureError::InvalidData(message) => OutputError::InvalidData {
            path: dir.join(stem),
            message,
        },
        FigureError::Draw { format, message } => OutputError::Draw {
            path: match format {
                Format::Png => png_path.clone(),
                Format::Svg => svg_path.clone(),
            },
            message,
        },
        FigureError::Font(message) => OutputError::Font { message },
    })?;
    replace_with(
        &png_path,
        ".png",
        |source| OutputError::Io {
            path: png_path.clone(),
            source,
        },
        |tmp| {
            drawn.encode_png(tmp).map_err(|message| OutputError::Draw {
                path: png_path.clone(),
                message,
            })
        },
    )?;
    write_atomic(&svg_path, drawn.svg().as_bytes()).map_err(|source| OutputError::Io {
        path: svg_path.clone(),
        source,
    })
}
