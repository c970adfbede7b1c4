//! Reliability of the model over its envelope: random ALS designs across the study's design bounds
//! and 10 % beyond them, at every bin of the sample profile, in both control modes.
//!
//! Every steady point is either solved — every number of the serialised point finite (`u_v` may be
//! null: no opening passes the flow), `feasible` exactly when nothing is violated, every violated
//! name a §4.3 constraint, `status` "converged" or "outside validity …" — or refused with a
//! non-empty reason. Never a panic, never a NaN. The same for the profile evaluator's totals and
//! for switch-on transients of random designs (key figures finite, or an integrator error that
//! names the time it stopped at).
//!
//! `AIRLUBE_ENVELOPE_DESIGNS` (default 8) sets the number of designs of the steady sweep and
//! `AIRLUBE_ENVELOPE_TRANSIENTS` (default 6) the number of transient runs.

mod common;

use common::{assert_finite_json, env_count, Rng};
use std::path::{Path, PathBuf};

use airlube::design::Design;
use airlube::evaluate::aggregate::totals;
use airlube::evaluate::evaluate;
use airlube::model::assist::AssistLaw;
use airlube::model::control::ControlMode;
use airlube::params::air::{ASSIST_RATING_KW, DROOP_GAIN_W_PER_PA, PIPE_DIAMETER_M};
use airlube::params::control::BLEED_LIMIT;
use airlube::params::spec::KeySpec;
use airlube::params::Plant;
use airlube::plant::steady::{solve_pair, Limit, Mode, PointRequest, SteadyError, SteadyPoint};
use airlube::plant::Ship;
use airlube::profile::Profile;
use airlube::study::Policy;
use airlube::study::{DesignVar, Study};
use airlube::transient::{run, ScenarioSpec, TransientError};
use airlube::units::kn_to_mps;

const SEED: u64 = 0xE0E1_0BE5_0000_0001;

