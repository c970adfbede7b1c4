//! Transient scenarios as constraint checks (MODEL.md §4.5): switch the ALS on (and off) from the
//! β = 0 steady state and measure what the engine goes through.
//!
//! The run is integrated in segments of constant set points, restarting the integrator at every
//! set-point discontinuity (t_on, t_off) as §0.4 asks; output is sampled on a uniform 0.1 s grid,
//! on which every key figure is evaluated.

use serde::Serialize;

use crate::dynamics::{absolute_tolerances, idx, initial_state, DynamicPlant, SetPoints, Signals};
use crate::model::assist::AssistLaw;
use crate::model::control::ControlMode;
use crate::plant::Ship;
use crate::solve::ode::{integrate, IntegrationError, Options, Radau5, Stats};
use crate::solve::steady::{solve_point, Mode, PointRequest, SteadyError, SteadyPoint, Validity};
use crate::units::mps_to_kn;

/// Output sampling interval [s] (§0.4).
pub const OUTPUT_DT: f64 = 0.1;
/// Relative tolerance of the integration (§0.4: ≤ 1e-6).
pub const RTOL: f64 = 1e-6;

/// Largest step size after a switch-off, on [t_off, t_end] [s] (elsewhere [`H_MAX`]).
///
/// Without ALS flow the pipe's acoustic modes are almost undamped: at the end of the shipped
/// study's switch-off the least damped is ≈ −0.0014 ± 71.7j s⁻¹ (only laminar friction damps it;
/// the injector drop G|G| has zero slope at G = 0), against ≈ −0.42 ± 71.5j s⁻¹ with the ALS on
/// (`tests/transient_plant.rs`, `acoustic_modes_are_nearly_undamped_after_switch_off`). Radau5's error estimate is filtered by (I − γ₀hJ)⁻¹, which scales a mode's error by about
/// 1/(γ₀h|λ|); at the 10 s steps the slow ship tail would otherwise allow (h|λ| ≈ 700) the
/// estimate no longer sees the error the damped-out pipe oscillation leaves on the slow states,
/// and the switch-off key figures drifted by up to 4e-5 (P_s,max) against an rtol 1e-10 run.
/// With h ≤ 0.2 s (h|λ| ≤ 14) they agree to 1e-6 of their signal scales.
///
/// Measured against the rtol 1e-10 run (2026-12-16, shipped switch-off scenarios): the error of
/// the worst figure grows about as the cap cubed — 9.3e-7 at 0.2 s, 1.6e-5 at 0.5 s, 4.0e-5 at
/// 1 s, 4.3e-5 uncapped (P_s,max in mode V). From ≈ 25 s after the switch-off the last segment's
/// flow Q_N−1 oscillates about zero with a period of ≈ 2 s (≈ 240 sign changes up to 600 s), and
/// the air into the sea G_inj = max(Q_N−1, 0) has a kink at each: a Radau step across one loses
/// the method's order, and its error on the slow hull and speed states is what the cap bounds.
pub const H_MAX_OFF: f64 = 0.2;

/// Largest step size before a switch-off [s].
pub const H_MAX: f64 = 10.0;

/// What to simulate (a study's `[[scenario]]`, or one built by the optimiser).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioSpec {
    /// Name used in outputs.
    pub name: String,
    /// Control mode.
    pub mode: ControlMode,
    /// Assist law.
    pub law: AssistLaw,
    /// Ship speed of the initial steady state [m/s].
    pub speed: f64,
    /// Bleed fraction β while the ALS is on [-].
    pub beta: f64,
    /// Switch-on time t_on [s].
    pub t_on: f64,
    /// Switch-off time t_off [s], if the scenario switches off again.
    pub t_off: Option<f64>,
    /// End time [s].
    pub t_end: f64,
}

impl ScenarioSpec {
    /// The spec of a study's `[[scenario]]`.
    pub fn from_study(sc: &crate::study::Scenario) -> Self {
        ScenarioSpec {
            name: sc.name.clone(),
            mode: sc.mode,
            law: sc.assist,
            speed: sc.speed,
            beta: sc.bleed_fraction,
            t_on: sc.t_on,
            t_off: sc.t_off,
            t_end: sc.t_end,
        }
    }
}

