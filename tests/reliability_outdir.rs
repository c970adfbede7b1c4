//! The hostile-pass findings of issue 21 on output folders and `merge`, each reproduced as it was
//! found (they failed on the code before the fix) and checked to be refused, or harmless:
//!
//! * "Why" 2: a lock that is a symbolic link (with any `.airlube-publish.json` present) was
//!   followed and created a file outside the folder; a FIFO lock hung the run for ever; a
//!   garbage journal left `.airlube.lock` in a user's folder.
//! * "Why" 3: a folder moved away and replaced by a link to another folder during a run had that
//!   other folder's `summary.md` and `summary.json` overwritten.
//! * "Why" 7: a crafted journal deleted a file no manifest recorded.
//! * Item 9: a marked staging folder holding a sub-folder lost its marker and was refused ever
//!   after.
//! * "Why" 4 and 5: `merge` into another sweep's shard folder deleted its files; a tampered
//!   partition (rewritten with the project's own Parquet writer, its metadata kept) went into the
//!   merged results, and NaN values were chosen as the robust design.
//! * "Why" 6: `calibrate --out R/calibration.json --report R` wrote the study, then overwrote it.
//!
//! Also: `merge --out DIR` (the positional OUT kept as an alias), and an unsharded sweep writes no
//! shard files.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use airlube::outdir::{OutDir, OutputError, Publish};

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("reliability-outdir", name)
        .canonicalize()
        .unwrap()
}

fn study() -> PathBuf {
    common::root().join("studies/bulker60k.toml")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs the binary with `args`, killing it (and failing) if it has not ended within `limit`:
/// a run that waits for ever on a FIFO is a failure, not a hung test.
fn run_within(args: &[&str], limit: Duration) -> Output {
    let mut child = common::airlube()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            child.kill().unwrap();
            let _ = child.wait();
            panic!("airlube {args:?} still running after {limit:?}: it hangs");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.wait_with_output().unwrap()
}

/// An exit-2 refusal in one line mentioning `mentions`.
#[track_caller]
fn assert_refused(o: &Output, mentions: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(mentions), "`{mentions}` not in {err}");
}

fn build<'a>(
    files: &'a [(&'a str, &'a str)],
) -> impl FnOnce(&Path) -> Result<(), OutputError> + 'a {
    move |stage: &Path| {
        for (n, c) in files {
            fs::write(stage.join(n), c).unwrap();
        }
        Ok(())
    }
}

fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Makes the lock file of a case at the path it is given.
type MakeLock<'a> = dyn Fn(&Path) + 'a;

const EVALUATE_LIMIT: Duration = Duration::from_secs(60);

