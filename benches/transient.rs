//! 600 s transients of the 49-state plant (MODEL.md §4.5, laden 13 kn, β 0 → 0.2 at 20 s), modes
//! N and V with droop: the switch-on alone, and a switch-on with a switch-off at 320 s (the run
//! the optimiser's transient checks make). Prints the RHS and Jacobian counts once.
//! `cargo bench --bench transient`
//!
//! The group `pipe_nodes` times the switch-on/switch-off in mode N against the number of pipe
//! nodes N of the method of lines, up to the accepted limit (`params::air::PIPE_NODES`): the
//! measurement behind that limit. `cargo bench --bench transient -- pipe_nodes`

use std::hint::black_box;
use std::path::PathBuf;

use airlube::model::assist::AssistLaw;
use airlube::model::control::ControlMode;
use airlube::params::air::PIPE_NODES;
use airlube::plant::Ship;
use airlube::study;
use airlube::transient::{run, ScenarioSpec};
use airlube::units::kn_to_mps;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench_transient(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let s = study::load(&root.join("studies/bulker60k.toml")).expect("shipped study");
    let ship = Ship::new(&s.plant, "laden").expect("laden");
    for (kind, t_off) in [("switch_on", None), ("switch_on_off", Some(320.0))] {
        for (label, mode) in [
            ("n", ControlMode::EngineSpeed),
            ("v", ControlMode::ShipSpeed),
        ] {
            let spec = ScenarioSpec {
                name: format!("{kind}_{label}_droop"),
                mode,
                law: AssistLaw::Droop,
                speed: kn_to_mps(13.0),
                beta: 0.2,
                t_on: 20.0,
                t_off,
                t_end: 600.0,
            };
            let once = run(&ship, &spec).expect("transient");
            println!(
                "{}: {} RHS evaluations ({} in finite-difference Jacobians), {} Jacobians, {} LU pairs, {} steps",
                spec.name,
                once.stats.n_rhs + once.stats.n_rhs_jac,
                once.stats.n_rhs_jac,
                once.stats.n_jac,
                once.stats.n_lu,
                once.stats.n_accepted
            );
            c.bench_function(&format!("transient_{kind}_{label}_droop"), |b| {
                b.iter(|| run(&ship, black_box(&spec)).expect("transient"))
            });
        }
    }
}

/// The switch-on/switch-off in mode N at N = 20 … the limit of pipe nodes, the plant validated
/// at each N.
fn bench_pipe_nodes(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let s = study::load(&root.join("studies/bulker60k.toml")).expect("shipped study");
    let spec = ScenarioSpec {
        name: "switch_on_off_n_droop".to_string(),
        mode: ControlMode::EngineSpeed,
        law: AssistLaw::Droop,
        speed: kn_to_mps(13.0),
        beta: 0.2,
        t_on: 20.0,
        t_off: Some(320.0),
        t_end: 600.0,
    };
    let mut group = c.benchmark_group("pipe_nodes");
    group.sample_size(10);
    for n in [20, 60, 100, 150, PIPE_NODES.1 as usize] {
        let mut plant = s.plant.clone();
        plant.air.nodes = n;
        plant.validate().expect("pipe nodes within the limit");
        let ship = Ship::new(&plant, "laden").expect("laden");
        let once = run(&ship, &spec).expect("transient");
        println!(
            "N = {n:>3} ({} states): {} RHS evaluations, {} Jacobians, {} steps",
            11 + 2 * (n - 1),
            once.stats.n_rhs + once.stats.n_rhs_jac,
            once.stats.n_jac,
            once.stats.n_accepted
        );
        group.bench_function(format!("switch_on_off_n_droop_{n}_nodes"), |b| {
            b.iter(|| run(&ship, black_box(&spec)).expect("transient"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_transient, bench_pipe_nodes);
criterion_main!(benches);
