//! Holtrop–Mennen (MODEL.md §1.4.4) against the worked examples printed by its authors:
//! Holtrop & Mennen (1982), ISP 29(335), p. 170 (a 205 m single-screw ship at 25 kn) and
//! Holtrop (1984), ISP 31(363), p. 275 (a 50 m ship at 25–35 kn).
//!
//! Tolerance 0.5 % unless stated: the papers print four or five significant digits, take
//! g = 9.81 m/s² and 1 kn = 0.5144 m/s where airlube takes 9.80665 and 1852/3600 (together under
//! 0.05 % on any term), so 0.5 % separates a transcription error (a wrong exponent or constant
//! moves a term by several %) from rounding.

use airlube::model::resistance::holtrop_mennen::{
    self as hm, entrance_angle_estimate, length_of_run, prismatic_coefficient, propulsion_factors,
    resistance, wetted_surface_estimate, HmHull, Variant,
};
use airlube::params::Environment;
use airlube::units::kn_to_mps;

/// Sea water as in both examples: ρ = 1025 kg/m³, ν = 1.1883e-6 m²/s (15 °C).
fn sea() -> Environment {
    Environment {
        p_a: 101325.0,
        t_a: 298.15,
        t_w: 288.15,
        g: 9.80665,
        rho_w: 1025.0,
        nu_w: 1.1883e-6,
        rho_air_amb: 1.225,
    }
}

/// The 1982 example ship: L 205 m, B 32 m, T_F = T_A = 10 m, ∇ 37,500 m³, lcb −0.75 %,
/// C_M 0.98, C_WP 0.75, A_BT 20 m², h_B 4 m, A_T 16 m², S_APP 50 m², 1 + k₂ 1.5, C_stern 10;
/// S and i_E from the method's own estimates, as in the paper.
fn ship_1982(variant: Variant) -> HmHull {
    let mut h = HmHull {
        variant,
        l_wl: 205.0,
        beam: 32.0,
        t_f: 10.0,
        t_a: 10.0,
        volume: 37500.0,
        lcb_pct: -0.75,
        c_m: 0.98,
        c_wp: 0.75,
        a_bt: 20.0,
        h_b: 4.0,
        a_transom: 16.0,
        s_app: 50.0,
        one_plus_k2: 1.5,
        c_stern: 10.0,
        wetted: 0.0,
        i_e_deg: 0.0,
    };
    h.wetted = wetted_surface_estimate(&h);
    h.i_e_deg = entrance_angle_estimate(&h);
    h
}

#[track_caller]
fn within(what: &str, got: f64, printed: f64, rel: f64) {
    let err = (got - printed).abs() / printed.abs();
    eprintln!(
        "{what}: {got:.6e} vs {printed:.6e}: {:+.3} %",
        100.0 * (got / printed - 1.0)
    );
    assert!(
        err <= rel,
        "{what}: {got} against the printed {printed} ({:.3} %, allowed {:.2} %)",
        100.0 * err,
        100.0 * rel
    );
}

/// HM82 p. 170, every component at 25 kn, kN as printed.
#[test]
fn the_1982_variant_reproduces_the_1982_worked_example() {
    let env = sea();
    let h = ship_1982(Variant::Hm1982);
    within("C_P", prismatic_coefficient(&h), 0.5833, 5e-3);
    within("L_R", length_of_run(&h), 81.385, 5e-3);
    within("i_E", h.i_e_deg, 12.08, 5e-3);
    within("S", h.wetted, 7381.45, 5e-3);
    let r = resistance(&env, &h, kn_to_mps(25.0));
    within("Fn", r.froude, 0.2868, 5e-3);
    within("C_F", r.c_f, 0.001390, 5e-3);
    within("1+k1", r.one_plus_k1, 1.156, 5e-3);
    within("R_F", r.r_f, 869.63e3, 5e-3);
    within("R_APP", r.r_app, 8.83e3, 5e-3);
    within("R_W", r.r_w, 557.11e3, 5e-3);
    within("C_A", hm::correlation_allowance(&h), 0.000352, 5e-3);
    within("R_A", r.r_a, 221.98e3, 5e-3);
    within("R_total", r.r_total, 1793.26e3, 5e-3);
    // R_B is printed to 0.01 kN (0.04 kN in our sources; an independent implementation with
    // g = 9.81 gets 49 N, as airlube does): a deep bulb (h_B 4 m at T_F 10 m) and a term under
    // 0.003 % of the total, so only its order of magnitude is checked.
    assert!(r.r_b > 30.0 && r.r_b < 60.0, "R_B = {} N", r.r_b);
    // Fn_T = 5.4 > 5: c₆ = 0, no transom term, as printed.
    assert_eq!(r.r_tr, 0.0);
}

