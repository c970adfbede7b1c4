//! Control blocks and loops of MODEL.md §1.9 (`airlube::model::control`): closed-loop steady states,
//! back-calculation anti-windup fixed points, lag step response, static characteristics, and the
//! four plant loops with the reference data of MODEL.md §3.

use airlube::model::assist::AssistLaw;
use airlube::model::control::{
    assist_controller, clip, governor, scavenge_fuel_limit, speed_loop, valve_loop,
    BackCalculation, ControlMode, DeadBand, FirstOrderLag, HardLimiter, PiStateSpace, Pid,
    PidState, ProportionalLaw, SCAVENGE_LIMITER_P_S_MCR,
};
use airlube::params::{AirDistribution, Assist, Controllers, Engine, Environment};

/// Classical fixed-step RK4 for y' = f(y) (autonomous), `steps` steps of size `h`.
fn rk4<const N: usize>(
    f: impl Fn(&[f64; N]) -> [f64; N],
    mut y: [f64; N],
    h: f64,
    steps: usize,
) -> [f64; N] {
    let axpy = |y: &[f64; N], k: &[f64; N], a: f64| -> [f64; N] {
        let mut out = *y;
        for (o, ki) in out.iter_mut().zip(k) {
            *o += a * ki;
        }
        out
    };
    for _ in 0..steps {
        let k1 = f(&y);
        let k2 = f(&axpy(&y, &k1, 0.5 * h));
        let k3 = f(&axpy(&y, &k2, 0.5 * h));
        let k4 = f(&axpy(&y, &k3, h));
        for i in 0..N {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    y
}

/// Reference controllers, MODEL.md §3 `[controllers]`.
fn controllers() -> Controllers {
    Controllers {
        k_pn: 3.0,
        k_in: 1.5,
        k_dn: 0.0,
        tau_d: 0.5,
        t_aw: 1.0,
        k_pv: 1.0,
        k_iv: 1.0,
        k_pvs: 1.0,
        k_ivs: 0.02,
        n_min: 0.4375,
        n_max: 1.8375,
        scavenge_limiter: false,
    }
}

/// Reference engine, MODEL.md §3 `[engine]`.
fn engine() -> Engine {
    Engine {
        cylinders: 6.0,
        bore: 0.50,
        stroke: 2.00,
        n_mcr: 1.75,
        p_mcr: 6840.0e3,
        imep_mcr: 17.9e5,
        lhv: 42.7e6,
        eta_i0: 0.535,
        eta_curv: 0.0,
        fmep_0: 0.50e5,
        fmep_n: 0.50e5,
        fmep_f: 0.30e5,
        afr_0: 14.5,
        afr_s: 6.0,
        eta_c_min: 0.05,
        xi_w: 0.08,
        t_ref: 298.15,
        t_s: 318.15,
        v_ar: 9.0,
        v_er: 6.0,
        mu_a_e: 0.03111,
        mu_a_t: 0.02840,
        eta_ic: 0.82,
        eta_it: 0.840,
        dp_cool_mcr: 3000.0,
        tau_tc: 3.0,
        f_max: 1.10,
        g_nom: 14.44,
    }
}

/// Reference environment, MODEL.md §3 `[environment]`.
fn environment() -> Environment {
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

/// Reference air distribution, MODEL.md §3 `[air_distribution]`.
fn air() -> AirDistribution {
    AirDistribution {
        length: 160.0,
        diameter: 0.30,
        roughness: 5.0e-5,
        nodes: 20,
        mu_v0: 0.65,
        mu_v1: 0.20,
        tau_v: 1.0,
        cda_inj: 0.015,
    }
}

/// Reference assist, MODEL.md §3 `[assist_and_gensets]`.
fn assist() -> Assist {
    Assist {
        w_as_max: 800.0e3,
        eta_el: 0.92,
        sfoc_gen: 5.5555556e-8,
        k_d: 10.0,
        k_pa: 20.0,
        k_ia: 10.0,
    }
}

fn close(actual: f64, expected: f64, tol: f64) {
    assert!(
        (actual - expected).abs() <= tol,
        "actual {actual:e}, expected {expected:e}, |diff| {:e} > {tol:e}",
        (actual - expected).abs()
    );
}

// ---------------------------------------------------------------------------------------------
// Generic blocks
// ---------------------------------------------------------------------------------------------

#[test]
fn clip_and_hard_limiter_values() {
    let lim = HardLimiter { lo: -1.0, hi: 2.0 };
    assert_eq!(lim.output(-3.0), -1.0);
    assert_eq!(lim.output(-1.0), -1.0);
    assert_eq!(lim.output(0.5), 0.5);
    assert_eq!(lim.output(2.0), 2.0);
    assert_eq!(lim.output(7.5), 2.0);
    // §0.1: min(max(x, lo), hi) gives hi when lo > hi.
    assert_eq!(clip(0.0, 1.0, 0.5), 0.5);
    // A NaN is not hidden behind a limit.
    assert!(lim.output(f64::NAN).is_nan());
}

#[test]
fn dead_band_values() {
    let db = DeadBand { width: 0.2 };
    assert_eq!(db.output(0.0), 0.0);
    assert_eq!(db.output(0.1), 0.0);
    assert_eq!(db.output(-0.1), 0.0);
    assert_eq!(db.output(0.05), 0.0);
    close(db.output(0.3), 0.2, 1e-15);
    close(db.output(-0.3), -0.2, 1e-15);
    close(db.output(1.1), 1.0, 1e-15);
    // Continuous at the band edges.
    close(db.output(0.1 + 1e-12), 1e-12, 1e-15);
    close(db.output(-0.1 - 1e-12), -1e-12, 1e-15);
    // Zero width is the identity.
    assert_eq!(DeadBand { width: 0.0 }.output(-0.7), -0.7);
}

#[test]
fn back_calculation_feedback() {
    let bc = BackCalculation {
        lo: 0.0,
        hi: 1.0,
        t_aw: 0.5,
    };
    let s = bc.apply(1.4);
    assert_eq!(s.u, 1.0);
    close(s.feedback, (1.0 - 1.4) / 0.5, 1e-15);
    let s = bc.apply(-0.2);
    assert_eq!(s.u, 0.0);
    close(s.feedback, 0.2 / 0.5, 1e-15);
    let s = bc.apply(0.3);
    assert_eq!((s.u, s.feedback), (0.3, 0.0));
}

#[test]
fn first_order_lag_step_response() {
    let tau = 2.0;
    let lag = FirstOrderLag { tau };
    assert_eq!(lag.derivative(0.25, 1.25), 0.5);
    let h = 1e-3;
    let steps_per_tau = (tau / h).round() as usize;
    let f = |y: &[f64; 1]| [lag.derivative(y[0], 1.0)];
    let at_tau = rk4(f, [0.0], h, steps_per_tau);
    close(at_tau[0], 1.0 - (-1.0f64).exp(), 1e-6);
    let at_2tau = rk4(f, at_tau, h, steps_per_tau);
    close(at_2tau[0], 1.0 - (-2.0f64).exp(), 1e-6);
}

#[test]
fn proportional_law_characteristic() {
    let p = ProportionalLaw {
        gain: 4.0,
        lo: 0.0,
        hi: 10.0,
    };
    assert_eq!(p.output(1.5), 6.0);
    assert_eq!(p.output(-1.0), 0.0);
    assert_eq!(p.output(3.0), 10.0);
}

#[test]
fn pi_state_space_is_pid_without_derivative() {
    let pi = PiStateSpace {
        kp: 2.0,
        ki: 0.7,
        lo: -1.0,
        hi: 1.5,
        t_aw: 0.8,
    };
    let pid = Pid {
        kp: 2.0,
        ki: 0.7,
        kd: 0.0,
        tau_d: 0.3,
        lo: -1.0,
        hi: 1.5,
        t_aw: 0.8,
    };
    for (e, x) in [(0.1, 0.2), (1.0, 0.4), (-2.0, 0.5), (0.0, -3.0)] {
        let a = pi.output(e, x);
        let b = pid.output(
            e,
            123.0,
            PidState {
                integral: x,
                filter: -9.0,
            },
        );
        assert_eq!(
            (a.u, a.u_unclamped, a.d_state),
            (b.u, b.u_unclamped, b.d_integral)
        );
        // y_u = kp e + x, x' = ki e + (y − y_u)/t_aw.
        close(a.u_unclamped, 2.0 * e + x, 1e-15);
        close(a.d_state, 0.7 * e + (a.u - a.u_unclamped) / 0.8, 1e-15);
        assert_eq!(b.d_filter, 0.0);
    }
}

#[test]
fn pid_derivative_on_measurement() {
    let pid = Pid {
        kp: 1.0,
        ki: 0.5,
        kd: 0.2,
        tau_d: 0.1,
        lo: -10.0,
        hi: 10.0,
        t_aw: 1.0,
    };
    let state = PidState {
        integral: 0.3,
        filter: 0.9,
    };
    let out = pid.output(0.05, 1.0, state);
    let x_d = (1.0 - 0.9) / 0.1;
    close(out.d_filter, x_d, 1e-12);
    close(out.u_unclamped, 0.05 + 0.3 - 0.2 * x_d, 1e-12);
    assert_eq!(out.u, out.u_unclamped);
    close(out.d_integral, 0.5 * 0.05, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Closed loops with a first-order plant x' = (−x + u)/T
// ---------------------------------------------------------------------------------------------

#[test]
fn pi_loop_drives_error_to_zero() {
    let t_plant = 2.0;
    let r = 0.6;
    let pi = PiStateSpace {
        kp: 1.5,
        ki: 0.8,
        lo: -5.0,
        hi: 5.0,
        t_aw: 1.0,
    };
    let f = |y: &[f64; 2]| {
        let out = pi.output(r - y[0], y[1]);
        [(-y[0] + out.u) / t_plant, out.d_state]
    };
    let y = rk4(f, [0.0, 0.0], 1e-2, 20_000); // 200 s
    assert!((r - y[0]).abs() < 1e-6, "error {}", r - y[0]);
    // The same function at rest: integral = plant input = r, derivatives zero.
    let out = pi.output(r - y[0], y[1]);
    assert!(out.u == out.u_unclamped);
    close(y[1], r, 1e-6);
    assert!(out.d_state.abs() < 1e-6);
}

#[test]
fn pid_loop_drives_error_to_zero() {
    let t_plant = 2.0;
    let r = -0.4;
    let pid = Pid {
        kp: 1.0,
        ki: 0.6,
        kd: 0.3,
        tau_d: 0.2,
        lo: -5.0,
        hi: 5.0,
        t_aw: 1.0,
    };
    let f = |y: &[f64; 3]| {
        let out = pid.output(
            r - y[0],
            y[0],
            PidState {
                integral: y[1],
                filter: y[2],
            },
        );
        [(-y[0] + out.u) / t_plant, out.d_integral, out.d_filter]
    };
    let y = rk4(f, [0.0, 0.0, 0.0], 1e-3, 200_000); // 200 s
    assert!((r - y[0]).abs() < 1e-6, "error {}", r - y[0]);
    close(y[2], y[0], 1e-6); // the filter has caught up with the measurement
}

// ---------------------------------------------------------------------------------------------
// Back-calculation anti-windup
// ---------------------------------------------------------------------------------------------

#[test]
fn anti_windup_integral_fixed_point_upper_limit() {
    let (kp, ki, t_aw, hi) = (2.0, 0.5, 0.7, 1.0);
    let pi = PiStateSpace {
        kp,
        ki,
        lo: -1.0,
        hi,
        t_aw,
    };
    let e = 0.8; // kp e alone exceeds hi: saturated at the top
                 // ki e + (hi − (kp e + I))/t_aw = 0  ⇒  I* = hi − kp e + ki e t_aw
    let i_star = hi - kp * e + ki * e * t_aw;
    let at_star = pi.output(e, i_star);
    assert_eq!(at_star.u, hi);
    assert!(at_star.u_unclamped > hi);
    assert!(at_star.d_state.abs() < 1e-15);
    // Integrated from rest with a constant error, the integral settles there.
    let y = rk4(
        |y: &[f64; 1]| [pi.output(e, y[0]).d_state],
        [0.0],
        1e-3,
        50_000,
    );
    close(y[0], i_star, 1e-9);
}

#[test]
fn anti_windup_integral_fixed_point_lower_limit() {
    let (kp, ki, t_aw, lo) = (1.0, 2.0, 0.3, -0.5);
    let pi = PiStateSpace {
        kp,
        ki,
        lo,
        hi: 3.0,
        t_aw,
    };
    let e = -1.2;
    let i_star = lo - kp * e + ki * e * t_aw;
    let at_star = pi.output(e, i_star);
    assert_eq!(at_star.u, lo);
    assert!(at_star.u_unclamped < lo);
    assert!(at_star.d_state.abs() < 1e-14);
    let y = rk4(
        |y: &[f64; 1]| [pi.output(e, y[0]).d_state],
        [0.0],
        1e-3,
        20_000,
    );
    close(y[0], i_star, 1e-9);
}

#[test]
fn anti_windup_keeps_integral_bounded_without_it_diverges() {
    let (kp, ki, e) = (2.0, 0.5, 0.8);
    let with = PiStateSpace {
        kp,
        ki,
        lo: -1.0,
        hi: 1.0,
        t_aw: 0.7,
    };
    let without = PiStateSpace {
        t_aw: f64::INFINITY,
        ..with
    };
    let h = 1e-2;
    let mut bounded = [0.0];
    let mut wound = [0.0];
    for k in 1..=10 {
        bounded = rk4(
            |y: &[f64; 1]| [with.output(e, y[0]).d_state],
            bounded,
            h,
            1000,
        );
        wound = rk4(
            |y: &[f64; 1]| [without.output(e, y[0]).d_state],
            wound,
            h,
            1000,
        );
        let t = 10.0 * k as f64;
        // Without anti-windup the integral ramps linearly: I = ki e t.
        close(wound[0], ki * e * t, 1e-9 * t);
        assert_eq!(without.output(e, wound[0]).d_state, ki * e);
        // With it, the integral settles (time constant t_aw) at I* = hi − kp e + ki e t_aw.
        if t >= 20.0 {
            close(bounded[0], 1.0 - kp * e + ki * e * 0.7, 1e-9);
        }
    }
    assert!(wound[0] > 100.0 * bounded[0].abs());
}

// ---------------------------------------------------------------------------------------------
// The plant's four loops (MODEL.md §1.9.1–§1.9.4, §3 data)
// ---------------------------------------------------------------------------------------------

#[test]
fn governor_at_zero_error_returns_integral() {
    let (ctrl, eng, env) = (controllers(), engine(), environment());
    // Initial condition of §1.11: I_n = F_p, so the governor is at rest.
    for f_p in [0.0, 0.3, 0.75, 1.1] {
        let out = governor(
            &ctrl,
            &eng,
            &env,
            1.5,
            1.5,
            2.8e5,
            PidState {
                integral: f_p,
                filter: 0.0,
            },
        );
        assert_eq!(out.u, f_p);
        assert_eq!(out.u_unclamped, f_p);
        assert_eq!(out.d_integral, 0.0);
        assert_eq!(out.d_filter, 0.0);
    }
}

#[test]
fn governor_values_and_fuel_rack_limits() {
    let (ctrl, eng, env) = (controllers(), engine(), environment());
    let state = PidState {
        integral: 0.7,
        filter: 0.0,
    };
    // n 0.035 rev/s below n_ref: e_n = 0.02, F_u = 3 · 0.02 + 0.7 = 0.76.
    let out = governor(&ctrl, &eng, &env, 1.5, 1.465, 2.8e5, state);
    close(out.u_unclamped, 0.76, 1e-12);
    assert_eq!(out.u, out.u_unclamped);
    close(out.d_integral, 1.5 * 0.02, 1e-12);
    // Overspeed by 0.35 rev/s: e_n = −0.2, F_u = 3 · (−0.2) + 0.7 = 0.1, still inside the rack.
    let out = governor(&ctrl, &eng, &env, 1.5, 1.85, 2.8e5, state);
    close(out.u_unclamped, 0.1, 1e-12);
    assert_eq!(out.u, out.u_unclamped);
    // Overspeed by 0.7 rev/s: F_u < 0 → F_p = 0, with back-calculation.
    let out = governor(&ctrl, &eng, &env, 1.0, 1.7, 2.8e5, state);
    let e_n = -0.7 / 1.75;
    close(out.u_unclamped, 3.0 * e_n + 0.7, 1e-12);
    assert_eq!(out.u, 0.0);
    close(
        out.d_integral,
        1.5 * e_n + (0.0 - out.u_unclamped) / 1.0,
        1e-12,
    );
    // Large underspeed: F_p = F_max.
    let out = governor(&ctrl, &eng, &env, 1.75, 1.0, 2.8e5, state);
    assert_eq!(out.u, 1.10);
    close(
        out.d_integral,
        1.5 * (0.75 / 1.75) + (1.10 - out.u_unclamped),
        1e-12,
    );
}

#[test]
fn scavenge_fuel_limiter() {
    let (eng, env) = (engine(), environment());
    let p_a = env.p_a;
    assert_eq!(scavenge_fuel_limit(&eng, p_a, p_a), 0.3);
    assert_eq!(scavenge_fuel_limit(&eng, 0.9 * p_a, p_a), 0.3);
    // At P_s,MCR: 0.3 + 0.8 = 1.1 = F_max.
    close(
        scavenge_fuel_limit(&eng, SCAVENGE_LIMITER_P_S_MCR, p_a),
        1.1,
        1e-15,
    );
    assert_eq!(scavenge_fuel_limit(&eng, 4.5e5, p_a), 1.1);
    let p_s = p_a + 0.5 * (SCAVENGE_LIMITER_P_S_MCR - p_a);
    close(scavenge_fuel_limit(&eng, p_s, p_a), 0.7, 1e-15);

    // Governor with the limiter on: F_p = min(clip(F_u, 0, F_max), F_scav) and the back-calculation
    // uses F_p after the limiter (as MODEL.md §1.9.1 writes it).
    let ctrl = Controllers {
        scavenge_limiter: true,
        ..controllers()
    };
    let state = PidState {
        integral: 0.9,
        filter: 0.0,
    };
    let out = governor(&ctrl, &eng, &env, 1.5, 1.45, p_s, state);
    let e_n = 0.05 / 1.75;
    close(out.u_unclamped, 3.0 * e_n + 0.9, 1e-12);
    close(out.u, 0.7, 1e-15);
    close(out.d_integral, 1.5 * e_n + (0.7 - out.u_unclamped), 1e-12);
    // Not binding when F_u is below F_scav: identical to the governor without the limiter.
    let low = PidState {
        integral: 0.5,
        filter: 0.0,
    };
    assert_eq!(
        governor(&ctrl, &eng, &env, 1.5, 1.45, p_s, low),
        governor(&controllers(), &eng, &env, 1.5, 1.45, p_s, low)
    );
}

#[test]
fn valve_loop_values() {
    let (ctrl, eng, air) = (controllers(), engine(), air());
    let g_set = 0.2 * eng.g_nom;
    // e_g = (G_set − G_bp)/G_nom = 0.05; u_u = 0.05 + 0.4 = 0.45.
    let out = valve_loop(&ctrl, &eng, &air, g_set, 0.15 * eng.g_nom, 0.4, 0.3);
    close(out.u_command, 0.45, 1e-12);
    close(out.d_integral, 0.05, 1e-12);
    close(out.d_u_v, (0.45 - 0.3) / air.tau_v, 1e-12);
    // Valve closed at t = 0 with the ALS switched on: e_g = 0.2, u_c = 0.2.
    let out = valve_loop(&ctrl, &eng, &air, g_set, 0.0, 0.0, 0.0);
    close(out.u_command, 0.2, 1e-12);
    close(out.d_integral, 0.2, 1e-12);
    close(out.d_u_v, 0.2, 1e-12);
    // Saturated fully open: u_c = 1, back-calculation on I_v.
    let out = valve_loop(&ctrl, &eng, &air, g_set, 0.0, 1.3, 0.9);
    assert_eq!(out.u_command, 1.0);
    close(out.d_integral, 0.2 + (1.0 - 1.5), 1e-12);
    close(out.d_u_v, 0.1, 1e-12);
    // ALS off and valve flow still positive: command clipped at closed.
    let out = valve_loop(&ctrl, &eng, &air, 0.0, 0.1 * eng.g_nom, 0.0, 0.2);
    assert_eq!(out.u_command, 0.0);
    close(out.d_integral, -0.1 + 0.1, 1e-12);
    close(out.d_u_v, -0.2, 1e-12);
}

#[test]
fn speed_loop_values_and_clipping() {
    let (ctrl, eng) = (controllers(), engine());
    let v_set = 13.0 * 1852.0 / 3600.0;
    let n_ref0 = 1.59;
    // Mode N: n_ref = n_ref0, I_V frozen.
    let out = speed_loop(
        &ctrl,
        &eng,
        ControlMode::EngineSpeed,
        v_set,
        0.9 * v_set,
        n_ref0,
        0.3,
    );
    assert_eq!(out.n_ref, n_ref0);
    assert_eq!(out.d_integral, 0.0);
    // Mode V, unsaturated: e_V = 0.01, n_u = n_ref0 + n_MCR (0.01 + 0.02).
    let out = speed_loop(
        &ctrl,
        &eng,
        ControlMode::ShipSpeed,
        v_set,
        0.99 * v_set,
        n_ref0,
        0.02,
    );
    close(out.n_ref, n_ref0 + 1.75 * 0.03, 1e-12);
    close(out.d_integral, 0.02 * 0.01, 1e-14);
    // At V_s = V_set and I_V = 0 (§1.11 initial condition): at rest.
    let out = speed_loop(
        &ctrl,
        &eng,
        ControlMode::ShipSpeed,
        v_set,
        v_set,
        n_ref0,
        0.0,
    );
    assert_eq!(out.n_ref, n_ref0);
    assert_eq!(out.d_integral, 0.0);
    // Clipped at n_max: n_u = 1.59 + 1.75 (0.2 + 0.1) = 2.115.
    let out = speed_loop(
        &ctrl,
        &eng,
        ControlMode::ShipSpeed,
        v_set,
        0.8 * v_set,
        n_ref0,
        0.1,
    );
    let n_u = n_ref0 + 1.75 * 0.3;
    assert_eq!(out.n_ref, ctrl.n_max);
    close(
        out.d_integral,
        0.02 * 0.2 + (ctrl.n_max - n_u) / (1.75 * ctrl.t_aw),
        1e-12,
    );
    // Clipped at n_min: n_u = 1.59 + 1.75 (−1.0 − 0.2) = −0.51.
    let out = speed_loop(
        &ctrl,
        &eng,
        ControlMode::ShipSpeed,
        v_set,
        2.0 * v_set,
        n_ref0,
        -0.2,
    );
    let n_u = n_ref0 + 1.75 * (-1.2);
    assert_eq!(out.n_ref, ctrl.n_min);
    close(
        out.d_integral,
        -0.02 + (ctrl.n_min - n_u) / (1.75 * ctrl.t_aw),
        1e-12,
    );
}

#[test]
fn droop_static_characteristic() {
    let a = assist();
    let p_ref = 2.9e5;
    let p_law = ProportionalLaw {
        gain: a.k_d,
        lo: 0.0,
        hi: a.w_as_max,
    };
    // W_as = K_d (P_ref − P_s), 10 W/Pa: 0.3 bar deficit → 300 kW.
    for (p_s, w_expected) in [
        (p_ref - 0.3e5, 300.0e3),
        (p_ref - 0.05e5, 50.0e3),
        (p_ref, 0.0),
        (p_ref + 0.1e5, 0.0),     // excess pressure: no negative assist
        (p_ref - 0.8e5, 800.0e3), // exactly the rating
        (p_ref - 1.2e5, 800.0e3), // clipped at W_as,max
    ] {
        let out = assist_controller(AssistLaw::Droop, &a, 1.0, p_ref, p_s, 123.0);
        close(out.w_as, w_expected, 1e-9);
        close(out.w_unclamped, a.k_d * (p_ref - p_s), 1e-9);
        assert_eq!(out.d_integral, 0.0);
        assert_eq!(out.w_as, p_law.output(p_ref - p_s));
    }
}

#[test]
fn astatic_and_no_assist() {
    let a = assist();
    let p_ref = 2.9e5;
    // At P_s = P_ref the PI holds its integral: W_as = I_a, dI_a/dt = 0.
    let out = assist_controller(AssistLaw::Astatic, &a, 1.0, p_ref, p_ref, 350.0e3);
    assert_eq!(out.w_as, 350.0e3);
    assert_eq!(out.d_integral, 0.0);
    // Unsaturated: W_u = 20 · 1e4 + 1e5 = 3e5, dI_a/dt = 10 · 1e4.
    let out = assist_controller(AssistLaw::Astatic, &a, 1.0, p_ref, p_ref - 1.0e4, 1.0e5);
    close(out.w_as, 3.0e5, 1e-9);
    close(out.d_integral, 1.0e5, 1e-9);
    // Saturated at W_as,max with back-calculation: W_u = 20 · 5e4 + 2e5 = 1.2e6.
    let out = assist_controller(AssistLaw::Astatic, &a, 1.0, p_ref, p_ref - 5.0e4, 2.0e5);
    assert_eq!(out.w_as, 800.0e3);
    close(out.w_unclamped, 1.2e6, 1e-9);
    close(out.d_integral, 10.0 * 5.0e4 + (800.0e3 - 1.2e6), 1e-9);
    // None.
    let out = assist_controller(AssistLaw::None, &a, 1.0, p_ref, p_ref - 5.0e4, 2.0e5);
    assert_eq!((out.w_as, out.w_unclamped, out.d_integral), (0.0, 0.0, 0.0));
}