/// Sampled time series of a run (one entry per 0.1 s).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Time [s].
    pub t: Vec<f64>,
    /// Engine speed [rev/s].
    pub n: Vec<f64>,
    /// Engine speed reference [rev/s].
    pub n_ref: Vec<f64>,
    /// Ship speed [m/s].
    pub v_s: Vec<f64>,
    /// Scavenge pressure [Pa].
    pub p_s: Vec<f64>,
    /// Exhaust receiver pressure [Pa].
    pub p_exh: Vec<f64>,
    /// Exhaust receiver temperature [K].
    pub t_exh: Vec<f64>,
    /// Compressor power [W].
    pub w_c: Vec<f64>,
    /// Turbine power [W].
    pub w_t: Vec<f64>,
    /// Assist power [W].
    pub w_as: Vec<f64>,
    /// Fuel rack [-].
    pub f_p: Vec<f64>,
    /// Fuel flow [kg/s].
    pub g_f: Vec<f64>,
    /// Cylinder air flow [kg/s].
    pub g_a: Vec<f64>,
    /// Air–fuel ratio [-].
    pub afr: Vec<f64>,
    /// Valve opening [-].
    pub u_v: Vec<f64>,
    /// Valve flow G_bp [kg/s].
    pub g_bp: Vec<f64>,
    /// ALS flow set point [kg/s].
    pub g_set: Vec<f64>,
    /// Air into the sea [kg/s].
    pub g_inj: Vec<f64>,
    /// Air-layer thickness [m].
    pub t_a: Vec<f64>,
    /// Brake power [W].
    pub p_b: Vec<f64>,
}

impl Series {
    /// Appends the sample at time `t` of the state `state` with its signals `sig`, at ALS flow
    /// set point `g_set`.
    fn push(&mut self, t: f64, state: &[f64], sig: &Signals, g_set: f64) {
        self.t.push(t);
        self.n.push(state[idx::N]);
        self.n_ref.push(sig.n_ref);
        self.v_s.push(state[idx::V_S]);
        self.p_s.push(state[idx::P_S]);
        self.p_exh.push(sig.core.p_exh);
        self.t_exh.push(state[idx::T_EXH]);
        self.w_c.push(state[idx::W_C]);
        self.w_t.push(sig.core.w_t);
        self.w_as.push(sig.w_as);
        self.f_p.push(sig.f_p);
        self.g_f.push(sig.core.cyl.g_f);
        self.g_a.push(sig.core.g_a);
        self.afr.push(sig.core.cyl.afr);
        self.u_v.push(state[idx::U_V]);
        self.g_bp.push(sig.g_bp);
        self.g_set.push(g_set);
        self.g_inj.push(sig.g_inj);
        self.t_a.push(sig.core.hp.t_a);
        self.p_b.push(sig.core.cyl.p_b);
    }
}

/// A transient limit, its value, margin and verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitCheck {
    /// Limit name.
    pub name: String,
    /// Value reached.
    pub value: f64,
    /// The limit.
    pub limit: f64,
    /// Distance to the limit, positive when it holds.
    pub margin: f64,
    /// Whether it holds.
    pub passed: bool,
}

