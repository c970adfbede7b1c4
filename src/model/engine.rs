//! Two-stroke mean-value engine with turbocharger: fuel, cylinders, receivers, compressor, turbine
//! and shaft (P7, P10–P18, MODEL.md §1.2 and §1.7).

use std::f64::consts::PI;

use crate::model::gas::{
    orifice_flow, orifice_flow_gradient, orifice_flow_with_root, AIR, EXHAUST,
};
use crate::params::{Engine, Environment, Propeller};
use crate::solve::scalar::newton_converged;

/// The powers one evaluation of the gas path computed (P12, P16), kept for its derivatives: the
/// steady balance's Jacobian takes them instead of computing them again (the same values, so the
/// same derivatives). `None` where that branch computed none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GasPowers {
    /// (P_exh/P_s)^(1/k_a), the cylinders' flow function on its subsonic branch.
    pub cylinders: Option<f64>,
    /// (P_a/P_exh)^(1/k_e), the turbine nozzle's flow function on its subsonic branch.
    pub turbine: Option<f64>,
    /// (P_a/P_exh)^((k_e − 1)/k_e), the turbine's expansion where it is a power of its own (a
    /// choked nozzle).
    pub expansion: Option<f64>,
}

/// Swept volume per cylinder V_c = (π/4) bore² stroke \[m³\] (§1.7.1).
pub fn swept_volume(e: &Engine) -> f64 {
    0.25 * PI * e.bore * e.bore * e.stroke
}

/// Fuel per cylinder and cycle at full rack m_fc = V_c IMEP_MCR/(η_i0 LHV) \[kg\] (P13).
pub fn fuel_per_cycle(e: &Engine) -> f64 {
    swept_volume(e) * e.imep_mcr / (e.eta_i0 * e.lhv)
}

/// Fuel flow G_f = z_c m_fc F_p n [kg/s] (P13); two-stroke, one cycle per revolution.
pub fn fuel_flow(e: &Engine, f_p: f64, n: f64) -> f64 {
    e.cylinders * fuel_per_cycle(e) * f_p * n
}

/// Torque at MCR Q_MCR = P_MCR/(2π n_MCR) [N m] (§4.3).
pub fn mcr_torque(e: &Engine) -> f64 {
    e.p_mcr / (2.0 * PI * e.n_mcr)
}

/// Charge-air cooler loss coefficient ζ_cool = ΔP_cool,MCR/G_nom² [Pa s²/kg²] (§1.7.3).
pub fn cooler_loss(e: &Engine) -> f64 {
    e.dp_cool_mcr / (e.g_nom * e.g_nom)
}

/// Compressor outlet pressure P_c = P_s + ζ_cool G_c² \[Pa\] (§1.7.3).
pub fn compressor_outlet_pressure(e: &Engine, p_s: f64, g_c: f64) -> f64 {
    p_s + cooler_loss(e) * g_c * g_c
}

/// Exponent x = (k_a − 1)/k_a of the compressor's pressure ratio in P14.
const COMPRESSOR_EXPONENT: f64 = (AIR.k - 1.0) / AIR.k;

/// Terms of the binomial series of (1 + ε)^x in [`compressor_flow`].
const SERIES_TERMS: usize = 10;

/// Largest |ε| for which [`compressor_flow`] takes (1 + ε)^x from its series: the first term
/// left out, |C(x, 10)| ε^10 < 0.02 × 0.02^10 ≈ 2e-19, is far below rounding (1.1e-16).
const SERIES_EPS: f64 = 0.02;

/// Binomial coefficients C(x, j) = x (x − 1) ⋯ (x − j + 1)/j!, j = 0..[`SERIES_TERMS`].
const fn binomial_coefficients(x: f64) -> [f64; SERIES_TERMS] {
    let mut c = [1.0; SERIES_TERMS];
    let mut j = 1;
    while j < SERIES_TERMS {
        c[j] = c[j - 1] * (x - (j - 1) as f64) / j as f64;
        j += 1;
    }
    c
}

/// C(x, j) of [`COMPRESSOR_EXPONENT`], computed at compile time.
const BINOMIAL: [f64; SERIES_TERMS] = binomial_coefficients(COMPRESSOR_EXPONENT);

/// (1 + ε)^x, x = (k_a − 1)/k_a, by its binomial series Σ C(x, j) ε^j for |ε| ≤
/// [`SERIES_EPS`]: within two units in the last place of the power (tested). Estrin's scheme
/// (pairs c_j + c_(j+1) ε, combined with ε² and ε⁴) rather than Horner's: the same terms, in four
/// dependent multiply–add levels instead of nine, which is what an iteration's latency waits on.
fn power_near_one(eps: f64) -> f64 {
    let c = &BINOMIAL;
    let e2 = eps * eps;
    let e4 = e2 * e2;
    let pair = |j: usize| c[j] + c[j + 1] * eps;
    let low = pair(0) + pair(2) * e2;
    let high = pair(4) + pair(6) * e2;
    low + (high + pair(8) * e4) * e4
}

