//! The answer under uncertainty (MODEL.md §7.4): `[uncertainty]` declarations validated like
//! their keys, deterministic samples, the robust objective against a brute-force grid and across
//! seeds, its P10 against the nominal optimum's on the same samples, the sample-count
//! convergence of the P10, and studies without `[uncertainty]` unchanged.

mod common;

use common::{root, sample_profile, shipped_text_with};

use airlube::design::Design;
use airlube::model::assist::AssistLaw;
use airlube::optimise::problem::DesignMap;
use airlube::optimise::robust::SampleSet;
use airlube::optimise::transient_check::{demanding_bin, transient_checks};
use airlube::optimise::{optimise, optimise_on, TIE_TOLERANCE};
use airlube::solve::quantile::quantile;
use airlube::study::{self, Objective, Study};

/// The shipped study with `edit` applied.
fn study_with(edit: &[(&str, &str)]) -> Result<Study, study::InputError> {
    study::parse(
        &shipped_text_with(edit),
        &root().join("studies/bulker60k.toml"),
    )
}

/// The shipped study's text without its `[uncertainty]` table.
fn without_uncertainty() -> String {
    let text = shipped_text_with(&[]);
    let start = text.find("\n# What the answer must hold under").unwrap();
    let end = text.find("\n# Transient scenarios").unwrap();
    format!("{}{}", &text[..start], &text[end..])
}

/// The two-variable case: the droop law alone, rating and droop gain fixed, the controller
/// gains not retuned, 16 samples; pipe diameter and bleed limit free.
fn two_variable_study() -> Study {
    let mut s = study_with(&[
        (
            "assist_rating_kw = { start = 800.0, min = 0.0, max = 1500.0 }",
            "assist_rating_kw = { start = 400.0, min = 0.0, max = 1500.0, fixed = true }",
        ),
        (
            "droop_gain_w_per_pa = { start = 10.0, min = 1.0, max = 100.0 }",
            "droop_gain_w_per_pa = { start = 10.0, min = 1.0, max = 100.0, fixed = true }",
        ),
        (
            "choices = [\"droop\", \"astatic\"]",
            "choices = [\"droop\"]",
        ),
        ("speed_kp = { min = 0.2, max = 5.0 }", ""),
        ("speed_ki_per_s = { min = 0.005, max = 0.2 }", ""),
        ("samples = 64 ", "samples = 16 "),
        ("objective = \"fuel\"", "objective = \"robust\""),
        // The bleed alone: the brute-force grid is over the bleed's two variables.
        (common::AIR_SUPPLY_LINE, ""),
    ])
    .unwrap();
    s.optimiser.seed = 42;
    s
}

/// Refusals name the uncertain input's key and what its study key accepts.
#[test]
fn declarations_are_validated_like_their_keys() {
    type Case<'a> = (&'a [(&'a str, &'a str)], &'a [&'a str]);
    let cases: [Case; 5] = [
        (
            &[("hi = 0.70\n", "hi = 1.2\n")],
            &["uncertainty.input[0].hi", "max_drag_reduction", "in [0, 1]"],
        ),
        (
            &[(
                "key = \"als_drag.max_drag_reduction\"",
                "key = \"als_drag.no_such_key\"",
            )],
            &["uncertainty.input[0].lo", "no_such_key"],
        ),
        (
            &[(
                "key = \"als_drag.max_drag_reduction\"",
                "key = \"design.d_pipe_m.max\"",
            )],
            &["uncertainty.input[0].key", "not under [study], [design]"],
        ),
        (
            &[("samples = 64 ", "samples = 5000 ")],
            &["uncertainty.samples", "an integer in [8, 4096]"],
        ),
        (
            &[("mode = 0.60\n", "mode = 0.75\n")],
            &["uncertainty.input[0].hi", "lo ≤ mode ≤ hi"],
        ),
    ];
    for (edit, want) in cases {
        let err = study_with(edit).expect_err("refused").to_string();
        for w in want {
            assert!(err.contains(w), "{edit:?}: {err}");
        }
    }
    let no_table = study::parse(
        &without_uncertainty().replacen("objective = \"fuel\"", "objective = \"robust\"", 1),
        &root().join("studies/bulker60k.toml"),
    )
    .expect_err("robust without [uncertainty]")
    .to_string();
    assert!(no_table.contains("optimiser.objective"), "{no_table}");
}

