//! Provenance and the emissions section of the optimisation report, through the binary: the
//! version, build commit, UTC date, command line, seed and input hashes in summary.json,
//! summary.md, index.html and the Parquet metadata; the date conversion and SHA-256 against
//! published values.

mod common;

use std::path::{Path, PathBuf};

use airlube::report::provenance::{rfc3339_utc, sha256_file};
use airlube::report::{frame, write_table, write_table_with_metadata, Column};

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("report-provenance", name)
}

/// Days-from-civil by hand: 1970-01-01 is 0 s; 2000-02-29 (a leap day of a century leap year)
/// is 11,016 days = 951,782,400 s; 1,798,000,000 s is 2026-12-23T04:26:40Z; 4,102,444,799 s is
/// the last second of 2099.
#[test]
fn rfc3339_dates() {
    assert_eq!(rfc3339_utc(0), "1970-01-01T00:00:00Z");
    assert_eq!(rfc3339_utc(951_782_400), "2000-02-29T00:00:00Z");
    assert_eq!(rfc3339_utc(1_798_000_000), "2026-12-23T04:26:40Z");
    assert_eq!(rfc3339_utc(4_102_444_799), "2099-12-31T23:59:59Z");
}

/// SHA-256("abc") of FIPS 180-2, appendix B.1; a missing file is named unreadable, no panic.
#[test]
fn sha256_of_files() {
    let dir = scratch("sha");
    let f = dir.join("abc.txt");
    std::fs::write(&f, b"abc").unwrap();
    assert_eq!(
        sha256_file(&f),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
    assert!(sha256_file(&dir.join("missing")).starts_with("unreadable: "));
}

/// The Parquet file carries the key-value metadata; the CSV file is the same as without it.
#[test]
fn parquet_key_value_metadata() {
    let dir = scratch("meta");
    let table = || frame(vec![Column::F64("speed_kn".into(), vec![12.0, 13.0])]).unwrap();
    write_table(&mut table(), &dir, "plain").unwrap();
    let meta = vec![("airlube.study.sha256".to_string(), "0123abcd".to_string())];
    write_table_with_metadata(&mut table(), &dir, "tagged", &meta).unwrap();
    let read = |name: &str| std::fs::read(dir.join(name)).unwrap();
    assert_eq!(read("plain.csv"), read("tagged.csv"));
    let contains = |bytes: &[u8], s: &str| bytes.windows(s.len()).any(|w| w == s.as_bytes());
    assert!(contains(&read("tagged.parquet"), "airlube.study.sha256"));
    assert!(contains(&read("tagged.parquet"), "0123abcd"));
    assert!(!contains(&read("plain.parquet"), "airlube."));
}

/// `optimise --strict` on the shipped study exits 0 (its optimum passes the transient checks)
/// and the report holds the provenance (matching this run) and the emissions section; the CII
/// distance is the profile's Σ hours × speed = 36,175 + 28,475 = 64,650 nm, and the attained CII
/// is CO₂ · 1e6 / (60,000 t · 64,650 nm).
#[test]
fn optimise_report_has_provenance_and_emissions() {
    let dir = scratch("optimise");
    let out = dir.join("bulker60k");
    let o = common::airlube()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["optimise", "studies/bulker60k.toml", "--quiet", "--strict"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let mut unitless = Vec::new();
    common::numbers_without_unit(&summary, "", false, &mut unitless);
    assert!(
        unitless.is_empty(),
        "numbers without a unit in their key: {unitless:?}"
    );
    let p = &summary["provenance"];
    assert_eq!(p["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(p["seed"], 42);
    assert_eq!(p["command_line"][1], "optimise");
    assert_eq!(p["command_line"][2], "studies/bulker60k.toml");
    let date = p["date_utc"].as_str().unwrap();
    assert!(
        date.starts_with("20") && date.ends_with('Z') && date.len() == 20,
        "{date}"
    );
    let commit = p["commit"].as_str().unwrap();
    assert!(commit == "unknown" || commit.len() == 40, "{commit}");
    let study_sha =
        sha256_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml"));
    assert_eq!(p["inputs"][0]["role"], "study");
    assert_eq!(p["inputs"][0]["sha256"], study_sha.as_str());
    assert_eq!(p["inputs"][1]["role"], "profile");
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    // The page's tables give pressures in bar and temperatures in °C (the JSON stays SI).
    let cells: Vec<&str> = md
        .lines()
        .filter(|l| l.starts_with('|'))
        .flat_map(|l| l.split('|').map(str::trim))
        .collect();
    for unit in [" Pa", " K"] {
        let si: Vec<&&str> = cells.iter().filter(|c| c.ends_with(unit)).collect();
        assert!(si.is_empty(), "summary.md cells in{unit}: {si:?}");
    }
    assert!(cells.iter().any(|c| c.ends_with(" °C")) && cells.iter().any(|c| c.ends_with(" bar")));
    // The injector-area proxy of the valve pressure in cm²: the study's 0.015 m² is 150.0 cm².
    assert!(cells.contains(&"150.0 cm²"), "no injector area in cm²");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    for text in [&md, &html] {
        assert!(text.contains("Provenance"));
        assert!(text.contains(&study_sha));
        assert!(text.contains("Emissions and regulation"));
    }
    let parquet = std::fs::read(out.join("optimum_bins.parquet")).unwrap();
    assert!(parquet.windows(64).any(|w| w == study_sha.as_bytes()));
    let e = &summary["emissions"];
    let f = |k: &str| e[k].as_f64().unwrap_or_else(|| panic!("emissions.{k}"));
    assert_eq!(f("distance_nm_per_yr"), 64_650.0);
    let cii = |co2: f64| co2 * 1e6 / (60_000.0 * 64_650.0);
    assert!(
        (f("cii_attained_baseline_g_per_t_nm") - cii(f("co2_baseline_t_per_yr"))).abs() < 1e-12
    );
    assert!((f("cii_attained_als_g_per_t_nm") - cii(f("co2_als_t_per_yr"))).abs() < 1e-12);
    // 2026, bulk carrier 60,000 DWT: 0.89 · 4745 · 60000^−0.622 = 4.50418.
    assert!((f("cii_required_g_per_t_nm") - 4.50418).abs() < 1e-5);
    assert_eq!(e["cii_year"], 2026);
    // CO₂ saved = fuel saved × 3.206; ETS: × 0.5 × 80 USD/t.
    let co2 = summary["fuel_saved_t_per_yr"].as_f64().unwrap() * 3.206;
    assert!((f("co2_saved_t_per_yr") - co2).abs() < 1e-6 * co2);
    assert!((f("ets_cost_saved_usd_per_yr") - 40.0 * co2).abs() < 1e-6 * co2);
    for k in ["cii_rating_baseline", "cii_rating_als"] {
        assert!(
            ["A", "B", "C", "D", "E"].contains(&e[k].as_str().unwrap()),
            "{k}"
        );
    }
    // The per-bin table: one row per profile bin (9 laden + 10 ballast), header cells in HTML;
    // its ALS-on hours and fuel saved add up to the optimum's.
    let rows: Vec<Vec<&str>> = md
        .split("## The optimum bin by bin")
        .nth(1)
        .expect("per-bin section")
        .split("\n## ")
        .next()
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("| laden") || l.starts_with("| ballast"))
        .map(|l| l.trim_matches('|').split('|').map(str::trim).collect())
        .collect();
    assert_eq!(rows.len(), 19);
    let on: f64 = rows
        .iter()
        .filter(|r| r[3] == "on")
        .map(|r| r[2].parse::<f64>().unwrap())
        .sum();
    assert_eq!(Some(on), summary["als_on_h_per_yr"].as_f64());
    let saved: f64 = rows.iter().map(|r| r[7].parse::<f64>().unwrap()).sum();
    let total = summary["fuel_saved_t_per_yr"].as_f64().unwrap();
    assert!((saved - total).abs() < 0.01 * 19.0, "{saved} vs {total}");
    for r in &rows {
        let why = r[4];
        assert!(
            (r[3] == "on") == (why == "feasible and saves fuel"),
            "{r:?}"
        );
        assert!(!why.is_empty());
    }
    assert!(html.contains("<th>condition</th>"));
    // The README's emissions sentence quotes this run.
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .unwrap()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let quote = format!(
        "the ALS saves {:.1} t CO₂/yr and the attained CII falls from {:.3} to {:.3} g CO₂/(t·nm), \
         rating {} both ways (required {:.3} for 2026); the ETS saving would have to come at {:.0} \
         USD/t CO₂",
        f("co2_saved_t_per_yr"),
        f("cii_attained_baseline_g_per_t_nm"),
        f("cii_attained_als_g_per_t_nm"),
        e["cii_rating_als"].as_str().unwrap(),
        f("cii_required_g_per_t_nm"),
        f("break_even_carbon_price_usd_per_t_co2"),
    );
    assert!(readme.contains(&quote), "README lacks: {quote}");
    assert_eq!(e["cii_rating_als"], e["cii_rating_baseline"]);
    let _ = std::fs::remove_dir_all(&dir);
}
