//! The dedicated electric blower (MODEL.md §7.2): the §7.5 reference points to 1e-6, the shaft
//! power by hand, the saturation at the rating, a zero-rated blower, and the `steady` command.

use std::path::PathBuf;
use std::process::Command;

use airlube::model::assist::AssistLaw;
use airlube::model::blower::AirSupply;
use airlube::plant::steady::{solve_blower_pair, solve_pair, BlowerPair, Mode, PointRequest};
use airlube::plant::Ship;
use airlube::study::{self, Study};
use airlube::units::kn_to_mps;

fn manifest(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The reference study with the §7.5 pipe (d_p = 0.30 m) and blower rating `rating_w` [W].
fn reference(rating_w: f64) -> Study {
    let mut s = study::load(&manifest("studies/bulker60k.toml")).expect("shipped study loads");
    s.plant.air.diameter = 0.30;
    s.plant.blower.rating = rating_w;
    s
}

fn pair(s: &Study, cond: &str, speed_kn: f64, beta_bl: f64) -> BlowerPair {
    let ship = Ship::new(&s.plant, cond).unwrap();
    solve_blower_pair(&ship, Mode::ShipSpeed(kn_to_mps(speed_kn)), beta_bl).unwrap()
}

fn assert_rel(what: &str, got: f64, want: f64, tol: f64) {
    let r = ((got - want) / want).abs();
    assert!(
        r <= tol,
        "{what}: {got} vs {want} (relative {r:.2e} > {tol:.0e})"
    );
}

/// §7.5 first point: laden, 13 kn, mode V, β_bl = 0.13, rating not binding. Relative tolerance
/// 1e-6, as §7.5 states (the values are given to 7–8 significant digits).
#[test]
fn reference_point_laden_13kn() {
    let s = reference(1.0e6);
    let BlowerPair { baseline, point: b } = pair(&s, "laden", 13.0, 0.13);
    let p = &b.point;
    assert!(!b.blower_saturated && p.feasible, "{:?}", p.violated);
    for (what, got, want) in [
        ("G", p.G_als, 1.8772),
        ("P_N", p.P_N, 234887.40),
        ("P_bl", b.P_bl, 235941.55),
        ("W_bl", b.W_bl, 219.4252e3),
        ("W_el", p.W_el, 235.9411e3),
        ("G_gen", p.G_gen, 0.01310784),
        ("C_r", p.C_r, 0.9298288),
        ("n", p.n_e, 1.5533877),
        ("G_f", p.G_f, 0.22448378),
        ("G_f,base", baseline.G_f, 0.24468228),
        ("s", p.net_saving, 0.02897904),
    ] {
        assert_rel(what, got, want, 1e-6);
    }
    // No air leaves the receiver and no assist runs: the engine is the baseline engine at a lower
    // resistance (compressor flow = cylinder flow, W_as = 0).
    assert_eq!(p.W_as, 0.0);
    assert!((p.G_c - p.G_a).abs() <= 1e-9 * p.G_a);
}

/// §7.5 second point: ballast, 10 kn, β_bl = 0.20, W_bl,max = 150 kW: the rating binds.
#[test]
fn reference_point_ballast_10kn_saturated() {
    let s = reference(150e3);
    let b = pair(&s, "ballast", 10.0, 0.20).point;
    assert!(
        b.blower_saturated && b.point.feasible,
        "{:?}",
        b.point.violated
    );
    assert_rel("G", b.point.G_als, 2.0118393, 1e-6);
    assert_rel("P_bl", b.P_bl, 177770.33, 1e-6);
    assert_rel("s", b.point.net_saving, 0.04863527, 1e-6);
    // Saturated: the shaft power is the rating.
    assert_rel("W_bl", b.W_bl, 150e3, 1e-9);
}

/// A zero-rated blower delivers no air: the point is the baseline (no ALS), bit for bit.
#[test]
fn zero_rated_blower_is_no_als() {
    let s = reference(0.0);
    let BlowerPair { baseline, point: b } = pair(&s, "laden", 13.0, 0.13);
    let p = &b.point;
    assert!(b.blower_saturated);
    assert_eq!(
        (p.G_als, p.W_el, p.G_gen, p.net_saving),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!(
        (p.G_f, p.FOC_total, p.n_e, p.P_B),
        (baseline.G_f, baseline.G_f, baseline.n_e, baseline.P_B)
    );
    // And the same as the bleed at β = 0.
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let req = PointRequest {
        mode: Mode::ShipSpeed(kn_to_mps(13.0)),
        beta: 0.0,
        law: AssistLaw::None,
    };
    let none = solve_pair(&ship, &req, None).unwrap().point;
    assert_eq!(p.FOC_total, none.FOC_total);
}

/// The shaft power follows W_bl = G c_pa T_a [(P_bl/P_a)^(2/7) − 1]/η_bl from the point's own
/// P_bl (c_pa = 1004.675 J/(kg K), T_a = 298.15 K, η_bl = 0.70; k_a = 1.4 gives the exponent
/// 0.4/1.4 = 2/7).
#[test]
fn shaft_power_by_hand_at_the_reference_point() {
    let s = reference(1.0e6);
    let b = pair(&s, "laden", 13.0, 0.13).point;
    let hand = 1.8772 * 1004.675 * 298.15 * ((b.P_bl / 101_325.0).powf(2.0 / 7.0) - 1.0) / 0.70;
    assert_rel("W_bl", b.W_bl, hand, 1e-12);
    // Electrical power through the 0.93 motor, genset fuel at 200 g/kWh.
    assert_rel("W_el", b.point.W_el, hand / 0.93, 1e-12);
    assert_rel("G_gen", b.point.G_gen, hand / 0.93 * 200.0 / 3.6e9, 1e-7);
}

/// A study without `air_supply` (the shipped one, as of this test) searches the bleed only, and
/// one without a `[blower]` table gets the §7.2 defaults.
#[test]
fn bleed_only_without_air_supply_and_blower_defaults() {
    let text = std::fs::read_to_string(manifest("studies/bulker60k.toml")).unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("blower-defaults");
    std::fs::create_dir_all(&dir).unwrap();
    let start = text
        .find("[blower]")
        .expect("the shipped study has [blower]");
    let end = start + text[start..].find("\n\n").unwrap();
    let stripped: String = text[..start].to_string() + &text[end + 2..];
    let stripped = stripped
        .lines()
        .filter(|l| !l.starts_with("air_supply") && !l.starts_with("blower_"))
        .collect::<Vec<_>>()
        .join("\n");
    let path = dir.join("no_blower.toml");
    std::fs::write(&path, stripped).unwrap();
    let s = study::load(&path).expect("a study without [blower] loads");
    assert_eq!(s.design.air_supply.choices, vec![AirSupply::Bleed]);
    let b = &s.plant.blower;
    assert_eq!(
        (b.eta_is, b.eta_motor, b.pi_max, b.tau, b.cost_usd_per_kw),
        (0.70, 0.93, 3.0, 10.0, 500.0)
    );
}

/// `steady --air-supply blower --json` prints the §7.5 point with the keys the issue names.
#[test]
fn steady_command_prints_the_blower_point() {
    let out = Command::new(env!("CARGO_BIN_EXE_airlube"))
        .args(["steady", "studies/bulker60k.toml", "--condition", "laden"])
        .args(["--speed-kn", "13", "--air-supply", "blower"])
        .args(["--blower-flow-frac", "0.13", "--blower-rating-kw", "1000"])
        .args(["--set", "design.d_pipe_m.start=0.30", "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "net_saving",
        "G_als",
        "P_bl",
        "W_bl",
        "W_el",
        "G_gen",
        "blower_saturated",
        "P_B",
        "G_f",
        "n_e",
        "SFOC",
    ] {
        assert!(v.get(key).is_some(), "no {key} in {v}");
    }
    assert_rel("s", v["net_saving"].as_f64().unwrap(), 0.02897904, 1e-6);
    assert_eq!(v["air_supply"], "blower");
    // Blower flags belong to the blower.
    let out = Command::new(env!("CARGO_BIN_EXE_airlube"))
        .args(["steady", "studies/bulker60k.toml", "--condition", "laden"])
        .args(["--speed-kn", "13", "--blower-flow-frac", "0.13"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    // A rating outside its domain is refused with the allowed range.
    let out = Command::new(env!("CARGO_BIN_EXE_airlube"))
        .args(["steady", "studies/bulker60k.toml", "--condition", "laden"])
        .args(["--speed-kn", "13", "--air-supply", "blower"])
        .args(["--blower-rating-kw", "-5"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("blower shaft-power rating"));
}

/// One set of equations: the blower's transient (lagged flow into the pipe at T_a, valve shut,
/// no assist) run to rest from the β = 0 state reaches the steady blower point of the same
/// set point. Mode V at laden 13 kn, switched on at 20 s and run to 3,000 s (the ship-speed
/// loop's integral settles over minutes); tolerance 1e-5 relative on n, P_s, G_f, the air into
/// the sea and the blower's shaft power (§7.5's 219.4252 kW, from the pipe's first node) (the integrator's rtol is 1e-6, the slow ship mode leaves a residue of that order).
#[test]
fn blower_transient_comes_to_rest_at_the_steady_point() {
    use airlube::model::control::ControlMode;
    use airlube::transient::{run_blower, ScenarioSpec};
    let s = reference(1.0e6);
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let steady = pair(&s, "laden", 13.0, 0.13).point.point;
    let spec = ScenarioSpec {
        name: "blower_on_v".into(),
        mode: ControlMode::ShipSpeed,
        law: AssistLaw::Droop,
        speed: kn_to_mps(13.0),
        beta: 0.13,
        t_on: 20.0,
        t_off: None,
        t_end: 3000.0,
    };
    let run = run_blower(&ship, &spec).expect("the blower run completes");
    let s_ = &run.series;
    let k = s_.t.len() - 1;
    for (what, got, want) in [
        ("n", s_.n[k], steady.n_e),
        ("P_s", s_.p_s[k], steady.P_s),
        ("G_f", s_.g_f[k], steady.G_f),
        ("G_inj", s_.g_inj[k], steady.G_als),
        ("G_bl", s_.g_bp[k], steady.G_als),
    ] {
        assert_rel(what, got, want, 1e-5);
    }
    // The blower's shaft power at rest: MODEL.md §7.5's W_bl = 219.4252 kW at this point.
    eprintln!("W_bl at rest {} W", s_.w_bl[k]);
    assert_rel("W_bl", s_.w_bl[k], 219.4252e3, 1e-5);
    // No assist and no bleed while the blower runs.
    assert!(s_.w_as.iter().all(|&w| w == 0.0));
    assert!(s_.u_v.iter().all(|&u| u == 0.0));
}
