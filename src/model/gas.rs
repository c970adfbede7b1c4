//! Ideal-gas properties and the compressible orifice / nozzle flow (P12), MODEL.md §0.3 and §1.6.

use std::sync::OnceLock;

/// A perfect gas: gas constant and heat-capacity ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gas {
    /// Specific gas constant R [J/(kg K)].
    pub r: f64,
    /// Heat-capacity ratio k = c_p/c_v [-].
    pub k: f64,
}

impl Gas {
    /// Specific heat at constant pressure c_p = k R/(k − 1) [J/(kg K)] (§0.3, not rounded).
    pub fn cp(self) -> f64 {
        self.k * self.r / (self.k - 1.0)
    }

    /// Critical pressure ratio r_c = (2/(k+1))^(k/(k−1)) (§1.6).
    pub fn critical_ratio(self) -> f64 {
        (2.0 / (self.k + 1.0)).powf(self.k / (self.k - 1.0))
    }
}

/// Air: R_a = 287.05 J/(kg K), k_a = 1.4 (§0.3).
pub const AIR: Gas = Gas { r: 287.05, k: 1.4 };

/// Exhaust gas: R_e = 287.0 J/(kg K), k_e = 1.34 (§0.3).
pub const EXHAUST: Gas = Gas { r: 287.0, k: 1.34 };

/// Dynamic viscosity of the ALS air at T_s, μ_air [Pa s] (§0.3).
pub const MU_AIR: f64 = 1.93e-5;

/// Width δ of the linear regularisation of Ψ near r = 1 (§1.6).
pub const PSI_DELTA: f64 = 1e-3;

/// Flow function Ψ(r, k) of the isentropic nozzle (P12, §1.6), r = P_out/P_in ∈ [0, 1]:
/// choked below r_c, subsonic branch up to 1 − δ, linear to zero on (1 − δ, 1].
pub fn psi(r: f64, gas: Gas) -> f64 {
    psi_with_slope(r, gas).0
}

/// Ψ(r, k) and its slope dΨ/dr (P12, §1.6), on the same branches as [`psi`]: 0 when choked,
/// (k/(k − 1)) ((2/k) r^(2/k − 1) − ((k + 1)/k) r^(1/k))/Ψ on the subsonic branch, −Ψ(1 − δ)/δ on
/// the linear one and 0 for r ≥ 1. The value is bit-identical to [`psi`].
pub fn psi_with_slope(r: f64, gas: Gas) -> (f64, f64) {
    psi_with_slope_from(r, gas, None)
}

/// [`psi_with_slope`] with the subsonic branch's power r^(1/k) given by `root` when its caller
/// already holds it ([`psi_with_root`] at the same r, so the same values), computed otherwise.
fn psi_with_slope_from(r: f64, gas: Gas, root: Option<f64>) -> (f64, f64) {
    let k = gas.k;
    let c = psi_constants(gas);
    if r <= c.r_c {
        (c.choked, 0.0)
    } else if r <= 1.0 - PSI_DELTA {
        let s = root.unwrap_or_else(|| r.powf(1.0 / k));
        let (value, a, b) = subsonic_from_root(r, s, k);
        let slope = k / (k - 1.0) * (2.0 / k * a - (k + 1.0) / k * b) / (r * value);
        (value, slope)
    } else if r < 1.0 {
        (c.edge * (1.0 - r) / PSI_DELTA, -c.edge / PSI_DELTA)
    } else {
        (0.0, 0.0)
    }
}

/// The constant values of Ψ for one gas (§1.6): critical ratio r_c, choked value
/// √(k (2/(k+1))^((k+1)/(k−1))) and subsonic value at 1 − δ.
#[derive(Debug, Clone, Copy)]
struct PsiConstants {
    r_c: f64,
    choked: f64,
    edge: f64,
}

