//! Work is bounded by its cost, not its count (issue 21): before any work `simulate`, `optimise`
//! and `sweep` estimate what they will compute (profile bins × designs × samples; integrator
//! steps and output samples × pipe nodes; bytes held and written) and refuse a run past the
//! budget of one run — 10 min on 2 cores, 2 GB held, 2 GB written (`airlube::work::BUDGET`) —
//! unless `--allow-long` is given, naming the estimate, the budget and the flag. The reproducers
//! of the issue are refused up front, so they cost nothing here. Long transients keep a thinned
//! series (their key figures are the full grid's) and the integrator's step cap grows with the
//! simulated time.

mod common;

use std::path::{Path, PathBuf};

use airlube::model::assist::AssistLaw;
use airlube::model::control::ControlMode;
use airlube::plant::Ship;
use airlube::transient::{
    cost, cost_of_all, run, step_cap, ScenarioSpec, H_MAX_OFF, MAX_STORED_SAMPLES, MIN_STEP_CAP,
    OUTPUT_DT,
};
use airlube::work::BUDGET;
use common::{airlube, root, scratch_dir, scratch_path};

fn shipped_text() -> String {
    std::fs::read_to_string(root().join("studies/bulker60k.toml")).unwrap()
}

/// The shipped study with every `[[scenario]]` replaced by `n` copies of one, renamed.
fn with_scenarios(n: usize, kind: &str, t_end_s: f64, nodes: usize) -> String {
    let text = shipped_text();
    let head = &text[..text.find("[[scenario]]").unwrap()];
    let head = head.replace("pipe_nodes = 20 ", &format!("pipe_nodes = {nodes} "));
    let head = head.replace(
        "profile = \"../profiles/",
        &format!("profile = \"{}/profiles/", root().display()),
    );
    let mut out = head;
    for i in 0..n {
        out.push_str(&format!(
            "[[scenario]]\nname = \"day_{i}\"\nkind = \"{kind}\"\nmode = \"n\"\nassist = \"droop\"\n\
             condition = \"laden\"\nspeed_kn = 13.0\nbleed_fraction = 0.2\nt_on_s = 20.0\n{}\
             t_end_s = {t_end_s}\n\n",
            if kind == "switch-off" {
                "t_off_s = 320.0\n"
            } else {
                ""
            }
        ));
    }
    out
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `args` and expects a refusal by the budget: exit 2, one line naming the estimate, the
/// budget and the flag, and no output folder created.
fn refused_by_the_budget(args: &[&std::ffi::OsStr], out: &Path) -> String {
    let o = airlube().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    for part in [
        "estimated ",
        "the budget of one run is 10 min, 2.0 GB held and 2.0 GB written",
        "give --allow-long to run it anyway",
    ] {
        assert!(err.contains(part), "`{part}` missing: {err}");
    }
    assert!(!out.exists(), "{} created by a refused run", out.display());
    err
}

/// Why 8: 12 switch-on scenarios of a day with 200 pipe nodes (125 s, 2.77 GB RSS and 3.9 GB
/// written before) and the 64 the study allows are refused before any work.
#[test]
fn day_long_scenarios_with_200_pipe_nodes_are_refused_up_front() {
    let dir = scratch_dir("budget", "scenarios");
    for n in [12, 64] {
        let study = write(
            &dir,
            &format!("day{n}.toml"),
            &with_scenarios(n, "switch-on", 86_400.0, 200),
        );
        let out = scratch_path("budget", "scenarios-out");
        let err = refused_by_the_budget(
            &[
                "simulate".as_ref(),
                study.as_os_str(),
                "--all".as_ref(),
                "--out".as_ref(),
                out.as_os_str(),
            ],
            &out,
        );
        assert!(
            err.contains(&format!(
                "simulate: {n} scenarios of {} s simulated in all with 200 pipe nodes",
                n * 86_400
            )),
            "{err}"
        );
    }
}

/// The switch-off reproducer of item 9 (day-long switch-offs, which stopped at 100,000 steps
/// with exit 3) at 200 nodes, the study's 64 at most: refused up front.
#[test]
fn day_long_switch_offs_are_refused_up_front() {
    let dir = scratch_dir("budget", "switch-off");
    let study = write(
        &dir,
        "off.toml",
        &with_scenarios(64, "switch-off", 86_400.0, 200),
    );
    let out = scratch_path("budget", "switch-off-out");
    refused_by_the_budget(
        &[
            "simulate".as_ref(),
            study.as_os_str(),
            "--all".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
        &out,
    );
}

/// A 10,000-bin profile: two conditions of 5,000 distinct speeds in 5–16 kn.
fn big_profile(dir: &Path) -> PathBuf {
    let speeds = |lo: f64| -> String {
        (0..5000)
            .map(|k| format!("{:.4}", lo + 0.002 * k as f64))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let hours = vec!["0.5"; 5000].join(", ");
    write(
        dir,
        "big.toml",
        &format!(
            "[profile]\nname = \"big\"\ndescription = \"10,000 bins\"\n\n\
             [[condition]]\nname = \"laden\"\nspeed_kn = [{}]\nhours = [{hours}]\n\n\
             [[condition]]\nname = \"ballast\"\nspeed_kn = [{}]\nhours = [{hours}]\n",
            speeds(5.5),
            speeds(5.6)
        ),
    )
}

/// Why 8: a 10,000-bin profile with the largest optimiser settings (12,000 evaluations per law)
/// ran past 11 min; refused before any work.
#[test]
fn a_ten_thousand_bin_optimisation_is_refused_up_front() {
    let dir = scratch_dir("budget", "optimise");
    let prof = big_profile(&dir);
    let out = scratch_path("budget", "optimise-out");
    let err = refused_by_the_budget(
        &[
            "optimise".as_ref(),
            "studies/bulker60k.toml".as_ref(),
            "--profile".as_ref(),
            prof.as_os_str(),
            "--set".as_ref(),
            "optimiser.particles=200".as_ref(),
            "--set".as_ref(),
            "optimiser.iterations=59".as_ref(),
            "--set".as_ref(),
            "optimiser.nelder_mead_iterations=0".as_ref(),
            "--set".as_ref(),
            "optimiser.surrogate_iterations=0".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
        &out,
    );
    assert!(err.contains("10000 bins"), "{err}");
}

/// Why 8: a sweep of 500,000 samples on a 10,000-bin profile (about 35 h) is refused up front.
#[test]
fn a_sweep_of_500000_samples_on_ten_thousand_bins_is_refused_up_front() {
    let dir = scratch_dir("budget", "sweep");
    let prof = big_profile(&dir);
    let out = scratch_path("budget", "sweep-out");
    let err = refused_by_the_budget(
        &[
            "sweep".as_ref(),
            "studies/bulker60k.toml".as_ref(),
            "--profile".as_ref(),
            prof.as_os_str(),
            "--samples".as_ref(),
            "500000".as_ref(),
            "--method".as_ref(),
            "sobol".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
        &out,
    );
    assert!(
        err.contains("500000 profile evaluations of 10000 bins"),
        "{err}"
    );
}

/// The shipped study's work is well inside the budget: every scenario together, and its
/// optimisation (its estimate is printed for the record).
#[test]
fn the_shipped_study_is_well_inside_the_budget() {
    let s = airlube::study::load(Path::new("studies/bulker60k.toml")).unwrap();
    let p = airlube::profile::load(Path::new("profiles/bulker60k_sample.toml"), &s.plant).unwrap();
    let specs: Vec<ScenarioSpec> = s.scenarios.iter().map(ScenarioSpec::from_study).collect();
    let sim = cost_of_all(&specs, s.plant.air.nodes);
    let opt = airlube::optimise::cost::cost(&s, &p);
    for e in [&sim, &opt] {
        eprintln!(
            "{}: {:.1} s on 2 cores, {:.0} MB held, {:.0} MB written",
            e.what,
            e.wall_s(&BUDGET),
            e.memory_bytes / 1e6,
            e.output_bytes / 1e6
        );
        assert!(e.wall_s(&BUDGET) < 0.1 * BUDGET.wall_s, "{e:?}");
        assert!(e.memory_bytes < 0.1 * BUDGET.memory_bytes, "{e:?}");
        assert!(e.check(&BUDGET, false).is_ok());
    }
}

/// The optimisation estimate counts every search the study asks for (air supply × assist law),
/// a hybrid design at two profile evaluations (both sources solved per bin, MODEL.md §7.3).
/// Counting the assist laws alone, the three-supply study cost what its bleed searches cost
/// (ratio 1); its hybrid's two searches, at twice the bins and with more free variables, are by
/// themselves more than the bleed's two, and the blower's comes on top, so the estimate must
/// more than double (it is 2.7 times).
#[test]
fn the_optimise_estimate_counts_every_air_supply() {
    let study_path = root().join("studies/bulker60k.toml");
    let text = shipped_text();
    let all = airlube::study::parse(&text, &study_path).unwrap();
    let bleed = airlube::study::parse(&common::bleed_only(&text), &study_path).unwrap();
    let p =
        airlube::profile::load(&root().join("profiles/bulker60k_sample.toml"), &all.plant).unwrap();
    let (e_all, e_bleed) = (
        airlube::optimise::cost::cost(&all, &p),
        airlube::optimise::cost::cost(&bleed, &p),
    );
    assert!(
        e_all.cpu_s > 2.0 * e_bleed.cpu_s,
        "{e_all:?} vs {e_bleed:?}"
    );
}

/// `--allow-long` is accepted, and a run within the budget is the same with or without it.
#[test]
fn allow_long_is_accepted_and_changes_nothing_within_the_budget() {
    let run = |extra: &[&str]| {
        let o = airlube()
            .args([
                "simulate",
                "studies/bulker60k.toml",
                "--scenario",
                "on_n_droop",
                "--json",
            ])
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o.stdout
    };
    assert_eq!(run(&[]), run(&["--allow-long"]));
}

/// The step cap grows with the simulated time: a day-long switch-off needs 430,400 steps of
/// 0.2 s after t_off, far beyond the former fixed cap of 100,000.
#[test]
fn the_step_cap_scales_with_simulated_time() {
    let after_off = 86_400.0 - 320.0;
    let needed = (after_off / H_MAX_OFF).ceil() as usize;
    assert!(needed > MIN_STEP_CAP);
    assert!(step_cap(after_off, H_MAX_OFF) >= 2 * needed);
    assert_eq!(step_cap(0.0, H_MAX_OFF), MIN_STEP_CAP);
    // The estimate of such a run counts those steps: a day-long switch-off with 200 nodes costs
    // more than 20 core-seconds (at least 430,400 steps of the banded 200-node system).
    let spec = ScenarioSpec {
        name: "day".into(),
        mode: ControlMode::EngineSpeed,
        law: AssistLaw::Droop,
        speed: 13.0 * 1852.0 / 3600.0,
        beta: 0.2,
        t_on: 20.0,
        t_off: Some(320.0),
        t_end: 86_400.0,
    };
    assert!(cost(&spec, 200).cpu_s > 20.0, "{:?}", cost(&spec, 200));
}

/// A switch-off long enough to need more than 100,000 steps after t_off (20,680 s of 0.2 s
/// steps) completes (it stopped with "maximum number of steps (100000) reached", exit 3), and
/// its stored series is thinned to at most [`MAX_STORED_SAMPLES`] + 2 samples: every k-th of the
/// 0.1 s grid, the samples at t_on and t_off and the last one.
#[test]
fn a_long_switch_off_completes_and_keeps_a_thinned_series() {
    let s = airlube::study::load(Path::new("studies/bulker60k.toml")).unwrap();
    let ship = Ship::new(&s.plant, "laden").unwrap();
    let spec = ScenarioSpec {
        name: "long_off".into(),
        mode: ControlMode::EngineSpeed,
        law: AssistLaw::Droop,
        speed: 13.0 * 1852.0 / 3600.0,
        beta: 0.2,
        t_on: 20.0,
        t_off: Some(320.0),
        t_end: 21_000.0,
    };
    let r = run(&ship, &spec).unwrap_or_else(|e| panic!("{e}"));
    assert!(r.stats.n_steps > MIN_STEP_CAP, "{} steps", r.stats.n_steps);
    let t = &r.series.t;
    let samples = (spec.t_end / OUTPUT_DT).round() as usize + 1;
    let k = (samples - 1).div_ceil(MAX_STORED_SAMPLES - 1);
    assert!(t.len() <= MAX_STORED_SAMPLES + 2, "{} samples", t.len());
    assert!(t.len() >= MAX_STORED_SAMPLES / 2, "{} samples", t.len());
    for at in [0.0, 20.0, 320.0, 21_000.0] {
        assert!(
            t.iter().any(|&x| (x - at).abs() < 1e-6),
            "no sample at {at} s"
        );
    }
    assert!(
        (t[1] - t[0] - k as f64 * OUTPUT_DT).abs() < 1e-9,
        "stride {}",
        t[1] - t[0]
    );
    assert!(r.figures.P_s_max.is_finite() && r.figures.t_settle.is_some());
}