/// The key figures of §4.5 for one run (JSON keys as the CLI prints them).
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyFigures {
    /// Scenario name.
    pub scenario: String,
    /// Lowest scavenge pressure on the evaluation window [Pa].
    pub P_s_min: f64,
    /// Highest scavenge pressure on the evaluation window [Pa] (meaningful for switch-off).
    pub P_s_max: f64,
    /// P_ref − P_s,min [Pa].
    pub P_s_dip: f64,
    /// Lowest air–fuel ratio [-].
    pub AFR_min: f64,
    /// Peak assist power [W].
    pub W_as_peak: f64,
    /// V_s(t_end) − V_s(0) [kn].
    pub dV_final_kn: f64,
    /// n(t_end) − n(0) [rev/s].
    pub dn_final: f64,
    /// (n(t_end) − n(0))/n_MCR [-].
    pub dn_final_rel: f64,
    /// max |n − n_ref|/n_MCR [-].
    pub max_dn_rel: f64,
    /// Settling time after the set-point change [s], against the steady state at the final set
    /// points; `None` if the last sample of the window is still outside the band (or the valve
    /// saturated, or that steady state could not be solved).
    pub t_settle: Option<f64>,
    /// Scavenge pressure of the steady state at the window's final set points P_s,ss [Pa] (the
    /// settling target, MODEL.md §4.5); left out when the steady solver found none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub P_s_target: Option<f64>,
    /// Longest time the valve stayed fully open while short of its set point (G_bp < 0.98 G_set),
    /// counted from t_on + 10 s [s].
    pub valve_saturated_s: f64,
    /// Right-hand-side evaluations (integrator + finite-difference Jacobians).
    pub n_rhs: usize,
    /// Jacobian evaluations.
    pub n_jac: usize,
    /// Every limit held.
    pub passed: bool,
    /// Names of the limits broken.
    pub violated: Vec<String>,
    /// Each limit with value and margin.
    pub limits: Vec<LimitCheck>,
}

/// Why a transient run did not complete.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransientError {
    /// The initial steady state could not be solved.
    #[error("initial steady state: {0}")]
    Initial(#[from] SteadyError),
    /// The integrator stopped.
    #[error("integration stopped: {0}")]
    Integration(#[from] IntegrationError),
    /// The scenario's times cannot be simulated.
    #[error("scenario {name}: {reason}")]
    Spec {
        /// Scenario name.
        name: String,
        /// What is wrong.
        reason: String,
    },
}

/// Longest scenario [s]: the 0.1 s output grid is kept in memory.
pub const MAX_T_END: f64 = 86_400.0;

/// Checks that the scenario's times leave at least one output sample after each set-point change
/// and that the run fits in memory.
fn check_spec(spec: &ScenarioSpec) -> Result<(), TransientError> {
    let last = spec.t_off.unwrap_or(spec.t_on);
    let ok = spec.t_on.is_finite()
        && spec.t_on >= 0.0
        && spec
            .t_off
            .is_none_or(|t| t.is_finite() && t >= spec.t_on + OUTPUT_DT)
        && spec.t_end.is_finite()
        && spec.t_end >= last + OUTPUT_DT
        && spec.t_end <= MAX_T_END
        && spec.speed.is_finite()
        && spec.speed > 0.0
        && spec.beta.is_finite()
        && spec.beta >= 0.0;
    if ok {
        Ok(())
    } else {
        Err(TransientError::Spec {
            name: spec.name.clone(),
            reason: format!(
                "needs 0 <= t_on, t_off >= t_on + {OUTPUT_DT} s, t_end >= last change + {OUTPUT_DT} s, t_end <= {MAX_T_END} s, speed > 0, beta >= 0 (got t_on {}, t_off {:?}, t_end {}, speed {}, beta {})",
                spec.t_on, spec.t_off, spec.t_end, spec.speed, spec.beta
            ),
        })
    }
}

/// A completed run.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The scenario.
    pub spec: ScenarioSpec,
    /// Sampled series.
    pub series: Series,
    /// Key figures of the last set-point change (t ≥ t_off for a switch-off, t ≥ t_on otherwise).
    pub figures: KeyFigures,
    /// For a switch-off scenario, the key figures of its switch-on part (t_on ≤ t < t_off).
    pub switch_on: Option<KeyFigures>,
    /// State at t_end.
    pub y_final: Vec<f64>,
    /// Work counters summed over the segments.
    pub stats: Stats,
}

/// Runs a scenario on `ship` (§4.5): steady β = 0 start, segments [0, t_on], [t_on, t_off],
/// [t_off, t_end], sampled every 0.1 s, at the §0.4 tolerance [`RTOL`]. Steps are at most
/// [`H_MAX`] long, and at most [`H_MAX_OFF`] after a switch-off.
pub fn run(ship: &Ship, spec: &ScenarioSpec, validity: &Validity) -> Result<Run, TransientError> {
    run_with_rtol(ship, spec, validity, RTOL)
}

