//! `airlube calibrate` (MODEL.md §1.13): the engine fit recovers known parameters from data the
//! plant's own solver generated, holds what a table cannot determine, refuses bad tables, and the
//! pitch fit recovers the shipped propeller from the shipped study's own operating point.

mod common;

use common::root;

use std::path::{Path, PathBuf};
use std::process::Command;

use airlube::calibrate::fit::{model_values, rating_air_flow};
use airlube::calibrate::params::{defined_imep_mcr, Param};
use airlube::calibrate::pitch::{fit_pitch, parse_design_point, DesignPoint};
use airlube::calibrate::table::{self, EngineTable, LoadPoint, Measured};
use airlube::calibrate::{calibrate, Calibration, Outcome};
use airlube::params::Plant;
use airlube::plant::steady::{propeller_balance, Mode};
use airlube::plant::Ship;
use airlube::study::{self, Study};
use airlube::units::kn_to_mps;
use rand::{Rng, SeedableRng};

fn shipped() -> Study {
    study::load(&root().join("studies/bulker60k.toml")).expect("shipped study")
}

/// Propeller-law load points of the shipped rating (6840 kW at 105 rpm), no values yet.
fn skeleton(plant: &Plant, measured: &[Measured]) -> EngineTable {
    let e = &plant.engine;
    EngineTable {
        path: PathBuf::from("generated.csv"),
        measured: measured.to_vec(),
        rows: [25.0, 50.0, 75.0, 85.0, 100.0, 110.0]
            .iter()
            .map(|&l: &f64| LoadPoint {
                load_pct: l,
                n: e.n_mcr * (l / 100.0).cbrt(),
                p_b: e.p_mcr * l / 100.0,
                values: vec![0.0; measured.len()],
            })
            .collect(),
    }
}

/// The "true" engine: every fitted TU value moved from the shipped study, FMEP_n and FMEP_F left
/// (a propeller-law table cannot separate them, see `held_parameters_are_reported`), IMEP_MCR and
/// G_nom by their definitions (G_nom by fixed-point iteration).
fn truth(plant: &Plant, table: &EngineTable) -> Plant {
    let mut t = plant.clone();
    let e = &mut t.engine;
    e.mu_a_e *= 1.05;
    e.mu_a_t *= 0.96;
    e.eta_it = 0.86;
    e.eta_i0 = 0.545;
    e.eta_curv = 0.2;
    e.fmep_0 = 0.6e5;
    e.imep_mcr = defined_imep_mcr(e);
    for _ in 0..20 {
        t.engine.g_nom = rating_air_flow(&t, table).expect("rating point");
    }
    t
}

/// `table` with the model values of `plant` (plus `noise` per value) filled in.
fn generated(
    plant: &Plant,
    mut table: EngineTable,
    noise: impl Fn(Measured) -> f64,
) -> EngineTable {
    let model = model_values(plant, &table).expect("generated rows");
    for (row, values) in table.rows.iter_mut().zip(model) {
        row.values = values
            .iter()
            .zip(&table.measured)
            .map(|(v, m)| v + noise(*m))
            .collect();
    }
    table
}

fn estimate(cal: &Calibration, p: Param) -> &airlube::calibrate::Estimate {
    cal.estimates
        .iter()
        .find(|e| e.key == p.key())
        .expect("estimate")
}

