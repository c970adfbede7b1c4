//! The 2026-12-16 revisions of MODEL.md (§4.3, §4.5, §5.8), each pinned to numbers from outside the
//! code: the §4.5 and §5.8 reference values of the independent implementation, MODEL.md data-sheet
//! limits, and hand calculations.

mod common;

use common::root;

use std::path::Path;

use airlube::design::Design;
use airlube::evaluate::aggregate::totals;
use airlube::evaluate::evaluate;
use airlube::model::assist::AssistLaw;
use airlube::model::control::ControlMode;
use airlube::plant::dynamics::{state_dim, DynamicPlant};
use airlube::plant::steady::{
    solve_pair, solve_point, Mode, PointRequest, SteadyError, SteadyPoint,
};
use airlube::plant::Ship;
use airlube::profile::{self, Profile};
use airlube::solve::ode::OdeSystem;
use airlube::study::Policy;
use airlube::study::{self, Study};
use airlube::transient::{run, run_with_rtol, ScenarioSpec};
use airlube::units::kn_to_mps;

fn reference() -> Study {
    study::load(&root().join("studies/bulker60k.toml")).expect("shipped study loads")
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn pair(
    s: &Study,
    cond: &str,
    mode: Mode,
    beta: f64,
    law: AssistLaw,
) -> (SteadyPoint, SteadyPoint) {
    let ship = Ship::new(&s.plant, cond).unwrap();
    let p = solve_pair(&ship, &PointRequest { mode, beta, law }, None).unwrap();
    (p.baseline, p.point)
}

/// §4.3 item 3: P_ref is the β = 0 baseline's P_s for every assist law, including none. Ballast
/// 14.5 kn with 9 % bleed and no assist loses 0.55 bar of scavenge pressure (issue 10), more than
/// dPs_max = 0.40 bar (MODEL.md §3): the point is infeasible on the scavenge-deficit limit. The
/// 0.55 bar is quoted to two digits, hence ±0.01 bar.
#[test]
fn assist_none_is_held_to_the_baseline_scavenge_pressure() {
    let s = reference();
    let (base, p) = pair(
        &s,
        "ballast",
        Mode::ShipSpeed(kn_to_mps(14.5)),
        0.09,
        AssistLaw::None,
    );
    assert_eq!(p.P_ref, base.P_s, "P_ref must be the baseline P_s");
    let fall = base.P_s - p.P_s;
    assert!((fall - 0.55e5).abs() < 0.01e5, "P_s falls {fall} Pa");
    assert!(!p.feasible);
    assert!(
        p.violated.iter().any(|v| v == "scavenge_deficit"),
        "violated {:?}",
        p.violated
    );
}

/// §4.3 item 11: F_p ≤ F_max = 1.10 and n ≥ n_min = 0.4375 rev/s (MODEL.md §3 data sheet).
/// Mode N just below n_min (0.43 rev/s) breaks `underspeed`, just above (0.45) does not; the MCR
/// point (F_p = 1.009877, §5.7) keeps the rack limit, a laden 16 kn point (beyond MCR: the rack
/// must exceed 1.10 to give the ~145 % MCR torque there, P ∝ V³) breaks it.
#[test]
fn fuel_rack_and_minimum_speed_are_limits() {
    let s = reference();
    assert_eq!(s.plant.engine.f_max, 1.10);
    assert_eq!(s.plant.controllers.n_min, 0.4375);
    let (low, _) = pair(&s, "laden", Mode::EngineSpeed(0.43), 0.0, AssistLaw::None);
    assert!(
        low.violated.iter().any(|v| v == "underspeed"),
        "{:?}",
        low.violated
    );
    let (ok, _) = pair(&s, "laden", Mode::EngineSpeed(0.45), 0.0, AssistLaw::None);
    assert!(
        !ok.violated.iter().any(|v| v == "underspeed"),
        "{:?}",
        ok.violated
    );
    let (mcr, _) = pair(&s, "laden", Mode::EngineSpeed(1.75), 0.0, AssistLaw::None);
    assert!((mcr.F_p - 1.009877).abs() < 1e-5);
    assert!(!mcr.violated.iter().any(|v| v == "fuel_rack"));
    let (fast, _) = pair(
        &s,
        "laden",
        Mode::ShipSpeed(kn_to_mps(16.0)),
        0.0,
        AssistLaw::None,
    );
    assert!(fast.F_p > 1.10, "F_p {}", fast.F_p);
    assert!(
        fast.violated.iter().any(|v| v == "fuel_rack"),
        "{:?}",
        fast.violated
    );
    assert!(!fast.envelope_violations().is_empty());
}

fn two_bin_profile(s: &Study) -> Profile {
    let text = "[profile]\nname = \"envelope\"\n\n[[condition]]\nname = \"laden\"\nspeed_kn = [13.0, 14.5]\nhours = [350.0, 100.0]\n";
    profile::parse(text, Path::new("envelope.toml"), &s.plant).unwrap()
}

/// §4.3 baseline envelope: laden 14.5 kn is beyond MCR (the §4.4 sample profile omits it for that
/// reason; MCR is at 14.2672 kn, §5.7). In a profile it is reported outside the engine envelope
/// with the power limit, gets no ALS point, and its 100 h are reported separately: the fuel
/// totals are those of the 13 kn bin alone, 350 h × 3600 s/h × 0.244682 kg/s (§5.7 G_f)
/// = 308.33932 t (tolerance 1e-5 relative: G_f is given to 6 digits).
#[test]
fn laden_14_5_kn_is_outside_the_engine_envelope() {
    let s = reference();
    let p = two_bin_profile(&s);
    let eval = evaluate(&s.plant, &p, &Design::start(&s), Policy::Reference);
    let fast = &eval.bins[1];
    assert_eq!(fast.speed_kn, 14.5);
    assert!(fast.is_outside_envelope());
    assert!(
        fast.outside_envelope.iter().any(|l| l == "power_limit"),
        "{:?}",
        fast.outside_envelope
    );
    assert!(fast.als.is_none() && !fast.als_on);
    assert!(fast.status().contains("outside the engine envelope"));
    assert!(!eval.bins[0].is_outside_envelope());
    let t = totals(&eval, s.fuel.carbon_factor);
    assert_eq!(t.outside_envelope_hours, 100.0);
    assert_eq!(t.total_hours, 450.0);
    assert!(rel(t.fuel_base_t, 350.0 * 3600.0 * 0.244682 / 1e3) < 1e-5);
    let w = eval.warnings();
    assert_eq!(w.len(), 1);
    assert!(
        w[0].contains("14.5") && w[0].contains("power_limit"),
        "{w:?}"
    );
}

/// §4.3 uniqueness: at 27 rpm (mode N, 0.45 rev/s) with 10 % bleed and the droop law the steady
/// equations have two solutions, AFR ≈ 38 and AFR ≈ 22 (issue 10; the second with a hot exhaust,
/// MODEL.md §4.3). The solver returns the one connected to the baseline along β: AFR within
/// 38 ± 0.5 (the precision of the quoted value) with an exhaust below the 723 K limit. Without
/// assist the bleed (4 × the engine's own air flow) drives the connected branch itself to a rich,
/// hot point (AFR ≈ 17), which is infeasible.
#[test]
fn low_load_bleed_returns_the_physical_branch() {
    let s = reference();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let solve = |law| {
        let req = PointRequest {
            mode: Mode::EngineSpeed(0.45),
            beta: 0.1,
            law,
        };
        solve_pair(&ship, &req, None)
    };
    let p = solve(AssistLaw::Droop).unwrap().point;
    assert!((p.AFR - 38.0).abs() < 0.5, "AFR {}", p.AFR);
    assert!(p.T_exh < 723.15, "T_exh {}", p.T_exh);
    let a = solve(AssistLaw::Astatic).unwrap().point;
    assert!(
        a.AFR > 30.0 && a.T_exh < 723.15,
        "AFR {} T_exh {}",
        a.AFR,
        a.T_exh
    );
    // No assist: the branch connected to the baseline runs continuously (no step of the
    // continuation jumps) down to a hot, rich point; it is returned and reported infeasible.
    let n = solve(AssistLaw::None).unwrap().point;
    assert!(
        !n.feasible && n.violated.iter().any(|v| v == "afr_min"),
        "{:?}",
        n.violated
    );
}

/// §1.12 / §4.3 item 10: a NaN in the data makes the solve a named non-finite failure, never a
/// converged point.
#[test]
fn non_finite_intermediate_is_a_failure() {
    let mut s = reference();
    s.plant.engine.xi_w = f64::NAN;
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let req = PointRequest {
        mode: Mode::ShipSpeed(kn_to_mps(13.0)),
        beta: 0.0,
        law: AssistLaw::None,
    };
    let err = solve_point(&ship, &req, None, None).unwrap_err();
    assert!(matches!(err, SteadyError::NonFinite(_)), "{err:?}");
    assert!(err.to_string().contains("non-finite"));
}

/// §5.8 reference ALS points, laden 13 kn mode V, β = 0.20, droop (K_d 10 W/Pa, W_as,max 800 kW)
/// and astatic: every field to 1e-6 relative, the tolerance §5.8 states (the values are given to
/// 10 significant digits).
#[test]
fn reference_als_points_5_8() {
    let s = reference();
    assert_eq!(s.plant.assist.k_d, 10.0);
    assert_eq!(s.plant.assist.w_as_max, 800e3);
    let table = [
        (
            AssistLaw::Droop,
            [
                4557799.087,
                256725.4633,
                613.2102745,
                10.48559825,
                0.2180903413,
                0.7664896792,
                308823.2914,
                0.03246327380,
            ],
        ),
        (
            AssistLaw::Astatic,
            [
                4557799.087,
                287607.7924,
                572.3838448,
                12.11074043,
                0.2174984492,
                0.7644094442,
                495879.0581,
                -0.01128221557,
            ],
        ),
    ];
    for (law, want) in table {
        let (base, p) = pair(&s, "laden", Mode::ShipSpeed(kn_to_mps(13.0)), 0.2, law);
        assert!(rel(base.P_s, 2.87608e5) < 1e-5, "P_ref {}", base.P_s);
        let got = [
            p.P_B,
            p.P_s,
            p.T_exh,
            p.G_a,
            p.G_f,
            p.F_p,
            p.W_as,
            p.net_saving,
        ];
        let names = ["P_B", "P_s", "T_exh", "G_a", "G_f", "F_p", "W_as", "s"];
        for ((name, g), w) in names.iter().zip(got).zip(want) {
            assert!(rel(g, w) < 1e-6, "{law:?} {name}: got {g}, want {w}");
        }
        assert!(p.feasible || law == AssistLaw::Astatic, "{:?}", p.violated);
    }
}

/// §5.8 sample profile (§4.4), start design, reference policy, droop: profile net saving
/// 0.021351912 (1e-6 relative, as §5.8) with the ALS on 1,600 h of 5,350 h (exact).
#[test]
fn sample_profile_net_saving_5_8() {
    let s = reference();
    let p = profile::load(&root().join("profiles/bulker60k_sample.toml"), &s.plant).unwrap();
    let design = Design::start(&s);
    assert_eq!(design.assist_law, AssistLaw::Droop);
    let eval = evaluate(&s.plant, &p, &design, Policy::Reference);
    let t = totals(&eval, s.fuel.carbon_factor);
    assert_eq!(t.total_hours, 5350.0);
    assert_eq!(t.als_on_hours, 1600.0);
    assert_eq!(t.outside_envelope_hours, 0.0);
    assert!(
        rel(t.net_saving, 0.021351912) < 1e-6,
        "net saving {}",
        t.net_saving
    );
}

fn switch_on(name: &str, mode: ControlMode, law: AssistLaw, t_off: Option<f64>) -> ScenarioSpec {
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

/// §4.5 settling (revised): the four switch-on reference settling times, N droop 7.6 s, N astatic
/// 13.3 s, V droop 125.6 s, V astatic 13.3 s, measured against the steady state at the final set
/// points. The times live on the 0.1 s output grid, so the tolerance is one sample (±0.1 s). The
/// valve never saturates in these runs.
#[test]
fn reference_settling_times_4_5() {
    let s = reference();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    for (mode, law, want) in [
        (ControlMode::EngineSpeed, AssistLaw::Droop, 7.6),
        (ControlMode::EngineSpeed, AssistLaw::Astatic, 13.3),
        (ControlMode::ShipSpeed, AssistLaw::Droop, 125.6),
        (ControlMode::ShipSpeed, AssistLaw::Astatic, 13.3),
    ] {
        let r = run(&ship, &switch_on("on", mode, law, None)).unwrap();
        let f = &r.figures;
        let t = f.t_settle.expect("settled");
        assert!(
            (t - want).abs() <= 0.1 + 1e-9,
            "{mode:?} {law:?}: t_settle {t}, want {want}"
        );
        assert_eq!(f.valve_saturated_s, 0.0);
        assert!(!f.violated.iter().any(|x| x == "valve_saturated"));
        // The target is the steady solver's ALS point (§5.8 P_s for mode V).
        if mode == ControlMode::ShipSpeed {
            let p_ss = if law == AssistLaw::Droop {
                256725.4633
            } else {
                287607.7924
            };
            assert!(rel(f.P_s_target.unwrap(), p_ss) < 1e-6);
        }
    }
}

/// §4.5 valve saturation: a valve too small for the flow (d_pipe 0.15 m at 30 % bleed: the valve
/// bore is the pipe bore, §1.8.1) stays fully open short of the set point; the run reports
/// `valve_saturated`, not a settling failure.
#[test]
fn undersized_valve_reports_valve_saturated() {
    let mut s = reference();
    s.plant.air.diameter = 0.15;
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let mut sc = switch_on("small", ControlMode::EngineSpeed, AssistLaw::Droop, None);
    sc.beta = 0.3;
    let r = run(&ship, &sc).unwrap();
    let f = &r.figures;
    assert!(f.valve_saturated_s > 10.0, "{}", f.valve_saturated_s);
    assert!(
        f.violated.iter().any(|x| x == "valve_saturated"),
        "{:?}",
        f.violated
    );
    assert!(
        !f.violated.iter().any(|x| x == "settling_time"),
        "{:?}",
        f.violated
    );
}

/// §4.5 switch-off accuracy: the key figures of the shipped study's switch-off scenarios
/// (onoff_n_droop, onoff_v_droop) at the §0.4 tolerance (rtol 1e-6) agree with a tight run
/// (rtol 1e-10) to 1e-5 of each signal's scale.
///
/// The criterion is relative to the scale of the signal, not to the figure itself: Δn_final is
/// compared per unit of n_MCR (MODEL.md's `dn_final_rel`; in mode N, Δn_final ≈ 1.8e-5 rev/s, so
/// its own relative error would measure round-off), ΔV_final per unit of the initial V_s, the
/// pressures relative to P_s, AFR_min relative to itself, max |n − n_ref|/n_MCR is already per
/// unit, and the settling time must be the same sample of the 0.1 s grid. After the switch-off the
/// pipe's acoustic modes are nearly undamped; the run caps its steps there
/// (`transient::H_MAX_OFF`), without which P_s,max was 4e-5 off in mode V.
#[test]
fn switch_off_matches_a_tight_run() {
    let s = reference();
    let n_mcr = s.plant.engine.n_mcr;
    for name in ["onoff_n_droop", "onoff_v_droop"] {
        let sc = s.scenarios.iter().find(|x| x.name == name).unwrap();
        let spec = ScenarioSpec::from_study(sc);
        assert!(spec.t_off.is_some(), "{name}");
        let ship = Ship::new(&s.plant, &sc.condition).unwrap();
        let a = run(&ship, &spec).unwrap().figures;
        let b = run_with_rtol(&ship, &spec, 1e-10).unwrap().figures;
        let v_kn = airlube::units::mps_to_kn(spec.speed);
        for (what, err) in [
            ("dn_final/n_MCR", (a.dn_final - b.dn_final).abs() / n_mcr),
            ("dn_final_rel", (a.dn_final_rel - b.dn_final_rel).abs()),
            ("dV_final/V_s", (a.dV_final_kn - b.dV_final_kn).abs() / v_kn),
            ("P_s_max", rel(a.P_s_max, b.P_s_max)),
            ("P_s_min", rel(a.P_s_min, b.P_s_min)),
            ("AFR_min", rel(a.AFR_min, b.AFR_min)),
            ("max_dn_rel", (a.max_dn_rel - b.max_dn_rel).abs()),
        ] {
            assert!(err < 1e-5, "{name} {what}: error {err:e}");
        }
        assert_eq!(a.t_settle, b.t_settle, "{name}");
    }
}

/// §1.9.1 governor with derivative action: K_dn > 0 gets a real filter state x_f (50 states for
/// N = 20), at rest at the β = 0 steady state; the derivative acts during the transient (a
/// different speed excursion) and vanishes at rest (the same final state as the PI governor).
#[test]
fn governor_derivative_filter_is_a_state() {
    let s = reference();
    let mut sd = reference();
    sd.plant.controllers.k_dn = 0.5;
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let ship_d = Ship::new(&sd.plant, "laden").unwrap();
    assert_eq!(state_dim(&ship), 49);
    assert_eq!(state_dim(&ship_d), 50);
    // Rest point: all derivatives vanish at the β = 0 steady state (§5.7: ≤ 1e-8 relative).
    let sc = switch_on("d", ControlMode::EngineSpeed, AssistLaw::Droop, None);
    let r = run(&ship_d, &sc).unwrap();
    let base = &r.series;
    let plant = DynamicPlant::new(
        &ship_d,
        airlube::plant::dynamics::SetPoints {
            mode: ControlMode::EngineSpeed,
            law: AssistLaw::Droop,
            n_ref0: base.n[0],
            v_set: base.v_s[0],
            p_ref: base.p_s[0],
            g_set: 0.0,
        },
    );
    let y0 = {
        let bp = solve_point(
            &ship_d,
            &PointRequest {
                mode: Mode::ShipSpeed(kn_to_mps(13.0)),
                beta: 0.0,
                law: AssistLaw::None,
            },
            None,
            None,
        )
        .unwrap();
        airlube::plant::dynamics::initial_state(&ship_d, &bp)
    };
    let mut d = vec![0.0; y0.len()];
    plant.rhs(0.0, &y0, &mut d).unwrap();
    assert_eq!(d[49], 0.0);
    let pi = run(&ship, &sc).unwrap();
    assert!(rel(r.figures.max_dn_rel, pi.figures.max_dn_rel) > 1e-3);
    let k = r.series.t.len() - 1;
    assert!(rel(r.series.p_s[k], pi.series.p_s[k]) < 1e-6);
    assert!(rel(r.series.n[k], pi.series.n[k]) < 1e-6);
    assert!(r.figures.passed, "{:?}", r.figures.violated);
}
