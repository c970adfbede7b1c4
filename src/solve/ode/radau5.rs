//! The Radau IIA (order 5, three stages) stepper, following RADAU5 (Hairer & Wanner).

use nalgebra::{Complex, DMatrix};

use super::linear::{IterationLu, Layout};
use super::{IntegrationError, JacobianContext, ModelFault, OdeSystem, Options, Stats};

/// √6.
const SQ6: f64 = 2.449_489_742_783_178;
/// Collocation nodes c₁, c₂ (c₃ = 1).
const C1: f64 = (4.0 - SQ6) / 10.0;
const C2: f64 = (4.0 + SQ6) / 10.0;
const C1M1: f64 = C1 - 1.0;
const C2M1: f64 = C2 - 1.0;
const C1MC2: f64 = C1 - C2;
/// Weights of the embedded error estimate, divided by γ₀ (RADAU5's DD1..DD3).
const DD: [f64; 3] = [
    -(13.0 + 7.0 * SQ6) / 3.0,
    (-13.0 + 7.0 * SQ6) / 3.0,
    -1.0 / 3.0,
];
/// Real eigenvalue γ of A⁻¹ (A the Radau IIA matrix), `1/γ = (6 + 81^⅓ − 9^⅓)/30`.
const GAMMA: f64 = 3.637_834_252_744_496_2;
/// Complex eigenvalues α ± iβ of A⁻¹.
const ALPHA: f64 = 2.681_082_873_627_752_3;
const BETA: f64 = 3.050_430_199_247_410_5;
/// T with T⁻¹A⁻¹T = [[γ, 0, 0], [0, α, −β], [0, β, α]] (RADAU5's T11..T33).
const T: [[f64; 3]; 3] = [
    [
        0.091_232_394_870_892_95,
        -0.141_255_295_020_954_2,
        -0.030_029_194_105_147_424,
    ],
    [
        0.241_717_932_707_107,
        0.204_129_352_293_799_94,
        0.382_942_112_757_261_9,
    ],
    [0.966_048_182_615_093, 1.0, 0.0],
];
/// T⁻¹ (RADAU5's TI11..TI33).
const TI: [[f64; 3]; 3] = [
    [
        4.325_579_890_063_155,
        0.339_199_251_815_809_84,
        0.541_770_539_935_874_9,
    ],
    [
        -4.178_718_591_551_905,
        -0.327_682_820_761_062_37,
        0.476_623_554_500_550_44,
    ],
    [
        -0.502_872_634_945_786_8,
        2.571_926_949_855_605,
        -0.596_039_204_828_224_9,
    ],
];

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
    h: f64,
    real: IterationLu<f64>,
    complex: IterationLu<Complex<f64>>,
}

/// What ended a simplified Newton iteration.
enum Newton {
    Converged {
        iterations: usize,
    },
    /// Predicted too slow: retry with the step scaled by `factor`.
    Slow {
        factor: f64,
    },
    Diverged,
    Fault(ModelFault),
}

