//! Rendering to PNG and SVG: the drawable trait, the backends' text correction and the
//! atomic file output.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::VPos;
use plotters::style::{register_font, FontStyle};

use super::glyphs::GlyphText;
use crate::outdir::atomic::{one_line, output_path, replace_with, write_atomic, OutputError};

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

/// Formats a plotters error as one line.
pub(super) fn de<E: std::fmt::Display>(e: E) -> String {
    one_line(&e.to_string())
}

/// Largest image side accepted, in pixels.
pub(super) const MAX_SIDE: u32 = 8_192;

/// Smallest image side accepted, in pixels.
pub(super) const MIN_SIDE: u32 = 100;

/// Draws `plot` into an in-memory RGB buffer and an SVG string, then writes both files.
pub(super) fn write_png_svg<P: Plot>(plot: &P, dir: &Path, stem: &str) -> Result<(), OutputError> {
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
        let root = GlyphText(BitMapBackend::with_buffer(&mut rgb, (w, h))).into_drawing_area();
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
pub(super) fn ensure_fonts() -> Result<(), OutputError> {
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
