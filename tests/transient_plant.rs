//! The dynamic plant (MODEL.md §1.11) against the steady solver and closed forms.

use std::path::PathBuf;

use nalgebra::DMatrix;

use airlube::model::assist::AssistLaw;
use airlube::model::control::ControlMode;
use airlube::model::injector::last_node_pressure;
use airlube::model::pipe::{mol_rates, steady_inlet_pressure};
use airlube::params::AirDistribution;
use airlube::plant::dynamics::{
    absolute_tolerances, idx, initial_state, DynamicPlant, SetPoints, PIPE_START,
};
use airlube::plant::steady::{solve_pair, solve_point, Mode, PointRequest};
use airlube::plant::Ship;
use airlube::solve::ode::{
    finite_difference_jacobian, integrate, JacobianContext, ModelFault, OdeSystem, Options,
};
use airlube::study::{self, Study};
use airlube::transient::{run, ScenarioSpec};
use airlube::units::kn_to_mps;

fn reference() -> Study {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
    study::load(&path).expect("shipped study loads")
}

fn base_point(ship: &Ship) -> airlube::plant::steady::SteadyPoint {
    let req = PointRequest {
        mode: Mode::ShipSpeed(kn_to_mps(13.0)),
        beta: 0.0,
        law: AssistLaw::None,
    };
    solve_point(ship, &req, None, None).unwrap()
}

/// Started at the β = 0 steady state the plant stays at rest: every derivative ≤ 1e-8 relative to
/// its state's magnitude (per second), MODEL.md §5.7.
#[test]
fn steady_state_is_a_rest_point() {
    let s = reference();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let base = base_point(&ship);
    let y = initial_state(&ship, &base);
    let atol = absolute_tolerances(&ship);
    for (mode, law) in [
        (ControlMode::EngineSpeed, AssistLaw::Droop),
        (ControlMode::ShipSpeed, AssistLaw::Astatic),
    ] {
        let plant = DynamicPlant::new(
            &ship,
            SetPoints {
                mode,
                law,
                n_ref0: base.n_e,
                v_set: base.V_s,
                p_ref: base.P_s,
                g_set: 0.0,
            },
        );
        let mut dy = vec![0.0; plant.dim()];
        plant.rhs(0.0, &y, &mut dy).unwrap();
        for i in 0..y.len() {
            let scale = y[i].abs().max(atol[i]);
            assert!(
                dy[i].abs() <= 1e-8 * scale,
                "state {i}: dy {} scale {scale}",
                dy[i]
            );
        }
    }
}

/// The pipe alone, integrated to rest at a fixed inflow (MODEL.md §5.3): P_1 matches the closed
/// form to 1e-6 relative and the outflow equals the inflow to 1e-6.
#[test]
fn pipe_mol_to_rest_matches_closed_form() {
    struct Pipe {
        air: AirDistribution,
        t_s: f64,
        p_out: f64,
        g: f64,
    }
    impl OdeSystem for Pipe {
        fn dim(&self) -> usize {
            2 * (self.air.nodes - 1)
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), ModelFault> {
            mol_rates(&self.air, self.t_s, self.p_out, self.g, y, dy);
            Ok(())
        }
    }
    let s = reference();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let air = s.plant.air.clone();
    let m = air.nodes - 1;
    let g = 0.2 * s.plant.engine.g_nom;
    let t_s = s.plant.engine.t_s;
    let sys = Pipe {
        air: air.clone(),
        t_s,
        p_out: ship.p_out,
        g,
    };
    let mut y0 = vec![ship.p_out; m];
    y0.extend(vec![0.0; m]);
    let mut atol = vec![1e-3; m];
    atol.extend(vec![1e-8; m]);
    let sol = integrate(&sys, &Options::new(1e-10, atol), 0.0, &y0, 200.0, &[]).unwrap();
    let p_1 = sol.y_final[0];
    let p_n = last_node_pressure(&air, ship.p_out, t_s, g);
    let closed = steady_inlet_pressure(&air, t_s, p_n, g);
    assert!((closed / 241795.227 - 1.0).abs() < 1e-8);
    assert!((p_1 / closed - 1.0).abs() < 1e-6, "P_1 {p_1} vs {closed}");
    assert!((sol.y_final[2 * m - 1] / g - 1.0).abs() < 1e-6);
}

fn spec(name: &str, mode: ControlMode, law: AssistLaw, t_off: Option<f64>) -> ScenarioSpec {
    ScenarioSpec {
        name: name.into(),
        mode,
        law,
        speed: kn_to_mps(13.0),
        beta: 0.2,
        t_on: 20.0,
        t_off,
        t_end: 600.0,
    }
}

