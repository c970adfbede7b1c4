//! `--set KEY=VALUE` (src/study/overrides.rs): an override gives exactly the study of the file
//! edited by hand, is validated like the file (ranges, unknown keys, types), keeps the file's
//! line numbers in errors, and reaches every command; the report records it.

use std::path::{Path, PathBuf};
use std::process::Command;

use airlube::study::overrides::{apply, shift_line, Override};
use airlube::study::{self, load_with};

fn study_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml")
}

fn text() -> String {
    std::fs::read_to_string(study_path()).unwrap()
}

fn set(arg: &str) -> Override {
    Override::parse(arg).unwrap()
}

/// The study with `--set` equals the study whose file was edited by hand the same way.
#[test]
fn an_override_is_the_hand_edited_file() {
    let path = study_path();
    let cases = [
        (
            "economics.fuel_price_usd_per_t=700",
            "fuel_price_usd_per_t = 650.0 ",
            "fuel_price_usd_per_t = 700 ",
        ),
        (
            "condition.laden.draft_m=12.5",
            "draft_m = 13.0 ",
            "draft_m = 12.5 ",
        ),
        (
            "design.d_pipe_m.max=0.45",
            "{ start = 0.30, min = 0.15, max = 0.50 }",
            "{ start = 0.30, min = 0.15, max = 0.45 }",
        ),
        (
            "optimiser.objective=npv",
            "objective = \"fuel\"",
            "objective = \"npv\"",
        ),
    ];
    for (arg, from, to) in cases {
        let original = text();
        assert_eq!(original.matches(from).count(), 1, "{from}");
        let by_hand = study::parse(&original.replacen(from, to, 1), &path).unwrap();
        let by_set = load_with(&path, &[set(arg)]).unwrap();
        assert_eq!(by_set, by_hand, "{arg}");
        assert_ne!(
            by_set,
            study::load(&path).unwrap(),
            "{arg} changes the study"
        );
    }
}

/// Validation is the file's: a value out of range names the file's own line of the key; an
/// unknown key added by --set is refused with the keys the table accepts; form errors are
/// refused before any file is read.
#[test]
fn overrides_are_validated_like_the_file() {
    let path = study_path();
    let line = text()
        .lines()
        .position(|l| l.starts_with("mcr_power_kw"))
        .unwrap()
        + 1;
    let e = load_with(&path, &[set("engine.mcr_power_kw=-5")]).unwrap_err();
    assert_eq!(e.line, Some(line));
    assert!(e.to_string().contains("in [500, 100000] kW"), "{e}");
    // A key added to [engine] (one line after its header): refused as unknown, no line.
    let e = load_with(&path, &[set("engine.nope=1")]).unwrap_err();
    assert_eq!(e.line, None);
    assert!(e.to_string().contains("a key of [engine]"), "{e}");
    // A later error keeps the file's line although a line was added above it.
    let late = text()
        .lines()
        .position(|l| l.starts_with("fuel_price_usd_per_t"))
        .unwrap()
        + 1;
    let e = load_with(
        &path,
        &[
            set("engine.sfoc_unknown=1"),
            set("economics.fuel_price_usd_per_t=-1"),
        ],
    )
    .unwrap_err();
    // The first error found wins; whichever it is, its line is the file's (or none).
    assert!(e.line.is_none() || e.line == Some(late), "{e}");
    for bad in ["foo", "=1", "a..b=1", "engine.mcr_power_kw=", "a b=1"] {
        assert!(Override::parse(bad).is_err(), "{bad}");
    }
    // A whole table is not replaced by a value.
    for whole in ["engine=5", "condition.laden=5", "design.d_pipe_m=0.3"] {
        let e = load_with(&path, &[set(whole)]).unwrap_err();
        assert!(e.to_string().contains("is a table"), "{whole}: {e}");
    }
    let e = load_with(&path, &[set("condition.laden.nope=3")]).unwrap_err();
    assert!(e.to_string().contains("condition.laden"), "{e}");
    let e = load_with(&path, &[set("condition.tropical.draft_m=3")]).unwrap_err();
    assert!(e.line.is_none(), "{e}");
    // A misspelt loading condition is refused with the conditions there are (in the file's
    // order), not built as a new condition that lacks every other key.
    let e = load_with(&path, &[set("condition.Laden.draft_m=12.5")]).unwrap_err();
    assert!(
        e.to_string()
            .contains("condition has no Laden (it has laden, ballast)"),
        "{e}"
    );
    let many: Vec<Override> = (0..65).map(|_| set("engine.cylinders=6")).collect();
    assert!(load_with(&path, &many).is_err());
}

