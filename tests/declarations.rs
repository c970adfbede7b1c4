//! Every use of the design variables and controller gains follows from their declarations
//! (`design::VARIABLES`, `params::gains::GAINS`): the tables, the JSON records and the running
//! text name each declared variable, in declaration order, and nothing else in its place. A
//! variable added to the declarations reaches all of them without further edits.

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
