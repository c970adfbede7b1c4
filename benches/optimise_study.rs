//! The whole optimisation of the shipped study (both assist laws, transient checks included, no
//! report writing). `cargo bench --bench optimise_study`

use std::path::PathBuf;

use airlube::optimise::optimise;
use airlube::profile;
use airlube::study;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench_optimise(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let s = study::load(&root.join("studies/bulker60k.toml")).expect("shipped study");
    let p = profile::load(&root.join("profiles/bulker60k_sample.toml"), &s.plant).expect("profile");
    let once = optimise(&s, &p, &|_| {}).expect("optimum");
    println!("{} designs evaluated over the profile", once.evaluations);
    let mut group = c.benchmark_group("optimise");
    group.sample_size(10);
    group.bench_function("bulker60k", |b| {
        b.iter(|| optimise(&s, &p, &|_| {}).expect("optimum"))
    });
    group.finish();
}

criterion_group!(benches, bench_optimise);
criterion_main!(benches);
