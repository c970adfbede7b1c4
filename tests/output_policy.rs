//! The output-directory policy (`src/outdir/`): airlube writes, replaces and deletes
//! only files it created and recorded; anything else in an output folder is a refusal before any
//! work. Library-level cases first (fast), then the findings reproduced through the binary:
//! `--out` on a user's folder, on an input's folder, on `.`/`..`, on special files and links;
//! user folders named like old temporary siblings; concurrent runs; output errors (/dev/full,
//! closed pipes) and thread counts that used to panic or hang.

mod common;

use std::fs;
use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use airlube::outdir::{OutDir, OutputError, Publish};

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("output-policy", name)
        .canonicalize()
        .unwrap()
}

fn study_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml")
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

/// Names without airlube's bookkeeping (manifest, lock).
fn report_names(dir: &Path) -> Vec<String> {
    names(dir)
        .into_iter()
        .filter(|n| !n.starts_with(".airlube"))
        .collect()
}

/// A build writing `files` (name, content).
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

fn refused_with(r: Result<OutDir, OutputError>, mentions: &str) {
    match r {
        Ok(_) => panic!("accepted; expected a refusal mentioning `{mentions}`"),
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.contains(mentions), "`{mentions}` not in: {msg}");
            assert!(!msg.contains('\n'), "not one line: {msg}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Library level.

#[test]
fn a_new_folder_is_created_and_a_report_replaced_file_by_file() {
    let base = scratch("replace");
    let dir = base.join("rep");
    let mut out = OutDir::claim(&dir, &[], "test", false).unwrap();
    out.publish(Publish::Replace, build(&[("a.txt", "A1"), ("b.txt", "B1")]))
        .unwrap();
    assert_eq!(report_names(&dir), ["a.txt", "b.txt"]);
    drop(out);
    // Another airlube output inside (its own manifest) is kept; a replacement removes only
    // what the previous run recorded and did not write again.
    let nested = dir.join("profile");
    OutDir::claim(&nested, &[], "test", false)
        .unwrap()
        .publish(Publish::Replace, build(&[("x.txt", "X")]))
        .unwrap();
    let mut out = OutDir::claim(&dir, &[], "test", false).unwrap();
    out.publish(Publish::Replace, build(&[("b.txt", "B2"), ("c.txt", "C2")]))
        .unwrap();
    assert_eq!(report_names(&dir), ["b.txt", "c.txt", "profile"]);
    assert_eq!(fs::read_to_string(dir.join("b.txt")).unwrap(), "B2");
    assert_eq!(fs::read_to_string(nested.join("x.txt")).unwrap(), "X");
    // A merge keeps earlier files.
    out.publish(Publish::Merge, build(&[("d.txt", "D")]))
        .unwrap();
    assert_eq!(report_names(&dir), ["b.txt", "c.txt", "d.txt", "profile"]);
    drop(out);
    // Nothing was ever created beside the folder.
    assert_eq!(names(&base), ["rep"]);
    fs::remove_dir_all(&base).unwrap();
}

#[test]
fn a_folder_with_anything_else_is_refused_and_left_alone() {
    let base = scratch("foreign");
    let dir = base.join("d");
    fs::create_dir(&dir).unwrap();
    fs::write(dir.join("notes.txt"), "keep").unwrap();
    refused_with(
        OutDir::claim(&dir, &[], "test", false),
        "holds files airlube did not write (notes.txt)",
    );
    assert_eq!(names(&dir), ["notes.txt"], "the lock file was created");
    // A user's folder named like airlube's staging folders (no marker) is foreign too, and so is
    // a user's file in a folder airlube wrote before.
    let dir2 = base.join("d2");
    OutDir::claim(&dir2, &[], "test", false)
        .unwrap()
        .publish(Publish::Replace, build(&[("a.txt", "A")]))
        .unwrap();
    fs::create_dir(dir2.join(".airlube-stage-1-2-3")).unwrap();
    fs::write(dir2.join(".airlube-stage-1-2-3/thesis.tex"), "x").unwrap();
    refused_with(
        OutDir::claim(&dir2, &[], "test", false),
        ".airlube-stage-1-2-3",
    );
    assert!(dir2.join(".airlube-stage-1-2-3/thesis.tex").exists());
    fs::remove_dir_all(dir2.join(".airlube-stage-1-2-3")).unwrap();
    // A recorded file changed since is refused, not overwritten.
    fs::write(dir2.join("a.txt"), "edited by hand").unwrap();
    refused_with(
        OutDir::claim(&dir2, &[], "test", false),
        "changed since airlube wrote them (a.txt)",
    );
    assert_eq!(
        fs::read_to_string(dir2.join("a.txt")).unwrap(),
        "edited by hand"
    );
    // More foreign entries than are named: the count is given.
    let dir3 = base.join("d3");
    fs::create_dir(&dir3).unwrap();
    for i in 0..8 {
        fs::write(dir3.join(format!("f{i}")), "x").unwrap();
    }
    refused_with(OutDir::claim(&dir3, &[], "test", false), "and 3 more");
    fs::remove_dir_all(&base).unwrap();
}

#[test]
fn special_files_and_links_are_refused_or_followed_never_replaced() {
    let base = scratch("special");
    let fifo = base.join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let sock = base.join("sock");
    let _listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
    let file = base.join("file");
    fs::write(&file, "data").unwrap();
    let dangling = base.join("dangling");
    std::os::unix::fs::symlink(base.join("nowhere"), &dangling).unwrap();
    let to_file = base.join("to_file");
    std::os::unix::fs::symlink(&file, &to_file).unwrap();
    for (path, mentions) in [
        (&fifo, "FIFO"),
        (&sock, "socket"),
        (&file, "regular file"),
        (&dangling, "dangling"),
        (&to_file, "symbolic link to a regular file"),
        (&PathBuf::from("/dev/null"), "device"),
    ] {
        refused_with(OutDir::claim(path, &[], "test", false), mentions);
    }
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    assert!(fs::symlink_metadata(&sock).unwrap().file_type().is_socket());
    assert!(fs::symlink_metadata(&dangling)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(fs::read_to_string(&file).unwrap(), "data");
    // A link to a directory is followed: the files land in the target, the link stays a link.
    let target = base.join("target");
    fs::create_dir(&target).unwrap();
    let link = base.join("link");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    OutDir::claim(&link, &[], "test", false)
        .unwrap()
        .publish(Publish::Replace, build(&[("a.txt", "A")]))
        .unwrap();
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(report_names(&target), ["a.txt"]);
    // A missing parent is refused, not created.
    refused_with(
        OutDir::claim(&base.join("missing/rep"), &[], "test", false),
        "does not exist",
    );
    assert!(!base.join("missing").exists());
    fs::remove_dir_all(&base).unwrap();
}

#[test]
fn ancestors_of_inputs_are_refused() {
    let base = scratch("ancestors");
    let studies = base.join("studies");
    fs::create_dir(&studies).unwrap();
    let study = studies.join("s.toml");
    fs::write(&study, "x").unwrap();
    for dir in [&studies, &base] {
        refused_with(
            OutDir::claim(dir, &[&study], "test", false),
            "holds the input file",
        );
    }
    refused_with(
        OutDir::claim(Path::new("/"), &[], "test", false),
        "ancestors",
    );
    assert_eq!(names(&studies), ["s.toml"]);
    fs::remove_dir_all(&base).unwrap();
}

#[test]
fn a_second_claim_of_a_busy_folder_is_refused() {
    let base = scratch("busy");
    let dir = base.join("rep");
    let first = OutDir::claim(&dir, &[], "test", false).unwrap();
    refused_with(
        OutDir::claim(&dir, &[], "test", false),
        "another airlube run",
    );
    drop(first);
    assert!(OutDir::claim(&dir, &[], "test", false).is_ok());
    fs::remove_dir_all(&base).unwrap();
}

#[test]
fn a_failed_build_changes_nothing() {
    let base = scratch("failed");
    let dir = base.join("rep");
    let mut out = OutDir::claim(&dir, &[], "test", false).unwrap();
    out.publish(Publish::Replace, build(&[("a.txt", "A")]))
        .unwrap();
    let before = names(&dir);
    let err = out.publish(Publish::Replace, |stage: &Path| {
        fs::write(stage.join("a.txt"), "half").unwrap();
        Err(OutputError::Font {
            message: "injected".into(),
        })
    });
    assert!(err.is_err());
    assert_eq!(names(&dir), before, "a staging folder or file was left");
    assert_eq!(fs::read_to_string(dir.join("a.txt")).unwrap(), "A");
    fs::remove_dir_all(&base).unwrap();
}

/// A run killed while moving its files in leaves its publish recorded in the manifest; the next
/// claim completes it, and it removes staging folders of dead runs (recognised by their marker).
#[test]
fn an_interrupted_publish_is_completed_by_the_next_run() {
    let base = scratch("journal");
    let dir = base.join("rep");
    OutDir::claim(&dir, &[], "test", false)
        .unwrap()
        .publish(
            Publish::Replace,
            build(&[("old.txt", "O"), ("keep.txt", "K1")]),
        )
        .unwrap();
    // The state a SIGKILL between two renames leaves: the publish recorded in the manifest,
    // keep.txt already moved in, new.txt still staged.
    let manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join(".airlube-manifest.json")).unwrap())
            .unwrap();
    let stage = dir.join(".airlube-stage-999999-1-0");
    fs::create_dir(&stage).unwrap();
    fs::write(stage.join(".airlube-stage"), "").unwrap();
    fs::write(stage.join("new.txt"), "N").unwrap();
    fs::write(dir.join("keep.txt"), "K2").unwrap();
    let record = |text: &str| {
        use sha2::Digest;
        let hash: String = sha2::Sha256::digest(text.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        serde_json::json!({ "bytes": text.len(), "sha256": hash })
    };
    let pending = serde_json::json!({
        "format": manifest["format"],
        "command": "test",
        "files": manifest["files"],
        "publish": {
            "stage": ".airlube-stage-999999-1-0",
            "command": "test",
            "incoming": { "keep.txt": record("K2"), "new.txt": record("N") },
            "replace": true
        }
    });
    fs::write(dir.join(".airlube-manifest.json"), pending.to_string()).unwrap();
    // A dead run's unpublished staging folder.
    let dead = dir.join(".airlube-stage-999998-1-0");
    fs::create_dir(&dead).unwrap();
    fs::write(dead.join(".airlube-stage"), "").unwrap();
    fs::write(dead.join("partial.png"), "p").unwrap();
    // A run killed between creating its staging folder and writing the marker: an empty folder.
    fs::create_dir(dir.join(".airlube-stage-999997-1-0")).unwrap();
    let out = OutDir::claim(&dir, &[], "test", false).unwrap();
    assert_eq!(report_names(&dir), ["keep.txt", "new.txt"]);
    assert_eq!(
        names(&dir),
        [
            ".airlube-manifest.json",
            ".airlube.lock",
            "keep.txt",
            "new.txt"
        ]
    );
    let done: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join(".airlube-manifest.json")).unwrap())
            .unwrap();
    assert!(done.get("publish").is_none(), "{done}");
    assert_eq!(done["files"]["new.txt"], record("N"));
    drop(out);
    fs::remove_dir_all(&base).unwrap();
}

