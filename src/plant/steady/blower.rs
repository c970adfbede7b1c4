//! Steady point with the dedicated electric blower (MODEL.md §7.2): the engine balance of §1.12
//! with no air bled from the receiver (G_bp = 0) and the blower's delivered flow entering the sea
//! (the hull sees G_inj = G); the air side is the blower's duty, which does not depend on the
//! engine. The residuals are the plant's rates set to zero, as for the bleed: only the two flows
//! the core receives differ.

use serde::Serialize;

use super::limit::Limit;
use super::point::{non_finite_fields, record};
use super::{
    check_feasibility, net_saving, solve_engine_flows, solve_point, Evaluation, Mode, PointRequest,
    SteadyError, SteadyPoint,
};
use crate::model::assist::AssistLaw;
use crate::model::blower::{delivered, BlowerDuty};
use crate::plant::Ship;

/// The §4.3 limits that apply to a blower point (§7.2): the engine's items 1, 2, 4, 5, 10 and 11,
/// the pipe velocity (item 7) and the blower's pressure ratio. The scavenge deficit (item 3), the
/// valve (item 6), the bleed limit (item 8) and the assist (item 9) do not apply: no air leaves
/// the receiver, and a lower P_s is only the lower load.
pub const BLOWER_LIMITS: [Limit; 11] = [
    Limit::AfrMin,
    Limit::TExhMax,
    Limit::TorqueLimit,
    Limit::PowerLimit,
    Limit::Overspeed,
    Limit::PipeVelocity,
    Limit::Converged,
    Limit::AdvanceRatio,
    Limit::FuelRack,
    Limit::Underspeed,
    Limit::BlowerPressureRatio,
];

/// A steady point with the blower supplying the ALS air (§7.2): the §4.1 record of the engine at
/// the reduced resistance, with `G_als` the delivered blower flow, `P_bp` the blower outlet
/// (first pipe node) pressure, `u_v` null (there is no valve), `W_el`, `G_gen` and `FOC_total`
/// those of the blower's motor and gensets, and `net_saving` against the β = 0 baseline; plus the
/// blower's own fields. Serialised flat, with the §4.1 names and `P_bl`, `W_bl`,
/// `blower_saturated`.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BlowerPoint {
    /// The engine-side record (§4.1 names).
    #[serde(flatten)]
    pub point: SteadyPoint,
    /// Always "blower".
    pub air_supply: &'static str,
    /// Flow set point β_bl, fraction of G_nom [-].
    pub beta_bl: f64,
    /// Flow set point β_bl G_nom [kg/s].
    pub G_set: f64,
    /// Blower outlet pressure P_bl \[Pa\].
    pub P_bl: f64,
    /// Blower pressure ratio P_bl/P_a [-].
    pub pressure_ratio: f64,
    /// Blower shaft power W_bl \[W\].
    pub W_bl: f64,
    /// The rating binds: the blower delivers the largest G with W_bl(G) = W_bl,max < the set
    /// point (still feasible).
    pub blower_saturated: bool,
}

/// A baseline (β = 0) point and the blower point at the same speed referred to it.
#[derive(Debug, Clone, PartialEq)]
pub struct BlowerPair {
    /// β = 0 point at the same ship speed (mode V) or engine speed (mode N).
    pub baseline: SteadyPoint,
    /// The blower point, `net_saving` filled in.
    pub point: BlowerPoint,
}

/// Solves the blower point at flow set point `beta_bl` (fraction of G_nom) in the speed mode of
/// `baseline`, the β = 0 point at the same condition and speed (MODEL.md §7.2): the blower
/// delivers the set point or, when its rating binds, the largest flow its rating drives; the
/// engine is solved at the resistance that flow leaves, warm-started from the baseline. A blower
/// that delivers no air (zero set point or zero rating) gives the baseline itself, bit for bit.
pub fn solve_blower_point(
    ship: &Ship,
    mode: Mode,
    beta_bl: f64,
    baseline: &SteadyPoint,
) -> Result<BlowerPoint, SteadyError> {
    let pl = ship.plant;
    if !(beta_bl.is_finite() && beta_bl >= 0.0) {
        return Err(SteadyError::Input(format!(
            "blower flow fraction {beta_bl} (allowed: ≥ 0)"
        )));
    }
    let g_set = beta_bl * pl.engine.g_nom;
    let (duty, saturated) = delivered(&pl.blower, &pl.air, &pl.env, ship.p_out, g_set);
    let req = PointRequest {
        mode,
        beta: 0.0,
        law: AssistLaw::None,
    };
    let mut point = if duty.g > 0.0 {
        let mut slots = [Evaluation::default(); 2];
        let sol = solve_engine_flows(
            ship,
            mode,
            (0.0, duty.g),
            AssistLaw::None,
            f64::NAN,
            Some(&baseline.engine_state),
            &mut slots,
        )?;
        let Some(root) = sol.root.map(|k| &slots[k]) else {
            return Err(SteadyError::NotConverged(
                "the engine solve with the blower's flow kept no core signals".into(),
            ));
        };
        let mut p = record(
            ship,
            &req,
            AssistLaw::None,
            0.0,
            &root.state,
            &sol.x,
            &root.sig,
            f64::NAN,
        );
        p.iterations = sol.iterations;
        p
    } else {
        baseline.clone()
    };
    with_blower(ship, &mut point, &duty);
    point.P_ref = baseline.P_s;
    point.net_saving = if duty.g > 0.0 {
        net_saving(baseline, &point)
    } else {
        0.0
    };
    let bad = non_finite_fields(&point);
    if !bad.is_empty() {
        return Err(SteadyError::NonFinite(format!(
            "{} at {} blower point β_bl = {beta_bl}",
            bad.join(", "),
            mode.label()
        )));
    }
    let ratio = duty.p_bl / pl.env.p_a;
    check_feasibility(ship, &mut point);
    point.violated.retain(|l| BLOWER_LIMITS.contains(l));
    if ratio > pl.blower.pi_max {
        point.violated.push(Limit::BlowerPressureRatio);
    }
    point.feasible = point.violated.is_empty();
    Ok(BlowerPoint {
        point,
        air_supply: "blower",
        beta_bl,
        G_set: g_set,
        P_bl: duty.p_bl,
        pressure_ratio: ratio,
        W_bl: duty.w_bl,
        blower_saturated: saturated,
    })
}

/// The air side of the §4.1 record for the blower's `duty`: G_als = G, the pipe's outlet node and
/// the blower outlet as P_N and P_bp, no valve, the outlet velocity at T_a, and the blower
/// motor's electrical power and genset fuel in place of the assist's.
fn with_blower(ship: &Ship, p: &mut SteadyPoint, duty: &BlowerDuty) {
    let pl = ship.plant;
    p.G_als = duty.g;
    p.P_N = duty.p_n;
    p.P_bp = duty.p_bl;
    p.u_v = None;
    p.u_pipe_max = duty.u_pipe;
    p.W_el = duty.w_el;
    p.G_gen = pl.assist.sfoc_gen * duty.w_el;
    p.FOC_total = p.G_f + p.G_gen;
}

/// Solves the β = 0 baseline and the blower point at flow set point `beta_bl` (§7.2, §4.2).
pub fn solve_blower_pair(ship: &Ship, mode: Mode, beta_bl: f64) -> Result<BlowerPair, SteadyError> {
    let base_req = PointRequest {
        mode,
        beta: 0.0,
        law: AssistLaw::None,
    };
    let baseline = solve_point(ship, &base_req, None, None)?;
    let point = solve_blower_point(ship, mode, beta_bl, &baseline)?;
    Ok(BlowerPair { baseline, point })
}