/// "Why" 2: `mkdir d; echo x > d/.airlube-publish.json; ln -s OUTSIDE/new d/.airlube.lock;
/// airlube evaluate S --out d` created OUTSIDE/new. A lock that is a link (with or without a
/// journal) is refused and never followed; a FIFO lock, or a link to one, is refused at once,
/// never waited on; a garbage journal is a file airlube did not write, so the folder is refused
/// and nothing — no lock, no manifest — is created in it.
#[test]
fn a_linked_or_fifo_lock_is_refused_never_followed_or_waited_on() {
    let base = scratch("lock");
    let outside = base.join("outside");
    fs::create_dir(&outside).unwrap();
    let fifo = base.join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let cases: [(&str, bool, &MakeLock<'_>); 4] = [
        ("link-with-journal", true, &|lock| {
            std::os::unix::fs::symlink(outside.join("new"), lock).unwrap()
        }),
        ("link", false, &|lock| {
            std::os::unix::fs::symlink(outside.join("new"), lock).unwrap()
        }),
        ("fifo-lock", false, &|lock| {
            assert!(Command::new("mkfifo").arg(lock).status().unwrap().success())
        }),
        ("link-to-fifo", false, &|lock| {
            std::os::unix::fs::symlink(&fifo, lock).unwrap()
        }),
    ];
    for (name, journal, make_lock) in cases {
        let d = base.join(name);
        fs::create_dir(&d).unwrap();
        if journal {
            fs::write(d.join(".airlube-publish.json"), "x\n").unwrap();
        }
        make_lock(&d.join(".airlube.lock"));
        let before = names(&d);
        let o = run_within(&["evaluate", s(&study()), "--out", s(&d)], EVALUATE_LIMIT);
        assert_refused(&o, "output directory");
        assert_eq!(names(&d), before, "{name}: the folder changed");
        assert_eq!(
            names(&outside),
            Vec::<String>::new(),
            "{name}: wrote outside"
        );
    }
    // A garbage journal alone: refused by name, and the user's folder gets no lock file.
    let d = base.join("garbage-journal");
    fs::create_dir(&d).unwrap();
    fs::write(d.join(".airlube-publish.json"), "{ not json").unwrap();
    let o = run_within(&["evaluate", s(&study()), "--out", s(&d)], EVALUATE_LIMIT);
    assert_refused(&o, ".airlube-publish.json");
    assert_eq!(names(&d), [".airlube-publish.json"]);
    fs::remove_dir_all(&base).unwrap();
}

/// "Why" 7: a folder holding `notes.txt` and a journal with `obsolete: ["notes.txt"]` whose own
/// new manifest lists the file's real SHA-256 lost the file. The journal is no authority: only
/// the folder's existing manifest is, and it does not record `notes.txt`.
#[test]
fn a_crafted_journal_cannot_delete_an_unrecorded_file() {
    let base = scratch("crafted");
    let d = base.join("rep");
    OutDir::claim(&d, &[], "test", false)
        .unwrap()
        .publish(Publish::Replace, build(&[("a.txt", "A")]))
        .unwrap();
    fs::write(d.join("notes.txt"), "mine").unwrap();
    let record = serde_json::json!({ "bytes": 4, "sha256": sha256_hex(b"mine") });
    let journal = serde_json::json!({
        "format": "airlube-manifest-1",
        "stage": ".airlube-stage-1-1-1",
        "moved": [],
        "obsolete": ["notes.txt"],
        "manifest": {
            "format": "airlube-manifest-1",
            "command": "test",
            "files": { "notes.txt": record }
        }
    });
    fs::write(d.join(".airlube-publish.json"), journal.to_string()).unwrap();
    let before = names(&d);
    let e = OutDir::claim(&d, &[], "test", false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("notes.txt"), "{e}");
    assert_eq!(fs::read_to_string(d.join("notes.txt")).unwrap(), "mine");
    assert_eq!(names(&d), before);
    // Through the binary, too.
    let o = run_within(&["evaluate", s(&study()), "--out", s(&d)], EVALUATE_LIMIT);
    assert_refused(&o, "notes.txt");
    assert_eq!(fs::read_to_string(d.join("notes.txt")).unwrap(), "mine");
    fs::remove_dir_all(&base).unwrap();
}

/// A publish recorded in the manifest (the state a run killed mid-publish leaves) moves in,
/// replaces and removes only what that manifest records: an incoming name whose file holds
/// neither its old nor its incoming content is refused, and nothing moves.
#[test]
fn a_recorded_publish_replaces_only_recorded_content() {
    let base = scratch("pending");
    let d = base.join("rep");
    OutDir::claim(&d, &[], "test", false)
        .unwrap()
        .publish(Publish::Replace, build(&[("a.txt", "A")]))
        .unwrap();
    let stage = d.join(".airlube-stage-1-1-1");
    fs::create_dir(&stage).unwrap();
    fs::write(stage.join(".airlube-stage"), "").unwrap();
    fs::write(stage.join("thesis.tex"), "overwritten").unwrap();
    fs::write(d.join("thesis.tex"), "mine").unwrap();
    let rec = |t: &str| serde_json::json!({ "bytes": t.len(), "sha256": sha256_hex(t.as_bytes()) });
    let manifest = serde_json::json!({
        "format": "airlube-manifest-1",
        "command": "test",
        "files": { "a.txt": rec("A") },
        "publish": {
            "stage": ".airlube-stage-1-1-1",
            "command": "test",
            "incoming": { "thesis.tex": rec("overwritten") },
            "replace": true
        }
    });
    fs::write(d.join(".airlube-manifest.json"), manifest.to_string()).unwrap();
    let e = OutDir::claim(&d, &[], "test", false)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("changed since airlube wrote them (thesis.tex)"),
        "{e}"
    );
    assert_eq!(fs::read_to_string(d.join("thesis.tex")).unwrap(), "mine");
    assert_eq!(fs::read_to_string(d.join("a.txt")).unwrap(), "A");
    // Once the user's file is moved away, the recorded publish completes.
    fs::remove_file(d.join("thesis.tex")).unwrap();
    drop(OutDir::claim(&d, &[], "test", false).unwrap());
    assert_eq!(
        names(&d),
        [".airlube-manifest.json", ".airlube.lock", "thesis.tex"]
    );
    assert_eq!(
        fs::read_to_string(d.join("thesis.tex")).unwrap(),
        "overwritten"
    );
    fs::remove_dir_all(&base).unwrap();
}