impl PsiConstants {
    fn of(gas: Gas) -> PsiConstants {
        let k = gas.k;
        PsiConstants {
            r_c: gas.critical_ratio(),
            choked: (k * (2.0 / (k + 1.0)).powf((k + 1.0) / (k - 1.0))).sqrt(),
            edge: subsonic_psi(1.0 - PSI_DELTA, k),
        }
    }
}

/// [`PsiConstants`] of `gas`, computed once for the heat-capacity ratios of [`AIR`] and
/// [`EXHAUST`] (they depend on k alone; the same `powf` calls, so the same values as computing
/// them each time).
fn psi_constants(gas: Gas) -> PsiConstants {
    static AIR_PSI: OnceLock<PsiConstants> = OnceLock::new();
    static EXHAUST_PSI: OnceLock<PsiConstants> = OnceLock::new();
    if gas.k == AIR.k {
        *AIR_PSI.get_or_init(|| PsiConstants::of(AIR))
    } else if gas.k == EXHAUST.k {
        *EXHAUST_PSI.get_or_init(|| PsiConstants::of(EXHAUST))
    } else {
        PsiConstants::of(gas)
    }
}

fn subsonic_psi(r: f64, k: f64) -> f64 {
    subsonic_from_root(r, r.powf(1.0 / k), k).0
}

/// The subsonic branch from its one power s = r^(1/k): (Ψ, r^(2/k), r^((k+1)/k)) with the two
/// powers as s² and r s. One `powf` instead of two (most of an orifice flow's cost); each power
/// is within a few units in the last place of the directly computed one.
#[inline]
fn subsonic_from_root(r: f64, s: f64, k: f64) -> (f64, f64, f64) {
    let (a, b) = (s * s, r * s);
    ((2.0 * k / (k - 1.0) * (a - b)).sqrt(), a, b)
}

/// Ψ(r, k), bit-identical to [`psi`], with the power r^(1/k) when its subsonic branch computed
/// it (`None` on the other branches). A caller that also needs r^((k−1)/k) = r/r^(1/k) — the
/// turbine's expansion (P16) at the nozzle's own pressure ratio — takes it from there instead
/// of computing a second power.
pub fn psi_with_root(r: f64, gas: Gas) -> (f64, Option<f64>) {
    let c = psi_constants(gas);
    if r > c.r_c && r <= 1.0 - PSI_DELTA {
        let s = r.powf(1.0 / gas.k);
        (subsonic_from_root(r, s, gas.k).0, Some(s))
    } else {
        (psi(r, gas), None)
    }
}

/// Mass flow through an orifice of effective area `mu_a` \[m²\] (P12, §1.6) [kg/s]:
/// G = μA P_in/√(R T_in) Ψ(P_out/P_in). Reverse flow (P_out > P_in) uses the same T_in and gas and
/// returns a negative value. Non-positive pressures give zero flow.
pub fn orifice_flow(mu_a: f64, p_in: f64, t_in: f64, p_out: f64, gas: Gas) -> f64 {
    if p_in <= 0.0 || p_out <= 0.0 || t_in <= 0.0 {
        return 0.0;
    }
    let root_rt = (gas.r * t_in).sqrt();
    if p_out <= p_in {
        mu_a * p_in / root_rt * psi(p_out / p_in, gas)
    } else {
        -mu_a * p_out / root_rt * psi(p_in / p_out, gas)
    }
}

/// [`orifice_flow`] (the same value) with the power (P_out/P_in)^(1/k) of the flow function's
/// subsonic branch in forward flow ([`psi_with_root`]); `None` on the other branches and in
/// reverse flow.
#[inline]
pub fn orifice_flow_with_root(
    mu_a: f64,
    p_in: f64,
    t_in: f64,
    p_out: f64,
    gas: Gas,
) -> (f64, Option<f64>) {
    if p_in <= 0.0 || p_out <= 0.0 || t_in <= 0.0 || p_out > p_in {
        return (orifice_flow(mu_a, p_in, t_in, p_out, gas), None);
    }
    let (psi, root) = psi_with_root(p_out / p_in, gas);
    (mu_a * p_in / (gas.r * t_in).sqrt() * psi, root)
}

