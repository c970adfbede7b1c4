//! Robustness of the plant optimiser's search: the same optimum whatever the seed, no worse than
//! a brute-force grid on a small case, and the capital tie-break. The 20-seed spread study is an
//! ignored test (`cargo test --release --test optimise_robust -- --ignored --nocapture`).

mod common;

use common::{sample_profile, shipped_study_with};

use airlube::optimise::problem::{DesignMap, PlantObjective};
use airlube::optimise::transient_check;
use airlube::optimise::{optimise, Outcome, TIE_TOLERANCE};
use airlube::profile::Profile;
use airlube::study::Study;
use rayon::prelude::*;

fn run_seed(s: &Study, p: &Profile, seed: u64) -> Outcome {
    let mut s = s.clone();
    s.optimiser.seed = seed;
    optimise(&s, p, &|_| {}).unwrap()
}

/// The default seed and seeds 1, 2, 3 give the same optimum (within 0.01 percentage points of
/// net saving).
#[test]
fn seed_independent_optimum() {
    let s = shipped_study_with(&[]);
    let p = sample_profile(&s);
    let runs: Vec<Outcome> = [s.optimiser.seed, 1, 2, 3]
        .iter()
        .map(|&seed| run_seed(&s, &p, seed))
        .collect();
    for o in &runs {
        let b = &o.best;
        eprintln!(
            "{:.4} % ({:.2} t/yr), {:?}, {} evaluations, {:.1} s",
            100.0 * b.net_saving,
            b.fuel_saved_t,
            b.design,
            o.evaluations,
            o.wall_s
        );
        assert!(
            (b.net_saving - runs[0].best.net_saving).abs() <= 1e-4,
            "{} vs {}",
            b.net_saving,
            runs[0].best.net_saving
        );
        assert!(b.transient.as_ref().is_some_and(|t| t.passed));
    }
}

/// At least 1.93 % on the shipped study, and no worse than the steady saving — an upper bound of
/// what it can achieve with transients checked — of the best design the former particle swarm
/// found over 20 seeds (seed 19: droop, d_p 0.50 m, β_lim 0.0425, 681 kW, K_d 1.01 W/Pa).
#[test]
fn reaches_the_best_known_optimum() {
    let s = shipped_study_with(&[]);
    let p = sample_profile(&s);
    let o = run_seed(&s, &p, s.optimiser.seed);
    let seed19 = airlube::design::Design {
        d_pipe_m: 0.50,
        bleed_limit: 0.0425,
        assist_rating_w: 681e3,
        droop_gain_w_per_pa: 1.01,
        assist_law: airlube::model::assist::AssistLaw::Droop,
        ..airlube::design::Design::start(&s)
    };
    let obj = PlantObjective::new(
        &s,
        &p,
        DesignMap::new(&s, airlube::model::assist::AssistLaw::Droop),
    );
    let (k, _) = obj.steady_kpis(&seed19);
    eprintln!(
        "optimum {:.4} %, seed-19 design {:.4} % (steady)",
        100.0 * o.best.net_saving,
        100.0 * k.net_saving
    );
    assert!(
        o.best.net_saving >= 0.0193,
        "{:.4} %",
        100.0 * o.best.net_saving
    );
    assert!(o.best.net_saving >= k.net_saving);
}