/// One equation set: after switch-on in mode V with droop the transient comes to the steady
/// solver's ALS point at the same speed, condition and β. At 600 s (the scenario's end) the plant
/// is inside the §4.5 settling band of it (P_s within 1 %, G_bp within 2 %; speeds, temperature and
/// fuel within 1 %; W_as = K_d ΔP amplifies the P_s residue ten-fold and is checked at the end
/// only) — the ship-speed loop's slow integral
/// (K_iV = 0.02 1/s against a surge time constant of several hundred seconds) is still closing the
/// last per-mille; run on to 4000 s the two agree to 1e-6 relative, i.e. to the integrator's
/// tolerance: the rates the integrator drives to rest are the residuals the steady solver zeroes.
#[test]
fn switch_on_reaches_the_steady_als_point() {
    let s = reference();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let pair = solve_pair(
        &ship,
        &PointRequest {
            mode: Mode::ShipSpeed(kn_to_mps(13.0)),
            beta: 0.2,
            law: AssistLaw::Droop,
        },
        None,
    )
    .unwrap();
    let p = &pair.point;
    for (t_end, tol) in [(600.0, 1e-2), (4000.0, 1e-6)] {
        let mut sc = spec("on_v_droop", ControlMode::ShipSpeed, AssistLaw::Droop, None);
        sc.t_end = t_end;
        let r = run(&ship, &sc).unwrap();
        let y = &r.y_final;
        let last = r.series.t.len() - 1;
        for (name, dynamic, steady) in [
            ("G_bp", r.series.g_bp[last], p.G_als),
            ("n", y[idx::N], p.n_e),
            ("V_s", y[idx::V_S], p.V_s),
            ("P_s", y[idx::P_S], p.P_s),
            ("T_exh", y[idx::T_EXH], p.T_exh),
            ("W_c", y[idx::W_C], p.W_c),
            ("F_p", r.series.f_p[last], p.F_p),
            ("G_f", r.series.g_f[last], p.G_f),
            ("P_1", y[PIPE_START], p.P_bp),
        ] {
            assert!(
                (dynamic / steady - 1.0).abs() < tol,
                "t_end {t_end}: {name}: dynamic {dynamic} steady {steady}"
            );
        }
        assert!(r.figures.passed, "{:?}", r.figures.violated);
        if t_end > 600.0 {
            assert!((r.series.w_as[last] / p.W_as - 1.0).abs() < 1e-5);
        }
    }
}

/// Droop vs astatic (MODEL.md §1.9.4): at the end the droop run uses less assist power and holds a
/// scavenge-pressure deficit W_as/K_d; the astatic run restores P_ref.
#[test]
fn droop_versus_astatic() {
    let s = reference();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let droop = run(
        &ship,
        &spec(
            "on_n_droop",
            ControlMode::EngineSpeed,
            AssistLaw::Droop,
            None,
        ),
    )
    .unwrap();
    let astatic = run(
        &ship,
        &spec(
            "on_n_astatic",
            ControlMode::EngineSpeed,
            AssistLaw::Astatic,
            None,
        ),
    )
    .unwrap();
    let k = droop.series.t.len() - 1;
    let p_ref = droop.series.p_s[0];
    assert!(droop.series.w_as[k] < astatic.series.w_as[k]);
    let deficit = p_ref - droop.series.p_s[k];
    let expected = droop.series.w_as[k] / s.plant.assist.k_d;
    assert!(
        (deficit / expected - 1.0).abs() < 1e-3,
        "deficit {deficit} vs W_as/K_d {expected}"
    );
    assert!((astatic.series.p_s[k] / p_ref - 1.0).abs() < 1e-4);
}

/// The pipe acoustic mode that is least damped, as (real part, |imaginary part|) [1/s], of the
/// plant at state `y` with ALS flow set point `g_set`: eigenvalues of a forward-difference
/// Jacobian with |Im λ| between 50 and 100 s⁻¹.
fn least_damped_acoustic_mode(
    ship: &Ship,
    base: &airlube::plant::steady::SteadyPoint,
    g_set: f64,
    y: &[f64],
) -> (f64, f64) {
    let plant = DynamicPlant::new(
        ship,
        SetPoints {
            mode: ControlMode::EngineSpeed,
            law: AssistLaw::Droop,
            n_ref0: base.n_e,
            v_set: base.V_s,
            p_ref: base.P_s,
            g_set,
        },
    );
    let n = y.len();
    let mut f = vec![0.0; n];
    plant.rhs(0.0, y, &mut f).unwrap();
    let scale: Vec<f64> = absolute_tolerances(ship).iter().map(|a| a / 1e-6).collect();
    let ctx = JacobianContext::new(&f, &scale);
    let mut jac = DMatrix::zeros(n, n);
    finite_difference_jacobian(&plant, 0.0, y, &ctx, &mut jac).unwrap();
    jac.complex_eigenvalues()
        .iter()
        .filter(|l| (50.0..100.0).contains(&l.im.abs()))
        .map(|l| (l.re, l.im.abs()))
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |a, b| if b.0 > a.0 { b } else { a },
        )
}

/// Why the run caps its steps after a switch-off (`transient::H_MAX_OFF`): with the ALS on, the
/// pipe's acoustic modes (≈ 71 s⁻¹) are damped by turbulent friction and the injector drop; at the
/// end of a switch-off (flow ≈ 1e-4 kg/s, laminar friction, injector drop G|G| with zero slope)
/// they are almost undamped, decay times of several hundred seconds. The capped step keeps
/// h|λ| ≤ 15 for them, so the stiffness-filtered error estimate still sees their error.
#[test]
fn acoustic_modes_are_nearly_undamped_after_switch_off() {
    let s = reference();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let base = base_point(&ship);
    let g_on = 0.2 * s.plant.engine.g_nom;
    let on = run(
        &ship,
        &spec("on", ControlMode::EngineSpeed, AssistLaw::Droop, None),
    )
    .unwrap();
    let off = run(
        &ship,
        &spec(
            "off",
            ControlMode::EngineSpeed,
            AssistLaw::Droop,
            Some(320.0),
        ),
    )
    .unwrap();
    let (re_on, im_on) = least_damped_acoustic_mode(&ship, &base, g_on, &on.y_final);
    let (re_off, im_off) = least_damped_acoustic_mode(&ship, &base, 0.0, &off.y_final);
    assert!(re_on < -0.1, "ALS on: {re_on} ± {im_on}j");
    assert!(
        re_off < 0.0 && re_off > -0.01,
        "switch-off: {re_off} ± {im_off}j"
    );
    assert!(airlube::transient::H_MAX_OFF * im_off < 15.0, "{im_off}");
}
