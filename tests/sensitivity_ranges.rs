//! The one-at-a-time sensitivity of the optimum never steps a parameter outside the range a study
//! file may state: a step that would is held at the range's end, and the saving there is the one
//! of a study that states that end directly.

mod common;

use common::root;

use airlube::design::Design;
use airlube::optimise::explore::sensitivity;
use airlube::optimise::problem::{DesignMap, PlantObjective};
use airlube::profile::{self, Profile};
use airlube::study::{self, Study};

fn study_with(motor_efficiency: &str) -> Study {
    let path = root().join("studies/bulker60k.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let shipped = "motor_efficiency = 0.92";
    assert!(text.contains(shipped));
    let text = text.replace(shipped, &format!("motor_efficiency = {motor_efficiency}"));
    study::parse(&text, &path).unwrap()
}

fn sample(s: &Study) -> Profile {
    profile::load(&root().join("profiles/bulker60k_sample.toml"), &s.plant).unwrap()
}

/// η_el = 0.98 stepped +5 % would be 1.029: the step is held at the accepted end 1.0 (the
/// `[assist] motor_efficiency` range is [0.3, 1.0]), the low step −5 % is applied as it is, and
/// the fuel saved at the high end equals that of the study with motor_efficiency = 1.0, to 1e-9
/// relative (the held value may sit one rounding step below 1.0).
#[test]
fn a_step_past_the_accepted_range_is_held_at_its_end() {
    let s = study_with("0.98");
    let p = sample(&s);
    let start = Design::start(&s);
    let map = DesignMap::new(&s, start.assist_law);
    let rows = sensitivity(&s, &p, &map, &start).expect("every stepped plant validates");
    let motor = rows
        .iter()
        .find(|r| r.parameter.contains("η_el"))
        .expect("the motor efficiency row");
    assert!(motor.clamped);
    assert!(
        motor.high_value <= 1.0 && motor.high_value >= 1.0 - 1e-15,
        "{motor:?}"
    );
    assert_eq!(motor.low_value, 0.98 * 0.95);
    assert_eq!(motor.step_text(), "-5.0 % / +2.0 %, held at the range end");
    let at_end = study_with("1.0");
    let direct = PlantObjective::new(&at_end, &p, DesignMap::new(&at_end, start.assist_law))
        .steady_kpis(&start)
        .0
        .fuel_saved_t;
    let rel = (motor.fuel_saved_high_t - direct).abs() / direct.abs();
    assert!(rel < 1e-9, "{} vs {direct}", motor.fuel_saved_high_t);
    for r in rows.iter().filter(|r| !r.parameter.contains("η_el")) {
        assert!(!r.clamped, "{r:?}");
    }
}

/// The shipped study's steps all lie inside the accepted ranges: every row is the plain ±step.
#[test]
fn the_shipped_study_steps_stay_inside_the_ranges() {
    let s = study_with("0.92");
    let p = sample(&s);
    let start = Design::start(&s);
    let rows = sensitivity(&s, &p, &DesignMap::new(&s, start.assist_law), &start)
        .expect("every stepped plant validates");
    assert_eq!(rows.len(), 10);
    for r in &rows {
        assert!(!r.clamped, "{r:?}");
        assert_eq!(r.low_value, r.base_value * (1.0 - r.step));
        assert_eq!(r.high_value, r.base_value * (1.0 + r.step));
    }
}
