//! Holtrop & Mennen (1982) calm-water resistance and propulsion factors, with the Holtrop (1984)
//! re-analysis, MODEL.md §1.4.4.
//!
//! Sources: J. Holtrop, G. G. J. Mennen, "An approximate power prediction method", International
//! Shipbuilding Progress 29(335), 1982, pp. 166–170 (equation numbers "HM82 (n)"); J. Holtrop,
//! "A statistical re-analysis of resistance and propulsion data", International Shipbuilding
//! Progress 31(363), 1984, pp. 272–276 ("H84"). L is the waterline length, T the mean draft,
//! lcb the centre of buoyancy forward of ½L in % of L. All functions take and return SI values.
//!
//! "HM82 (n)" numbers the formulas in the order of the paper's resistance (§2, (1)–(19)) and
//! propulsion (§3, (23)–(25)) sections as transcribed here from secondary sources (public
//! implementations and their transcriptions of both worked examples); the printed paper was not
//! at hand, so a number may differ from its own. The formulas themselves are pinned by the two
//! worked examples (`tests/resistance_holtrop_mennen.rs`).

// The method's parameter types are declared with the other plant parameters, so that the
// parameter layer does not depend on the model.
pub use crate::params::resistance::{HmHull, Variant};
use crate::params::Environment;

/// Mean draft T = (T_F + T_A)/2 \[m\].
pub fn mean_draft(h: &HmHull) -> f64 {
    0.5 * (h.t_f + h.t_a)
}

/// Block coefficient on the waterline length C_B = ∇/(L B T) [-].
pub fn block_coefficient(h: &HmHull) -> f64 {
    h.volume / (h.l_wl * h.beam * mean_draft(h))
}

/// Prismatic coefficient C_P = C_B/C_M [-].
pub fn prismatic_coefficient(h: &HmHull) -> f64 {
    block_coefficient(h) / h.c_m
}

/// Length of run L_R = L (1 − C_P + 0.06 C_P lcb/(4 C_P − 1)) \[m\], HM82 (3).
pub fn length_of_run(h: &HmHull) -> f64 {
    let cp = prismatic_coefficient(h);
    h.l_wl * (1.0 - cp + 0.06 * cp * h.lcb_pct / (4.0 * cp - 1.0))
}

/// Wetted surface of the bare hull, HM82 (11):
/// S = L (2T + B) √C_M (0.453 + 0.4425 C_B − 0.2862 C_M − 0.003467 B/T + 0.3696 C_WP)
/// + 2.38 A_BT/C_B \[m²\]. `h.wetted` is not used.
pub fn wetted_surface_estimate(h: &HmHull) -> f64 {
    let t = mean_draft(h);
    let cb = block_coefficient(h);
    h.l_wl
        * (2.0 * t + h.beam)
        * h.c_m.sqrt()
        * (0.453 + 0.4425 * cb - 0.2862 * h.c_m - 0.003467 * h.beam / t + 0.3696 * h.c_wp)
        + 2.38 * h.a_bt / cb
}

/// Half angle of entrance, HM82 (12):
/// i_E = 1 + 89 exp{−(L/B)^0.80856 (1 − C_WP)^0.30484 (1 − C_P − 0.0225 lcb)^0.6367
/// (L_R/B)^0.34574 (100 ∇/L³)^0.16302} \[deg\]. `h.i_e_deg` is not used.
pub fn entrance_angle_estimate(h: &HmHull) -> f64 {
    let cp = prismatic_coefficient(h);
    let e = (h.l_wl / h.beam).powf(0.80856)
        * (1.0 - h.c_wp).powf(0.30484)
        * (1.0 - cp - 0.0225 * h.lcb_pct).powf(0.6367)
        * (length_of_run(h) / h.beam).powf(0.34574)
        * (100.0 * h.volume / h.l_wl.powi(3)).powf(0.16302);
    1.0 + 89.0 * (-e).exp()
}

