//! Steady-state solve of the integrated plant (MODEL.md §1.12) and its feasibility (§4.3).
//!
//! The residuals are the plant's own rates from [`Ship::core`] set to zero — shaft (P7), scavenge
//! receiver (P10), exhaust receiver (P11) — plus the steady form of the assist law (the droop law
//! itself, or the astatic integrator's rate K_ia e_p = 0). T_exh = T_eo and W_c = W_T + W_as make the
//! exhaust-temperature and turbocharger-lag rates vanish identically. The propeller–hull balance
//! (P8 = 0) is solved first by a bracketed scalar solve, then the valve and pipe are sized for the
//! flow (they decide feasibility only).

mod balance;
mod blower;
mod constraints;
mod limit;
pub mod margins;
mod point;
mod propeller_balance;

pub use blower::{solve_blower_pair, solve_blower_point, BlowerPair, BlowerPoint, BLOWER_LIMITS};
pub use constraints::check_feasibility;
pub use limit::Limit;
pub use point::{PointStatus, SteadyPoint};
pub use propeller_balance::propeller_balance;

use nalgebra::{Vector3, Vector4};

use crate::model::assist::AssistLaw;
use crate::model::control::ControlMode;
use crate::plant::{CoreSignals, HullPropeller, Ship};
use crate::solve::newton::{self, NewtonOptions};
use balance::{from_vec, steady_core, to_vec, Balance, Evaluation};
use point::{non_finite_fields, record};

/// Which speed is given (§1.12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Mode V: ship speed V_s [m/s] given, engine speed solved.
    ShipSpeed(f64),
    /// Mode N: engine speed n [rev/s] given, ship speed solved.
    EngineSpeed(f64),
}

impl Mode {
    /// The control mode of this kind of point: the speed it holds.
    pub fn control(self) -> ControlMode {
        match self {
            Mode::ShipSpeed(_) => ControlMode::ShipSpeed,
            Mode::EngineSpeed(_) => ControlMode::EngineSpeed,
        }
    }

    /// "V" or "N", as in outputs.
    pub fn label(self) -> &'static str {
        self.control().label()
    }
}

/// Bracket of the engine speed in mode V [rev/s] (§1.12 step 1).
pub const N_BRACKET: (f64, f64) = (0.2, 4.0);
/// Bracket of the ship speed in mode N [m/s] (§1.12 step 1).
pub const V_BRACKET: (f64, f64) = (0.5, 12.0);

/// The engine-side unknowns x = [F_p, P_s/1e5, P_exh/1e5, W_as/1e5] of §1.12 step 2, in SI; also
/// the warm start of a neighbouring point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EngineState {
    /// Fuel rack F_p [-].
    pub f_p: f64,
    /// Scavenge pressure P_s \[Pa\].
    pub p_s: f64,
    /// Exhaust receiver pressure P_exh \[Pa\].
    pub p_exh: f64,
    /// Assist power W_as \[W\].
    pub w_as: f64,
}

/// A point that could not be solved: the reason, in words a user can act on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SteadyError {
    /// Propeller and hull do not balance inside the bracket.
    #[error("no propeller–hull balance: {0}")]
    NoBalance(String),
    /// The engine balance did not converge.
    #[error("the engine and turbocharger reach no steady balance here (usually beyond the engine's envelope: overload, or too little air for the fuel): {0}")]
    NotConverged(String),
    /// The inputs are outside what the model accepts.
    #[error("invalid input: {0}")]
    Input(String),
    /// The plant cannot be set up for the point's loading condition.
    #[error("invalid input: {0}")]
    Ship(#[from] super::ShipError),
    /// An intermediate or final quantity of the solve is NaN or infinite (never "converged").
    #[error("non-finite result: {0}")]
    NonFinite(String),
    /// A parameter of the plant (a design value, a changed study value) is outside its declared
    /// range (`crate::params::Plant::validate`); the point is not computed.
    #[error("parameter out of range: {0}")]
    Parameter(#[from] crate::params::spec::ParamError),
}

/// Largest bleed-fraction step of the continuation from the baseline (§4.3 uniqueness).
pub const CONTINUATION_STEP: f64 = 0.025;

/// Smallest bleed-fraction step before the continuation gives up.
const CONTINUATION_MIN_STEP: f64 = 1e-5;

/// What to solve for one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointRequest {
    /// Given speed.
    pub mode: Mode,
    /// Bleed fraction β ≥ 0 of G_nom.
    pub beta: f64,
    /// Assist law (ignored at β = 0, where W_as = 0).
    pub law: AssistLaw,
}