/// A journal is file content: one placed in a folder (the publish journal of earlier versions,
/// `.airlube-publish.json`) is a file airlube did not write, so the folder is refused and
/// nothing in it — a user's file, the lock — is overwritten, removed or created.
#[test]
fn a_crafted_journal_cannot_remove_or_overwrite_a_users_file() {
    let base = scratch("crafted");
    let dir = base.join("rep");
    OutDir::claim(&dir, &[], "test", false)
        .unwrap()
        .publish(Publish::Replace, build(&[("a.txt", "A")]))
        .unwrap();
    fs::remove_file(dir.join(".airlube.lock")).unwrap();
    fs::write(dir.join("thesis.tex"), "mine").unwrap();
    let stage = dir.join(".airlube-stage-1-1-1");
    fs::create_dir(&stage).unwrap();
    fs::write(stage.join(".airlube-stage"), "").unwrap();
    fs::write(stage.join("thesis.tex"), "overwritten").unwrap();
    for (moved, obsolete) in [(vec!["thesis.tex"], vec![]), (vec![], vec!["thesis.tex"])] {
        let journal = serde_json::json!({
            "format": "airlube-manifest-1",
            "stage": ".airlube-stage-1-1-1",
            "moved": moved,
            "obsolete": obsolete,
            "manifest": { "format": "airlube-manifest-1", "command": "test", "files": {} }
        });
        fs::write(dir.join(".airlube-publish.json"), journal.to_string()).unwrap();
        let before = names(&dir);
        refused_with(
            OutDir::claim(&dir, &[], "test", false),
            "did not write (.airlube-publish.json, thesis.tex)",
        );
        assert_eq!(fs::read_to_string(dir.join("thesis.tex")).unwrap(), "mine");
        assert_eq!(names(&dir), before, "the refused folder changed");
    }
    fs::remove_dir_all(&base).unwrap();
}

