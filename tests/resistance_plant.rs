//! The plant sails a Holtrop–Mennen condition (MODEL.md §1.4.4): its steady points follow the
//! condition's P19 fit, wake fraction, thrust deduction and relative rotative efficiency, and
//! the air layer reduces its friction (P9).

use std::path::PathBuf;

use airlube::model::assist::AssistLaw;
use airlube::model::hull;
use airlube::plant::steady::{solve_pair, Mode, PointRequest, SteadyPoint};
use airlube::plant::Ship;
use airlube::study::{self, plausibility, Study};
use airlube::units::kn_to_mps;

fn example() -> Study {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/examples/holtrop_mennen_1982.toml");
    study::load(&path).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn point(s: &Study, beta: f64, law: AssistLaw) -> SteadyPoint {
    let ship = Ship::new(&s.plant, "design").unwrap();
    let req = PointRequest {
        mode: Mode::ShipSpeed(kn_to_mps(13.0)),
        beta,
        law,
    };
    solve_pair(&ship, &req, None).unwrap().point
}

/// At 13 kn and β = 0 the engine's steady point is the hull–propeller balance of the condition:
/// the same n, J and P_B = 2π n Q_p/η_s as the propeller curve of §4.6 (which uses the
/// condition's w, t and η_R = 1.0043 of HM82, not the propeller's 1.0), to the solver
/// tolerance (1e-6 relative, well above the 1e-9 residuals of §0.4).
#[test]
fn the_steady_point_is_the_condition_s_self_propulsion_point() {
    let s = example();
    let p = point(&s, 0.0, AssistLaw::None);
    assert_eq!(p.status, "converged");
    let ship = Ship::new(&s.plant, "design").unwrap();
    let c = plausibility::at_speed(&ship, kn_to_mps(13.0)).unwrap();
    assert!(rel(p.n_e, c.n) < 1e-6, "n {} vs {}", p.n_e, c.n);
    assert!(rel(p.J, c.j) < 1e-6, "J {} vs {}", p.J, c.j);
    assert!(
        rel(p.P_B, c.p_d / s.plant.propeller.eta_s) < 1e-6,
        "P_B {}",
        p.P_B
    );
    assert!(rel(s.plant.conditions[0].eta_r, 1.0043) < 1e-4);
}

/// The P19 fit (k ≥ 0, 23 speeds over 8–18 kn) follows the Holtrop–Mennen resistance it is
/// fitted to within 2.5 % at every fit speed and 1 % from 9 kn up (the method's R_W grows much
/// faster than V³, which the cubic without constant term cannot follow exactly; measured
/// 2026-12-16: +2.25 % at 8 kn, at most 0.75 % above 9 kn).
#[test]
fn the_regression_follows_the_method_over_its_fit_range() {
    let s = example();
    let c = &s.plant.conditions[0];
    for v in hull::fit_speeds(c) {
        let method = hull::method_resistance(&s.plant.env, &s.plant.hull, c, v).r_method;
        let fit = hull::regression_resistance(&c.k, v);
        let allowed = if airlube::units::mps_to_kn(v) >= 9.0 {
            0.01
        } else {
            0.025
        };
        assert!(rel(fit, method) < allowed, "{v} m/s: fit {fit} vs {method}");
    }
}

/// With 20 % bleed the air layer lowers the resistance (C_r < 1) on this hull's friction.
#[test]
fn the_air_layer_reduces_the_friction_of_the_holtrop_mennen_hull() {
    let s = example();
    let p = point(&s, 0.2, AssistLaw::Droop);
    assert_eq!(p.status, "converged");
    assert!(p.C_r < 1.0 && p.C_r > 0.8, "C_r {}", p.C_r);
}
