//! The plant's Jacobian structure, on which the integrator's banded/Schur factorisation of the
//! iteration matrices rests (`crates/numerics/src/ode/linear.rs`): the pattern of `DynamicPlant` holds every
//! non-zero of the Jacobian, and the structured factorisation gives the dense one's answers.

use std::path::PathBuf;

use nalgebra::DMatrix;

use airlube::model::assist::AssistLaw;
use airlube::model::control::ControlMode;
use airlube::plant::dynamics::{absolute_tolerances, initial_state, DynamicPlant, SetPoints};
use airlube::plant::steady::{solve_point, Mode, PointRequest};
use airlube::plant::Ship;
use airlube::solve::ode::{
    finite_difference_jacobian, grouped_finite_difference_jacobian, integrate, JacobianContext,
    ModelFault, OdeSystem, Options,
};
use airlube::study::{self, Study};
use airlube::units::kn_to_mps;

fn reference() -> Study {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
    study::load(&path).expect("shipped study loads")
}

/// The plant right after a switch-on in mode N with droop, from the β = 0 steady state, and that
/// state; `k_dn` sets the governor's derivative gain (a filter state when ≠ 0).
fn switched_on(s: &mut Study, k_dn: f64) -> (Ship<'_>, SetPoints, Vec<f64>) {
    s.plant.controllers.k_dn = k_dn;
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let req = PointRequest {
        mode: Mode::ShipSpeed(kn_to_mps(13.0)),
        beta: 0.0,
        law: AssistLaw::None,
    };
    let base = solve_point(&ship, &req, None, None).unwrap();
    let set = SetPoints {
        mode: ControlMode::EngineSpeed,
        law: AssistLaw::Droop,
        n_ref0: base.n_e,
        v_set: base.V_s,
        p_ref: base.P_s,
        g_set: 0.2 * s.plant.engine.g_nom,
    };
    let y = initial_state(&ship, &base);
    (ship, set, y)
}

/// The plant with the same right-hand side and Jacobian but no pattern, so the integrator
/// factorises its iteration matrices densely.
struct Dense<'a>(DynamicPlant<'a>);

impl OdeSystem for Dense<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), ModelFault> {
        self.0.rhs(t, y, dydt)
    }
    fn jacobian(
        &self,
        t: f64,
        y: &[f64],
        ctx: &JacobianContext<'_>,
        jac: &mut DMatrix<f64>,
    ) -> Result<(), ModelFault> {
        self.0.jacobian(t, y, ctx, jac)
    }
}

/// Every entry of a dense forward-difference Jacobian outside the plant's pattern is zero, at a
/// state 30 s into a switch-on (valve, pipe flow and assist all active), with and without the
/// governor's filter state: the grouped Jacobian (zero outside the pattern) equals the dense one
/// to the differences' round-off.
#[test]
fn plant_pattern_holds_every_jacobian_entry() {
    for k_dn in [0.0, 0.5] {
        let mut s = reference();
        let (ship, set, y0) = switched_on(&mut s, k_dn);
        let plant = DynamicPlant::new(&ship, set);
        let atol = absolute_tolerances(&ship);
        let y = integrate(
            &plant,
            &Options::new(1e-6, atol.clone()),
            20.0,
            &y0,
            50.0,
            &[],
        )
        .unwrap()
        .y_final;
        let n = plant.dim();
        let mut f = vec![0.0; n];
        plant.rhs(50.0, &y, &mut f).unwrap();
        let typical: Vec<f64> = atol.iter().map(|a| a / 1e-6).collect();
        let ctx = JacobianContext::new(&f, &typical);
        let (mut dense, mut grouped) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        finite_difference_jacobian(&plant, 50.0, &y, &ctx, &mut dense).unwrap();
        let pattern = plant.jacobian_pattern().unwrap();
        grouped_finite_difference_jacobian(&plant, 50.0, &y, pattern, &ctx, &mut grouped).unwrap();
        for j in 0..n {
            let col = dense.column(j).amax().max(1e-300);
            for i in 0..n {
                let d = (dense[(i, j)] - grouped[(i, j)]).abs();
                assert!(
                    d <= 1e-6 * col,
                    "k_dn {k_dn}: ∂f{i}/∂y{j} = {} outside the pattern ({})",
                    dense[(i, j)],
                    grouped[(i, j)]
                );
            }
        }
    }
}

/// The banded/Schur factorisation and the dense one integrate the plant alike: 80 s of a
/// switch-on end in the same state to 1e-9 relative (round-off of the factorisations).
#[test]
fn structured_and_dense_factorisations_agree() {
    let mut s = reference();
    let (ship, set, y0) = switched_on(&mut s, 0.0);
    let plant = DynamicPlant::new(&ship, set);
    let atol = absolute_tolerances(&ship);
    let options = Options::new(1e-6, atol.clone());
    let banded = integrate(&plant, &options, 20.0, &y0, 100.0, &[]).unwrap();
    let dense = integrate(&Dense(plant.clone()), &options, 20.0, &y0, 100.0, &[]).unwrap();
    assert_eq!(banded.stats.n_accepted, dense.stats.n_accepted);
    for (i, (a, b)) in banded.y_final.iter().zip(&dense.y_final).enumerate() {
        let scale = b.abs().max(atol[i] / 1e-6);
        assert!((a - b).abs() <= 1e-9 * scale, "state {i}: {a} vs {b}");
    }
}
