//! Stiff integrator for the dynamic plant: Radau IIA of order 5 (Hairer–Wanner RADAU5 design).
//!
//! # Why this method
//!
//! The dynamic plant (MODEL.md §1.11) is stiff — receivers and pipe friction have rates
//! 0.3–15 s⁻¹, the ship ~1/500 s⁻¹ — *and* it has a lightly damped pipe acoustic mode with
//! eigenvalue ≈ −0.47 ± 71.6j s⁻¹, i.e. only ≈0.4° away from the imaginary axis.
//!
//! * **A-stability is needed near the imaginary axis.** BDF of order 3, 4, 5 is only
//!   A(α)-stable with α ≈ 86°, 73°, 51°: the sector it is stable in excludes a wedge around the
//!   imaginary axis. An eigenvalue at 89.6° from the negative real axis lies outside that sector
//!   for any order ≥ 3 unless |hλ| is tiny, so a variable-order BDF code is forced either to
//!   order ≤ 2 (low accuracy per step, many steps for the 600 s ship transient) or to steps of
//!   a few milliseconds for the whole run (the reference saw ≈ 200,000 RHS evaluations with
//!   scipy BDF against ≈ 1,000 with Radau).
//! * **L-stability is needed for the stiff part.** Radau IIA is A-stable (its stability region
//!   contains the whole left half-plane, so the acoustic mode is damped for every step size)
//!   and its stability function vanishes at infinity (R(∞) = 0): fast friction and receiver
//!   modes are annihilated in one large step instead of ringing, as they would with the
//!   trapezoidal rule or any A- but not L-stable method.
//! * **High order at large steps.** The 3-stage Radau IIA method has classical order 5 and
//!   stage order 3; once the acoustic transient has decayed the slow ship and controller
//!   dynamics are followed with steps of seconds to tens of seconds.
//!
//! # Why not a library
//!
//! diffsol 0.19 (the well-kept Rust stiff solver suite) was measured against this integrator on
//! this machine, at rtol 1e-6 with the same atol and an analytic Jacobian–vector product:
//! on Robertson to 4e5 its ESDIRK34 needed 4,035 RHS calls (error 6.3e-6) and TR-BDF2 5,293
//! (2.9e-5) against 1,570 here (1.1e-8), 375 µs and 545 µs against 100 µs; on the acoustic mode
//! (−0.47 ± 71.6j, 20 s on a 0.1 s grid) ESDIRK34 took 77,877 calls and 8.9 ms (error 8.9e-5)
//! against 26,098 calls and 1.2 ms (1.6e-6) here, and its BDF, though cheaper (15,077 calls),
//! was 26 times less accurate. This method is kept: it is correct to the tolerance and faster on
//! the problems that matter for the plant, and it keeps the model's faults (`Result`) in the
//! right-hand side, which diffsol's closures cannot return.
//!
//! # Algorithm (as in RADAU5, Hairer & Wanner, *Solving ODEs II*, §IV.8)
//!
//! * The collocation system is solved by simplified Newton iteration with the eigenvalue
//!   transformation of the Radau matrix: one real n×n system (γ/h·I − J) and one complex n×n
//!   system ((α + iβ)/h·I − J) per iteration, both LU-factorised once per step size. When the
//!   Jacobian pattern names a band ([`JacobianPattern::with_band`], the plant's pipe) the
//!   factorisation is banded LU of that block and dense LU of the Schur complement of the rest;
//!   otherwise dense LU with partial pivoting.
//!   The Newton start is the extrapolated collocation polynomial of the previous step.
//! * The error estimate is the embedded order-3 estimate of RADAU5 with the (γ₀) term,
//!   `err = (γ₀h)⁻¹·(I/(γ₀h) − J)⁻¹·(γ₀h·f(t,y) + e₁z₁ + e₂z₂ + e₃z₃)` in RADAU5's scaling, and a
//!   second, filtered evaluation after a rejection or on the first step.
//! * Step sizes follow the Gustafsson predictive controller; the step is kept (and the LU
//!   factors reused) when the new size is within [1, 1.2] times the old one.
//! * The Jacobian is reused across steps while Newton converges fast (contraction
//!   θ ≤ [`Options::jacobian_theta`]) and refreshed after slow convergence or a rejection with
//!   a stale Jacobian; the LU factors are reused while the step size is unchanged.
//! * Like RADAU5, user tolerances are mapped to internal ones, `rtol' = 0.1·rtol^(2/3)`,
//!   `atol' = atol·rtol'/rtol`: the order-3 estimate then makes the *global* error of the
//!   order-5 solution roughly proportional to `rtol` (see the tests in `tests/ode_integrator.rs`).
//! * Dense output is the collocation polynomial of each accepted step (order 3 uniformly,
//!   exact at the step ends), used to fill the caller's output grid.
//!
//! # Cost on the plant
//!
//! Counted 2026-12-20 (shipped study, laden 13 kn, β 0 → 0.2 at 20 s, droop): a 600 s switch-on
//! makes 1,021 / 1,055 RHS evaluations (104 / 117 of them in finite-difference Jacobians),
//! 8 / 9 Jacobians, 71 / 73 factorisation pairs and 139 steps in modes N / V. The transient
//! driver's location of a controller clamp integrates afresh from the step before the kink to
//! each trial point; [`integrate_from`] lets those trials share f, the Jacobian and the first step
//! at their common start ([`StartPoint`]), which saved 35 of 43 Jacobians, bit for bit the same
//! results. Of the instructions of a run (callgrind) about 40 % are now the plant core's signals
//! at the 6,001 output samples, 23 % the right-hand side (most of it the pipe's friction
//! factors) and 16 % the structured LU factorisations and solves; before, 63 / 65 million
//! instructions a run, now 50 / 51 million. With a switch-off at 320 s the step cap after the
//! switch-off (`transient::H_MAX_OFF`) makes it ≈ 1,600 steps.
//!
//! # Model faults
//!
//! [`OdeSystem::rhs`] returns a [`ModelFault`] when the model cannot be evaluated (for the plant
//! e.g. "J out of B-series range"); non-finite derivatives are turned into faults by the
//! integrator. A fault inside a step (a Newton iterate or a trial end point) rejects the step
//! and halves it, as RADAU5 does for an unexpected rejection; after ten consecutive such
//! rejections the integration stops with [`IntegrationError::Model`]. A fault at the initial
//! point, or in the Jacobian at an accepted state, stops it at once. NaN never reaches the
//! solution.
//!
//! # Segments
//!
//! [`integrate`] integrates one smooth segment `[t0, t_end]` and ends exactly at `t_end`; the
//! caller restarts it at every set-point discontinuity (MODEL.md §0.4) with the final state.
//! [`Radau5`] is the same integrator as a stepper (one accepted step per call).