/// Range of the prismatic coefficient C_P of the method's statistical data (the envelope of the
/// table of ranges by ship type, Holtrop 1977/1978 as used in HM82).
pub const PRISMATIC_DATA: (f64, f64) = (0.55, 0.85);
/// Range of L/B of the method's data (same table; 1984 adds L/B ≈ 4 fast hulls).
pub const LENGTH_BEAM_DATA: (f64, f64) = (3.9, 9.5);
/// Range of B/T of the method's data (same table).
pub const BEAM_DRAFT_DATA: (f64, f64) = (2.1, 4.0);

/// A particular of a hull outside the method's statistical data (MODEL.md §7.1): the hull is
/// accepted and its resistance computed, with this warning.
#[derive(Debug, Clone, PartialEq)]
pub struct OutsideData {
    /// The particular, as written in warnings (`B/T`).
    pub particular: &'static str,
    /// Its value for the hull [-].
    pub value: f64,
    /// The range of the method's data [-].
    pub range: (f64, f64),
}

impl std::fmt::Display for OutsideData {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Holtrop–Mennen outside its data: {} = {:.3}, the method's data {}–{}",
            self.particular, self.value, self.range.0, self.range.1
        )
    }
}

/// The particulars of `h` outside the method's statistical data: C_P ([`PRISMATIC_DATA`]),
/// L/B ([`LENGTH_BEAM_DATA`]) and B/T with the mean draft ([`BEAM_DRAFT_DATA`]), in that order
/// (MODEL.md §7.1: a warning, not a refusal).
pub fn outside_data(h: &HmHull) -> Vec<OutsideData> {
    [
        ("C_P", prismatic_coefficient(h), PRISMATIC_DATA),
        ("L/B", h.l_wl / h.beam, LENGTH_BEAM_DATA),
        ("B/T", h.beam / mean_draft(h), BEAM_DRAFT_DATA),
    ]
    .into_iter()
    .filter(|(_, x, (lo, hi))| !(lo..=hi).contains(&x))
    .map(|(particular, value, range)| OutsideData {
        particular,
        value,
        range,
    })
    .collect()
}

/// The first term of the method that is undefined for `h` (a root or power of a non-positive
/// number), as text, or `None` (MODEL.md §7.1: only such a hull is refused). `estimated_entrance`:
/// i_E comes from HM82 (12).
pub fn undefined_term(h: &HmHull, estimated_entrance: bool) -> Option<&'static str> {
    let cp = prismatic_coefficient(h);
    if length_of_run(h) <= 0.0 {
        return Some(
            "the length of run L_R = L (1 − C_P + 0.06 C_P lcb/(4 C_P − 1)) is not positive",
        );
    }
    if estimated_entrance && 1.0 - cp - 0.0225 * h.lcb_pct <= 0.0 {
        return Some("1 − C_P − 0.0225 lcb of the entrance angle HM82 (12) is not positive");
    }
    if h.variant == Variant::Hm1982 && cp >= 0.95 {
        return Some("(0.95 − C_P) of the 1982 form factor HM82 (4) is not positive");
    }
    if h.variant == Variant::Hm1982 && 1.0 - cp + 0.0225 * h.lcb_pct <= 0.0 {
        return Some("1 − C_P + 0.0225 lcb of the 1982 form factor HM82 (4) is not positive");
    }
    None
}

