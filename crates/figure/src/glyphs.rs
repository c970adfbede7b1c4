//! PNG text with correct glyph spacing. plotters 0.3.7 rasterises `ab_glyph` text by drawing each
//! glyph's outline from the pen position, dropping the glyph's left side bearing: a glyph with a
//! wide bearing (`l`, `i`, `t`) is drawn too far left, and a gap opens after it ("val ve dp",
//! "operat i on"). [`GlyphText`] wraps the bitmap backend and draws the figure font's text
//! itself, each glyph placed at its own outline bounds (pen position + bearing, with kerning),
//! with the same box, anchor, rotation and vertical placement as plotters (so [`Nudge`] keeps
//! holding); everything else is passed through unchanged.
//!
//! [`Nudge`]: super::backend::Nudge

use std::sync::OnceLock;

use ab_glyph::{point, Font, FontRef, ScaleFont};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontStyle,
};

/// A drawing backend whose sans-serif text is rasterised with each glyph's side bearing.
pub(super) struct GlyphText<B>(pub(super) B);

/// The figure font (DejaVu Sans, as registered for plotters' "sans-serif"): regular, bold.
fn faces() -> Option<&'static (FontRef<'static>, FontRef<'static>)> {
    static FACES: OnceLock<Option<(FontRef<'static>, FontRef<'static>)>> = OnceLock::new();
    FACES
        .get_or_init(|| {
            let regular = FontRef::try_from_slice(dejavu::sans::regular()).ok()?;
            let bold = FontRef::try_from_slice(dejavu::sans::bold()).ok()?;
            Some((regular, bold))
        })
        .as_ref()
}

/// Offset of a text box's top-left corner from its anchor point.
fn anchor_offset(h: HPos, v: VPos, (width, height): (i32, i32)) -> (i32, i32) {
    let dx = match h {
        HPos::Left => 0,
        HPos::Right => -width,
        HPos::Center => -width / 2,
    };
    let dy = match v {
        VPos::Top => 0,
        VPos::Center => -height / 2,
        VPos::Bottom => -height,
    };
    (dx, dy)
}

/// Every covered pixel of `text` at `size` px in `face` as `(x, y, coverage)`, relative to the
/// pen's start: pen advances and kerning as plotters measures the text's width, each outline at
/// its own pixel bounds (the bearing included), the top `size / 2` px above plotters' baseline.
pub(super) fn coverage(face: &FontRef<'_>, size: f64, text: &str) -> Vec<(i32, i32, f32)> {
    let font = face.as_scaled(size as f32);
    let mut out = Vec::new();
    let mut pen = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            pen += font.kern(p, id);
        }
        prev = Some(id);
        let glyph = id.with_scale_and_position(font.scale(), point(pen, 0.0));
        if let Some(q) = font.outline_glyph(glyph) {
            let r = q.px_bounds();
            let (x0, y0) = (r.min.x as i32, (size as f32 / 2.0 + r.min.y) as i32);
            q.draw(|x, y, a| out.push((x0 + x as i32, y0 + y as i32, a)));
        }
        pen += font.h_advance(id);
    }
    out
}

impl<B: DrawingBackend> DrawingBackend for GlyphText<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.blit_bitmap(pos, size, src)
    }

    /// The figure font drawn glyph by glyph at its bounds; other families as plotters draws them.
    // Matches another crate's enum: its other variants are all handled alike.
    #[allow(clippy::wildcard_enum_match_arm)]
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let Some((regular, bold)) = faces().filter(|_| style.family().as_str() == "sans-serif")
        else {
            return self.0.draw_text(text, style, pos);
        };
        let colour = style.color();
        if colour.alpha == 0.0 {
            return Ok(());
        }
        let face = match style.style() {
            FontStyle::Bold => bold,
            _ => regular,
        };
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let anchor = style.anchor();
        let (dx, dy) = anchor_offset(anchor.h_pos, anchor.v_pos, (max_x - min_x, max_y - min_y));
        let trans = style.transform();
        for (x, y, a) in coverage(face, style.size(), text) {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let ink = BackendColor {
                alpha: colour.alpha * f64::from(a),
                rgb: colour.rgb,
            };
            self.0.draw_pixel((pos.0 + x, pos.1 + y), ink)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Columns of `text` that carry ink (coverage above a half).
    fn inked_columns(text: &str) -> Vec<i32> {
        let (regular, _) = faces().expect("DejaVu Sans loads");
        let mut cols: Vec<i32> = coverage(regular, 40.0, text)
            .into_iter()
            .filter(|p| p.2 > 0.5)
            .map(|p| p.0)
            .collect();
        cols.sort_unstable();
        cols.dedup();
        cols
    }

    #[test]
    fn a_glyph_keeps_its_side_bearing() {
        // DejaVu Sans 'l' starts 193 font units right of the pen (3.2 px at a 40 px scale, which
        // ab_glyph takes as ascent − descent). Dropped, as plotters 0.3.7 does, its ink would
        // start at the pen and leave the whole bearing as a gap after it ("val ve dp").
        let (regular, _) = faces().expect("DejaVu Sans loads");
        let font = regular.as_scaled(40.0);
        let bearing = font.h_side_bearing(font.glyph_id('l'));
        assert!(bearing > 2.5, "bearing {bearing} px");
        let first = inked_columns("l")[0];
        assert!(
            (f64::from(first) - f64::from(bearing)).abs() <= 1.0,
            "'l' ink starts at {first} px, its bearing is {bearing} px"
        );
        // After "va", 'l' starts at the pen plus its bearing too.
        let pen = font.h_advance(font.glyph_id('v'))
            + font.kern(font.glyph_id('v'), font.glyph_id('a'))
            + font.h_advance(font.glyph_id('a'))
            + font.kern(font.glyph_id('a'), font.glyph_id('l'));
        let va = inked_columns("va");
        let l_start = inked_columns("val")
            .into_iter()
            .find(|c| c > va.last().expect("ink"))
            .expect("'l' has ink");
        assert!(
            (f64::from(l_start) - f64::from(pen + bearing)).abs() <= 1.0,
            "'l' of \"val\" starts at {l_start} px, expected {} px",
            pen + bearing
        );
    }

    #[test]
    fn text_spans_its_measured_width() {
        // The ink of "valve dp" ends within one glyph's bearing of the advance-sum width plotters
        // lays the text out with (so anchoring and centring hold).
        let (regular, _) = faces().expect("DejaVu Sans loads");
        let font = regular.as_scaled(40.0);
        let text = "valve dp";
        let mut width = 0.0;
        let mut prev = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                width += font.kern(p, id);
            }
            prev = Some(id);
            width += font.h_advance(id);
        }
        let cols = inked_columns(text);
        let last = *cols.last().expect("ink");
        assert!(
            (f64::from(last) - f64::from(width)).abs() < 6.0,
            "ink ends at {last} px, width {width} px"
        );
    }
}
