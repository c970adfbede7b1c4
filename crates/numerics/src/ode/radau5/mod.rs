//! The Radau IIA (order 5, three stages) stepper, following RADAU5 (Hairer & Wanner).

use std::borrow::Cow;

use nalgebra::{Complex, DMatrix};

mod controller;
mod newton;

use newton::Newton;

use super::linear::{IterationLu, Layout};
use super::tableau::{ALPHA, BETA, C1M1, C2M1, GAMMA};
use super::{IntegrationError, JacobianContext, ModelFault, OdeSystem, Options, Stats};

/// Maximum Newton iterations per step (RADAU5's NIT).
const NIT: usize = 7;
/// Safety factor of the step-size controller.
const SAFE: f64 = 0.9;
/// Bounds of h_new/h: at most ×8 up, ÷5 down.
const FACR: f64 = 1.0 / 8.0;
const FACL: f64 = 5.0;
/// The step (and its LU factors) is kept when h_new/h lies in [QUOT1, QUOT2].
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;
/// Consecutive unexpected rejections (Newton failure, model fault) before giving up.
const MAX_UNEXPECTED: usize = 10;
/// Consecutive exactly singular iteration matrices before giving up.
const MAX_SINGULAR: usize = 5;

/// The LU factors of γ/h·I − J and (α + iβ)/h·I − J for one step size.
struct Factors {
    /// The step size they are for; `None` before the first factorisation, after a new Jacobian
    /// and after a singular matrix.
    h: Option<f64>,
    real: IterationLu<f64>,
    complex: IterationLu<Complex<f64>>,
}

/// Cause of the most recent failed attempt, reported when the integration gives up.
#[derive(Clone)]
enum Cause {
    ErrorTest,
    Newton,
    Fault(String),
}

/// An initial point `(t0, y0)` and what an adaptive stepper evaluates there before its end
/// matters — f(t0, y0), the Jacobian of its first step and Hairer's first step size (unless the
/// segment limits it) — kept for integrations that all start from it, as the transient driver's
/// location of a controller clamp does (fresh integrations from the step before the kink to
/// trial end points). [`super::integrate_from`] fills it on first use and takes the values from
/// it afterwards, with results identical to [`super::integrate`]'s.
#[derive(Debug, Clone, PartialEq)]
pub struct StartPoint {
    t0: f64,
    y0: Vec<f64>,
    f0: Option<Vec<f64>>,
    jac: Option<DMatrix<f64>>,
    first_step: Option<(f64, f64)>,
}

/// f(t0, y0) and the Jacobian there, where an earlier stepper from the same point evaluated them.
type Known<'a> = (Option<&'a [f64]>, Option<&'a DMatrix<f64>>);

/// What a stepper evaluated at its [`StartPoint`] ([`Radau5::take_start_values`]).
pub(super) struct StartValues {
    f0: Option<Vec<f64>>,
    jac: Option<DMatrix<f64>>,
    first_step: Option<(f64, f64)>,
}

impl StartPoint {
    /// Keeps what a stepper from this point evaluated and the point lacked.
    pub(super) fn keep(&mut self, values: StartValues) {
        if self.f0.is_none() {
            self.f0 = values.f0;
        }
        if self.jac.is_none() {
            self.jac = values.jac;
        }
        self.first_step = self.first_step.or(values.first_step);
    }

    /// The point `(t0, y0)`, nothing evaluated yet.
    pub fn new(t0: f64, y0: &[f64]) -> Self {
        Self {
            t0,
            y0: y0.to_vec(),
            f0: None,
            jac: None,
            first_step: None,
        }
    }

    /// Initial time.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// Initial state.
    pub fn y0(&self) -> &[f64] {
        &self.y0
    }
}

