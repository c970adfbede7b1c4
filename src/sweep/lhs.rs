//! Latin hypercube samples (McKay, Beckman & Conover 1979) from the project's seeded generator
//! (xoshiro256**, `solve::rng`): each coordinate of the n points falls once in each of
//! its n strata [k/n, (k+1)/n), uniformly within the stratum.

use crate::solve::rng::Rng;

/// 2^53: a uniform draw in [0, 1) is a 53-bit integer over 2^53 (exact in an f64).
const UNIT: usize = 1 << 53;

/// `n` Latin hypercube points in `dim` dimensions from `seed`, in [0, 1)^dim. The strata of
/// each dimension are a Fisher–Yates permutation; dimensions are drawn in order, then the jitter
/// of every point: the same `(dim, n, seed)` give the same points on every machine.
pub fn points(dim: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    let strata: Vec<Vec<usize>> = (0..dim)
        .map(|_| {
            let mut perm: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                let j = rng.below(i + 1);
                perm.swap(i, j);
            }
            perm
        })
        .collect();
    (0..n)
        .map(|i| {
            strata
                .iter()
                .map(|perm| {
                    let u = rng.below(UNIT) as f64 / UNIT as f64;
                    // (k + u)/n < 1 for u < 1; the min guards the last ulp of the rounding.
                    ((perm[i] as f64 + u) / n as f64).min(1.0 - f64::EPSILON / 2.0)
                })
                .collect()
        })
        .collect()
}
