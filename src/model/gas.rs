//! Ideal-gas properties and the compressible orifice / nozzle flow (P12), MODEL.md §0.3 and §1.6.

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
    let k = gas.k;
    if r <= gas.critical_ratio() {
        (k * (2.0 / (k + 1.0)).powf((k + 1.0) / (k - 1.0))).sqrt()
    } else if r <= 1.0 - PSI_DELTA {
        subsonic_psi(r, k)
    } else if r < 1.0 {
        subsonic_psi(1.0 - PSI_DELTA, k) * (1.0 - r) / PSI_DELTA
    } else {
        0.0
    }
}

fn subsonic_psi(r: f64, k: f64) -> f64 {
    (2.0 * k / (k - 1.0) * (r.powf(2.0 / k) - r.powf((k + 1.0) / k))).sqrt()
}

/// Mass flow through an orifice of effective area `mu_a` [m²] (P12, §1.6) [kg/s]:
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
