//! Plausibility checks on every study (MODEL.md §4.6): BMEP ≤ IMEP − FMEP at MCR, the MCR point
//! on every condition's calm-water propeller curve within the light-running margin, and J inside
//! the B-series validity at every speed of every condition's regression.

use std::path::{Path, PathBuf};

use airlube::plant::Ship;
use airlube::study::{self, plausibility, InputError};

fn manifest(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn shipped_text() -> String {
    std::fs::read_to_string(manifest("studies/bulker60k.toml")).unwrap()
}

/// The shipped study with `from` replaced by `to` (which must occur), refused.
fn refused(from: &str, to: &str) -> InputError {
    let text = shipped_text();
    assert!(text.contains(from), "{from} not in the shipped study");
    study::parse(&text.replacen(from, to, 1), Path::new("studies/bad.toml")).expect_err("refused")
}

/// MODEL.md §5.7 MCR check (laden, mode N, n = n_MCR, β = 0): V = 14.2672 kn and
/// P_B = 6864.80 kW. The propeller curve of the check is the same hull–propeller balance without
/// the engine, so it must give the same point (tolerance 1e-5, as §5.7 states).
#[test]
fn the_propeller_curve_at_mcr_speed_is_the_reference_mcr_point() {
    let s = study::load(&manifest("studies/bulker60k.toml")).unwrap();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let p = plausibility::at_rpm(&ship, s.plant.engine.n_mcr).unwrap();
    let p_b = p.p_d / s.plant.propeller.eta_s;
    assert!((p_b / 6864.80e3 - 1.0).abs() < 1e-5, "P_B = {p_b}");
    let kn = airlube::units::mps_to_kn(p.speed);
    assert!((kn / 14.2672 - 1.0).abs() < 1e-5, "V = {kn} kn");
    // P_B is 100.36 % of MCR at n_MCR: by the propeller law P ∝ n³ the MCR power is absorbed
    // at n_MCR/1.0036^(1/3) = 0.99880 n_MCR, inside the 1 % heavy-running tolerance.
    let n_star = plausibility::mcr_propeller_speed(&ship).unwrap() / s.plant.engine.n_mcr;
    assert!((n_star - 0.99880).abs() < 2e-4, "n*/n_MCR = {n_star}");
}

/// The case: only `mcr_power_kw` changed to 8,500 was accepted although BMEP_MCR
/// (20.61 bar) then exceeds IMEP_MCR − FMEP(MCR) = 17.9 − 1.3 = 16.6 bar. By hand the largest
/// accepted rating is 16.6e5 Pa × V_c z_c n_MCR = 16.6e5 × 0.3926991 × 6 × 1.75 = 6844.7 kW.
#[test]
fn an_mcr_power_beyond_imep_minus_fmep_is_refused() {
    let e = refused("mcr_power_kw = 6840.0", "mcr_power_kw = 8500.0");
    let msg = e.to_string();
    assert_eq!(e.key.as_deref(), Some("engine.mcr_power_kw"), "{msg}");
    assert_eq!(e.value.as_deref(), Some("8500.0"), "{msg}");
    assert!(msg.contains("at most 6844.7 kW"), "{msg}");
    assert!(
        msg.contains("16.6 bar") && msg.contains("20.61 bar"),
        "{msg}"
    );
    // 6844 kW is just accepted.
    let text = shipped_text().replacen("mcr_power_kw = 6840.0", "mcr_power_kw = 6844.0", 1);
    study::parse(&text, Path::new("x.toml")).expect("6844 kW accepted");
}

/// A pitch ratio of 0.8 makes the propeller absorb P_MCR below n_MCR in both conditions (ballast,
/// checked first, at 94 %): heavy running, refused at the pitch ratio.
#[test]
fn a_heavy_propeller_is_refused() {
    let e = refused("pitch_ratio = 0.711", "pitch_ratio = 0.8");
    let msg = e.to_string();
    assert_eq!(e.key.as_deref(), Some("propeller.pitch_ratio"), "{msg}");
    assert!(
        msg.contains("heavy running") && msg.contains("\"ballast\""),
        "{msg}"
    );
}

/// A pitch ratio of 0.55 makes it absorb P_MCR far above n_MCR: refused as too light.
#[test]
fn a_far_too_light_propeller_is_refused() {
    let e = refused("pitch_ratio = 0.711", "pitch_ratio = 0.55");
    let msg = e.to_string();
    assert_eq!(e.key.as_deref(), Some("propeller.pitch_ratio"), "{msg}");
    assert!(msg.contains("too light"), "{msg}");
}

/// The self-propulsion points of 5–16 kn have J = 0.420–0.435 laden (MODEL.md §5.7: 0.434053 at
/// 13 kn) and 0.444–0.458 in ballast: a B-series validity limit of 0.43 is broken, first in
/// ballast (checked first) at 5 kn, and refused.
#[test]
fn an_advance_ratio_beyond_the_b_series_validity_is_refused() {
    let s = study::load(&manifest("studies/bulker60k.toml")).unwrap();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let j13 = plausibility::at_speed(&ship, airlube::units::kn_to_mps(13.0))
        .unwrap()
        .j;
    assert!((j13 / 0.434053 - 1.0).abs() < 1e-5, "J(13 kn) = {j13}");
    let e = refused("max_advance_ratio = 0.75", "max_advance_ratio = 0.43");
    let msg = e.to_string();
    assert_eq!(e.key.as_deref(), Some("limits.max_advance_ratio"), "{msg}");
    assert!(
        msg.contains("\"ballast\"") && msg.contains("at 5 kn J = 0.44"),
        "{msg}"
    );
}

/// Every shipped study passes the checks.
#[test]
fn shipped_studies_are_plausible() {
    for rel in [
        "studies/bulker60k.toml",
        "studies/examples/holtrop_mennen_1982.toml",
    ] {
        study::load(&manifest(rel)).unwrap_or_else(|e| panic!("{e}"));
    }
}
