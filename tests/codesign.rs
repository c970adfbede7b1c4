//! Control co-design (the ship-speed and valve PI gains as design variables): the study keys and
//! their bounds, the candidate gain sets, and that retuning can only widen what passes.

mod common;

use common::{bleed_only, root};

use airlube::design::Design;
use airlube::optimise::gains::GainTuner;
use airlube::optimise::optimise;
use airlube::optimise::problem::{DesignMap, PlantObjective};
use airlube::optimise::transient_check::{demanding_bin, transient_checks};
use airlube::optimise::transient_check::{RunError, TransientFailure};
use airlube::params::gains::GAINS;
use airlube::profile::{self, Profile};
use airlube::study::{self, Study};

/// The shipped study, bleed only: co-design is a property of the bleed's assist loop (the
/// README's 220 kW against 263 kW is the bleed's optimum).
fn text() -> String {
    bleed_only(&std::fs::read_to_string(root().join("studies/bulker60k.toml")).unwrap())
}

fn parse(text: &str) -> Result<Study, study::InputError> {
    study::parse(text, &root().join("studies/bulker60k.toml"))
}

fn sample(s: &Study) -> Profile {
    profile::load(&root().join("profiles/bulker60k_sample.toml"), &s.plant).unwrap()
}

const SPEED_KI: &str = "speed_ki_per_s = { min = 0.005, max = 0.2 }";

#[test]
fn the_shipped_study_frees_the_speed_loop_gains_around_its_controllers() {
    let s = parse(&text()).unwrap();
    let g = s.design.gains;
    let kp = g[0].expect("speed_kp free");
    let ki = g[1].expect("speed_ki_per_s free");
    assert_eq!((kp.start, kp.min, kp.max), (1.0, 0.2, 5.0));
    assert_eq!((ki.start, ki.min, ki.max), (0.02, 0.005, 0.2));
    assert!(g[2].is_none() && g[3].is_none(), "valve gains stay fixed");
    assert_eq!(
        GAINS.map(|v| v.key),
        ["speed_kp", "speed_ki_per_s", "valve_kp", "valve_ki_per_s"]
    );
}

#[test]
fn gain_bounds_are_refused_with_the_reason() {
    for (bounds, needle) in [
        // The [controllers] value 0.02 must lie inside: it is the search's start.
        (
            "speed_ki_per_s = { min = 0.03, max = 0.2 }",
            "within its [design] bounds",
        ),
        // A loop without gain is no loop, and the search is logarithmic.
        (
            "speed_ki_per_s = { min = 0.0, max = 0.2 }",
            "lower bound of the ship-speed integral gain",
        ),
        // More than four decades.
        (
            "speed_ki_per_s = { min = 0.0001, max = 2.0 }",
            "four decades",
        ),
        // Upper below lower.
        (
            "speed_ki_per_s = { min = 0.01, max = 0.005 }",
            "not below min",
        ),
        // Unknown key inside the table.
        (
            "speed_ki_per_s = { min = 0.005, max = 0.2, start = 0.02 }",
            "start",
        ),
    ] {
        let t = text().replacen(SPEED_KI, bounds, 1);
        let e = parse(&t).expect_err(bounds).to_string();
        assert!(e.contains("speed_ki_per_s"), "{bounds}: {e}");
        assert!(e.contains(needle), "{bounds}: {e}");
    }
}

