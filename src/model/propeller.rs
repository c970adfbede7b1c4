//! Wageningen B-series open-water propeller model (P20), MODEL.md §1.5.
//!
//! K_T and K_Q are the Oosterveld & van Oossanen (1975) regression polynomials,
//! K = Σ C_i J^s_i (P/D)^t_i (A_E/A_0)^u_i Z^v_i, with 39 K_T and 47 K_Q terms on the
//! Re = 2e6 basis (no Reynolds correction). The coefficient table is embedded from
//! `data/wageningen_b.csv` (a byte-identical copy of the project's shared coefficient file) and
//! parsed once. For a given propeller geometry (Z, A_E/A_0, P/D) the polynomials collapse to
//! polynomials in J alone, which [`BSeries`] stores.
//!
//! Everything is SI; the shaft speed n is in rev/s.

use std::sync::OnceLock;

use crate::solve::scalar::newton_converged;

pub use crate::params::ship::{EAR_RANGE, PD_RANGE, Z_RANGE};

/// Number of coefficients of the collapsed polynomials in J: the table's largest exponent of J
/// is 3, so K_T(J) and K_Q(J) are cubics (the parser refuses any larger exponent).
const J_COEFS: usize = 4;

/// The embedded coefficient table (MODEL.md §1.5, columns `quantity,term,coef,s_J,t_PD,u_EAR,v_Z`).
const TABLE_CSV: &str = include_str!("data/wageningen_b.csv");

/// Expected header line of the coefficient table.
const TABLE_HEADER: &str = "quantity,term,coef,s_J,t_PD,u_EAR,v_Z";

/// Upper end of the scan for the first zero of K_T. Over the whole validity range the first zero
/// lies in about [0.44, 1.56] and K_T has no other zero closer than 1.2 beyond it, so a scan with
/// step [`J_SCAN_STEP`] up to this value brackets exactly the first zero.
const J_SCAN_MAX: f64 = 2.5;

/// Step of the bracketing scan for the first zero of K_T.
const J_SCAN_STEP: f64 = 0.05;

/// Bisection steps after bracketing: 0.05 / 2^60 is far below one ulp of J.
const BISECTION_STEPS: usize = 60;

/// One regression term C J^s (P/D)^t (A_E/A_0)^u Z^v.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    coef: f64,
    s_j: usize,
    t_pd: i32,
    u_ear: i32,
    v_z: i32,
}

/// The parsed coefficient table.
#[derive(Debug, Clone, PartialEq)]
struct Table {
    kt: Vec<Term>,
    kq: Vec<Term>,
}

/// Parses the coefficient table text (comment lines start with `#`; blank lines are ignored).
fn parse_table(text: &str) -> Result<Table, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, line)| (i + 1, line.trim()))
        .filter(|(_, line)| !line.is_empty() && !line.starts_with('#'));
    match lines.next() {
        Some((_, header)) if header == TABLE_HEADER => {}
        Some((no, header)) => {
            return Err(format!(
                "line {no}: expected header `{TABLE_HEADER}`, found `{header}`"
            ))
        }
        None => return Err("empty coefficient table".to_owned()),
    }
    let mut table = Table {
        kt: Vec::new(),
        kq: Vec::new(),
    };
    for (no, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let [quantity, term, coef, s_j, t_pd, u_ear, v_z] = fields[..] else {
            return Err(format!(
                "line {no}: expected 7 fields, found {}",
                fields.len()
            ));
        };
        let int = |name: &str, field: &str| {
            field
                .parse::<i32>()
                .ok()
                .filter(|e| *e >= 0)
                .ok_or_else(|| format!("line {no}: {name} `{field}` is not a non-negative integer"))
        };
        let coef = coef
            .parse::<f64>()
            .ok()
            .filter(|c| c.is_finite())
            .ok_or_else(|| format!("line {no}: coefficient `{coef}` is not a finite number"))?;
        let s_j = usize::try_from(int("s_J", s_j)?)
            .ok()
            .filter(|s| *s < J_COEFS)
            .ok_or_else(|| format!("line {no}: s_J `{s_j}` exceeds {}", J_COEFS - 1))?;
        let entry = Term {
            coef,
            s_j,
            t_pd: int("t_PD", t_pd)?,
            u_ear: int("u_EAR", u_ear)?,
            v_z: int("v_Z", v_z)?,
        };
        let terms = match quantity {
            "KT" => &mut table.kt,
            "KQ" => &mut table.kq,
            other => return Err(format!("line {no}: unknown quantity `{other}`")),
        };
        let expected = terms.len() + 1;
        if term.parse::<usize>().ok() != Some(expected) {
            return Err(format!(
                "line {no}: {quantity} term number `{term}`, expected {expected}"
            ));
        }
        terms.push(entry);
    }
    Ok(table)
}

