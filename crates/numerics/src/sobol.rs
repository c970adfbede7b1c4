//! Sobol' low-discrepancy points in up to [`MAX_DIM`] dimensions (Antonov & Saleev Gray-code
//! order, the direction numbers of S. Joe and F. Y. Kuo, "new-joe-kuo-6.21201", SIAM J. Sci.
//! Comput. 30 (2008) 2635–2654), unscrambled or with a fixed nested uniform (Owen) scrambling.
//!
//! The scrambling is the hash-based one of B. Burley, "Practical hash-based Owen scrambling",
//! J. Computer Graphics Techniques 9(4) (2020): the bits of each coordinate are reversed, passed
//! through the Laine–Karras permutation keyed by a fixed per-dimension seed, and reversed back —
//! an Owen scrambling, so the first 2^m points still put one point in each of the 2^m cells of
//! every coordinate, and the points are unbiased (no point sits on the lower corner, as
//! unscrambled point 0 does). The seeds are constants of this module: the same `(dim, n)` give
//! the same points on every machine and in every run.

/// Most dimensions supported.
pub const MAX_DIM: usize = 20;

/// Bits of each coordinate: points are multiples of 2^-32.
const BITS: usize = 32;

/// Joe–Kuo primitive polynomial data (degree s, coefficients a, initial m_1..m_s) of dimensions
/// 2..=20; dimension 1 is the van der Corput sequence (all m_k = 1).
const JOE_KUO: [(u32, u32, &[u32]); MAX_DIM - 1] = [
    (1, 0, &[1]),
    (2, 1, &[1, 3]),
    (3, 1, &[1, 3, 1]),
    (3, 2, &[1, 1, 1]),
    (4, 1, &[1, 1, 3, 3]),
    (4, 4, &[1, 3, 5, 13]),
    (5, 2, &[1, 1, 5, 5, 17]),
    (5, 4, &[1, 1, 5, 5, 5]),
    (5, 7, &[1, 1, 7, 11, 19]),
    (5, 11, &[1, 1, 5, 1, 1]),
    (5, 13, &[1, 1, 1, 3, 11]),
    (5, 14, &[1, 3, 5, 5, 31]),
    (6, 1, &[1, 3, 3, 9, 7, 49]),
    (6, 13, &[1, 1, 1, 15, 21, 21]),
    (6, 16, &[1, 3, 1, 13, 27, 49]),
    (6, 19, &[1, 1, 1, 15, 7, 5]),
    (6, 22, &[1, 3, 1, 15, 13, 25]),
    (6, 25, &[1, 1, 5, 5, 19, 61]),
    (7, 1, &[1, 3, 7, 11, 23, 15, 103]),
];

/// Direction numbers v_1..v_32 of one dimension (scaled by 2^32).
fn directions(dim: usize) -> [u32; BITS] {
    let mut v = [0u32; BITS];
    if dim == 0 {
        for (k, x) in v.iter_mut().enumerate() {
            *x = 1 << (BITS - 1 - k);
        }
        return v;
    }
    let (s, a, m) = JOE_KUO[dim - 1];
    let s = s as usize;
    for k in 0..BITS {
        v[k] = if k < s {
            m[k] << (BITS - 1 - k)
        } else {
            let mut x = v[k - s] ^ (v[k - s] >> s);
            for l in 1..s {
                if (a >> (s - 1 - l)) & 1 == 1 {
                    x ^= v[k - l];
                }
            }
            x
        };
    }
    v
}

/// The 32-bit integer coordinates of the first `n` Sobol' points in `dim` dimensions. Point i
/// XORs the direction numbers of the set bits of its Gray code i ⊕ (i >> 1).
fn integer_points(dim: usize, n: usize) -> Vec<Vec<u32>> {
    let dirs: Vec<[u32; BITS]> = (0..dim.min(MAX_DIM)).map(directions).collect();
    (0..n)
        .map(|i| {
            let gray = (i ^ (i >> 1)) as u64;
            dirs.iter()
                .map(|v| {
                    (0..BITS)
                        .filter(|&k| (gray >> k) & 1 == 1)
                        .fold(0u32, |x, k| x ^ v[k])
                })
                .collect()
        })
        .collect()
}

/// The first `n` unscrambled Sobol' points in `dim` dimensions (1 ≤ dim ≤ [`MAX_DIM`],
/// n < 2^32), each a vector of coordinates in [0, 1); point 0 is the origin.
pub fn points(dim: usize, n: usize) -> Vec<Vec<f64>> {
    integer_points(dim, n)
        .into_iter()
        .map(|p| p.into_iter().map(unit).collect())
        .collect()
}

/// The first `n` Sobol' points in `dim` dimensions with the module's fixed Owen scrambling,
/// each coordinate the centre of its 2^-32 cell, in (0, 1).
pub fn scrambled_points(dim: usize, n: usize) -> Vec<Vec<f64>> {
    integer_points(dim, n)
        .into_iter()
        .map(|p| {
            p.into_iter()
                .enumerate()
                .map(|(d, x)| (f64::from(owen(x, dimension_seed(d))) + 0.5) / 4_294_967_296.0)
                .collect()
        })
        .collect()
}

/// `x / 2^32`.
fn unit(x: u32) -> f64 {
    f64::from(x) / 4_294_967_296.0
}

/// The fixed scrambling seed of dimension `d`: SplitMix64 of `d`, folded to 32 bits.
fn dimension_seed(d: usize) -> u32 {
    let mut z = (d as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z ^ (z >> 32)) as u32
}

/// Laine–Karras permutation of `x` keyed by `seed` (Burley 2020, listing 2): each output bit
/// depends only on the input bits below it.
fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50_b47c);
    x ^= x.wrapping_mul(0xb82f_1e52);
    x ^= x.wrapping_mul(0xc7af_e638);
    x ^= x.wrapping_mul(0x8d22_f6e6);
    x
}

/// Nested uniform (Owen) scrambling of the 32-bit coordinate `x` (Burley 2020, listing 3): each
/// output bit depends only on the input bits above it.
fn owen(x: u32, seed: u32) -> u32 {
    laine_karras(x.reverse_bits(), seed).reverse_bits()
}

#[cfg(test)]
mod tests {
    use super::{points, scrambled_points, MAX_DIM};

    /// The first 2^m points of every coordinate, scrambled or not, fall one in each of the
    /// 2^m cells k/2^m (the (0, m, 1)-net property that Owen scrambling keeps).
    #[test]
    fn every_coordinate_stratifies() {
        for pts in [points(MAX_DIM, 64), scrambled_points(MAX_DIM, 64)] {
            for d in 0..MAX_DIM {
                let mut cells: Vec<usize> = pts.iter().map(|p| (p[d] * 64.0) as usize).collect();
                cells.sort_unstable();
                assert_eq!(cells, (0..64).collect::<Vec<_>>(), "dimension {d}");
            }
        }
    }

    /// The first points of the unscrambled sequence are the published ones (dimension 3 of
    /// Joe–Kuo: 0, 0.5, 0.25, 0.75, 0.375, 0.875, …).
    #[test]
    fn first_points_are_the_published_ones() {
        let p = points(3, 6);
        let want = [
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.5],
            [0.75, 0.25, 0.25],
            [0.25, 0.75, 0.75],
            [0.375, 0.375, 0.625],
            [0.875, 0.875, 0.125],
        ];
        for (got, want) in p.iter().zip(want) {
            assert_eq!(got.as_slice(), want.as_slice());
        }
    }
}
