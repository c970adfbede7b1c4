//! IMO CII and EU ETS (`airlube::cii`, `airlube::emissions`) against values computed by hand from the published
//! constants: MEPC.353(78) Table 1 (reference line a, c), MEPC.338(76) Table 1 (reduction factor
//! Z), MEPC.354(78) Table 1 (rating boundaries exp(d_i)); and the `[regulation]` study table.

mod common;

use std::path::{Path, PathBuf};

use airlube::cii::{attained_cii, boundaries, rating, reduction_factor_percent, Rating, ShipType};
use airlube::emissions::{break_even_carbon_price, npv_with_carbon, required_cii};
use airlube::study::{load, parse, Regulation};

fn shipped_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml")
}

#[track_caller]
fn close(what: &str, actual: f64, expected: f64, rel: f64) {
    assert!(
        (actual - expected).abs() <= rel * expected.abs(),
        "{what}: {actual} vs {expected}"
    );
}

fn bulker(year: u16) -> Regulation {
    Regulation {
        ship_type: ShipType::BulkCarrier,
        deadweight_t: 60_000.0,
        cii_year: year,
        carbon_price_per_t_co2: 80.0,
        ets_share: 0.5,
        eexi_condition: "laden".into(),
        fueleu_fuel: Some(airlube::fueleu::Fuel::MdoMgo),
        fueleu_energy_share: 0.5,
        usd_per_eur: 1.1,
        fueleu_penalty_in_npv: false,
    }
}

/// Bulk carrier of 60,000 DWT: CII_ref = 4745 · 60000^−0.622 = 5.06088 g CO₂/(t·nm);
/// 2026 (Z = 11 %): CII_req = 0.89 · 5.06088 = 4.50418; boundaries 0.86, 0.94, 1.06, 1.18 ×
/// CII_req = 3.87360, 4.23393, 4.77444, 5.31494.
#[test]
fn bulk_carrier_reference_required_and_boundaries() {
    let s = ShipType::BulkCarrier;
    close("CII_ref", s.reference_cii(60_000.0), 5.06088, 1e-5);
    let req = required_cii(&bulker(2026));
    close("CII_req 2026", req, 4.50418, 1e-5);
    let b = boundaries(s, req);
    for (got, want) in b.iter().zip([3.87360, 4.23393, 4.77444, 5.31494]) {
        close("boundary", *got, want, 1e-5);
    }
    // Z of 2023-2026: 5, 7, 9, 11 % (MEPC.338(76)); 2027-2030: 13.625, 16.25, 18.875, 21.5 %
    // (MEPC.400(83)); none for other years.
    let z: Vec<_> = (2022..=2031).map(reduction_factor_percent).collect();
    assert_eq!(
        z,
        [
            None,
            Some(5.0),
            Some(7.0),
            Some(9.0),
            Some(11.0),
            Some(13.625),
            Some(16.25),
            Some(18.875),
            Some(21.5),
            None
        ]
    );
    // 2030: CII_req = (1 − 0.215) · 5.06088 = 3.97279.
    close("CII_req 2030", required_cii(&bulker(2030)), 3.97279, 1e-5);
    close(
        "CII_req 2023",
        required_cii(&bulker(2023)),
        0.95 * 5.06088,
        1e-5,
    );
    // Bulk carriers of 279,000 DWT and above use 279,000: 4745 · 279000^−0.622 = 1.94568.
    close("CII_ref 300k", s.reference_cii(300_000.0), 1.94568, 1e-5);
}

/// Tanker 100,000 DWT: 5247 · 1e5^−0.610 = 4.67639; container ship 50,000 DWT:
/// 1984 · 50000^−0.489 = 9.99414; general cargo 30,000 DWT: 31948 · 30000^−0.792 = 9.08999;
/// general cargo 10,000 DWT: 588 · 10000^−0.3885 = 16.42016.
#[test]
fn other_ship_types_reference_lines() {
    close("tanker", ShipType::Tanker.reference_cii(1e5), 4.67639, 1e-5);
    close(
        "container",
        ShipType::ContainerShip.reference_cii(5e4),
        9.99414,
        1e-5,
    );
    close(
        "general cargo 30k",
        ShipType::GeneralCargo.reference_cii(3e4),
        9.08999,
        1e-5,
    );
    close(
        "general cargo 10k",
        ShipType::GeneralCargo.reference_cii(1e4),
        16.42016,
        1e-5,
    );
    assert_eq!(
        ShipType::Tanker.boundary_factors(),
        [0.82, 0.93, 1.08, 1.28]
    );
    assert_eq!(
        ShipType::ContainerShip.boundary_factors(),
        [0.83, 0.94, 1.07, 1.19]
    );
    assert_eq!(
        ShipType::GeneralCargo.boundary_factors(),
        [0.83, 0.94, 1.06, 1.19]
    );
}

/// Attained CII = M_CO₂ / (DWT · D): 20,000 t CO₂ over 70,000 nm for 60,000 DWT =
/// 2e10 g / 4.2e9 t·nm = 4.76190; against CII_req 4.50418 that is rating C (4.23393 ≤ 4.76190
/// < 4.77444); the rating changes exactly at each boundary.
#[test]
fn attained_cii_and_rating() {
    let att = attained_cii(20_000.0, 60_000.0, 70_000.0);
    close("attained", att, 4.76190, 1e-5);
    let req = 4.504184;
    let s = ShipType::BulkCarrier;
    assert_eq!(rating(s, att, req), Rating::C);
    assert_eq!(rating(s, 3.8, req), Rating::A);
    assert_eq!(rating(s, 4.0, req), Rating::B);
    assert_eq!(rating(s, 5.0, req), Rating::D);
    assert_eq!(rating(s, 5.4, req), Rating::E);
    let b = boundaries(s, req);
    assert_eq!(
        rating(s, b[0], req),
        Rating::B,
        "the boundary belongs above"
    );
    assert_eq!(rating(s, b[3], req), Rating::E);
    assert_eq!(attained_cii(1.0, 60_000.0, 0.0), 0.0);
}