// ---------------------------------------------------------------------------------------------
// Through the binary.

fn airlube() -> Command {
    common::airlube()
}

fn run_in(cwd: &Path, args: &[&str]) -> (Output, Duration) {
    let start = Instant::now();
    let out = airlube()
        .current_dir(cwd)
        .args(args)
        .output()
        .expect("run airlube");
    (out, start.elapsed())
}

#[track_caller]
fn assert_refused_fast(out: &Output, took: Duration, what: &str, mentions: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{what}: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "{what}: {stderr}");
    assert!(
        stderr.contains(mentions),
        "{what}: `{mentions}` not in {stderr}"
    );
    assert!(out.stdout.is_empty(), "{what}: printed a result");
    // Refused before any work: the search takes seconds, loading the study milliseconds.
    assert!(took < Duration::from_secs(2), "{what}: took {took:?}");
}

/// Finding 1: `--out DIR` on a user's folder, on the study's folder, on `.` and `..`.
#[test]
fn out_on_a_users_or_the_studys_folder_is_refused_before_any_work() {
    let base = scratch("bin-out");
    let d = base.join("d");
    fs::create_dir(&d).unwrap();
    fs::write(d.join("notes.txt"), "keep").unwrap();
    let studies = base.join("studies");
    fs::create_dir(&studies).unwrap();
    let study = studies.join("bulker60k.toml");
    // The copied study names its profile relative to itself: copy that too.
    let text = fs::read_to_string(study_path()).unwrap();
    fs::write(&study, &text).unwrap();
    let profiles = base.join("profiles");
    fs::create_dir(&profiles).unwrap();
    for e in fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles")).unwrap() {
        let e = e.unwrap();
        fs::copy(e.path(), profiles.join(e.file_name())).unwrap();
    }
    let work = base.join("work");
    fs::create_dir(&work).unwrap();
    for cmd in ["optimise", "evaluate", "simulate"] {
        for (out, mentions) in [
            ("../d", "did not write (notes.txt)"),
            ("../studies", "holds the input file"),
            ("../profiles", "holds the input file"),
            (".", "current directory"),
            ("..", "current directory"),
            ("/", "current directory"),
        ] {
            if cmd == "simulate" && out == "../profiles" {
                continue; // simulate reads no profile
            }
            let mut args = vec![cmd, s(&study), "--out", out];
            if cmd == "simulate" {
                args.extend(["--scenario", "on_n_droop"]);
            }
            let (o, took) = run_in(&work, &args);
            assert_refused_fast(&o, took, &format!("{cmd} --out {out}"), mentions);
        }
    }
    assert_eq!(names(&d), ["notes.txt"]);
    assert_eq!(names(&studies), ["bulker60k.toml"]);
    assert_eq!(names(&work), Vec::<String>::new());
    fs::remove_dir_all(&base).unwrap();
}