/// Cause of the most recent failed attempt, reported when the integration gives up.
#[derive(Clone)]
enum Cause {
    ErrorTest,
    Newton,
    Fault(String),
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
    /// Step size of the next attempt.
    h: f64,
    /// Start and size of the last accepted step, and its collocation polynomial.
    t_prev: f64,
    h_prev: f64,
    cont: [Vec<f64>; 3],
    jac: DMatrix<f64>,
    jac_current: bool,
    need_jac: bool,
    factors: Option<Factors>,
    /// Dense core and banded block of the iteration matrices (from the Jacobian pattern).
    layout: Layout,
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
        let mut this = Self::setup(system, options, t0, y0, t_end, false)?;
        if !this.is_finished() {
            let h = match options.h0 {
                Some(h0) => h0,
                None => this.initial_step(),
            };
            this.h = h.min(this.h_max);
            this.clamp_to_end();
        }
        Ok(this)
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
        let mut this = Self::setup(system, options, t0, y0, t_end, true)?;
        this.h = (t_end - t0) / n_steps as f64;
        this.h_max = this.h;
        this.clamp_to_end();
        Ok(this)
    }

    fn setup(
        system: &'a S,
        options: &Options,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        fixed: bool,
    ) -> Result<Self, IntegrationError> {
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
        if t_end > t0 {
            eval_rhs(system, t0, y0, &mut f0, &mut stats.n_rhs).map_err(|f| {
                IntegrationError::Model {
                    t: t0,
                    reason: f.reason,
                    stats,
                }
            })?;
        }
        let zeros = || vec![0.0; n];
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
            f0,
            h: 0.0,
            t_prev: t0,
            h_prev: 0.0,
            cont: [zeros(), zeros(), zeros()],
            jac: DMatrix::zeros(n, n),
            jac_current: false,
            need_jac: true,
            factors: None,
            layout: system
                .jacobian_pattern()
                .map_or_else(|| Layout::dense(n), |p| p.layout()),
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
        let [c1, c2, c3] = &self.cont;
        for i in 0..self.n {
            out[i] = self.y[i] + s * (c1[i] + (s - C2M1) * (c2[i] + (s - C1M1) * c3[i]));
        }
        Ok(())
    }

    /// Hairer's starting step: an explicit Euler probe sized so that the order-3 local error
    /// is about the tolerance (the step estimate of `scipy.integrate` and DOPRI5/RADAU).
    fn initial_step(&mut self) -> f64 {
        let span = self.t_end - self.t;
        let d0 = rms_scaled(self.y.iter().copied(), &self.scale);
        let d1 = rms_scaled(self.f0.iter().copied(), &self.scale);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(span);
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
        if probe.is_err() {
            return h0;
        }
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
        if self.factors.as_ref().is_none_or(|f| f.h != h) && !self.factorize(h) {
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
        let result = self.system.jacobian(self.t, &self.y, &ctx, &mut self.jac);
        self.stats.n_rhs_jac += ctx.rhs_calls();
        self.stats.n_jac += 1;
        let fault = match result {
            Err(fault) => Some(fault.reason),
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
        self.jac_current = true;
        self.need_jac = false;
        self.factors = None;
        Ok(())
    }

    /// Factorises the iteration matrices for step `h`; false if one is exactly singular.
    fn factorize(&mut self, h: f64) -> bool {
        self.stats.n_lu += 1;
        let real = IterationLu::new(&self.layout, &self.jac, GAMMA / h);
        let complex = IterationLu::new(&self.layout, &self.jac, Complex::new(ALPHA / h, BETA / h));
        self.factors = match (real, complex) {
            (Some(real), Some(complex)) => Some(Factors { h, real, complex }),
            _ => None,
        };
        self.factors.is_some()
    }

    /// Newton start: zero on the first step, else the previous collocation polynomial
    /// extrapolated to the new nodes.
    fn start_values(&mut self, h: f64) {
        if self.first {
            for k in 0..3 {
                self.z[k].fill(0.0);
                self.w[k].fill(0.0);
            }
            return;
        }
        let c3q = h / self.h_prev;
        let cq = [C1 * c3q, C2 * c3q, c3q];
        for i in 0..self.n {
            let (a1, a2, a3) = (self.cont[0][i], self.cont[1][i], self.cont[2][i]);
            let z: [f64; 3] = cq.map(|c| c * (a1 + (c - C2M1) * (a2 + (c - C1M1) * a3)));
            for k in 0..3 {
                self.z[k][i] = z[k];
                self.w[k][i] = TI[k][0] * z[0] + TI[k][1] * z[1] + TI[k][2] * z[2];
            }
        }
    }

    /// Simplified Newton iteration on the transformed collocation system.
    fn newton(&mut self, h: f64, t_new: f64) -> Newton {
        let n = self.n;
        let (fac1, alphn, betan) = (GAMMA / h, ALPHA / h, BETA / h);
        let stage_times = [self.t + C1 * h, self.t + C2 * h, t_new];
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = self.theta_jac;
        let (mut dyno_old, mut thq_old) = (0.0, 0.0);
        for iteration in 1..=NIT {
            for (k, &tk) in stage_times.iter().enumerate() {
                for i in 0..n {
                    self.ytmp[i] = self.y[i] + self.z[k][i];
                }
                let eval = eval_rhs(
                    self.system,
                    tk,
                    &self.ytmp,
                    &mut self.fz[k],
                    &mut self.stats.n_rhs,
                );
                if let Err(fault) = eval {
                    return Newton::Fault(fault);
                }
            }
            for i in 0..n {
                let f = [self.fz[0][i], self.fz[1][i], self.fz[2][i]];
                let r = TI.map(|row| row[0] * f[0] + row[1] * f[1] + row[2] * f[2]);
                let (w1, w2, w3) = (self.w[0][i], self.w[1][i], self.w[2][i]);
                self.rhs_real[i] = r[0] - fac1 * w1;
                self.rhs_complex[i] = Complex::new(
                    r[1] - alphn * w2 + betan * w3,
                    r[2] - betan * w2 - alphn * w3,
                );
            }
            let factors = self
                .factors
                .as_mut()
                .expect("iteration matrices are factorised before Newton");
            factors.real.solve(&self.layout, &mut self.rhs_real);
            factors.complex.solve(&self.layout, &mut self.rhs_complex);
            let mut sum = 0.0;
            for i in 0..n {
                let (d1, d2, d3) = (
                    self.rhs_real[i],
                    self.rhs_complex[i].re,
                    self.rhs_complex[i].im,
                );
                let s = self.scale[i];
                sum += (d1 / s).powi(2) + (d2 / s).powi(2) + (d3 / s).powi(2);
            }
            let dyno = (sum / (3 * n) as f64).sqrt();
            if !dyno.is_finite() {
                return Newton::Diverged;
            }
            if iteration > 1 && iteration < NIT {
                let thq = dyno / dyno_old;
                self.theta = if iteration == 2 {
                    thq
                } else {
                    (thq * thq_old).sqrt()
                };
                thq_old = thq;
                if self.theta >= 0.99 {
                    return Newton::Diverged;
                }
                self.faccon = self.theta / (1.0 - self.theta);
                let remaining = (NIT - 1 - iteration) as i32;
                let dyth = self.faccon * dyno * self.theta.powi(remaining) / self.fnewt;
                if dyth >= 1.0 && !self.fixed {
                    let qnewt = dyth.clamp(1e-4, 20.0);
                    let factor = 0.8 * qnewt.powf(-1.0 / (4.0 + remaining as f64));
                    return Newton::Slow { factor };
                }
            }
            dyno_old = dyno.max(f64::EPSILON);
            for i in 0..n {
                let w1 = self.w[0][i] + self.rhs_real[i];
                let w2 = self.w[1][i] + self.rhs_complex[i].re;
                let w3 = self.w[2][i] + self.rhs_complex[i].im;
                self.w[0][i] = w1;
                self.w[1][i] = w2;
                self.w[2][i] = w3;
                for (z, row) in self.z.iter_mut().zip(&T) {
                    z[i] = row[0] * w1 + row[1] * w2 + row[2] * w3;
                }
            }
            if self.faccon * dyno <= self.fnewt {
                return Newton::Converged {
                    iterations: iteration,
                };
            }
        }
        Newton::Diverged
    }

    /// RADAU5's embedded error estimate (scaled RMS norm; < 1 accepts).
    fn estimate_error(&mut self, h: f64) -> f64 {
        let n = self.n;
        let hee = DD.map(|d| d / h);
        let factors = self
            .factors
            .as_mut()
            .expect("iteration matrices are factorised before the error estimate");
        // fz[0] holds Σ e_k z_k / h, reused if the estimate is repeated.
        for i in 0..n {
            let f2 = hee[0] * self.z[0][i] + hee[1] * self.z[1][i] + hee[2] * self.z[2][i];
            self.fz[0][i] = f2;
            self.rhs_real[i] = f2 + self.f0[i];
        }
        factors.real.solve(&self.layout, &mut self.rhs_real);
        for i in 0..n {
            let y_new = self.y[i] + self.z[2][i];
            self.fz[1][i] = self.atol[i] + self.rtol * self.y[i].abs().max(y_new.abs());
        }
        let mut err = rms_scaled(self.rhs_real.iter().copied(), &self.fz[1]).max(1e-10);
        if err >= 1.0 && (self.first || self.reject) {
            for i in 0..n {
                self.ytmp[i] = self.y[i] + self.rhs_real[i];
            }
            let eval = eval_rhs(
                self.system,
                self.t,
                &self.ytmp,
                &mut self.fz[2],
                &mut self.stats.n_rhs,
            );
            if eval.is_ok() {
                for i in 0..n {
                    self.rhs_real[i] = self.fz[2][i] + self.fz[0][i];
                }
                factors.real.solve(&self.layout, &mut self.rhs_real);
                err = rms_scaled(self.rhs_real.iter().copied(), &self.fz[1]).max(1e-10);
            }
        }
        err
    }

    /// Accepts the converged step unless f at the new point faults, and chooses the next
    /// step size (`h_new` from the error test; `err` is `None` with fixed steps).
    fn accept(
        &mut self,
        h: f64,
        t_new: f64,
        mut h_new: f64,
        err: Option<f64>,
    ) -> Result<bool, IntegrationError> {
        let n = self.n;
        for i in 0..n {
            self.ytmp[i] = self.y[i] + self.z[2][i];
        }
        let eval = eval_rhs(
            self.system,
            t_new,
            &self.ytmp,
            &mut self.f_new,
            &mut self.stats.n_rhs,
        );
        if let Err(fault) = eval {
            return self.unexpected_rejection(Cause::Fault(fault.reason));
        }
        if let Some(err) = err {
            if self.stats.n_accepted > 0 {
                // Gustafsson's predictive controller.
                let facgus = (self.h_acc / h * (err * err / self.err_acc).powf(0.25) / SAFE)
                    .clamp(FACR, FACL);
                h_new = h_new.min(h / facgus);
            }
            self.h_acc = h;
            self.err_acc = err.max(1e-2);
        }
        for i in 0..n {
            let (z1, z2, z3) = (self.z[0][i], self.z[1][i], self.z[2][i]);
            let c1 = (z2 - z3) / C2M1;
            let ak = (z1 - z2) / C1MC2;
            let acont3 = (ak - z1 / C1) / C2;
            let c2 = (ak - c1) / C1M1;
            self.cont[0][i] = c1;
            self.cont[1][i] = c2;
            self.cont[2][i] = c2 - acont3;
        }
        std::mem::swap(&mut self.y, &mut self.ytmp);
        std::mem::swap(&mut self.f0, &mut self.f_new);
        self.t_prev = self.t;
        self.h_prev = h;
        self.t = t_new;
        for i in 0..n {
            self.scale[i] = self.atol[i] + self.rtol * self.y[i].abs();
        }
        self.stats.n_accepted += 1;
        self.first = false;
        self.unexpected = 0;
        self.singular = 0;
        self.jac_current = false;
        self.cause = Cause::ErrorTest;
        h_new = h_new.min(self.h_max);
        if self.reject {
            h_new = h_new.min(h);
        }
        self.reject = false;
        let ratio = h_new / h;
        let keep = self.theta <= self.theta_jac && (QUOT1..=QUOT2).contains(&ratio);
        self.h = if keep { h } else { h_new };
        self.clamp_to_end();
        self.need_jac = self.theta > self.theta_jac;
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Radau IIA (order 5) coefficient matrix.
    fn radau_a() -> [[f64; 3]; 3] {
        let s = 6f64.sqrt();
        [
            [
                (88.0 - 7.0 * s) / 360.0,
                (296.0 - 169.0 * s) / 1800.0,
                (-2.0 + 3.0 * s) / 225.0,
            ],
            [
                (296.0 + 169.0 * s) / 1800.0,
                (88.0 + 7.0 * s) / 360.0,
                (-2.0 - 3.0 * s) / 225.0,
            ],
            [(16.0 - s) / 36.0, (16.0 + s) / 36.0, 1.0 / 9.0],
        ]
    }

    fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
    }

    #[test]
    fn constants_match_their_closed_forms() {
        assert_eq!(SQ6, 6f64.sqrt());
        let (c81, c9) = (81f64.cbrt(), 9f64.cbrt());
        let (a0, b0) = ((12.0 - c81 + c9) / 60.0, (c81 + c9) * 3f64.sqrt() / 60.0);
        let cno = a0 * a0 + b0 * b0;
        assert!((GAMMA - 30.0 / (6.0 + c81 - c9)).abs() < 1e-14);
        assert!((ALPHA - a0 / cno).abs() < 1e-14);
        assert!((BETA - b0 / cno).abs() < 1e-14);
    }

    #[test]
    fn transformation_block_diagonalises_the_inverse_radau_matrix() {
        // T⁻¹·A⁻¹·T = Λ  ⇔  A·T·Λ = T.
        let lambda = [[GAMMA, 0.0, 0.0], [0.0, ALPHA, -BETA], [0.0, BETA, ALPHA]];
        let lhs = mul(&mul(&radau_a(), &T), &lambda);
        let ti_t = mul(&TI, &T);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (lhs[i][j] - T[i][j]).abs() < 1e-14,
                    "A·T·Λ ≠ T at ({i}, {j})"
                );
                let id = if i == j { 1.0 } else { 0.0 };
                assert!((ti_t[i][j] - id).abs() < 1e-14, "T⁻¹·T ≠ I at ({i}, {j})");
            }
        }
    }

    #[test]
    fn nodes_are_the_radau_right_points() {
        // c_i = Σ_j a_ij, and the last row of A is the weight vector b (stiff accuracy).
        let a = radau_a();
        for (i, c) in [C1, C2, 1.0].into_iter().enumerate() {
            assert!((a[i].iter().sum::<f64>() - c).abs() < 1e-15);
        }
    }
}