/// Hull form factor 1 + k₁ [-]: 1982 HM82 (4) with c₁₂, c₁₃ of HM82 (5)–(6); 1984 H84 (1) with
/// c₁₄ = 1 + 0.011 C_stern.
pub fn form_factor(h: &HmHull) -> f64 {
    let cp = prismatic_coefficient(h);
    let t = mean_draft(h);
    let l = h.l_wl;
    match h.variant {
        Variant::Hm1982 => {
            let t_l = t / l;
            let c12 = if t_l > 0.05 {
                t_l.powf(0.2228446)
            } else if t_l > 0.02 {
                48.20 * (t_l - 0.02).powf(2.078) + 0.479948
            } else {
                0.479948
            };
            let c13 = 1.0 + 0.003 * h.c_stern;
            c13 * (0.93
                + c12
                    * (h.beam / length_of_run(h)).powf(0.92497)
                    * (0.95 - cp).powf(-0.521448)
                    * (1.0 - cp + 0.0225 * h.lcb_pct).powf(0.6906))
        }
        Variant::H1984 => {
            let c14 = 1.0 + 0.011 * h.c_stern;
            0.93 + 0.487118
                * c14
                * (h.beam / l).powf(1.06806)
                * (t / l).powf(0.46106)
                * (l / length_of_run(h)).powf(0.121563)
                * (l.powi(3) / h.volume).powf(0.36486)
                * (1.0 - cp).powf(-0.604247)
        }
    }
}

/// ITTC-1957 friction line C_F = 0.075/(log₁₀ Re − 2)², Re = V L/ν [-], HM82 (2).
pub fn friction_coefficient(env: &Environment, h: &HmHull, speed: f64) -> f64 {
    let re = speed * h.l_wl / env.nu_w;
    0.075 / (re.log10() - 2.0).powi(2)
}

/// Froude number Fn = V/√(g L) [-].
pub fn froude_number(env: &Environment, h: &HmHull, speed: f64) -> f64 {
    speed / (env.g * h.l_wl).sqrt()
}

/// Bulb coefficient c₃ = 0.56 A_BT^1.5/{B T (0.31 √A_BT + T_F − h_B)} [-], HM82 (8).
fn c3(h: &HmHull) -> f64 {
    0.56 * h.a_bt.powf(1.5) / (h.beam * mean_draft(h) * (0.31 * h.a_bt.sqrt() + h.t_f - h.h_b))
}

/// Bulb reduction c₂ = exp(−1.89 √c₃) [-], HM82 (8).
fn c2(h: &HmHull) -> f64 {
    (-1.89 * c3(h).sqrt()).exp()
}

/// The speed-independent coefficients of the wave resistance, HM82 (8)–(10), H84.
struct WaveCoefficients {
    /// c₁ c₂ c₅ ∇ ρ g of R_W-A [N].
    scale_a: f64,
    /// c₁₇ c₂ c₅ ∇ ρ g of R_W-B (1984) [N].
    scale_b: f64,
    /// m₁ [-].
    m1: f64,
    /// m₃ (1984) [-].
    m3: f64,
    /// c₁₅ [-].
    c15: f64,
    /// λ [-].
    lambda: f64,
    /// C_P [-].
    cp: f64,
}

/// HM82 (8)–(10) and H84 (p. 273) coefficients of `h`.
fn wave_coefficients(env: &Environment, h: &HmHull) -> WaveCoefficients {
    let (l, b, t) = (h.l_wl, h.beam, mean_draft(h));
    let cp = prismatic_coefficient(h);
    let b_l = b / l;
    let c7 = if b_l < 0.11 {
        0.229577 * b_l.powf(1.0 / 3.0)
    } else if b_l < 0.25 {
        b_l
    } else {
        0.5 - 0.0625 * l / b
    };
    let c1 =
        2223105.0 * c7.powf(3.78613) * (t / b).powf(1.07961) * (90.0 - h.i_e_deg).powf(-1.37565);
    let c5 = 1.0 - 0.8 * h.a_transom / (b * t * h.c_m);
    let c16 = if cp < 0.8 {
        8.07981 * cp - 13.8673 * cp * cp + 6.984388 * cp.powi(3)
    } else {
        1.73014 - 0.7067 * cp
    };
    let m1 = 0.0140407 * l / t - 1.75254 * h.volume.cbrt() / l - 4.79323 * b_l - c16;
    let slender = l.powi(3) / h.volume;
    let upper = match h.variant {
        Variant::Hm1982 => 1727.0,
        Variant::H1984 => 1726.91,
    };
    let c15 = if slender < 512.0 {
        -1.69385
    } else if slender < upper {
        -1.69385 + (l / h.volume.cbrt() - 8.0) / 2.36
    } else {
        0.0
    };
    let lambda = if l / b < 12.0 {
        1.446 * cp - 0.03 * l / b
    } else {
        1.446 * cp - 0.36
    };
    let c17 = 6919.3
        * h.c_m.powf(-1.3346)
        * (h.volume / l.powi(3)).powf(2.00977)
        * (l / b - 2.0).powf(1.40692);
    let m3 = -7.2035 * b_l.powf(0.326869) * (t / b).powf(0.605375);
    let weight = h.volume * env.rho_w * env.g;
    WaveCoefficients {
        scale_a: c1 * c2(h) * c5 * weight,
        scale_b: c17 * c2(h) * c5 * weight,
        m1,
        m3,
        c15,
        lambda,
        cp,
    }
}

