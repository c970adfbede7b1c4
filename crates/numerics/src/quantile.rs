//! Sample quantiles: linear interpolation between order statistics (R. J. Hyndman and Y. Fan,
//! "Sample quantiles in statistical packages", Am. Stat. 50 (1996) 361–365, definition 7: the
//! default of R and NumPy).
//!
//! The interpolation between the order statistics a ≤ b at fraction f is evaluated as
//! (1 − f) a + f b, each product and the sum rounded once, clamped into [a, b]
//! ([`interpolate`]). Unlike the textbook a + f (b − a) (equal in exact arithmetic, apart in
//! the last bit or two), it is non-decreasing in a and in b in floating point too — every
//! rounding step is — and it gives a when a = b. So a quantile computed from a superset's
//! larger order statistics is never below the quantile itself ([`quantile_upper_bound`]), bit
//! for bit: the proof a robust search relies on when it stops evaluating a design
//! (`optimise::robust`).

/// (1 − f) a + f b for a ≤ b and 0 ≤ f ≤ 1, clamped into [a, b]: non-decreasing in a and in
/// b under rounding (module documentation), exactly a for f = 0 or a = b.
pub fn interpolate(a: f64, b: f64, f: f64) -> f64 {
    if f == 0.0 || a == b {
        return a;
    }
    let q = (1.0 - f) * a + f * b;
    // Clamped by comparisons (a NaN end or sum passes through as NaN, as a + f (b − a) would).
    if q < a {
        a
    } else if q > b {
        b
    } else {
        q
    }
}

/// The `p`-quantile (0 ≤ p ≤ 1) of `values` (h = (n − 1) p, between the order statistics
/// ⌊h⌋ and ⌊h⌋ + 1, [`interpolate`]); `None` if empty. An order statistic hit exactly (h
/// whole) is returned as it is, also beside an infinite neighbour (which would otherwise make
/// it NaN).
pub fn quantile(values: &[f64], p: f64) -> Option<f64> {
    quantile_upper_bound(values, values.len(), p)
}

/// An upper bound of the `p`-quantile of `n` values of which only `known` are known (the others
/// may be anything): [`quantile`]'s formula with the order statistics ⌊h⌋ and ⌊h⌋ + 1 of the
/// `n` values replaced by those of the known ones, which are no lower (a value added to a set
/// can only lower its k-th smallest), so the bound holds bit for bit ([`interpolate`] is
/// monotone); with every value known it is the quantile itself. `None` while fewer values are
/// known than that rank needs (⌊h⌋ + 1, or ⌊h⌋ + 2 when h is not whole), if `known` holds more
/// than `n` values, or if `n` is 0.
pub fn quantile_upper_bound(known: &[f64], n: usize, p: f64) -> Option<f64> {
    if known.len() > n || known.len() < bound_needs(n, p) {
        return None;
    }
    let h = (n.checked_sub(1)? as f64) * p;
    let lo = h.floor() as usize;
    let f = h - lo as f64;
    let mut x = known.to_vec();
    x.sort_by(f64::total_cmp);
    let hi = (lo + 1).min(n - 1);
    Some(if f == 0.0 {
        x[lo]
    } else {
        interpolate(x[lo], x[hi], f)
    })
}

/// The fewest of `n` values from which [`quantile_upper_bound`] bounds the `p`-quantile: with
/// h = (n − 1) p, ⌊h⌋ + 1 when h is whole (the quantile is that order statistic), else ⌊h⌋ + 2
/// (it interpolates towards the next one); at least 1, at most `n`.
pub fn bound_needs(n: usize, p: f64) -> usize {
    let h = (n.saturating_sub(1) as f64) * p;
    let lo = h.floor() as usize;
    let need = if h - lo as f64 == 0.0 { lo + 1 } else { lo + 2 };
    need.clamp(1, n.max(1))
}

/// The indices of `values` in ascending order of value (`total_cmp`), ties by index.
pub fn ascending(values: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..values.len()).collect();
    idx.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
    idx
}

#[cfg(test)]
mod tests {
    use super::{quantile, quantile_upper_bound};

    /// Of 1..=10, P10 is 1 + 0.9 × (2 − 1) = 1.9 (h = 0.9). Knowing only 5, 2 and 9 the bound is
    /// 2 + 0.9 × (5 − 2) = 4.7; knowing 1 alone there is none (the second-smallest is unknown);
    /// knowing all it is 1.9 itself.
    #[test]
    fn the_bound_holds_and_tightens_to_the_quantile() {
        let all: Vec<f64> = (1..=10).map(f64::from).collect();
        assert!((quantile(&all, 0.1).unwrap() - 1.9).abs() < 1e-15);
        let b = quantile_upper_bound(&[5.0, 2.0, 9.0], 10, 0.1).unwrap();
        assert!((b - 4.7).abs() < 1e-15);
        assert_eq!(quantile_upper_bound(&[1.0], 10, 0.1), None);
        assert_eq!(quantile_upper_bound(&all, 10, 0.1), quantile(&all, 0.1));
        assert_eq!(quantile_upper_bound(&all, 9, 0.1), None);
    }

    /// The interpolation is monotone in both ends under rounding and exact at equal ends: over
    /// a grid of ends a few ulps apart (where a + f (b − a) is not monotone) and fractions.
    #[test]
    fn interpolation_is_monotone_and_exact_at_equal_ends() {
        let base = [0.1, 85.0, 127.3, -611_388.2, 1.0e-3];
        let fracs = [0.3, 0.1, 0.7, 0.3f64.next_down(), 0.9];
        for &x in &base {
            let ulps: Vec<f64> = (0..12)
                .scan(x, |v: &mut f64, _| {
                    let r = *v;
                    *v = v.next_up();
                    Some(r)
                })
                .collect();
            for &f in &fracs {
                for (i, &a) in ulps.iter().enumerate() {
                    assert_eq!(super::interpolate(a, a, f), a);
                    for &b in &ulps[i..] {
                        let q = super::interpolate(a, b, f);
                        assert!(a <= q && q <= b);
                        assert!(q <= super::interpolate(a, b.next_up(), f));
                        if a.next_up() <= b {
                            assert!(q <= super::interpolate(a.next_up(), b, f));
                        }
                    }
                }
            }
        }
    }

    /// Definition 7 at hand-computed points: for 1..=5, P10 = 1 + 0.4 × (2 − 1) = 1.4, P50 = 3;
    /// P0 beside an infinite P100 is the smallest value, not NaN.
    #[test]
    fn quantiles_interpolate_order_statistics() {
        let v = [5.0, 1.0, 4.0, 2.0, 3.0];
        assert!((quantile(&v, 0.1).unwrap() - 1.4).abs() < 1e-15);
        assert_eq!(quantile(&v, 0.5), Some(3.0));
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[1.0, f64::INFINITY], 0.0), Some(1.0));
    }
}