/// Initial guess of §1.12 with L = Q_req/Q_MCR.
fn cold_guess(ship: &Ship, q_p: f64) -> EngineState {
    let l = (q_p / ship.plant.propeller.eta_s / ship.q_mcr).max(0.05);
    EngineState {
        f_p: l,
        p_s: 1e5 * (1.0 + 2.8 * l.powf(1.3)),
        p_exh: 1e5 * (0.95 + 2.55 * l.powf(1.3)),
        w_as: 0.0,
    }
}

/// The converged engine side of one (mode, β) point: speeds, unknowns and Newton iterations, and
/// which of the solve's two evaluation slots holds the steady core state and the plant's signals
/// at the unknowns (those of [`Ship::core`] there) when the last Newton solve into those slots
/// was this one.
#[derive(Clone, Copy)]
struct EngineSolve {
    n: f64,
    v_s: f64,
    x: EngineState,
    iterations: usize,
    root: Option<usize>,
}

/// The two evaluation slots of the engine balance's Newton solves (see [`newton::solve`]).
type Slots = [Evaluation; 2];

/// Solves §1.12 steps 1–2 at one bleed fraction from the starting point `x0`.
fn solve_engine(
    ship: &Ship,
    mode: Mode,
    g_als: f64,
    law: AssistLaw,
    p_ref: f64,
    x0: Option<&EngineState>,
    slots: &mut Slots,
) -> Result<EngineSolve, SteadyError> {
    solve_engine_flows(ship, mode, (g_als, g_als), law, p_ref, x0, slots)
}

/// [`solve_engine`] with the bleed G_bp and the injected air G_inj given apart, `(g_bp, g_inj)`:
/// the blower (MODEL.md §7.2) injects air without bleeding any.
fn solve_engine_flows(
    ship: &Ship,
    mode: Mode,
    (g_als, g_inj): (f64, f64),
    law: AssistLaw,
    p_ref: f64,
    x0: Option<&EngineState>,
    slots: &mut Slots,
) -> Result<EngineSolve, SteadyError> {
    let (n, v_s) = propeller_balance(ship, mode, g_inj)?;
    let hp = ship.hull_propeller(n, v_s, g_inj);
    if ![n, v_s, hp.q_p].iter().all(|v| v.is_finite()) {
        return Err(SteadyError::NonFinite(format!(
            "propeller–hull balance gave n = {n}, V_s = {v_s}, Q_p = {}",
            hp.q_p
        )));
    }
    let x0 = x0.copied().unwrap_or_else(|| cold_guess(ship, hp.q_p));
    let balance = Balance {
        ship,
        n,
        v_s,
        g_als,
        g_inj,
        law,
        p_ref,
        hp,
    };
    let (root, iterations) = newton_balance(&balance, &x0, slots)?;
    Ok(EngineSolve {
        n,
        v_s,
        x: slots[root].x,
        iterations,
        root: Some(root),
    })
}

