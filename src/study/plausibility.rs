//! Plausibility checks on every study (MODEL.md §4.6): the engine, the propeller and every
//! loading condition's calm-water resistance fit together, or the study is refused with the
//! reason.
//!
//! 1. BMEP_MCR = P_MCR/(V_c z_c n_MCR) ≤ IMEP_MCR − FMEP(n_MCR, F = 1) (P17, P18): the engine can
//!    deliver its rated power at full rack;
//! 2. the MCR point lies on the propeller curve of every condition within the light-running
//!    margin: the propeller speed n* at which the calm-water propeller curve (β = 0) absorbs
//!    P_MCR satisfies 0.99 n_MCR ≤ n* ≤ 1.15 n_MCR (a propeller heavier than that cannot load the
//!    engine to MCR within its torque limit; one lighter is far beyond the 4–10 % light-running
//!    margins of practice plus the lighter ballast condition). Between n_max and 1.15 n_MCR the
//!    study is accepted: the points above n_max are refused by the plant's own limit (§4.3 5);
//! 3. the advance ratio J of the self-propulsion point at every speed of every condition's
//!    speed range (which holds every profile and scenario speed) stays within the B-series
//!    validity 0 ≤ J ≤ J_max (§1.5).
//!
//! The propeller curves are those of calm water: the resistance the plant uses (MODEL.md §7.1)
//! without the sea margin.

use std::f64::consts::PI;

use super::input::{format_number, Checker, InputError};
use super::raw::RawStudy;
use crate::model::engine::{friction_mep, swept_volume};
use crate::model::hull::{calm_resistance, range_speeds};
use crate::model::propeller;
use crate::params::Plant;
use crate::plant::Ship;
use crate::solve::scalar::brent;
use crate::units::mps_to_kn;

/// Heavy-running tolerance of check 2: the MCR power may be absorbed at most 1 % below n_MCR
/// (the reference study's propeller, matched to 75 % MCR at 13 kn, absorbs it 0.12 % below).
pub const HEAVY_RUNNING_TOLERANCE: f64 = 0.01;
/// Largest light-running margin of check 2: P_MCR absorbed at most 15 % above n_MCR.
pub const MAX_LIGHT_RUNNING_MARGIN: f64 = 0.15;
/// Relative tolerance of the propeller-curve solves.
const RTOL: f64 = 1e-10;

/// The calm-water self-propulsion point (β = 0, MODEL.md §1.12 step 1 without the engine).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropellerPoint {
    /// Ship speed V_s [m/s].
    pub speed: f64,
    /// Propeller speed n [rev/s].
    pub n: f64,
    /// Advance ratio J [-].
    pub j: f64,
    /// Delivered power P_D = 2π n Q_p \[W\].
    pub p_d: f64,
}

/// The calm-water self-propulsion point of `ship` at ship speed `v` [m/s] (> 0): the J ∈ (0, J₀)
/// at which (1 − t) T = R_calm(V), the resistance the plant uses without sea margin (P19 or the
/// method itself, MODEL.md §7.1; P20), J₀ the zero-thrust advance ratio; `None` if not
/// bracketed.
pub fn at_speed(ship: &Ship<'_>, v: f64) -> Option<PropellerPoint> {
    let pl = ship.plant;
    at_speed_against(ship, v, calm_resistance(&pl.env, &pl.hull, ship.cond, v))
}

/// As [`at_speed`], against the resistance `r` \[N\] in place of the calm-water one.
pub fn at_speed_against(ship: &Ship<'_>, v: f64, r: f64) -> Option<PropellerPoint> {
    let prop = &ship.plant.propeller;
    let cond = ship.cond;
    let j0 = ship.screw.j_zero_thrust();
    let load = r
        / ((1.0 - cond.thrust_deduction)
            * ship.plant.env.rho_w
            * ((1.0 - cond.wake) * v * prop.diameter).powi(2));
    let j = brent(|j| ship.screw.kt(j) - load * j * j, 0.0, j0, RTOL).ok()?;
    let n = (1.0 - cond.wake) * v / (j * prop.diameter);
    Some(point(ship, v, n, j))
}

/// The self-propulsion point of `ship` at propeller speed `n` [rev/s] (> 0).
pub fn at_rpm(ship: &Ship<'_>, n: f64) -> Option<PropellerPoint> {
    let prop = &ship.plant.propeller;
    let cond = ship.cond;
    let j0 = ship.screw.j_zero_thrust();
    let rho = ship.plant.env.rho_w;
    let speed = |j: f64| j * n * prop.diameter / (1.0 - cond.wake);
    let surge = |j: f64| {
        (1.0 - cond.thrust_deduction) * propeller::thrust(ship.screw.kt(j), rho, n, prop.diameter)
            - calm_resistance(&ship.plant.env, &ship.plant.hull, cond, speed(j))
    };
    let j = brent(surge, 0.0, j0, RTOL).ok()?;
    Some(point(ship, speed(j), n, j))
}

/// The point at `v`, `n`, `j` with its delivered power.
fn point(ship: &Ship<'_>, speed: f64, n: f64, j: f64) -> PropellerPoint {
    let prop = &ship.plant.propeller;
    let q_p = propeller::torque(
        ship.screw.kq(j),
        ship.plant.env.rho_w,
        n,
        prop.diameter,
        ship.cond.eta_r,
    );
    PropellerPoint {
        speed,
        n,
        j,
        p_d: 2.0 * PI * n * q_p,
    }
}