/// Wave resistance R_W [N] at Froude number `fr` (> 0).
///
/// 1982, HM82 (7): R_W = c₁ c₂ c₅ ∇ρg exp{m₁ Fn^d + m₂ cos(λ Fn⁻²)}, d = −0.9,
/// m₂ = c₁₅ C_P² exp(−0.1 Fn⁻²). 1984: R_W-A with m₄ = 0.4 c₁₅ exp(−0.034 Fn⁻³·²⁹) in place of m₂
/// for Fn ≤ 0.4, R_W-B = c₁₇ c₂ c₅ ∇ρg exp{m₃ Fn^d + m₄ cos(λ Fn⁻²)} for Fn ≥ 0.55, and
/// R_W = R_W-A(0.4) + (10 Fn − 4)(R_W-B(0.55) − R_W-A(0.4))/1.5 in between.
fn wave_resistance(w: &WaveCoefficients, variant: Variant, fr: f64) -> f64 {
    const D: f64 = -0.9;
    let m4 = |f: f64| 0.4 * w.c15 * (-0.034 * f.powf(-3.29)).exp();
    let hump = |f: f64, m: f64| m * (w.lambda / (f * f)).cos();
    let r_a = |f: f64| w.scale_a * (w.m1 * f.powf(D) + hump(f, m4(f))).exp();
    let r_b = |f: f64| w.scale_b * (w.m3 * f.powf(D) + hump(f, m4(f))).exp();
    match variant {
        Variant::Hm1982 => {
            let m2 = w.c15 * w.cp * w.cp * (-0.1 / (fr * fr)).exp();
            w.scale_a * (w.m1 * fr.powf(D) + hump(fr, m2)).exp()
        }
        Variant::H1984 if fr <= 0.4 => r_a(fr),
        Variant::H1984 if fr >= 0.55 => r_b(fr),
        Variant::H1984 => {
            let (a, b) = (r_a(0.4), r_b(0.55));
            a + (10.0 * fr - 4.0) * (b - a) / 1.5
        }
    }
}

/// Bulb resistance, HM82 (13)–(15): R_B = 0.11 exp(−3 P_B⁻²) Fn_i³ A_BT^1.5 ρ g/(1 + Fn_i²) with
/// P_B = 0.56 √A_BT/(T_F − 1.5 h_B) and Fn_i = V/√(g (T_F − h_B − 0.25 √A_BT) + 0.15 V²) [N].
fn bulb_resistance(env: &Environment, h: &HmHull, speed: f64) -> f64 {
    if h.a_bt <= 0.0 {
        return 0.0;
    }
    let root = h.a_bt.sqrt();
    let p_b = 0.56 * root / (h.t_f - 1.5 * h.h_b);
    let immersion = (h.t_f - h.h_b - 0.25 * root).max(0.0);
    let fn_i = speed / (env.g * immersion + 0.15 * speed * speed).sqrt();
    0.11 * (-3.0 / (p_b * p_b)).exp() * fn_i.powi(3) * h.a_bt.powf(1.5) * env.rho_w * env.g
        / (1.0 + fn_i * fn_i)
}