/// Added lines are mapped back: line numbers after an insertion shift by one, the added line
/// itself has none.
#[test]
fn added_lines_are_mapped_to_the_file() {
    let text = "[a]\nx = 1\n[b]\ny = 2\n";
    let (out, added) = apply(text, Path::new("t.toml"), &[set("a.z=3"), set("c.w=4")]).unwrap();
    assert_eq!(out, "[a]\nz = 3\nx = 1\n[b]\ny = 2\n\n[c]\nw = 4\n");
    assert_eq!(added, vec![2, 6, 7, 8]);
    assert_eq!(shift_line(1, &added), Some(1));
    assert_eq!(shift_line(2, &added), None);
    assert_eq!(shift_line(5, &added), Some(4));
    assert_eq!(shift_line(8, &added), None);
    // A table with values of its own gets a new sub-table; one whose entries are all tables
    // (named elements, as the loading conditions) refuses a new name with the names it has.
    let (out, _) = apply(text, Path::new("t.toml"), &[set("a.s.v=1")]).unwrap();
    assert_eq!(out, "[a]\nx = 1\n[b]\ny = 2\n\n[a.s]\nv = 1\n");
    let named = "[m.q]\nx = 1\n[m.p]\ny = 2\n";
    let e = apply(named, Path::new("t.toml"), &[set("m.r.x=1")]).unwrap_err();
    assert!(e.to_string().contains("m has no r (it has q, p)"), "{e}");
    let (out, _) = apply(named, Path::new("t.toml"), &[set("m.p.z=3")]).unwrap();
    assert_eq!(out, "[m.q]\nx = 1\n[m.p]\nz = 3\ny = 2\n");
    // An element of an array of tables that is not there: the names and indices there are.
    let runs = "[[r]]\nname = \"b\"\nx = 1\n[[r]]\nname = \"a\"\nx = 2\n";
    let e = apply(runs, Path::new("t.toml"), &[set("r.c.x=3")]).unwrap_err();
    assert!(
        e.to_string()
            .contains("r has no element named or numbered c (it has b, a, or 0–1)"),
        "{e}"
    );
    let e = apply("[[r]]\nx = 1\n", Path::new("t.toml"), &[set("r.1.x=3")]).unwrap_err();
    assert!(e.to_string().contains("numbered 1 (it has 0)"), "{e}");
    // At most twelve names are quoted, with how many more there are.
    let many: String = (0..20).map(|i| format!("[m.t{i}]\nx = 1\n")).collect();
    let e = apply(&many, Path::new("t.toml"), &[set("m.u.x=1")]).unwrap_err();
    assert!(e.to_string().contains("t10, t11, … 8 more)"), "{e}");
    assert!(!e.to_string().contains("t12"), "{e}");
    // A string value is quoted, a literal kept.
    assert_eq!(set("a.s=npv").value, "\"npv\"");
    assert_eq!(set("a.s=\"npv\"").value, "\"npv\"");
    assert_eq!(set("a.v=[1.0, 2.0]").value, "[1.0, 2.0]");
    assert_eq!(set("a.v=-5").value, "-5");
}

/// Every command takes --set, and the report's provenance lists the overrides.
#[test]
fn every_command_takes_set() {
    let bin = env!("CARGO_BIN_EXE_airlube");
    let run = |args: &[&str]| {
        Command::new(bin)
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap()
    };
    let s = "studies/bulker60k.toml";
    let over = ["--set", "engine.mcr_power_kw=100"];
    for cmd in [
        vec!["steady", s, "--condition", "laden", "--speed-kn", "12"],
        vec!["evaluate", s],
        vec!["resistance", s, "--condition", "laden", "--speed-kn", "12"],
        vec!["simulate", s, "--scenario", "on_n_droop"],
        vec!["optimise", s],
    ] {
        let mut args = cmd.clone();
        args.extend(over);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{cmd:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("engine.mcr_power_kw = 100"), "{cmd:?}: {err}");
    }
    // A command that reads no study refuses --set rather than ignoring it.
    let out = run(&[
        "new",
        "--particulars",
        "studies/particulars/kamsarmax82k.toml",
        "--out",
        "/nonexistent/x.toml",
        "--set",
        "engine.cylinders=6",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("it reads no study"));
    let dir =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("overrides-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = run(&[
        "evaluate",
        s,
        "--out",
        dir.to_str().unwrap(),
        "--set",
        "economics.fuel_price_usd_per_t=700",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["provenance"]["overrides"],
        serde_json::json!(["economics.fuel_price_usd_per_t=700"])
    );
}

/// A bare number for a key whose value is a string with known choices is that string:
/// `condition.design.holtrop_mennen.variant=1984` selects the 1984 variant (as `"1984"` does).
#[test]
fn a_bare_number_sets_a_string_choice() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/examples/holtrop_mennen_1982.toml");
    let key = "condition.design.holtrop_mennen.variant";
    let bare = load_with(&path, &[set(&format!("{key}=1984"))]).unwrap_or_else(|e| panic!("{e}"));
    let quoted = load_with(&path, &[set(&format!("{key}=\"1984\""))]).unwrap();
    assert_eq!(bare.plant, quoted.plant);
    let airlube::model::resistance::Method::HoltropMennen { hull, .. } =
        &bare.plant.conditions[0].method
    else {
        panic!("method")
    };
    assert_eq!(hull.variant.name(), "1984");
    let e = load_with(&path, &[set(&format!("{key}=1990"))]).expect_err("no such variant");
    assert!(e.to_string().contains("\"1982\""), "{e}");
}

/// An error on a coupled key names its partner: more power at the same cylinders needs a higher
/// IMEP, and the refusal of `engine.mcr_power_kw=15000` says to raise `imep_mcr_bar`.
#[test]
fn a_coupled_key_s_error_names_its_partner() {
    let e = load_with(&study_path(), &[set("engine.mcr_power_kw=15000")]).expect_err("BMEP");
    let m = e.to_string();
    assert!(
        m.contains("engine.mcr_power_kw") && m.contains("imep_mcr_bar"),
        "{m}"
    );
    assert!(m.contains("raise imep_mcr_bar to at least"), "{m}");
}
