//! `airlube resistance` (MODEL.md §1.4, §4.6) through the binary: the breakdown of the
//! Holtrop–Mennen example study against the 1982 paper's printed components, the regression
//! method against MODEL.md §5.5, and the speed–power table against §5.7.

mod common;

use std::path::PathBuf;

fn manifest(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn airlube(args: &[&str]) -> (i32, String, String) {
    let out = common::airlube().args(args).output().expect("run airlube");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = airlube(args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("one JSON value")
}

#[track_caller]
fn within(v: &serde_json::Value, key: &str, printed: f64, rel: f64) {
    let got = v[key].as_f64().unwrap_or_else(|| panic!("{key} in {v}"));
    assert!(
        ((got - printed) / printed).abs() <= rel,
        "{key}: {got} against {printed}"
    );
}

/// HM82 p. 170 at 25 kn, the shipped example study (no wind there): the paper's components to
/// 0.5 % (see tests/resistance_holtrop_mennen.rs for the tolerance).
#[test]
fn the_example_study_prints_the_1982_worked_example() {
    let study = manifest("studies/examples/holtrop_mennen_1982.toml");
    let s = study.to_str().unwrap();
    let v = json(&[
        "resistance",
        s,
        "--condition",
        "design",
        "--speed-kn",
        "25",
        "--json",
    ]);
    for (key, printed) in [
        ("R_total", 1793.26e3),
        ("R_F", 869.63e3),
        ("one_plus_k1", 1.156),
        ("R_W", 557.11e3),
        ("R_APP", 8.83e3),
        ("R_A", 221.98e3),
        ("C_F", 0.001390),
    ] {
        within(&v, key, printed, 5e-3);
    }
    assert_eq!(v["R_TR"].as_f64(), Some(0.0));
    assert_eq!(v["R_wind"].as_f64(), Some(0.0));
    assert!(v["R_B"].as_f64().unwrap() < 100.0, "R_B printed as 0.04 kN");
    let (code, text, _) = airlube(&["resistance", s, "--condition", "design", "--speed-kn", "25"]);
    assert_eq!(code, 0);
    assert!(text.contains("1793.59 kN"), "{text}");
}

/// MODEL.md §5.5: laden 13 kn, C_F 1.515999e-3, R_F 331481.5 N, R_method 506455.5 N
/// (tolerance 1e-6 as stated there).
#[test]
fn the_regression_method_prints_the_reference_components() {
    let study = manifest("studies/bulker60k.toml");
    let v = json(&[
        "resistance",
        study.to_str().unwrap(),
        "--condition",
        "laden",
        "--speed-kn",
        "13",
        "--json",
    ]);
    within(&v, "C_F", 1.515999e-3, 1e-6);
    within(&v, "R_F", 331481.5, 1e-6);
    within(&v, "R_total", 506455.5, 1e-6);
    within(&v, "one_plus_k1", 1.30, 1e-12);
    for key in ["R_APP", "R_B", "R_TR"] {
        assert_eq!(v[key].as_f64(), Some(0.0), "{key}");
    }
}

/// MODEL.md §5.7: 13 kn laden is 75.05 % MCR on the propeller curve of the P19 fit
/// (R_t 508,226 N); the table carries the method's 506,455 N, 0.35 % less, so 1 % allowed.
#[test]
fn the_speed_power_table_puts_13_kn_laden_at_75_percent_mcr() {
    let study = manifest("studies/bulker60k.toml");
    let v = json(&[
        "resistance",
        study.to_str().unwrap(),
        "--condition",
        "laden",
        "--speeds",
        "12:14:1",
        "--json",
    ]);
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 3);
    within(&rows[1], "V_kn", 13.0, 1e-12);
    within(&rows[1], "mcr_fraction", 0.7505, 1e-2);
    let p_e = rows[1]["P_E"].as_f64().unwrap();
    let p_d = rows[1]["P_D"].as_f64().unwrap();
    assert!(p_d > p_e, "P_D {p_d} ≤ P_E {p_e}");
}

/// Refusals are exit 2 with the reason: a speed beyond the 1982 variant's Fn 0.45 (40 kn: Fn 0.459), a bad
/// `--speeds`, an unknown condition.
#[test]
fn bad_requests_are_input_errors() {
    let example = manifest("studies/examples/holtrop_mennen_1982.toml");
    let e = example.to_str().unwrap();
    let (code, _, err) = airlube(&["resistance", e, "--condition", "design", "--speed-kn", "40"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("Froude number") && err.contains("0.45"),
        "{err}"
    );
    for spec in ["10:5:1", "1:2", "a:b:c", "1:40:0", "0.001:40:0.001"] {
        let (code, _, err) = airlube(&["resistance", e, "--condition", "design", "--speeds", spec]);
        assert_eq!(code, 2, "{spec}: {err}");
        assert!(err.contains("allowed"), "{err}");
    }
    let (code, _, _) = airlube(&["resistance", e, "--condition", "laden", "--speed-kn", "12"]);
    assert_eq!(code, 2);
}

/// The README's quoted `airlube resistance` lines are what the binary prints.
#[test]
fn the_readme_quotes_what_resistance_prints() {
    let readme = std::fs::read_to_string(manifest("README.md")).unwrap();
    let start = readme
        .find("$ airlube resistance studies/examples/holtrop_mennen_1982.toml")
        .expect("README block");
    let study = manifest("studies/examples/holtrop_mennen_1982.toml");
    let (code, printed, _) = airlube(&[
        "resistance",
        study.to_str().unwrap(),
        "--condition",
        "design",
        "--speed-kn",
        "25",
    ]);
    assert_eq!(code, 0);
    let quoted: Vec<&str> = readme[start..]
        .lines()
        .skip(1)
        .take_while(|l| !l.starts_with("..."))
        .collect();
    assert!(quoted.len() > 10);
    for line in quoted {
        assert!(printed.contains(line), "README line not printed: {line:?}");
    }
}