/// Finding 3: special files given as `--out` are refused and left as they were.
#[test]
fn out_on_special_files_is_refused() {
    let base = scratch("bin-special");
    let fifo = base.join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let sock = base.join("sock");
    let _l = std::os::unix::net::UnixListener::bind(&sock).unwrap();
    let dangling = base.join("dangling");
    std::os::unix::fs::symlink(base.join("nowhere"), &dangling).unwrap();
    let study = study_path();
    for (path, mentions) in [
        (fifo.as_path(), "FIFO"),
        (sock.as_path(), "socket"),
        (dangling.as_path(), "dangling"),
        (Path::new("/dev/null"), "device"),
    ] {
        let (o, took) = run_in(&base, &["optimise", s(&study), "--out", s(path), "--quiet"]);
        assert_refused_fast(&o, took, &format!("--out {}", path.display()), mentions);
    }
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    assert!(fs::symlink_metadata(&sock).unwrap().file_type().is_socket());
    assert!(fs::symlink_metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    assert_eq!(names(&base), ["dangling", "fifo", "sock"]);
    fs::remove_dir_all(&base).unwrap();
}

/// The files of a complete report: every recorded file present with its recorded size.
fn assert_complete_report(dir: &Path) {
    let manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join(".airlube-manifest.json")).unwrap())
            .unwrap();
    let files = manifest["files"].as_object().unwrap();
    for required in ["summary.json", "summary.md", "index.html", "designs.csv"] {
        assert!(files.contains_key(required), "{required} not recorded");
    }
    for (name, rec) in files {
        let len = fs::metadata(dir.join(name))
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .len();
        assert_eq!(Some(len), rec["bytes"].as_u64(), "{name}: size");
    }
    let listed: Vec<&String> = files.keys().collect();
    for n in report_names(dir) {
        assert!(listed.contains(&&n), "{n} not recorded");
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(dir.join("summary.json")).unwrap()).unwrap();
    assert!(summary.get("wall_s").is_some());
}

