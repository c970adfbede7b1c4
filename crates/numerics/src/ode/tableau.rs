//! The Radau IIA (order 5, three stages) coefficients in the form RADAU5 uses them: nodes, the
//! eigenvalue transformation of the inverse Radau matrix and the weights of the error estimate
//! (Hairer & Wanner, *Solving ODEs II*, §IV.8).

/// √6.
pub(super) const SQ6: f64 = 2.449_489_742_783_178;
/// Collocation nodes c₁, c₂ (c₃ = 1).
pub(super) const C1: f64 = (4.0 - SQ6) / 10.0;
pub(super) const C2: f64 = (4.0 + SQ6) / 10.0;
pub(super) const C1M1: f64 = C1 - 1.0;
pub(super) const C2M1: f64 = C2 - 1.0;
pub(super) const C1MC2: f64 = C1 - C2;
/// Weights of the embedded error estimate, divided by γ₀ (RADAU5's DD1..DD3).
pub(super) const DD: [f64; 3] = [
    -(13.0 + 7.0 * SQ6) / 3.0,
    (-13.0 + 7.0 * SQ6) / 3.0,
    -1.0 / 3.0,
];
/// Real eigenvalue γ of A⁻¹ (A the Radau IIA matrix), `1/γ = (6 + 81^⅓ − 9^⅓)/30`.
pub(super) const GAMMA: f64 = 3.637_834_252_744_496_2;
/// Complex eigenvalues α ± iβ of A⁻¹.
pub(super) const ALPHA: f64 = 2.681_082_873_627_752_3;
pub(super) const BETA: f64 = 3.050_430_199_247_410_5;
/// T with T⁻¹A⁻¹T = [[γ, 0, 0], [0, α, −β], [0, β, α]] (RADAU5's T11..T33).
pub(super) const T: [[f64; 3]; 3] = [
    [
        0.091_232_394_870_892_95,
        -0.141_255_295_020_954_2,
        -0.030_029_194_105_147_424,
    ],
    [
        0.241_717_932_707_107,
        0.204_129_352_293_799_94,
        0.382_942_112_757_261_9,
    ],
    [0.966_048_182_615_093, 1.0, 0.0],
];
/// T⁻¹ (RADAU5's TI11..TI33).
pub(super) const TI: [[f64; 3]; 3] = [
    [
        4.325_579_890_063_155,
        0.339_199_251_815_809_84,
        0.541_770_539_935_874_9,
    ],
    [
        -4.178_718_591_551_905,
        -0.327_682_820_761_062_37,
        0.476_623_554_500_550_44,
    ],
    [
        -0.502_872_634_945_786_8,
        2.571_926_949_855_605,
        -0.596_039_204_828_224_9,
    ],
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The Radau IIA (order 5) coefficient matrix.
    fn radau_a() -> [[f64; 3]; 3] {
        let s = 6f64.sqrt();
        [
            [
                (88.0 - 7.0 * s) / 360.0,
                (296.0 - 169.0 * s) / 1800.0,
                (-2.0 + 3.0 * s) / 225.0,
            ],
            [
                (296.0 + 169.0 * s) / 1800.0,
                (88.0 + 7.0 * s) / 360.0,
                (-2.0 - 3.0 * s) / 225.0,
            ],
            [(16.0 - s) / 36.0, (16.0 + s) / 36.0, 1.0 / 9.0],
        ]
    }

    fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
    }

    #[test]
    fn constants_match_their_closed_forms() {
        assert_eq!(SQ6, 6f64.sqrt());
        let (c81, c9) = (81f64.cbrt(), 9f64.cbrt());
        let (a0, b0) = ((12.0 - c81 + c9) / 60.0, (c81 + c9) * 3f64.sqrt() / 60.0);
        let cno = a0 * a0 + b0 * b0;
        assert!((GAMMA - 30.0 / (6.0 + c81 - c9)).abs() < 1e-14);
        assert!((ALPHA - a0 / cno).abs() < 1e-14);
        assert!((BETA - b0 / cno).abs() < 1e-14);
    }

    #[test]
    fn transformation_block_diagonalises_the_inverse_radau_matrix() {
        // T⁻¹·A⁻¹·T = Λ  ⇔  A·T·Λ = T.
        let lambda = [[GAMMA, 0.0, 0.0], [0.0, ALPHA, -BETA], [0.0, BETA, ALPHA]];
        let lhs = mul(&mul(&radau_a(), &T), &lambda);
        let ti_t = mul(&TI, &T);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (lhs[i][j] - T[i][j]).abs() < 1e-14,
                    "A·T·Λ ≠ T at ({i}, {j})"
                );
                let id = if i == j { 1.0 } else { 0.0 };
                assert!((ti_t[i][j] - id).abs() < 1e-14, "T⁻¹·T ≠ I at ({i}, {j})");
            }
        }
    }

    #[test]
    fn nodes_are_the_radau_right_points() {
        // c_i = Σ_j a_ij, and the last row of A is the weight vector b (stiff accuracy).
        let a = radau_a();
        for (i, c) in [C1, C2, 1.0].into_iter().enumerate() {
            assert!((a[i].iter().sum::<f64>() - c).abs() < 1e-15);
        }
    }
}
