//! `airlube new` (a study from a particulars file) and `resistance --speeds --out`: derived values
//! against hand calculations, refusals, never-overwrite, the shipped Kamsarmax study equal to what
//! `new` writes from the shipped particulars, and its design point in a plausible band.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use airlube::particulars::{self, NewError};
use airlube::plant::Ship;
use airlube::study::plausibility::{at_speed, mcr_propeller_speed};

/// Relative tolerance on a written value: `airlube new` writes derived values to 6 significant
/// digits, so a value may differ from the exact one by half a unit in the 6th digit (5e-6).
const WRITTEN: f64 = 5e-6;
/// One knot [m/s].
const KN: f64 = 1852.0 / 3600.0;

fn manifest(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn particulars_file() -> PathBuf {
    manifest("studies/particulars/kamsarmax82k.toml")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("airlube_new_{}_{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn airlube(args: &[&str]) -> (i32, String, String) {
    let out = common::airlube().args(args).output().expect("run airlube");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The study `airlube new` derives from the shipped particulars, as TOML.
fn derived() -> (String, toml::Table) {
    let made =
        particulars::derive_study(&particulars_file(), &manifest("studies/kamsarmax82k.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
    let table = made.text.parse::<toml::Table>().expect("TOML");
    (made.text, table)
}

fn value(t: &toml::Table, path: &str) -> f64 {
    let mut v = &toml::Value::Table(t.clone());
    for k in path.split('.') {
        v = v.get(k).unwrap_or_else(|| panic!("{path}"));
    }
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .unwrap_or_else(|| panic!("{path} = {v}"))
}

#[track_caller]
fn close(t: &toml::Table, path: &str, hand: f64) {
    let got = value(t, path);
    assert!(
        ((got - hand) / hand).abs() <= WRITTEN,
        "{path}: written {got}, by hand {hand}"
    );
}

/// Hand calculations from the particulars (L_pp 225 m, B 32.25 m, T 14.4 m laden, 6.7/9.5 m
/// ballast, C_B 0.85/0.80, 13.5 kn, 6 × 0.60 m × 2.40 m, 9,500 kW at 95 rpm) and the reference
/// study (6 × 0.50 × 2.00 m, 6,840 kW, μA_e 0.03111 m², G_nom 14.44 kg/s, pipe 160 m at
/// L_pp 192 m, FMEP 0.5 + 0.5 + 0.3 bar at MCR).
#[test]
fn derived_values_are_the_stated_relations() {
    let (text, t) = derived();
    let hm = |c: &str, k: &str| format!("condition.{c}.holtrop_mennen.{k}");
    // ∇ = C_B L_pp B T.
    close(
        &t,
        &hm("laden", "displacement_m3"),
        0.85 * 225.0 * 32.25 * 14.4,
    );
    close(
        &t,
        &hm("ballast", "displacement_m3"),
        0.80 * 225.0 * 32.25 * 8.1,
    );
    // L_WL = 1.02 L_pp laden; C_B on L_WL = 0.85/1.02; C_M by Kerlen, C_WP = (1 + 2 C_B)/3.
    close(&t, &hm("laden", "length_wl_m"), 229.5);
    let cb: f64 = 0.85 / 1.02;
    close(
        &t,
        &hm("laden", "midship_coefficient"),
        1.006 - 0.0056 * cb.powf(-3.56),
    );
    close(
        &t,
        &hm("laden", "waterplane_coefficient"),
        (1.0 + 2.0 * cb) / 3.0,
    );
    // lcb = 8.80 − 38.9 Fn, Fn on L_WL at 13.5 kn.
    let froude = 13.5 * KN / (9.80665 * 229.5_f64).sqrt();
    close(&t, &hm("laden", "lcb_percent_lwl"), 8.80 - 38.9 * froude);
    // Rudder both sides, DNV A_R = T L (1 + 25 (B/L)²)/100; in ballast × T_A/T_A,laden.
    let a_r = 14.4 * 225.0 / 100.0 * (1.0 + 25.0 * (32.25_f64 / 225.0).powi(2));
    close(&t, &hm("laden", "appendage_area_m2"), 2.0 * a_r);
    close(
        &t,
        &hm("ballast", "appendage_area_m2"),
        2.0 * a_r * 9.5 / 14.4,
    );
    // Bulb: 0.08 C_M B T_F at h_B = 0.4 T_F.
    let c_m = value(&t, &hm("laden", "midship_coefficient"));
    close(&t, &hm("laden", "bulb_area_m2"), 0.08 * c_m * 32.25 * 14.4);
    close(&t, &hm("ballast", "bulb_centre_height_m"), 0.4 * 6.7);
    // Swept volume π/4 B² S, BMEP = P/(V_c z n), IMEP = BMEP + FMEP rounded up to 0.1 bar.
    let v_c = std::f64::consts::FRAC_PI_4 * 0.36 * 2.4;
    assert!(text.contains("swept volume 0.678584 m3"), "{v_c}");
    let bmep_bar = 9.5e6 / (v_c * 6.0 * 95.0 / 60.0) / 1e5;
    assert!((bmep_bar - 14.7366).abs() < 1e-4, "{bmep_bar}");
    assert_eq!(
        value(&t, "engine.imep_mcr_bar"),
        16.1,
        "ceil(14.7366 + 1.3) to 0.1 bar"
    );
    // μA_e ∝ bore² z, G_nom ∝ P_MCR, receivers ∝ V_c z, pipe ∝ L_pp.
    close(&t, "engine.cylinder_flow_area_m2", 0.03111 * 0.36 / 0.25);
    close(
        &t,
        "engine.nominal_air_flow_kg_per_s",
        14.44 * 9500.0 / 6840.0,
    );
    close(
        &t,
        "engine.scavenge_receiver_volume_m3",
        9.0 * 0.36 * 2.4 / (0.25 * 2.0),
    );
    close(&t, "air_distribution.pipe_length_m", 160.0 * 225.0 / 192.0);
    // Covered area: the laden flat bottom (2 C_B/C_M − 1) L × (B − 2 R_bilge),
    // R_bilge = √(2 B T (1 − C_M)/(4 − π)), to the 4 digits written.
    let bilge = (2.0 * 32.25 * 14.4 * (1.0 - c_m) / (4.0 - std::f64::consts::PI)).sqrt();
    let flat = (2.0 * 0.85 / c_m - 1.0) * 225.0 * (32.25 - 2.0 * bilge);
    let a_cov = value(&t, "als_drag.covered_area_m2");
    assert!(((a_cov - flat) / flat).abs() < 5e-4, "{a_cov} vs {flat}");
    // n_min, n_max at 0.25 and 1.05 n_MCR as the reference.
    close(&t, "controllers.min_speed_rpm", 0.25 * 95.0);
    close(&t, "controllers.max_speed_rpm", 1.05 * 95.0);
    assert_eq!(t["study"]["name"].as_str(), Some("kamsarmax82k"));
    assert_eq!(t["regulation"]["ship_type"].as_str(), Some("bulk_carrier"));
    assert_eq!(value(&t, "regulation.deadweight_t"), 82000.0);
}

/// Regression snapshot: the shipped study is byte for byte what `airlube new` writes from the
/// shipped particulars, so the two cannot drift apart. It is never the check of a value: the
/// derived values are checked against their stated relations by hand
/// (`derived_values_are_the_stated_relations`, `the_shipped_study_has_a_plausible_design_point`).
#[test]
fn regression_snapshot_the_shipped_kamsarmax_study_is_what_new_writes() {
    let (text, _) = derived();
    let shipped = fs::read_to_string(manifest("studies/kamsarmax82k.toml")).unwrap();
    assert!(
        text == shipped,
        "studies/kamsarmax82k.toml differs from `airlube new --particulars \
         studies/particulars/kamsarmax82k.toml`: regenerate it"
    );
}

/// The pitch puts P_MCR on the laden calm-water propeller curve at n_MCR (tolerance 1e-3: the
/// pitch ratio is written to 4 decimals, and n* moves by about as much as P/D, 1e-4 relative),
/// and the design speed laden needs between 65 % and 90 % MCR in calm water.
#[test]
fn the_shipped_study_has_a_plausible_design_point() {
    let study = airlube::study::load(&manifest("studies/kamsarmax82k.toml")).unwrap();
    let laden = Ship::new(&study.plant, "laden").unwrap();
    let e = &study.plant.engine;
    let n_star = mcr_propeller_speed(&laden).unwrap() / e.n_mcr;
    assert!((n_star - 1.0).abs() < 1e-3, "n*/n_MCR {n_star}");
    let p = at_speed(&laden, 13.5 * KN).unwrap();
    let load = p.p_d / study.plant.propeller.eta_s / e.p_mcr;
    assert!((0.65..=0.90).contains(&load), "13.5 kn laden at {load} MCR");
    let ballast = Ship::new(&study.plant, "ballast").unwrap();
    let n_ballast = mcr_propeller_speed(&ballast).unwrap() / e.n_mcr;
    assert!(
        (1.0..1.15).contains(&n_ballast),
        "ballast lighter: {n_ballast}"
    );
}

/// `evaluate` runs the shipped study over its own profile.
#[test]
fn the_shipped_study_evaluates() {
    let s = manifest("studies/kamsarmax82k.toml");
    let (code, out, err) = airlube(&["evaluate", s.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v.is_object(), "{v}");
}

/// The shipped particulars with `from` replaced by `to`.
fn variant(from: &str, to: &str) -> String {
    let text = fs::read_to_string(particulars_file()).unwrap();
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

#[track_caller]
fn refused(text: &str, key: &str, allowed: &[&str]) {
    let e = particulars::parse(text, Path::new("p.toml")).expect_err("refused");
    let msg = e.to_string();
    assert!(msg.starts_with("p.toml:"), "{msg}");
    assert!(msg.contains(key), "{key}: {msg}");
    for a in allowed {
        assert!(msg.contains(a), "{a}: {msg}");
    }
}

#[test]
fn bad_particulars_are_refused_with_key_and_range() {
    let cb = "block_coefficient = 0.85 ";
    refused(
        &variant(cb, "block_coefficient = 0.95 "),
        "laden.block_coefficient",
        &["0.95", "0.55", "0.88"],
    );
    refused(
        &variant("beam_m = 32.25", "beam_m = 60.0"),
        "hull.beam_m",
        &["L_pp/B", "[4, 9]"],
    );
    refused(
        &variant("beam_m = 32.25", "beam_m = \"wide\""),
        "beam_m",
        &[],
    );
    refused(&variant("beam_m = 32.25", "beam = 32.25"), "beam", &[]);
    refused(&variant("[hull]\n", "[hull]\nfoo_m = 1.0\n"), "foo_m", &[]);
    refused(
        &variant("name = \"kamsarmax82k\"", "name = \"../Kamsarmax\""),
        "ship.name",
        &["a-z 0-9"],
    );
    refused(
        &variant("ship_type = \"bulk_carrier\"", "ship_type = \"ferry\""),
        "ship.ship_type",
        &["tanker"],
    );
    refused(
        &variant(
            "draft_fore_m = 14.4 ",
            "draft_m = 14.4\ndraft_fore_m = 14.4 ",
        ),
        "laden.draft_m",
        &["either"],
    );
    refused(
        &variant("draft_fore_m = 6.7", "draft_fore_m = 3.2").replacen(
            "draft_aft_m = 9.5 ",
            "draft_aft_m = 6.5 ",
            1,
        ),
        "ballast.draft_aft_m",
        &["B/T", "[1.8, 6.5]"],
    );
    refused(
        &variant("stroke_m = 2.40", "stroke_m = 4.0"),
        "engine.stroke_m",
        &["[1.5, 3]"],
    );
    refused(
        &variant("mcr_power_kw = 9500.0", "mcr_power_kw = 16000.0"),
        "engine.mcr_power_kw",
        &["BMEP"],
    );
    refused(
        &variant("diameter_m = 6.8", "diameter_m = 4.0"),
        "propeller.diameter_m",
        &["D/T_A"],
    );
    refused(
        &variant("diameter_m = 6.8", "diameter_m = 11.0"),
        "propeller.diameter_m",
        &["ballast"],
    );
    refused(
        &variant("cylinders = 6", "cylinders = 6.5"),
        "engine.cylinders",
        &["integer"],
    );
    refused(
        &variant("design_speed_kn = 13.5", "design_speed_kn = 29.0"),
        "hull.design_speed_kn",
        &["Froude"],
    );
}

/// An engine turning far too fast for the propeller: no pitch ratio puts MCR on the propeller curve; the
/// refusal says so (exit 3), and nothing is written.
#[test]
fn an_engine_that_cannot_fit_the_hull_is_reported() {
    let dir = temp_dir("small");
    let p = dir.join("p.toml");
    fs::write(
        &p,
        variant("mcr_speed_rpm = 95.0", "mcr_speed_rpm = 200.0")
            .replace("cylinders = 6", "cylinders = 8")
            .replace("bore_m = 0.60", "bore_m = 0.50")
            .replace("stroke_m = 2.40", "stroke_m = 1.40"),
    )
    .unwrap();
    let out = dir.join("s.toml");
    match particulars::new_study(&p, &out) {
        Err(NewError::Derive(m)) => assert!(m.contains("pitch ratio"), "{m}"),
        other => panic!("{other:?}"),
    }
    assert!(!out.exists());
    let _ = fs::remove_dir_all(&dir);
}

/// Through the binary: a new path is written (the shipped study's text), an existing one is
/// never replaced (exit 2, contents kept), bad particulars write nothing (exit 2).
#[test]
fn new_writes_once_and_never_overwrites() {
    let dir = temp_dir("cli");
    let part = particulars_file();
    let part = part.to_str().unwrap();
    let out = dir.join("k.toml");
    let o = out.to_str().unwrap();
    let (code, stdout, err) = airlube(&["new", "--particulars", part, "--out", o]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("% MCR"), "{stdout}");
    let shipped = fs::read_to_string(manifest("studies/kamsarmax82k.toml")).unwrap();
    assert_eq!(fs::read_to_string(&out).unwrap(), shipped);
    // Again onto the written file, and onto a file of someone else's.
    let (code, _, err) = airlube(&["new", "--particulars", part, "--out", o]);
    assert_eq!(code, 2);
    assert!(err.contains("never replaces"), "{err}");
    let other = dir.join("notes.toml");
    fs::write(&other, "keep me").unwrap();
    let (code, _, _) = airlube(&[
        "new",
        "--particulars",
        part,
        "--out",
        other.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert_eq!(fs::read_to_string(&other).unwrap(), "keep me");
    // A missing folder, and a refused particulars file.
    let nested = dir.join("no/such/dir/k.toml");
    let (code, _, _) = airlube(&[
        "new",
        "--particulars",
        part,
        "--out",
        nested.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    let bad = dir.join("bad.toml");
    fs::write(&bad, variant("beam_m = 32.25", "beam_m = 0.0")).unwrap();
    let fresh = dir.join("fresh.toml");
    let (code, _, err) = airlube(&[
        "new",
        "--particulars",
        bad.to_str().unwrap(),
        "--out",
        fresh.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("hull.beam_m"), "{err}");
    assert!(!fresh.exists());
    let _ = fs::remove_dir_all(&dir);
}

/// `resistance --speeds --out` writes the speed–power table and figure; `--out` needs
/// `--speeds`.
#[test]
fn resistance_out_writes_table_and_figure() {
    let dir = temp_dir("sp");
    let out = dir.join("sp");
    let s = manifest("studies/kamsarmax82k.toml");
    let s = s.to_str().unwrap();
    let args = [
        "resistance",
        s,
        "--condition",
        "laden",
        "--speeds",
        "8:15:1",
    ];
    let (code, _, err) = airlube(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
    assert_eq!(code, 0, "{err}");
    for f in [
        "speed_power.csv",
        "speed_power.parquet",
        "speed_power.png",
        "speed_power.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let csv = fs::read_to_string(out.join("speed_power.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("condition,V_kn,R_total_n,P_E_w,P_D_w,n_rpm,J_nd,mcr_frac")
    );
    assert_eq!(lines.count(), 8, "8 to 15 kn in 1 kn steps");
    let (code, _, _) = airlube(&[
        "resistance",
        s,
        "--condition",
        "laden",
        "--speed-kn",
        "12",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "--out without --speeds");
    let _ = fs::remove_dir_all(&dir);
}

/// The README's "Your own ship" block is what `airlube new` prints (but for the output path),
/// and its prose figure: more than 90 % MCR at 14 kn laden.
#[test]
fn the_readme_walkthrough_is_what_new_prints() {
    let readme = fs::read_to_string(manifest("README.md")).unwrap();
    let start = readme
        .find("```text\n$ airlube new --particulars")
        .expect("README block");
    let body = &readme[start + "```text\n".len()..];
    let quoted: Vec<&str> = body[..body.find("```").unwrap()].lines().skip(1).collect();
    let dir = temp_dir("readme");
    let out = dir.join("my_kamsarmax.toml");
    let part = particulars_file();
    let (code, stdout, err) = airlube(&[
        "new",
        "--particulars",
        part.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let printed: Vec<&str> = stdout.lines().collect();
    assert_eq!(printed.len(), quoted.len());
    let n = printed.len() - 1;
    assert_eq!(printed[..n], quoted[..n]);
    assert!(quoted[n].starts_with("  written to ") && printed[n].starts_with("  written to "));
    let _ = fs::remove_dir_all(&dir);
    let study = airlube::study::load(&manifest("studies/kamsarmax82k.toml")).unwrap();
    let laden = Ship::new(&study.plant, "laden").unwrap();
    let p = at_speed(&laden, 14.0 * KN).unwrap();
    let load = p.p_d / study.plant.propeller.eta_s / study.plant.engine.p_mcr;
    assert!(load > 0.9, "14 kn laden at {load} MCR");
}

/// `optimise` runs the shipped study end to end and writes its report (about 15 s on 2 cores).
#[test]
fn the_shipped_study_optimises() {
    let dir = temp_dir("opt");
    let out = dir.join("report");
    let s = manifest("studies/kamsarmax82k.toml");
    let (code, _, err) = airlube(&[
        "optimise",
        s.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary.is_object());
    for f in ["index.html", "summary.md", "optimum_bins.csv", "pareto.png"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let _ = fs::remove_dir_all(&dir);
}
