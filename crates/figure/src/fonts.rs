//! Text: the figure's scale, fonts, measured text, shrinking and wrapping to fit, titles.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontFamily, FontStyle};

use super::backend::{de, DrawResult, Nudge};

/// Text scale of a figure: 1 for 1200 × 800, proportional otherwise, within 0.75..=3.
pub(super) fn scale((w, h): (u32, u32)) -> f64 {
    (f64::from(w) / 1200.0)
        .min(f64::from(h) / 800.0)
        .clamp(0.75, 3.0)
}

/// `v` pixels at scale `s`.
pub(super) fn px(s: f64, v: f64) -> i32 {
    (v * s).round() as i32
}

/// The sans-serif font at `size` pixels.
pub(super) fn font(size: f64, bold: bool) -> TextStyle<'static> {
    let style = if bold {
        FontStyle::Bold
    } else {
        FontStyle::Normal
    };
    TextStyle::from(FontDesc::new(FontFamily::SansSerif, size, style))
}

/// Width and height of `text` in `style`, in pixels.
pub(super) fn text_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
) -> DrawResult<(i32, i32)> {
    let (w, h) = area.estimate_text_size(text, style).map_err(de)?;
    Ok((w as i32, h as i32))
}

/// The largest font size from `size` down to `min` (1 px steps) at which `text` is at most
/// `max_w` wide; `min` if none is.
pub(super) fn fit_size<DB: DrawingBackend>(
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
/// empty title); see [`titled_block`] for a text of several lines.
pub(super) fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
    pad: i32,
    nudge: Nudge,
) -> DrawResult<DrawingArea<DB, Shift>> {
    let lines = text.lines().count();
    titled_block(area, text, (size, pad, TITLE_MARGIN), nudge, lines)
}

/// Size of a title's second and later lines (notes) relative to its first.
const NOTE_SIZE: f64 = 0.72;

/// Height of a title block of `lines` lines whose first line is `size` px, with `pad` above and
/// below.
pub(super) fn title_height(size: f64, pad: i32, lines: usize) -> i32 {
    if lines == 0 {
        return 0;
    }
    let notes = (lines - 1) as f64 * 1.25 * NOTE_SIZE * size;
    (size + notes).round() as i32 + 2 * pad
}

/// Side margin of a figure's title, as a fraction of its width (on each side).
pub(super) const TITLE_MARGIN: f64 = 0.03;

/// Width available to a title line in an area `aw` px wide with padding `pad` and a side
/// margin of `margin` of the width: the area less the margin (at least `pad`) on each side.
pub(super) fn title_width(aw: u32, pad: i32, margin: f64) -> i32 {
    let side = (margin * f64::from(aw)).ceil() as i32;
    aw as i32 - 2 * side.max(pad)
}

/// Draws `text` centred at the top of `area` and returns the area below a block of `reserve`
/// lines (at least the text's own), so panels of one figure keep their plots aligned. The first
/// line is bold at `size`, each further line (a note, after `\n`) regular at 72 % of it; each
/// line's font shrinks (to 60 %) to fit the width ([`title_width`]: `pad` and a side margin of
/// `margin` of the width; a figure's title keeps [`TITLE_MARGIN`]), and a first line still too
/// wide is wrapped (a note).
pub(super) fn titled_block<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    (size, pad, margin): (f64, i32, f64),
    nudge: Nudge,
    reserve: usize,
) -> DrawResult<DrawingArea<DB, Shift>> {
    if text.is_empty() && reserve == 0 {
        return Ok(area.clone());
    }
    let (aw, _) = area.dim_in_pixel();
    let width = title_width(aw, pad, margin);
    // The first line shrinks to fit (wrapped if it cannot); notes are wrapped at the width.
    let mut lines: Vec<(String, bool)> = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.to_string();
        let smallest = font(0.6 * size, true);
        if k == 0 && text_size(area, &line, &smallest)?.0 > width {
            let style = font(0.8 * size, true);
            let mut parts = wrap(area, &line, &style, width)?.into_iter();
            lines.extend(parts.next().map(|p| (p, true)));
            lines.extend(parts.map(|p| (p, false)));
        } else if k == 0 {
            lines.push((line, true));
        } else {
            let style = font(NOTE_SIZE * size, false);
            for part in wrap(area, &line, &style, width)? {
                lines.push((part, false));
            }
        }
    }
    let mut y = f64::from(pad);
    for (line, bold) in &lines {
        let want = if *bold { size } else { NOTE_SIZE * size };
        let fitted = fit_size(area, line, (want, 0.6 * want), *bold, width)?;
        area.draw_text(
            line,
            &font(fitted, *bold).pos(Pos::new(HPos::Center, VPos::Top)),
            (
                aw as i32 / 2,
                y.round() as i32 + nudge.dy(fitted, VPos::Top),
            ),
        )
        .map_err(de)?;
        y += if *bold { size } else { 1.25 * want };
    }
    let lines = reserve.max(lines.len());
    Ok(area.split_vertically(title_height(size, pad, lines)).1)
}

