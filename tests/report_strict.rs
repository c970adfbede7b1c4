//! `--strict` (exit 4 when a limit fails) through the binary: `simulate` on a scenario that
//! breaks its settling limit and one that holds every limit, `optimise` on a study whose ALS can
//! never run (bleed limit pinned at 0: no feasible ALS design).

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

fn airlube(args: &[&str]) -> Output {
    common::airlube()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("report-strict", name)
}

/// The shipped `onoff_v_droop` breaks the 180 s settling limit after switch-off (README): a
/// result (exit 0), but exit 4 with `--strict`, naming the limit; `on_n_droop` holds every limit.
#[test]
fn simulate_strict_exits_4_on_a_broken_limit() {
    let study = "studies/bulker60k.toml";
    let plain = airlube(&["simulate", study, "--scenario", "onoff_v_droop"]);
    assert_eq!(plain.status.code(), Some(0));
    let strict = airlube(&["simulate", study, "--scenario", "onoff_v_droop", "--strict"]);
    assert_eq!(strict.status.code(), Some(4));
    let err = String::from_utf8_lossy(&strict.stderr);
    assert!(err.contains("settling_time"), "{err}");
    assert_eq!(
        plain.stdout, strict.stdout,
        "the same key figures are printed"
    );
    let ok = airlube(&["simulate", study, "--scenario", "on_n_droop", "--strict"]);
    assert_eq!(ok.status.code(), Some(0));
}

/// With the bleed limit pinned at 0 no bin runs the ALS: `optimise` reports it (exit 0) and
/// `--strict` exits 4, still writing the report.
#[test]
fn optimise_strict_exits_4_without_a_feasible_als_design() {
    let dir = scratch("nobleed");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // Bleed only, with no bleed: no ALS design is feasible.
    let text =
        common::bleed_only(&std::fs::read_to_string(root.join("studies/bulker60k.toml")).unwrap());
    let old = "bleed_limit = { start = 0.20, min = 0.0, max = 0.30 }";
    assert!(text.contains(old));
    let profile = root.join("profiles/bulker60k_sample.toml");
    let text = text
        .replace(old, "bleed_limit = { start = 0.0, min = 0.0, max = 0.0 }")
        .replace(
            "\"../profiles/bulker60k_sample.toml\"",
            &format!("{:?}", profile.display().to_string()),
        );
    let study = dir.join("nobleed.toml");
    std::fs::write(&study, text).unwrap();
    let s = study.to_str().unwrap();
    for (strict, code) in [(false, 0), (true, 4)] {
        let out = dir.join(format!("report-{strict}"));
        let mut args = vec!["optimise", s, "--quiet", "--out", out.to_str().unwrap()];
        if strict {
            args.push("--strict");
        }
        let o = airlube(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "--strict {strict}: {err}");
        assert!(out.join("summary.json").exists());
        if strict {
            assert!(err.contains("no feasible ALS design"), "{err}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
