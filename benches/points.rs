//! Throughput of steady plant points (MODEL.md §1.12) in design sweeps on 2 threads, and the
//! scaling of a sweep from 1 to 2 threads. `cargo bench --bench points`
//!
//! * `points_2_threads`: 1,000 independent ALS steady points (mode V, droop law, laden and
//!   ballast at 10–14 kn, β from 0.015 to 0.3), each warm-started from its β = 0 baseline as the
//!   profile evaluation does, solved in parallel on a 2-thread pool; the throughput is in points
//!   per second (× 60 for points per minute).
//! * `sweep_{1,2}_threads`: a 64-design grid (pipe × bleed limit) over the sample profile,
//!   reference policy, no uncertain inputs: the baselines once, then 19 ALS points per design
//!   (1,216 points + 19 baselines); throughput in ALS points per second.

use std::hint::black_box;
use std::path::PathBuf;

use airlube::model::assist::AssistLaw;
use airlube::plant::steady::{solve_point, Mode, PointRequest, SteadyPoint};
use airlube::plant::Ship;
use airlube::profile;
use airlube::study;
use airlube::study::Policy;
use airlube::sweep::spec::{parse_grid, DesignSet, SweepSpec};
use airlube::sweep::{run, Shard};
use airlube::units::kn_to_mps;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rayon::prelude::*;

fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .expect("thread pool")
}

fn bench_points(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let s = study::load(&root.join("studies/bulker60k.toml")).expect("shipped study");
    let p = profile::load(&root.join("profiles/bulker60k_sample.toml"), &s.plant).expect("profile");
    let ships = [
        Ship::new(&s.plant, "laden").expect("laden"),
        Ship::new(&s.plant, "ballast").expect("ballast"),
    ];
    // 50 β = 0 baselines (laden and ballast, 10–14 kn), then 20 ALS points per baseline
    // (β from 0.015 to 0.3, droop law) warm-started from it with its scavenge pressure as the
    // reference, as the profile evaluation solves them.
    let bases: Vec<(usize, f64, SteadyPoint)> = (0..50)
        .map(|i| {
            let (k, speed) = (i / 25, kn_to_mps(10.0 + 4.0 * ((i % 25) as f64 / 24.0)));
            let req = PointRequest {
                mode: Mode::ShipSpeed(speed),
                beta: 0.0,
                law: AssistLaw::None,
            };
            let base = solve_point(&ships[k], &req, None, None).expect("baseline");
            (k, speed, base)
        })
        .collect();
    let requests: Vec<(usize, PointRequest, &SteadyPoint)> = bases
        .iter()
        .flat_map(|(k, speed, base)| {
            (1..=20).map(move |j| {
                let req = PointRequest {
                    mode: Mode::ShipSpeed(*speed),
                    beta: 0.015 * f64::from(j),
                    law: AssistLaw::Droop,
                };
                (*k, req, base)
            })
        })
        .collect();
    let solve = |(k, r, base): &(usize, PointRequest, &SteadyPoint)| {
        solve_point(&ships[*k], r, Some(base.P_s), Some(&base.engine_state)).is_ok()
    };
    let solved = requests.iter().filter(|q| solve(q)).count();
    eprintln!("{solved} of {} ALS points solved", requests.len());
    let two = pool(2);
    let mut g = c.benchmark_group("steady");
    g.sample_size(10);
    g.throughput(Throughput::Elements(requests.len() as u64));
    g.bench_function("points_2_threads", |b| {
        b.iter(|| two.install(|| requests.par_iter().filter(|q| solve(black_box(q))).count()))
    });
    g.finish();

    let spec = SweepSpec {
        designs: DesignSet::Grid(
            parse_grid("d_pipe_m=0.2:0.5:8,bleed_limit=0.05:0.3:8", &s).expect("grid"),
        ),
        vary: Vec::new(),
        uncertain_samples: 1,
        seed: 1,
        transients: false,
        policy: Policy::Reference,
    };
    let points = spec.design_count() * p.bin_count();
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.throughput(Throughput::Elements(points as u64));
    for threads in [1, 2] {
        let pool = pool(threads);
        g.bench_function(format!("sweep_{threads}_threads"), |b| {
            b.iter(|| pool.install(|| run(&s, &p, black_box(&spec), Shard::ALL, &|| ())))
        });
    }
    g.finish();
}

criterion_group!(benches, bench_points);
criterion_main!(benches);