/// HM82 p. 170: w 0.2584, t 0.1747, η_R 0.9931 for the B-series propeller of D 8 m and the
/// printed A_E/A_0 0.7393 (the paper's Keller estimate).
#[test]
fn the_1982_propulsion_factors_reproduce_the_worked_example() {
    let p = propulsion_factors(
        &sea(),
        &ship_1982(Variant::Hm1982),
        8.0,
        0.7393,
        kn_to_mps(25.0),
    );
    within("w", p.wake, 0.2584, 5e-3);
    within("t", p.thrust_deduction, 0.1747, 5e-3);
    within("eta_R", p.eta_r, 0.9931, 5e-3);
}

/// The 1984 re-analysis on the 1982 ship: the form factor becomes 1.185 (H84 (1)) and the
/// hump term m₄ lowers R_W by about 0.5 %; the total rises by about 1.2 %. Expected values by
/// hand from the printed formulas: 1 + k₁ = 1.1851, R_total ≈ 1814 kN (+1.16 %).
#[test]
fn the_1984_variant_on_the_1982_ship_is_about_one_percent_higher() {
    let env = sea();
    let v = kn_to_mps(25.0);
    let r82 = resistance(&env, &ship_1982(Variant::Hm1982), v);
    let r84 = resistance(&env, &ship_1982(Variant::H1984), v);
    within("1+k1 (1984)", r84.one_plus_k1, 1.1851, 1e-3);
    within("R_W (1984)", r84.r_w, 554.02e3, 5e-3);
    let rise = r84.r_total / r82.r_total - 1.0;
    assert!((0.007..0.017).contains(&rise), "1984/1982 − 1 = {rise}");
}

/// The 1984 example ship: L 50 m, B 12 m, T_F 3.1 m, T_A 3.3 m, ∇ 900 m³, lcb −4.5 %, C_M 0.78,
/// C_WP 0.80, no bulb, A_T 10 m², S 584.9 m² and i_E 25° given, S_APP 50 m², 1 + k₂ 3,
/// C_stern 0.
fn ship_1984() -> HmHull {
    HmHull {
        variant: Variant::H1984,
        l_wl: 50.0,
        beam: 12.0,
        t_f: 3.1,
        t_a: 3.3,
        volume: 900.0,
        lcb_pct: -4.5,
        c_m: 0.78,
        c_wp: 0.80,
        a_bt: 0.0,
        h_b: 0.0,
        a_transom: 10.0,
        s_app: 50.0,
        one_plus_k2: 3.0,
        c_stern: 0.0,
        wetted: 584.9,
        i_e_deg: 25.0,
    }
}

/// H84 p. 275: R_W, R_APP, R_TR and R_total at 25, 27, …, 35 kn (Fn 0.58–0.81, the high-speed
/// fit R_W-B), printed in whole kN. R_APP and R_TR are compared to ±0.5 kN + 0.5 % (the print's
/// resolution is ±0.5 kN, 2 % of R_APP at 25 kn); R_W and R_total to 0.5 %.
#[test]
fn the_1984_variant_reproduces_the_1984_worked_example() {
    let env = sea();
    let h = ship_1984();
    within("C_P", prismatic_coefficient(&h), 0.60096, 5e-3);
    within("L_R", length_of_run(&h), 14.1728, 5e-3);
    within("C_A", hm::correlation_allowance(&h), 0.00064, 5e-3);
    within("1+k1", hm::form_factor(&h), 1.297, 5e-3);
    let printed = [
        (25.0, 475.0, 21.0, 25.0, 662.0),
        (27.0, 512.0, 24.0, 16.0, 715.0),
        (29.0, 539.0, 28.0, 2.0, 756.0),
        (31.0, 564.0, 31.0, 0.0, 807.0),
        (33.0, 590.0, 35.0, 0.0, 864.0),
        (35.0, 618.0, 39.0, 0.0, 925.0),
    ];
    for (kn, r_w, r_app, r_tr, r_total) in printed {
        let r = resistance(&env, &h, kn_to_mps(kn));
        assert!(
            r.froude > 0.55,
            "{kn} kn on the high-speed fit: Fn {}",
            r.froude
        );
        within(&format!("R_W at {kn} kn"), r.r_w, r_w * 1e3, 5e-3);
        within(
            &format!("R_total at {kn} kn"),
            r.r_total,
            r_total * 1e3,
            5e-3,
        );
        for (what, got, kn_printed) in [("R_APP", r.r_app, r_app), ("R_TR", r.r_tr, r_tr)] {
            let allowed = 500.0 + 5e-3 * kn_printed * 1e3;
            assert!(
                (got - kn_printed * 1e3).abs() <= allowed,
                "{what} at {kn} kn: {got} N against the printed {kn_printed} kN"
            );
        }
    }
}