/// Transom resistance, HM82 (16)–(17): R_TR = ½ ρ V² A_T c₆, c₆ = 0.2 (1 − 0.2 Fn_T) for
/// Fn_T < 5 (else 0), Fn_T = V/√(2 g A_T/(B + B C_WP)) [N].
fn transom_resistance(env: &Environment, h: &HmHull, speed: f64) -> f64 {
    if h.a_transom <= 0.0 {
        return 0.0;
    }
    let fn_t = speed / (2.0 * env.g * h.a_transom / (h.beam * (1.0 + h.c_wp))).sqrt();
    let c6 = if fn_t < 5.0 {
        0.2 * (1.0 - 0.2 * fn_t)
    } else {
        0.0
    };
    0.5 * env.rho_w * speed * speed * h.a_transom * c6
}

/// Model–ship correlation allowance, HM82 (18)–(19):
/// C_A = 0.006 (L + 100)^−0.16 − 0.00205 + 0.003 √(L/7.5) C_B⁴ c₂ (0.04 − c₄),
/// c₄ = min(T_F/L, 0.04) [-].
pub fn correlation_allowance(h: &HmHull) -> f64 {
    let c4 = (h.t_f / h.l_wl).min(0.04);
    0.006 * (h.l_wl + 100.0).powf(-0.16) - 0.00205
        + 0.003 * (h.l_wl / 7.5).sqrt() * block_coefficient(h).powi(4) * c2(h) * (0.04 - c4)
}

/// The components of the method at one speed, SI (HM82 (1)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HmResistance {
    /// Froude number on L [-].
    pub froude: f64,
    /// ITTC-1957 friction coefficient C_F [-].
    pub c_f: f64,
    /// Form factor 1 + k₁ [-].
    pub one_plus_k1: f64,
    /// Frictional resistance of the bare hull R_F = ½ ρ V² S C_F \[N\].
    pub r_f: f64,
    /// Appendage resistance R_APP = ½ ρ V² S_APP (1 + k₂) C_F \[N\], HM82 (2).
    pub r_app: f64,
    /// Wave resistance R_W \[N\].
    pub r_w: f64,
    /// Bulb resistance R_B \[N\].
    pub r_b: f64,
    /// Transom resistance R_TR \[N\].
    pub r_tr: f64,
    /// Correlation resistance R_A = ½ ρ V² (S + S_APP) C_A \[N\]: both papers' worked examples
    /// apply C_A to the appendages' area too.
    pub r_a: f64,
    /// R_total = R_F (1 + k₁) + R_APP + R_W + R_B + R_TR + R_A \[N\], HM82 (1).
    pub r_total: f64,
}

/// The resistance of `h` at ship speed `speed` [m/s] (> 0), HM82 (1).
pub fn resistance(env: &Environment, h: &HmHull, speed: f64) -> HmResistance {
    let c_f = friction_coefficient(env, h, speed);
    let q = 0.5 * env.rho_w * speed * speed;
    let froude = froude_number(env, h, speed);
    let one_plus_k1 = form_factor(h);
    let r_f = q * h.wetted * c_f;
    let r_app = q * h.s_app * h.one_plus_k2 * c_f;
    let r_w = wave_resistance(&wave_coefficients(env, h), h.variant, froude);
    let r_b = bulb_resistance(env, h, speed);
    let r_tr = transom_resistance(env, h, speed);
    let r_a = q * (h.wetted + h.s_app) * correlation_allowance(h);
    HmResistance {
        froude,
        c_f,
        one_plus_k1,
        r_f,
        r_app,
        r_w,
        r_b,
        r_tr,
        r_a,
        r_total: r_f * one_plus_k1 + r_app + r_w + r_b + r_tr + r_a,
    }
}

