//! The margin of a steady point to each of its §4.3 limits, as a fraction of the limit: how far
//! the point may move before the limit binds (MODEL.md §7.4: "the margin of each binding limit
//! at each bin that runs the ALS"). A margin ≥ 0 is the limit's check of
//! [`super::check_feasibility`] (same quantities, same limits); a negative one is broken.

use super::{Limit, SteadyPoint};
use crate::model::engine::mcr_torque;
use crate::params::Plant;

/// The steady limits with a margin, in §4.3 order: the bleed limit (β = β_lim under the reference
/// policy, a design variable, not a physical limit), the sign of the assist power and the solver's
/// convergence have none.
pub const WITH_MARGIN: [Limit; 12] = [
    Limit::AfrMin,
    Limit::TExhMax,
    Limit::ScavengeDeficit,
    Limit::TorqueLimit,
    Limit::PowerLimit,
    Limit::Overspeed,
    Limit::ValvePressure,
    Limit::ValveOpening,
    Limit::PipeVelocity,
    Limit::AssistRating,
    Limit::FuelRack,
    Limit::Underspeed,
];

/// The margin of `p` (solved on `plant`) to `limit`, as a fraction of the limit value:
/// * afr_min (AFR − AFR_min)/AFR_min; t_exh_max (T_exh,max − T_exh)/T_exh,max;
/// * scavenge_deficit (ΔP_s,max − (P_ref − P_s))/ΔP_s,max;
/// * torque_limit (Q_lim − Q_e)/Q_lim with Q_lim = Q_MCR min(1, n/n_MCR); power_limit
///   (P_MCR − P_B)/P_MCR; overspeed (n_max − n)/n_max; underspeed (n − n_min)/n_min;
/// * valve_pressure (P_s − P_bp)/P_s (the valve must pass the air into the pipe); valve_opening
///   1 − u_v; pipe_velocity (u_max − u_pipe,max)/u_max; assist_rating (W_as,max − W_as)/W_as,max;
///   fuel_rack (F_max − F_p)/F_max.
///
/// `None` for a limit without a margin ([`WITH_MARGIN`]), a point without air (valve limits) or
/// a limit of value zero (no assist rating).
pub fn margin(p: &SteadyPoint, plant: &Plant, limit: Limit) -> Option<f64> {
    let lim = &plant.limits;
    let e = &plant.engine;
    let c = &plant.controllers;
    let frac = |limit_value: f64, slack: f64| (limit_value > 0.0).then(|| slack / limit_value);
    let air = p.G_als > 0.0;
    match limit {
        Limit::AfrMin => frac(lim.afr_min, p.AFR - lim.afr_min),
        Limit::TExhMax => frac(lim.t_exh_max, lim.t_exh_max - p.T_exh),
        Limit::ScavengeDeficit => frac(lim.dps_max, lim.dps_max - (p.P_ref - p.P_s)),
        Limit::TorqueLimit => {
            let q = mcr_torque(e) * (p.n_e / e.n_mcr).min(1.0);
            frac(q, q - p.Q_e)
        }
        Limit::PowerLimit => frac(e.p_mcr, e.p_mcr - p.P_B),
        Limit::Overspeed => frac(c.n_max, c.n_max - p.n_e),
        Limit::Underspeed => frac(c.n_min, p.n_e - c.n_min),
        Limit::ValvePressure if air => frac(p.P_s, p.P_s - p.P_bp),
        Limit::ValveOpening if air => p.u_v.map(|u| 1.0 - u),
        Limit::PipeVelocity if air => frac(lim.u_pipe_max, lim.u_pipe_max - p.u_pipe_max),
        Limit::AssistRating => frac(plant.assist.w_as_max, plant.assist.w_as_max - p.W_as),
        Limit::FuelRack => frac(e.f_max, e.f_max - p.F_p),
        Limit::ValvePressure
        | Limit::ValveOpening
        | Limit::PipeVelocity
        | Limit::BleedLimit
        | Limit::AssistNegative
        | Limit::Converged
        | Limit::AdvanceRatio
        | Limit::BlowerPressureRatio => None,
    }
}

/// Every margin of `p` ([`WITH_MARGIN`] order), `None` where the limit has none.
pub fn margins(p: &SteadyPoint, plant: &Plant) -> [Option<f64>; 12] {
    WITH_MARGIN.map(|l| margin(p, plant, l))
}
