//! Markers and line strokes: the shapes drawn at data points and in legend samples, and the step
//! line of a binned series.

use plotters::element::{DynElement, IntoDynElement};
use plotters::prelude::*;

use super::{Marker, Stroke};

/// How one series looks in pixels.
#[derive(Debug, Clone, Copy)]
pub(super) struct Look {
    /// Line kind.
    pub(super) stroke: Stroke,
    /// Marker shape.
    pub(super) marker: Marker,
    /// Line and marker colour.
    pub(super) colour: RGBColor,
    /// Line width.
    pub(super) width: u32,
    /// Marker radius.
    pub(super) radius: i32,
    /// Whether markers get a black outline (over coloured backgrounds such as heat maps).
    pub(super) outline: bool,
}

impl Look {
    /// The line style.
    pub(super) fn line(&self) -> ShapeStyle {
        self.colour.stroke_width(self.width)
    }

    /// The marker at `at` (data or pixel coordinates), `None` for [`Marker::None`].
    pub(super) fn marker<'a, DB, C>(&self, at: C) -> Option<DynElement<'a, DB, C>>
    where
        DB: DrawingBackend + 'a,
        C: Clone + 'a,
    {
        let r = match self.marker {
            Marker::Star => (2.2 * f64::from(self.radius)).round() as i32,
            Marker::None
            | Marker::Circle
            | Marker::Square
            | Marker::Triangle
            | Marker::Diamond
            | Marker::Ring
            | Marker::Cross => self.radius,
        };
        let fill = self.colour.filled();
        // A star (an optimum) is always outlined so it stands out over other markers.
        let edge = if self.outline || self.marker == Marker::Star {
            BLACK.stroke_width(1)
        } else {
            self.colour.stroke_width(1)
        };
        let polygon = |pts: Vec<(i32, i32)>| {
            let mut closed = pts.clone();
            closed.push(pts[0]);
            (EmptyElement::at(at.clone())
                + Polygon::new(pts, fill)
                + PathElement::new(closed, edge))
            .into_dyn()
        };
        let el = match self.marker {
            Marker::None => return None,
            Marker::Circle => (EmptyElement::at(at.clone())
                + Circle::new((0, 0), r, fill)
                + Circle::new((0, 0), r, edge))
            .into_dyn(),
            Marker::Ring => (EmptyElement::at(at.clone())
                + Circle::new((0, 0), r, WHITE.filled())
                + Circle::new((0, 0), r, self.colour.stroke_width(self.width.max(2))))
            .into_dyn(),
            Marker::Square => {
                let q = (0.85 * f64::from(r)).round() as i32;
                polygon(vec![(-q, -q), (q, -q), (q, q), (-q, q)])
            }
            Marker::Triangle => {
                let h = (1.15 * f64::from(r)).round() as i32;
                polygon(vec![(0, -h), (h, h * 3 / 4), (-h, h * 3 / 4)])
            }
            Marker::Diamond => {
                let h = (1.6 * f64::from(r)).round() as i32;
                polygon(vec![(0, -h), (h, 0), (0, h), (-h, 0)])
            }
            Marker::Star => polygon(star(r)),
            Marker::Cross => {
                let style = self.colour.stroke_width(self.width.max(2) + 1);
                (EmptyElement::at(at.clone())
                    + PathElement::new(vec![(-r, -r), (r, r)], style)
                    + PathElement::new(vec![(-r, r), (r, -r)], style))
                .into_dyn()
            }
        };
        Some(el)
    }
}

/// Vertices of a five-pointed star of outer radius `r` pixels, pointing up.
fn star(r: i32) -> Vec<(i32, i32)> {
    (0..10)
        .map(|k| {
            let rad = if k % 2 == 0 {
                f64::from(r)
            } else {
                0.45 * f64::from(r)
            };
            let a = std::f64::consts::PI * (f64::from(k) / 5.0 - 0.5);
            (
                (rad * a.cos()).round() as i32,
                (rad * a.sin()).round() as i32,
            )
        })
        .collect()
}

/// The step line of a run of finite points in order: a horizontal segment over each point's bin
/// (half-way to its neighbours; a lone point gets a bin of ±0.5 % of its magnitude, at least
/// ±0.5), joined by vertical risers.
pub(super) fn steps(run: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let n = run.len();
    let half = |i: usize| -> (f64, f64) {
        let left = if i > 0 {
            0.5 * (run[i].0 - run[i - 1].0)
        } else if n > 1 {
            0.5 * (run[1].0 - run[0].0)
        } else {
            (0.005 * run[0].0.abs()).max(0.5)
        };
        let right = if i + 1 < n {
            0.5 * (run[i + 1].0 - run[i].0)
        } else {
            left
        };
        (run[i].0 - left, run[i].0 + right)
    };
    let mut out = Vec::with_capacity(2 * n);
    for (i, p) in run.iter().enumerate() {
        let (a, b) = half(i);
        out.push((a, p.1));
        out.push((b, p.1));
    }
    out
}
