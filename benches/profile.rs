//! The sample voyage profile (19 bins × baseline and ALS point) evaluated for the start design
//! (MODEL.md §4.4). `cargo bench --bench profile`

use std::hint::black_box;
use std::path::PathBuf;

use airlube::design::Design;
use airlube::evaluate::evaluate;
use airlube::profile;
use airlube::study;
use airlube::study::Policy;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench_profile(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let s = study::load(&root.join("studies/bulker60k.toml")).expect("shipped study");
    let p = profile::load(&root.join("profiles/bulker60k_sample.toml"), &s.plant).expect("profile");
    let design = Design::start(&s);
    for policy in [Policy::Reference, Policy::BestBleed] {
        c.bench_function(&format!("profile_sample_{}", policy.label()), |b| {
            b.iter(|| evaluate(&s.plant, black_box(&p), &design, policy))
        });
    }
}

criterion_group!(benches, bench_profile);
criterion_main!(benches);
