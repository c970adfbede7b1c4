//! ALS air pipe: isothermal, inertia-free compressible flow (P23) discretised by the method of lines
//! on a staggered grid (P24 fixed, MODEL.md §1.8.3–§1.8.5).
//!
//! Nodes i = 1..N carry pressures, segments j = 1..N−1 between them carry mass flows. The steady
//! state of the same segment equation telescopes to the closed form of §1.8.5, so the steady solver
//! and the integrator share [`segment_friction_drop`].

use std::f64::consts::PI;

use crate::model::friction::{friction_product, Wall};
use crate::model::gas::{AIR, MU_AIR};
use crate::model::injector::last_node_pressure;
use crate::params::AirDistribution;

/// Flow area A = π d_p²/4 \[m²\].
pub fn flow_area(air: &AirDistribution) -> f64 {
    PI * air.diameter * air.diameter / 4.0
}

/// Segment length Δx = L_p/(N − 1) \[m\] (§1.8.4).
pub fn segment_length(air: &AirDistribution) -> f64 {
    air.length / (air.nodes as f64 - 1.0)
}

/// Friction term of the segment momentum balance, f Q|Q| R_a T_s/(2 d_p A) [Pa kg/s²·m⁻¹·Pa]: the
/// momentum rate is (A/Δx)(P_j − P_{j+1}) − this/P̄_j (§1.8.4). Multiplied by 2Δx/A it is the
/// drop of P² over one segment at steady state (§1.8.5). `wall` is the pipe's ([`pipe_wall`]).
pub fn segment_friction_drop(air: &AirDistribution, wall: &Wall, t_s: f64, q: f64) -> f64 {
    let a = flow_area(air);
    friction_product(q, air.diameter, wall, MU_AIR) * AIR.r * t_s / (2.0 * air.diameter * a)
}

/// The pipe's wall for its friction factor, ε/d of the air distribution (§1.8.6).
pub fn pipe_wall(air: &AirDistribution) -> Wall {
    Wall::of_pipe(air.roughness, air.diameter)
}

/// Steady inlet pressure P_1 from the outlet node pressure P_N at steady mass flow G (§1.8.5):
/// P_1² − P_N² = f L_p R_a T_s G²/(d_p A²), exact for any N and for the continuous PDE. Without
/// flow there is no friction drop, P_1 = P_N, and the wall's friction constants are not needed.
pub fn steady_inlet_pressure(air: &AirDistribution, t_s: f64, p_n: f64, g: f64) -> f64 {
    if g == 0.0 {
        return p_n.abs();
    }
    let a = flow_area(air);
    let drop_sq = 2.0 * air.length / a * segment_friction_drop(air, &pipe_wall(air), t_s, g);
    (p_n * p_n + drop_sq).max(0.0).sqrt()
}

/// Mean air velocity at the outlet end u = G R_a T_s/(P_N A) [m/s] (§4.1 `u_pipe_max`).
pub fn outlet_velocity(air: &AirDistribution, t_s: f64, p_n: f64, g: f64) -> f64 {
    g * AIR.r * t_s / (p_n * flow_area(air))
}

/// Method-of-lines rates of the pipe (P24 staggered, §1.8.4).
///
/// `y` = [P_1..P_{N−1} \[Pa\], Q_1..Q_{N−1} [kg/s]] (the §1.11 layout, length 2(N − 1)); `g_bp` is
/// the valve flow into node 1 and `p_out` the hydrostatic back pressure. The last node P_N is
/// algebraic, P_out + ΔP_inj(Q_{N−1}). Writes the rates into `dy` in the same layout.
pub fn mol_rates(
    air: &AirDistribution,
    t_s: f64,
    p_out: f64,
    g_bp: f64,
    y: &[f64],
    dy: &mut [f64],
) {
    let m = air.nodes - 1;
    debug_assert!(y.len() == 2 * m && dy.len() == 2 * m);
    let (p, q) = y.split_at(m);
    let (dp, dq) = dy.split_at_mut(m);
    let a = flow_area(air);
    let dx = segment_length(air);
    let cap = AIR.r * t_s / a;
    let wall = pipe_wall(air);
    dp[0] = cap / (0.5 * dx) * (g_bp - q[0]);
    for i in 1..m {
        dp[i] = cap / dx * (q[i - 1] - q[i]);
    }
    let p_n = last_node_pressure(air, p_out, t_s, q[m - 1]);
    for j in 0..m {
        let p_next = if j + 1 < m { p[j + 1] } else { p_n };
        let p_mean = 0.5 * (p[j] + p_next);
        dq[j] = a / dx * (p[j] - p_next) - segment_friction_drop(air, &wall, t_s, q[j]) / p_mean;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::friction::{darcy_friction, reynolds};
    use crate::model::injector::injector_drop;

    use crate::model::fixtures::reference_air as air;

    /// MODEL.md §5.3 closed form (9 significant digits; 1e-8 relative).
    #[test]
    fn closed_form_reference() {
        let a = air();
        let t_s = 318.15;
        let g = 0.2 * 14.44;
        let p_out: f64 = 101325.0 + 1025.0 * 9.80665 * 13.0;
        let re = reynolds(g, a.diameter, MU_AIR);
        assert!((re / 6.35080e5 - 1.0).abs() < 1e-5);
        let f = darcy_friction(re, &pipe_wall(&a));
        assert!((f / 0.01479626 - 1.0).abs() < 1e-6);
        assert!((p_out - 231998.61).abs() < 0.01);
        assert!((injector_drop(&a, p_out, t_s, g) - 7296.02).abs() < 0.01);
        let p_n = last_node_pressure(&a, p_out, t_s, g);
        let p_1 = steady_inlet_pressure(&a, t_s, p_n, g);
        assert!((p_1 / 241795.227 - 1.0).abs() < 1e-8, "{p_1}");
    }

    /// The closed form is a steady state of the MOL rates: with Q_j = G and the telescoped node
    /// pressures every rate vanishes (to rounding of the pressures, 1e-9 relative).
    #[test]
    fn mol_steady_state_is_closed_form() {
        for nodes in [3, 7, 20] {
            let a = AirDistribution { nodes, ..air() };
            let t_s = 318.15;
            let g = 2.888;
            let p_out = 231998.61;
            let p_n = last_node_pressure(&a, p_out, t_s, g);
            let m = nodes - 1;
            let drop_seg = 2.0 * segment_length(&a) / flow_area(&a)
                * segment_friction_drop(&a, &pipe_wall(&a), t_s, g);
            let p: Vec<f64> = (0..m)
                .map(|i| (p_n * p_n + drop_seg * (m - i) as f64).sqrt())
                .collect();
            assert!((p[0] / steady_inlet_pressure(&a, t_s, p_n, g) - 1.0).abs() < 1e-12);
            let y: Vec<f64> = p.iter().copied().chain(std::iter::repeat_n(g, m)).collect();
            let mut dy = vec![0.0; 2 * m];
            mol_rates(&a, t_s, p_out, g, &y, &mut dy);
            for v in &dy[..m] {
                assert!(v.abs() < 1e-6);
            }
            let scale = flow_area(&a) / segment_length(&a) * p_n;
            for v in &dy[m..] {
                assert!(v.abs() < 1e-9 * scale, "{v}");
            }
        }
    }
}
