//! Design sweeps: sample properties against closed forms and published values, the robust-design
//! statistics, input bounds, shards run as separate processes merged byte-for-byte into the
//! unsharded run, and the SLURM / Kubernetes manifests checked against the shard argument.

mod common;

use common::root;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use airlube::design::VariableColumns;
use airlube::solve::quantile::quantile;
use airlube::solve::sobol;
use airlube::sweep::lhs;
use airlube::sweep::robust::{robust, spread, DesignView, Spread};

fn study() -> PathBuf {
    root().join("studies/bulker60k.toml")
}

fn airlube(args: &[&str]) -> Output {
    common::airlube()
        .current_dir(root())
        .args(args)
        .output()
        .unwrap()
}

fn ok(args: &[&str]) -> String {
    let o = airlube(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// A fresh scratch folder (its parent exists; the folder itself does not).
fn scratch(name: &str) -> PathBuf {
    common::scratch_path("sweep", name)
}

/// The first ten unscrambled 3-D Sobol' points of the example on Joe & Kuo's Sobol' page
/// (web.maths.unsw.edu.au/~fkuo/sobol/, direction numbers new-joe-kuo-6.21201, Gray-code order
/// from the origin).
#[test]
fn first_sobol_points_are_the_published_ones() {
    let published = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.5],
        [0.75, 0.25, 0.25],
        [0.25, 0.75, 0.75],
        [0.375, 0.375, 0.625],
        [0.875, 0.875, 0.125],
        [0.625, 0.125, 0.875],
        [0.125, 0.625, 0.375],
        [0.1875, 0.3125, 0.9375],
        [0.6875, 0.8125, 0.4375],
    ];
    let p = sobol::points(3, 10);
    assert_eq!(p.len(), 10);
    for (got, want) in p.iter().zip(published) {
        // Dyadic rationals of at most four bits: exact in f64.
        assert_eq!(got.as_slice(), want.as_slice());
    }
}

/// Every coordinate of the first 2^m Sobol' points takes each value k/2^m exactly once (the
/// (0, m, 1)-net property of every one-dimensional projection), in all eight dimensions.
#[test]
fn sobol_projections_are_stratified() {
    for m in [3u32, 6] {
        let n = 1usize << m;
        let p = sobol::points(sobol::MAX_DIM, n);
        for d in 0..sobol::MAX_DIM {
            let mut cells: Vec<u64> = p.iter().map(|x| (x[d] * n as f64) as u64).collect();
            cells.sort_unstable();
            assert_eq!(cells, (0..n as u64).collect::<Vec<_>>(), "dim {d}, 2^{m}");
            // Multiples of 2^-m exactly.
            assert!(p
                .iter()
                .all(|x| x[d] * n as f64 == (x[d] * n as f64).floor()));
        }
    }
}

/// A Latin hypercube puts exactly one point in each of the n strata of every dimension, stays in
/// [0, 1), and is fixed by its seed.
#[test]
fn latin_hypercube_has_one_point_per_stratum() {
    let (n, dim) = (37, 4);
    let p = lhs::points(dim, n, 7);
    for d in 0..dim {
        let mut strata: Vec<usize> = p.iter().map(|x| (x[d] * n as f64) as usize).collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..n).collect::<Vec<_>>());
        assert!(p.iter().all(|x| (0.0..1.0).contains(&x[d])));
    }
    assert_eq!(p, lhs::points(dim, n, 7));
    assert_ne!(p, lhs::points(dim, n, 8));
}

/// Quantiles by linear interpolation between order statistics (Hyndman & Fan definition 7):
/// for 1, 2, …, 11 the P10 is 2 and the P90 is 10; for {0, 10} the P10 is 1 and the P90 is 9.
#[test]
fn quantiles_match_the_closed_forms() {
    let v: Vec<f64> = (1..=11).rev().map(f64::from).collect();
    assert_eq!(quantile(&v, 0.1), Some(2.0));
    assert_eq!(quantile(&v, 0.9), Some(10.0));
    let s = spread(&[10.0, 0.0]).unwrap();
    assert_eq!((s.mean, s.p10, s.p90), (5.0, 1.0, 9.0));
    assert_eq!(quantile(&[3.5], 0.1), Some(3.5));
    assert_eq!(quantile(&[], 0.5), None);
}

