//! The seeded pseudo-random stream of the searches and samplers: xoshiro256** (Blackman & Vigna)
//! seeded by SplitMix64, as `rand_xoshiro` implements it, with the multiply-shift reduction to an
//! index. The algorithm fixes the stream (a test checks it against the reference algorithm), so a
//! seed gives the same search and the same samples on every machine and crate version.

use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256StarStar;

/// A seeded xoshiro256** stream.
pub struct Rng(Xoshiro256StarStar);

impl Rng {
    /// The stream of `seed`: the generator's state is four SplitMix64 outputs from `seed`.
    pub fn new(seed: u64) -> Self {
        Rng(Xoshiro256StarStar::seed_from_u64(seed))
    }

    /// Uniform integer in `0..n` (`n ≥ 1`), by the multiply-shift reduction ⌊u n / 2⁶⁴⌋ of the
    /// next 64-bit output u.
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.0.next_u64()) * n as u128) >> 64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::Rng;

    /// The reference algorithms (Vigna's splitmix64.c and xoshiro256starstar.c), written out.
    fn reference(seed: u64, n: usize) -> Vec<u64> {
        let mut z = seed;
        let mut splitmix = || {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut v = z;
            v = (v ^ (v >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            v = (v ^ (v >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            v ^ (v >> 31)
        };
        let mut s = [splitmix(), splitmix(), splitmix(), splitmix()];
        (0..n)
            .map(|_| {
                let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
                let t = s[1] << 17;
                s[2] ^= s[0];
                s[3] ^= s[1];
                s[1] ^= s[2];
                s[0] ^= s[3];
                s[2] ^= t;
                s[3] = s[3].rotate_left(45);
                result
            })
            .collect()
    }

    /// The stream is the reference xoshiro256** seeded by SplitMix64, for several seeds, and
    /// `below` its multiply-shift reduction.
    #[test]
    fn the_stream_is_the_reference_algorithm() {
        for seed in [0, 1, 42, 7_777, u64::MAX] {
            let want = reference(seed, 1000);
            let mut rng = Rng::new(seed);
            for (i, &u) in want.iter().enumerate() {
                let n = 1 + i * 37;
                let expected = ((u128::from(u) * n as u128) >> 64) as usize;
                assert_eq!(rng.below(n), expected, "seed {seed}, draw {i}");
            }
        }
    }
}