/// The candidate set: the study's gains first, then Halton points on the log box of the free
/// gains. With K_pV ∈ [0.2, 5] (base 2) and K_iV ∈ [0.005, 0.2] (base 3), point 1 is
/// (1/2, 1/3): K_pV = 0.2·25^(1/2) = 1.0, K_iV = 0.005·40^(1/3) = 0.017099759; point 2 is
/// (1/4, 2/3): K_pV = 0.2·25^(1/4) = 0.44721360, K_iV = 0.005·40^(2/3) = 0.058480355.
#[test]
fn candidate_gains_are_log_halton_points_after_the_studys_own() {
    let s = parse(&text()).unwrap();
    let tuner = GainTuner::new(&s);
    assert!(tuner.is_active());
    assert_eq!(tuner.len(), 1 + s.optimiser.gain_candidates);
    let fixed = {
        let mut f = s.clone();
        f.design.gains = [None; 4];
        GainTuner::new(&f)
    };
    assert!(!fixed.is_active());
    assert_eq!(fixed.len(), 1);
    let seen = std::sync::Mutex::new(Vec::new());
    let start = Design::start(&s);
    // A check that fails every candidate records the order they were tried in.
    let (d, c) = tuner.first_passing(&start, |d| {
        seen.lock().unwrap().push(d.gains);
        airlube::optimise::transient_check::TransientChecks {
            condition: String::new(),
            speed_kn: 0.0,
            runs: Vec::new(),
            run_bins: Vec::new(),
            passed: false,
            violated: vec![TransientFailure::Stopped(RunError::UnknownCondition(
                "test".into(),
            ))],
        }
    });
    assert_eq!(
        d.gains, start.gains,
        "no pass: the study's gains are reported"
    );
    assert!(!c.passed);
    let seen = seen.into_inner().unwrap();
    assert_eq!(seen.len(), tuner.len());
    // Candidates are tried two at a time in parallel: the study's gains in the first pair.
    assert!(seen[..2].contains(&start.gains));
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b;
    let has = |kp: f64, ki: f64| {
        seen.iter()
            .any(|g| close(g.speed_kp, kp) && close(g.speed_ki_per_s, ki))
    };
    assert!(
        has(1.0, 0.017099759) && has(0.44721360, 0.058480355),
        "{seen:?}"
    );
    for g in &seen {
        assert!((0.2..=5.0).contains(&g.speed_kp) && (0.005..=0.2).contains(&g.speed_ki_per_s));
        assert_eq!((g.valve_kp, g.valve_ki_per_s), (1.0, 1.0));
    }
}

/// The start design fails the switch-off settling limit in mode V with the study's speed loop
/// (K_iV = 0.02 1/s); the canonical retuned gains pass every limit, and they are the passing
/// candidate with the largest worst relative margin.
#[test]
fn retuning_the_speed_loop_recovers_the_start_design() {
    let s = parse(&text()).unwrap();
    let p = sample(&s);
    let start = Design::start(&s);
    let obj = PlantObjective::new(&s, &p, DesignMap::new(&s, start.assist_law));
    let (_, eval) = obj.steady_kpis(&start);
    let bin = demanding_bin(&eval, &p).expect("the ALS runs");
    let with_study = transient_checks(&s, &p, &start, bin);
    assert!(!with_study.passed);
    assert!(
        with_study.violated.iter().any(
            |v| matches!(v, TransientFailure::Limit { limit, .. } if limit == "settling_time")
        ),
        "{:?}",
        with_study.violated
    );
    let tuner = GainTuner::new(&s);
    let (tuned, checks) = tuner.best(&start, |d| transient_checks(&s, &p, d, bin));
    eprintln!("retuned gains {:?}: {:?}", tuned.gains, checks.violated);
    assert!(checks.passed, "{:?}", checks.violated);
    assert_ne!(tuned.gains, start.gains);
    let m = airlube::optimise::gains::worst_margin(&checks);
    assert!(m >= 0.0);
}

/// Retuning only widens the set of designs that pass: the co-design optimum saves at least as
/// much as the optimum with the study's gains, and costs no more for that saving.
#[test]
fn codesign_is_never_worse_than_fixed_gains() {
    let s = parse(&text()).unwrap();
    let p = sample(&s);
    let mut fixed = s.clone();
    fixed.design.gains = [None; 4];
    let with = optimise(&s, &p, &|_| {}).unwrap();
    let without = optimise(&fixed, &p, &|_| {}).unwrap();
    eprintln!(
        "co-design {:.4} % {:.0} USD {:?}; fixed gains {:.4} % {:.0} USD",
        100.0 * with.best.net_saving,
        with.best.capital_usd,
        with.best.design.gains,
        100.0 * without.best.net_saving,
        without.best.capital_usd
    );
    assert!(with.best.fuel_saved_t >= without.best.fuel_saved_t * (1.0 - 5e-4));
    // The README: "the same 100.0 t/yr be had with a 220 kW instead of a 263 kW assist motor".
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let sentence = format!(
        "the same {:.1} t/yr be had with a\n{:.0} kW instead of a {:.0} kW assist motor",
        with.best.fuel_saved_t,
        with.best.design.assist_rating_w / 1e3,
        without.best.design.assist_rating_w / 1e3
    );
    assert!(readme.contains(&sentence), "README lacks {sentence:?}");
    assert_eq!(
        format!("{:.1}", without.best.fuel_saved_t),
        format!("{:.1}", with.best.fuel_saved_t)
    );
    assert!(without.best.design.gains == Design::start(&s).gains);
    assert!(with.best.transient.as_ref().is_some_and(|t| t.passed));
}