/// Partial derivatives [∂G/∂P_in, ∂G/∂T_in, ∂G/∂P_out] of [`orifice_flow`] (P12, §1.6), branch
/// by branch: forward flow ∂G/∂P_in = μA/√(R T_in) (Ψ − r Ψ'), ∂G/∂P_out = μA/√(R T_in) Ψ',
/// mirrored for reverse flow; ∂G/∂T_in = −G/(2 T_in). Zero where the flow is clamped to zero.
/// `root` is the power (P_out/P_in)^(1/k) that [`orifice_flow_with_root`] returned at the same
/// arguments, if the caller holds it: the same derivatives without computing that power again
/// (`None` computes it where the branch needs it).
pub fn orifice_flow_gradient(
    mu_a: f64,
    (p_in, t_in, p_out): (f64, f64, f64),
    gas: Gas,
    root: Option<f64>,
) -> [f64; 3] {
    if p_in <= 0.0 || p_out <= 0.0 || t_in <= 0.0 {
        return [0.0; 3];
    }
    let c = mu_a / (gas.r * t_in).sqrt();
    if p_out <= p_in {
        let r = p_out / p_in;
        let (psi, slope) = psi_with_slope_from(r, gas, root);
        [
            c * (psi - r * slope),
            -0.5 * c * p_in * psi / t_in,
            c * slope,
        ]
    } else {
        let r = p_in / p_out;
        let (psi, slope) = psi_with_slope(r, gas);
        [
            -c * slope,
            0.5 * c * p_out * psi / t_in,
            -c * (psi - r * slope),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// MODEL.md §5.1 table, given to 10 decimal places: tolerance 1e-10 absolute (one unit of
    /// the last printed digit).
    #[test]
    fn psi_table() {
        let rows = [
            (0.5, 0.6847314564, 0.6743926309),
            (0.6, 0.6769152529, 0.6686087371),
            (0.8, 0.5606610192, 0.5576580674),
            (0.9, 0.4225808638, 0.4215125399),
            (0.95, 0.3076411004, 0.3072625262),
            (0.99, 0.1406617026, 0.1406277909),
            (0.9995, 0.0223486976, 0.0223481613),
        ];
        for (r, air, exh) in rows {
            assert!(
                (psi(r, AIR) - air).abs() < 1e-10,
                "air r={r}: {}",
                psi(r, AIR)
            );
            assert!((psi(r, EXHAUST) - exh).abs() < 1e-10, "exh r={r}");
        }
        assert!(rel(AIR.critical_ratio(), 0.528282) < 1e-6);
        // MODEL.md §1.6 prints 0.539949 for k = 1.34; (2/2.34)^(1.34/0.34) = 0.5386014 (hand
        // computed), and the §5.1 Ψ table for k = 1.34 is consistent with the latter.
        assert!(rel(EXHAUST.critical_ratio(), 0.5386014) < 1e-6);
        assert!(rel(AIR.cp(), 1004.675) < 1e-12);
        assert!(rel(EXHAUST.cp(), 1131.1176) < 1e-7);
    }

    /// The one-power form of the subsonic branch: r^(2/k) and r^((k+1)/k) from s = r^(1/k) are
    /// within 4e-16 relative of the directly computed powers; [`psi_with_root`] gives Ψ bit for
    /// bit and that s on the subsonic branch only.
    #[test]
    fn subsonic_branch_from_one_power() {
        for gas in [AIR, EXHAUST] {
            let k = gas.k;
            for r in [0.55, 0.6, 0.75, 0.9, 0.99, 0.998] {
                let (_, a, b) = subsonic_from_root(r, r.powf(1.0 / k), k);
                assert!(rel(a, r.powf(2.0 / k)) <= 4e-16 && rel(b, r.powf((k + 1.0) / k)) <= 4e-16);
            }
            for r in [0.3, 0.6, 0.9, 0.9995, 1.0] {
                let (value, root) = psi_with_root(r, gas);
                assert_eq!(value, psi(r, gas));
                let subsonic = r > gas.critical_ratio() && r <= 1.0 - PSI_DELTA;
                assert_eq!(root, subsonic.then(|| r.powf(1.0 / k)));
            }
        }
    }

    /// Ψ is continuous at both branch points (the stiff solvers rely on it).
    #[test]
    fn psi_continuous() {
        for gas in [AIR, EXHAUST] {
            let rc = gas.critical_ratio();
            assert!((psi(rc - 1e-12, gas) - psi(rc + 1e-12, gas)).abs() < 1e-9);
            let b = 1.0 - PSI_DELTA;
            assert!((psi(b - 1e-12, gas) - psi(b + 1e-12, gas)).abs() < 1e-9);
            assert_eq!(psi(1.0, gas), 0.0);
        }
    }

    /// The slope of Ψ and the orifice gradient match central differences on every branch.
    #[test]
    fn psi_slope_and_orifice_gradient_match_differences() {
        for gas in [AIR, EXHAUST] {
            for r in [0.3, 0.6, 0.75, 0.9, 0.99, 0.9985, 0.9995, 1.2] {
                let h = 1e-7;
                let fd = (psi(r + h, gas) - psi(r - h, gas)) / (2.0 * h);
                let (value, slope) = psi_with_slope(r, gas);
                assert_eq!(value, psi(r, gas));
                assert!(
                    (slope - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "r {r}: {slope} {fd}"
                );
            }
            for (p_in, t_in, p_out) in [(3e5, 318.0, 2.7e5), (3e5, 600.0, 1e5), (2.7e5, 318.0, 3e5)]
            {
                let x = [p_in, t_in, p_out];
                let grad = orifice_flow_gradient(0.01, (p_in, t_in, p_out), gas, None);
                // With the power the flow returned: the same derivatives, bit for bit.
                let (_, root) = orifice_flow_with_root(0.01, p_in, t_in, p_out, gas);
                let from_root = orifice_flow_gradient(0.01, (p_in, t_in, p_out), gas, root);
                assert_eq!(from_root, grad, "{p_in} {t_in} {p_out}");
                for i in 0..3 {
                    let h = 1e-6 * x[i];
                    let (mut up, mut dn) = (x, x);
                    up[i] += h;
                    dn[i] -= h;
                    let f = |y: [f64; 3]| orifice_flow(0.01, y[0], y[1], y[2], gas);
                    let fd = (f(up) - f(dn)) / (2.0 * h);
                    assert!(
                        (grad[i] - fd).abs() < 1e-6 * fd.abs().max(1e-9),
                        "{i}: {x:?}"
                    );
                }
            }
        }
    }

    /// MODEL.md §5.1 orifice mass flows (7 significant digits → 1e-6 relative).
    #[test]
    fn orifice_flows() {
        assert!(rel(orifice_flow(0.01, 3.0e5, 318.15, 2.7e5, AIR), 4.195042) < 1e-6);
        assert!(rel(orifice_flow(0.01, 3.0e5, 318.15, 1.0e5, AIR), 6.797462) < 1e-6);
        assert!(
            rel(
                orifice_flow(0.0284, 3.3e5, 640.0, 101325.0, EXHAUST),
                14.74736
            ) < 1e-6
        );
        assert!(
            rel(
                orifice_flow(0.0284, 1.5e5, 600.0, 101325.0, EXHAUST),
                6.619960
            ) < 1e-6
        );
        // Reverse flow is the mirror image.
        let fwd = orifice_flow(0.01, 3.0e5, 318.15, 2.7e5, AIR);
        assert!((orifice_flow(0.01, 2.7e5, 318.15, 3.0e5, AIR) + fwd).abs() < 1e-12);
    }
}