mod jacobian;
mod linear;
mod radau5;
mod tableau;

use nalgebra::DMatrix;
use thiserror::Error;

pub use jacobian::{
    finite_difference_jacobian, grouped_finite_difference_jacobian, JacobianContext,
    JacobianPattern,
};
pub use radau5::{Radau5, StartPoint};

/// A model evaluation that failed, with the model's reason (e.g. "J out of B-series range").
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{reason}")]
pub struct ModelFault {
    /// Human-readable reason, reported in [`IntegrationError::Model`].
    pub reason: String,
}

impl ModelFault {
    /// A fault with the given reason.
    pub fn new(reason: impl Into<String>) -> Self {
        Self {
            reason: reason.into(),
        }
    }
}

/// An explicit first-order system `dy/dt = f(t, y)` of fixed dimension.
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dydt` (both of length [`OdeSystem::dim`]).
    ///
    /// Return a [`ModelFault`] where the model is not defined; the integrator treats it (and
    /// any NaN or infinite entry of `dydt`) as a failed evaluation, never as a result.
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault>;

    /// Writes the Jacobian ∂f/∂y at `(t, y)` into the `dim × dim` matrix `jac`.
    ///
    /// `ctx` carries `f(t, y)` (already evaluated) and typical state magnitudes, which set the
    /// finite-difference increments. The default is a forward-difference Jacobian: grouped
    /// (Curtis–Powell–Reid) when [`OdeSystem::jacobian_pattern`] returns a pattern, dense
    /// otherwise. Override with an analytic Jacobian where one is available.
    fn jacobian(
        &self,
        t: f64,
        y: &[f64],
        ctx: &JacobianContext<'_>,
        jac: &mut DMatrix<f64>,
    ) -> Result<(), ModelFault> {
        match self.jacobian_pattern() {
            Some(pattern) => grouped_finite_difference_jacobian(self, t, y, pattern, ctx, jac),
            None => finite_difference_jacobian(self, t, y, ctx, jac),
        }
    }

    /// The structural non-zeros of the Jacobian, if known; used by the default
    /// [`OdeSystem::jacobian`] to perturb structurally independent columns together.
    fn jacobian_pattern(&self) -> Option<&JacobianPattern> {
        None
    }
}

/// Integrator settings. Build with [`Options::new`] or [`Options::uniform`] and adjust the
/// public fields; every run validates them ([`Options::validate`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Relative tolerance, `10·ε < rtol < 1` (MODEL.md §0.4 asks for ≤ 1e-6).
    pub rtol: f64,
    /// Absolute tolerance per state, each finite and > 0. `atol/rtol` is taken as the state's
    /// typical magnitude, the floor of its finite-difference increment scale.
    pub atol: Vec<f64>,
    /// First step size (> 0, finite); `None` selects it from `f(t0, y0)` (Hairer's heuristic).
    pub h0: Option<f64>,
    /// Largest step size, > 0 (`f64::INFINITY` for no limit).
    pub h_max: f64,
    /// Largest number of attempted steps (accepted and rejected) per run, ≥ 1.
    pub max_steps: usize,
    /// Newton contraction rate above which the Jacobian is re-evaluated after an accepted
    /// step (RADAU5's `WORK(3)`), in [0, 1); 0 re-evaluates it after every step. Hairer's
    /// advice: about 0.001 for a cheap (analytic, small) Jacobian, 0.1 when a Jacobian costs
    /// many RHS evaluations, as the default finite-difference one does (`dim()` of them, or one
    /// per column group).
    pub jacobian_theta: f64,
}

impl Options {
    /// Tolerances as given; automatic first step, no step limit, at most 100,000 steps,
    /// `jacobian_theta` 0.1 (suits finite-difference Jacobians).
    pub fn new(rtol: f64, atol: Vec<f64>) -> Self {
        Self {
            rtol,
            atol,
            h0: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            jacobian_theta: 0.1,
        }
    }

    /// As [`Options::new`] with the same absolute tolerance for all `dim` states.
    pub fn uniform(dim: usize, rtol: f64, atol: f64) -> Self {
        Self::new(rtol, vec![atol; dim])
    }

    /// Checks every field against its documented range for a system of dimension `dim`.
    pub fn validate(&self, dim: usize) -> Result<(), IntegrationError> {
        let invalid = |reason: String| Err(IntegrationError::InvalidInput { reason });
        if !(self.rtol.is_finite() && self.rtol > 10.0 * f64::EPSILON && self.rtol < 1.0) {
            return invalid(format!("rtol = {} must lie in (10·eps, 1)", self.rtol));
        }
        if self.atol.len() != dim {
            return invalid(format!(
                "atol has {} entries, the system has {dim} states",
                self.atol.len()
            ));
        }
        if let Some((i, a)) = self
            .atol
            .iter()
            .enumerate()
            .find(|(_, a)| !(a.is_finite() && **a > 0.0))
        {
            return invalid(format!("atol[{i}] = {a} must be finite and > 0"));
        }
        if let Some(h0) = self.h0 {
            if !(h0.is_finite() && h0 > 0.0) {
                return invalid(format!("h0 = {h0} must be finite and > 0"));
            }
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return invalid(format!("h_max = {} must be > 0", self.h_max));
        }
        if self.max_steps == 0 {
            return invalid("max_steps must be at least 1".to_owned());
        }
        if !(0.0..1.0).contains(&self.jacobian_theta) {
            return invalid(format!(
                "jacobian_theta = {} must lie in [0, 1)",
                self.jacobian_theta
            ));
        }
        Ok(())
    }
}

/// Work counters of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations by the integrator (stages, error estimate, step start,
    /// first-step heuristic); finite-difference Jacobian evaluations are in `n_rhs_jac`.
    pub n_rhs: usize,
    /// Right-hand-side evaluations made by this module's finite-difference Jacobians.
    pub n_rhs_jac: usize,
    /// Jacobian evaluations.
    pub n_jac: usize,
    /// Factorisations of the iteration matrices (one real and one complex LU each).
    pub n_lu: usize,
    /// Attempted steps (accepted, rejected by the error test, or abandoned in Newton).
    pub n_steps: usize,
    /// Accepted steps.
    pub n_accepted: usize,
    /// Steps rejected by the error test.
    pub n_rejected: usize,
}

impl std::ops::AddAssign for Stats {
    /// Sums the counters, e.g. over the segments of a run.
    fn add_assign(&mut self, other: Self) {
        self.n_rhs += other.n_rhs;
        self.n_rhs_jac += other.n_rhs_jac;
        self.n_jac += other.n_jac;
        self.n_lu += other.n_lu;
        self.n_steps += other.n_steps;
        self.n_accepted += other.n_accepted;
        self.n_rejected += other.n_rejected;
    }
}

/// Why an integration stopped early. Every variant raised after the start carries the
/// [`Stats`] so far and `t`, the time of the last accepted state.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IntegrationError {
    /// Options, initial state, interval or output grid are invalid.
    #[error("invalid integrator input: {reason}")]
    InvalidInput {
        /// What is wrong.
        reason: String,
    },
    /// The error test kept failing down to the smallest resolvable step.
    #[error("step size too small at t = {t} (h = {h:e})")]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// Step size at which it gave up.
        h: f64,
        /// Work so far.
        stats: Stats,
    },
    /// The model could not be evaluated (a [`ModelFault`] or a non-finite value) and shrinking
    /// the step did not help.
    #[error("model fault at t = {t}: {reason}")]
    Model {
        /// Time reached.
        t: f64,
        /// The model's reason, with the evaluation time.
        reason: String,
        /// Work so far.
        stats: Stats,
    },
    /// [`Options::max_steps`] attempted steps were not enough.
    #[error("maximum number of steps ({max_steps}) reached at t = {t}")]
    MaxSteps {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
        /// Work so far.
        stats: Stats,
    },
    /// The simplified Newton iteration did not converge, even with fresh Jacobians and ten
    /// successive step halvings (or, with fixed steps, at all).
    #[error("Newton iteration failed to converge at t = {t} (h = {h:e})")]
    NewtonFailure {
        /// Time reached.
        t: f64,
        /// Last step size tried.
        h: f64,
        /// Work so far.
        stats: Stats,
    },
    /// The iteration matrix was exactly singular five times in a row.
    #[error("singular iteration matrix at t = {t} (h = {h:e})")]
    SingularMatrix {
        /// Time reached.
        t: f64,
        /// Last step size tried.
        h: f64,
        /// Work so far.
        stats: Stats,
    },
}

impl IntegrationError {
    /// The work counters at the failure (`None` for [`IntegrationError::InvalidInput`]).
    pub fn stats(&self) -> Option<&Stats> {
        match self {
            Self::InvalidInput { .. } => None,
            Self::StepSizeTooSmall { stats, .. }
            | Self::Model { stats, .. }
            | Self::MaxSteps { stats, .. }
            | Self::NewtonFailure { stats, .. }
            | Self::SingularMatrix { stats, .. } => Some(stats),
        }
    }
}

/// Result of one integration run.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The requested output times (a copy of `output_times`).
    pub times: Vec<f64>,
    /// `states[k]` is the state at `times[k]` (dense output of the accepted step containing it).
    pub states: Vec<Vec<f64>>,
    /// Final time, exactly `t_end`.
    pub t_final: f64,
    /// State at `t_final`, the initial state of the next segment.
    pub y_final: Vec<f64>,
    /// Work counters.
    pub stats: Stats,
}

/// Integrates `system` from `(t0, y0)` to `t_end` with error control and returns the states at
/// `output_times` and at `t_end`.
///
/// `output_times` must be non-decreasing and inside `[t0, t_end]`; points beyond either end by
/// no more than 16·ε·max(|t0|, |t_end|) (round-off of a computed grid) are accepted and taken
/// as the end point. `t_end == t0` returns `y0` without any evaluation; `t_end < t0` is invalid.
pub fn integrate<S: OdeSystem + ?Sized>(
    system: &S,
    options: &Options,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    output_times: &[f64],
) -> Result<Solution, IntegrationError> {
    let mut stepper = Radau5::new(system, options, t0, y0, t_end)?;
    drive(&mut stepper, output_times)
}

/// As [`integrate`] from `start`'s point, with what an earlier run from it evaluated there
/// (f, the first step's Jacobian, the automatic first step; see [`StartPoint`]) instead of
/// evaluating it again: same result, fewer evaluations. `start` keeps what this run evaluated.
pub fn integrate_from<S: OdeSystem + ?Sized>(
    system: &S,
    options: &Options,
    start: &mut StartPoint,
    t_end: f64,
    output_times: &[f64],
) -> Result<Solution, IntegrationError> {
    let (solution, values) = {
        let mut stepper = Radau5::restart(system, options, start, t_end)?;
        let solution = drive(&mut stepper, output_times);
        (solution, stepper.take_start_values())
    };
    start.keep(values);
    solution
}

/// As [`integrate`], but with `n_steps` equal steps and no error control (the error estimate
/// is skipped; Newton still converges to `options`' tolerances and fails with
/// [`IntegrationError::NewtonFailure`] if it cannot). Meant for convergence-order studies.
/// `options.h0` and `options.h_max` are ignored.
pub fn integrate_fixed_steps<S: OdeSystem + ?Sized>(
    system: &S,
    options: &Options,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    n_steps: usize,
    output_times: &[f64],
) -> Result<Solution, IntegrationError> {
    let mut stepper = Radau5::with_fixed_steps(system, options, t0, y0, t_end, n_steps)?;
    drive(&mut stepper, output_times)
}

/// Runs `stepper` to its end, sampling the dense output at `output_times`.
fn drive<S: OdeSystem + ?Sized>(
    stepper: &mut Radau5<'_, S>,
    output_times: &[f64],
) -> Result<Solution, IntegrationError> {
    let (t0, t_end) = (stepper.t(), stepper.t_end());
    let slack = 16.0 * f64::EPSILON * t0.abs().max(t_end.abs());
    // Round-off neighbours of the end points are the end points (exact y0 and y_final).
    let snapped: Vec<f64> = output_times
        .iter()
        .map(|&t| {
            if (t - t0).abs() <= slack {
                t0
            } else if (t - t_end).abs() <= slack {
                t_end
            } else {
                t
            }
        })
        .collect();
    if let Some(k) = snapped.iter().position(|s| !(*s >= t0 && *s <= t_end)) {
        let t = output_times[k];
        return Err(IntegrationError::InvalidInput {
            reason: format!("output_times[{k}] = {t} is outside [{t0}, {t_end}]"),
        });
    }
    if let Some(k) = output_times.windows(2).position(|w| w[1] < w[0]) {
        return Err(IntegrationError::InvalidInput {
            reason: format!("output_times decrease at index {}", k + 1),
        });
    }
    let mut states = Vec::with_capacity(output_times.len());
    let mut next = 0;
    let mut sample = vec![0.0; stepper.y().len()];
    loop {
        let finished = stepper.is_finished();
        while next < snapped.len() && snapped[next] <= stepper.t() {
            stepper.interpolate(snapped[next], &mut sample)?;
            states.push(sample.clone());
            next += 1;
        }
        if finished {
            break;
        }
        stepper.step()?;
    }
    Ok(Solution {
        times: output_times.to_vec(),
        states,
        t_final: stepper.t(),
        y_final: stepper.y().to_vec(),
        stats: *stepper.stats(),
    })
}