/// The samples are the same in every load (no seed enters them), lie inside their
/// distributions' ranges, and each is a study whose changed keys hold the drawn values.
#[test]
fn samples_are_deterministic_and_in_range() {
    let s = study_with(&[]).unwrap();
    let u = s
        .uncertainty
        .as_ref()
        .expect("the shipped study declares [uncertainty]");
    assert_eq!(u.samples, 64);
    assert_eq!(u.inputs.len(), 10);
    let draws = u.draws();
    let again = study_with(&[("seed = 42", "seed = 7")]).unwrap();
    assert_eq!(again.uncertainty.as_ref().unwrap().draws(), draws);
    let dr = u.inputs.iter().position(|i| i.name == "DR_max").unwrap();
    let values: Vec<f64> = draws.iter().map(|d| d[dr]).collect();
    assert!(values.iter().all(|&v| (0.45..=0.70).contains(&v)));
    // Triangular(0.45, 0.60, 0.70): mean (0.45 + 0.60 + 0.70)/3 = 0.5833…; 64 Sobol' points
    // integrate it to well within 1 % (plain Monte Carlo: sd 0.051/8 = 0.0064).
    let mean = values.iter().sum::<f64>() / 64.0;
    assert!((mean - 1.75 / 3.0).abs() < 0.003, "{mean}");
    let first = u.sample_study(&s.path, &draws[0]).unwrap();
    assert_eq!(first.plant.als_drag.dr_max, draws[0][dr]);
    assert_eq!(first.uncertainty, None);
}

/// A study without `[uncertainty]` gives bit for bit the optimum it gives with the table
/// declared (fuel objective): the declaration adds the distribution and changes nothing else.
#[test]
fn without_uncertainty_the_results_are_unchanged() {
    let with = study_with(&[]).unwrap();
    let without = study::parse(&without_uncertainty(), &with.path).unwrap();
    assert_eq!(without.uncertainty, None);
    let p = sample_profile(&with);
    let a = optimise(&with, &p, &|_| {}).unwrap();
    let b = optimise(&without, &p, &|_| {}).unwrap();
    assert!(b.uncertainty.is_none() && a.uncertainty.is_some());
    assert_eq!(a.best.design, b.best.design);
    assert_eq!(a.best.fuel_saved_t.to_bits(), b.best.fuel_saved_t.to_bits());
    assert_eq!(a.best.npv_usd.to_bits(), b.best.npv_usd.to_bits());
    assert_eq!(a.evaluations, b.evaluations);
    assert_eq!(a.best_eval, b.best_eval);
}

/// The robust optimum of the two-variable case is no worse than the best design of an 11 × 11
/// grid over pipe diameter and bleed limit that passes the same transient checks (at the
/// nominal inputs and at the sample defining its P10), and seeds 1, 2, 3 give the same design.
#[test]
fn robust_optimum_beats_a_brute_force_grid_and_ignores_the_seed() {
    let s = two_variable_study();
    let p = sample_profile(&s);
    let set = SampleSet::build(&s, &p).unwrap().unwrap();
    let o = optimise(&s, &p, &|_| {}).unwrap();
    let best = set.distribution(&o.best.design).value;
    assert!(o.best.transient.as_ref().is_some_and(|t| t.passed));
    let map = DesignMap::new(&s, AssistLaw::Droop);
    assert_eq!(map.free, vec![0, 1]);
    let mut grid: Vec<(f64, Design)> = (0..=10)
        .flat_map(|i| (0..=10).map(move |j| vec![i as f64 / 10.0, j as f64 / 10.0]))
        .map(|x| {
            let d = map.design(&x);
            (set.distribution(&d).value, d)
        })
        .collect();
    grid.sort_by(|a, b| b.0.total_cmp(&a.0));
    let passes = |d: &Design| {
        let eval = airlube::evaluate::evaluate(&s.plant, &p, d, s.optimiser.policy);
        let nominal = match demanding_bin(&eval, &p) {
            Some(bin) => transient_checks(&s, &p, d, bin),
            None => return true,
        };
        set.sample_checks(d, nominal, None).passed
    };
    let (grid_best, grid_design) = grid
        .iter()
        .find(|(_, d)| passes(d))
        .copied()
        .expect("a grid design passes");
    eprintln!(
        "robust P10 {best:.3} t/yr at {:?}; grid {grid_best:.3} at {grid_design:?}",
        o.best.design
    );
    assert!(
        best >= grid_best - TIE_TOLERANCE * grid_best.abs(),
        "optimiser {best} < grid {grid_best}"
    );
    for seed in [1, 2, 3] {
        let mut t = s.clone();
        t.optimiser.seed = seed;
        let r = optimise(&t, &p, &|_| {}).unwrap();
        assert_eq!(r.best.design, o.best.design, "seed {seed}");
        assert_eq!(
            r.best.objective(Objective::Robust),
            o.best.objective(Objective::Robust)
        );
    }
}

