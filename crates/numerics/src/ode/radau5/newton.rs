//! The simplified Newton iteration on the collocation system of a Radau IIA step, in RADAU5's
//! eigenvalue-transformed form: one real and one complex linear system per iteration.

use nalgebra::Complex;

use super::super::tableau::{ALPHA, BETA, C1, C1M1, C2, C2M1, GAMMA, T, TI};
use super::super::{ModelFault, OdeSystem};
use super::{eval_rhs, Radau5, NIT};

/// What ended a simplified Newton iteration.
pub(super) enum Newton {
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

impl<S: OdeSystem + ?Sized> Radau5<'_, S> {
    /// Newton start: zero on the first step, else the previous collocation polynomial
    /// extrapolated to the new nodes.
    pub(super) fn start_values(&mut self, h: f64) {
        if self.first {
            for k in 0..3 {
                self.z[k].fill(0.0);
                self.w[k].fill(0.0);
            }
            return;
        }
        let c3q = h / self.h_prev;
        let cq = [C1 * c3q, C2 * c3q, c3q];
        let n = self.n;
        let [c1, c2, c3] = &self.cont;
        let (c1, c2, c3) = (&c1[..n], &c2[..n], &c3[..n]);
        let [z1, z2, z3] = &mut self.z;
        let (z1, z2, z3) = (&mut z1[..n], &mut z2[..n], &mut z3[..n]);
        let [w1, w2, w3] = &mut self.w;
        let (w1, w2, w3) = (&mut w1[..n], &mut w2[..n], &mut w3[..n]);
        for i in 0..n {
            let (a1, a2, a3) = (c1[i], c2[i], c3[i]);
            let z: [f64; 3] = cq.map(|c| c * (a1 + (c - C2M1) * (a2 + (c - C1M1) * a3)));
            let w = TI.map(|row| row[0] * z[0] + row[1] * z[1] + row[2] * z[2]);
            (z1[i], z2[i], z3[i]) = (z[0], z[1], z[2]);
            (w1[i], w2[i], w3[i]) = (w[0], w[1], w[2]);
        }
    }

    /// Simplified Newton iteration on the transformed collocation system.
    pub(super) fn newton(&mut self, h: f64, t_new: f64) -> Newton {
        let n = self.n;
        let (fac1, alphn, betan) = (GAMMA / h, ALPHA / h, BETA / h);
        let stage_times = [self.t + C1 * h, self.t + C2 * h, t_new];
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = self.theta_jac;
        let (mut dyno_old, mut thq_old) = (0.0, 0.0);
        for iteration in 1..=NIT {
            for (k, &tk) in stage_times.iter().enumerate() {
                let stage = self.ytmp[..n].iter_mut().zip(&self.y[..n]);
                for ((yk, y), z) in stage.zip(&self.z[k][..n]) {
                    *yk = y + z;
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
            let [f1, f2, f3] = &self.fz;
            let (f1, f2, f3) = (&f1[..n], &f2[..n], &f3[..n]);
            let [w1, w2, w3] = &self.w;
            let (w1, w2, w3) = (&w1[..n], &w2[..n], &w3[..n]);
            let (real, complex) = (&mut self.rhs_real[..n], &mut self.rhs_complex[..n]);
            for i in 0..n {
                let f = [f1[i], f2[i], f3[i]];
                let r = TI.map(|row| row[0] * f[0] + row[1] * f[1] + row[2] * f[2]);
                let (w1, w2, w3) = (w1[i], w2[i], w3[i]);
                real[i] = r[0] - fac1 * w1;
                complex[i] = Complex::new(
                    r[1] - alphn * w2 + betan * w3,
                    r[2] - betan * w2 - alphn * w3,
                );
            }
            let factors = &mut self.factors;
            factors.real.solve(&self.layout, &mut self.rhs_real);
            factors.complex.solve(&self.layout, &mut self.rhs_complex);
            let mut sum = 0.0;
            let (real, complex) = (&self.rhs_real[..n], &self.rhs_complex[..n]);
            let scale = &self.scale[..n];
            for i in 0..n {
                let (d1, d2, d3) = (real[i], complex[i].re, complex[i].im);
                let s = scale[i];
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
            let [w1, w2, w3] = &mut self.w;
            let (w1, w2, w3) = (&mut w1[..n], &mut w2[..n], &mut w3[..n]);
            let [z1, z2, z3] = &mut self.z;
            let (z1, z2, z3) = (&mut z1[..n], &mut z2[..n], &mut z3[..n]);
            let (real, complex) = (&self.rhs_real[..n], &self.rhs_complex[..n]);
            for i in 0..n {
                let a = w1[i] + real[i];
                let b = w2[i] + complex[i].re;
                let c = w3[i] + complex[i].im;
                (w1[i], w2[i], w3[i]) = (a, b, c);
                let z = T.map(|row| row[0] * a + row[1] * b + row[2] * c);
                (z1[i], z2[i], z3[i]) = (z[0], z[1], z[2]);
            }
            if self.faccon * dyno <= self.fnewt {
                return Newton::Converged {
                    iterations: iteration,
                };
            }
        }
        Newton::Diverged
    }
}