/// Radau IIA (order 5) integrator as a stepper over one segment `[t0, t_end]`.
///
/// [`Radau5::step`] advances by one accepted step (never beyond `t_end`, landing on it
/// exactly); [`Radau5::interpolate`] evaluates the collocation polynomial of the last accepted
/// step. [`super::integrate`] wraps this for an output grid.
pub struct Radau5<'a, S: OdeSystem + ?Sized> {
    system: &'a S,
    n: usize,
    /// Internal (RADAU5-transformed) tolerances and Newton stopping tolerance.
    rtol: f64,
    atol: Vec<f64>,
    /// Typical state magnitudes `atol/rtol` (user values), for finite-difference increments.
    typical: Vec<f64>,
    fnewt: f64,
    h_max: f64,
    max_steps: usize,
    fixed: bool,
    /// Newton contraction above which the Jacobian is refreshed ([`Options::jacobian_theta`]).
    theta_jac: f64,
    t: f64,
    t_end: f64,
    y: Vec<f64>,
    /// f(t, y) at the current point.
    f0: Vec<f64>,
    /// f(t0, y0) when this stepper evaluated it, for [`Radau5::take_start_values`].
    f_start: Option<Vec<f64>>,
    /// Made by [`Radau5::restart`]: keep the Jacobian of the first step (`start_jac`).
    keep_start: bool,
    start_jac: Option<DMatrix<f64>>,
    /// Hairer's first step before it is limited to the segment, and the step it gives.
    first_step: Option<(f64, f64)>,
    /// Step size of the next attempt.
    h: f64,
    /// Start and size of the last accepted step, and its collocation polynomial.
    t_prev: f64,
    h_prev: f64,
    cont: [Vec<f64>; 3],
    /// The Jacobian; borrowed from the [`StartPoint`] until it is evaluated anew.
    jac: Cow<'a, DMatrix<f64>>,
    jac_current: bool,
    need_jac: bool,
    factors: Factors,
    /// Dense core and banded block of the iteration matrices (from the Jacobian pattern).
    layout: Cow<'a, Layout>,
    first: bool,
    reject: bool,
    h_acc: f64,
    err_acc: f64,
    faccon: f64,
    theta: f64,
    unexpected: usize,
    singular: usize,
    cause: Cause,
    z: [Vec<f64>; 3],
    w: [Vec<f64>; 3],
    fz: [Vec<f64>; 3],
    ytmp: Vec<f64>,
    f_new: Vec<f64>,
    scale: Vec<f64>,
    rhs_real: Vec<f64>,
    rhs_complex: Vec<Complex<f64>>,
    stats: Stats,
}

/// Evaluates `f(t, y)` into `out`, counting it and turning non-finite values into a fault.
fn eval_rhs<S: OdeSystem + ?Sized>(
    system: &S,
    t: f64,
    y: &[f64],
    out: &mut [f64],
    n_rhs: &mut usize,
) -> Result<(), ModelFault> {
    *n_rhs += 1;
    system
        .rhs(t, y, out)
        .map_err(|f| ModelFault::new(format!("{} (evaluated at t = {t})", f.reason)))?;
    // An infinite or NaN entry makes the sum of entry·0 NaN: one pass without branches.
    if out.iter().fold(0.0, |acc, v| acc + v * 0.0) == 0.0 {
        return Ok(());
    }
    match out.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(ModelFault::new(format!(
            "non-finite derivative {} of state {i} at t = {t}",
            out[i]
        ))),
        None => Ok(()),
    }
}

/// Root mean square of `v[i] / scale[i]`.
fn rms_scaled(v: impl Iterator<Item = f64>, scale: &[f64]) -> f64 {
    let sum: f64 = v.zip(scale).map(|(x, s)| (x / s) * (x / s)).sum();
    (sum / scale.len() as f64).sqrt()
}

