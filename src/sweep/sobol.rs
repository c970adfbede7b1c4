//! Sobol' low-discrepancy points in up to [`MAX_DIM`] dimensions, unscrambled, in Gray-code order
//! (Antonov & Saleev), with the direction numbers of Joe & Kuo ("new-joe-kuo-6.21201",
//! S. Joe and F. Y. Kuo, SIAM J. Sci. Comput. 30 (2008) 2635–2654). Point 0 is the origin; the
//! first 2^m points of every coordinate are the 2^m cells k/2^m, one each.

/// Most dimensions supported (the sweep has at most four continuous design variables).
pub const MAX_DIM: usize = 8;

/// Bits of each coordinate: points are multiples of 2^-32.
const BITS: usize = 32;

/// Joe–Kuo primitive polynomial data (degree s, coefficients a, initial m_1..m_s) of dimensions
/// 2..=8; dimension 1 is the van der Corput sequence (all m_k = 1).
const JOE_KUO: [(u32, u32, &[u32]); MAX_DIM - 1] = [
    (1, 0, &[1]),
    (2, 1, &[1, 3]),
    (3, 1, &[1, 3, 1]),
    (3, 2, &[1, 1, 1]),
    (4, 1, &[1, 1, 3, 3]),
    (4, 4, &[1, 3, 5, 13]),
    (5, 2, &[1, 1, 5, 5, 17]),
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

/// The first `n` Sobol' points in `dim` dimensions (1 ≤ dim ≤ [`MAX_DIM`], n < 2^32), each a
/// vector of coordinates in [0, 1). Point i XORs the direction numbers of the set bits of its
/// Gray code i ⊕ (i >> 1).
pub fn points(dim: usize, n: usize) -> Vec<Vec<f64>> {
    let dirs: Vec<[u32; BITS]> = (0..dim.min(MAX_DIM)).map(directions).collect();
    (0..n)
        .map(|i| {
            let gray = (i ^ (i >> 1)) as u64;
            dirs.iter()
                .map(|v| {
                    let x = (0..BITS)
                        .filter(|&k| (gray >> k) & 1 == 1)
                        .fold(0u32, |x, k| x ^ v[k]);
                    f64::from(x) / 4_294_967_296.0
                })
                .collect()
        })
        .collect()
}