/// Compressor flow G_c from its power W_c and the receiver pressure P_s (P14, §1.7.5): the root of
/// η_ic W_c = G_c c_pa T_a [((P_s + ζ G_c²)/P_a)^((k−1)/k) − 1], by Newton to 1e-12 relative. The
/// right side is strictly increasing in G_c, so the root is unique; W_c ≤ 0 gives G_c = 0.
///
/// The start is the root without the cooler loss (ζ = 0), an upper bound. One power per solve:
/// with π₀ = P₀/P_a (P₀ = P_s, kept above P_a) and π = π₀(1 + ε), ε = (ζ G² + P_s − P₀)/P₀
/// (ζ G²/P_s, about 1 % at MCR), every iteration takes π^x = π₀^x (1 + ε)^x with (1 + ε)^x from
/// its binomial series (`power_near_one`, to rounding); an ε beyond 2 % (a cooler loss far above
/// the study's) takes the power itself. ε is formed from ζ G² directly rather than as π/π₀ − 1,
/// and the Newton step F/F′ with one division: an iteration waits on one division instead of
/// four.
pub fn compressor_flow(e: &Engine, env: &Environment, w_c: f64, p_s: f64) -> f64 {
    if w_c <= 0.0 {
        return 0.0;
    }
    let cp_t = AIR.cp() * env.t_a;
    let x = COMPRESSOR_EXPONENT;
    let zeta = cooler_loss(e);
    let lhs = e.eta_ic * w_c;
    let p_0 = p_s.max(env.p_a * (1.0 + 1e-9));
    let pr_0 = p_0 / env.p_a;
    let pr_0_x = pr_0.powf(x);
    // ε = k G² + d: k = ζ/P₀, d = (P_s − P₀)/P₀ (zero unless P_s is held above P_a).
    let (k, d) = (zeta / p_0, (p_s - p_0) / p_0);
    // The start's divisor depends on P_s alone, so its reciprocal is ready before W_c is.
    let mut g = lhs * (1.0 / (cp_t * (pr_0_x - 1.0)));
    let mut previous = None;
    for _ in 0..60 {
        let kg2 = k * g * g;
        let eps = kg2 + d;
        let pr_x = if eps.abs() <= SERIES_EPS {
            pr_0_x * power_near_one(eps)
        } else {
            (pr_0 * (1.0 + eps)).powf(x)
        };
        let f = g * cp_t * (pr_x - 1.0) - lhs;
        // F/F′ with F′ = c_pa T_a [(π^x − 1) + 2x π^x ζG²/(P_a π)] and P_a π = P₀ (1 + ε):
        // numerator and denominator times 1 + ε, one division.
        let step = f * (1.0 + eps) / (cp_t * ((pr_x - 1.0) * (1.0 + eps) + 2.0 * x * pr_x * kg2));
        let next = g - step;
        // Keep the iterate positive; the function is convex and increasing, Newton from the
        // ζ = 0 estimate (an upper bound) approaches the root from above.
        g = if next > 0.0 { next } else { 0.5 * g };
        if newton_converged(step, previous, g, 1e-12) {
            break;
        }
        previous = Some(step);
    }
    g
}

/// Partial derivatives (∂G_c/∂W_c, ∂G_c/∂P_s) of [`compressor_flow`] at its root `g_c` (P14,
/// implicit differentiation of F = G_c c_pa T_a (π^x − 1) − η_ic W_c, π = (P_s + ζ G_c²)/P_a,
/// x = (k−1)/k): ∂G_c/∂W_c = η_ic/F_G, ∂G_c/∂P_s = −G_c c_pa T_a x π^(x−1)/(P_a F_G), with
/// π^x = 1 + η_ic W_c/(G_c c_pa T_a) from F = 0. Zero for W_c ≤ 0, where G_c = 0.
pub fn compressor_flow_gradient(
    e: &Engine,
    env: &Environment,
    w_c: f64,
    p_s: f64,
    g_c: f64,
) -> (f64, f64) {
    if w_c <= 0.0 || g_c <= 0.0 {
        return (0.0, 0.0);
    }
    let cp_t = AIR.cp() * env.t_a;
    let x = COMPRESSOR_EXPONENT;
    let zeta = cooler_loss(e);
    let pr = (p_s + zeta * g_c * g_c) / env.p_a;
    let pr_x = 1.0 + e.eta_ic * w_c / (g_c * cp_t);
    let d_pr = g_c * cp_t * x * pr_x / pr / env.p_a; // ∂F/∂P_s; ∂F/∂G_c adds 2ζG_c times it
    let f_g = cp_t * (pr_x - 1.0) + d_pr * 2.0 * zeta * g_c;
    (e.eta_ic / f_g, -d_pr / f_g)
}