fn manifest(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn reference() -> (Study, Profile) {
    let study = airlube::study::load(&manifest("studies/bulker60k.toml")).expect("study loads");
    let prof = airlube::profile::load(&manifest("profiles/bulker60k_sample.toml"), &study.plant)
        .expect("profile loads");
    (study, prof)
}

/// The range of a design variable widened by 10 % of its span on each side.
fn widened(v: &DesignVar) -> (f64, f64) {
    let span = v.max - v.min;
    (v.min - 0.1 * span, v.max + 0.1 * span)
}

/// Where a design variable is drawn from.
#[derive(Clone, Copy)]
enum Draw {
    Low,
    High,
    Random,
}

/// A design across and beyond the bounds. The low corner lies 10 % below every bound, which
/// takes the rating below 0, out of its physical domain: `Design::apply` must refuse it with the
/// variable's key and domain ([`plant_or_refusal`]), never compute with it. The high corner and
/// the random designs lie up to 10 % beyond the bounds but inside each variable's domain
/// (`params`' declarations), where the model must cope without a panic; the bleed limit also
/// stays ≥ 0 there.
fn design(study: &Study, rng: &mut Rng, draw: Draw, law: AssistLaw) -> Design {
    let d = &study.design;
    let mut x = |v: &DesignVar, domain: &KeySpec| {
        let (lo, hi) = widened(v);
        let (dlo, dhi) = domain.si_range();
        match draw {
            Draw::Low => lo,
            Draw::High => hi.clamp(dlo, dhi),
            Draw::Random => rng.uniform(lo, hi).clamp(dlo, dhi),
        }
    };
    Design {
        d_pipe_m: x(&d.d_pipe, &PIPE_DIAMETER_M),
        bleed_limit: x(&d.bleed_limit, &BLEED_LIMIT).max(0.0),
        assist_rating_w: x(&d.assist_rating, &ASSIST_RATING_KW),
        droop_gain_w_per_pa: x(&d.droop_gain, &DROOP_GAIN_W_PER_PA),
        assist_law: law,
        ..Design::start(study)
    }
}

/// The designs of a sweep: the low corner (10 % below every bound), the high corner (10 % above),
/// then random designs; laws alternate between droop and astatic.
fn designs(study: &Study, n: usize, seed: u64) -> Vec<Design> {
    let mut rng = Rng::new(seed);
    let laws = [AssistLaw::Droop, AssistLaw::Astatic];
    (0..n)
        .map(|i| {
            let draw = match i {
                0 => Draw::Low,
                1 => Draw::High,
                _ => Draw::Random,
            };
            design(study, &mut rng, draw, laws[(i / 2 + i) % 2])
        })
        .collect()
}

/// The plant of `d`, or `None` when `Design::apply` refuses it; a refusal must name the design
/// variable that left its domain and the domain.
fn plant_or_refusal(study: &Study, d: &Design, what: &str) -> Option<Plant> {
    match d.apply(&study.plant) {
        Ok(p) => Some(p),
        Err(e) => {
            assert!(
                e.key.starts_with("design.") && e.to_string().contains(": allowed: in ["),
                "{what}: {e}"
            );
            eprintln!("{what}: refused: {e}");
            None
        }
    }
}

/// The checks on one solved steady point.
fn check_point(p: &SteadyPoint, what: &str) {
    let v = serde_json::to_value(p).expect("a steady point serialises");
    assert!(v.is_object(), "{what}: not an object");
    assert_finite_json(&v, "", &["u_v"], what);
    if let Some(u) = p.u_v {
        assert!(u.is_finite(), "{what}: u_v {u}");
    }
    assert_eq!(
        p.feasible,
        p.violated.is_empty(),
        "{what}: feasible {} with violated {:?}",
        p.feasible,
        p.violated
    );
    // As serialised: every violated limit under a MODEL.md §4.3 name, the status one of the two.
    let json = serde_json::to_value(p).expect("a point serialises");
    let names: Vec<&str> = Limit::ALL.iter().map(|l| l.name()).collect();
    for name in json["violated"].as_array().expect("violated is a list") {
        let name = name.as_str().expect("a limit name");
        assert!(names.contains(&name), "{what}: unknown constraint {name}");
    }
    let status = json["status"].as_str().expect("status is text");
    assert!(
        status == "converged" || status.starts_with("outside validity"),
        "{what}: status {status:?}"
    );
}

fn check_error(e: &SteadyError, what: &str) {
    let reason = match e {
        SteadyError::NoBalance(r)
        | SteadyError::NotConverged(r)
        | SteadyError::Input(r)
        | SteadyError::NonFinite(r) => r.clone(),
        SteadyError::Ship(s) => s.to_string(),
        SteadyError::Parameter(p) => p.to_string(),
    };
    assert!(!reason.trim().is_empty(), "{what}: empty reason: {e:?}");
    assert!(!e.to_string().contains('\n'), "{what}: reason not one line");
}

#[derive(Default, Debug)]
struct Tally {
    ok: usize,
    feasible: usize,
    outside_validity: usize,
    err: usize,
    /// Failures by kind (the reason up to its first colon or digit).
    reasons: std::collections::BTreeMap<String, usize>,
}

impl Tally {
    fn add(&mut self, r: &Result<airlube::plant::steady::PointPair, SteadyError>) {
        match r {
            Ok(pair) => {
                self.ok += 1;
                self.feasible += pair.point.feasible as usize;
                self.outside_validity += (pair.point.status != "converged") as usize;
            }
            Err(e) => {
                self.err += 1;
                let msg = e.to_string();
                let kind: String = msg
                    .split(|c: char| c == '(' || c.is_ascii_digit())
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_string();
                *self.reasons.entry(kind).or_default() += 1;
            }
        }
    }
}

/// Solves one pair and checks it; returns it.
fn solve_checked(
    ship: &Ship,
    req: &PointRequest,
    what: &str,
) -> Result<airlube::plant::steady::PointPair, SteadyError> {
    let r = solve_pair(ship, req, None);
    match &r {
        Ok(pair) => {
            check_point(&pair.baseline, &format!("{what} (baseline)"));
            check_point(&pair.point, what);
            assert_eq!(pair.point.beta, req.beta, "{what}: β changed");
            if pair.point.beta > 0.0 {
                assert!(
                    pair.point.net_saving.is_finite(),
                    "{what}: net saving {}",
                    pair.point.net_saving
                );
            }
            match req.mode {
                Mode::ShipSpeed(v) => {
                    assert!((pair.point.V_s - v).abs() <= 1e-9 * v, "{what}: V_s moved")
                }
                Mode::EngineSpeed(n) => {
                    assert!((pair.point.n_e - n).abs() <= 1e-9 * n, "{what}: n moved")
                }
            }
        }
        Err(e) => check_error(e, what),
    }
    r
}

#[test]
fn steady_points_across_and_beyond_the_design_bounds() {
    let (study, prof) = reference();
    let n_designs = env_count("AIRLUBE_ENVELOPE_DESIGNS", 8);
    let mut rng = Rng::new(SEED ^ 0xABCD);
    let mut tally = Tally::default();
    let started = std::time::Instant::now();
    let mut solved = 0;
    for (k, d) in designs(&study, n_designs, SEED).iter().enumerate() {
        let Some(plant) = plant_or_refusal(&study, d, &format!("design {k}")) else {
            continue;
        };
        solved += 1;
        for pc in &prof.conditions {
            let ship = Ship::with_condition(&plant, &pc.condition).expect("ship");
            for bin in &pc.bins {
                let what = format!("design {k} {d:?}, {} {} kn, mode V", pc.name, bin.speed_kn);
                let req = PointRequest {
                    mode: Mode::ShipSpeed(bin.speed),
                    beta: d.bleed_limit,
                    law: d.assist_law,
                };
                let v = solve_checked(&ship, &req, &what);
                tally.add(&v);
                // Mode N at the engine speed of the β = 0 mode-V baseline.
                if let Ok(pair) = &v {
                    let what = format!(
                        "design {k} {d:?}, {} {} rpm (baseline of {} kn), mode N",
                        pc.name, pair.baseline.rpm, bin.speed_kn
                    );
                    let req = PointRequest {
                        mode: Mode::EngineSpeed(pair.baseline.n_e),
                        ..req
                    };
                    tally.add(&solve_checked(&ship, &req, &what));
                }
            }
            // Mode N at a few arbitrary engine speeds, 40..115 rpm (beyond n_max = 110.25 rpm).
            for _ in 0..2 {
                let rpm = rng.uniform(40.0, 115.0);
                let what = format!("design {k} {d:?}, {} {rpm} rpm, mode N", pc.name);
                let req = PointRequest {
                    mode: Mode::EngineSpeed(rpm / 60.0),
                    beta: d.bleed_limit,
                    law: d.assist_law,
                };
                tally.add(&solve_checked(&ship, &req, &what));
            }
        }
    }
    let total = tally.ok + tally.err;
    eprintln!(
        "{n_designs} designs, {total} point pairs in {:.3} s: {tally:?}",
        started.elapsed().as_secs_f64()
    );
    // Only the low corner leaves a physical domain (a negative rating): every other design solves.
    assert!(
        solved + 1 >= n_designs,
        "{solved} of {n_designs} designs solved"
    );
    assert!(total >= 36 * solved);
    // The envelope is not all failures: most points solve.
    assert!(tally.ok * 2 > total, "{tally:?}");
}

#[test]
fn profile_totals_of_random_designs_are_finite() {
    let (study, prof) = reference();
    let cf = study.fuel.carbon_factor;
    let started = std::time::Instant::now();
    for (k, d) in designs(&study, 20, SEED ^ 0x77).iter().enumerate() {
        let policy = if k % 3 == 2 {
            Policy::BestBleed
        } else {
            Policy::Reference
        };
        let eval = evaluate(&study.plant, &prof, d, policy);
        let what = format!("design {k} {d:?} ({})", policy.label());
        assert_eq!(eval.bins.len(), prof.bin_count(), "{what}");
        let t = totals(&eval, cf);
        let v = serde_json::to_value(t).expect("totals serialise");
        assert_finite_json(&v, "", &[], &what);
        assert!(
            (t.total_hours - prof.total_hours()).abs() < 1e-9,
            "{what}: hours {t:?}"
        );
        assert!(t.als_on_hours <= t.total_hours + 1e-9, "{what}: {t:?}");
        for b in &eval.bins {
            let bw = format!("{what}, bin {} {} kn", b.condition, b.speed_kn);
            match &b.baseline {
                Ok(p) => check_point(p, &bw),
                Err(e) => check_error(e, &bw),
            }
            match &b.als {
                Some(Ok(p)) => check_point(p, &bw),
                Some(Err(e)) => check_error(e, &bw),
                None => {}
            }
            assert!(b.net_saving().is_finite(), "{bw}");
            assert!(
                !b.als_on || b.als.as_ref().is_some_and(|a| a.is_ok()),
                "{bw}"
            );
        }
    }
    eprintln!(
        "20 profile evaluations in {:.2} s",
        started.elapsed().as_secs_f64()
    );
}

#[test]
fn switch_on_transients_of_random_designs_complete_or_say_when_they_stopped() {
    let (study, _) = reference();
    // Design 1 is the high corner, 10 % beyond every upper bound.
    let count = env_count("AIRLUBE_ENVELOPE_TRANSIENTS", 6);
    let all = designs(&study, count, SEED ^ 0x55);
    let started = std::time::Instant::now();
    let mut completed = 0;
    for (k, d) in all.iter().enumerate() {
        let Some(plant) = plant_or_refusal(&study, d, &format!("design {k}")) else {
            continue;
        };
        let ship = Ship::new(&plant, "laden").expect("laden");
        let mode = if k % 2 == 0 {
            ControlMode::EngineSpeed
        } else {
            ControlMode::ShipSpeed
        };
        let spec = ScenarioSpec {
            name: format!("design{k}"),
            mode,
            law: d.assist_law,
            speed: kn_to_mps(13.0),
            // At least some bleed, so every run switches something on.
            beta: d.bleed_limit.max(0.05),
            t_on: 20.0,
            t_off: None,
            t_end: 600.0,
        };
        let what = format!("design {k} {d:?}, {mode:?}");
        match run(&ship, &spec) {
            Ok(r) => {
                completed += 1;
                let v = serde_json::to_value(&r.figures).expect("figures serialise");
                assert_finite_json(&v, "", &["t_settle_s"], &what);
                if let Some(t) = r.figures.t_settle {
                    assert!((0.0..=spec.t_end).contains(&t), "{what}: t_settle {t}");
                }
                let s = &r.series;
                for (name, series) in [
                    ("n", &s.n),
                    ("v_s", &s.v_s),
                    ("p_s", &s.p_s),
                    ("t_exh", &s.t_exh),
                    ("w_as", &s.w_as),
                    ("afr", &s.afr),
                    ("g_bp", &s.g_bp),
                    ("p_b", &s.p_b),
                ] {
                    assert_eq!(series.len(), s.t.len(), "{what}: {name} length");
                    assert!(
                        series.iter().all(|x| x.is_finite()),
                        "{what}: {name} not finite"
                    );
                }
                assert!((s.t[s.t.len() - 1] - spec.t_end).abs() < 1e-9, "{what}");
                assert!(r.y_final.iter().all(|x| x.is_finite()), "{what}: y_final");
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(!msg.trim().is_empty(), "{what}: empty reason");
                if let TransientError::Integration(ie) = &e {
                    let text = ie.to_string();
                    assert!(
                        text.contains("t = ") || text.starts_with("invalid integrator input"),
                        "{what}: integration error without a time: {text}"
                    );
                }
                eprintln!("{what}: {msg}");
            }
        }
    }
    eprintln!(
        "{count} transients ({completed} completed) in {:.2} s",
        started.elapsed().as_secs_f64()
    );
}
