//! The propeller–hull balance of a steady point (MODEL.md §1.12 step 1): the engine speed at a
//! given ship speed (mode V) or the ship speed at a given engine speed (mode N).

use super::{Mode, SteadyError, N_BRACKET, V_BRACKET};
use crate::model::hull::speed_range;
use crate::model::resistance::Method;
use crate::plant::Ship;
use crate::solve::scalar::brent;

/// Solves the propeller–hull balance (§1.12 step 1): returns (n, V_s).
///
/// The bracket of §1.12 is intersected with the advance ratios where the open-water polynomials
/// are physical, 0 ≤ J ≤ J(K_T = 0): beyond it the B-series cubic turns up again and would give
/// spurious roots; in mode N also with a resistance table's speeds (§7.1). An empty
/// intersection is reported as no balance.
///
/// In mode V the thrust the hull needs is known before n, so the root is the advance ratio at the
/// thrust loading K_T/J² = T_p/(ρ_w D_p² V_a²) ([`BSeries::advance_ratio_at_loading`], to 1e-15,
/// within §0.4's 1e-12), n = V_a/(J D_p). Mode N solves the surge force for V_s by Newton's
/// method (`speed_at_engine_speed`, to about 2e-15). Brent's method on the bracket (MODEL.md
/// §0.4's brentq, to 1e-13) remains the fallback of both when their root falls outside it.
///
/// [`BSeries::advance_ratio_at_loading`]: crate::model::propeller::BSeries::advance_ratio_at_loading
pub fn propeller_balance(ship: &Ship, mode: Mode, g_als: f64) -> Result<(f64, f64), SteadyError> {
    let j0 = ship.screw.j_zero_thrust();
    let ratio = (1.0 - ship.cond.wake) / ship.plant.propeller.diameter; // J = ratio V/n
    let (lo, hi, what) = match mode {
        Mode::ShipSpeed(v) => (N_BRACKET.0.max(ratio * v / j0), N_BRACKET.1, "engine speed"),
        Mode::EngineSpeed(n) => {
            let (lo, hi) = speed_bracket(ship, n);
            (lo, hi, "ship speed")
        }
    };
    // Messages in the user's terms (knots, 1/min), the numerical detail after them; built only
    // when the balance fails.
    let given = || match mode {
        Mode::ShipSpeed(v) => format!("at {:.2} kn", crate::units::mps_to_kn(v)),
        Mode::EngineSpeed(n) => format!("at {:.2} 1/min", n * 60.0),
    };
    if lo >= hi {
        return Err(SteadyError::NoBalance(format!(
            "{} the propeller would run beyond its open-water data (J ≤ {j0:.4}) at every {what}",
            given()
        )));
    }
    // The surge force's root. In mode V the hull side is fixed by the given speed, evaluated
    // once, and the thrust it needs fixes the propeller's loading K_T/J², so the root is the
    // advance ratio at that loading (n = V_a/(J D)); in mode N the resistance varies with the
    // unknown speed, and Newton's method finds it.
    let root = match mode {
        Mode::ShipSpeed(v) => {
            let hull = ship.hull_resistance(v, g_als);
            let pl = ship.plant;
            let thrust = hull.c_r * hull.r_t / (1.0 - ship.cond.thrust_deduction);
            let d = pl.propeller.diameter;
            let tau = thrust / (pl.env.rho_w * d.powi(4) * (ratio * v).powi(2));
            match ship
                .screw
                .advance_ratio_at_loading(tau)
                .map(|j| ratio * v / j)
            {
                Some(n) if n >= lo && n <= hi => Ok(n),
                // Outside the bracket (or no loading): Brent's method on the bracket itself
                // finds a root the loading missed or reports why there is none.
                _ => brent(
                    |n| ship.hull_propeller_with(n, v, &hull).surge_force,
                    lo,
                    hi,
                    1e-13,
                ),
            }
        }
        Mode::EngineSpeed(n) => match speed_at_engine_speed(ship, n, g_als, (lo, hi)) {
            Some(v) => Ok(v),
            None => brent(
                |v| ship.hull_propeller(n, v, g_als).surge_force,
                lo,
                hi,
                1e-13,
            ),
        },
    };
    let x = root.map_err(|e| {
        let (range, unit) = match mode {
            Mode::ShipSpeed(_) => (format!("{:.1}–{:.1} 1/min", lo * 60.0, hi * 60.0), "rev/s"),
            Mode::EngineSpeed(_) => (
                format!(
                    "{:.1}–{:.1} kn",
                    crate::units::mps_to_kn(lo),
                    crate::units::mps_to_kn(hi)
                ),
                "m/s",
            ),
        };
        SteadyError::NoBalance(format!(
            "{} no {what} in {range} makes the propeller thrust equal the hull resistance \
             ({what} in [{lo:.4}, {hi:.4}] {unit}: {e})",
            given()
        ))
    })?;
    Ok(match mode {
        Mode::ShipSpeed(v) => (x, v),
        Mode::EngineSpeed(n) => (n, x),
    })
}