/// Partial derivatives [∂G_a/∂P_s, ∂G_a/∂P_exh] of [`cylinder_air_flow`] (P12, §1.7.4), with
/// the flow function's power `root` of [`cylinder_air_flow_with_root`] at the same pressures if
/// the caller holds it.
pub fn cylinder_air_flow_gradient(e: &Engine, p_s: f64, p_exh: f64, root: Option<f64>) -> [f64; 2] {
    let [d_in, _, d_out] = orifice_flow_gradient(e.mu_a_e, (p_s, e.t_s, p_exh), AIR, root);
    [d_in, d_out]
}

/// [`cylinder_air_flow`] (the same value) with the flow function's power (P_exh/P_s)^(1/k_a) on
/// its subsonic branch (P12, [`orifice_flow_with_root`]).
pub fn cylinder_air_flow_with_root(e: &Engine, p_s: f64, p_exh: f64) -> (f64, Option<f64>) {
    orifice_flow_with_root(e.mu_a_e, p_s, e.t_s, p_exh, AIR)
}

/// Air flow through the cylinders (scavenging + trapped) G_a = orifice(μA_e; P_s, T_s → P_exh)
/// [kg/s] (P12 applied to the cylinders, §1.7.4).
pub fn cylinder_air_flow(e: &Engine, p_s: f64, p_exh: f64) -> f64 {
    orifice_flow(e.mu_a_e, p_s, e.t_s, p_exh, AIR)
}

/// Exhaust receiver pressure P_exh = m_er R_e T_exh/V_er \[Pa\] (P11, ideal gas).
pub fn exhaust_pressure(e: &Engine, m_er: f64, t_exh: f64) -> f64 {
    m_er * EXHAUST.r * t_exh / e.v_er
}

/// Exhaust receiver gas mass at pressure and temperature, m_er = P_exh V_er/(R_e T_exh) \[kg\].
pub fn exhaust_mass(e: &Engine, p_exh: f64, t_exh: f64) -> f64 {
    p_exh * e.v_er / (EXHAUST.r * t_exh)
}

/// [`exhaust_mass`] chosen so that [`exhaust_pressure`] gives `p_exh` back exactly: the mass
/// itself, or the float next to it when the mass rounds to a pressure one unit off (P11). The
/// steady balance takes P_exh as its unknown and the core sees it through m_er; with this mass
/// both see the same pressure. A pressure that no float mass reproduces (possible where the
/// masses are coarser than the pressures) keeps the nearest mass.
pub fn exhaust_mass_exact(e: &Engine, p_exh: f64, t_exh: f64) -> f64 {
    let m = exhaust_mass(e, p_exh, t_exh);
    let p = exhaust_pressure(e, m, t_exh);
    if p == p_exh {
        return m;
    }
    let next = if p < p_exh {
        m.next_up()
    } else {
        m.next_down()
    };
    if exhaust_pressure(e, next, t_exh) == p_exh {
        next
    } else {
        m
    }
}

/// Turbine flow G_exh = orifice(μA_T; P_exh, T_exh → P_a) [kg/s] (single nozzle, §1.7.7).
pub fn turbine_flow(e: &Engine, env: &Environment, p_exh: f64, t_exh: f64) -> f64 {
    orifice_flow(e.mu_a_t, p_exh, t_exh, env.p_a, EXHAUST)
}

/// Partial derivatives [∂G_exh/∂P_exh, ∂G_exh/∂T_exh] of [`turbine_flow`] (§1.7.7), with the
/// nozzle's power `root` ([`GasPowers::turbine`] of [`turbine`] at the same state) if the caller
/// holds it.
pub fn turbine_flow_gradient(
    e: &Engine,
    env: &Environment,
    p_exh: f64,
    t_exh: f64,
    root: Option<f64>,
) -> [f64; 2] {
    let [d_in, d_t, _] = orifice_flow_gradient(e.mu_a_t, (p_exh, t_exh, env.p_a), EXHAUST, root);
    [d_in, d_t]
}