impl<'a, S: OdeSystem + ?Sized> Radau5<'a, S> {
    /// An adaptive integrator at `(t0, y0)` for the segment up to `t_end` (≥ t0).
    ///
    /// Validates the input and evaluates `f(t0, y0)` (a fault there is
    /// [`IntegrationError::Model`]); the first step is `options.h0` or chosen automatically.
    pub fn new(
        system: &'a S,
        options: &Options,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<Self, IntegrationError> {
        let mut this = Self::setup(system, options, (t0, y0, (None, None)), t_end, false)?;
        this.choose_first_step(options);
        Ok(this)
    }

    /// As [`Radau5::new`] from `start`, taking f(t0, y0), the Jacobian there and the automatic
    /// first step from it where an earlier stepper left them ([`Radau5::take_start_values`]): the
    /// stepper evaluates none of them again and steps exactly as one made by [`Radau5::new`].
    pub(super) fn restart(
        system: &'a S,
        options: &Options,
        start: &'a StartPoint,
        t_end: f64,
    ) -> Result<Self, IntegrationError> {
        let jac = start
            .jac
            .as_ref()
            .filter(|j| j.shape() == (system.dim(), system.dim()));
        let point = (start.t0, start.y0.as_slice(), (start.f0.as_deref(), jac));
        let mut this = Self::setup(system, options, point, t_end, false)?;
        this.keep_start = true;
        if jac.is_some() {
            this.jac_current = true;
            this.need_jac = false;
        }
        this.first_step = start.first_step;
        this.choose_first_step(options);
        Ok(this)
    }

    /// What this stepper evaluated at its initial point that its [`StartPoint`] lacked (made by
    /// [`Radau5::restart`]): f(t0, y0), the Jacobian of its first step, its automatic first step.
    pub(super) fn take_start_values(&mut self) -> StartValues {
        StartValues {
            f0: self.f_start.take(),
            jac: self.start_jac.take(),
            first_step: self.first_step,
        }
    }

    /// The first step size: `options.h0` or Hairer's, limited by `h_max` and the segment.
    fn choose_first_step(&mut self, options: &Options) {
        if !self.is_finished() {
            let h = match options.h0 {
                Some(h0) => h0,
                None => self.initial_step(),
            };
            self.h = h.min(self.h_max);
            self.clamp_to_end();
        }
    }

    /// A fixed-step integrator: `n_steps` (≥ 1) equal steps, no error control.
    pub fn with_fixed_steps(
        system: &'a S,
        options: &Options,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        n_steps: usize,
    ) -> Result<Self, IntegrationError> {
        if n_steps == 0 {
            return Err(IntegrationError::InvalidInput {
                reason: "n_steps must be at least 1".to_owned(),
            });
        }
        let mut this = Self::setup(system, options, (t0, y0, (None, None)), t_end, true)?;
        this.h = (t_end - t0) / n_steps as f64;
        this.h_max = this.h;
        this.clamp_to_end();
        Ok(this)
    }

    /// Checks the input of a run from `(t0, y0)` to `t_end`.
    fn validate(
        system: &S,
        options: &Options,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), IntegrationError> {
        let n = system.dim();
        let invalid = |reason: String| Err(IntegrationError::InvalidInput { reason });
        options.validate(n)?;
        if y0.len() != n {
            return invalid(format!("y0 has {} entries, the system has {n}", y0.len()));
        }
        if let Some(i) = y0.iter().position(|v| !v.is_finite()) {
            return invalid(format!("y0[{i}] = {} is not finite", y0[i]));
        }
        if !(t0.is_finite() && t_end.is_finite() && t_end >= t0) {
            return invalid(format!("need finite t0 <= t_end, got [{t0}, {t_end}]"));
        }
        if let Some(p) = system.jacobian_pattern() {
            if p.dim() != n {
                return invalid(format!(
                    "Jacobian pattern is {0}×{0}, the system has {n} states",
                    p.dim()
                ));
            }
        }
        Ok(())
    }

    /// A stepper at `(t0, y0)` (with f(t0, y0) when it is known) for the segment up to `t_end`,
    /// before its first step size is chosen.
    fn setup(
        system: &'a S,
        options: &Options,
        (t0, y0, (f_known, known_jac)): (f64, &[f64], Known<'a>),
        t_end: f64,
        fixed: bool,
    ) -> Result<Self, IntegrationError> {
        Self::validate(system, options, t0, y0, t_end)?;
        let n = system.dim();
        // RADAU5's tolerance transformation (global error ∝ rtol with an order-3 estimate).
        let rtol = 0.1 * options.rtol.powf(2.0 / 3.0);
        let atol: Vec<f64> = options
            .atol
            .iter()
            .map(|a| a * rtol / options.rtol)
            .collect();
        let fnewt = (10.0 * f64::EPSILON / rtol).max(0.03_f64.min(rtol.sqrt()));
        let scale = y0
            .iter()
            .zip(&atol)
            .map(|(y, a)| a + rtol * y.abs())
            .collect();
        let mut stats = Stats::default();
        let mut f0 = vec![0.0; n];
        if let Some(f) = f_known.filter(|f| f.len() == n) {
            f0.copy_from_slice(f);
        } else if t_end > t0 {
            eval_rhs(system, t0, y0, &mut f0, &mut stats.n_rhs).map_err(|f| {
                IntegrationError::Model {
                    t: t0,
                    reason: f.reason,
                    stats,
                }
            })?;
        }
        let zeros = || vec![0.0; n];
        let layout = system.jacobian_pattern().map_or_else(
            || Cow::Owned(Layout::dense(n)),
            |p| Cow::Borrowed(p.layout()),
        );
        Ok(Self {
            system,
            n,
            rtol,
            atol,
            typical: options.atol.iter().map(|a| a / options.rtol).collect(),
            fnewt,
            h_max: options.h_max,
            max_steps: options.max_steps,
            fixed,
            theta_jac: options.jacobian_theta,
            t: t0,
            t_end,
            y: y0.to_vec(),
            f_start: (f_known.is_none() && t_end > t0).then(|| f0.clone()),
            f0,
            keep_start: false,
            start_jac: None,
            first_step: None,
            h: 0.0,
            t_prev: t0,
            h_prev: 0.0,
            cont: [zeros(), zeros(), zeros()],
            jac: known_jac.map_or_else(|| Cow::Owned(DMatrix::zeros(n, n)), Cow::Borrowed),
            jac_current: false,
            need_jac: true,
            factors: Factors {
                h: None,
                real: IterationLu::new(layout.as_ref()),
                complex: IterationLu::new(layout.as_ref()),
            },
            layout,
            first: true,
            reject: false,
            h_acc: 0.0,
            err_acc: 0.0,
            faccon: 1.0,
            theta: options.jacobian_theta,
            unexpected: 0,
            singular: 0,
            cause: Cause::ErrorTest,
            z: [zeros(), zeros(), zeros()],
            w: [zeros(), zeros(), zeros()],
            fz: [zeros(), zeros(), zeros()],
            ytmp: zeros(),
            f_new: zeros(),
            scale,
            rhs_real: vec![0.0; n],
            rhs_complex: vec![Complex::new(0.0, 0.0); n],
            stats,
        })
    }

    /// Current time (the end of the last accepted step).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// End of the segment.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// Current state.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Step size the next attempt will use.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Work counters so far.
    pub fn stats(&self) -> &Stats {
        &self.stats
    }

    /// True once `t_end` has been reached.
    pub fn is_finished(&self) -> bool {
        self.t == self.t_end
    }

    /// Advances by one accepted step (rejected attempts are retried internally); does nothing
    /// once [`Radau5::is_finished`].
    pub fn step(&mut self) -> Result<(), IntegrationError> {
        while !self.is_finished() {
            if self.attempt()? {
                break;
            }
        }
        Ok(())
    }

    /// Writes the state at time `t` into `out`, from the collocation polynomial of the last
    /// accepted step; `t` must lie in that step (or equal `t0` before the first step), to
    /// within 16·ε·max(|t|) of its ends.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) -> Result<(), IntegrationError> {
        let slack = 16.0 * f64::EPSILON * self.t_prev.abs().max(self.t.abs());
        if !(t >= self.t_prev - slack && t <= self.t + slack) || out.len() != self.n {
            return Err(IntegrationError::InvalidInput {
                reason: format!(
                    "interpolation at t = {t} into {} values; the last step is [{}, {}] with {} states",
                    out.len(),
                    self.t_prev,
                    self.t,
                    self.n
                ),
            });
        }
        if self.h_prev == 0.0 {
            out.copy_from_slice(&self.y);
            return Ok(());
        }
        let s = ((t - self.t) / self.h_prev).clamp(-1.0, 0.0);
        let n = self.n;
        let (y, out) = (&self.y[..n], &mut out[..n]);
        let (c1, c2, c3) = (&self.cont[0][..n], &self.cont[1][..n], &self.cont[2][..n]);
        let (s2, s1) = (s - C2M1, s - C1M1);
        for i in 0..n {
            out[i] = y[i] + s * (c1[i] + s2 * (c2[i] + s1 * c3[i]));
        }
        Ok(())
    }

    /// Hairer's starting step: an explicit Euler probe sized so that the order-3 local error
    /// is about the tolerance (the step estimate of `scipy.integrate` and DOPRI5/RADAU).
    fn initial_step(&mut self) -> f64 {
        let span = self.t_end - self.t;
        let d0 = rms_scaled(self.y.iter().copied(), &self.scale);
        let d1 = rms_scaled(self.f0.iter().copied(), &self.scale);
        let unlimited = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        // Unlimited by the segment, the probe and its step are those of an earlier stepper.
        if let Some((_, h)) = self
            .first_step
            .filter(|&(h0, _)| h0 == unlimited && h0 <= span)
        {
            return h;
        }
        let h0 = unlimited.min(span);
        for i in 0..self.n {
            self.ytmp[i] = self.y[i] + h0 * self.f0[i];
        }
        let probe = eval_rhs(
            self.system,
            self.t + h0,
            &self.ytmp,
            &mut self.f_new,
            &mut self.stats.n_rhs,
        );
        let h = if probe.is_err() {
            h0
        } else {
            let d2 = rms_scaled(
                self.f_new.iter().zip(&self.f0).map(|(a, b)| a - b),
                &self.scale,
            ) / h0;
            let h1 = if d1.max(d2) <= 1e-15 {
                (h0 * 1e-3).max(1e-6)
            } else {
                (0.01 / d1.max(d2)).powf(0.25)
            };
            (100.0 * h0).min(h1)
        };
        if unlimited <= span {
            self.first_step = Some((unlimited, h));
        }
        h
    }

    /// Limits `h` so that the next step does not pass `t_end`, and takes the remainder in one
    /// step when it is within 0.01 % of `h`.
    fn clamp_to_end(&mut self) {
        let remaining = self.t_end - self.t;
        if 1.0001 * self.h >= remaining {
            self.h = remaining;
        }
    }

    /// Smallest step size worth attempting at the current time (RADAU5: 0.1·h ≤ ε·|t| cannot
    /// advance t reliably).
    fn h_min(&self) -> f64 {
        (10.0 * f64::EPSILON * self.t.abs()).max(f64::MIN_POSITIVE)
    }

    /// The error to return when giving up, from the most recent failure.
    fn give_up(&self, h: f64) -> IntegrationError {
        let (t, stats) = (self.t, self.stats);
        match &self.cause {
            Cause::ErrorTest => IntegrationError::StepSizeTooSmall { t, h, stats },
            Cause::Newton => IntegrationError::NewtonFailure { t, h, stats },
            Cause::Fault(reason) => IntegrationError::Model {
                t,
                reason: reason.clone(),
                stats,
            },
        }
    }

    /// One attempted step; `Ok(true)` if it was accepted.
    fn attempt(&mut self) -> Result<bool, IntegrationError> {
        if self.stats.n_steps >= self.max_steps {
            return Err(IntegrationError::MaxSteps {
                t: self.t,
                max_steps: self.max_steps,
                stats: self.stats,
            });
        }
        let remaining = self.t_end - self.t;
        self.h = self.h.min(remaining);
        let h = self.h;
        let last = h == remaining;
        if !last && h < self.h_min() {
            return Err(self.give_up(h));
        }
        if self.need_jac {
            self.evaluate_jacobian()?;
        }
        if self.factors.h != Some(h) && !self.factorize(h) {
            self.singular += 1;
            if self.fixed || self.singular >= MAX_SINGULAR {
                return Err(IntegrationError::SingularMatrix {
                    t: self.t,
                    h,
                    stats: self.stats,
                });
            }
            self.h *= 0.5;
            self.reject = true;
            return Ok(false);
        }
        self.stats.n_steps += 1;
        self.start_values(h);
        let t_new = if last { self.t_end } else { self.t + h };
        let iterations = match self.newton(h, t_new) {
            Newton::Converged { iterations } => iterations,
            Newton::Slow { factor } => {
                self.h *= factor;
                self.reject = true;
                self.need_jac |= !self.jac_current;
                return Ok(false);
            }
            Newton::Diverged => return self.unexpected_rejection(Cause::Newton),
            Newton::Fault(fault) => return self.unexpected_rejection(Cause::Fault(fault.reason)),
        };
        if self.fixed {
            return self.accept(h, t_new, h, None);
        }
        let err = self.estimate_error(h);
        if !err.is_finite() {
            return self.unexpected_rejection(Cause::Newton);
        }
        let fac = SAFE.min(SAFE * (1 + 2 * NIT) as f64 / (iterations + 2 * NIT) as f64);
        let quot = (err.powf(0.25) / fac).clamp(FACR, FACL);
        let h_new = h / quot;
        if err < 1.0 {
            return self.accept(h, t_new, h_new, Some(err));
        }
        self.reject = true;
        self.cause = Cause::ErrorTest;
        self.h = if self.first { 0.1 * h } else { h_new };
        self.stats.n_rejected += 1;
        self.need_jac |= !self.jac_current;
        Ok(false)
    }

    /// A step abandoned in Newton (divergence or model fault): halve it, up to a limit.
    fn unexpected_rejection(&mut self, cause: Cause) -> Result<bool, IntegrationError> {
        self.cause = cause;
        self.unexpected += 1;
        if self.fixed || self.unexpected >= MAX_UNEXPECTED {
            return Err(self.give_up(self.h));
        }
        self.h *= 0.5;
        self.reject = true;
        self.need_jac |= !self.jac_current;
        Ok(false)
    }

    fn evaluate_jacobian(&mut self) -> Result<(), IntegrationError> {
        let ctx = JacobianContext::new(&self.f0, &self.typical);
        let result = self
            .system
            .jacobian(self.t, &self.y, &ctx, self.jac.to_mut());
        self.stats.n_rhs_jac += ctx.rhs_calls();
        self.stats.n_jac += 1;
        let fault = match result {
            Err(fault) => Some(fault.reason),
            // An infinite or NaN entry makes the sum of entry·0 NaN: one pass without branches.
            Ok(()) if self.jac.iter().fold(0.0, |acc, v| acc + v * 0.0) == 0.0 => None,
            Ok(()) => self.jac.iter().position(|v| !v.is_finite()).map(|k| {
                format!(
                    "non-finite Jacobian entry ({}, {}) = {}",
                    k % self.n,
                    k / self.n,
                    self.jac[k]
                )
            }),
        };
        if let Some(reason) = fault {
            return Err(IntegrationError::Model {
                t: self.t,
                reason: format!("Jacobian at t = {}: {reason}", self.t),
                stats: self.stats,
            });
        }
        if self.keep_start && self.stats.n_accepted == 0 {
            self.start_jac = Some(self.jac.as_ref().clone());
        }
        self.jac_current = true;
        self.need_jac = false;
        self.factors.h = None;
        Ok(())
    }

    /// Factorises the iteration matrices for step `h`; false if one is exactly singular.
    fn factorize(&mut self, h: f64) -> bool {
        self.stats.n_lu += 1;
        let f = &mut self.factors;
        let ok = f.real.factor(&self.layout, &self.jac, GAMMA / h)
            && f.complex
                .factor(&self.layout, &self.jac, Complex::new(ALPHA / h, BETA / h));
        f.h = ok.then_some(h);
        ok
    }
}