/// The ship speeds of mode N's balance at engine speed `n` (§1.12 step 1): [`V_BRACKET`] within
/// a resistance table's speeds (§7.1: it holds only between its first and last row), up to the
/// speed where the propeller gives no thrust, J = J(K_T = 0).
fn speed_bracket(ship: &Ship, n: f64) -> (f64, f64) {
    let ratio = (1.0 - ship.cond.wake) / ship.plant.propeller.diameter;
    let (lo, hi) = match ship.cond.method {
        Method::Table { .. } => {
            let (a, b) = speed_range(ship.cond);
            (V_BRACKET.0.max(a), V_BRACKET.1.min(b))
        }
        Method::Regression | Method::HoltropMennen { .. } => V_BRACKET,
    };
    (lo, hi.min(ship.screw.j_zero_thrust() * n / ratio))
}

/// Advance ratio of the first iterate of [`speed_at_engine_speed`], as a fraction of J(K_T = 0):
/// a propeller driving its hull works at about 0.4–0.7 of it.
const START_ADVANCE_FRACTION: f64 = 0.5;

/// Largest number of iterations of [`speed_at_engine_speed`] (its test takes 5–9 surge-force
/// evaluations per root).
const SPEED_MAX_ITER: usize = 40;

/// Ship speed at engine speed `n` with injected air `g_inj` (§1.12 step 1, mode N): the root in
/// `(lo, hi)` of the surge force F(V) = (1 − t) T(n, V) − c_r R_t(V) (P8) by a safeguarded
/// Newton's method, with the thrust's slope (1 − t) ρ_w n² D_p⁴ (dK_T/dJ)(1 − w)/(n D_p) in
/// closed form (P20) and the hull's d(c_r R_t)/dV as the chord through the last two iterates
/// (2 c_r R_t/V, the slope of a resistance ∝ V², at the first), from J =
/// [`START_ADVANCE_FRACTION`] J(K_T = 0). A Newton step that would leave the speeds known to lie
/// below and above the root is replaced by the chord point between them (regula falsi; a bracket
/// end is evaluated the first time a step heads past it). It stops when a Newton step is below
/// 8 ε of the speed: the iteration converges superlinearly, so the speed returned is then good
/// to rounding (tested against a bisection to 2e-15).
///
/// At a given engine speed the thrust falls and the resistance rises with the ship's speed, so
/// F has at most one root in the bracket and this finds the root Brent's method finds. `None`
/// (the caller falls back to Brent's method, which also reports a bracket without a root) when
/// a bracket end shows that F does not change sign, the slope is not negative, a surge force is
/// not a number, the speeds below and above the root cross (F not monotone) or the iterations
/// run out.
fn speed_at_engine_speed(ship: &Ship, n: f64, g_inj: f64, (lo, hi): (f64, f64)) -> Option<f64> {
    if lo.is_nan() || hi.is_nan() || lo >= hi {
        return None;
    }
    let pl = ship.plant;
    let d = pl.propeller.diameter;
    let ratio = (1.0 - ship.cond.wake) / d; // J = ratio V/n
    let thrust_slope = (1.0 - ship.cond.thrust_deduction) * pl.env.rho_w * n * d.powi(4) * ratio;
    let surge = |v: f64| ship.hull_propeller(n, v, g_inj);
    // Speeds known to lie below (F > 0) and above (F < 0) the root, with F there; a bracket end
    // not yet evaluated has none.
    let (mut below, mut above): ((f64, Option<f64>), (f64, Option<f64>)) = ((lo, None), (hi, None));
    let start = START_ADVANCE_FRACTION * ship.screw.j_zero_thrust() * n / ratio;
    let mut v = start.clamp(lo, hi);
    let mut hp = surge(v);
    let mut hull = hp.c_r * hp.r_t;
    let mut hull_slope = 2.0 * hull / v;
    for _ in 0..SPEED_MAX_ITER {
        let f = hp.surge_force;
        if f.is_nan() {
            return None;
        }
        if f == 0.0 {
            return Some(v);
        }
        if f > 0.0 {
            below = (v, Some(f));
        } else {
            above = (v, Some(f));
        }
        let slope = thrust_slope * ship.screw.dkt_dj(hp.j) - hull_slope;
        if slope.is_nan() || slope >= 0.0 {
            return None;
        }
        let newton = v - f / slope;
        // A step this small ends the iteration, also at the speed last known above or below.
        if (newton - v).abs() <= 8.0 * f64::EPSILON * v {
            return (below.0 <= above.0).then(|| newton.clamp(below.0, above.0));
        }
        let next = if newton > below.0 && newton < above.0 {
            newton
        } else {
            let f_below = below.1.or_else(|| Some(surge(below.0).surge_force))?;
            let f_above = above.1.or_else(|| Some(surge(above.0).surge_force))?;
            if !(f_below > 0.0 && f_above < 0.0 && below.0 < above.0) {
                return None;
            }
            (below.1, above.1) = (Some(f_below), Some(f_above));
            below.0 - f_below * (above.0 - below.0) / (f_above - f_below)
        };
        let hp_next = surge(next);
        let hull_next = hp_next.c_r * hp_next.r_t;
        if next != v {
            hull_slope = (hull_next - hull) / (next - v);
        }
        (v, hp, hull) = (next, hp_next, hull_next);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::bisection;

    /// Mode N's Newton iteration finds the root of the surge force that a bisection finds, within
    /// 2e-15 relative (a few units in the last place: the bisection is exact to rounding and the
    /// Newton speed to its 8 ε stopping step), for the three shipped ships (resistance by
    /// regression, Holtrop–Mennen and a table) in each of their conditions, with and without air,
    /// at engine speeds from 30 to 120 1/min, and never needs the fallback where the bracket holds
    /// a root; where it holds none the iteration gives up (and Brent's method reports it).
    #[test]
    fn engine_speed_balance_is_the_root() {
        let (mut roots, mut none) = (0, 0);
        for name in ["bulker60k", "kamsarmax82k", "kcs"] {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("studies/{name}.toml"));
            let study = crate::study::load(&path).expect("shipped study");
            for cond in &study.plant.conditions {
                let ship = Ship::with_condition(&study.plant, cond).unwrap();
                for g_inj in [0.0, 1.5, 4.0] {
                    for i in 0..=18 {
                        let n = 0.5 + 0.083 * f64::from(i);
                        let (lo, hi) = speed_bracket(&ship, n);
                        let f = |v| ship.hull_propeller(n, v, g_inj).surge_force;
                        let got = speed_at_engine_speed(&ship, n, g_inj, (lo, hi));
                        let case = format!("{name} {} n {n} G {g_inj}", cond.name);
                        if lo >= hi || f(lo) * f(hi) > 0.0 {
                            assert_eq!(got, None, "{case}: no root in the bracket");
                            none += 1;
                            continue;
                        }
                        let want = bisection(f, lo, hi);
                        let got = got.unwrap_or_else(|| panic!("{case}: fallback"));
                        let rel = ((got - want) / want).abs();
                        assert!(rel <= 2e-15, "{case}: {got} vs {want}");
                        let balance = propeller_balance(&ship, Mode::EngineSpeed(n), g_inj);
                        assert_eq!(balance.unwrap(), (n, got), "{case}");
                        roots += 1;
                    }
                }
            }
        }
        assert!(
            roots > 200 && none > 0,
            "{roots} roots, {none} brackets without one"
        );
    }
}