/// Newton on the engine balance r1..r4 of §1.12 step 2 from `x0`: which of `slots` holds the
/// residual evaluation at the root (its unknowns, steady core state and signals), and the
/// iterations. Where no assist law acts (every β = 0 baseline) and `x0` has W_as = 0, Newton
/// runs on the three unknowns F_p, P_s, P_exh: the same root and iterations, bit for bit, for a
/// smaller factorisation and Jacobian.
fn newton_balance(
    balance: &Balance<'_, '_>,
    x0: &EngineState,
    slots: &mut Slots,
) -> Result<(usize, usize), SteadyError> {
    let opts = NewtonOptions::default();
    let sol = if balance.assist_pinned() && x0.w_as == 0.0 {
        // r4 = W_as/1e5 pins W_as at zero: Newton on F_p, P_s, P_exh alone, with W_as = 0 in
        // every evaluation. The full solve from W_as = 0 takes the same steps: r4 and the fourth
        // step component stay exactly zero, and the Jacobian's fourth row is [0, 0, 0, 1].
        newton::solve(
            |v: &Vector3<f64>, out: &mut Evaluation| {
                let [r1, r2, r3, _] = balance.residuals(&from_vec(&v.push(0.0)), out);
                Vector3::new(r1, r2, r3)
            },
            |_, ev: &Evaluation| balance.jacobian(ev).fixed_view::<3, 3>(0, 0).into_owned(),
            to_vec(x0).fixed_rows::<3>(0).into_owned(),
            &opts,
            slots,
        )
        .map(|sol| (sol.root, sol.iterations))
    } else {
        newton::solve(
            |v: &Vector4<f64>, out: &mut Evaluation| {
                Vector4::from(balance.residuals(&from_vec(v), out))
            },
            |_, ev: &Evaluation| balance.jacobian(ev),
            to_vec(x0),
            &opts,
            slots,
        )
        .map(|sol| (sol.root, sol.iterations))
    };
    sol.map_err(|err| match err {
        newton::NewtonError::NotFinite { .. } => {
            SteadyError::NonFinite(format!("engine balance residuals: {err}"))
        }
        newton::NewtonError::Singular { .. }
        | newton::NewtonError::LineSearch { .. }
        | newton::NewtonError::MaxIterations { .. } => SteadyError::NotConverged(err.to_string()),
    })
}

/// The engine alone on a test bed at speed `n` [rev/s] delivering brake power `p_b` \[W\], without
/// ALS bleed or assist (§1.12 step 2 with Q_req = P_B/(2π n) in place of the propeller torque):
/// the same residuals, Jacobian and Newton as [`solve_point`], started from the §1.12 guess or
/// `warm`. Returns the unknowns and the plant's signals there (G_a, G_f, P_exh, cylinder process);
/// T_exh = T_eo. Used to fit the engine to a shop-test load table (MODEL.md §1.13).
pub fn solve_engine_at_power(
    ship: &Ship,
    n: f64,
    p_b: f64,
    warm: Option<&EngineState>,
) -> Result<(EngineState, CoreSignals), SteadyError> {
    if !(n.is_finite() && n > 0.0 && p_b.is_finite() && p_b > 0.0) {
        return Err(SteadyError::Input(format!(
            "test-bed point n = {n} rev/s, P_B = {p_b} W (both must be finite and > 0)"
        )));
    }
    let q_b = p_b / (2.0 * std::f64::consts::PI * n);
    // The shaft balance r1 sees the load as a propeller torque Q_p with Q_p/η_s = Q_B.
    let hp = HullPropeller {
        j: 0.0,
        k_t: 0.0,
        k_q: 0.0,
        thrust: 0.0,
        q_p: q_b * ship.plant.propeller.eta_s,
        r_t: 0.0,
        c_r: 1.0,
        t_a: 0.0,
        surge_force: 0.0,
    };
    let balance = Balance {
        ship,
        n,
        v_s: 0.0,
        g_als: 0.0,
        g_inj: 0.0,
        law: AssistLaw::None,
        p_ref: f64::NAN,
        hp,
    };
    let x0 = warm.copied().unwrap_or_else(|| cold_guess(ship, hp.q_p));
    let mut slots = [Evaluation::default(); 2];
    let (root, _) = newton_balance(&balance, &x0, &mut slots)?;
    let x = slots[root].x;
    let mut ev = Evaluation::default();
    let r = balance.residuals(&x, &mut ev);
    let sig = ev.sig;
    let values = [x.f_p, x.p_s, x.p_exh, sig.g_a, sig.cyl.g_f, sig.cyl.t_eo];
    if r.iter().chain(values.iter()).any(|v| !v.is_finite()) {
        return Err(SteadyError::NonFinite(format!(
            "test-bed point at {:.2} rpm, {:.0} kW",
            n * 60.0,
            p_b / 1e3
        )));
    }
    Ok((x, sig))
}

/// Largest relative change of F_p, P_s or P_exh accepted in one continuation step: a bigger one
/// is a jump to another solution branch (the step is halved; a branch that ends in a fold leaves
/// the jump at every step size and the continuation reports no connected solution).
const CONTINUATION_MAX_CHANGE: f64 = 0.1;