/// As [`run`] with relative tolerance `rtol`; the §1.11 absolute tolerances are scaled by
/// `rtol`/[`RTOL`] (a tight reference run for accuracy checks).
pub fn run_with_rtol(
    ship: &Ship,
    spec: &ScenarioSpec,
    validity: &Validity,
    rtol: f64,
) -> Result<Run, TransientError> {
    check_spec(spec)?;
    let pl = ship.plant;
    let base = solve_point(
        ship,
        &PointRequest {
            mode: Mode::ShipSpeed(spec.speed),
            beta: 0.0,
            law: AssistLaw::None,
        },
        None,
        None,
        validity,
    )?;
    let g_on = spec.beta * pl.engine.g_nom;
    let mut set = SetPoints {
        mode: spec.mode,
        law: spec.law,
        n_ref0: base.n_e,
        v_set: base.V_s,
        p_ref: base.P_s,
        g_set: 0.0,
    };
    let mut bounds = vec![
        (0.0, spec.t_on, 0.0),
        (spec.t_on, spec.t_off.unwrap_or(spec.t_end), g_on),
    ];
    if let Some(t_off) = spec.t_off {
        bounds.push((t_off, spec.t_end, 0.0));
    }
    // The uniform 0.1 s grid, ending exactly at t_end (appended if t_end is off the grid).
    let steps = (spec.t_end / OUTPUT_DT + 1e-9).floor() as usize;
    let mut grid: Vec<f64> = (0..=steps).map(|k| k as f64 * OUTPUT_DT).collect();
    if grid.last().is_some_and(|&t| spec.t_end - t > 1e-9) {
        grid.push(spec.t_end);
    }
    let scale = rtol / RTOL;
    let atol = absolute_tolerances(ship)
        .into_iter()
        .map(|a| a * scale)
        .collect();
    let mut options = Options::new(rtol, atol);
    let mut y = initial_state(ship, &base);
    let mut stats = Stats::default();
    let mut series = Series::default();
    for (seg, &(t0, t1, g_set)) in bounds.iter().enumerate() {
        set.g_set = g_set;
        let plant = DynamicPlant::new(ship, set);
        let times: Vec<f64> = grid
            .iter()
            .copied()
            .filter(|&t| t <= t1 + 1e-9 && (seg == 0 || t > t0 + 1e-9))
            .map(|t| t.min(t1))
            .collect();
        // After a switch-off the pipe's acoustic modes ring almost undamped: cap the step.
        options.h_max = if seg == 2 { H_MAX_OFF } else { H_MAX };
        let mut record =
            |t: f64, state: &[f64]| series.push(t, state, &plant.signals(state), g_set);
        y = integrate_segment(
            &plant,
            &options,
            (t0, &y),
            t1,
            &times,
            &mut stats,
            &mut record,
        )?;
    }
    let last = series.t.len() - 1;
    let t_change = spec.t_off.unwrap_or(spec.t_on);
    // Settling targets: the steady states at the final set points of each window (same mode,
    // assist law and P_ref), from the steady solver.
    let target_on = final_steady(ship, spec, &base, spec.beta, validity);
    let target_off = final_steady(ship, spec, &base, 0.0, validity);
    let window = Window {
        t_change,
        last,
        t_on: spec.t_on,
        p_target: if spec.t_off.is_some() {
            target_off
        } else {
            target_on
        },
    };
    let figures = key_figures(ship, spec, &series, &window, base.P_s, g_on, &stats);
    // The switch-on part of a switch-off scenario: window [t_on, t_off), judged against the state
    // just before the switch-off.
    let switch_on = spec.t_off.map(|t_off| {
        let end = series
            .t
            .iter()
            .rposition(|&t| t < t_off - 1e-9)
            .unwrap_or(0);
        let window = Window {
            t_change: spec.t_on,
            last: end,
            t_on: spec.t_on,
            p_target: target_on,
        };
        let mut f = key_figures(ship, spec, &series, &window, base.P_s, g_on, &stats);
        f.scenario = format!("{}/switch-on", spec.name);
        f
    });
    Ok(Run {
        spec: spec.clone(),
        series,
        figures,
        switch_on,
        y_final: y,
        stats,
    })
}