/// Turbine power W_T = c_pe T_exh G_exh η_iT [1 − (P_a/P_exh)^((k_e−1)/k_e)] \[W\] (P16).
pub fn turbine_power(e: &Engine, env: &Environment, p_exh: f64, t_exh: f64, g_exh: f64) -> f64 {
    let expansion = expansion_power(env, p_exh).map_or(0.0, |q| 1.0 - q);
    turbine_power_of(e, t_exh, g_exh, expansion)
}

/// The expansion's power (P_a/P_exh)^((k_e−1)/k_e) of (P16) for P_exh > P_a (`None` below,
/// where the turbine gives no power).
fn expansion_power(env: &Environment, p_exh: f64) -> Option<f64> {
    (p_exh > env.p_a).then(|| (env.p_a / p_exh).powf((EXHAUST.k - 1.0) / EXHAUST.k))
}

/// W_T = c_pe T_exh G_exh η_iT · `expansion` \[W\], the expansion term 1 − (P_a/P_exh)^((k_e−1)/k_e)
/// given (P16).
fn turbine_power_of(e: &Engine, t_exh: f64, g_exh: f64, expansion: f64) -> f64 {
    EXHAUST.cp() * t_exh * g_exh * e.eta_it * expansion
}

/// The turbine's flow and power together, (G_exh [kg/s], W_T \[W\]) (§1.7.7, P16): the values of
/// [`turbine_flow`] and [`turbine_power`], except that when the nozzle is subsonic the
/// expansion's power (P_a/P_exh)^((k_e−1)/k_e) is r/r^(1/k_e), r = P_a/P_exh, from the flow
/// function's own power — one `powf` for both, within a few units in the last place of the
/// direct one. The plant's gas path uses this.
/// Also returns the powers it computed: the nozzle's r^(1/k_e) on the subsonic branch, the
/// expansion's own power otherwise ([`GasPowers::turbine`], [`GasPowers::expansion`]).
pub fn turbine(
    e: &Engine,
    env: &Environment,
    p_exh: f64,
    t_exh: f64,
) -> (f64, f64, (Option<f64>, Option<f64>)) {
    let (g_exh, root) = orifice_flow_with_root(e.mu_a_t, p_exh, t_exh, env.p_a, EXHAUST);
    match root {
        Some(s) => {
            let expansion = 1.0 - env.p_a / p_exh / s;
            let w_t = turbine_power_of(e, t_exh, g_exh, expansion);
            (g_exh, w_t, (root, None))
        }
        None => {
            let q = expansion_power(env, p_exh);
            let w_t = turbine_power_of(e, t_exh, g_exh, q.map_or(0.0, |q| 1.0 - q));
            (g_exh, w_t, (None, q))
        }
    }
}

/// Partial derivatives [∂W_T/∂P_exh, ∂W_T/∂T_exh, ∂W_T/∂G_exh] of [`turbine_power`] (P16),
/// with the expansion's power `q` ([`GasPowers::expansion`] of [`turbine`] at the same P_exh) if
/// the caller holds it.
pub fn turbine_power_gradient(
    e: &Engine,
    env: &Environment,
    (p_exh, t_exh, g_exh): (f64, f64, f64),
    q: Option<f64>,
) -> [f64; 3] {
    let x = (EXHAUST.k - 1.0) / EXHAUST.k;
    let (expansion, slope) = match q.or_else(|| expansion_power(env, p_exh)) {
        Some(q) if p_exh > env.p_a => (1.0 - q, x * q / p_exh),
        _ => (0.0, 0.0),
    };
    let c = EXHAUST.cp() * e.eta_it;
    [
        c * t_exh * g_exh * slope,
        c * g_exh * expansion,
        c * t_exh * expansion,
    ]
}

/// Global air–fuel ratio AFR = G_a/G_f, 1e3 when there is no fuel (§1.7.8). Formed as G_a times
/// 1/G_f (within an ulp of the quotient): the fuel flow is known from the rack before the air flow
/// is, so the processor divides while the air flow is still being computed.
pub fn air_fuel_ratio(g_a: f64, g_f: f64) -> f64 {
    if g_f < 1e-9 {
        1e3
    } else {
        g_a * (1.0 / g_f)
    }
}

/// Relative thermal efficiency η_c = max(η_c,min, 1 − exp(−(AFR − AFR_0)/AFR_s)) (P18 closure),
/// with the division by AFR_s as a product with its reciprocal (a constant, formed ahead of AFR).
pub fn relative_efficiency(e: &Engine, afr: f64) -> f64 {
    (1.0 - ((e.afr_0 - afr) * (1.0 / e.afr_s)).exp()).max(e.eta_c_min)
}

pub use crate::params::engine::EFFICIENCY_CURVATURE;

/// Rack of the part-load efficiency peak F_κ [-] (§1.7.8 closure, C).
pub const EFFICIENCY_PEAK_RACK: f64 = 0.75;

