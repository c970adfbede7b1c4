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
/// Mode N solves the surge force for V_s by Brent's method (MODEL.md §0.4's brentq). In mode V
/// the thrust the hull needs is known before n, so the root is the advance ratio at the thrust
/// loading K_T/J² = T_p/(ρ_w D_p² V_a²) ([`BSeries::advance_ratio_at_loading`], to 1e-15, within
/// §0.4's 1e-12), n = V_a/(J D_p); Brent's method on the bracket remains the fallback when that
/// root falls outside it.
///
/// [`BSeries::advance_ratio_at_loading`]: crate::model::propeller::BSeries::advance_ratio_at_loading
pub fn propeller_balance(ship: &Ship, mode: Mode, g_als: f64) -> Result<(f64, f64), SteadyError> {
    let j0 = ship.screw.j_zero_thrust();
    let ratio = (1.0 - ship.cond.wake) / ship.plant.propeller.diameter; // J = ratio V/n
                                                                        // A table's resistance holds only between its first and last row (MODEL.md §7.1).
    let (v_lo, v_hi) = match ship.cond.method {
        Method::Table { .. } => {
            let (a, b) = speed_range(ship.cond);
            (V_BRACKET.0.max(a), V_BRACKET.1.min(b))
        }
        Method::Regression | Method::HoltropMennen { .. } => V_BRACKET,
    };
    let (lo, hi, what) = match mode {
        Mode::ShipSpeed(v) => (N_BRACKET.0.max(ratio * v / j0), N_BRACKET.1, "engine speed"),
        Mode::EngineSpeed(n) => (v_lo, v_hi.min(j0 * n / ratio), "ship speed"),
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
    // unknown speed, and Brent's method finds it.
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
        Mode::EngineSpeed(n) => brent(
            |v| ship.hull_propeller(n, v, g_als).surge_force,
            lo,
            hi,
            1e-13,
        ),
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
