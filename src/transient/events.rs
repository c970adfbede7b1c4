//! Integration of one segment of constant set points with restarts at the kinks of the
//! right-hand side: where a controller's output clamp engages or releases (MODEL.md §0.4).

use crate::plant::dynamics::DynamicPlant;
use crate::solve::ode::{integrate_from, IntegrationError, Options, Radau5, StartPoint, Stats};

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
/// outside the round-off band `noise` at both: a clamp that engages and releases within
/// round-off of its limit changes the right-hand side by round-off, and locating such "events"
/// would only stall the run on a rest point. Nor is a crossing an event when the function is
/// within round-off of its limit at either end of the step: the clamped and the unclamped
/// right-hand sides then differ by round-off on one side of the crossing, which lies within the
/// step's end (a droop command of ±1e-9 of its scale at a switch-on, from the round-off of
/// P_ref − P_s at the rest point, crossing zero 0.1 ms later).
fn sign_change(a: &[f64; 6], b: &[f64; 6], noise: &[f64; 6]) -> Option<usize> {
    (0..6).position(|i| (a[i] > 0.0) != (b[i] > 0.0) && a[i].abs().min(b[i].abs()) > noise[i])
}

/// Integrates one segment of constant set points like [`integrate`], but restarts the integrator
/// at every point where a controller clamp engages or releases (a kink of the right-hand side,
/// e.g. the droop command reaching zero after a switch-off): the crossing of the switching
/// function ([`crate::plant::dynamics::Signals::switching`]) is bracketed by the accepted steps, located
/// to 1e-9 s by the Illinois method on fresh integrations from the step before it (which never
/// step across the kink), and the integration restarts there. Without it a Radau step straddling
/// the kink loses the method's order and the result depends on where the steps happen to fall.
/// Sign changes within round-off of the limit ([`SWITCHING_NOISE`]) are not events.
pub(super) fn integrate_segment(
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
    out.integrate(&mut StartPoint::new(t_start, &y_start), t1, &rest)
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
    /// Integrates afresh from `start` to `t_end`, records the states at `at` (the next samples
    /// of the grid, possibly clamped into the interval) and returns the final state.
    fn integrate(
        &mut self,
        start: &mut StartPoint,
        t_end: f64,
        at: &[f64],
    ) -> Result<Vec<f64>, IntegrationError> {
        let sol = integrate_from(self.plant, self.options, start, t_end, at)?;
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
        // Every trial integration starts from the same point: f, the Jacobian and the first
        // step there are evaluated once.
        let mut start = StartPoint::new(t_prev, y_prev);
        let mut reach = |t: f64| -> Result<(f64, Vec<f64>), IntegrationError> {
            let y = self.integrate(&mut start, t, &[])?;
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
                self.integrate(&mut start, b, &upto)?;
            }
        }
        // Samples already due at the restart point (a crossing not confirmed above).
        while self.done < self.times.len() && self.times[self.done] <= b {
            let at = [self.times[self.done]];
            self.integrate(&mut start, b, &at)?;
        }
        Ok((b, yb))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A crossing is an event only outside the round-off band at both ends of the step: not when
    /// the function starts within round-off of its limit (a droop command at ±1e-9 of its scale
    /// at a switch-on) or ends there, nor within the band throughout, nor without a sign change.
    #[test]
    fn only_crossings_outside_round_off_are_events() {
        let noise = [1e-3; 6];
        let at = |i: usize, v: f64| {
            let mut g = [1.0; 6];
            g[i] = v;
            g
        };
        assert_eq!(sign_change(&at(2, 0.5), &at(2, -0.5), &noise), Some(2));
        assert_eq!(sign_change(&at(4, -0.5), &at(4, 0.5), &noise), Some(4));
        assert_eq!(sign_change(&at(1, -1e-4), &at(1, 0.5), &noise), None);
        assert_eq!(sign_change(&at(1, 0.5), &at(1, -1e-4), &noise), None);
        assert_eq!(sign_change(&at(3, 1e-4), &at(3, -1e-4), &noise), None);
        assert_eq!(sign_change(&at(0, 0.5), &at(0, 0.7), &noise), None);
    }
}