/// The propeller speed n* [rev/s] at which the calm-water propeller curve of `ship` needs the
/// brake power P_MCR (P_B = P_D/η_s), searched on [0.1, 3] n_MCR.
pub fn mcr_propeller_speed(ship: &Ship<'_>) -> Option<f64> {
    let e = &ship.plant.engine;
    let eta_s = ship.plant.propeller.eta_s;
    let excess = |n: f64| at_rpm(ship, n).map_or(f64::NAN, |p| p.p_d / eta_s / e.p_mcr - 1.0);
    brent(excess, 0.1 * e.n_mcr, 3.0 * e.n_mcr, RTOL).ok()
}

/// Checks 1–3 on the validated `plant`; `raw` and `c` locate the keys named in a refusal.
pub(super) fn check(plant: &Plant, raw: &RawStudy, c: &Checker<'_>) -> Result<(), InputError> {
    bmep(plant, raw, c)?;
    for cond in &plant.conditions {
        let ship = Ship::with_condition(plant, cond).map_err(|e| {
            c.table("propeller").key_error(
                "pitch_ratio",
                raw.propeller.pitch_ratio.span(),
                e.to_string(),
            )
        })?;
        mcr_on_propeller_curve(&ship, raw, c)?;
        advance_ratios(&ship, plant.limits.j_max, raw, c)?;
    }
    Ok(())
}

/// Check 1: BMEP_MCR ≤ IMEP_MCR − FMEP(n_MCR, F = 1).
fn bmep(plant: &Plant, raw: &RawStudy, c: &Checker<'_>) -> Result<(), InputError> {
    let e = &plant.engine;
    let displacement_rate = swept_volume(e) * e.cylinders * e.n_mcr;
    let available = e.imep_mcr - friction_mep(e, e.n_mcr, 1.0);
    let bmep = e.p_mcr / displacement_rate;
    if bmep <= available {
        return Ok(());
    }
    Err(c.table("engine").error_at(
        "mcr_power_kw",
        raw.engine.mcr_power_kw.span(),
        format!(
            "at most {} kW: BMEP at MCR = P_MCR/(V_c z_c n_MCR) must not exceed IMEP_MCR − \
             FMEP(MCR) = {} bar (here {} bar, MODEL.md §1.7.8); mcr_power_kw is coupled with \
             [engine] imep_mcr_bar (now {} bar): raise imep_mcr_bar to at least {} bar with it",
            format_number((available * displacement_rate / 1e3 * 10.0).floor() / 10.0),
            format_number((available / 1e3).round() / 1e2),
            format_number((bmep / 1e3).round() / 1e2),
            format_number((e.imep_mcr / 1e3).round() / 1e2),
            format_number(((bmep + friction_mep(e, e.n_mcr, 1.0)) / 1e4).ceil() / 1e1),
        ),
    ))
}

/// Check 2 on one condition.
fn mcr_on_propeller_curve(
    ship: &Ship<'_>,
    raw: &RawStudy,
    c: &Checker<'_>,
) -> Result<(), InputError> {
    let e = &ship.plant.engine;
    let lo = (1.0 - HEAVY_RUNNING_TOLERANCE) * e.n_mcr;
    let hi = (1.0 + MAX_LIGHT_RUNNING_MARGIN) * e.n_mcr;
    let n_star = mcr_propeller_speed(ship);
    let why = match n_star {
        Some(n) if (lo..=hi).contains(&n) => return Ok(()),
        Some(n) if n < lo => format!(
            "the propeller absorbs P_MCR at {:.1} % of n_MCR (heavy running: the MCR point is \
             out of reach)",
            100.0 * n / e.n_mcr
        ),
        Some(n) => format!(
            "the propeller absorbs P_MCR at {:.1} % of n_MCR (too light: beyond the largest \
             light-running margin)",
            100.0 * n / e.n_mcr
        ),
        None => "no propeller speed in [0.1, 3] n_MCR absorbs P_MCR".to_string(),
    };
    Err(c.table("propeller").error_at(
        "pitch_ratio",
        raw.propeller.pitch_ratio.span(),
        format!(
            "a propeller whose calm-water curve in condition {:?} absorbs P_MCR between 0.99 and 1.15 \
             n_MCR (MODEL.md §4.6); here {why}",
            ship.cond.name
        ),
    ))
}

/// Check 3 on one condition.
fn advance_ratios(
    ship: &Ship<'_>,
    j_max: f64,
    raw: &RawStudy,
    c: &Checker<'_>,
) -> Result<(), InputError> {
    for v in range_speeds(ship.cond) {
        let p = at_speed(ship, v);
        if p.is_some_and(|p| p.j <= j_max) {
            continue;
        }
        let here = p.map_or("no self-propulsion point".to_string(), |p| {
            format!("J = {:.3}", p.j)
        });
        return Err(c.table("limits").error_at(
            "max_advance_ratio",
            raw.limits.max_advance_ratio.span(),
            format!(
                "a propeller and hull whose advance ratio stays within the B-series validity J ≤ \
                 {} at every speed of condition {:?} (MODEL.md §1.5, §4.6); at {} kn {here}",
                format_number(j_max),
                ship.cond.name,
                format_number((mps_to_kn(v) * 100.0).round() / 100.0)
            ),
        ));
    }
    Ok(())
}