/// Pruning is exact: the robust search that stops a design's samples once its P10 is proven
/// not to exceed the floor the search compares it with (a compass poll's basin value, an axis
/// scan's start) gives the optimum, its evaluation and checks, every evaluated design's nominal figures
/// and transient verdicts, every search's history and evaluation count and the assessment on
/// the samples of the search that evaluates every design on every sample, bit for bit — and it
/// did prune.
#[test]
fn pruned_robust_search_gives_the_exhaustive_result() {
    let s = two_variable_study();
    pruned_equals_exhaustive(&s);
}

/// The same for the P20 of the NPV: with 16 samples h = 15 × 0.2 = 3 is whole, so the quantile
/// is an order statistic itself (the other branch of the bound).
#[test]
fn pruned_robust_search_of_an_npv_order_statistic_gives_the_exhaustive_result() {
    let mut s = two_variable_study();
    s.optimiser.quantity = Objective::NetPresentValue;
    s.optimiser.quantile = 0.2;
    pruned_equals_exhaustive(&s);
}

/// Runs the robust search of `s` pruned and exhaustive and compares them (see above).
fn pruned_equals_exhaustive(s: &Study) {
    let p = sample_profile(s);
    let set = SampleSet::build(s, &p).unwrap().unwrap();
    let fast = optimise_on(s, &p, &|_| {}, Some(set.clone())).unwrap();
    let slow = optimise_on(s, &p, &|_| {}, Some(set.exhaustive())).unwrap();
    assert_eq!(fast.best, slow.best);
    assert_eq!(fast.best_eval, slow.best_eval);
    assert_eq!(fast.searches, slow.searches);
    assert_eq!(fast.evaluations, slow.evaluations);
    assert_eq!(fast.evaluated.len(), slow.evaluated.len());
    let mut pruned = 0;
    for (f, w) in fast.evaluated.iter().zip(&slow.evaluated) {
        assert!(
            w.robust.is_some(),
            "the exhaustive search left a design unevaluated"
        );
        if f.robust.is_none() {
            pruned += 1;
            // A pruned design never becomes the incumbent, so it is never checked.
            assert!(f.transient.is_none() && w.transient.is_none());
        } else {
            assert_eq!(f.robust, w.robust);
        }
        assert_eq!(
            (
                &f.design,
                f.fuel_saved_t,
                f.npv_usd,
                &f.transient,
                &f.status
            ),
            (
                &w.design,
                w.fuel_saved_t,
                w.npv_usd,
                &w.transient,
                &w.status
            )
        );
    }
    let (fa, sa) = (fast.uncertainty.unwrap(), slow.uncertainty.unwrap());
    assert_eq!(format!("{:?}", fa.optimum), format!("{:?}", sa.optimum));
    assert_eq!(
        format!("{:?}", fa.nominal_optimum),
        format!("{:?}", sa.nominal_optimum)
    );
    eprintln!(
        "{pruned} of {} designs pruned at their floor",
        fast.evaluated.len()
    );
    assert!(pruned > 0, "no design was pruned");
}

/// The shortcut of the robust search's transient checks is exact: a design's distribution over
/// the samples does not depend on its controller gains (the steady evaluation never reads them),
/// bit for bit, and its checks at the defining sample with the distribution handed in equal
/// those that compute it (the slow path).
#[test]
fn the_checks_shortcut_gives_the_slow_paths_verdict() {
    let s = two_variable_study();
    let p = sample_profile(&s);
    let set = SampleSet::build(&s, &p).unwrap().unwrap();
    let map = DesignMap::new(&s, AssistLaw::Droop);
    let d = map.design(&[0.6, 0.4]);
    let mut retuned = d;
    retuned.gains.speed_kp *= 1.5;
    retuned.gains.valve_ki_per_s *= 0.5;
    assert_ne!(retuned.gains, d.gains);
    let (a, b) = (set.distribution(&d), set.distribution(&retuned));
    assert_eq!(a, b, "a distribution depends on the controller gains");
    let eval = airlube::evaluate::evaluate(&s.plant, &p, &retuned, s.optimiser.policy);
    let bin = demanding_bin(&eval, &p).expect("the design runs the ALS");
    let nominal = transient_checks(&s, &p, &retuned, bin);
    let slow = set.sample_checks(&retuned, nominal.clone(), None);
    let fast = set.sample_checks(&retuned, nominal, Some(&a));
    assert_eq!(format!("{slow:?}"), format!("{fast:?}"));
}