fn branch_jump(a: &EngineState, b: &EngineState) -> bool {
    let r = |x: f64, y: f64| ((y - x) / x).abs();
    r(a.f_p, b.f_p) > CONTINUATION_MAX_CHANGE
        || r(a.p_s, b.p_s) > CONTINUATION_MAX_CHANGE
        || r(a.p_exh, b.p_exh) > CONTINUATION_MAX_CHANGE
}

/// Solves one steady point (§1.12).
///
/// `p_ref` is the scavenge pressure of the β = 0 baseline at the same condition and ship speed
/// (mode V) or engine speed (mode N); it is required for every β > 0 **whatever the assist law**
/// (§4.3 item 3: with no assist, bleed lowers P_s and the scavenge-deficit limit binds) and
/// ignored at β = 0, where P_ref is the point's own P_s. `warm` is an optional starting point of
/// the β = 0 solve (a neighbour's or the baseline's engine state).
///
/// For β > 0 the point is reached by continuation in β from the baseline (0 → β in steps of at
/// most [`CONTINUATION_STEP`], each warm-started from the previous one, halving a step that fails):
/// at low load with bleed the equations have a second, unphysical solution (low AFR, hot exhaust)
/// and the continuation returns the branch connected to the baseline (§4.3 uniqueness).
///
/// Checks feasibility against the plant limits (§4.3, with the advance-ratio validity J_max).
/// A NaN or infinity anywhere in the solve or the record is [`SteadyError::NonFinite`], never a
/// converged point.
pub fn solve_point(
    ship: &Ship,
    req: &PointRequest,
    p_ref: Option<f64>,
    warm: Option<&EngineState>,
) -> Result<SteadyPoint, SteadyError> {
    let (g_als, law, p_ref) = point_inputs(ship, req, p_ref)?;
    let mut slots = [Evaluation::default(); 2];
    // β = 0 baseline (also the start of the continuation).
    let mut sol = solve_engine(ship, req.mode, 0.0, AssistLaw::None, 0.0, warm, &mut slots)?;
    continue_branch(ship, req, (law, p_ref), 0.0, &mut sol, &mut slots)?;
    finish_point(ship, req, law, g_als, p_ref, &sol, &slots)
}

/// As [`solve_point`], continuing in β from `from`, a point of the same condition, mode and
/// assist law at a bleed fraction ≤ `req.beta` solved by [`solve_point`] or by this function (so
/// on the branch connected to the baseline), instead of from the baseline: a bounded search in
/// β (the best-bleed policy) walks the branch once instead of from β = 0 at every probe.
/// The result agrees with [`solve_point`]'s to the Newton tolerance.
pub fn solve_point_from(
    ship: &Ship,
    req: &PointRequest,
    p_ref: Option<f64>,
    from: &SteadyPoint,
) -> Result<SteadyPoint, SteadyError> {
    let (g_als, law, p_ref) = point_inputs(ship, req, p_ref)?;
    if from.beta.partial_cmp(&req.beta).is_none_or(|o| o.is_gt()) || from.mode != req.mode.control()
    {
        return Err(SteadyError::Input(format!(
            "a continuation to mode {} β = {} cannot start from a mode {} point at β = {}",
            req.mode.label(),
            req.beta,
            from.mode.label(),
            from.beta
        )));
    }
    let mut sol = EngineSolve {
        n: from.n_e,
        v_s: from.V_s,
        x: from.engine_state,
        iterations: 0,
        root: None,
    };
    let mut slots = [Evaluation::default(); 2];
    continue_branch(ship, req, (law, p_ref), from.beta, &mut sol, &mut slots)?;
    finish_point(ship, req, law, g_als, p_ref, &sol, &slots)
}