fn view(design: u64, p10: f64, capital: f64, values: [f64; 4], transients: &str) -> DesignView {
    let values = [values[0], values[1], values[2], values[3], 0.13, 300.0];
    let s = Spread {
        mean: p10,
        p10,
        p90: p10,
    };
    DesignView {
        design,
        values: VariableColumns(values),
        assist_law: "droop".into(),
        capital_usd: capital,
        fuel_saved_t_per_yr: s,
        npv_usd: s,
        net_saving_mean: 0.0,
        transients_passed: match transients {
            "passed" => Some(true),
            t if t.starts_with("failed") => Some(false),
            _ => None,
        },
        transients: transients.into(),
    }
}

/// The robust design maximises the P10 saving among designs not failing transients; ties go to
/// the smaller capital, then to the lexicographically smaller design.
#[test]
fn robust_design_breaks_ties_by_capital_then_design() {
    let v = vec![
        view(0, 90.0, 1e6, [0.3, 0.2, 800.0, 10.0], "passed"),
        view(
            1,
            99.0,
            1e6,
            [0.3, 0.2, 800.0, 10.0],
            "failed: onoff_v: settling_time",
        ),
        view(2, 90.0, 0.9e6, [0.4, 0.2, 800.0, 10.0], "passed"),
        view(3, 90.0, 0.9e6, [0.4, 0.1, 900.0, 10.0], "not checked"),
        view(4, 80.0, 0.1e6, [0.2, 0.1, 100.0, 10.0], "passed"),
    ];
    assert_eq!(robust(&v).map(|d| d.design), Some(3));
    assert_eq!(robust(&v[..3]).map(|d| d.design), Some(2));
    assert_eq!(robust(&v[1..2]).map(|d| d.design), None);
}

