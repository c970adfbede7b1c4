//! Plant-level verification: MODEL.md §5.5–§5.7 reference values, conservation at steady state, and
//! monotonic properties of the steady solution.

use std::path::PathBuf;

use airlube::model::assist::AssistLaw;
use airlube::model::{engine, hull};
use airlube::plant::steady::{solve_pair, Limit, Mode, PointRequest, SteadyPoint};
use airlube::plant::Ship;
use airlube::study::{self, Study};
use airlube::units::kn_to_mps;
use proptest::prelude::*;

fn reference() -> Study {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
    study::load(&path).expect("shipped study loads")
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn point(s: &Study, cond: &str, mode: Mode, beta: f64, law: AssistLaw) -> SteadyPoint {
    let ship = Ship::new(&s.plant, cond).unwrap();
    solve_pair(&ship, &PointRequest { mode, beta, law }, None)
        .unwrap()
        .point
}

/// §5.7 reference point, laden 13 kn β = 0: tolerance 1e-5 relative (as stated there), AFR 1e-3
/// absolute. The reference values are given to 6 significant digits, so 1e-5 is the tightest check
/// they support.
#[test]
fn reference_point_13kn_laden() {
    let s = reference();
    let p = point(
        &s,
        "laden",
        Mode::ShipSpeed(kn_to_mps(13.0)),
        0.0,
        AssistLaw::None,
    );
    let want = [
        ("n", p.n_e, 1.589687),
        ("rpm", p.rpm, 95.381),
        ("J", p.J, 0.434053),
        ("K_T", p.K_T, 0.155689),
        ("K_Q", p.K_Q, 0.0197912),
        ("T_p", p.T_p, 635282.0),
        ("R_t", p.R_t, 508226.0),
        ("Q_e", p.Q_e, 513910.0),
        ("P_B", p.P_B, 5133.09e3),
        ("F_p", p.F_p, 0.833697),
        ("P_s", p.P_s, 2.87608e5),
        ("P_c", p.P_c, 2.89591e5),
        ("P_exh", p.P_exh, 2.62674e5),
        ("T_exh", p.T_exh, 613.780),
        ("G_a", p.G_a, 11.7421),
        ("G_c", p.G_c, 11.7421),
        ("G_f", p.G_f, 0.244682),
        ("eta_c", p.eta_c, 0.996233),
        ("IMEP", p.IMEP, 14.8670e5),
        ("FMEP", p.FMEP, 1.16270e5),
        ("W_T", p.W_T, 1.50089e6),
        ("W_c", p.W_c, 1.50089e6),
        ("SFOC", p.SFOC, 171.604),
    ];
    for (name, got, exp) in want {
        assert!(rel(got, exp) < 1e-5, "{name}: got {got}, want {exp}");
    }
    assert!((p.AFR - 47.989).abs() < 1e-3, "AFR {}", p.AFR);
    assert!((p.load - 0.7505).abs() < 1e-4, "load {}", p.load);
    assert_eq!(p.status, "converged");
    assert!(p.feasible, "violated: {:?}", p.violated);
}

/// §5.7 MCR check: laden, mode N at n_MCR, β = 0 (1e-5 relative, AFR 1e-3 absolute). P_B is
/// 100.36 % MCR, so the point is reported infeasible on the power limit.
#[test]
fn mcr_point_mode_n() {
    let s = reference();
    let p = point(&s, "laden", Mode::EngineSpeed(1.75), 0.0, AssistLaw::None);
    let want = [
        ("V_kn", p.V_kn, 14.2672),
        ("P_B", p.P_B, 6864.80e3),
        ("F_p", p.F_p, 1.009877),
        ("P_s", p.P_s, 3.60827e5),
        ("P_exh", p.P_exh, 3.30787e5),
        ("T_exh", p.T_exh, 639.197),
        ("G_a", p.G_a, 14.4655),
        ("G_f", p.G_f, 0.326279),
        ("SFOC", p.SFOC, 171.105),
    ];
    for (name, got, exp) in want {
        assert!(rel(got, exp) < 1e-5, "{name}: got {got}, want {exp}");
    }
    assert!((p.AFR - 44.335).abs() < 1e-3);
    assert!((p.load - 1.0036).abs() < 1e-4);
    assert!(p.violated.contains(&Limit::PowerLimit));
}

/// Mass and power balances at steady state (P10, P11, P15): G_c = G_a + G_als,
/// G_exh = G_a + G_f, W_c = W_T + W_as, to the Newton tolerance (1e-11 of G_nom ≈ 1.4e-10 kg/s).
#[test]
fn conservation_at_steady_state() {
    let s = reference();
    for (cond, v, beta, law) in [
        ("laden", 13.0, 0.0, AssistLaw::None),
        ("laden", 13.0, 0.2, AssistLaw::Droop),
        ("laden", 11.0, 0.15, AssistLaw::Astatic),
        ("ballast", 14.0, 0.2, AssistLaw::Droop),
        ("ballast", 12.0, 0.1, AssistLaw::None),
    ] {
        let p = point(&s, cond, Mode::ShipSpeed(kn_to_mps(v)), beta, law);
        assert!(
            (p.G_c - p.G_a - p.G_als).abs() < 1e-8,
            "{cond} {v} receiver"
        );
        assert!((p.G_exh - p.G_a - p.G_f).abs() < 1e-8, "{cond} {v} exhaust");
        assert!(
            (p.W_c - p.W_T - p.W_as).abs() < 1e-6 * p.W_c,
            "{cond} {v} power"
        );
        // Torque balance of the shaft (P7) and the surge balance (P8).
        assert!((p.Q_e - p.Q_p / s.plant.propeller.eta_s).abs() < 1e-6 * p.Q_e);
        let cond_data = s.plant.condition(cond).unwrap();
        let surge = (1.0 - cond_data.thrust_deduction) * p.T_p - p.C_r * p.R_t;
        assert!(surge.abs() < 1e-6 * p.R_t, "{cond} {v} surge {surge}");
    }
}

/// ALS point at laden 13 kn, β = 0.2: the droop law's static characteristic holds,
/// P_s = P_ref − W_as/K_d, and the astatic law restores P_ref (to the Newton tolerance).
#[test]
fn assist_laws_at_steady_state() {
    let s = reference();
    let v = Mode::ShipSpeed(kn_to_mps(13.0));
    let droop = point(&s, "laden", v, 0.2, AssistLaw::Droop);
    let astatic = point(&s, "laden", v, 0.2, AssistLaw::Astatic);
    let k_d = s.plant.assist.k_d;
    assert!((droop.P_s - (droop.P_ref - droop.W_as / k_d)).abs() < 1e-4);
    assert!((astatic.P_s - astatic.P_ref).abs() < 1e-4);
    assert!(astatic.W_as > droop.W_as);
    assert!(droop.net_saving > astatic.net_saving);
    assert_eq!(droop.status, "converged");
}

/// §5.5 resistance and ALS table (7 significant digits; 1e-6 relative, C_r 1e-6 absolute).
#[test]
fn resistance_and_als_table() {
    let s = reference();
    let pl = &s.plant;
    let rows = [
        (
            "laden",
            10.0,
            1.566336e-3,
            202655.7,
            299709.0,
            298149.4,
            6.20419e-3,
            0.887550,
        ),
        (
            "laden",
            13.0,
            1.515999e-3,
            331481.5,
            506455.5,
            508225.5,
            4.77245e-3,
            0.906648,
        ),
        (
            "laden",
            14.0,
            1.502220e-3,
            380945.9,
            591604.3,
            593762.0,
            4.43156e-3,
            0.912229,
        ),
        (
            "ballast",
            12.0,
            1.531096e-3,
            220210.7,
            322452.1,
            322749.9,
            6.98635e-3,
            0.845168,
        ),
        (
            "ballast",
            14.0,
            1.502220e-3,
            294078.5,
            439121.5,
            440158.8,
            5.98830e-3,
            0.859388,
        ),
    ];
    for (cond, v_kn, c_f, r_f, r_m, r_t, t_a, c_r) in rows {
        let c = pl.condition(cond).unwrap();
        let v = kn_to_mps(v_kn);
        let m = hull::method_resistance(&pl.env, &pl.hull, c, v);
        assert!(rel(m.c_f, c_f) < 1e-6, "{cond} {v_kn} C_F {}", m.c_f);
        assert!(rel(m.r_f, r_f) < 1e-6, "{cond} {v_kn} R_F {}", m.r_f);
        assert!(rel(m.r_method, r_m) < 1e-6, "{cond} {v_kn} R_method");
        assert!(
            rel(hull::regression_resistance(&c.k, v), r_t) < 1e-6,
            "{cond} {v_kn} R_t"
        );
        let g = 0.2 * pl.engine.g_nom;
        let ta = hull::air_layer_thickness(&pl.env, &pl.hull, c, g, v);
        assert!(rel(ta, t_a) < 1e-5, "{cond} {v_kn} t_a {ta}");
        let cr = hull::resistance_ratio(&pl.env, &pl.hull, c, &pl.als_drag, ta, v);
        assert!((cr - c_r).abs() < 1e-6, "{cond} {v_kn} C_r {cr}");
    }
}

/// §5.6 engine closures and the compressor root (7 significant digits → 1e-6 relative).
#[test]
fn engine_closures() {
    let s = reference();
    let e = &s.plant.engine;
    for (afr, eta) in [
        (15.0, 0.0799556),
        (20.0, 0.6001503),
        (26.0, 0.8529035),
        (30.0, 0.9244782),
        (40.0, 0.9857358),
        (50.0, 0.9973058),
    ] {
        assert!(
            rel(engine::relative_efficiency(e, afr), eta) < 1e-6,
            "AFR {afr}"
        );
    }
    for (nr, f, fmep) in [
        (1.0, 1.0, 1.300e5),
        (0.9, 0.8, 1.145e5),
        (0.7, 0.5, 0.895e5),
    ] {
        assert!(rel(engine::friction_mep(e, nr * e.n_mcr, f), fmep) < 1e-12);
    }
    let env = &s.plant.env;
    assert!(rel(engine::compressor_flow(e, env, 2.3e6, 3.6e5), 14.31398) < 1e-6);
    assert!(rel(engine::compressor_flow(e, env, 1.2e6, 2.6e5), 10.55344) < 1e-6);
    // V_c = (π/4) 0.5² · 2.0 = π/8 = 0.3926991 m³ (MODEL.md §3).
    assert!(rel(engine::swept_volume(e), std::f64::consts::FRAC_PI_8) < 1e-15);
    // m_fc is printed to 6 significant digits (half a unit of the last digit is 1.6e-6 relative).
    assert!(rel(engine::fuel_per_cycle(e), 0.0307703) < 2e-6);
    assert!(rel(engine::cooler_loss(e), 14.38755) < 1e-6);
    assert!(rel(engine::mcr_torque(e), 622068.5) < 1e-7);
}

/// A speed the hull cannot be pushed to by the B-series screw inside the bracket comes back as a
/// reason, not a NaN.
#[test]
fn unreachable_point_is_a_reason() {
    let s = reference();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let req = PointRequest {
        mode: Mode::EngineSpeed(0.01),
        beta: 0.0,
        law: AssistLaw::None,
    };
    let err = solve_pair(&ship, &req, None).unwrap_err();
    assert!(
        err.to_string().contains("no propeller–hull balance"),
        "{err}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(7), failure_persistence: None, ..ProptestConfig::default() })]

    /// Higher ship speed needs more brake power (mode V, β = 0).
    #[test]
    fn power_rises_with_speed(v in 9.0f64..13.5, dv in 0.05f64..0.5, ballast in any::<bool>()) {
        let s = reference();
        let cond = if ballast { "ballast" } else { "laden" };
        let a = point(&s, cond, Mode::ShipSpeed(kn_to_mps(v)), 0.0, AssistLaw::None);
        let b = point(&s, cond, Mode::ShipSpeed(kn_to_mps(v + dv)), 0.0, AssistLaw::None);
        prop_assert!(b.P_B > a.P_B);
    }

    /// Without assist, more bleed lowers the scavenge pressure — while the engine is not starved
    /// of air. Below AFR_min the fuel-rich efficiency loss heats the exhaust, the turbine gains
    /// power and P_s rises again (a real property of the P18 closure), so those points are
    /// excluded.
    #[test]
    fn bleed_lowers_scavenge_pressure(v in 10.0f64..13.5, beta in 0.02f64..0.2, db in 0.01f64..0.05) {
        let s = reference();
        let m = Mode::ShipSpeed(kn_to_mps(v));
        let a = point(&s, "laden", m, beta, AssistLaw::None);
        let b = point(&s, "laden", m, beta + db, AssistLaw::None);
        let afr_min = s.plant.limits.afr_min;
        prop_assume!(a.AFR >= afr_min && b.AFR >= afr_min);
        prop_assert!(b.P_s < a.P_s);
    }

    /// A stiffer droop (larger K_d) leaves a smaller scavenge-pressure deficit.
    #[test]
    fn larger_droop_gain_smaller_deficit(k_d in 2.0f64..60.0, factor in 1.2f64..3.0) {
        let mut s = reference();
        let m = Mode::ShipSpeed(kn_to_mps(12.0));
        s.plant.assist.k_d = k_d;
        let a = point(&s, "laden", m, 0.2, AssistLaw::Droop);
        s.plant.assist.k_d = k_d * factor;
        let b = point(&s, "laden", m, 0.2, AssistLaw::Droop);
        prop_assert!(b.P_ref - b.P_s < a.P_ref - a.P_s);
    }
}
