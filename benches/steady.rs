//! One steady plant point (MODEL.md §1.12), cold and warm-started, in modes V and N.
//! `cargo bench --bench steady`

use std::hint::black_box;
use std::path::PathBuf;

use airlube::model::assist::AssistLaw;
use airlube::plant::steady::{solve_point, Mode, PointRequest};
use airlube::plant::Ship;
use airlube::study;
use airlube::units::kn_to_mps;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench_steady(c: &mut Criterion) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies/bulker60k.toml");
    let s = study::load(&path).expect("shipped study");
    let ship = Ship::new(&s.plant, "laden").expect("laden");
    for (label, mode, neighbour) in [
        (
            "V",
            Mode::ShipSpeed(kn_to_mps(13.0)),
            Mode::ShipSpeed(kn_to_mps(12.5)),
        ),
        ("N", Mode::EngineSpeed(1.55), Mode::EngineSpeed(1.50)),
    ] {
        let req = PointRequest {
            mode,
            beta: 0.0,
            law: AssistLaw::None,
        };
        let near = PointRequest {
            mode: neighbour,
            ..req
        };
        let warm = solve_point(&ship, &near, None, None)
            .expect("neighbour")
            .engine_state;
        c.bench_function(&format!("steady_cold_mode_{label}"), |b| {
            b.iter(|| solve_point(&ship, black_box(&req), None, None).expect("point"))
        });
        c.bench_function(&format!("steady_warm_mode_{label}"), |b| {
            b.iter(|| solve_point(&ship, black_box(&req), None, Some(&warm)).expect("point"))
        });
    }
}

criterion_group!(benches, bench_steady);
criterion_main!(benches);