/// The ALS flow, the law in force and P_ref of a request (§4.3 item 3), or why it is refused.
fn point_inputs(
    ship: &Ship,
    req: &PointRequest,
    p_ref: Option<f64>,
) -> Result<(f64, AssistLaw, f64), SteadyError> {
    let e = &ship.plant.engine;
    if !(req.beta.is_finite() && req.beta >= 0.0) {
        return Err(SteadyError::Input(format!(
            "bleed fraction {} (allowed: ≥ 0)",
            req.beta
        )));
    }
    let g_als = req.beta * e.g_nom;
    let law = if g_als > 0.0 {
        req.law
    } else {
        AssistLaw::None
    };
    let p_ref = match (g_als > 0.0, p_ref) {
        (false, _) => f64::NAN,
        (true, Some(p)) if p.is_finite() && p > 0.0 => p,
        (true, Some(p)) => {
            return Err(SteadyError::Input(format!(
                "baseline scavenge pressure P_ref = {p} Pa (must be finite and > 0)"
            )))
        }
        (true, None) => {
            return Err(SteadyError::Input(
                "a point with bleed needs the baseline scavenge pressure P_ref".into(),
            ))
        }
    };
    Ok((g_als, law, p_ref))
}

/// Continuation in β from the solved point `sol` at `beta0` to `req.beta` (steps of at most
/// [`CONTINUATION_STEP`], secant predictor, halving a step that fails or jumps branch), with the
/// assist law and its reference pressure `(law, p_law)`; `sol` becomes the point at `req.beta`
/// with the iterations of every step added. Every step solves into `slots`, and the last one is
/// the step that reached `req.beta`, so `sol.root` names its evaluation there.
fn continue_branch(
    ship: &Ship,
    req: &PointRequest,
    (law, p_law): (AssistLaw, f64),
    beta0: f64,
    sol: &mut EngineSolve,
    slots: &mut Slots,
) -> Result<(), SteadyError> {
    let g_nom = ship.plant.engine.g_nom;
    let (mut beta, mut step) = (beta0, CONTINUATION_STEP.min(req.beta - beta0));
    let mut prev: Option<(f64, EngineState)> = None;
    while beta < req.beta {
        let next = (beta + step).min(req.beta);
        // Secant predictor along the branch once two points are known.
        let guess = match prev {
            Some((b0, x0)) if beta > b0 => {
                let s = (next - beta) / (beta - b0);
                EngineState {
                    f_p: sol.x.f_p + s * (sol.x.f_p - x0.f_p),
                    p_s: sol.x.p_s + s * (sol.x.p_s - x0.p_s),
                    p_exh: sol.x.p_exh + s * (sol.x.p_exh - x0.p_exh),
                    w_as: sol.x.w_as + s * (sol.x.w_as - x0.w_as),
                }
            }
            _ => sol.x,
        };
        let step_result =
            solve_engine(ship, req.mode, next * g_nom, law, p_law, Some(&guess), slots)
            .and_then(|s| {
                if branch_jump(&sol.x, &s.x) {
                    Err(SteadyError::NotConverged(format!(
                        "no steady state connected to the baseline beyond β = {beta:.5} (the solution branch ends there)"
                    )))
                } else {
                    Ok(s)
                }
            });
        match step_result {
            Ok(s) => {
                let iterations = sol.iterations + s.iterations;
                prev = Some((beta, sol.x));
                beta = next;
                *sol = EngineSolve { iterations, ..s };
                step = (2.0 * step).min(CONTINUATION_STEP);
            }
            Err(err) => {
                step *= 0.5;
                if step < CONTINUATION_MIN_STEP {
                    return Err(match err {
                        SteadyError::NotConverged(m) => SteadyError::NotConverged(format!(
                            "continuation from the baseline stopped at β = {beta:.5}: {m}"
                        )),
                        other @ SteadyError::NoBalance(_)
                        | other @ SteadyError::Input(_)
                        | other @ SteadyError::Ship(_)
                        | other @ SteadyError::NonFinite(_)
                        | other @ SteadyError::Parameter(_) => other,
                    });
                }
            }
        }
    }
    Ok(())
}

