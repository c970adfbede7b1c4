//! The box-constrained searches of `airlube::optimise::search` on a 4-D concave quadratic with
//! its maximum at (0.3, 0.7, 0.55, 0.2): evaluations needed to get within 1e-3 (∞-norm) of the
//! optimum (printed once) and wall time per search (criterion; the objective costs nanoseconds,
//! so this is the methods' own overhead — in a plant study the objective's milliseconds dominate
//! and the evaluation counts are what matter).
//! `cargo bench --bench optimise`

use std::hint::black_box;
use std::sync::Mutex;

use airlube::optimise::search::{
    multistart, nelder_mead, optimise, particle_swarm, surrogate_trust_region, Eval,
    MultiStartSettings, NmSettings, Objective, PsoSettings, SearchError, SearchResult,
    SearchSettings, SurrogateSettings,
};
use criterion::{criterion_group, criterion_main, Criterion};

const OPTIMUM: [f64; 4] = [0.3, 0.7, 0.55, 0.2];
const TOLERANCE: f64 = 1e-3;

/// The tests' coupled concave quadratic, logging every point it evaluates (in order).
struct Quad4 {
    log: Mutex<Vec<(Vec<f64>, f64)>>,
}

impl Quad4 {
    fn new() -> Self {
        Self {
            log: Mutex::new(Vec::new()),
        }
    }

    fn value(x: &[f64]) -> f64 {
        let e: Vec<f64> = x.iter().zip(OPTIMUM).map(|(a, b)| a - b).collect();
        1.0 - (e[0] * e[0]
            + 2.0 * e[1] * e[1]
            + 0.5 * e[2] * e[2]
            + 1.5 * e[3] * e[3]
            + 0.6 * e[0] * e[1]
            - 0.4 * e[2] * e[3]
            + 0.3 * e[1] * e[2])
    }

    /// 1-based index of the evaluation after which the best point so far is within `TOLERANCE`
    /// of the optimum, if any.
    fn evaluations_to_tolerance(&self) -> Option<usize> {
        let log = self.log.lock().ok()?;
        let mut best = f64::NEG_INFINITY;
        let mut best_error = f64::INFINITY;
        for (i, (x, f)) in log.iter().enumerate() {
            if *f > best {
                best = *f;
                best_error = x
                    .iter()
                    .zip(OPTIMUM)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
            }
            if best_error <= TOLERANCE {
                return Some(i + 1);
            }
        }
        None
    }
}

impl Objective for Quad4 {
    fn dim(&self) -> usize {
        4
    }

    fn evaluate_batch(&self, xs: &[Vec<f64>]) -> Vec<Eval> {
        let values: Vec<f64> = xs.iter().map(|x| Self::value(x)).collect();
        if let Ok(mut log) = self.log.lock() {
            log.extend(xs.iter().cloned().zip(values.iter().copied()));
        }
        values.into_iter().map(Eval::Feasible).collect()
    }
}

const START: [f64; 4] = [0.5; 4];

fn pso_settings() -> PsoSettings {
    PsoSettings {
        particles: 30,
        iterations: 60,
        seed: 1,
    }
}

fn nm_settings() -> NmSettings {
    NmSettings {
        max_iter: 2000,
        initial_step: 0.2,
        tol: 1e-13,
    }
}

fn surrogate_settings() -> SurrogateSettings {
    SurrogateSettings {
        initial_radius: 0.1,
        min_radius: 1e-5,
        max_iter: 200,
        seed: 1,
    }
}

fn combined_settings() -> SearchSettings {
    SearchSettings {
        pso: PsoSettings {
            particles: 20,
            iterations: 25,
            seed: 1,
        },
        nelder_mead: NmSettings {
            max_iter: 300,
            initial_step: 0.05,
            tol: 1e-10,
        },
        surrogate: SurrogateSettings {
            initial_radius: 0.02,
            min_radius: 1e-5,
            max_iter: 100,
            seed: 1,
        },
    }
}

type Method = fn(&Quad4) -> Result<SearchResult, SearchError>;

const METHODS: [(&str, Method); 5] = [
    ("pso", |o| particle_swarm(o, pso_settings(), None)),
    ("nelder_mead", |o| nelder_mead(o, nm_settings(), &START)),
    ("surrogate", |o| {
        surrogate_trust_region(o, surrogate_settings(), &[], &START)
    }),
    ("optimise", |o| optimise(o, combined_settings(), None)),
    ("multistart", |o| {
        multistart(
            o,
            MultiStartSettings::default(),
            NmSettings {
                max_iter: 200,
                initial_step: 0.05,
                tol: 1e-12,
            },
            None,
        )
    }),
];

/// Prints, per method, the evaluations needed to reach the optimum to 1e-3 and the totals.
fn report_evaluations() {
    println!("4-D quadratic, evaluations to reach the optimum within {TOLERANCE:e} (∞-norm):");
    for (name, method) in METHODS {
        let objective = Quad4::new();
        match method(&objective) {
            Ok(r) => {
                let error = r
                    .best_x
                    .iter()
                    .zip(OPTIMUM)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                let reached = objective
                    .evaluations_to_tolerance()
                    .map_or_else(|| "never".to_string(), |n| n.to_string());
                println!(
                    "  {name:<12} to 1e-3: {reached:>5}   total: {:>5}   final error: {error:.1e}",
                    r.evaluations
                );
            }
            Err(e) => println!("  {name:<12} failed: {e}"),
        }
    }
}

fn bench_methods(c: &mut Criterion) {
    report_evaluations();
    let mut group = c.benchmark_group("search_quad4");
    group.sample_size(20);
    for (name, method) in METHODS {
        group.bench_function(name, |b| {
            b.iter(|| {
                let objective = Quad4::new();
                black_box(method(black_box(&objective)).map(|r| r.best_value))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_methods);
criterion_main!(benches);