/// Most clamp events located per segment; beyond it the segment is finished by plain stepping
/// (error control alone), so a chattering clamp cannot stall a run.
pub const MAX_EVENTS: usize = 50;

/// Width to which a clamp event is located [s].
const EVENT_TOL: f64 = 1e-9;

/// Switching functions within this fraction of their scale
/// ([`DynamicPlant::switching_scales`]) are round-off: at the β = 0 rest point the astatic
/// assist's unclamped output K_pa·(P_ref − P_s) + I_a is zero but for the round-off the integral
/// collects, a few µW (1e-12 of W_as,max) that change sign from step to step.
const SWITCHING_NOISE: f64 = 1e-9;

/// Index of the first switching function whose sign differs between `a` and `b` and which is
/// outside the round-off band `noise` at one of them at least: a clamp that engages and releases
/// within round-off of its limit changes the right-hand side by round-off, and locating such
/// "events" would only stall the run on a rest point.
fn sign_change(a: &[f64; 6], b: &[f64; 6], noise: &[f64; 6]) -> Option<usize> {
    (0..6).position(|i| (a[i] > 0.0) != (b[i] > 0.0) && a[i].abs().max(b[i].abs()) > noise[i])
}

/// Integrates one segment of constant set points like [`integrate`], but restarts the integrator
/// at every point where a controller clamp engages or releases (a kink of the right-hand side,
/// e.g. the droop command reaching zero after a switch-off): the crossing of the switching
/// function ([`crate::dynamics::Signals::switching`]) is bracketed by the accepted steps, located
/// to 1e-9 s by the Illinois method on fresh integrations from the step before it (which never
/// step across the kink), and the integration restarts there. Without it a Radau step straddling
/// the kink loses the method's order and the result depends on where the steps happen to fall.
/// Sign changes within round-off of the limit ([`SWITCHING_NOISE`]) are not events.
fn integrate_segment(
    plant: &DynamicPlant,
    options: &Options,
    (t0, y0): (f64, &[f64]),
    t1: f64,
    times: &[f64],
    stats: &mut Stats,
    record: &mut dyn FnMut(f64, &[f64]),
) -> Result<Vec<f64>, IntegrationError> {
    let noise = plant.switching_scales().map(|s| SWITCHING_NOISE * s);
    let mut out = Samples {
        plant,
        options,
        times,
        done: 0,
        stats,
        record,
    };
    let (mut t_start, mut y_start) = (t0, y0.to_vec());
    let slack = 16.0 * f64::EPSILON * t0.abs().max(t1.abs());
    // Samples at the start of the segment are the initial state itself.
    while out.done < times.len() && times[out.done] <= t0 + slack {
        (out.record)(times[out.done], y0);
        out.done += 1;
    }
    for _ in 0..MAX_EVENTS {
        if t_start >= t1 {
            break;
        }
        let mut stepper = Radau5::new(plant, options, t_start, &y_start, t1)?;
        let (mut t_prev, mut y_prev) = (t_start, y_start.clone());
        let mut g_prev = plant.signals(&y_prev).switching;
        let mut sample = vec![0.0; y0.len()];
        let mut crossing = None;
        while !stepper.is_finished() {
            stepper.step()?;
            let g = plant.signals(stepper.y()).switching;
            if let Some(i) = sign_change(&g_prev, &g, &noise) {
                crossing = Some((i, stepper.t()));
                break;
            }
            while out.done < times.len() && times[out.done] <= stepper.t() {
                stepper.interpolate(times[out.done], &mut sample)?;
                (out.record)(times[out.done], &sample);
                out.done += 1;
            }
            t_prev = stepper.t();
            y_prev.copy_from_slice(stepper.y());
            g_prev = g;
        }
        *out.stats += *stepper.stats();
        let Some((i, t_cross)) = crossing else {
            return Ok(stepper.y().to_vec());
        };
        drop(stepper);
        let from = (t_prev, y_prev.as_slice(), g_prev[i]);
        (t_start, y_start) = out.locate_event(from, i, t_cross)?;
    }
    // Past MAX_EVENTS (or at t1 already): plain stepping to the end.
    let rest: Vec<f64> = times[out.done..]
        .iter()
        .map(|&t| t.clamp(t_start, t1))
        .collect();
    out.integrate((t_start, &y_start), t1, &rest)
}

