//! The plant optimiser: bounds, fixed variables, transient constraints and determinism.

mod common;

use common::{bleed_only, root};

use std::path::Path;

use airlube::optimise::{optimise, Outcome};
use airlube::profile;
use airlube::study::{self, Study};

/// The shipped study with a small search budget (the tests are about properties, not optima),
/// and `edit` applied to its text.
fn study_with(edit: &[(&str, &str)]) -> Study {
    let path = root().join("studies/bulker60k.toml");
    // Bleed only: the properties below are those of the bleed's variables.
    let mut text = bleed_only(&std::fs::read_to_string(&path).unwrap());
    let mut edits: Vec<(&str, &str)> = vec![
        ("particles = 12 ", "particles = 6 "),
        ("iterations = 12 ", "iterations = 3 "),
        (
            "nelder_mead_iterations = 60 ",
            "nelder_mead_iterations = 15 ",
        ),
        ("surrogate_iterations = 15 ", "surrogate_iterations = 3 "),
    ];
    edits.extend_from_slice(edit);
    for (from, to) in edits {
        assert!(text.contains(from), "study text lacks {from:?}");
        text = text.replacen(from, to, 1);
    }
    study::parse(&text, &path).unwrap()
}

fn run(s: &Study) -> Outcome {
    let p = profile::load(&root().join("profiles/bulker60k_sample.toml"), &s.plant).unwrap();
    optimise(s, &p, &|_| {}).unwrap()
}

/// Every evaluated design lies inside the bounds, a fixed variable never moves, and the optimum
/// is the best of the designs whose transient checks passed.
#[test]
fn respects_bounds_fixed_variables_and_transient_limits() {
    let s = study_with(&[(
        "bleed_limit = { start = 0.20, min = 0.0, max = 0.30 }",
        "bleed_limit = { start = 0.15, min = 0.0, max = 0.30, fixed = true }",
    )]);
    let o = run(&s);
    let d = &s.design;
    for k in &o.evaluated {
        let x = &k.design;
        assert!(x.d_pipe_m >= d.d_pipe.min && x.d_pipe_m <= d.d_pipe.max);
        assert_eq!(x.bleed_limit, 0.15);
        assert!(
            x.assist_rating_w >= d.assist_rating.min && x.assist_rating_w <= d.assist_rating.max
        );
        assert!(
            x.droop_gain_w_per_pa >= d.droop_gain.min && x.droop_gain_w_per_pa <= d.droop_gain.max
        );
    }
    let best = &o.best;
    assert_eq!(best.design.bleed_limit, 0.15);
    let checks = best
        .transient
        .as_ref()
        .expect("the optimum was checked in transients");
    assert!(checks.passed, "{:?}", checks.violated);
    // No design that passed its transient checks saves more than the optimum.
    for k in &o.evaluated {
        if k.transient.as_ref().is_some_and(|t| t.passed) {
            assert!(k.fuel_saved_t <= best.fuel_saved_t, "{k:?}");
        }
    }
}

/// With an assist rating too small to hold the scavenge pressure (150 kW) and a transient dip
/// limit (0.15 bar) tighter than the steady deficit limit (0.4 bar), designs the steady policy
/// accepts break the transient limit at switch-on — and none of them is reported as optimal.
#[test]
fn transient_failure_is_never_the_optimum() {
    let s = study_with(&[
        (
            "assist_rating_kw = { start = 800.0, min = 0.0, max = 1500.0 }",
            "assist_rating_kw = { start = 150.0, min = 0.0, max = 150.0 }",
        ),
        (
            "max_scavenge_dip_transient_pa = 50000.0",
            "max_scavenge_dip_transient_pa = 15000.0",
        ),
        (
            "assist_law = { start = \"droop\", choices = [\"droop\", \"astatic\"] }",
            "assist_law = { start = \"droop\", choices = [\"droop\"] }",
        ),
    ]);
    let o = run(&s);
    let failed: Vec<_> = o
        .evaluated
        .iter()
        .filter(|k| k.transient.as_ref().is_some_and(|t| !t.passed))
        .collect();
    assert!(
        !failed.is_empty(),
        "the small rating should break a transient limit somewhere"
    );
    let best = &o.best;
    assert!(best.transient.as_ref().is_none_or(|t| t.passed));
    assert!(!failed.iter().any(|k| k.design == best.design));
    assert!(best.design.assist_rating_w <= 150e3);
    let dip_failures = failed
        .iter()
        .filter(|k| k.status.to_string().contains("scavenge_dip"))
        .count();
    assert!(dip_failures > 0, "expected scavenge-dip failures");
}

/// Same seed → identical optimum and evaluated-design table at 1 and 2 threads.
#[test]
fn deterministic_across_thread_counts() {
    let s = study_with(&[]);
    let p = profile::load(
        Path::new(&root().join("profiles/bulker60k_sample.toml")),
        &s.plant,
    )
    .unwrap();
    let at = |n: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap();
        pool.install(|| optimise(&s, &p, &|_| {}).unwrap())
    };
    let (a, b) = (at(1), at(2));
    assert_eq!(a.best, b.best);
    assert_eq!(a.evaluated, b.evaluated);
    assert_eq!(a.bound_active, b.bound_active);
}
