//! The end of a Radau IIA step: RADAU5's embedded error estimate, and on acceptance the
//! collocation polynomial for dense output and the next step size (Gustafsson's predictive
//! controller, the step kept with its LU factors when the change is small).

use super::super::tableau::{C1, C1M1, C1MC2, C2, C2M1, DD};
use super::super::{IntegrationError, OdeSystem};
use super::{eval_rhs, rms_scaled, Cause, Radau5, FACL, FACR, QUOT1, QUOT2, SAFE};

impl<S: OdeSystem + ?Sized> Radau5<'_, S> {
    /// RADAU5's embedded error estimate (scaled RMS norm; < 1 accepts).
    pub(super) fn estimate_error(&mut self, h: f64) -> f64 {
        let n = self.n;
        let hee = DD.map(|d| d / h);
        let factors = &mut self.factors;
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
    pub(super) fn accept(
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