/// The embedded coefficient table, parsed on first use.
fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        parse_table(TABLE_CSV)
            .unwrap_or_else(|e| panic!("embedded data/wageningen_b.csv is malformed: {e}"))
    })
}

/// Collapses the regression terms to coefficients of a polynomial in J for fixed geometry.
fn collapse(terms: &[Term], blades: f64, ear: f64, pitch_ratio: f64) -> [f64; J_COEFS] {
    let mut a = [0.0; J_COEFS];
    for t in terms {
        a[t.s_j] += t.coef * pitch_ratio.powi(t.t_pd) * ear.powi(t.u_ear) * blades.powi(t.v_z);
    }
    a
}

/// Evaluates Σ a_s J^s (Horner).
fn poly(a: &[f64; J_COEFS], j: f64) -> f64 {
    a.iter().rev().fold(0.0, |acc, c| acc * j + c)
}

/// Evaluates d/dJ Σ a_s J^s = Σ s a_s J^(s−1) (Horner).
fn poly_derivative(a: &[f64; J_COEFS], j: f64) -> f64 {
    a.iter()
        .enumerate()
        .skip(1)
        .rev()
        .fold(0.0, |acc, (s, c)| acc * j + s as f64 * c)
}

/// A B-series input outside the regression's validity range (P20, MODEL.md §1.5).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum PropellerRangeError {
    /// The collapsed thrust polynomial has no zero in (0, 2.5] (never inside the validity range,
    /// checked over its grid in the tests; kept as an error rather than a panic).
    #[error("the B-series K_T polynomial has no zero for J in (0, 2.5] (P20, MODEL.md §1.5)")]
    NoThrustZero,
    /// Number of blades Z outside [`Z_RANGE`].
    #[error(
        "number of blades Z = {value} is outside the Wageningen B-series range [{lo}, {hi}] \
         (P20, MODEL.md §1.5)",
        lo = Z_RANGE.0,
        hi = Z_RANGE.1
    )]
    Blades {
        /// The refused value.
        value: f64,
    },
    /// Expanded area ratio A_E/A_0 outside [`EAR_RANGE`].
    #[error(
        "expanded area ratio A_E/A_0 = {value} is outside the Wageningen B-series range \
         [{lo}, {hi}] (P20, MODEL.md §1.5)",
        lo = EAR_RANGE.0,
        hi = EAR_RANGE.1
    )]
    Ear {
        /// The refused value.
        value: f64,
    },
    /// Pitch ratio P/D outside [`PD_RANGE`].
    #[error(
        "pitch ratio P/D = {value} is outside the Wageningen B-series range [{lo}, {hi}] \
         (P20, MODEL.md §1.5)",
        lo = PD_RANGE.0,
        hi = PD_RANGE.1
    )]
    PitchRatio {
        /// The refused value.
        value: f64,
    },
}

/// Whether `value` lies in the inclusive `range` (NaN never does).
fn in_range(value: f64, range: (f64, f64)) -> bool {
    (range.0..=range.1).contains(&value)
}