/// The output samples of one segment: the grid, how many of it are recorded, and where to.
struct Samples<'a, 'r> {
    plant: &'a DynamicPlant<'a>,
    options: &'a Options,
    times: &'a [f64],
    /// Samples recorded so far (`times[..done]`).
    done: usize,
    stats: &'a mut Stats,
    record: &'a mut (dyn FnMut(f64, &[f64]) + 'r),
}

impl Samples<'_, '_> {
    /// Integrates afresh from `(t, y)` to `t_end`, records the states at `at` (the next samples
    /// of the grid, possibly clamped into the interval) and returns the final state.
    fn integrate(
        &mut self,
        (t, y): (f64, &[f64]),
        t_end: f64,
        at: &[f64],
    ) -> Result<Vec<f64>, IntegrationError> {
        let sol = integrate(self.plant, self.options, t, y, t_end, at)?;
        *self.stats += sol.stats;
        for state in &sol.states {
            (self.record)(self.times[self.done], state);
            self.done += 1;
        }
        Ok(sol.y_final)
    }

    /// Locates the root of switching function `i` in (t_prev, t_cross] by the Illinois method,
    /// integrating afresh from the last accepted step before it, `from = (t_prev, y_prev,
    /// g_i(y_prev))`; records the samples up to it and returns the restart point.
    fn locate_event(
        &mut self,
        (t_prev, y_prev, g_prev): (f64, &[f64], f64),
        i: usize,
        t_cross: f64,
    ) -> Result<(f64, Vec<f64>), IntegrationError> {
        let mut reach = |t: f64| -> Result<(f64, Vec<f64>), IntegrationError> {
            let y = self.integrate((t_prev, y_prev), t, &[])?;
            Ok((self.plant.signals(&y).switching[i], y))
        };
        let (mut a, mut ga) = (t_prev, g_prev);
        let (mut b, (mut gb, mut yb)) = (t_cross, reach(t_cross)?);
        // If the fresh integration does not confirm the crossing the step end is taken as is.
        if (ga > 0.0) != (gb > 0.0) {
            let mut side = 0;
            for _ in 0..100 {
                if b - a <= EVENT_TOL {
                    break;
                }
                let c = (a * gb - b * ga) / (gb - ga);
                let c = if c > a && c < b { c } else { 0.5 * (a + b) };
                let (gc, yc) = reach(c)?;
                if (gc > 0.0) == (gb > 0.0) {
                    (b, gb, yb) = (c, gc, yc);
                    if side == -1 {
                        ga *= 0.5;
                    }
                    side = -1;
                } else {
                    (a, ga) = (c, gc);
                    if side == 1 {
                        gb *= 0.5;
                    }
                    side = 1;
                }
            }
            // Samples up to the event, from a clean integration that ends there.
            let upto: Vec<f64> = self.times[self.done..]
                .iter()
                .copied()
                .take_while(|&t| t <= b)
                .collect();
            if !upto.is_empty() {
                self.integrate((t_prev, y_prev), b, &upto)?;
            }
        }
        // Samples already due at the restart point (a crossing not confirmed above).
        while self.done < self.times.len() && self.times[self.done] <= b {
            let at = [self.times[self.done]];
            self.integrate((t_prev, y_prev), b, &at)?;
        }
        Ok((b, yb))
    }
}

/// The steady state at a window's final set points (MODEL.md §4.5 settling target): the scenario's
/// mode (engine speed n_ref0 = n(0) in mode N, ship speed V_set = V_s(0) in mode V), assist law and
/// P_ref = P_s(0), at bleed fraction `beta`, solved by the steady solver (the same equations).
fn final_steady(
    ship: &Ship,
    spec: &ScenarioSpec,
    base: &SteadyPoint,
    beta: f64,
    validity: &Validity,
) -> Option<f64> {
    let mode = match spec.mode {
        ControlMode::EngineSpeed => Mode::EngineSpeed(base.n_e),
        ControlMode::ShipSpeed => Mode::ShipSpeed(base.V_s),
    };
    let req = PointRequest {
        mode,
        beta,
        law: spec.law,
    };
    solve_point(
        ship,
        &req,
        Some(base.P_s),
        Some(&base.engine_state),
        validity,
    )
    .ok()
    .map(|p| p.P_s)
}