/// Bad sweeps are refused up front with exit 2 and a message naming the flag and what is allowed.
#[test]
fn bad_specs_are_refused() {
    let s = study();
    let s = s.to_str().unwrap();
    let out = scratch("refused");
    let o = out.to_str().unwrap();
    let cases: [(&[&str], &str); 11] = [
        (
            &["--design-grid", "pipe=0.2:0.3:2"],
            "unknown design variable",
        ),
        (
            &["--design-grid", "d_pipe_m=0.1:0.3:2"],
            "0.15 ≤ lo ≤ hi ≤ 0.5",
        ),
        (
            &["--design-grid", "d_pipe_m=0.2:0.3:0"],
            "allowed: a whole number 1–10000",
        ),
        (
            &["--design-grid", "d_pipe_m=0.2:0.3:-1"],
            "allowed: a whole number 1–10000",
        ),
        (
            &[
                "--design-grid",
                "d_pipe_m=0.2:0.3:2000,bleed_limit=0.1:0.2:1000",
            ],
            "more than 1000000 designs",
        ),
        (
            &[
                "--samples",
                "400000",
                "--method",
                "lhs",
                "--vary",
                "max_drag_reduction=0.5:0.7",
                "--uncertain-samples",
                "4",
            ],
            "allowed at most 500000 per shard",
        ),
        (
            &[
                "--samples",
                "8",
                "--method",
                "sobol",
                "--vary",
                "max_drag_reduction=0.5:1.5",
            ],
            "0 ≤ lo ≤ hi ≤ 1",
        ),
        // The ranges of `[als_drag] saturation_thickness_m` and `[economics]
        // fuel_price_usd_per_t` in docs/STUDY_KEYS.md.
        (
            &[
                "--samples",
                "8",
                "--method",
                "sobol",
                "--vary",
                "saturation_thickness_m=0.00005:0.01",
            ],
            "0.0001 ≤ lo ≤ hi ≤ 0.05",
        ),
        (
            &[
                "--samples",
                "8",
                "--method",
                "sobol",
                "--vary",
                "fuel_price_usd_per_t=300:6000",
            ],
            "100 ≤ lo ≤ hi ≤ 5000",
        ),
        (
            &[
                "--samples",
                "8",
                "--method",
                "sobol",
                "--uncertain-samples",
                "4",
            ],
            "needs at least one --vary",
        ),
        (
            &["--samples", "8", "--method", "sobol", "--shard", "3/3"],
            "0 ≤ K < N",
        ),
    ];
    for (args, want) in cases {
        let mut all = vec!["sweep", s, "--out", o];
        all.extend_from_slice(args);
        let r = airlube(&all);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    assert!(!out.exists(), "a refused sweep creates no folder");
}

/// The hours factor scales the annual fuel saved exactly (the profile totals are sums of
/// hours × fuel flow, MODEL.md §4.4), and the fuel price enters the NPV linearly:
/// NPV = −capital + A · price · saved with the annuity factor A of the study.
#[test]
fn uncertain_hours_and_price_act_in_closed_form() {
    let dir = scratch("closed-form");
    ok(&[
        "sweep",
        study().to_str().unwrap(),
        "--design-grid",
        "d_pipe_m=0.3:0.3:1",
        "--vary",
        "hours_scale=0.5:1.5",
        "--vary",
        "fuel_price_usd_per_t=400:900",
        "--uncertain-samples",
        "5",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    let nominal = scratch("closed-form-nominal");
    ok(&[
        "sweep",
        study().to_str().unwrap(),
        "--design-grid",
        "d_pipe_m=0.3:0.3:1",
        "--out",
        nominal.to_str().unwrap(),
        "--quiet",
    ]);
    let rows = airlube::sweep::rows::read_rows(&dir.join("samples.parquet")).unwrap();
    let base = &airlube::sweep::rows::read_rows(&nominal.join("samples.parquet")).unwrap()[0];
    let s = airlube::study::load(&study()).unwrap();
    let a = s.economics.annuity_factor();
    assert_eq!(rows.len(), 5);
    for r in &rows {
        // Hours × flow summed bin by bin: a relative 1e-12 covers the rounding of the sums.
        let want = base.fuel_saved_t * r.hours_scale;
        assert!((r.fuel_saved_t - want).abs() <= 1e-12 * want.abs(), "{r:?}");
        let npv = -r.capital_usd + a * r.fuel_price_per_t * r.fuel_saved_t;
        assert!((r.npv_usd - npv).abs() <= 1e-9 * r.capital_usd, "{r:?}");
        // A ratio of two sums that both scale with the hours: equal to rounding (1e-12).
        assert!((r.net_saving - base.net_saving).abs() <= 1e-12 * base.net_saving.abs());
    }
    // One Latin-hypercube stratum of [0.5, 1.5] per sample.
    let mut strata: Vec<usize> = rows
        .iter()
        .map(|r| ((r.hours_scale - 0.5) * 5.0) as usize)
        .collect();
    strata.sort_unstable();
    assert_eq!(strata, vec![0, 1, 2, 3, 4]);
}

/// Sweep arguments of the shard test: six designs with transient checks, DR_max uncertain (a
/// profile evaluation per sample) and the fuel price.
const SHARD_SPEC: [&str; 10] = [
    "--design-grid",
    "d_pipe_m=0.25:0.45:3,bleed_limit=0.1:0.2:2",
    "--vary",
    "max_drag_reduction=0.5:0.7",
    "--vary",
    "fuel_price_usd_per_t=500:900",
    "--uncertain-samples",
    "4",
    "--transients",
    "--quiet",
];

fn sweep_into(dir: &Path, extra: &[&str]) -> Command {
    let mut c = common::airlube();
    c.current_dir(root())
        .arg("sweep")
        .arg(study())
        .args(SHARD_SPEC)
        .args(extra)
        .arg("--out")
        .arg(dir);
    c
}

/// Three shards run as separate processes (one thread each, concurrently) and merged give the
/// unsharded run's Parquet tables and summary byte for byte (the unsharded run on two threads);
/// merging refuses a missing shard, a shard twice and a shard of another sweep.
#[test]
fn merged_shards_are_the_unsharded_run() {
    let full = scratch("full");
    let o = sweep_into(&full, &["--threads", "2"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shards: Vec<PathBuf> = (0..3).map(|k| scratch(&format!("shard-{k}"))).collect();
    let children: Vec<_> = shards
        .iter()
        .enumerate()
        .map(|(k, d)| {
            sweep_into(d, &["--threads", "1", "--shard", &format!("{k}/3")])
                .stdout(std::process::Stdio::null())
                .spawn()
                .unwrap()
        })
        .collect();
    for mut c in children {
        assert!(c.wait().unwrap().success());
    }
    let merged = scratch("merged");
    let dirs: Vec<&str> = shards.iter().map(|d| d.to_str().unwrap()).collect();
    let mut args = vec!["merge", merged.to_str().unwrap()];
    args.extend(&dirs);
    ok(&args);
    for f in [
        "samples.parquet",
        "designs.parquet",
        "summary.json",
        "designs.csv",
    ] {
        let a = std::fs::read(full.join(f)).unwrap();
        let b = std::fs::read(merged.join(f)).unwrap();
        assert!(
            a == b,
            "{f} differs between the merged shards and the unsharded run"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(full.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["designs"], 6);
    assert_eq!(summary["rows"], 24);
    let mut unitless = Vec::new();
    common::numbers_without_unit(&summary, "", false, &mut unitless);
    assert!(
        unitless.is_empty(),
        "numbers without a unit in their key: {unitless:?}"
    );
    let record: serde_json::Value =
        serde_json::from_slice(&std::fs::read(shards[1].join("shard.json")).unwrap()).unwrap();
    assert_eq!(record["spec_hash"], summary["spec_hash"]);
    // Shard 1/3 holds designs 1 and 4.
    let part = airlube::sweep::rows::read_rows(&shards[1].join("partition.parquet")).unwrap();
    let mut designs: Vec<u64> = part.iter().map(|r| r.design).collect();
    designs.dedup();
    assert_eq!(designs, vec![1, 4]);

    let refused = |dirs: &[&str], want: &str| {
        let out = scratch("merge-refused");
        let mut args = vec!["merge", out.to_str().unwrap()];
        args.extend(dirs);
        let r = airlube(&args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{err}");
        assert!(err.contains(want), "{err}");
        assert!(!out.exists(), "a refused merge creates no folder");
    };
    refused(&dirs[..2], "missing shards: 2/3");
    refused(
        &[dirs[0], dirs[1], dirs[1], dirs[2]],
        "shard 1/3 given twice",
    );
    let other = scratch("other-seed");
    let o = sweep_into(&other, &["--shard", "2/3", "--seed", "7"])
        .output()
        .unwrap();
    assert!(o.status.success());
    refused(
        &[dirs[0], dirs[1], other.to_str().unwrap()],
        "shard of another sweep",
    );
}

/// Key paths (`spec.template.spec.restartPolicy`) and scalar values of a block-style YAML
/// mapping; sequence items (`- `) continue their parent's path. Enough to check the shipped
/// manifest's structure without a YAML crate.
fn yaml_keys(text: &str) -> Vec<(String, String)> {
    let mut stack: Vec<(usize, String)> = Vec::new();
    let mut out = Vec::new();
    for line in text.lines() {
        let body = line.split(" #").next().unwrap_or("");
        if body.trim().is_empty() || body.trim_start().starts_with('#') {
            continue;
        }
        let mut indent = body.len() - body.trim_start().len();
        let mut rest = body.trim_start();
        if let Some(r) = rest.strip_prefix("- ") {
            indent += 2;
            rest = r;
        }
        let Some((key, value)) = rest.split_once(':') else {
            continue;
        };
        if key.contains(' ') || key.starts_with('"') {
            continue;
        }
        while stack.last().is_some_and(|(i, _)| *i >= indent) {
            stack.pop();
        }
        let path: Vec<&str> = stack.iter().map(|(_, k)| k.as_str()).chain([key]).collect();
        out.push((path.join("."), value.trim().to_string()));
        stack.push((indent, key.to_string()));
    }
    out
}

/// The Kubernetes Indexed Job: batch/v1 Job, Indexed completion mode, completions = parallelism
/// = SHARDS = N, and the container's shard argument is JOB_COMPLETION_INDEX/SHARDS.
#[test]
fn k8s_indexed_job_is_consistent() {
    let text = std::fs::read_to_string(root().join("deploy/k8s/sweep-job.yaml")).unwrap();
    let keys = yaml_keys(&text);
    let get = |k: &str| -> &str {
        keys.iter()
            .find(|(p, _)| p == k)
            .map(|(_, v)| v.as_str())
            .unwrap_or_else(|| panic!("sweep-job.yaml lacks {k}"))
    };
    assert_eq!(get("apiVersion"), "batch/v1");
    assert_eq!(get("kind"), "Job");
    assert!(!get("metadata.name").is_empty());
    assert_eq!(get("spec.completionMode"), "Indexed");
    let n: usize = get("spec.completions").parse().unwrap();
    assert_eq!(get("spec.parallelism"), n.to_string());
    assert_eq!(get("spec.template.spec.restartPolicy"), "Never");
    for k in [
        "spec.template.spec.containers.name",
        "spec.template.spec.containers.image",
        "spec.template.spec.containers.command",
        "spec.template.spec.containers.args",
        "spec.template.spec.volumes.persistentVolumeClaim.claimName",
    ] {
        assert!(!get(k).is_empty() || k.ends_with("args"), "{k} empty");
    }
    assert_eq!(get("spec.template.spec.containers.env.name"), "SHARDS");
    assert_eq!(
        get("spec.template.spec.containers.env.value"),
        format!("\"{n}\"")
    );
    assert!(text.contains("--shard \"${JOB_COMPLETION_INDEX}/${SHARDS}\""));
    assert!(text.contains("--out \"/data/sweep/shard-${JOB_COMPLETION_INDEX}\""));
    // The container's sweep, as completion index 0 would run it (the volume's /data being this
    // repository), is accepted and runs.
    let start = text.find("exec airlube sweep").unwrap() + "exec airlube ".len();
    let mut lines = text[start..].lines();
    let command: String = lines
        .next()
        .into_iter()
        .chain(lines.take_while(|l| l.starts_with("              ")))
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(" ");
    let out = scratch("k8s-index-0");
    let args: Vec<String> = command
        .split_whitespace()
        .map(|a| match a {
            "\"${JOB_COMPLETION_INDEX}/${SHARDS}\"" => format!("0/{n}"),
            "\"/data/sweep/shard-${JOB_COMPLETION_INDEX}\"" => out.to_str().unwrap().to_string(),
            other => other.replace("/data/", &format!("{}/", root().display())),
        })
        .collect();
    assert!(args.iter().all(|a| !a.contains('$')), "{args:?}");
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    ok(&args);
    assert!(out.join("partition.parquet").is_file());
}

/// The SLURM job array: `#SBATCH --array=0-(N-1)` with N = SHARDS, the shard argument is
/// SLURM_ARRAY_TASK_ID/SHARDS, and every `#SBATCH` line precedes the first command.
#[test]
fn slurm_array_is_consistent() {
    let text = std::fs::read_to_string(root().join("deploy/slurm/sweep.sbatch")).unwrap();
    assert!(text.starts_with("#!/bin/bash\n"));
    let n: usize = text
        .lines()
        .find_map(|l| l.strip_prefix("SHARDS="))
        .expect("SHARDS=")
        .parse()
        .unwrap();
    let arrays: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("#SBATCH --array="))
        .collect();
    assert_eq!(arrays, vec![format!("0-{}", n - 1).as_str()]);
    let first_command = text
        .lines()
        .position(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let last_sbatch = lines
        .iter()
        .rposition(|l| l.starts_with("#SBATCH"))
        .unwrap();
    assert!(last_sbatch < first_command);
    for key in ["--job-name=", "--cpus-per-task=", "--time=", "--output="] {
        assert!(text.contains(&format!("#SBATCH {key}")), "{key}");
    }
    assert!(text.contains("K=${SLURM_ARRAY_TASK_ID"));
    assert!(text.contains("--shard \"$K/$SHARDS\""));
    assert!(text.contains("--out \"$OUT_ROOT/shard-$K\""));
    // The script's sweep, as array task 0 would run it, is accepted and runs.
    let start = text.find("exec airlube sweep").unwrap() + "exec airlube ".len();
    let command: String = text[start..]
        .lines()
        .take_while(|l| !l.is_empty())
        .map(|l| l.trim_end_matches('\\').trim())
        .collect::<Vec<_>>()
        .join(" ");
    let out = scratch("sbatch-task-0");
    let study = study();
    let args: Vec<String> = command
        .split_whitespace()
        .map(|a| match a {
            "\"$STUDY\"" => study.to_str().unwrap().to_string(),
            "\"$K/$SHARDS\"" => format!("0/{n}"),
            "\"${SLURM_CPUS_PER_TASK:-1}\"" => "2".to_string(),
            "\"$OUT_ROOT/shard-$K\"" => out.to_str().unwrap().to_string(),
            other => other.to_string(),
        })
        .collect();
    assert!(args.iter().all(|a| !a.contains('$')), "{args:?}");
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    ok(&args);
    assert!(out.join("partition.parquet").is_file());
}

/// The README's sweep section: the quoted example is what the binary prints (but for the results
/// folder), its prose figures are in the example's designs table, and its limits are the code's.
#[test]
fn readme_sweep_section_is_current() {
    use airlube::sweep as sw;
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let start = readme.find("## Sweeps on a cluster").unwrap();
    let section = &readme[start..start + readme[start..].find("\n## Benchmarks").unwrap()];
    let block_start = section.find("```text\n$ airlube sweep").unwrap() + "```text\n$ ".len();
    let block = &section[block_start..];
    let block = &block[..block.find("```").unwrap()];
    let mut lines = block.lines();
    let command = lines.next().unwrap();
    let dir = scratch("readme");
    let args: Vec<String> = command
        .split(' ')
        .skip(1)
        .map(|a| {
            if a == "sweeps/grid" {
                dir.to_str().unwrap().to_string()
            } else {
                a.to_string()
            }
        })
        .collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let printed = ok(&args).replace(dir.to_str().unwrap(), "sweeps/grid");
    assert_eq!(
        printed.lines().collect::<Vec<_>>(),
        lines.collect::<Vec<_>>()
    );
    // Prose: the largest P10 is 72.2 t/yr (94.3 t/yr mean), at a bleed limit of 0.15 and pipes
    // of 0.4 m and more, failing its transients like every design with a bleed limit above 0.1
    // whose ALS runs (with the 0.2 m pipe it never runs at 0.2 and more); at a bleed limit of
    // 0.1 every pipe saves the same.
    let rows = sw::rows::read_rows(&dir.join("samples.parquet")).unwrap();
    let views = sw::robust::designs(&rows);
    let (pipe, bleed) = (
        |v: &DesignView| v.values.0[0],
        |v: &DesignView| v.values.0[1],
    );
    let best = views
        .iter()
        .map(|v| v.fuel_saved_t_per_yr.p10)
        .fold(f64::MIN, f64::max);
    let at_best: Vec<&DesignView> = views
        .iter()
        .filter(|v| v.fuel_saved_t_per_yr.p10 == best)
        .collect();
    assert_eq!(
        at_best.iter().map(|v| pipe(v)).collect::<Vec<_>>(),
        [0.4, 0.5]
    );
    for v in &at_best {
        assert_eq!(bleed(v), 0.15);
        assert!(v.transients.starts_with("failed"), "{v:?}");
    }
    let quoted = format!(
        "saves most ({:.1} t/yr on average, {best:.1} t/yr\nat P10)",
        at_best[0].fuel_saved_t_per_yr.mean
    );
    assert_eq!(
        quoted,
        "saves most (94.3 t/yr on average, 72.2 t/yr\nat P10)"
    );
    assert!(section.contains(&quoted));
    for v in views.iter().filter(|v| bleed(v) > 0.1) {
        let idle = v.transients.starts_with("not needed");
        assert!(idle || v.transients.starts_with("failed"), "{v:?}");
        assert_eq!(idle, v.fuel_saved_t_per_yr.mean == 0.0, "{v:?}");
        assert_eq!(idle, pipe(v) == 0.2 && bleed(v) >= 0.2, "{v:?}");
    }
    let low: Vec<f64> = views
        .iter()
        .filter(|v| bleed(v) == 0.1)
        .map(|v| v.fuel_saved_t_per_yr.mean)
        .collect();
    assert_eq!(low.len(), 4);
    assert!(low.iter().all(|&x| x == low[0]));
    for (n, what) in [
        (sw::MAX_DESIGNS, "designs"),
        (sw::MAX_ROWS, "rows (designs × M)"),
        (sw::MAX_EVALUATIONS_PER_SHARD, "profile evaluations"),
        (sw::MAX_TRANSIENT_CHECKS_PER_SHARD, "designs'"),
    ] {
        assert!(section.contains(&format!("{n} {what}")), "{n} {what}");
    }
    assert!(section.contains(&format!("M ≤ {}", sw::MAX_UNCERTAIN_SAMPLES)));
    assert!(section.contains(&format!("N ≤ {}", sw::MAX_SHARDS)));
    assert!(section.contains(&format!("`count` is 1–{}", sw::MAX_GRID_COUNT)));
    // The shard counts quoted for the manifests are theirs.
    let sbatch = std::fs::read_to_string(root().join("deploy/slurm/sweep.sbatch")).unwrap();
    let n = sbatch
        .lines()
        .find_map(|l| l.strip_prefix("SHARDS="))
        .unwrap();
    assert!(section.contains(&format!(
        "`#SBATCH --array=0-{}`, `SHARDS={n}`",
        n.parse::<usize>().unwrap() - 1
    )));
    let job = std::fs::read_to_string(root().join("deploy/k8s/sweep-job.yaml")).unwrap();
    assert!(job.contains(&format!("completions: {n}\n")));
    assert!(section.contains(&format!("`SHARDS` = {n}")));
}

/// A sweep row is the optimiser's steady evaluation of the same design (one set of equations):
/// the study's start design gridded alone gives the fuel saved, capital and NPV of
/// `PlantObjective::steady_kpis`, bit for bit.
#[test]
fn a_sweep_row_is_the_optimisers_evaluation() {
    use airlube::optimise::problem::{DesignMap, PlantObjective};
    let dir = scratch("start-design");
    ok(&[
        "sweep",
        study().to_str().unwrap(),
        "--design-grid",
        "d_pipe_m=0.3:0.3:1,bleed_limit=0.2:0.2:1",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    let row = &airlube::sweep::rows::read_rows(&dir.join("samples.parquet")).unwrap()[0];
    let s = airlube::study::load(&study()).unwrap();
    let p =
        airlube::profile::load(&root().join("profiles/bulker60k_sample.toml"), &s.plant).unwrap();
    let start = airlube::design::Design::start(&s);
    let map = DesignMap::new(&s, start.assist_law);
    let (k, _) = PlantObjective::new(&s, &p, map).steady_kpis(&start);
    assert_eq!(row.values.0, [0.3, 0.2, 800.0, 10.0, 0.13, 300.0]);
    assert_eq!(row.fuel_saved_t, k.fuel_saved_t);
    assert_eq!(row.net_saving, k.net_saving);
    assert_eq!(row.capital_usd, k.capital_usd);
    assert_eq!(row.npv_usd, k.npv_usd);
}

/// Latin-hypercube and Sobol' sweeps do not depend on the thread count, and two shards of one
/// merge into the unsharded run.
#[test]
fn sampled_sweeps_are_deterministic() {
    for method in ["lhs", "sobol"] {
        let run = |name: &str, extra: &[&str]| {
            let d = scratch(&format!("{method}-{name}"));
            let study = study();
            let mut args = vec![
                "sweep",
                study.to_str().unwrap(),
                "--samples",
                "8",
                "--method",
                method,
                "--vary",
                "saturation_thickness_m=0.003:0.008",
                "--uncertain-samples",
                "3",
                "--quiet",
                "--out",
                d.to_str().unwrap(),
            ];
            args.extend_from_slice(extra);
            ok(&args);
            d
        };
        let one = run("t1", &["--threads", "1"]);
        let two = run("t2", &["--threads", "2"]);
        let a = run("s0", &["--shard", "0/2"]);
        let b = run("s1", &["--shard", "1/2"]);
        let m = scratch(&format!("{method}-merged"));
        ok(&[
            "merge",
            m.to_str().unwrap(),
            b.to_str().unwrap(),
            a.to_str().unwrap(),
        ]);
        for f in ["samples.parquet", "designs.parquet", "summary.json"] {
            let x = std::fs::read(one.join(f)).unwrap();
            assert!(
                x == std::fs::read(two.join(f)).unwrap(),
                "{method} {f}: threads"
            );
            assert!(
                x == std::fs::read(m.join(f)).unwrap(),
                "{method} {f}: merge"
            );
        }
    }
}

/// Output folders go through the output policy: a folder holding the study (or any folder with
/// files airlube did not write) is refused for `sweep` and for `merge`'s OUT, exit 2.
#[test]
fn output_folders_follow_the_policy() {
    let s = study();
    for out in ["studies", "."] {
        let r = airlube(&[
            "sweep",
            s.to_str().unwrap(),
            "--design-grid",
            "d_pipe_m=0.3:0.3:1",
            "--out",
            out,
        ]);
        assert_eq!(r.status.code(), Some(2), "{out}");
    }
    let shard = scratch("policy-shard");
    ok(&[
        "sweep",
        s.to_str().unwrap(),
        "--design-grid",
        "d_pipe_m=0.3:0.3:1",
        "--out",
        shard.to_str().unwrap(),
        "--quiet",
    ]);
    let r = airlube(&["merge", "studies", shard.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(2));
    let names: Vec<String> = std::fs::read_dir(root().join("studies"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        names.iter().all(|n| !n.starts_with(".airlube")),
        "{names:?}"
    );
}

/// A sweep that draws nothing at random (a grid without `--vary`) records no seed, so its
/// shards merge whatever `--seed` each was given; a sweep with `--vary` keeps its seed.
#[test]
fn the_seed_is_part_of_a_sweep_only_where_it_is_used() {
    let study = study();
    let study_str = || study.to_str().unwrap();
    let grid = ["--design-grid", "d_pipe_m=0.25:0.45:3", "--quiet"];
    let dirs: Vec<PathBuf> = [("0/2", "1"), ("1/2", "2")]
        .iter()
        .map(|(shard, seed)| {
            let d = scratch(&format!("unseeded-{}", &shard[..1]));
            let mut args = vec!["sweep", study_str(), "--shard", shard, "--seed", seed];
            args.extend(grid);
            args.extend(["--out", d.to_str().unwrap()]);
            let o = airlube(&args);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            d
        })
        .collect();
    let out = scratch("unseeded-merged");
    let o = airlube(&[
        "merge",
        out.to_str().unwrap(),
        dirs[0].to_str().unwrap(),
        dirs[1].to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary["spec"]["seed"].is_null(), "{}", summary["spec"]);
    let seeded = scratch("seeded");
    let mut args = vec!["sweep", study_str(), "--seed", "5"];
    args.extend(grid);
    args.extend([
        "--vary",
        "max_drag_reduction=0.5:0.7",
        "--out",
        seeded.to_str().unwrap(),
    ]);
    let o = airlube(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(seeded.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["spec"]["seed"], 5, "{}", summary["spec"]);
}