/// Part-load indicated-efficiency factor φ(F_p) = 1 − κ[(F_p − F_κ)² − (1 − F_κ)²] and its slope
/// dφ/dF_p (§1.7.8 closure): 1 at the MCR rack F_p = 1, highest at F_κ; κ = 0 (the default) gives
/// exactly (1, 0).
pub fn part_load_factor(e: &Engine, f_p: f64) -> (f64, f64) {
    if e.eta_curv == 0.0 {
        return (1.0, 0.0);
    }
    let d = f_p - EFFICIENCY_PEAK_RACK;
    let d1 = 1.0 - EFFICIENCY_PEAK_RACK;
    (1.0 - e.eta_curv * (d * d - d1 * d1), -2.0 * e.eta_curv * d)
}

/// Friction mean effective pressure FMEP = FMEP_0 + FMEP_n (n/n_MCR)² + FMEP_F F_p \[Pa\] (§1.7.8).
pub fn friction_mep(e: &Engine, n: f64, f_p: f64) -> f64 {
    let nr = n / e.n_mcr;
    e.fmep_0 + e.fmep_n * nr * nr + e.fmep_f * f_p
}

/// Everything the cylinders produce at one instant (P13, P17, P18 and the §1.7.8 closures).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cylinders {
    /// Fuel flow G_f [kg/s].
    pub g_f: f64,
    /// Air–fuel ratio [-].
    pub afr: f64,
    /// Relative thermal efficiency η_c [-].
    pub eta_c: f64,
    /// Indicated mean effective pressure \[Pa\].
    pub imep: f64,
    /// Friction mean effective pressure \[Pa\].
    pub fmep: f64,
    /// Engine torque Q_e [N m].
    pub q_e: f64,
    /// Indicated power P_ind \[W\].
    pub p_ind: f64,
    /// Brake power P_B = 2π n Q_e \[W\].
    pub p_b: f64,
    /// Temperature of the gas leaving the cylinders T_eo \[K\].
    pub t_eo: f64,
}

/// The cylinder process at speed `n`, rack `f_p` and air flow `g_a` (P13, P17, P18, §1.7.8):
/// IMEP = η_c φ(F_p) IMEP_MCR F_p ([`part_load_factor`]), Q_e = V_c z_c/(2π) (IMEP − FMEP), and the exhaust temperature from the
/// energy balance T_eo = T_ref + [G_a c_pa (T_s − T_ref) + G_f LHV (1 − ξ_w) − P_ind]/((G_a + G_f) c_pe).
pub fn cylinders(e: &Engine, n: f64, f_p: f64, g_a: f64) -> Cylinders {
    let g_f = fuel_flow(e, f_p, n);
    let afr = air_fuel_ratio(g_a, g_f);
    let eta_c = relative_efficiency(e, afr);
    let (phi, _) = part_load_factor(e, f_p);
    let imep = eta_c * e.imep_mcr * f_p * phi;
    let fmep = friction_mep(e, n, f_p);
    let vz = swept_volume(e) * e.cylinders;
    let q_e = vz / (2.0 * PI) * (imep - fmep);
    let p_ind = vz * n * imep;
    let heat = g_a * AIR.cp() * (e.t_s - e.t_ref) + g_f * e.lhv * (1.0 - e.xi_w) - p_ind;
    let g_out = (g_a + g_f).max(1e-9);
    Cylinders {
        g_f,
        afr,
        eta_c,
        imep,
        fmep,
        q_e,
        p_ind,
        p_b: 2.0 * PI * n * q_e,
        // The reciprocal of the gas flow's heat capacity is formed while the heat, which waits
        // on η_c, is still being computed.
        t_eo: e.t_ref + heat * (1.0 / (g_out * EXHAUST.cp())),
    }
}

/// Partial derivatives of the cylinder process with respect to the rack F_p and the air flow G_a
/// at fixed speed (P13, P17, P18, §1.7.8), of the outputs the plant balance uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylindersGradient {
    /// [∂G_f/∂F_p, ∂G_f/∂G_a] [kg/s].
    pub g_f: [f64; 2],
    /// [∂Q_e/∂F_p, ∂Q_e/∂G_a] [N m].
    pub q_e: [f64; 2],
    /// [∂T_eo/∂F_p, ∂T_eo/∂G_a] \[K\].
    pub t_eo: [f64; 2],
}