/// Item 9: a marked staging folder holding a sub-folder lost its marker (its regular files and
/// marker were removed, the folder could not be) and was refused ever after as a stranger's.
/// Now nothing in it is touched, the refusal names the sub-folder, and once it is moved away the
/// next claim removes the staging folder.
#[test]
fn a_staging_folder_with_a_sub_folder_keeps_its_marker() {
    let base = scratch("stage-sub");
    let d = base.join("rep");
    OutDir::claim(&d, &[], "test", false)
        .unwrap()
        .publish(Publish::Replace, build(&[("a.txt", "A")]))
        .unwrap();
    let stage = d.join(".airlube-stage-1-2-3");
    fs::create_dir_all(stage.join("sub")).unwrap();
    fs::write(stage.join(".airlube-stage"), "").unwrap();
    fs::write(stage.join("partial.png"), "p").unwrap();
    for _ in 0..2 {
        let e = OutDir::claim(&d, &[], "test", false)
            .unwrap_err()
            .to_string();
        assert!(e.contains(".airlube-stage-1-2-3/sub"), "{e}");
        assert_eq!(names(&stage), [".airlube-stage", "partial.png", "sub"]);
    }
    fs::remove_dir(stage.join("sub")).unwrap();
    drop(OutDir::claim(&d, &[], "test", false).unwrap());
    assert_eq!(
        names(&d),
        [".airlube-manifest.json", ".airlube.lock", "a.txt"]
    );
    fs::remove_dir_all(&base).unwrap();
}

/// Writes a report with a `summary.md` and `summary.json` of its own into `victim`.
fn victim_folder(base: &Path) -> PathBuf {
    let victim = base.join("victim");
    fs::create_dir(&victim).unwrap();
    fs::write(victim.join("summary.md"), "the victim's summary").unwrap();
    fs::write(victim.join("summary.json"), "{\"victim\": true}").unwrap();
    victim
}

fn assert_victim_intact(victim: &Path) {
    assert_eq!(names(victim), ["summary.json", "summary.md"]);
    assert_eq!(
        fs::read_to_string(victim.join("summary.md")).unwrap(),
        "the victim's summary"
    );
    assert_eq!(
        fs::read_to_string(victim.join("summary.json")).unwrap(),
        "{\"victim\": true}"
    );
}

/// "Why" 3, at library level: claim OUT, then `mv OUT OUT.old; ln -s VICTIM OUT`, then publish.
/// The folder is held by its handle: the report lands in OUT.old, VICTIM is untouched.
#[test]
fn a_folder_swapped_after_the_claim_is_not_followed() {
    let base = scratch("swap-lib");
    let out = base.join("out");
    OutDir::claim(&out, &[], "test", false)
        .unwrap()
        .publish(Publish::Replace, build(&[("summary.md", "old")]))
        .unwrap();
    let victim = victim_folder(&base);
    let mut claimed = OutDir::claim(&out, &[], "test", false).unwrap();
    fs::rename(&out, base.join("out.old")).unwrap();
    std::os::unix::fs::symlink(&victim, &out).unwrap();
    claimed
        .publish(
            Publish::Replace,
            build(&[("summary.md", "new"), ("summary.json", "{}")]),
        )
        .unwrap();
    drop(claimed);
    assert_victim_intact(&victim);
    let old = base.join("out.old");
    assert_eq!(fs::read_to_string(old.join("summary.md")).unwrap(), "new");
    assert_eq!(fs::read_to_string(old.join("summary.json")).unwrap(), "{}");
    fs::remove_dir_all(&base).unwrap();
}