/// The part of a run the key figures are taken on.
struct Window {
    /// Time of the set-point change the window judges (t_on or t_off) [s].
    t_change: f64,
    /// Index of the window's last sample.
    last: usize,
    /// Switch-on time [s] (the valve-saturation clock starts at t_on + 10 s).
    t_on: f64,
    /// Settling target P_s,ss [Pa].
    p_target: Option<f64>,
}

/// The valve counts as fully open within this distance of its stop: the actuator is a first-order
/// lag, so u_v reaches 1 only asymptotically (0.999 is reached 6.9 τ_v after the command saturates).
pub const VALVE_OPEN: f64 = 0.999;

/// Grace time after t_on, and the longest time the valve may stay saturated [s] (§4.5).
pub const VALVE_SATURATION_S: f64 = 10.0;

/// Key figures of §4.5 on the 0.1 s grid, on the window from `window.t_change` [s] to the sample
/// index `window.last`. "Final" values are taken at the window's last sample.
///
/// Settling (revised 2026-12-16): the first sample after the last one violating
/// |P_s − P_s,ss| ≤ 0.01 P_s,ss and |G_bp − G_set| ≤ 0.02 β G_nom, minus the set-point change,
/// where P_s,ss is the steady state at the final set points (`window.p_target`) and the flow band
/// is 2 % of the switched-on set point β G_nom (also around 0 after a switch-off). If the window's
/// last sample still violates the band the run is "not settled" (`None`, limit broken).
///
/// Valve saturation: the valve fully open (u_v ≥ [`VALVE_OPEN`]) while G_bp < 0.98 G_set for longer
/// than 10 s after t_on + 10 s breaks `valve_saturated`; the plant cannot deliver the air, which is
/// not a settling failure, so the settling check is then left out.
fn key_figures(
    ship: &Ship,
    spec: &ScenarioSpec,
    s: &Series,
    window: &Window,
    p_ref: f64,
    g_on: f64,
    stats: &Stats,
) -> KeyFigures {
    let pl = ship.plant;
    let lim = &pl.limits;
    let n_mcr = pl.engine.n_mcr;
    let (t_change, last) = (window.t_change, window.last);
    let samples: Vec<usize> = (0..=last).filter(|&k| s.t[k] >= t_change - 1e-9).collect();
    let fold = |v: &[f64], init: f64, f: fn(f64, f64) -> f64| {
        samples.iter().fold(init, |a, &k| f(a, v[k]))
    };
    let p_min = fold(&s.p_s, f64::INFINITY, f64::min);
    let p_max = fold(&s.p_s, f64::NEG_INFINITY, f64::max);
    let afr_min = fold(&s.afr, f64::INFINITY, f64::min);
    let w_peak = fold(&s.w_as, 0.0, f64::max);
    let max_dn = samples
        .iter()
        .map(|&k| (s.n[k] - s.n_ref[k]).abs() / n_mcr)
        .fold(0.0, f64::max);
    // Valve saturation: longest stretch with the valve open and the flow short.
    let mut saturated = 0.0_f64;
    let mut since: Option<f64> = None;
    for &k in &samples {
        let short = s.t[k] >= window.t_on + VALVE_SATURATION_S - 1e-9
            && s.g_set[k] > 0.0
            && s.u_v[k] >= VALVE_OPEN
            && s.g_bp[k] < 0.98 * s.g_set[k];
        if short {
            let t0 = *since.get_or_insert(s.t[k]);
            saturated = saturated.max(s.t[k] - t0);
        } else {
            since = None;
        }
    }
    let valve = check("valve_saturated", saturated, VALVE_SATURATION_S, false);
    let flow_band = 0.02 * g_on;
    let t_settle = window.p_target.and_then(|p_ss| {
        let violates = |k: usize| {
            (s.p_s[k] - p_ss).abs() > 0.01 * p_ss || (s.g_bp[k] - s.g_set[k]).abs() > flow_band
        };
        match samples.iter().rev().find(|&&k| violates(k)).copied() {
            None => Some(0.0),
            Some(k) if k < last => Some(s.t[k + 1] - t_change),
            Some(_) => None,
        }
    });
    let dip = p_ref - p_min;
    let mut limits = vec![
        check("scavenge_dip", dip, lim.dps_max_tr, false),
        check("afr_min_transient", afr_min, lim.afr_min_tr, true),
        check("speed_deviation", max_dn, lim.dn_max_tr, false),
    ];
    let t_settle = if valve.passed {
        // Never settled: the value is the whole window (a lower bound), and the check fails.
        let mut settle = check(
            "settling_time",
            t_settle.unwrap_or(s.t[last] - t_change),
            lim.t_settle_max,
            false,
        );
        settle.passed &= t_settle.is_some();
        limits.push(settle);
        t_settle
    } else {
        None
    };
    limits.push(valve);
    let violated: Vec<String> = limits
        .iter()
        .filter(|l| !l.passed)
        .map(|l| l.name.clone())
        .collect();
    KeyFigures {
        scenario: spec.name.clone(),
        P_s_min: p_min,
        P_s_max: p_max,
        P_s_dip: dip,
        AFR_min: afr_min,
        W_as_peak: w_peak,
        dV_final_kn: mps_to_kn(s.v_s[last] - s.v_s[0]),
        dn_final: s.n[last] - s.n[0],
        dn_final_rel: (s.n[last] - s.n[0]) / n_mcr,
        max_dn_rel: max_dn,
        t_settle,
        P_s_target: window.p_target,
        valve_saturated_s: saturated,
        n_rhs: stats.n_rhs + stats.n_rhs_jac,
        n_jac: stats.n_jac,
        passed: violated.is_empty(),
        violated,
        limits,
    }
}

