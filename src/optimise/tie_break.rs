//! The reductions of the capital tie-break ([`super::cheapest_within`]): the smallest value of one
//! design variable at which a property of the design still holds (the pipe diameter that keeps
//! the saving within the tie tolerance, the blower flow that keeps the saving). The values tried
//! lie on a fixed lattice of the variable's range, so that the answer does not depend on where in
//! a lattice cell the search happened to stop.

use super::PIPE_BISECTIONS;

/// The smallest unit coordinate in [0, x[k]] at which `good` holds, where `good(x)` holds, on the
/// lattice j/2¹⁰ of the range ([`PIPE_BISECTIONS`]): 0 if it holds there, else the smallest
/// lattice point found by bisection between 0 and the lattice point at or above x[k]. With a
/// property that holds above some value and not below it (a saving that does not fall as the
/// variable grows) the result is that value rounded up to the lattice, whatever x[k] was. When
/// the lattice point above x[k] does not hold, x[k] itself bounds the bisection from above.
pub(super) fn smallest_where(x: &[f64], k: usize, good: impl Fn(&[f64]) -> bool) -> f64 {
    let steps = (1usize << PIPE_BISECTIONS) as f64;
    let at = |j: usize| {
        let mut y = x.to_vec();
        y[k] = j as f64 / steps;
        y
    };
    if good(&at(0)) {
        return 0.0;
    }
    // Lattice indices: `lo` fails, `hi` holds (or stands for x[k] just below it).
    let (mut lo, mut hi) = (
        0,
        ((x[k] * steps).ceil() as usize).clamp(1, 1 << PIPE_BISECTIONS),
    );
    let mut value = if good(&at(hi)) {
        hi as f64 / steps
    } else {
        x[k]
    };
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if good(&at(mid)) {
            (hi, value) = (mid, mid as f64 / steps);
        } else {
            lo = mid;
        }
    }
    value
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A property that holds from 0.3 up: the lattice point at or above 0.3 (308/1024), from
    /// every start above it; a property holding everywhere gives 0; one that fails at the
    /// lattice point above the start keeps the start as the upper bound.
    #[test]
    fn the_lattice_answer_does_not_depend_on_the_start() {
        let from = |t: f64| move |y: &[f64]| y[1] >= t;
        for start in [0.3001, 0.31, 0.5, 0.77, 1.0] {
            let x = [0.9, start];
            assert_eq!(
                smallest_where(&x, 1, from(0.3)),
                308.0 / 1024.0,
                "start {start}"
            );
        }
        assert_eq!(smallest_where(&[0.5, 0.5], 0, from(-1.0)), 0.0);
        // Holds on [0.3, 0.4] only: from 0.4 the lattice point above (410/1024) fails.
        let band = |y: &[f64]| (0.3..=0.4).contains(&y[0]);
        assert_eq!(smallest_where(&[0.4], 0, band), 308.0 / 1024.0);
    }
}