/// Hull–propeller interaction of a single-screw ship with a conventional stern.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropulsionFactors {
    /// Taylor wake fraction w [-], HM82 (23).
    pub wake: f64,
    /// Thrust deduction fraction t [-], HM82 (24).
    pub thrust_deduction: f64,
    /// Relative rotative efficiency η_R [-], HM82 (25).
    pub eta_r: f64,
}

/// HM82 single-screw propulsion factors of `h` with a propeller of diameter `d_p` \[m\] and
/// expanded area ratio `ear` [-], the wake at ship speed `speed` [m/s]:
///
/// w = c₉ C_V (L/T_A)(0.0661875 + 1.21756 c₁₁ C_V/(1 − C_P1)) + 0.24558 √(B/(L (1 − C_P1)))
///   − 0.09726/(0.95 − C_P) + 0.11434/(0.95 − C_B) + 0.75 C_stern C_V + 0.002 C_stern (23),
/// t = 0.001979 L/(B − B C_P1) + 1.0585 c₁₀ − 0.00524 − 0.1418 D²/(B T) + 0.0015 C_stern (24),
/// η_R = 0.9922 − 0.05908 A_E/A_0 + 0.07424 (C_P − 0.0225 lcb) (25),
///
/// with C_V = (1 + k) C_F + C_A, 1 + k the form factor of hull and appendages
/// 1 + k₁ + ((1 + k₂) − (1 + k₁)) S_APP/(S + S_APP), C_P1 = 1.45 C_P − 0.315 − 0.0225 lcb,
/// c₈, c₉, c₁₀, c₁₁ as in HM82.
pub fn propulsion_factors(
    env: &Environment,
    h: &HmHull,
    d_p: f64,
    ear: f64,
    speed: f64,
) -> PropulsionFactors {
    let (l, b, t) = (h.l_wl, h.beam, mean_draft(h));
    let cp = prismatic_coefficient(h);
    let cb = block_coefficient(h);
    let k1 = form_factor(h);
    let k = k1 + (h.one_plus_k2 - k1) * h.s_app / (h.wetted + h.s_app);
    let c_v = k * friction_coefficient(env, h, speed) + correlation_allowance(h);
    let cp1 = 1.45 * cp - 0.315 - 0.0225 * h.lcb_pct;
    let b_ta = b / h.t_a;
    let c8 = if b_ta < 5.0 {
        b * h.wetted / (l * d_p * h.t_a)
    } else {
        h.wetted * (7.0 * b_ta - 25.0) / (l * d_p * (b_ta - 3.0))
    };
    let c9 = if c8 < 28.0 {
        c8
    } else {
        32.0 - 16.0 / (c8 - 24.0)
    };
    let ta_d = h.t_a / d_p;
    let c11 = if ta_d < 2.0 {
        ta_d
    } else {
        0.0833333 * ta_d.powi(3) + 1.33333
    };
    let wake = c9 * c_v * (l / h.t_a) * (0.0661875 + 1.21756 * c11 * c_v / (1.0 - cp1))
        + 0.24558 * (b / (l * (1.0 - cp1))).sqrt()
        - 0.09726 / (0.95 - cp)
        + 0.11434 / (0.95 - cb)
        + 0.75 * h.c_stern * c_v
        + 0.002 * h.c_stern;
    let c10 = if l / b > 5.2 {
        b / l
    } else {
        0.25 - 0.003328402 / (b / l - 0.134615385)
    };
    let thrust_deduction =
        0.001979 * l / (b - b * cp1) + 1.0585 * c10 - 0.00524 - 0.1418 * d_p * d_p / (b * t)
            + 0.0015 * h.c_stern;
    let eta_r = 0.9922 - 0.05908 * ear + 0.07424 * (cp - 0.0225 * h.lcb_pct);
    PropulsionFactors {
        wake,
        thrust_deduction,
        eta_r,
    }
}