/// Open-water characteristics of one Wageningen B-series propeller (P20, MODEL.md §1.5): the
/// 39-term K_T and 47-term K_Q regressions collapsed, for fixed Z, A_E/A_0 and P/D, to cubics
/// K_T(J) = Σ a_s J^s and K_Q(J) = Σ b_s J^s, s = 0..=3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BSeries {
    kt: [f64; J_COEFS],
    kq: [f64; J_COEFS],
    /// The first zero of K_T, found once at construction ([`BSeries::j_zero_thrust`]).
    j0: f64,
}

impl BSeries {
    /// Collapses the B-series polynomials for `blades` Z [-], expanded area ratio `ear` A_E/A_0
    /// [-] and `pitch_ratio` P/D [-] (P20, MODEL.md §1.5). Z enters the regression as a real
    /// number and is not required to be an integer.
    ///
    /// # Errors
    /// [`PropellerRangeError`] if a value is outside [`Z_RANGE`], [`EAR_RANGE`] or [`PD_RANGE`]
    /// (bounds inclusive) or is NaN; checked in that order.
    pub fn new(blades: f64, ear: f64, pitch_ratio: f64) -> Result<BSeries, PropellerRangeError> {
        if !in_range(blades, Z_RANGE) {
            return Err(PropellerRangeError::Blades { value: blades });
        }
        if !in_range(ear, EAR_RANGE) {
            return Err(PropellerRangeError::Ear { value: ear });
        }
        if !in_range(pitch_ratio, PD_RANGE) {
            return Err(PropellerRangeError::PitchRatio { value: pitch_ratio });
        }
        let t = table();
        let kt = collapse(&t.kt, blades, ear, pitch_ratio);
        Ok(BSeries {
            kt,
            kq: collapse(&t.kq, blades, ear, pitch_ratio),
            j0: first_thrust_zero(&kt).ok_or(PropellerRangeError::NoThrustZero)?,
        })
    }

    /// [`BSeries::new`] remembered per thread for the last (Z, A_E/A_0, P/D) asked for: a plant
    /// is set up once per profile bin and design ([`crate::plant::Ship::with_condition`]), and
    /// collapsing the 86 regression terms and finding K_T's zero took about 5 % of a robust
    /// optimisation. The same inputs give the same bits, so the result is exactly `new`'s.
    pub fn cached(blades: f64, ear: f64, pitch_ratio: f64) -> Result<BSeries, PropellerRangeError> {
        type Last = Option<([u64; 3], Result<BSeries, PropellerRangeError>)>;
        thread_local! {
            static LAST: std::cell::Cell<Last> = const { std::cell::Cell::new(None) };
        }
        let key = [blades.to_bits(), ear.to_bits(), pitch_ratio.to_bits()];
        LAST.with(|last| match last.get() {
            Some((k, b)) if k == key => b,
            _ => {
                let b = BSeries::new(blades, ear, pitch_ratio);
                last.set(Some((key, b)));
                b
            }
        })
    }

    /// Coefficients a_0..a_3 of the collapsed thrust polynomial K_T(J) = Σ a_s J^s (P20).
    pub fn kt_coefficients(&self) -> [f64; J_COEFS] {
        self.kt
    }

    /// Coefficients b_0..b_3 of the collapsed torque polynomial K_Q(J) = Σ b_s J^s (P20).
    pub fn kq_coefficients(&self) -> [f64; J_COEFS] {
        self.kq
    }

    /// Thrust coefficient K_T at advance ratio `j` [-] (P20, MODEL.md §1.5). Meaningful for
    /// 0 ≤ J ≤ [`BSeries::j_zero_thrust`]; the polynomial is evaluated as is outside.
    pub fn kt(&self, j: f64) -> f64 {
        poly(&self.kt, j)
    }

    /// Torque coefficient K_Q at advance ratio `j` [-] (P20, MODEL.md §1.5), open water (without
    /// η_R). Same validity as [`BSeries::kt`].
    pub fn kq(&self, j: f64) -> f64 {
        poly(&self.kq, j)
    }