/// Derivatives of [`cylinders`] at (n, F_p, G_a), given its result `cyl` there (P13, P17, P18):
/// the chain through AFR = G_a/G_f, φ(F_p), η_c (slope e^(−(AFR−AFR_0)/AFR_s)/AFR_s = (1 − η_c)/AFR_s
/// where not clipped), IMEP, FMEP, P_ind and the exhaust energy balance for T_eo.
pub fn cylinders_gradient(
    e: &Engine,
    n: f64,
    f_p: f64,
    g_a: f64,
    cyl: &Cylinders,
) -> CylindersGradient {
    let dgf = fuel_flow(e, 1.0, n); // G_f is linear in F_p
    let d_afr = if cyl.g_f < 1e-9 {
        [0.0, 0.0]
    } else {
        [-g_a / (cyl.g_f * cyl.g_f) * dgf, 1.0 / cyl.g_f]
    };
    let slope = if cyl.eta_c > e.eta_c_min {
        (1.0 - cyl.eta_c) / e.afr_s
    } else {
        0.0
    };
    let (phi, d_phi) = part_load_factor(e, f_p);
    let d_imep = [
        e.imep_mcr * (cyl.eta_c * phi + slope * d_afr[0] * f_p * phi + cyl.eta_c * f_p * d_phi),
        e.imep_mcr * f_p * slope * d_afr[1] * phi,
    ];
    let vz = swept_volume(e) * e.cylinders;
    let d_qe = [
        vz / (2.0 * PI) * (d_imep[0] - e.fmep_f),
        vz / (2.0 * PI) * d_imep[1],
    ];
    let heat = g_a * AIR.cp() * (e.t_s - e.t_ref) + cyl.g_f * e.lhv * (1.0 - e.xi_w) - cyl.p_ind;
    let d_heat = [
        dgf * e.lhv * (1.0 - e.xi_w) - vz * n * d_imep[0],
        AIR.cp() * (e.t_s - e.t_ref) - vz * n * d_imep[1],
    ];
    let g_out = g_a + cyl.g_f;
    let d_gout = if g_out > 1e-9 { [dgf, 1.0] } else { [0.0, 0.0] };
    let g_out = g_out.max(1e-9);
    let d_teo = [0, 1].map(|i| (d_heat[i] - heat * d_gout[i] / g_out) / (g_out * EXHAUST.cp()));
    CylindersGradient {
        g_f: [dgf, 0.0],
        q_e: d_qe,
        t_eo: d_teo,
    }
}

/// Scavenge receiver pressure rate dP_s/dt = R_a T_s/V_ar (G_c − G_a − G_als) [Pa/s] (P10).
pub fn scavenge_pressure_rate(e: &Engine, g_c: f64, g_a: f64, g_als: f64) -> f64 {
    AIR.r * e.t_s / e.v_ar * (g_c - g_a - g_als)
}

/// Exhaust receiver mass and temperature rates (P11, §1.7.7):
/// dm/dt = G_in − G_exh, dT/dt = k_e/(m c_pe) [h_in G_in − c_pe T G_exh − (c_pe T/k_e) dm/dt],
/// with G_in = G_a + G_f entering at enthalpy h_in = c_pe T_eo. Returns (dm_er/dt, dT_exh/dt).
pub fn exhaust_receiver_rates(
    m_er: f64,
    t_exh: f64,
    g_in: f64,
    t_eo: f64,
    g_exh: f64,
) -> (f64, f64) {
    let cp = EXHAUST.cp();
    let dm = g_in - g_exh;
    let dt = EXHAUST.k / (m_er * cp)
        * (cp * t_eo * g_in - cp * t_exh * g_exh - cp * t_exh / EXHAUST.k * dm);
    (dm, dt)
}

/// Turbocharger power lag with assist dW_c/dt = (W_T + W_as − W_c)/τ_tc [W/s] (P15 with the
/// assist term).
pub fn compressor_power_rate(e: &Engine, w_t: f64, w_as: f64, w_c: f64) -> f64 {
    (w_t + w_as - w_c) / e.tau_tc
}

