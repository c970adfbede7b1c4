//! Every use of the design variables and controller gains follows from their declarations. A
//! continuous design variable is one entry of `for_each_design_variable!`
//! (`src/study/variables.rs`), from which the study file's `[design]` key (`RawDesign`), the
//! study's `DesignSpace` field, its validation in its domain, the `Design` field and its
//! `design::VARIABLES` entry are generated; the gains are `params::gains::GAINS`. The tables,
//! the JSON records and the running text name each declared variable, in declaration order, and
//! nothing else in its place; a variable's study key reaches its design-space bounds, its
//! design value and its plant parameter. A variable added to the list reaches all of them
//! without further edits, which the source checks at the end hold the files to.

mod common;

use common::root;

use airlube::design::{Design, VariableColumns, VARIABLES};
use airlube::params::gains::GAINS;
use airlube::study;
use airlube::sweep::robust::designs;
use airlube::sweep::rows::{frame, Row};

fn start() -> Design {
    let s = study::load(&root().join("studies/bulker60k.toml")).unwrap();
    Design::start(&s)
}

fn column_names(df: &polars::prelude::DataFrame) -> Vec<String> {
    df.get_column_names()
        .iter()
        .map(|n| n.to_string())
        .collect()
}

/// The shipped report's `designs` table: the air supply and the law, then each declared
/// variable, then each gain.
#[test]
fn the_designs_table_has_a_column_per_declared_variable_and_gain() {
    let text =
        std::fs::read_to_string(root().join("reports/shipped/bulker60k/designs.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let declared: Vec<&str> = ["air_supply", "assist_law"]
        .into_iter()
        .chain(VARIABLES.iter().map(|v| v.column))
        .chain(GAINS.iter().map(|g| g.column))
        .collect();
    assert_eq!(header[..declared.len()], declared[..]);
}

/// A sweep row: its index, each declared variable under its column, the law; an empty table
/// keeps every column.
#[test]
fn sweep_rows_carry_each_declared_variable() {
    let names = column_names(&frame(&[]).unwrap());
    let want: Vec<&str> = ["design", "sample"]
        .into_iter()
        .chain(VARIABLES.iter().map(|v| v.column))
        .chain(["assist_law"])
        .collect();
    assert_eq!(names[..want.len()], want[..]);
    // The transient checks close the row: whether they held (a nullable boolean), then in words.
    let tail: Vec<&str> = names[names.len() - 2..]
        .iter()
        .map(String::as_str)
        .collect();
    assert_eq!(tail, ["transients_passed", "transient_verdict"]);
}

/// JSON records: a design (the `Serialize` of `Design`, embedded as is in every summary.json) and a sweep's design view
/// name each variable and gain by its table column, which carries the unit, in file units.
#[test]
fn json_records_name_each_declared_variable_by_its_column() {
    let d = start();
    let json = serde_json::to_value(d).unwrap();
    let file = VariableColumns::of(&d).0;
    for (v, x) in VARIABLES.iter().zip(file) {
        assert_eq!(json[v.column].as_f64(), Some(x), "{}", v.column);
    }
    for g in &GAINS {
        assert_eq!(
            json[g.column].as_f64(),
            Some((g.get)(&d.gains)),
            "{}",
            g.column
        );
    }
    assert_eq!(
        json["assist_rating_kw"].as_f64(),
        Some(d.assist_rating_w / 1e3)
    );
    let row = Row {
        values: VariableColumns(file),
        assist_law: "droop".into(),
        ..Row::default()
    };
    let view = serde_json::to_value(&designs(&[row])[0]).unwrap();
    for (v, x) in VARIABLES.iter().zip(file) {
        assert_eq!(view[v.column].as_f64(), Some(x), "{}", v.column);
    }
}

/// Running text names every variable with its declared decimals and unit, in order: the
/// shipped study's start design is "pipe diameter 0.300 m, bleed limit 0.2000, assist rating
/// 800.0 kW, droop gain 10.00 W/Pa" (`[design]` start values 0.3 m, 0.2, 800 kW, 10 W/Pa).
#[test]
fn running_text_names_each_declared_variable() {
    assert_eq!(
        start().variables_text(),
        "pipe diameter 0.300 m, bleed limit 0.2000, assist rating 800.0 kW, droop gain 10.00 W/Pa"
    );
}

/// `Design::apply` validates the plant it makes: a design value outside its variable's domain
/// or a gain outside its key's range is refused with the key, and the profile evaluation of
/// such a design reports every ALS point as that refusal (no ALS runs, nothing is computed with
/// the value).
#[test]
fn design_apply_refuses_values_outside_their_ranges() {
    use airlube::evaluate::evaluate;
    use airlube::plant::steady::SteadyError;
    use airlube::study::Policy;
    let s = study::load(&root().join("studies/bulker60k.toml")).unwrap();
    let start = Design::start(&s);
    assert!(start.apply(&s.plant).is_ok());

    let wide = Design {
        d_pipe_m: 3.0,
        ..start
    };
    let err = wide
        .apply(&s.plant)
        .expect_err("pipe wider than its domain");
    assert_eq!(err.key, "design.d_pipe_m", "{err}");
    assert!(err.to_string().contains("in [0.02, 2] m"), "{err}");

    let mut loud = start;
    loud.gains.valve_kp = 250.0;
    let err = loud.apply(&s.plant).expect_err("gain above its range");
    assert_eq!(err.key, "controllers.valve_kp", "{err}");

    let prof =
        airlube::profile::load(&root().join("profiles/bulker60k_sample.toml"), &s.plant).unwrap();
    let eval = evaluate(&s.plant, &prof, &wide, Policy::Reference);
    assert!(eval.bins.iter().all(|b| !b.als_on));
    let refused = eval
        .bins
        .iter()
        .filter(|b| matches!(&b.als, Some(Err(SteadyError::Parameter(e))) if e.key == "design.d_pipe_m"))
        .count();
    let attempted = eval.bins.iter().filter(|b| b.als.is_some()).count();
    assert!(
        attempted > 0 && refused == attempted,
        "{refused} of {attempted}"
    );
}

/// Each design variable's key is the key of its domain declaration in `params`, so the study's
/// `[design]` table, the plant's validation and every output name the same variable.
#[test]
fn each_variable_is_keyed_by_its_domain() {
    for v in &VARIABLES {
        assert_eq!(v.key, v.domain.key);
    }
}

/// `[design]` of the shipped study with the start of variable `key` at `file` (file unit).
fn with_start(key: &str, file: f64) -> study::Study {
    use airlube::study::overrides::Override;
    let set = Override::parse(&format!("design.{key}.start={file}")).unwrap();
    study::load_with(&root().join("studies/bulker60k.toml"), &[set]).unwrap()
}

/// Each declared variable's study key reaches its bounds in the design space, the start design
/// and the plant: the start of each key moved to the middle of its bounds moves the variable's
/// design-space start and start-design value to it (in SI), changes the plant, and the
/// variable's `apply` of the start design gives back exactly the plant the study built.
#[test]
fn each_declared_key_reaches_the_design_space_the_design_and_the_plant() {
    let s = study::load(&root().join("studies/bulker60k.toml")).unwrap();
    assert_eq!(Design::start(&s).apply(&s.plant), Ok(s.plant.clone()));
    for v in &VARIABLES {
        let space = (v.space)(&s.design);
        let mid = 0.5 * (v.to_file(space.min) + v.to_file(space.max));
        assert_ne!(
            v.domain.to_si(mid),
            space.start,
            "{}: a start that moves",
            v.key
        );
        let moved = with_start(v.key, mid);
        let start = (v.space)(&moved.design).start;
        assert_eq!(start, v.domain.to_si(mid), "{}", v.key);
        let design = Design::start(&moved);
        assert_eq!((v.get)(&design), start, "{}", v.key);
        assert_ne!(
            moved.plant, s.plant,
            "{}: the plant follows the start",
            v.key
        );
        assert_eq!(
            design.apply(&moved.plant),
            Ok(moved.plant.clone()),
            "{}",
            v.key
        );
        let mut back = moved.plant.clone();
        (v.apply)(&mut back, (v.space)(&s.design).start);
        assert_eq!(
            back, s.plant,
            "{}: apply sets the parameter the study set",
            v.key
        );
    }
}

/// The `[design]` table accepts each declared variable's key, in declaration order, and
/// besides them only the discrete variables and the retunable gains: the keys an unknown key's
/// refusal lists, in the order of the shipped study's `[design]` table (the required variables,
/// the assist law, the optional variables, the air supply, the gains).
#[test]
fn the_design_table_accepts_each_declared_key_in_order() {
    let path = root().join("studies/bulker60k.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text: Vec<&str> = text
        .lines()
        .flat_map(|l| {
            if l.starts_with("[design]") {
                vec![l, "d_pipe_mm = 300.0"]
            } else {
                vec![l]
            }
        })
        .collect();
    let text = text.join("\n");
    let e = study::parse(&text, &path).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("design.d_pipe_mm"), "{e}");
    let listed: Vec<&str> = e
        .allowed
        .strip_prefix("a key of [design]: ")
        .unwrap_or_else(|| panic!("{e}"))
        .split(", ")
        .collect();
    // The shipped study's `[design]` keys, in its order: the refusal lists them in that order.
    let shipped: Vec<&str> = text
        .split("\n[design]")
        .nth(1)
        .and_then(|t| t.split("\n[").next())
        .unwrap()
        .lines()
        .filter_map(|l| l.split_once(" = ").map(|(k, _)| k.trim()))
        .filter(|k| !k.starts_with('#') && *k != "d_pipe_mm")
        .collect();
    let in_file: Vec<&str> = listed
        .iter()
        .copied()
        .filter(|k| shipped.contains(k))
        .collect();
    assert!(shipped.len() > VARIABLES.len(), "{shipped:?}");
    assert_eq!(in_file, shipped);
    let (declared, other): (Vec<&str>, Vec<&str>) = listed
        .iter()
        .partition(|k| VARIABLES.iter().any(|v| v.key == **k));
    let keys: Vec<&str> = VARIABLES.iter().map(|v| v.key).collect();
    assert_eq!(declared, keys);
    assert_eq!(
        other,
        [
            "assist_law",
            "air_supply",
            "speed_kp",
            "speed_ki_per_s",
            "valve_kp",
            "valve_ki_per_s"
        ]
    );
}

/// The declare-once property in the sources: each variable's key is declared in exactly one
/// entry of the list, the list has an entry per variable, and the files generated from it
/// (`RawDesign`, the `[design]` validation, `Design` and `VARIABLES`) name no variable and
/// hold no hand-written entry.
#[test]
fn each_variable_is_declared_in_one_entry_of_the_list() {
    let read = |p: &str| std::fs::read_to_string(root().join(p)).unwrap();
    let list = read("src/study/variables.rs");
    let entries = list.lines().filter(|l| l.trim_start().starts_with("raw: "));
    assert_eq!(entries.count(), VARIABLES.len(), "one entry each");
    let words = |text: &str, word: &str| {
        text.match_indices(word)
            .filter(|(i, _)| {
                let ident = |c: char| c.is_alphanumeric() || c == '_';
                let before = text[..*i].chars().next_back().is_none_or(|c| !ident(c));
                let after = text[i + word.len()..]
                    .chars()
                    .next()
                    .is_none_or(|c| !ident(c));
                before && after
            })
            .count()
    };
    for v in &VARIABLES {
        assert_eq!(
            list.matches(&format!("raw: {},", v.key)).count(),
            1,
            "{}",
            v.key
        );
        for file in ["src/study/raw.rs", "src/study/validate/design.rs"] {
            assert_eq!(words(&read(file), v.key), 0, "{file} names {}", v.key);
        }
    }
    let design = read("src/design.rs");
    assert!(
        !design.contains("key: \""),
        "a hand-written Variable in src/design.rs"
    );
}
