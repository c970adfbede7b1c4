//! ALS outlet: hydrostatic back pressure at the injectors and the injector pressure drop
//! (P22 with the injector closure of MODEL.md §1.8.2).

use crate::model::gas::AIR;
use crate::params::{AirDistribution, Environment, LoadingCondition};

/// Hydrostatic pressure at the injectors P_out = P_a + ρ_w g T \[Pa\] (P22), even keel at draft T.
pub fn outlet_pressure(env: &Environment, cond: &LoadingCondition) -> f64 {
    env.p_a + env.rho_w * env.g * cond.draft
}

/// Injector pressure drop ΔP_inj(G) = G|G|/(2 ρ_o (C_dA)_inj²), ρ_o = P_out/(R_a T_s) \[Pa\]
/// (§1.8.2).
pub fn injector_drop(air: &AirDistribution, p_out: f64, t_s: f64, g_inj: f64) -> f64 {
    let rho_o = p_out / (AIR.r * t_s);
    g_inj * g_inj.abs() / (2.0 * rho_o * air.cda_inj * air.cda_inj)
}

/// Pressure at the last pipe node P_N = P_out + ΔP_inj(G_inj) \[Pa\] (§1.8.2, §1.8.4).
pub fn last_node_pressure(air: &AirDistribution, p_out: f64, t_s: f64, g_inj: f64) -> f64 {
    p_out + injector_drop(air, p_out, t_s, g_inj)
}