    /// dK_T/dJ at advance ratio `j`, closed form from the collapsed polynomial (P20, MODEL.md §1.5).
    pub fn dkt_dj(&self, j: f64) -> f64 {
        poly_derivative(&self.kt, j)
    }

    /// dK_Q/dJ at advance ratio `j`, closed form from the collapsed polynomial (P20, MODEL.md §1.5).
    pub fn dkq_dj(&self, j: f64) -> f64 {
        poly_derivative(&self.kq, j)
    }

    /// The smallest J > 0 with K_T(J) = 0: the upper end of the model's validity (P20, MODEL.md
    /// §1.5; beyond it the propeller brakes and the model is out of scope).
    ///
    /// Found once when the propeller is set up: bracketed by a scan from J = 0 in steps of 0.05,
    /// then bisected to full precision. Over the whole validity range K_T(0) > 0.17, the first zero
    /// lies in about [0.44, 1.56], K_T falls through it with slope below −0.3, and any further zero
    /// is more than 1.2 beyond, so the bracket is unique (checked over a grid of the validity range
    /// in the tests).
    pub fn j_zero_thrust(&self) -> f64 {
        self.j0
    }

    /// The advance ratio J ∈ (0, J₀] at which the thrust coefficient meets the thrust loading
    /// `tau` τ = K_T/J² = T_p/(ρ_w D_p² V_a²) (P20 with n = V_a/(J D_p)): the propeller's
    /// operating point for a given thrust at a given advance speed. `None` for τ not finite
    /// and positive.
    ///
    /// g(J) = K_T(J) − τ J² falls from K_T(0) > 0 to −τ J₀² < 0 on [0, J₀], so a root is
    /// bracketed; Newton with the closed-form slope, bisecting whenever a step would leave the
    /// bracket, to 1e-15 relative ([`newton_converged`]). The start is the root of the quadratic
    /// part, a₀ + a₁ J + (a₂ − τ) J² = 0, which the small cubic term moves little.
    pub fn advance_ratio_at_loading(&self, tau: f64) -> Option<f64> {
        if !(tau.is_finite() && tau > 0.0) {
            return None;
        }
        let [a0, a1, a2, _] = self.kt;
        let disc = a1 * a1 - 4.0 * (a2 - tau) * a0;
        let quadratic = 2.0 * a0 / (disc.sqrt() - a1);
        let (mut lo, mut hi) = (0.0, self.j0);
        let mut j = if quadratic > lo && quadratic < hi {
            quadratic
        } else {
            0.5 * hi
        };
        let mut previous = None;
        for _ in 0..BISECTION_STEPS {
            let f = poly(&self.kt, j) - tau * j * j;
            if f == 0.0 {
                break;
            }
            if f > 0.0 {
                lo = j;
            } else {
                hi = j;
            }
            let newton = j - f / (poly_derivative(&self.kt, j) - 2.0 * tau * j);
            let inside = newton > lo && newton < hi;
            let next = if inside { newton } else { 0.5 * (lo + hi) };
            let step = next - j;
            j = next;
            if (inside && newton_converged(step, previous, j, 1e-15)) || hi - lo <= f64::EPSILON * j
            {
                break;
            }
            previous = inside.then_some(step);
        }
        Some(j)
    }
}