/// Finding 4: concurrent runs on one folder never interleave: the lock lets one write and the
/// others refuse (exit 2) at once; the published report is always complete. Folders beside the
/// report named like the temporary siblings older versions used are never touched.
#[test]
fn concurrent_runs_never_publish_a_partial_report() {
    let base = scratch("concurrent");
    let dir = base.join("rep");
    for decoy in [".rep.old-1", ".rep.tmp-1"] {
        fs::create_dir(base.join(decoy)).unwrap();
        fs::write(base.join(decoy).join("thesis.tex"), "mine").unwrap();
    }
    let study = study_path();
    for (trial, runs) in [(0, 2), (1, 3), (2, 3)] {
        let children: Vec<_> = (0..runs)
            .map(|_| {
                airlube()
                    .args(["optimise", s(&study), "--out", s(&dir), "--quiet"])
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        let mut codes = Vec::new();
        for mut c in children {
            let status = c.wait().unwrap();
            let mut err = String::new();
            c.stderr.take().unwrap().read_to_string(&mut err).unwrap();
            match status.code() {
                Some(0) => {}
                Some(2) => assert!(err.contains("another airlube run"), "{err}"),
                other => panic!("trial {trial}: exit {other:?}: {err}"),
            }
            codes.push(status.code().unwrap());
        }
        assert!(
            codes.contains(&0),
            "trial {trial}: no run succeeded: {codes:?}"
        );
        assert_complete_report(&dir);
        eprintln!("trial {trial}: {runs} concurrent runs, exit codes {codes:?}");
    }
    for decoy in [".rep.old-1", ".rep.tmp-1"] {
        assert_eq!(
            fs::read_to_string(base.join(decoy).join("thesis.tex")).unwrap(),
            "mine"
        );
    }
    assert_eq!(names(&base), [".rep.old-1", ".rep.tmp-1", "rep"]);
    fs::remove_dir_all(&base).unwrap();
}

/// Finding 5: a full device or a closed pipe on standard output is exit 1 with at most one line,
/// never a panic (exit 101), for every command.
#[test]
fn output_errors_are_exit_codes_not_panics() {
    let base = scratch("stdout");
    let study = study_path();
    let commands: Vec<Vec<String>> = vec![
        vec![
            "steady",
            s(&study),
            "--condition",
            "laden",
            "--speed-kn",
            "13",
            "--json",
        ],
        vec![
            "steady",
            s(&study),
            "--condition",
            "laden",
            "--speed-kn",
            "13",
        ],
        vec!["evaluate", s(&study), "--json"],
        vec!["simulate", s(&study), "--scenario", "on_n_droop"],
        vec!["optimise", s(&study), "--json", "--out", "rep"],
    ]
    .into_iter()
    .map(|v| v.into_iter().map(String::from).collect())
    .collect();
    for cmd in &commands {
        let full = fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = airlube()
            .current_dir(&base)
            .args(cmd)
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{cmd:?} > /dev/full: {err}");
        assert!(err.contains("No space left"), "{cmd:?}: {err}");
        assert!(!err.contains("panicked"), "{cmd:?}: {err}");
        // A reader that has gone away: the pipe's read end is closed before the run starts.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = airlube()
            .current_dir(&base)
            .args(cmd)
            .stdout(writer)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{cmd:?} | closed: {err}");
        assert!(!err.contains("panicked"), "{cmd:?}: {err}");
    }
    fs::remove_dir_all(&base).unwrap();
}

/// Finding 5, standard error: messages to a full or closed standard error are dropped, and the
/// exit code still tells what happened (2 for a refusal, 0 for a result), never 101 (a panic).
#[test]
fn a_full_or_closed_standard_error_is_not_a_panic() {
    let base = scratch("stderr");
    let study = study_path();
    for (args, code) in [
        (vec!["optimise", s(&study), "--threads", "0"], 2),
        (
            vec![
                "steady",
                s(&study),
                "--condition",
                "nowhere",
                "--speed-kn",
                "13",
            ],
            2,
        ),
        (vec!["evaluate", s(&study), "--json"], 0),
    ] {
        let full = fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = airlube()
            .current_dir(&base)
            .args(&args)
            .stdout(Stdio::null())
            .stderr(full)
            .status()
            .unwrap();
        assert_eq!(o.code(), Some(code), "{args:?} 2> /dev/full");
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let status = airlube()
            .current_dir(&base)
            .args(&args)
            .stdout(Stdio::null())
            .stderr(writer)
            .status()
            .unwrap();
        assert_eq!(status.code(), Some(code), "{args:?} 2> closed pipe");
    }
    fs::remove_dir_all(&base).unwrap();
}

/// Finding 5 and 6: thread counts out of range are refused at once.
#[test]
fn thread_counts_are_bounded() {
    let base = scratch("threads");
    let study = study_path();
    let (o, took) = run_in(
        &base,
        &["optimise", s(&study), "--threads", "100000", "--quiet"],
    );
    assert_refused_fast(&o, took, "--threads 100000", "allowed: 1–256");
    let (o, took) = run_in(&base, &["optimise", s(&study), "--threads", "0", "--quiet"]);
    assert_refused_fast(&o, took, "--threads 0", "allowed: 1–256");
    let start = Instant::now();
    let o = airlube()
        .current_dir(&base)
        .env("RAYON_NUM_THREADS", "100000")
        .args([
            "steady",
            s(&study),
            "--condition",
            "laden",
            "--speed-kn",
            "13",
        ])
        .output()
        .unwrap();
    assert_refused_fast(
        &o,
        start.elapsed(),
        "RAYON_NUM_THREADS=100000",
        "RAYON_NUM_THREADS",
    );
    assert_eq!(names(&base), Vec::<String>::new());
    fs::remove_dir_all(&base).unwrap();
}

/// `write_new` (the single-file writer of `calibrate` and `new`) creates a missing file and
/// refuses an existing one of any kind, leaving it and the folder untouched.
#[test]
fn write_new_never_replaces() {
    let dir = scratch("write-new");
    let target = dir.join("study.toml");
    airlube::outdir::write_new(&target, b"a = 1\n").unwrap();
    assert_eq!(fs::read(&target).unwrap(), b"a = 1\n");
    let err = airlube::outdir::write_new(&target, b"b = 2\n").unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::AlreadyExists);
    assert_eq!(fs::read(&target).unwrap(), b"a = 1\n");
    let sub = dir.join("folder");
    fs::create_dir(&sub).unwrap();
    assert!(airlube::outdir::write_new(&sub, b"x").is_err());
    std::os::unix::fs::symlink(dir.join("absent"), dir.join("dangling")).unwrap();
    assert!(airlube::outdir::write_new(&dir.join("dangling"), b"x").is_err());
    assert!(!dir.join("absent").exists());
    assert_eq!(names(&dir), ["dangling", "folder", "study.toml"]);
}