/// "Why" 3 through the binary: with a prior report in OUT, start `optimise --threads 1 --out
/// OUT`, and while it searches `mv OUT OUT.old; ln -s VICTIM OUT`. The run completes its report
/// in the folder it claimed (OUT.old); VICTIM is untouched.
#[test]
fn an_optimise_run_whose_folder_is_swapped_never_writes_into_the_new_target() {
    let base = scratch("swap-bin");
    let out = base.join("out");
    let first = run_within(
        &["optimise", s(&study()), "--out", s(&out), "--quiet"],
        Duration::from_secs(300),
    );
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let victim = victim_folder(&base);
    let mut child = common::airlube()
        .args([
            "optimise",
            s(&study()),
            "--threads",
            "1",
            "--out",
            s(&out),
            "--quiet",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The claim takes milliseconds, the single-threaded search seconds.
    std::thread::sleep(Duration::from_millis(400));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the run ended before the swap: the test checks nothing"
    );
    fs::rename(&out, base.join("out.old")).unwrap();
    std::os::unix::fs::symlink(&victim, &out).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_victim_intact(&victim);
    let old = base.join("out.old");
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(old.join("summary.json")).unwrap()).unwrap();
    assert!(summary.get("wall_s").is_some());
    assert!(!names(&old).iter().any(|n| n.starts_with(".airlube-stage-")));
    fs::remove_dir_all(&base).unwrap();
}

// ---------------------------------------------------------------------------------------------
// merge.

/// A small grid sweep (3 designs, no transients) of the shipped study into `dir`.
fn sweep(dir: &Path, extra: &[&str]) -> Output {
    let study = study();
    let mut args = vec![
        "sweep",
        s(&study),
        "--design-grid",
        "d_pipe_m=0.25:0.45:3",
        "--quiet",
        "--out",
        s(dir),
    ];
    args.extend_from_slice(extra);
    let o = run_within(&args, Duration::from_secs(120));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// Two shards of the small sweep, and the unsharded run.
fn shards(base: &Path) -> (PathBuf, PathBuf, PathBuf) {
    let (a, b, full) = (base.join("s0"), base.join("s1"), base.join("full"));
    sweep(&a, &["--shard", "0/2"]);
    sweep(&b, &["--shard", "1/2"]);
    sweep(&full, &[]);
    (a, b, full)
}

fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    names(dir)
        .into_iter()
        .filter(|n| n != ".airlube.lock")
        .map(|n| {
            let b = fs::read(dir.join(&n)).unwrap();
            (n, b)
        })
        .collect()
}

