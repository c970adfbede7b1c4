//! Two-stroke mean-value engine with turbocharger: fuel, cylinders, receivers, compressor, turbine
//! and shaft (P7, P10–P18, MODEL.md §1.2 and §1.7).

use std::f64::consts::PI;

use crate::model::gas::{orifice_flow, AIR, EXHAUST};
use crate::params::{Engine, Environment, Propeller};

/// Swept volume per cylinder V_c = (π/4) bore² stroke [m³] (§1.7.1).
pub fn swept_volume(e: &Engine) -> f64 {
    0.25 * PI * e.bore * e.bore * e.stroke
}

/// Fuel per cylinder and cycle at full rack m_fc = V_c IMEP_MCR/(η_i0 LHV) [kg] (P13).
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

/// Compressor outlet pressure P_c = P_s + ζ_cool G_c² [Pa] (§1.7.3).
pub fn compressor_outlet_pressure(e: &Engine, p_s: f64, g_c: f64) -> f64 {
    p_s + cooler_loss(e) * g_c * g_c
}

/// Compressor flow G_c from its power W_c and the receiver pressure P_s (P14, §1.7.5): the root of
/// η_ic W_c = G_c c_pa T_a [((P_s + ζ G_c²)/P_a)^((k−1)/k) − 1], by Newton to 1e-12 relative. The
/// right side is strictly increasing in G_c, so the root is unique; W_c ≤ 0 gives G_c = 0.
pub fn compressor_flow(e: &Engine, env: &Environment, w_c: f64, p_s: f64) -> f64 {
    if w_c <= 0.0 {
        return 0.0;
    }
    let cp = AIR.cp();
    let x = (AIR.k - 1.0) / AIR.k;
    let zeta = cooler_loss(e);
    let lhs = e.eta_ic * w_c;
    let base = ((p_s.max(env.p_a * (1.0 + 1e-9))) / env.p_a).powf(x) - 1.0;
    let mut g = lhs / (cp * env.t_a * base);
    for _ in 0..60 {
        let pr = (p_s + zeta * g * g) / env.p_a;
        let f = g * cp * env.t_a * (pr.powf(x) - 1.0) - lhs;
        let df = cp * env.t_a * (pr.powf(x) - 1.0)
            + g * cp * env.t_a * x * pr.powf(x - 1.0) * 2.0 * zeta * g / env.p_a;
        let step = f / df;
        let next = g - step;
        // Keep the iterate positive; the function is convex and increasing, Newton from the
        // ζ = 0 estimate (an upper bound) approaches the root from above.
        g = if next > 0.0 { next } else { 0.5 * g };
        if step.abs() <= 1e-13 * g.abs() {
            break;
        }
    }
    g
}

/// Air flow through the cylinders (scavenging + trapped) G_a = orifice(μA_e; P_s, T_s → P_exh)
/// [kg/s] (P12 applied to the cylinders, §1.7.4).
pub fn cylinder_air_flow(e: &Engine, p_s: f64, p_exh: f64) -> f64 {
    orifice_flow(e.mu_a_e, p_s, e.t_s, p_exh, AIR)
}

/// Exhaust receiver pressure P_exh = m_er R_e T_exh/V_er [Pa] (P11, ideal gas).
pub fn exhaust_pressure(e: &Engine, m_er: f64, t_exh: f64) -> f64 {
    m_er * EXHAUST.r * t_exh / e.v_er
}

/// Exhaust receiver gas mass at pressure and temperature, m_er = P_exh V_er/(R_e T_exh) [kg].
pub fn exhaust_mass(e: &Engine, p_exh: f64, t_exh: f64) -> f64 {
    p_exh * e.v_er / (EXHAUST.r * t_exh)
}

/// Turbine flow G_exh = orifice(μA_T; P_exh, T_exh → P_a) [kg/s] (single nozzle, §1.7.7).
pub fn turbine_flow(e: &Engine, env: &Environment, p_exh: f64, t_exh: f64) -> f64 {
    orifice_flow(e.mu_a_t, p_exh, t_exh, env.p_a, EXHAUST)
}

/// Turbine power W_T = c_pe T_exh G_exh η_iT [1 − (P_a/P_exh)^((k_e−1)/k_e)] [W] (P16).
pub fn turbine_power(e: &Engine, env: &Environment, p_exh: f64, t_exh: f64, g_exh: f64) -> f64 {
    let x = (EXHAUST.k - 1.0) / EXHAUST.k;
    let expansion = if p_exh > env.p_a {
        1.0 - (env.p_a / p_exh).powf(x)
    } else {
        0.0
    };
    EXHAUST.cp() * t_exh * g_exh * e.eta_it * expansion
}

/// Global air–fuel ratio AFR = G_a/G_f, 1e3 when there is no fuel (§1.7.8).
pub fn air_fuel_ratio(g_a: f64, g_f: f64) -> f64 {
    if g_f < 1e-9 {
        1e3
    } else {
        g_a / g_f
    }
}

/// Relative thermal efficiency η_c = max(η_c,min, 1 − exp(−(AFR − AFR_0)/AFR_s)) (P18 closure).
pub fn relative_efficiency(e: &Engine, afr: f64) -> f64 {
    (1.0 - (-(afr - e.afr_0) / e.afr_s).exp()).max(e.eta_c_min)
}

/// Friction mean effective pressure FMEP = FMEP_0 + FMEP_n (n/n_MCR)² + FMEP_F F_p [Pa] (§1.7.8).
pub fn friction_mep(e: &Engine, n: f64, f_p: f64) -> f64 {
    let nr = n / e.n_mcr;
    e.fmep_0 + e.fmep_n * nr * nr + e.fmep_f * f_p
}

/// Everything the cylinders produce at one instant (P13, P17, P18 and the §1.7.8 closures).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinders {
    /// Fuel flow G_f [kg/s].
    pub g_f: f64,
    /// Air–fuel ratio [-].
    pub afr: f64,
    /// Relative thermal efficiency η_c [-].
    pub eta_c: f64,
    /// Indicated mean effective pressure [Pa].
    pub imep: f64,
    /// Friction mean effective pressure [Pa].
    pub fmep: f64,
    /// Engine torque Q_e [N m].
    pub q_e: f64,
    /// Indicated power P_ind [W].
    pub p_ind: f64,
    /// Brake power P_B = 2π n Q_e [W].
    pub p_b: f64,
    /// Temperature of the gas leaving the cylinders T_eo [K].
    pub t_eo: f64,
}

/// The cylinder process at speed `n`, rack `f_p` and air flow `g_a` (P13, P17, P18, §1.7.8):
/// IMEP = η_c IMEP_MCR F_p, Q_e = V_c z_c/(2π) (IMEP − FMEP), and the exhaust temperature from the
/// energy balance T_eo = T_ref + [G_a c_pa (T_s − T_ref) + G_f LHV (1 − ξ_w) − P_ind]/((G_a + G_f) c_pe).
pub fn cylinders(e: &Engine, n: f64, f_p: f64, g_a: f64) -> Cylinders {
    let g_f = fuel_flow(e, f_p, n);
    let afr = air_fuel_ratio(g_a, g_f);
    let eta_c = relative_efficiency(e, afr);
    let imep = eta_c * e.imep_mcr * f_p;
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
        t_eo: e.t_ref + heat / (g_out * EXHAUST.cp()),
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