/// The §4.1 record of the solved point `sol`, checked for finiteness and feasibility (§4.3):
/// from the evaluation in `slots` that `sol.root` names, or else from the plant core at `sol.x`.
#[allow(clippy::too_many_arguments)]
fn finish_point(
    ship: &Ship,
    req: &PointRequest,
    law: AssistLaw,
    g_als: f64,
    p_ref: f64,
    sol: &EngineSolve,
    slots: &Slots,
) -> Result<SteadyPoint, SteadyError> {
    let x = sol.x;
    let computed;
    let (state, sig) = match sol.root {
        Some(k) => (&slots[k].state, &slots[k].sig),
        None => {
            let (state, inputs) = steady_core(ship, sol.n, sol.v_s, (g_als, g_als), &x);
            computed = (state, ship.core(&state, &inputs).1);
            (&computed.0, &computed.1)
        }
    };
    let mut point = record(ship, req, law, g_als, state, &x, sig, p_ref);
    point.iterations = sol.iterations;
    let bad = non_finite_fields(&point);
    if !bad.is_empty() {
        return Err(SteadyError::NonFinite(format!(
            "{} at {} point β = {}",
            bad.join(", "),
            req.mode.label(),
            req.beta
        )));
    }
    check_feasibility(ship, &mut point);
    Ok(point)
}

/// Net fuel saving of an ALS point against its baseline (§4.2): mode V s = 1 − FOC_ALS/G_f,base;
/// mode N per distance s_d = 1 − (FOC/V)_ALS/(G_f/V)_base.
pub fn net_saving(base: &SteadyPoint, als: &SteadyPoint) -> f64 {
    if base.mode == ControlMode::EngineSpeed {
        1.0 - (als.FOC_total / als.V_s) / (base.G_f / base.V_s)
    } else {
        1.0 - als.FOC_total / base.G_f
    }
}

/// A baseline (β = 0) point and, for β > 0, the ALS point referred to it (P_ref = baseline P_s,
/// warm-started from the baseline), with `net_saving` filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct PointPair {
    /// β = 0 point at the same ship speed (mode V) or engine speed (mode N).
    pub baseline: SteadyPoint,
    /// The requested point (equal to the baseline when β = 0).
    pub point: SteadyPoint,
}

/// Solves the baseline and the requested point (§1.9.4 P_ref, §4.2 saving).
pub fn solve_pair(
    ship: &Ship,
    req: &PointRequest,
    warm: Option<&EngineState>,
) -> Result<PointPair, SteadyError> {
    let base_req = PointRequest {
        mode: req.mode,
        beta: 0.0,
        law: AssistLaw::None,
    };
    let baseline = solve_point(ship, &base_req, None, warm)?;
    if req.beta == 0.0 {
        return Ok(PointPair {
            point: baseline.clone(),
            baseline,
        });
    }
    let mut point = solve_point(ship, req, Some(baseline.P_s), Some(&baseline.engine_state))?;
    point.net_saving = net_saving(&baseline, &point);
    Ok(PointPair { baseline, point })
}

#[cfg(test)]
mod tests {
    use super::point::{all_finite, non_finite_fields, numeric_fields};
    use super::*;
    use crate::model::engine::GasPowers;
    use crate::model::gas::AIR;
    use crate::units::kn_to_mps;

    fn study() -> crate::study::Study {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
        crate::study::load(&path).expect("shipped study")
    }