/// Issue 24 item 5: `merge --out DIR` like every other command (the positional OUT stays an
/// alias) gives the unsharded run's tables; an unsharded sweep writes no shard files.
#[test]
fn merge_takes_out_and_an_unsharded_sweep_writes_no_shard_files() {
    let base = scratch("merge-out");
    let (a, b, full) = shards(&base);
    for f in ["partition.parquet", "partition.csv", "shard.json"] {
        assert!(!full.join(f).exists(), "the unsharded sweep wrote {f}");
        assert!(a.join(f).is_file(), "shard 0/2 lacks {f}");
    }
    let m1 = base.join("m1");
    let m2 = base.join("m2");
    for args in [
        vec!["merge", "--out", s(&m1), s(&b), s(&a)],
        vec!["merge", s(&m2), s(&a), s(&b)],
    ] {
        let o = run_within(&args, Duration::from_secs(60));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    for f in [
        "samples.parquet",
        "designs.parquet",
        "designs.csv",
        "summary.json",
    ] {
        let want = fs::read(full.join(f)).unwrap();
        assert!(fs::read(m1.join(f)).unwrap() == want, "{f}: merge --out");
        assert!(fs::read(m2.join(f)).unwrap() == want, "{f}: merge OUT");
    }
    // Merging again into its own earlier output is allowed.
    let o = run_within(
        &["merge", "--out", s(&m1), s(&a), s(&b)],
        Duration::from_secs(60),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // `--out` without shards, or the old form with OUT alone, is refused.
    let o = run_within(&["merge", s(&m1)], Duration::from_secs(60));
    assert_refused(&o, "--out");
    fs::remove_dir_all(&base).unwrap();
}

/// "Why" 4: `airlube merge A s0 s1` where A is a shard of a different sweep or an unsharded
/// sweep folder deleted A's files. OUT must be empty, new or an earlier merge's output; OUT
/// inside a shard folder is refused too. Nothing in A changes.
#[test]
fn merge_refuses_an_out_that_is_not_its_own() {
    let base = scratch("merge-into");
    let (a, b, full) = shards(&base);
    let other = base.join("other");
    sweep(&other, &["--shard", "0/3"]);
    for (out, mentions) in [
        (&other, "not of an earlier `airlube merge`"),
        (&full, "not of an earlier `airlube merge`"),
        (&a, "is the shard folder"),
    ] {
        let before = snapshot(out);
        let o = run_within(
            &["merge", "--out", s(out), s(&a), s(&b)],
            Duration::from_secs(60),
        );
        assert_refused(&o, mentions);
        assert_eq!(snapshot(out), before, "{}: changed", out.display());
        // The positional form is the same command.
        let o = run_within(&["merge", s(out), s(&a), s(&b)], Duration::from_secs(60));
        assert_refused(&o, mentions);
        assert_eq!(snapshot(out), before, "{}: changed", out.display());
    }
    let inside = a.join("merged");
    let o = run_within(
        &["merge", "--out", s(&inside), s(&a), s(&b)],
        Duration::from_secs(60),
    );
    assert_refused(&o, "lies inside the shard folder");
    assert!(!inside.exists());
    // An unsharded sweep is not a shard.
    let m = base.join("m");
    let o = run_within(
        &["merge", "--out", s(&m), s(&full)],
        Duration::from_secs(60),
    );
    assert_refused(&o, "not a shard of `airlube sweep --shard K/N`");
    assert!(!m.exists());
    fs::remove_dir_all(&base).unwrap();
}

/// Rewrites the partition of `shard` with the project's own Parquet writer (the provenance
/// metadata is not part of the rows: what matters is that the table reads back as a valid
/// partition), changing one row's values with `change`.
fn tamper(shard: &Path, change: impl Fn(&mut airlube::sweep::rows::Row)) {
    let path = shard.join("partition.parquet");
    let mut rows = airlube::sweep::rows::read_rows(&path).unwrap();
    change(&mut rows[0]);
    let tmp = scratch("tamper");
    airlube::sweep::rows::write_rows(&rows, &tmp, "partition", &[]).unwrap();
    fs::copy(tmp.join("partition.parquet"), &path).unwrap();
    assert_eq!(
        airlube::sweep::rows::read_rows(&path).unwrap().len(),
        rows.len()
    );
    fs::remove_dir_all(&tmp).unwrap();
}

/// Rewrites the record of `name` in the manifest of `dir` to the file's current size and hash
/// (a tamperer who also forges the manifest).
fn forge_manifest(dir: &Path, name: &str) {
    let path = dir.join(".airlube-manifest.json");
    let mut m: serde_json::Value = serde_json::from_slice(&fs::read(&path).unwrap()).unwrap();
    let bytes = fs::read(dir.join(name)).unwrap();
    m["files"][name] = serde_json::json!({ "bytes": bytes.len(), "sha256": sha256_hex(&bytes) });
    fs::write(&path, m.to_string()).unwrap();
}

/// "Why" 5: a partition rewritten (metadata kept) with a fuel value of 99999 went into
/// `designs.csv` and `summary.json`; NaN and infinite values printed "capital NaN USD" and the
/// NaN design was chosen as robust. Every shard's files are checked against its manifest's
/// SHA-256, and every value must be finite; the refusal names the shard, and no output is made.
#[test]
fn merge_refuses_tampered_or_non_finite_shards_naming_the_shard() {
    let base = scratch("merge-tamper");
    let (a, b, _) = shards(&base);
    let m = base.join("m");
    let merge = || {
        run_within(
            &["merge", "--out", s(&m), s(&a), s(&b)],
            Duration::from_secs(60),
        )
    };
    tamper(&b, |r| r.fuel_saved_t = 99999.0);
    let o = merge();
    assert_refused(&o, &format!("{}", b.join("partition.parquet").display()));
    assert_refused(&o, "changed since airlube wrote it");
    assert!(!m.exists(), "a refused merge made its output folder");
    for (value, what) in [
        (f64::NAN, "NaN"),
        (f64::INFINITY, "inf"),
        (f64::NEG_INFINITY, "-inf"),
    ] {
        tamper(&b, |r| r.capital_usd = value);
        forge_manifest(&b, "partition.parquet");
        let o = merge();
        assert_refused(&o, &format!("{}: shard 1/2", b.display()));
        assert_refused(&o, "capital_usd is not a finite number");
        assert!(
            !String::from_utf8_lossy(&o.stdout).contains("NaN"),
            "{what}: printed a NaN result"
        );
        assert!(
            !m.exists(),
            "{what}: a refused merge made its output folder"
        );
    }
    // A forged shard record is caught by its hash as well.
    let record = b.join("shard.json");
    let text = fs::read_to_string(&record).unwrap();
    fs::write(&record, text.replace("\"shard\": 1", "\"shard\": 0")).unwrap();
    let o = merge();
    assert_refused(&o, &format!("{}", record.display()));
    fs::remove_dir_all(&base).unwrap();
}

// ---------------------------------------------------------------------------------------------
// Outputs colliding with each other or with an input.

/// "Why" 6: `calibrate --out R/calibration.json --report R` wrote the calibrated study, then
/// replaced it with the report's `calibration.json` (exit 0). A new study file inside the report
/// folder is refused before any work, and nothing is created; so is a report folder holding an
/// input.
#[test]
fn colliding_outputs_are_refused_before_any_work() {
    let base = scratch("collide");
    let csv = common::root().join("studies/examples/engine_6s50mec.csv");
    let report = base.join("R");
    let calibrate = |out: &Path, report: &Path| {
        run_within(
            &[
                "calibrate",
                s(&study()),
                "--engine-data",
                s(&csv),
                "--out",
                s(out),
                "--report",
                s(report),
            ],
            Duration::from_secs(60),
        )
    };
    for out in [report.join("calibration.json"), report.join("new.toml")] {
        let o = calibrate(&out, &report);
        assert_refused(&o, "lies inside --report");
        assert!(
            !report.exists(),
            "{}: created the report folder",
            out.display()
        );
    }
    fs::create_dir(&report).unwrap();
    let o = calibrate(&report.join("calibration.json"), &report);
    assert_refused(&o, "lies inside --report");
    assert_eq!(names(&report), Vec::<String>::new());
    // The report folder may not hold an input: the engine data's folder.
    let data = base.join("data");
    fs::create_dir(&data).unwrap();
    fs::copy(&csv, data.join("engine.csv")).unwrap();
    let o = run_within(
        &[
            "calibrate",
            s(&study()),
            "--engine-data",
            s(&data.join("engine.csv")),
            "--out",
            s(&base.join("new.toml")),
            "--report",
            s(&data),
        ],
        Duration::from_secs(60),
    );
    assert_refused(&o, "holds the input file");
    assert_eq!(names(&data), ["engine.csv"]);
    assert!(!base.join("new.toml").exists());
    // `--out` on the study's own folder, for every command writing a folder.
    let studies = common::root().join("studies");
    for args in [
        vec!["evaluate", s(&study()), "--out", s(&studies)],
        vec![
            "sweep",
            s(&study()),
            "--design-grid",
            "d_pipe_m=0.3:0.3:1",
            "--out",
            s(&studies),
        ],
    ] {
        let o = run_within(&args, Duration::from_secs(60));
        assert_refused(&o, "holds the input file");
    }
    assert!(!names(&studies).iter().any(|n| n.starts_with(".airlube")));
    fs::remove_dir_all(&base).unwrap();
}
