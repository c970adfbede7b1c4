//! Integrations restarted from one point (`integrate_from` with a `StartPoint`, as the transient
//! driver's event location makes them) give exactly the results of fresh integrations, with
//! f, the Jacobian and the first step at the start evaluated once.

use airlube::solve::ode::{
    integrate, integrate_from, JacobianPattern, ModelFault, OdeSystem, Options, StartPoint,
};

/// A stiff, lightly damped oscillator (−0.5 ± 70j s⁻¹, the pipe's acoustic mode) driving a slow
/// nonlinear state, with a tridiagonal pattern: y₀' = y₁, y₁' = −4900.25·y₀ − y₁ + 1,
/// y₂' = −0.01·y₂·(1 + y₁²).
struct Driven {
    pattern: JacobianPattern,
}

impl Driven {
    fn new() -> Self {
        let nz = [(0, 1), (1, 0), (1, 1), (2, 1), (2, 2)];
        Self {
            pattern: JacobianPattern::new(3, nz).unwrap(),
        }
    }
}

impl OdeSystem for Driven {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        dydt[0] = y[1];
        dydt[1] = -4900.25 * y[0] - y[1] + 1.0;
        dydt[2] = -0.01 * y[2] * (1.0 + y[1] * y[1]);
        Ok(())
    }
    fn jacobian_pattern(&self) -> Option<&JacobianPattern> {
        Some(&self.pattern)
    }
}

/// Trial ends of a bracket search from one point: every restarted integration equals the fresh
/// one bit for bit (states, final state, step counts); after the first, none evaluates a
/// Jacobian and each saves the evaluations at the start.
#[test]
fn restarts_equal_fresh_integrations_with_fewer_evaluations() {
    let sys = Driven::new();
    let options = Options::new(1e-6, vec![1e-9, 1e-7, 1e-6]);
    let y0 = [1e-4, 0.0, 1.0];
    let mut start = StartPoint::new(0.5, &y0);
    assert_eq!((start.t0(), start.y0()), (0.5, &y0[..]));
    for (k, t_end) in [2.0, 1.2, 0.9, 1.05, 0.5000001, 3.0]
        .into_iter()
        .enumerate()
    {
        let grid = [0.5, 0.5 + (t_end - 0.5) / 3.0, t_end];
        let fresh = integrate(&sys, &options, 0.5, &y0, t_end, &grid).unwrap();
        let again = integrate_from(&sys, &options, &mut start, t_end, &grid).unwrap();
        assert_eq!(again.states, fresh.states, "t_end {t_end}");
        assert_eq!(again.y_final, fresh.y_final, "t_end {t_end}");
        assert_eq!(again.stats.n_accepted, fresh.stats.n_accepted);
        assert_eq!(again.stats.n_lu, fresh.stats.n_lu);
        if k == 0 {
            assert_eq!(again.stats, fresh.stats);
        } else {
            assert_eq!(again.stats.n_jac + 1, fresh.stats.n_jac);
            assert!(again.stats.n_rhs < fresh.stats.n_rhs, "{:?}", again.stats);
        }
    }
}
