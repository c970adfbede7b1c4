//! The quasi-steady profile evaluator (MODEL.md §4.4) against independent sums of steady points.

mod common;

use common::root;

use std::path::Path;

use airlube::design::Design;
use airlube::evaluate::aggregate::{per_condition, totals};
use airlube::evaluate::evaluate;
use airlube::plant::steady::{solve_pair, Mode, PointRequest};
use airlube::plant::Ship;
use airlube::profile::{self, Profile};
use airlube::study::Policy;
use airlube::study::{self, Study};
use airlube::units::kn_to_mps;

fn reference() -> (Study, Profile) {
    let s = study::load(&root().join("studies/bulker60k.toml")).unwrap();
    let p = profile::load(&root().join("profiles/bulker60k_sample.toml"), &s.plant).unwrap();
    (s, p)
}

/// The sample profile's totals equal a sum computed here from individual steady points with the
/// §4.4 policy written out (not the evaluator's code path). Both sides use the same Newton
/// tolerance, so they agree to rounding: 1e-9 relative.
#[test]
fn sample_profile_totals_equal_independent_sum() {
    let (s, p) = reference();
    let design = Design::start(&s);
    let eval = evaluate(&s.plant, &p, &design, Policy::Reference);
    let t = totals(&eval, s.fuel.carbon_factor);
    let (mut f_base, mut f_als, mut gen, mut on_hours) = (0.0, 0.0, 0.0, 0.0);
    for pc in &p.conditions {
        let ship = Ship::with_condition(&s.plant, &pc.condition).unwrap();
        for b in &pc.bins {
            let req = PointRequest {
                mode: Mode::ShipSpeed(kn_to_mps(b.speed_kn)),
                beta: design.bleed_limit,
                law: design.assist_law,
            };
            let pair = solve_pair(&ship, &req, None).unwrap();
            let sec = b.hours * 3600.0;
            f_base += sec * pair.baseline.G_f;
            let on = pair.point.feasible && pair.point.net_saving > 0.0;
            if on {
                f_als += sec * pair.point.FOC_total;
                gen += sec * pair.point.G_gen;
                on_hours += b.hours;
            } else {
                f_als += sec * pair.baseline.G_f;
            }
        }
    }
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    assert!(
        rel(t.fuel_base_t, f_base / 1e3) < 1e-9,
        "{} vs {}",
        t.fuel_base_t,
        f_base / 1e3
    );
    assert!(rel(t.fuel_als_t, f_als / 1e3) < 1e-9);
    assert!(rel(t.genset_fuel_t, gen / 1e3) < 1e-9);
    assert_eq!(t.als_on_hours, on_hours);
    assert_eq!(t.total_hours, 5350.0);
    assert!(rel(t.net_saving, 1.0 - f_als / f_base) < 1e-9);
    assert!(rel(t.co2_saved_t, (f_base - f_als) / 1e3 * s.fuel.carbon_factor) < 1e-9);
    // The ship saves fuel with the reference design where the ALS can run.
    assert!(t.net_saving > 0.0 && t.als_on_hours > 0.0, "{t:?}");
}

/// Hour weighting and units on a two-bin hand example: F = Σ h · 3600 s/h · G_f [kg/s] / 1000.
#[test]
fn two_bin_hand_example() {
    let (s, _) = reference();
    let text = "[profile]\nname = \"two\"\n\n[[condition]]\nname = \"laden\"\nspeed_kn = [11.0, 13.0]\nhours = [1000.0, 10.0]\n";
    let p = profile::parse(text, Path::new("two.toml"), &s.plant).unwrap();
    let design = Design {
        bleed_limit: 0.0,
        ..Design::start(&s)
    };
    let eval = evaluate(&s.plant, &p, &design, Policy::Reference);
    let g: Vec<f64> = eval
        .bins
        .iter()
        .map(|b| b.baseline.as_ref().unwrap().G_f)
        .collect();
    let t = totals(&eval, s.fuel.carbon_factor);
    let hand = (1000.0 * 3600.0 * g[0] + 10.0 * 3600.0 * g[1]) / 1000.0;
    assert!((t.fuel_base_t - hand).abs() < 1e-9 * hand);
    // No bleed: the ALS never runs and nothing is saved.
    assert_eq!(t.fuel_als_t, t.fuel_base_t);
    assert_eq!(t.als_on_hours, 0.0);
    assert_eq!(t.net_saving, 0.0);
    // 13 kn laden is the reference point: 0.244682 kg/s (MODEL.md §5.7) → 10 h = 8.8086 t.
    assert!((10.0 * 3600.0 * g[1] / 1000.0 - 8.808552).abs() < 1e-4);
}

/// At equal speed the ballast ship saves more: the hydrostatic back pressure at 7 m is lower than
/// at 13 m, so the same bleed costs the engine less, and more of the (smaller) wetted surface is
/// covered.
#[test]
fn ballast_saves_more_than_laden() {
    let (s, p) = reference();
    let eval = evaluate(&s.plant, &p, &Design::start(&s), Policy::Reference);
    for speed in [10.0, 11.0, 12.0, 13.0, 14.0] {
        let find = |c: &str| {
            eval.bins
                .iter()
                .find(|b| b.condition == c && b.speed_kn == speed)
                .and_then(|b| b.als_saving())
                .unwrap()
        };
        assert!(find("ballast") > find("laden"), "{speed} kn");
    }
    let per = per_condition(&eval, s.fuel.carbon_factor);
    assert_eq!(per.len(), 2);
    assert!(per.iter().map(|(_, t)| t.total_hours).sum::<f64>() == 5350.0);
}

/// Results are bit-identical whatever the thread count.
#[test]
fn deterministic_across_thread_counts() {
    let (s, p) = reference();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| evaluate(&s.plant, &p, &Design::start(&s), Policy::BestBleed))
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b);
}