/// Brute force on a small case: droop law, pipe and rating fixed, bleed limit and droop gain
/// free. A full 13 × 13 grid of the two; the best grid design that passes its transient checks
/// is no better than the search's optimum.
#[test]
fn search_matches_or_beats_a_full_grid() {
    let s = shipped_study_with(&[
        (
            "d_pipe_m = { start = 0.30, min = 0.15, max = 0.50 }",
            "d_pipe_m = { start = 0.30, min = 0.15, max = 0.50, fixed = true }",
        ),
        (
            "assist_rating_kw = { start = 800.0, min = 0.0, max = 1500.0 }",
            "assist_rating_kw = { start = 800.0, min = 0.0, max = 1500.0, fixed = true }",
        ),
        (
            "assist_law = { start = \"droop\", choices = [\"droop\", \"astatic\"] }",
            "assist_law = { start = \"droop\", choices = [\"droop\"] }",
        ),
    ]);
    let p = sample_profile(&s);
    let o = optimise(&s, &p, &|_| {}).unwrap();
    let map = DesignMap::new(&s, airlube::model::assist::AssistLaw::Droop);
    assert_eq!(map.free, vec![1, 3]);
    let obj = PlantObjective::new(&s, &p, map.clone());
    let n = 13;
    let cells: Vec<Vec<f64>> = (0..n)
        .flat_map(|i| (0..n).map(move |j| vec![i as f64 / 12.0, j as f64 / 12.0]))
        .collect();
    let mut grid: Vec<(f64, airlube::design::Design)> = cells
        .par_iter()
        .map(|x| {
            let d = map.design(x);
            (obj.steady_kpis(&d).0.fuel_saved_t, d)
        })
        .collect();
    grid.sort_by(|a, b| b.0.total_cmp(&a.0));
    // The best grid design that passes its transient checks.
    let best_grid = grid
        .iter()
        .find(|(_, d)| {
            let (_, eval) = obj.steady_kpis(d);
            transient_check::demanding_bin(&eval, &p)
                .is_none_or(|bin| transient_check::transient_checks(&s, &p, d, bin).passed)
        })
        .expect("a grid design passes");
    eprintln!(
        "grid best {:.3} t/yr at {:?}; search {:.3} t/yr at {:?} ({} evaluations)",
        best_grid.0, best_grid.1, o.best.fuel_saved_t, o.best.design, o.evaluations
    );
    assert!(o.best.fuel_saved_t >= best_grid.0 * (1.0 - 1e-9));
}

/// Among the evaluated designs that passed their transient checks with a saving within the
/// tie tolerance of the optimum, none is cheaper than the reported one; and the reported
/// rating is no larger than the assist power it needs (to rounding) unless a transient check
/// demanded more.
#[test]
fn reported_design_is_the_cheapest_of_equal_saving() {
    let s = shipped_study_with(&[]);
    let p = sample_profile(&s);
    let o = optimise(&s, &p, &|_| {}).unwrap();
    let b = &o.best;
    let max_passed = o
        .evaluated
        .iter()
        .filter(|k| k.transient.as_ref().is_some_and(|t| t.passed))
        .map(|k| k.fuel_saved_t)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(b.fuel_saved_t >= max_passed * (1.0 - TIE_TOLERANCE) - 1e-9);
    for k in &o.evaluated {
        let passed = k.transient.as_ref().is_some_and(|t| t.passed);
        if passed && k.fuel_saved_t >= max_passed * (1.0 - TIE_TOLERANCE) {
            assert!(k.capital_usd >= b.capital_usd, "{k:?} cheaper than {b:?}");
        }
    }
    let need = airlube::optimise::assist_power_needed(&o.best_eval);
    eprintln!(
        "rating {:.1} kW, needed {:.1} kW, pipe {:.4} m",
        b.design.assist_rating_w / 1e3,
        need / 1e3,
        b.design.d_pipe_m
    );
    assert!(b.design.assist_rating_w >= need - 1e-3);
}

/// The 20-seed study: prints the spread of the optimum over seeds 1..=20 (and the default).
#[test]
#[ignore = "20 whole optimisations; run with --ignored --nocapture"]
fn seed_spread_study() {
    let s = shipped_study_with(&[]);
    let p = sample_profile(&s);
    let mut savings = Vec::new();
    for seed in (1..=20).chain([s.optimiser.seed]) {
        let o = run_seed(&s, &p, seed);
        let b = &o.best;
        println!(
            "seed {seed:>3}: {:.4} % {:.2} t/yr  d_p {:.4} m  β_lim {:.5}  W_as {:.1} kW  K_d {:.2} W/Pa  {}  ({} evaluations, {:.1} s)",
            100.0 * b.net_saving,
            b.fuel_saved_t,
            b.design.d_pipe_m,
            b.design.bleed_limit,
            b.design.assist_rating_w / 1e3,
            b.design.droop_gain_w_per_pa,
            b.design.assist_law.name(),
            o.evaluations,
            o.wall_s
        );
        savings.push(b.net_saving);
    }
    let lo = savings.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = savings.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    println!(
        "spread over {} seeds: {:.4} % – {:.4} % ({:.4} pp)",
        savings.len(),
        100.0 * lo,
        100.0 * hi,
        100.0 * (hi - lo)
    );
    assert!(hi - lo <= 1e-4);
}