/// Without noise the fit returns the parameters the data were made with. Tolerance 1e-6 relative:
/// the residuals vanish at the truth and the steady states are solved to 1e-11, so the error left
/// is that of the Levenberg–Marquardt stop (relative step < 1e-12) times the conditioning.
#[test]
fn round_trip_without_noise_recovers_the_parameters() {
    let s = shipped();
    let sk = skeleton(&s.plant, &Measured::ALL);
    let t = truth(&s.plant, &sk);
    let data = generated(&t, sk, |_| 0.0);
    let cal = calibrate(&s.plant, &data, None, None, s.plant.limits.j_max).expect("calibration");
    assert!(cal.cost < 1e-12, "cost {}", cal.cost);
    for p in Param::ALL {
        let est = estimate(&cal, p);
        let want = p.get(&t.engine) * p.file_factor();
        let err = (est.value - want).abs() / want.abs();
        assert!(err < 1e-6, "{}: {} vs {want} ({err:e})", est.key, est.value);
    }
    // FMEP_n and FMEP_F cannot be separated by a propeller-law table: held, at the (true) study value.
    for p in [Param::FmepSpeed, Param::FmepRack] {
        assert!(matches!(estimate(&cal, p).outcome, Outcome::Held { .. }));
    }
    for p in [
        Param::CylinderFlowArea,
        Param::TurbineFlowArea,
        Param::EfficiencyCurvature,
    ] {
        assert_eq!(estimate(&cal, p).outcome, Outcome::Fitted, "{}", p.key());
    }
    let g = cal
        .derived
        .iter()
        .find(|d| d.key == "nominal_air_flow_kg_per_s")
        .unwrap();
    assert!((g.value - t.engine.g_nom).abs() < 1e-6 * t.engine.g_nom);
}