/// Shaft speed rate dn/dt = (Q_e − Q_p/η_s)/(2π I_e) [rev/s²] (P7).
pub fn shaft_acceleration(prop: &Propeller, q_e: f64, q_p: f64) -> f64 {
    (q_e - q_p / prop.eta_s) / (2.0 * PI * prop.inertia)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Plant;

    fn plant() -> Plant {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
        crate::study::load(&path).expect("shipped study").plant
    }

    /// Central difference of `f` in its argument `x` with relative step 1e-6.
    fn fd(f: impl Fn(f64) -> f64, x: f64) -> f64 {
        let h = 1e-6 * x.abs().max(1e-3);
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    /// One output of the cylinder process.
    type Output = fn(&Cylinders) -> f64;

    fn close(analytic: f64, numeric: f64, what: &str) {
        let scale = numeric.abs().max(analytic.abs()).max(1e-12);
        assert!(
            (analytic - numeric).abs() < 1e-5 * scale,
            "{what}: analytic {analytic}, difference {numeric}"
        );
    }

    /// The compressor flow is the root of P14 to its stated 1e-12 relative, against a bisection
    /// of the same equation to the last bit (an independent solve): below and above ambient
    /// receiver pressure, from part load to overload, with the study's cooler loss and with ten
    /// times it (ε = ζ G²/P_s beyond the 5 % where the first step takes the power).
    #[test]
    fn compressor_flow_is_the_root() {
        let pl = plant();
        let env = &pl.env;
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        for loss in [1.0, 10.0] {
            let mut e = pl.engine.clone();
            e.dp_cool_mcr *= loss;
            let zeta = cooler_loss(&e);
            let x = (AIR.k - 1.0) / AIR.k;
            for w_c in [5e4, 1e6, 2.3e6, 4e6] {
                for p_s in [0.95e5, 1.05e5, 2.6e5, 3.6e5] {
                    let f = |g: f64| {
                        g * AIR.cp() * env.t_a * (((p_s + zeta * g * g) / env.p_a).powf(x) - 1.0)
                            - e.eta_ic * w_c
                    };
                    let mut hi = 1.0_f64;
                    while f(hi) < 0.0 {
                        hi *= 2.0;
                    }
                    let hi = crate::solve::bisection(f, 0.0, hi);
                    let g = compressor_flow(&e, env, w_c, p_s);
                    assert!(
                        rel(g, hi) <= 1e-12,
                        "ζ×{loss} W_c {w_c} P_s {p_s}: {g} vs {hi}"
                    );
                }
            }
        }
    }

    /// The binomial series of (1 + ε)^x equals the power to two units in the last place over
    /// the whole range where the compressor uses it, |ε| ≤ 2 % (1 + ε is exact for these ε,
    /// multiples of 2^-20, so the comparison sees the series' own error alone).
    #[test]
    fn binomial_series_is_the_power() {
        let x = (AIR.k - 1.0) / AIR.k;
        for i in -20_971..=20_971 {
            let eps = f64::from(i) / f64::from(1 << 20);
            let want = (1.0 + eps).powf(x);
            let got = power_near_one(eps);
            assert!(
                (got - want).abs() <= 2.0 * f64::EPSILON * want,
                "ε = {eps}: {got} vs {want}"
            );
        }
    }

    /// The exact-round-trip mass gives its pressure back bit for bit whenever the ideal-gas mass
    /// or a float next to it does (every pressure of a dense grid over the engine's range, three
    /// temperatures), and is within one unit in the last place of the ideal-gas mass.
    #[test]
    fn exhaust_mass_round_trips() {
        let e = plant().engine;
        for i in 0..20_000 {
            let p = 1.0e5 + 17.3 * f64::from(i);
            for t in [520.0, 610.7, 733.3] {
                let m = exhaust_mass_exact(&e, p, t);
                let plain = exhaust_mass(&e, p, t);
                assert!((m - plain).abs() <= f64::EPSILON * plain, "P {p} T {t}");
                let reachable = [plain.next_down(), plain, plain.next_up()]
                    .iter()
                    .any(|&c| exhaust_pressure(&e, c, t) == p);
                assert_eq!(exhaust_pressure(&e, m, t) == p, reachable, "P {p} T {t}");
            }
        }
    }

    /// The turbine's flow and power together equal the two component equations: the flow bit
    /// for bit, the power to a few units in the last place (4e-16 relative; its expansion power
    /// comes from the flow function's r^(1/k_e) on the subsonic branch), on every branch of the
    /// nozzle: choked, subsonic, linear near r = 1, and reverse flow.
    #[test]
    fn turbine_flow_and_power_together() {
        let pl = plant();
        let (e, env) = (&pl.engine, &pl.env);
        for p_exh in [3.4e5, 1.6e5, 1.2e5, env.p_a * 1.0005, env.p_a * 0.99] {
            let (g, w, (root, q)) = turbine(e, env, p_exh, 600.0);
            assert_eq!(g, turbine_flow(e, env, p_exh, 600.0), "P_exh {p_exh}");
            // Its powers give the derivatives computed without them, bit for bit.
            let t = 600.0;
            assert_eq!(
                turbine_flow_gradient(e, env, p_exh, t, root),
                turbine_flow_gradient(e, env, p_exh, t, None)
            );
            assert_eq!(
                turbine_power_gradient(e, env, (p_exh, t, g), q),
                turbine_power_gradient(e, env, (p_exh, t, g), None)
            );
            let want = turbine_power(e, env, p_exh, 600.0, g);
            assert!(
                (w - want).abs() <= 4e-16 * want.abs(),
                "P_exh {p_exh}: {w} vs {want}"
            );
        }
    }

    /// The component derivatives match central differences of the component equations
    /// (P12, P13–P18), on the subsonic and choked branches and with η_c clipped or not.
    #[test]
    fn gradients_match_differences() {
        // φ(F_p) of the §1.7.8 closure by hand: κ = 0.3, F_κ = 0.75: φ(1) = 1,
        // φ(0.75) = 1 + 0.3 × 0.0625 = 1.01875, φ(0.5) = 1 − 0.3 × (0.0625 − 0.0625) = 1.
        let mut k = plant().engine;
        assert_eq!(part_load_factor(&k, 0.6), (1.0, 0.0));
        k.eta_curv = 0.3;
        for (f, want) in [(1.0, 1.0), (0.75, 1.01875), (0.5, 1.0)] {
            assert!((part_load_factor(&k, f).0 - want).abs() < 1e-15);
        }
        let pl = plant();
        let (e, env) = (&pl.engine, &pl.env);
        for (p_s, p_exh, t_exh) in [
            (2.9e5, 2.6e5, 610.0),
            (1.3e5, 1.2e5, 520.0),
            (3.5e5, 3.4e5, 700.0),
        ] {
            let ga = cylinder_air_flow_gradient(e, p_s, p_exh, None);
            let (g_a, root) = cylinder_air_flow_with_root(e, p_s, p_exh);
            assert_eq!(g_a, cylinder_air_flow(e, p_s, p_exh));
            assert_eq!(cylinder_air_flow_gradient(e, p_s, p_exh, root), ga);
            close(
                ga[0],
                fd(|p| cylinder_air_flow(e, p, p_exh), p_s),
                "dG_a/dP_s",
            );
            close(
                ga[1],
                fd(|p| cylinder_air_flow(e, p_s, p), p_exh),
                "dG_a/dP_exh",
            );
            let gt = turbine_flow_gradient(e, env, p_exh, t_exh, None);
            close(
                gt[0],
                fd(|p| turbine_flow(e, env, p, t_exh), p_exh),
                "dG_exh/dP",
            );
            close(
                gt[1],
                fd(|t| turbine_flow(e, env, p_exh, t), t_exh),
                "dG_exh/dT",
            );
            let g = turbine_flow(e, env, p_exh, t_exh);
            let wt = turbine_power_gradient(e, env, (p_exh, t_exh, g), None);
            close(
                wt[0],
                fd(|p| turbine_power(e, env, p, t_exh, g), p_exh),
                "dW_T/dP",
            );
            close(
                wt[1],
                fd(|t| turbine_power(e, env, p_exh, t, g), t_exh),
                "dW_T/dT",
            );
            close(
                wt[2],
                fd(|x| turbine_power(e, env, p_exh, t_exh, x), g),
                "dW_T/dG",
            );
            let w_c = 1.4e6 * p_s / 2.9e5;
            let g_c = compressor_flow(e, env, w_c, p_s);
            let (cw, cp) = compressor_flow_gradient(e, env, w_c, p_s, g_c);
            close(
                cw,
                fd(|w| compressor_flow(e, env, w, p_s), w_c),
                "dG_c/dW_c",
            );
            close(
                cp,
                fd(|p| compressor_flow(e, env, w_c, p), p_s),
                "dG_c/dP_s",
            );
        }
        // η_c unclipped (AFR 48) and clipped at η_c,min (AFR near AFR_0); without and with the
        // part-load curvature φ(F_p).
        let n = 1.59;
        let mut curved = e.clone();
        curved.eta_curv = 0.3;
        for (e, (f_p, g_a)) in [e, &curved]
            .into_iter()
            .flat_map(|e| [(0.83, 11.7), (0.9, 0.05), (0.3, 4.0)].map(|c| (e, c)))
        {
            let cyl = cylinders(e, n, f_p, g_a);
            let d = cylinders_gradient(e, n, f_p, g_a, &cyl);
            let outputs: [(&str, Output, [f64; 2]); 3] = [
                ("G_f", |c| c.g_f, d.g_f),
                ("Q_e", |c| c.q_e, d.q_e),
                ("T_eo", |c| c.t_eo, d.t_eo),
            ];
            for (name, out, grad) in outputs {
                close(grad[0], fd(|f| out(&cylinders(e, n, f, g_a)), f_p), name);
                close(grad[1], fd(|g| out(&cylinders(e, n, f_p, g)), g_a), name);
            }
        }
    }
}
