//! Bypass (ALS) valve between the scavenge receiver and the pipe (P21, MODEL.md §1.8.1):
//! a butterfly valve whose nominal bore is the pipe diameter.

use std::f64::consts::PI;

use crate::model::gas::{orifice_flow, psi, AIR};
use crate::params::AirDistribution;

/// Nominal valve area A_vn = π d_p²/4 \[m²\] (§1.8.1).
pub fn nominal_area(air: &AirDistribution) -> f64 {
    PI * air.diameter * air.diameter / 4.0
}

/// Discharge coefficient μ_v(r) = μ_v0 + μ_v1 (1 − r), r = min/max pressure ratio (§1.8.1).
pub fn discharge_coefficient(air: &AirDistribution, r: f64) -> f64 {
    air.mu_v0 + air.mu_v1 * (1.0 - r)
}

/// Geometric opening of the butterfly A_v(u) = A_vn (1 − cos(π u/2)), u ∈ [0, 1] (§1.8.1).
pub fn open_area(air: &AirDistribution, u: f64) -> f64 {
    nominal_area(air) * (1.0 - (0.5 * PI * u.clamp(0.0, 1.0)).cos())
}

/// Valve mass flow G_bp from the receiver (P_s, T_s) to the first pipe node P_1 at opening u
/// (P21) [kg/s]; negative for reverse flow.
pub fn valve_flow(air: &AirDistribution, t_s: f64, u: f64, p_s: f64, p_1: f64) -> f64 {
    let r = p_s.min(p_1) / p_s.max(p_1);
    let mu_a = discharge_coefficient(air, r) * open_area(air, u);
    orifice_flow(mu_a, p_s, t_s, p_1, AIR)
}

/// Why a steady valve opening does not exist (§1.12 step 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ValveLimit {
    /// The pipe needs at least the receiver pressure: no forward flow is possible.
    NoPressureMargin,
    /// Even fully open the valve cannot pass the flow; the value is the required opening area
    /// relative to the nominal area (> 1).
    TooSmall(f64),
}

/// Opening u_v ∈ [0, 1] that passes `g` [kg/s] from P_s to P_bp (§1.12 step 3):
/// A_req = G/(μ_v(r) P_s/√(R_a T_s) Ψ(r)), u_v = (2/π) arccos(1 − A_req/A_vn).
pub fn required_opening(
    air: &AirDistribution,
    t_s: f64,
    g: f64,
    p_s: f64,
    p_bp: f64,
) -> Result<f64, ValveLimit> {
    if g <= 0.0 {
        return Ok(0.0);
    }
    if p_bp >= p_s {
        return Err(ValveLimit::NoPressureMargin);
    }
    let r = p_bp / p_s;
    let per_area = discharge_coefficient(air, r) * p_s / (AIR.r * t_s).sqrt() * psi(r, AIR);
    let ratio = g / per_area / nominal_area(air);
    if ratio > 1.0 {
        return Err(ValveLimit::TooSmall(ratio));
    }
    Ok(2.0 / PI * (1.0 - ratio).acos())
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::model::fixtures::reference_air as air;

    /// MODEL.md §5.1 valve cases (7 significant digits → 1e-6 relative).
    #[test]
    fn valve_flows() {
        let a = air();
        let t_s = 318.15;
        assert!((discharge_coefficient(&a, 2.42 / 2.6) - 0.6638462).abs() < 1e-7);
        for (u, g) in [(0.25, 1.100297), (0.5, 4.233678), (1.0, 14.45468)] {
            let got = valve_flow(&a, t_s, u, 2.6e5, 2.42e5);
            assert!(((got - g) / g).abs() < 1e-6, "u {u}: {got}");
        }
    }

    /// The steady opening inverts the valve law.
    #[test]
    fn opening_inverts_flow() {
        let a = air();
        for u in [0.1, 0.37, 0.8, 1.0] {
            let g = valve_flow(&a, 318.15, u, 2.6e5, 2.42e5);
            let back = required_opening(&a, 318.15, g, 2.6e5, 2.42e5).unwrap();
            assert!((back - u).abs() < 1e-9, "{u} -> {back}");
        }
        assert_eq!(
            required_opening(&a, 318.15, 1.0, 2.4e5, 2.42e5),
            Err(ValveLimit::NoPressureMargin)
        );
        assert!(matches!(
            required_opening(&a, 318.15, 20.0, 2.6e5, 2.42e5),
            Err(ValveLimit::TooSmall(r)) if r > 1.0
        ));
    }
}