    /// The analytic Jacobian of the engine balance matches central differences of the residuals
    /// for every assist law, with and without bleed, near and away from the solution.
    #[test]
    fn jacobian_matches_differences() {
        let s = study();
        let ship = Ship::new(&s.plant, "laden").unwrap();
        let v_s = kn_to_mps(13.0);
        let (n, _) = propeller_balance(&ship, Mode::ShipSpeed(v_s), 0.0).unwrap();
        let states = [
            [0.8337, 2.876e5, 2.627e5, 0.0],
            [0.9, 2.6e5, 2.5e5, 1.5e5],
            [0.5, 1.8e5, 1.6e5, 3e4],
        ];
        for (law, g_als) in [
            (AssistLaw::None, 0.0),
            (AssistLaw::Droop, 2.0),
            (AssistLaw::Astatic, 2.0),
        ] {
            let b = Balance {
                ship: &ship,
                n,
                v_s,
                g_als,
                g_inj: g_als,
                law,
                p_ref: 2.9e5,
                hp: ship.hull_propeller(n, v_s, g_als),
            };
            for x in states {
                let x = from_vec(&Vector4::new(x[0], x[1] / 1e5, x[2] / 1e5, x[3] / 1e5));
                let mut ev = Evaluation::default();
                b.residuals(&x, &mut ev);
                let jac = b.jacobian(&ev);
                // The residual's powers give the Jacobian computed without them, bit for bit.
                let without = Evaluation {
                    powers: GasPowers::default(),
                    ..ev
                };
                assert_eq!(b.jacobian(&without), jac, "{x:?}");
                for j in 0..4 {
                    let h = 1e-6;
                    let (mut up, mut dn) = (to_vec(&x), to_vec(&x));
                    up[j] += h;
                    dn[j] -= h;
                    let ru = b.residuals(&from_vec(&up), &mut Evaluation::default());
                    let rd = b.residuals(&from_vec(&dn), &mut Evaluation::default());
                    for i in 0..4 {
                        let fd = (ru[i] - rd[i]) / (2.0 * h);
                        assert!(
                            (jac[(i, j)] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                            "{law:?} x {x:?}: J[{i}][{j}] = {}, difference {fd}",
                            jac[(i, j)]
                        );
                    }
                }
            }
        }
    }

    /// With the assist pinned at zero (no law acting), Newton on F_p, P_s, P_exh alone takes the
    /// steps of Newton on all four unknowns from W_as = 0: the same root to the bit, the same
    /// iterations and signals, from the §1.12 guess and from the neighbouring point's root, in
    /// modes V and N, laden and ballast.
    #[test]
    fn pinned_assist_solve_is_the_full_solve() {
        let s = study();
        let bits = |x: &EngineState| [x.f_p, x.p_s, x.p_exh, x.w_as].map(f64::to_bits);
        let mut compared = 0;
        for cond in ["laden", "ballast"] {
            let ship = Ship::new(&s.plant, cond).unwrap();
            let speeds = (0..6).map(|i| Mode::ShipSpeed(kn_to_mps(9.0 + f64::from(i))));
            let revs = (0..6).map(|i| Mode::EngineSpeed(1.05 + 0.1 * f64::from(i)));
            for modes in [speeds.collect::<Vec<_>>(), revs.collect()] {
                let mut neighbour = None;
                for mode in modes {
                    let (n, v_s) = propeller_balance(&ship, mode, 0.0).unwrap();
                    let hp = ship.hull_propeller(n, v_s, 0.0);
                    let cold = cold_guess(&ship, hp.q_p);
                    let starts = [(AssistLaw::None, cold), (AssistLaw::Droop, cold)];
                    let warm = neighbour.map(|x| (AssistLaw::None, x));
                    for (law, x0) in starts.into_iter().chain(warm) {
                        let b = Balance {
                            ship: &ship,
                            n,
                            v_s,
                            g_als: 0.0,
                            g_inj: 0.0,
                            law,
                            p_ref: 2.9e5,
                            hp,
                        };
                        assert!(b.assist_pinned());
                        let lifted = EngineState { w_as: 3e4, ..x0 };
                        let r = b.residuals(&lifted, &mut Evaluation::default());
                        assert_eq!(r[3], 0.3, "r4 = W_as/1e5 where the assist is pinned");
                        let bleeding = |law| Balance {
                            law,
                            g_als: 1.0,
                            ..b
                        };
                        assert!(!bleeding(AssistLaw::Droop).assist_pinned());
                        assert!(!bleeding(AssistLaw::Astatic).assist_pinned());
                        let mut slots = [Evaluation::default(); 2];
                        let (root, iterations) = newton_balance(&b, &x0, &mut slots).unwrap();
                        let mut full_slots = [Evaluation::default(); 2];
                        let full = newton::solve(
                            |v: &Vector4<f64>, out: &mut Evaluation| {
                                Vector4::from(b.residuals(&from_vec(v), out))
                            },
                            |_, ev: &Evaluation| b.jacobian(ev),
                            to_vec(&x0),
                            &NewtonOptions::default(),
                            &mut full_slots,
                        )
                        .unwrap();
                        let (x, x_full) = (slots[root].x, full_slots[full.root].x);
                        assert_eq!(bits(&x), bits(&x_full), "{cond} {mode:?} {law:?}");
                        assert_eq!(iterations, full.iterations, "{cond} {mode:?} {law:?}");
                        assert_eq!(slots[root].sig, full_slots[full.root].sig);
                        neighbour = Some(x);
                        compared += 1;
                    }
                }
            }
        }
        assert_eq!(compared, 68);
    }

    /// The residuals are Ship::core's rates at the steady state, bit for bit (the shortcut that
    /// reuses the steady gas path and the fixed propeller–hull balance changes nothing).
    #[test]
    fn residuals_are_the_core_rates() {
        let s = study();
        let ship = Ship::new(&s.plant, "laden").unwrap();
        let (e, pl) = (&s.plant.engine, &s.plant);
        for (n, v_s, g_als) in [(1.59, 6.69, 0.0), (1.2, 5.0, 2.5), (1.7, 7.5, 1.0)] {
            let b = Balance {
                ship: &ship,
                n,
                v_s,
                g_als,
                g_inj: g_als,
                law: AssistLaw::Droop,
                p_ref: 2.9e5,
                hp: ship.hull_propeller(n, v_s, g_als),
            };
            for k in 0..200 {
                let t = k as f64 / 200.0;
                let x = EngineState {
                    f_p: 0.3 + 0.6 * t,
                    p_s: 1.3e5 + 1.9e5 * t + 1e3 * (7.0 * t).sin(),
                    p_exh: 1.2e5 + 1.7e5 * t + 3e3 * (11.0 * t).cos(),
                    w_as: 1e5 * t,
                };
                let mut ev = Evaluation::default();
                let r = b.residuals(&x, &mut ev);
                let (state, sig) = (ev.state, ev.sig);
                let (state_ref, inputs) = steady_core(&ship, n, v_s, (g_als, g_als), &x);
                let (rates, sig_ref) = ship.core(&state_ref, &inputs);
                assert_eq!((state, sig), (state_ref, sig_ref));
                // Each rate times its scale (§1.12 step 2), formed as one factor.
                let r1 = rates.n * (2.0 * std::f64::consts::PI * pl.propeller.inertia / ship.q_mcr);
                let r2 = rates.p_s * (e.v_ar / (AIR.r * e.t_s) / e.g_nom);
                assert_eq!([r[0], r[1], r[2]], [r1, r2, rates.m_er * (1.0 / e.g_nom)]);
            }
        }
    }

    /// Every numeric field of the §4.1 record is checked for finiteness (the list of
    /// [`numeric_fields`] is the record's numeric fields, as serialised).
    #[test]
    fn numeric_fields_cover_the_record() {
        let s = study();
        let ship = Ship::new(&s.plant, "laden").unwrap();
        let req = PointRequest {
            mode: Mode::ShipSpeed(kn_to_mps(13.0)),
            beta: 0.2,
            law: AssistLaw::Droop,
        };
        let p = solve_pair(&ship, &req, None).unwrap().point;
        let serde_json::Value::Object(m) = serde_json::to_value(&p).unwrap() else {
            panic!("a point serialises to a map");
        };
        let mut serialised: Vec<&str> = m
            .iter()
            .filter(|(_, v)| v.is_number())
            .map(|(k, _)| k.as_str())
            .collect();
        let mut listed: Vec<&str> = numeric_fields(&p).iter().map(|(k, _)| *k).collect();
        serialised.sort_unstable();
        listed.sort_unstable();
        assert_eq!(serialised, listed);
        // The fast check of every point agrees with the named list: the first field, the last
        // before u_v and the last are each caught by name (u_v "∞" is not an error).
        assert!(all_finite(&p) && non_finite_fields(&p).is_empty());
        for (name, bad) in [
            ("beta", f64::NAN),
            ("P_bp", f64::NEG_INFINITY),
            ("P_ref", f64::INFINITY),
        ] {
            let mut q = p.clone();
            match name {
                "beta" => q.beta = bad,
                "P_bp" => q.P_bp = bad,
                _ => q.P_ref = bad,
            }
            assert!(!all_finite(&q));
            assert_eq!(non_finite_fields(&q), [name]);
        }
        let open = SteadyPoint {
            u_v: None,
            ..p.clone()
        };
        assert!(all_finite(&open));
    }
}