/// `text` broken at spaces into lines at most `max_w` wide in `style` (a single word wider than
/// that stays on its own line). A short word after a number — a unit, "500 s" — never starts a
/// line alone: the number moves down with it.
pub(super) fn wrap<DB: DrawingBackend>(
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
            if is_unit(word) {
                if let Some((head, number)) = last.rsplit_once(' ') {
                    if number.ends_with(|c: char| c.is_ascii_digit()) {
                        let moved = format!("{number} {word}");
                        *last = head.to_string();
                        lines.push(moved);
                        continue;
                    }
                }
            }
        }
        lines.push(word.to_string());
    }
    Ok(lines)
}

/// Whether `word` may be a unit after a number ("s", "kW", "°C", "%;"): short, no digit.
fn is_unit(word: &str) -> bool {
    let core = word.trim_end_matches([',', ';', '.', ')']);
    !core.is_empty() && core.chars().count() <= 4 && !core.chars().any(|c| c.is_ascii_digit())
}

/// The largest font from `size` down to `min` at which `text`, wrapped, fits `max_w × max_h`,
/// with its lines; the smallest size if nothing fits.
pub(super) fn fit_box<DB: DrawingBackend>(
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

/// `v` to three significant digits (at least no decimals above 1000), for value labels:
/// `1.954` → `1.95`, `-52.37` → `-52.4`, `1234.5` → `1235`, `0` → `0`.
pub(super) fn short_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { format!("{v}") };
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::{BitMapBackend, IntoDrawingArea};

    /// "… 500 s" wrapped where "500" still fits on the line but "500 s" does not: the unit takes
    /// its number to the next line instead of standing alone.
    #[test]
    fn a_unit_stays_with_its_number() {
        super::super::backend::ensure_fonts().expect("DejaVu Sans registers");
        let mut buf = vec![0u8; 800 * 100 * 3];
        let area = BitMapBackend::with_buffer(&mut buf, (800, 100)).into_drawing_area();
        let style = font(20.0, false);
        let head = "olive: deadline t = 200, 500";
        let max_w = text_size(&area, head, &style).unwrap().0 + 1;
        let lines = wrap(&area, &format!("{head} s"), &style, max_w).unwrap();
        assert_eq!(lines, ["olive: deadline t = 200,", "500 s"]);
        // Words that are not units wrap as before.
        let lines = wrap(&area, &format!("{head} seconds"), &style, max_w).unwrap();
        assert_eq!(lines, [head, "seconds"]);
    }

    /// A title too long for its figure (the saving figure's, with the design) keeps a margin of
    /// 3 % of the width free of ink on each side: shrunk, then wrapped; a note too.
    #[test]
    fn titles_keep_their_margins() {
        super::super::backend::ensure_fonts().expect("DejaVu Sans registers");
        let (w, h) = (1300u32, 240u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let area = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            let title = "Net fuel saving per speed bin (reference policy); droop law, d_p 0.300 m, \
                         β_lim 0.2000, W_as,max 800.0 kW, K_d 10.00 W/Pa, and again: droop law, d_p 0.300 m, \
                         β_lim 0.2000, W_as,max 800.0 kW, K_d 10.00 W/Pa\n\
                         a note as long as the title to be wrapped at the margins, a note as long \
                         as the title to be wrapped at the margins, a note as long as the title to be wrapped at \
                         the margins, and longer";
            let rest = titled(&area, title, 28.0, 4, Nudge::PNG).unwrap();
            // Wrapped: the title and the note take two lines each.
            let block = h - rest.dim_in_pixel().1;
            assert!(block >= title_height(28.0, 4, 4) as u32, "{block} px");
        }
        let side = (0.03 * f64::from(w)) as u32;
        let inked = |x: u32| (0..h).any(|y| buf[((y * w + x) * 3) as usize] < 200);
        assert!((side..w - side).any(inked), "no title drawn");
        for x in (0..side).chain(w - side..w) {
            assert!(!inked(x), "ink at x = {x} within the 3 % margin");
        }
        assert_eq!(title_width(1300, 4, TITLE_MARGIN), 1300 - 2 * 39);
        assert_eq!(title_width(100, 8, TITLE_MARGIN), 100 - 16);
        assert_eq!(title_width(1300, 4, 0.0), 1300 - 8);
    }
}