/// With the shipped economics (8 %, 15 yr: annuity factor (1 − 1.08^−15)/0.08 = 8.559479),
/// capital 1,000,000 USD, 100 t/yr of fuel at 650 USD/t and 320.6 t/yr of CO₂ of which 50 % is
/// under the ETS: p_C* = (1e6/8.559479 − 65,000)/160.3 = 323.33 USD/t; at 80 USD/t the NPV is
/// −1e6 + (65,000 + 80 · 160.3) · 8.559479 = −333,867 USD.
#[test]
fn break_even_carbon_price_by_hand() {
    let study = load(&shipped_path()).unwrap();
    let reg = study.regulation.clone().expect("shipped [regulation]");
    assert_eq!(reg, bulker(2026));
    let e = &study.economics;
    close("annuity", e.annuity_factor(), 8.559479, 1e-6);
    let p = break_even_carbon_price(e, &reg, 1e6, 100.0, 320.6).unwrap();
    close("break-even", p, 323.33, 1e-4);
    close(
        "npv",
        npv_with_carbon(e, &reg, 1e6, 100.0, 320.6),
        -333_867.13,
        1e-6,
    );
    // At the break-even price the NPV is zero.
    let at = Regulation {
        carbon_price_per_t_co2: p,
        ..reg.clone()
    };
    assert!(npv_with_carbon(e, &at, 1e6, 100.0, 320.6).abs() < 1e-6);
    assert_eq!(break_even_carbon_price(e, &reg, 1e6, 0.0, 0.0), None);
    assert_eq!(
        break_even_carbon_price(e, &reg, 1.0, 100.0, 320.6),
        Some(0.0)
    );
}

fn with(old: &str, new: &str) -> String {
    let text = std::fs::read_to_string(shipped_path()).unwrap();
    assert!(text.contains(old), "{old}");
    text.replacen(old, new, 1)
}

/// Bad `[regulation]` values are refused with the key, the value and what is allowed; the table
/// is optional and refuses unknown keys.
#[test]
fn regulation_table_is_validated() {
    let file = Path::new("studies/bad.toml");
    for (old, new, key) in [
        (
            "ship_type = \"bulk_carrier\"",
            "ship_type = \"ferry\"",
            "regulation.ship_type",
        ),
        ("cii_year = 2026", "cii_year = 2031", "regulation.cii_year"),
        (
            "cii_year = 2026",
            "cii_year = 2025.5",
            "regulation.cii_year",
        ),
        (
            "deadweight_t = 60000.0",
            "deadweight_t = 500.0",
            "regulation.deadweight_t",
        ),
        ("ets_share = 0.5", "ets_share = 1.5", "regulation.ets_share"),
        (
            "carbon_price_usd_per_t_co2 = 80.0",
            "carbon_price_usd_per_t_co2 = -1.0",
            "regulation.carbon_price_usd_per_t_co2",
        ),
    ] {
        let e = parse(&with(old, new), file).expect_err(new);
        let msg = e.to_string();
        assert_eq!(e.key.as_deref(), Some(key), "{msg}");
        assert!(msg.contains("allowed: "), "{msg}");
        assert!(!msg.contains('\n'), "{msg}");
    }
    let e = parse(
        &with("ets_share = 0.5", "ets_share = 0.5\nflag_state = 1.0"),
        file,
    )
    .expect_err("unknown key");
    assert!(e.to_string().contains("flag_state"), "{e}");
    // Without the table the study loads and has no regulation data.
    let text = std::fs::read_to_string(shipped_path()).unwrap();
    let start = text.find("[regulation]").unwrap();
    let end = start + text[start..].find("\n\n").unwrap();
    let s = parse(&format!("{}{}", &text[..start], &text[end..]), file).unwrap();
    assert!(s.regulation.is_none());
}

/// `evaluate --json` carries the start design's `emissions`: the profile's distance
/// Σ hours × speed = 36,175 + 28,475 = 64,650 nm, CII_req 2026 = 4.50418, the attained CIIs
/// CO₂ · 1e6 / (60,000 t · 64,650 nm) and CO₂ saved = fuel saved × 3.206.
#[test]
fn evaluate_reports_the_start_designs_emissions() {
    let o = common::airlube()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["evaluate", "studies/bulker60k.toml", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let e = &v["emissions"];
    let f = |k: &str| e[k].as_f64().unwrap_or_else(|| panic!("emissions.{k}"));
    assert_eq!(f("distance_nm_per_yr"), 64_650.0);
    close("CII_req", f("cii_required_g_per_t_nm"), 4.50418, 1e-5);
    for (cii, co2) in [
        ("cii_attained_baseline_g_per_t_nm", "co2_baseline_t_per_yr"),
        ("cii_attained_als_g_per_t_nm", "co2_als_t_per_yr"),
    ] {
        close(cii, f(cii), f(co2) * 1e6 / (60_000.0 * 64_650.0), 1e-12);
    }
    let saved = v["fuel_saved_t_per_yr"].as_f64().unwrap() * 3.206;
    close("CO2 saved", f("co2_saved_t_per_yr"), saved, 1e-9);
    assert_eq!(e["cii_year"], 2026);
    assert_eq!(e["ship_type"], "bulk_carrier");
}