/// The first zero of the thrust cubic `kt` on (0, 2.5] (P20): scan and bisection, see
/// [`BSeries::j_zero_thrust`]; `None` if K_T stays positive.
fn first_thrust_zero(kt: &[f64; J_COEFS]) -> Option<f64> {
    let steps = (J_SCAN_MAX / J_SCAN_STEP).round() as usize;
    let (mut lo, mut hi) = (1..=steps)
        .map(|k| ((k - 1) as f64 * J_SCAN_STEP, k as f64 * J_SCAN_STEP))
        .find(|&(_, hi)| poly(kt, hi) <= 0.0)?;
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if poly(kt, mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Propeller thrust T_p = K_T ρ_w n² D_p⁴ \[N\] (P20, MODEL.md §1.5), with `rho` ρ_w [kg/m³],
/// shaft speed `n` [rev/s] and diameter `d` D_p \[m\].
pub fn thrust(kt: f64, rho: f64, n: f64, d: f64) -> f64 {
    kt * rho * n * n * d.powi(4)
}

/// Propeller torque behind the ship Q_p = K_Q ρ_w n² D_p⁵ / η_R [N m] (P20, MODEL.md §1.5), with
/// `rho` ρ_w [kg/m³], shaft speed `n` [rev/s], diameter `d` D_p \[m\] and relative rotative
/// efficiency `eta_r` η_R [-].
pub fn torque(kq: f64, rho: f64, n: f64, d: f64, eta_r: f64) -> f64 {
    kq * rho * n * n * d.powi(5) / eta_r
}

/// Advance ratio J = (1 − w) V_s / (n D_p) [-] (P20, MODEL.md §1.5), with wake fraction `wake` w
/// [-], ship speed `v_s` [m/s], shaft speed `n` [rev/s] (must be non-zero) and diameter `d` \[m\].
pub fn advance_ratio(wake: f64, v_s: f64, n: f64, d: f64) -> f64 {
    (1.0 - wake) * v_s / (n * d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    // The reference K_T/K_Q values are given to 7 significant digits, so their rounding error is
    // at most half a unit in the 7th digit: ≤ 5e-7 relative (leading digit 1). A relative
    // tolerance of 1e-6 covers that with margin, while any wrong or missing table term (the
    // smallest term changes the values by far more than 1e-6) would fail.
    const REL_7_DIGITS: f64 = 1e-6;

    // The collapsed cubic coefficients in MODEL.md §1.5 are given to 9-10 significant digits,
    // i.e. rounding ≤ 3.2e-9 relative; 1e-8 covers it.
    const REL_9_DIGITS: f64 = 1e-8;

    fn b4_55() -> BSeries {
        BSeries::new(4.0, 0.55, 0.711).unwrap()
    }

    #[test]
    fn table_has_39_kt_and_47_kq_terms() {
        let t = table();
        assert_eq!(t.kt.len(), 39);
        assert_eq!(t.kq.len(), 47);
        let max_s = t.kt.iter().chain(&t.kq).map(|t| t.s_j).max();
        assert_eq!(max_s, Some(J_COEFS - 1));
    }

    #[test]
    fn embedded_table_matches_documented_typo_fix() {
        // MODEL.md §1.5: K_Q term (s,t,u,v) = (3,3,0,1) is 0.00110903 (not the typo 0.0010903).
        let term = table()
            .kq
            .iter()
            .find(|t| (t.s_j, t.t_pd, t.u_ear, t.v_z) == (3, 3, 0, 1))
            .unwrap();
        assert_eq!(term.coef, 0.00110903);
    }

    #[test]
    fn parser_rejects_malformed_tables() {
        let good = format!("# c\n{TABLE_HEADER}\nKT,1,0.1,3,0,0,0\nKQ,1,0.2,0,6,2,2\n");
        let t = parse_table(&good).unwrap();
        assert_eq!((t.kt.len(), t.kq.len()), (1, 1));
        for bad in [
            "quantity,term,coef\nKT,1,0.1,0,0,0,0\n".to_owned(),
            format!("{TABLE_HEADER}\nKT,1,0.1,4,0,0,0\n"),
            format!("{TABLE_HEADER}\nKT,2,0.1,0,0,0,0\n"),
            format!("{TABLE_HEADER}\nKX,1,0.1,0,0,0,0\n"),
            format!("{TABLE_HEADER}\nKT,1,abc,0,0,0,0\n"),
            format!("{TABLE_HEADER}\nKT,1,0.1,0,-1,0,0\n"),
            format!("{TABLE_HEADER}\nKT,1,0.1,0,0,0\n"),
            String::new(),
        ] {
            assert!(parse_table(&bad).is_err(), "accepted: {bad:?}");
        }
    }

    fn check_points(p: &BSeries, points: &[(f64, f64, f64)]) {
        for &(j, kt, kq) in points {
            assert_relative_eq!(p.kt(j), kt, max_relative = REL_7_DIGITS);
            assert_relative_eq!(p.kq(j), kq, max_relative = REL_7_DIGITS);
        }
    }

    #[test]
    fn b4_55_pd_0711_reference_values() {
        check_points(
            &b4_55(),
            &[
                (0.0, 0.2980879, 0.03240244),
                (0.2, 0.2410615, 0.02739525),
                (0.4, 0.1691768, 0.02102013),
                (0.6, 0.08565150, 0.01317804),
            ],
        );
    }

    #[test]
    fn b4_70_pd_1_reference_values() {
        check_points(
            &BSeries::new(4.0, 0.70, 1.0).unwrap(),
            &[
                (0.0, 0.4547393, 0.06753840),
                (0.3, 0.3547082, 0.05455586),
                (0.6, 0.2255529, 0.03726973),
                (0.9, 0.08036302, 0.01693262),
            ],
        );
    }

    #[test]
    fn b4_55_collapses_to_model_md_cubics() {
        let p = b4_55();
        let kt = [0.298087937, -0.242623080, -0.225951924, 0.0670375295];
        let kq = [0.0324024369, -0.0217811858, -0.0158611900, -0.00206320915];
        for (got, want) in p.kt_coefficients().iter().zip(kt) {
            assert_relative_eq!(*got, want, max_relative = REL_9_DIGITS);
        }
        for (got, want) in p.kq_coefficients().iter().zip(kq) {
            assert_relative_eq!(*got, want, max_relative = REL_9_DIGITS);
        }
    }

    #[test]
    fn derivatives_match_central_differences() {
        // Central difference error ≈ h² f'''/6 ≈ 1e-10 · 0.4 for these cubics, plus rounding
        // ≈ 1e-16 / h ≈ 1e-11; 1e-8 absolute is comfortably above both.
        let h = 1e-5;
        for p in [b4_55(), BSeries::new(4.0, 0.70, 1.0).unwrap()] {
            for j in [0.0, 0.1, 0.35, 0.6, 0.8] {
                let fd_t = (p.kt(j + h) - p.kt(j - h)) / (2.0 * h);
                let fd_q = (p.kq(j + h) - p.kq(j - h)) / (2.0 * h);
                assert!((p.dkt_dj(j) - fd_t).abs() < 1e-8, "dKT/dJ at J = {j}");
                assert!((p.dkq_dj(j) - fd_q).abs() < 1e-8, "dKQ/dJ at J = {j}");
            }
        }
    }

    #[test]
    fn out_of_range_inputs_are_refused_with_quantity_and_range() {
        let cases = [
            (4.0, 0.55, 0.3, "P/D = 0.3", "[0.5, 1.4]"),
            (4.0, 1.2, 0.711, "A_E/A_0 = 1.2", "[0.3, 1.05]"),
            (8.0, 0.55, 0.711, "Z = 8", "[2, 7]"),
        ];
        for (z, ear, pd, quantity, range) in cases {
            let msg = BSeries::new(z, ear, pd).unwrap_err().to_string();
            assert!(msg.contains(quantity), "{msg}");
            assert!(msg.contains(range), "{msg}");
        }
        assert!(matches!(
            BSeries::new(f64::NAN, 0.55, 0.711),
            Err(PropellerRangeError::Blades { .. })
        ));
        assert!(matches!(
            BSeries::new(4.0, f64::NAN, 0.711),
            Err(PropellerRangeError::Ear { .. })
        ));
        assert!(matches!(
            BSeries::new(4.0, 0.55, f64::NAN),
            Err(PropellerRangeError::PitchRatio { .. })
        ));
    }

    #[test]
    fn range_bounds_are_inclusive() {
        for z in [Z_RANGE.0, Z_RANGE.1] {
            for ear in [EAR_RANGE.0, EAR_RANGE.1] {
                for pd in [PD_RANGE.0, PD_RANGE.1] {
                    assert!(BSeries::new(z, ear, pd).is_ok());
                }
            }
        }
    }

    #[test]
    fn b4_55_zero_thrust_advance_ratio() {
        let p = b4_55();
        let j0 = p.j_zero_thrust();
        assert!((0.75..=0.85).contains(&j0), "J0 = {j0}");
        assert!(p.kt(j0).abs() < 1e-14, "K_T(J0) = {}", p.kt(j0));
        assert!(p.kt(j0 - 1e-6) > 0.0);
    }

    #[test]
    fn zero_thrust_is_first_simple_zero_over_validity_range() {
        let n = 12;
        let grid = |(lo, hi): (f64, f64), i: usize| lo + (hi - lo) * i as f64 / n as f64;
        for iz in 0..=n {
            for ie in 0..=n {
                for ip in 0..=n {
                    let p =
                        BSeries::new(grid(Z_RANGE, iz), grid(EAR_RANGE, ie), grid(PD_RANGE, ip))
                            .unwrap();
                    let j0 = p.j_zero_thrust();
                    assert!((0.4..1.6).contains(&j0), "J0 = {j0} for {p:?}");
                    assert!(p.kt(j0).abs() < 1e-14, "K_T(J0) for {p:?}");
                    assert!(p.dkt_dj(j0) < -0.3, "slope at J0 for {p:?}");
                    // No earlier zero: K_T stays positive on a fine grid of [0, J0).
                    assert!(
                        (0..1000).all(|k| p.kt(j0 * k as f64 / 1000.0) > 0.0),
                        "earlier zero for {p:?}"
                    );
                    assert!(p.kq(0.0) > 0.0 && p.kq(j0) > 0.0, "K_Q sign for {p:?}");
                }
            }
        }
    }

    /// The advance ratio at a thrust loading is the root of K_T(J) = τ J² to 2e-15 relative,
    /// against a 200-step bisection of the same equation on [0, J₀] (an independent solve),
    /// over the propellers of the validity range's corners and centre and loadings from a
    /// lightly loaded screw (τ = 0.05) to a heavily loaded one (τ = 20); no loading for τ ≤ 0
    /// or not finite.
    #[test]
    fn advance_ratio_at_loading_is_the_root() {
        let corners = |(lo, hi): (f64, f64)| [lo, 0.5 * (lo + hi), hi];
        for z in corners(Z_RANGE) {
            for ear in corners(EAR_RANGE) {
                for pd in corners(PD_RANGE) {
                    let p = BSeries::new(z, ear, pd).unwrap();
                    for tau in [0.05, 0.2, 0.5, 1.0, 2.5, 7.0, 20.0] {
                        let g = |j: f64| p.kt(j) - tau * j * j;
                        let hi = crate::solve::bisection(g, 0.0, p.j_zero_thrust());
                        let j = p.advance_ratio_at_loading(tau).unwrap();
                        assert!((j - hi).abs() <= 2e-15 * hi, "{p:?} τ = {tau}: {j} vs {hi}");
                    }
                }
            }
        }
        let p = b4_55();
        for tau in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(p.advance_ratio_at_loading(tau), None, "τ = {tau}");
        }
    }

    #[test]
    fn thrust_torque_and_advance_ratio_formulas() {
        let (rho, n, d) = (1025.0, 1.75, 6.0);
        assert_relative_eq!(
            thrust(0.2, rho, n, d),
            0.2 * 1025.0 * 3.0625 * 1296.0,
            max_relative = 1e-15
        );
        assert_relative_eq!(
            torque(0.03, rho, n, d, 1.02),
            0.03 * 1025.0 * 3.0625 * 7776.0 / 1.02,
            max_relative = 1e-15
        );
        assert_relative_eq!(
            advance_ratio(0.3, 7.0, n, d),
            0.7 * 7.0 / 10.5,
            max_relative = 1e-15
        );
    }
}
