//! The §4.3 feasibility checks of a steady point and the model's validity range.

use super::limit::Limit;
use super::point::{PointStatus, SteadyPoint};
use crate::plant::Ship;

impl SteadyPoint {
    /// The §4.3 envelope limits (items 4, 5, 10, 11: [`Limit::ENVELOPE`]) this point breaks; for
    /// a β = 0 baseline a non-empty list means the bin is outside the engine envelope.
    pub fn envelope_violations(&self) -> Vec<Limit> {
        self.violated
            .iter()
            .filter(|v| Limit::ENVELOPE.contains(v))
            .copied()
            .collect()
    }
}

/// Evaluates the §4.3 constraints (every [`Limit`] but the blower's, which
/// `solve_blower_point` checks) and fills `feasible`, `violated` and, when the point leaves the
/// model's validity range, `status`.
pub fn check_feasibility(ship: &Ship, p: &mut SteadyPoint) {
    let pl = ship.plant;
    let e = &pl.engine;
    let lim = &pl.limits;
    let q_limit = ship.q_mcr * (p.n_e / e.n_mcr).min(1.0);
    let valve_pressure_ok = p.G_als <= 0.0 || p.P_bp < p.P_s;
    let checks: [(Limit, bool); 16] = [
        (Limit::AfrMin, p.AFR >= lim.afr_min),
        (Limit::TExhMax, p.T_exh <= lim.t_exh_max),
        (Limit::ScavengeDeficit, p.P_s >= p.P_ref - lim.dps_max),
        (Limit::TorqueLimit, p.Q_e <= q_limit * (1.0 + 1e-12)),
        (Limit::PowerLimit, p.P_B <= e.p_mcr * (1.0 + 1e-12)),
        (Limit::Overspeed, p.n_e <= pl.controllers.n_max),
        (Limit::ValvePressure, valve_pressure_ok),
        (
            Limit::ValveOpening,
            p.G_als <= 0.0 || p.u_v.is_some_and(|u| u <= 1.0),
        ),
        (Limit::PipeVelocity, p.u_pipe_max <= lim.u_pipe_max),
        (Limit::BleedLimit, p.beta <= lim.beta_lim + 1e-12),
        (Limit::AssistNegative, p.W_as >= -1e-6),
        (
            Limit::AssistRating,
            p.W_as <= pl.assist.w_as_max * (1.0 + 1e-12) + 1e-6,
        ),
        (Limit::Converged, true),
        (Limit::AdvanceRatio, p.J >= 0.0 && p.J <= lim.j_max),
        (Limit::FuelRack, p.F_p <= e.f_max * (1.0 + 1e-12)),
        (
            Limit::Underspeed,
            p.n_e >= pl.controllers.n_min * (1.0 - 1e-12),
        ),
    ];
    debug_assert!(checks.iter().zip(Limit::ALL).all(|((a, _), b)| *a == b));
    p.violated = checks
        .iter()
        .filter(|(_, ok)| !ok)
        .map(|(limit, _)| *limit)
        .collect();
    // A design margin (`[limits] design_margin`, MODEL.md §7.4) is demanded of ALS points only:
    // a baseline with less is still inside the engine envelope.
    if p.beta > 0.0 {
        for (&limit, &m) in super::margins::WITH_MARGIN.iter().zip(&lim.design_margins) {
            let short = m > 0.0
                && !p.violated.contains(&limit)
                && super::margins::margin(p, pl, limit).is_some_and(|x| x < m);
            if short {
                p.violated.push(limit);
                p.violated.sort();
            }
        }
    }
    p.feasible = p.violated.is_empty();
    if !(p.J >= 0.0 && p.J <= lim.j_max) {
        p.status = PointStatus::OutsideValidity {
            j: p.J,
            j_max: lim.j_max,
        };
    }
}
