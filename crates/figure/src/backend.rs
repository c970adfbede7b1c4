//! Drawing to PNG and SVG: the drawable trait, the backends' text correction, the drawn figure
//! and its errors.

use std::fmt;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::VPos;
use plotters::style::{register_font, FontStyle};

use super::glyphs::GlyphText;

/// Something drawable on any plotters backend.
pub(super) trait Plot {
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
pub(super) struct Nudge(f64);

impl Nudge {
    /// For the bitmap (PNG) backend.
    pub(super) const PNG: Nudge = Nudge(0.2);
    /// For the SVG backend.
    pub(super) const SVG: Nudge = Nudge(0.0);

    /// Pixels to move text of `size` pixels anchored at `v` down.
    pub(super) fn dy(self, size: f64, v: VPos) -> i32 {
        let f = match v {
            VPos::Top => 0.75,
            VPos::Center => 1.0,
            VPos::Bottom => 0.35,
        };
        (self.0 * f * size).round() as i32
    }
}

/// Result of drawing code; the error is plotters' message.
pub(super) type DrawResult<T = ()> = Result<T, String>;

/// Formats a plotters error as one line (some of its messages span several).
pub(super) fn de<E: fmt::Display>(e: E) -> String {
    e.to_string()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Largest image side accepted, in pixels.
pub(super) const MAX_SIDE: u32 = 8_192;

/// Smallest image side accepted, in pixels.
pub(super) const MIN_SIDE: u32 = 100;

/// The two images a figure is drawn as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// The bitmap, encoded as PNG.
    Png,
    /// The vector image.
    Svg,
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Png => "PNG",
            Format::Svg => "SVG",
        })
    }
}

/// Why a figure could not be drawn, in one line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FigureError {
    /// The data cannot be drawn as asked (an image size out of range, mismatched lengths, …).
    #[error("{0}")]
    InvalidData(String),
    /// plotters failed to draw one of the images.
    #[error("{format}: {message}")]
    Draw {
        /// The image being drawn.
        format: Format,
        /// plotters' message, as one line.
        message: String,
    },
    /// The embedded fonts could not be registered with plotters.
    #[error("{0}")]
    Font(String),
}

/// A figure drawn in memory: the PNG's RGB pixels and the SVG text, of the same size.
#[derive(Debug, Clone)]
pub struct Drawn {
    /// Width and height in pixels.
    size: (u32, u32),
    /// Row-major RGB pixels of the bitmap, 3 bytes each.
    rgb: Vec<u8>,
    /// The SVG document.
    svg: String,
}

impl Drawn {
    /// The SVG document.
    pub fn svg(&self) -> &str {
        &self.svg
    }

    /// Width and height in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Encodes the bitmap as PNG into the file `path`, which must end in `.png` (plotters
    /// encodes only to a path and picks the format from its extension; its `image` dependency
    /// is not re-exported). The message is plotters' or the file system's, as one line.
    pub fn encode_png(&self, path: &Path) -> Result<(), String> {
        let mut file = BitMapBackend::new(path, self.size);
        file.blit_bitmap((0, 0), self.size, &self.rgb)
            .and_then(|()| file.present())
            .map_err(de)
    }
}

/// Draws `plot` into an in-memory RGB buffer and an SVG string.
pub(super) fn draw_png_svg<P: Plot>(plot: &P) -> Result<Drawn, FigureError> {
    let (w, h) = plot.size();
    if !(MIN_SIDE..=MAX_SIDE).contains(&w) || !(MIN_SIDE..=MAX_SIDE).contains(&h) {
        return Err(FigureError::InvalidData(format!(
            "image size {w}×{h} px is outside {MIN_SIDE}..={MAX_SIDE} px per side"
        )));
    }
    plot.check().map_err(FigureError::InvalidData)?;
    ensure_fonts()?;
    let mut rgb = vec![0u8; 3 * w as usize * h as usize];
    {
        let root = GlyphText(BitMapBackend::with_buffer(&mut rgb, (w, h))).into_drawing_area();
        plot.draw(&root, Nudge::PNG)
            .and_then(|()| root.present().map_err(de))
            .map_err(|message| FigureError::Draw {
                format: Format::Png,
                message,
            })?;
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        plot.draw(&root, Nudge::SVG)
            .and_then(|()| root.present().map_err(de))
            .map_err(|message| FigureError::Draw {
                format: Format::Svg,
                message,
            })?;
    }
    Ok(Drawn {
        size: (w, h),
        rgb,
        svg,
    })
}

/// Registers DejaVu Sans (regular and bold) as plotters' "sans-serif", once per process.
pub(super) fn ensure_fonts() -> Result<(), FigureError> {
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
        .map_err(FigureError::Font)
}
