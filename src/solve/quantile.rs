//! Sample quantiles: linear interpolation between order statistics (R. J. Hyndman and Y. Fan,
//! "Sample quantiles in statistical packages", Am. Stat. 50 (1996) 361–365, definition 7: the
//! default of R and NumPy).

/// The `p`-quantile (0 ≤ p ≤ 1) of `values` (h = (n − 1) p, between the order statistics
/// ⌊h⌋ and ⌊h⌋ + 1); `None` if empty. An order statistic hit exactly (h whole) is returned as
/// it is, also beside an infinite neighbour (which would otherwise make it NaN).
pub fn quantile(values: &[f64], p: f64) -> Option<f64> {
    let mut x = values.to_vec();
    x.sort_by(f64::total_cmp);
    let h = (x.len().checked_sub(1)? as f64) * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(x.len() - 1);
    let f = h - lo as f64;
    Some(if f == 0.0 {
        x[lo]
    } else {
        x[lo] + f * (x[hi] - x[lo])
    })
}

#[cfg(test)]
mod tests {
    use super::quantile;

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