/// The P10 of the annual fuel saved of a fixed design from 64 samples lies within the band a
/// 64-sample estimate is held to: between the 256-sample distribution's quantiles at
/// 0.1 ∓ 2 √(0.1 · 0.9 / 64) = 0.025 and 0.175 — the two-sigma binomial band of the order
/// statistic for plain Monte Carlo sampling, which scrambled Sobol' points (at least as
/// accurate for these integrands) must meet.
#[test]
fn p10_from_64_samples_agrees_with_256() {
    let s64 = study_with(&[]).unwrap();
    let s256 = study_with(&[("samples = 64 ", "samples = 256 ")]).unwrap();
    let p = sample_profile(&s64);
    let design = Design {
        d_pipe_m: 0.496,
        bleed_limit: 0.1323,
        assist_rating_w: 220.2e3,
        droop_gain_w_per_pa: 7.17,
        assist_law: AssistLaw::Droop,
        ..Design::start(&s64)
    };
    let fuel = |s: &Study| -> Vec<f64> {
        let set = SampleSet::build(s, &p).unwrap().unwrap();
        set.distribution(&design)
            .outcomes
            .iter()
            .map(|o| o.fuel_saved_t)
            .collect()
    };
    let (f64s, f256) = (fuel(&s64), fuel(&s256));
    let band = 2.0 * (0.1f64 * 0.9 / 64.0).sqrt();
    let p10 = quantile(&f64s, 0.1).unwrap();
    let (lo, hi) = (
        quantile(&f256, 0.1 - band).unwrap(),
        quantile(&f256, 0.1 + band).unwrap(),
    );
    eprintln!(
        "P10 64: {p10:.2} t/yr; 256: {:.2} (band {lo:.2}–{hi:.2})",
        quantile(&f256, 0.1).unwrap()
    );
    assert!((lo..=hi).contains(&p10), "{p10} outside [{lo}, {hi}]");
}

/// `[limits] design_margin = { valve_pressure = 0.05 }` keeps a 5 % margin on the valve
/// pressure at every bin whose ALS runs: a bin that ran on less (the shipped optimum keeps
/// 0.1 % at ballast 12.5 kn) is switched off, naming the limit; without the key nothing changes.
#[test]
fn a_design_margin_is_kept_at_every_als_on_bin() {
    use airlube::plant::steady::margins::margin;
    use airlube::plant::steady::Limit;
    let text = shipped_text_with(&[]);
    let i = text.find("\n[limits]").unwrap() + 1;
    let eol = i + text[i..].find('\n').unwrap() + 1;
    let with = format!(
        "{}design_margin = {{ valve_pressure = 0.05 }}\n{}",
        &text[..eol],
        &text[eol..]
    );
    let s = study::parse(&with, &root().join("studies/bulker60k.toml")).unwrap();
    let nominal = study_with(&[]).unwrap();
    let p = sample_profile(&s);
    let design = Design {
        d_pipe_m: 0.496,
        bleed_limit: 0.1323,
        assist_rating_w: 220.2e3,
        droop_gain_w_per_pa: 7.17,
        assist_law: AssistLaw::Droop,
        ..Design::start(&s)
    };
    let eval = |s: &Study| airlube::evaluate::evaluate(&s.plant, &p, &design, s.optimiser.policy);
    let (demanding, free) = (eval(&s), eval(&nominal));
    let plant = design.apply(&s.plant).unwrap();
    let mut switched_off = 0;
    for (a, b) in demanding.bins.iter().zip(&free.bins) {
        if a.als_on {
            let Some(Ok(pt)) = &a.als else {
                panic!("an ON bin has its point")
            };
            let m = margin(pt, &plant, Limit::ValvePressure).unwrap();
            assert!(m >= 0.05, "{} {} kn: {m}", a.condition, a.speed_kn);
        }
        if b.als_on && !a.als_on {
            assert!(a.violated().contains(&Limit::ValvePressure));
            switched_off += 1;
        }
    }
    assert!(switched_off >= 1, "the 0.1 % bin leaves");
    let refused = study::parse(
        &with.replace("valve_pressure = 0.05", "valve_presure = 0.05"),
        &root().join("studies/bulker60k.toml"),
    )
    .expect_err("unknown limit")
    .to_string();
    assert!(
        refused.contains("limits.design_margin.valve_presure"),
        "{refused}"
    );
}