/// A limit check: `at_least` limits hold when value ≥ limit, the others when value ≤ limit.
fn check(name: &str, value: f64, limit: f64, at_least: bool) -> LimitCheck {
    let margin = if at_least {
        value - limit
    } else {
        limit - value
    };
    LimitCheck {
        name: name.into(),
        value,
        limit,
        margin,
        passed: margin >= 0.0,
    }
}

/// The key figures as a readable block for the terminal.
pub fn figures_text(f: &KeyFigures) -> String {
    let mut s = format!(
        "scenario {}: {}\n",
        f.scenario,
        if f.passed {
            "passed".to_string()
        } else {
            format!("FAILED ({})", f.violated.join(", "))
        }
    );
    s.push_str(&format!(
        "  P_s min {:.4} bar (dip {:.4} bar), P_s max {:.4} bar, AFR min {:.2}, W_as peak {:.1} kW\n",
        f.P_s_min / 1e5,
        f.P_s_dip / 1e5,
        f.P_s_max / 1e5,
        f.AFR_min,
        f.W_as_peak / 1e3
    ));
    s.push_str(&format!(
        "  dV final {:+.4} kn, dn final {:+.5} rev/s ({:+.3} % n_MCR), max |n - n_ref| {:.3} % n_MCR, settling {}\n",
        f.dV_final_kn,
        f.dn_final,
        100.0 * f.dn_final_rel,
        100.0 * f.max_dn_rel,
        f.t_settle.map_or("not settled".to_string(), |t| format!("{t:.1} s"))
    ));
    for l in &f.limits {
        s.push_str(&format!(
            "  {:<20} value {:>12.5} limit {:>12.5} margin {:>12.5} {}\n",
            l.name,
            l.value,
            l.limit,
            l.margin,
            if l.passed { "ok" } else { "VIOLATED" }
        ));
    }
    s.push_str(&format!(
        "  work: {} RHS evaluations, {} Jacobians\n",
        f.n_rhs, f.n_jac
    ));
    s
}