/// Standard normal deviates (Box–Muller) from a seeded generator.
fn gaussian(rng: &mut rand::rngs::StdRng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// With noise of the stated measurement uncertainty every fitted parameter lies within 3 of its
/// reported standard errors of the truth (a 99.7 % interval each; the seed is fixed, so the test is
/// deterministic), and s² is near 1 (the noise is the stated one): within the 99 % range of a
/// χ²/dof with 18 degrees of freedom, [0.39, 1.93].
#[test]
fn round_trip_with_noise_lies_within_three_standard_errors() {
    let s = shipped();
    let sk = skeleton(&s.plant, &Measured::ALL);
    let t = truth(&s.plant, &sk);
    let rng = std::cell::RefCell::new(rand::rngs::StdRng::seed_from_u64(20_261_216));
    let data = generated(&t, sk, |m| m.sigma() * gaussian(&mut rng.borrow_mut()));
    let cal = calibrate(&s.plant, &data, None, None, s.plant.limits.j_max).expect("calibration");
    assert!((0.39..=1.93).contains(&cal.s2), "s2 {}", cal.s2);
    let mut checked = 0;
    for p in Param::ALL {
        let est = estimate(&cal, p);
        if let Some(se) = est.standard_error {
            let want = p.get(&t.engine) * p.file_factor();
            assert!(
                (est.value - want).abs() <= 3.0 * se,
                "{}: {} vs {want}, se {se}",
                est.key,
                est.value
            );
            checked += 1;
        }
    }
    assert!(
        checked >= 5,
        "only {checked} parameters had standard errors"
    );
    // The correlation matrix is symmetric with a unit diagonal.
    for (i, row) in cal.correlation.iter().enumerate() {
        assert!((row[i] - 1.0).abs() < 1e-12);
        for (j, v) in row.iter().enumerate() {
            assert!((v - cal.correlation[j][i]).abs() < 1e-12 && v.abs() <= 1.0 + 1e-12);
        }
    }
}

/// A table with SFOC only says nothing about the gas path: the flow areas are held at the study
/// values and reported as not determined (a scavenge-pressure column is what fixes μA_T).
#[test]
fn held_parameters_are_reported() {
    let s = shipped();
    let sk = skeleton(&s.plant, &[Measured::Sfoc]);
    let t = truth(&s.plant, &sk);
    let data = generated(&t, sk, |_| 0.0);
    let cal = calibrate(&s.plant, &data, None, None, s.plant.limits.j_max).expect("calibration");
    for p in [Param::CylinderFlowArea, Param::TurbineFlowArea] {
        let est = estimate(&cal, p);
        let Outcome::Held { reason } = &est.outcome else {
            panic!("{} was moved: {:?}", est.key, est.outcome)
        };
        assert!(
            reason.contains("not determined by generated.csv"),
            "{reason}"
        );
        assert_eq!(est.value, p.get(&s.plant.engine), "{}", est.key);
    }
    assert_eq!(
        estimate(&cal, Param::IndicatedEfficiency).outcome,
        Outcome::Fitted
    );
}

/// The shipped example table: every residual within 3 stated measurement uncertainties of its
/// column (SFOC 1 g/kWh, P_s 0.02 bar, T_exh 5 K, air 0.25 kg/s), SFOC lowest between 70 and 90 %
/// load (part-load curvature fitted), and the fit takes well under the 10 s budget.
#[test]
fn example_table_fits_within_three_sigma() {
    let s = shipped();
    let data = table::load(&root().join("studies/examples/engine_6s50mec.csv")).expect("table");
    let start = std::time::Instant::now();
    let cal = calibrate(
        &s.plant,
        &data,
        Some(&parse_design_point("laden:14:75").unwrap()),
        None,
        s.plant.limits.j_max,
    )
    .expect("calibration");
    assert!(start.elapsed().as_secs_f64() < 10.0);
    for c in &cal.columns {
        for ((l, m), v) in cal.load_pct.iter().zip(&c.measured).zip(&c.model) {
            assert!(
                (v - m).abs() <= 3.0 * c.sigma,
                "{} at {l} %: {m} vs {v}",
                c.column
            );
        }
    }
    let sfoc = &cal.columns[0].model;
    let k = (0..sfoc.len())
        .min_by(|&a, &b| sfoc[a].total_cmp(&sfoc[b]))
        .unwrap();
    assert!(
        (70.0..=90.0).contains(&cal.load_pct[k]),
        "SFOC minimum at {} %",
        cal.load_pct[k]
    );
    assert!(estimate(&cal, Param::EfficiencyCurvature).value > 0.0);
    assert_eq!(cal.plant.engine.p_mcr, 8500e3);
    assert_eq!(cal.plant.engine.n_mcr, 117.0 / 60.0);
}

/// The shipped study's own 13 kn laden point, put on the propeller curve at its own load, gives
/// back the shipped P/D = 0.711 (1e-9: Brent to 1e-13); and the data sheet's design statement
/// "13 kn laden = 75 % MCR on the MCR propeller curve" (MODEL.md §3) gives 0.711 to the data sheet's
/// three decimals.
#[test]
fn pitch_fit_recovers_the_shipped_propeller() {
    let s = shipped();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let (n0, _) = propeller_balance(&ship, Mode::ShipSpeed(kn_to_mps(13.0)), 0.0).unwrap();
    let load = 100.0 * (n0 / s.plant.engine.n_mcr).powi(3);
    let dp = DesignPoint {
        condition: "laden".into(),
        speed_kn: 13.0,
        load_pct: load,
    };
    let fit = fit_pitch(&s.plant, &dp, None, s.plant.limits.j_max).expect("pitch");
    assert!((fit.value - 0.711).abs() < 1e-9, "{}", fit.value);
    let fit75 = fit_pitch(
        &s.plant,
        &parse_design_point("laden:13:75").unwrap(),
        None,
        s.plant.limits.j_max,
    )
    .expect("pitch");
    assert!((fit75.value - 0.711).abs() < 5e-4, "{}", fit75.value);
    assert!((fit75.rpm - 105.0 * 0.75f64.cbrt()).abs() < 1e-6);
    // A design point no B-series pitch can meet is refused, naming the range.
    let err = fit_pitch(
        &s.plant,
        &parse_design_point("laden:5:100").unwrap(),
        None,
        s.plant.limits.j_max,
    )
    .unwrap_err();
    assert!(
        err.contains("no Wageningen B-series pitch ratio in [0.5, 1.4]"),
        "{err}"
    );
    assert!(parse_design_point("laden:13").is_err());
    assert!(parse_design_point("laden:13:200").is_err());
}

const HEADER: &str = "load_pct,speed_rpm,power_kw,sfoc_g_per_kwh";

fn refused(text: &str) -> String {
    table::parse(text, Path::new("t.csv")).expect_err("refused")
}

/// Bad tables are refused with the file, line, column, value and what is allowed.
#[test]
fn bad_tables_are_refused() {
    let rows = "25,66.1,1710,178\n50,83.3,3420,170\n100,105,6840,169\n";
    assert!(table::parse(&format!("{HEADER}\n{rows}"), Path::new("t.csv")).is_ok());
    let e = refused(&format!("{HEADER},fuel_rack\n{rows}"));
    assert!(
        e.contains("t.csv: line 1: unknown column `fuel_rack` (allowed: load_pct"),
        "{e}"
    );
    let e = refused("load_pct,power_kw\n25,1710\n50,3420\n100,6840\n");
    assert!(e.contains("missing required column `speed_rpm`"), "{e}");
    let e = refused(&format!(
        "{HEADER}\n25,66.1,1710,abc\n50,83.3,3420,170\n100,105,6840,169\n"
    ));
    assert!(
        e.contains(
            "t.csv: line 2, column `sfoc_g_per_kwh`: `abc` is not a number (allowed: 140–300)"
        ),
        "{e}"
    );
    // Quoted cells: not a number, or (a comma inside) a row of the wrong width, with the line.
    let e = refused(&format!(
        "{HEADER}\n25,66.1,1710,178\n50,\"83.3\",3420,170\n100,105,6840,169\n"
    ));
    assert!(
        e.contains("t.csv: line 3, column `speed_rpm`: `\"83.3\"` is not a number"),
        "{e}"
    );
    let e = refused(&format!(
        "{HEADER}\n25,66.1,1710,178\n50,\"83,3\",3420,170\n100,105,6840,169\n"
    ));
    assert!(
        e.contains("t.csv: line 3: 5 cells, the header has 4 columns"),
        "{e}"
    );
    let e = refused(&format!(
        "{HEADER}\n25,66.1,1710,400\n50,83.3,3420,170\n100,105,6840,169\n"
    ));
    assert!(
        e.contains("line 2, column `sfoc_g_per_kwh`: 400 is out of range (allowed: 140–300)"),
        "{e}"
    );
    let e = refused(&format!("{HEADER}\n50,83.3,3420,170\n100,105,6840,169\n"));
    assert!(e.contains("2 load points (allowed: 3–60)"), "{e}");
    let many: String = (0..61)
        .map(|i| format!("{},100,{},170\n", 20 + i, 100 * (20 + i)))
        .collect();
    let e = refused(&format!("{HEADER}\n{many}"));
    assert!(e.contains("more than 60 load points"), "{e}");
    let e = refused(&format!(
        "{HEADER}\n25,66.1,1710,178\n50,83.3,3420,170\n90,105,6840,169\n"
    ));
    assert!(e.contains("no row with load_pct = 100"), "{e}");
    let e = refused(&format!(
        "{HEADER}\n25,66.1,2000,178\n50,83.3,3420,170\n100,105,6840,169\n"
    ));
    assert!(
        e.contains("line 2, column `power_kw`: 2000 kW is not 25 % of the 100 % row's 6840 kW"),
        "{e}"
    );
    let e = refused(&format!(
        "{HEADER}\n50,66.1,3420,178\n50,83.3,3420,170\n100,105,6840,169\n"
    ));
    assert!(e.contains("load 50 % appears twice"), "{e}");
    let e = refused(&format!(
        "{HEADER}\n25,66.1,1710\n50,83.3,3420,170\n100,105,6840,169\n"
    ));
    assert!(
        e.contains("line 2: 3 cells, the header has 4 columns"),
        "{e}"
    );
    let e = refused(&format!("{HEADER},sfoc_g_per_kwh\n{rows}"));
    assert!(e.contains("appears twice"), "{e}");
    // A table without any measured column has nothing to fit.
    let t = table::parse(
        "load_pct,speed_rpm,power_kw\n25,66,1710\n50,83,3420\n100,105,6840\n",
        Path::new("t.csv"),
    )
    .unwrap();
    let s = shipped();
    assert!(calibrate(&s.plant, &t, None, None, s.plant.limits.j_max).is_err());
}

/// The command: bad table exit 2; the new study is written, loads, names the table's SHA-256 and
/// keeps the input's comments; a second run refuses to overwrite it (exit 2).
#[test]
fn command_writes_a_new_study_and_never_replaces_one() {
    let dir = std::env::temp_dir().join(format!("airlube-calibrate-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir(&dir).unwrap();
    let bin = env!("CARGO_BIN_EXE_airlube");
    let study = root().join("studies/bulker60k.toml");
    let csv = root().join("studies/examples/engine_6s50mec.csv");
    let out = dir.join("new.toml");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "load_pct,speed_rpm\n").unwrap();
    let run = |data: &Path| {
        Command::new(bin)
            .args(["calibrate", study.to_str().unwrap(), "--engine-data"])
            .arg(data)
            .arg("--out")
            .arg(&out)
            .args(["--design-point", "laden:14:75"])
            .output()
            .unwrap()
    };
    assert_eq!(run(&bad).status.code(), Some(2));
    let ok = run(&csv);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let (_, sha) = airlube::outdir::sha256_of_file(&csv).unwrap();
    assert!(text.contains(&format!("(SHA-256 {sha})")));
    assert!(text.contains("# T jacket + lube heat loss xi_w"));
    let new = study::load(&out).expect("calibrated study loads");
    assert_eq!(new.name, "bulker60k_calibrated");
    assert!(new.profile.unwrap().canonicalize().is_ok());
    assert_eq!(run(&csv).status.code(), Some(2));
    // --json and --report: one JSON object on stdout, the figure (PNG + SVG) and calibration.json
    // in the claimed report folder.
    let report = dir.join("report");
    let out2 = dir.join("new2.toml");
    let r = Command::new(bin)
        .args(["calibrate", study.to_str().unwrap(), "--engine-data"])
        .arg(&csv)
        .arg("--out")
        .arg(&out2)
        .arg("--report")
        .arg(&report)
        .args(["--design-point", "laden:14:75", "--json"])
        .output()
        .unwrap();
    assert_eq!(
        r.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&r.stdout).expect("JSON");
    assert_eq!(json["estimates"].as_array().unwrap().len(), 8);
    for f in ["calibration.png", "calibration.svg", "calibration.json"] {
        assert!(report.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The constants the README and MODEL.md §1.13 quote: the stated measurement uncertainties and the
/// identifiability limit; and the example table's measured SFOC minimum at 75 % load.
#[test]
fn documented_constants() {
    let sig: Vec<f64> = Measured::ALL.iter().map(|m| m.sigma()).collect();
    assert_eq!(sig, [1.0, 0.02, 5.0, 0.25]);
    assert_eq!(airlube::calibrate::fit::MAX_RELATIVE_SE, 0.2);
    let data = table::load(&root().join("studies/examples/engine_6s50mec.csv")).expect("table");
    let sfoc = data.column(Measured::Sfoc).unwrap();
    let k = (0..sfoc.len())
        .min_by(|&a, &b| sfoc[a].total_cmp(&sfoc[b]))
        .unwrap();
    assert_eq!(data.rows[k].load_pct, 75.0);
}

/// Regression snapshot: the shipped calibrated example is exactly what `calibrate` writes for
/// the example table (so the file in the repository is the command's output, not a hand edit).
/// It is never the check of a value: the fit is checked against a known truth
/// (`round_trip_without_noise_recovers_the_parameters`, `…_with_noise_…`), the example's
/// residuals against the stated uncertainties (`example_table_fits_within_three_sigma`) and the
/// pitch against the shipped propeller (`pitch_fit_recovers_the_shipped_propeller`).
#[test]
fn regression_snapshot_shipped_example_is_the_command_output() {
    let s = shipped();
    let csv = root().join("studies/examples/engine_6s50mec.csv");
    let data = table::load(&csv).expect("table");
    let dp = parse_design_point("laden:14:75").unwrap();
    let prof = airlube::profile::load(s.profile.as_ref().unwrap(), &s.plant).unwrap();
    let cal = calibrate(
        &s.plant,
        &data,
        Some(&dp),
        Some(&prof),
        s.plant.limits.j_max,
    )
    .expect("calibration");
    let (_, sha) = airlube::outdir::sha256_of_file(&csv).unwrap();
    let text = std::fs::read_to_string(root().join("studies/bulker60k.toml")).unwrap();
    let new = airlube::calibrate::study_file::calibrated_text(
        &text,
        &cal,
        "engine_6s50mec.csv",
        &sha,
        Some("../../profiles/bulker60k_sample.toml"),
    )
    .unwrap();
    let shipped =
        std::fs::read_to_string(root().join("studies/examples/bulker60k_6s50mec.toml")).unwrap();
    assert_eq!(new, shipped);
    let loaded = study::load(&root().join("studies/examples/bulker60k_6s50mec.toml")).unwrap();
    assert_eq!(loaded.plant.engine.p_mcr, 8500e3);
}

/// Fit quality (s², the largest residual in σ and in its unit) is reported: the example table
/// fits with s² below the warning threshold of 4 and every residual within 3 σ, so no warning;
/// the same table with 4 g/kWh added to the SFOC of its 50 % row gives an SFOC residual beyond
/// 3 σ and the warning names the column, the load and the threshold.
#[test]
fn fit_quality_is_reported_and_a_poor_fit_warned() {
    let s = shipped();
    let csv = root().join("studies/examples/engine_6s50mec.csv");
    let data = table::load(&csv).expect("table");
    let cal = calibrate(&s.plant, &data, None, None, s.plant.limits.j_max).unwrap();
    let q = &cal.quality;
    assert_eq!(q.s2, cal.s2);
    assert!(q.s2 < airlube::calibrate::S2_WARN, "{q:?}");
    assert!(
        q.residual_sigmas.abs() <= 3.0 && q.warning.is_none(),
        "{q:?}"
    );
    assert_eq!(airlube::calibrate::S2_WARN, 4.0);
    assert_eq!(airlube::calibrate::RESIDUAL_SIGMAS_WARN, 3.0);
    let mut bad = data.clone();
    let row = bad.rows.iter().position(|r| r.load_pct == 50.0).unwrap();
    bad.rows[row].values[0] += 4.0;
    let cal = calibrate(&s.plant, &bad, None, None, s.plant.limits.j_max).unwrap();
    // The fit spreads the bad row over its neighbours; the largest residual is an SFOC one
    // beyond 3 σ (measured: 75 % load, +3.3 g/kWh).
    let q = &cal.quality;
    assert_eq!(q.column, "sfoc_g_per_kwh", "{q:?}");
    assert!(q.residual_sigmas.abs() > 3.0, "{q:?}");
    assert!(
        (q.residual / q.residual_sigmas - 1.0).abs() < 1e-12,
        "σ = 1 g/kWh"
    );
    let w = q.warning.as_deref().expect("warning");
    let at = format!("sfoc_g_per_kwh at {:.0} % load", q.load_pct);
    assert!(w.contains(&at) && w.contains("beyond 3 σ"), "{w}");
}

/// A design point whose pitch would put the MCR point off the propeller curve (the study would
/// not load: MODEL.md §4.6 check 2) is refused with the limit and the loads that would do:
/// laden 15 kn at 50 % MCR on the shipped study with the example table puts the ballast curve's
/// MCR point at 82 % n_MCR (heavy running); 93–110 % MCR at 15 kn would do.
#[test]
fn a_design_point_that_would_make_the_study_unloadable_is_refused_with_what_to_change() {
    let s = shipped();
    let data = table::load(&root().join("studies/examples/engine_6s50mec.csv")).expect("table");
    let e = calibrate(
        &s.plant,
        &data,
        Some(&parse_design_point("laden:15:50").unwrap()),
        None,
        s.plant.limits.j_max,
    )
    .expect_err("refused");
    let m = e.to_string();
    assert!(
        m.contains("unloadable") && m.contains("99–115 % n_MCR"),
        "{m}"
    );
    assert!(
        m.contains("heavy running") && m.contains("\"ballast\""),
        "{m}"
    );
    assert!(m.contains("at 15 kn a design load of 93–110 % MCR"), "{m}");
}
