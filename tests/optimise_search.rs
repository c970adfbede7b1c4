//! Box-constrained maximisation (`airlube::optimise::search`) on synthetic objectives with known
//! optima: accuracy of every method, optima on a bound, infeasible regions, determinism and the
//! box invariant.

use std::sync::Mutex;

use airlube::optimise::search::*;
use rayon::prelude::*;

/// Synthetic objective: a pure function of `x`, evaluated sequentially or with rayon, logging
/// every point it is asked for.
type Function = fn(&[f64]) -> Eval;

struct Synthetic {
    dim: usize,
    f: Function,
    parallel: bool,
    log: Mutex<Vec<Vec<f64>>>,
}

impl Synthetic {
    fn new(dim: usize, f: Function) -> Self {
        Self {
            dim,
            f,
            parallel: false,
            log: Mutex::new(Vec::new()),
        }
    }

    fn parallel(dim: usize, f: Function) -> Self {
        Self {
            parallel: true,
            ..Self::new(dim, f)
        }
    }

    /// Every point sent so far lies in the unit box and has the right length; returns how many.
    fn assert_points_in_box(&self) -> usize {
        let log = self.log.lock().expect("log");
        for x in log.iter() {
            assert_eq!(x.len(), self.dim);
            assert!(
                x.iter().all(|v| (0.0..=1.0).contains(v)),
                "point outside the box: {x:?}"
            );
        }
        log.len()
    }
}

impl Objective for Synthetic {
    fn dim(&self) -> usize {
        self.dim
    }

    fn evaluate_batch(&self, xs: &[Vec<f64>]) -> Vec<Eval> {
        self.log.lock().expect("log").extend(xs.iter().cloned());
        if self.parallel {
            xs.par_iter().map(|x| (self.f)(x)).collect()
        } else {
            xs.iter().map(|x| (self.f)(x)).collect()
        }
    }
}

const QUAD_OPT: [f64; 4] = [0.3, 0.7, 0.55, 0.2];

/// Concave quadratic with a coupled Hessian, maximum 1 at `QUAD_OPT`.
fn quad4(x: &[f64]) -> Eval {
    let e: Vec<f64> = x.iter().zip(QUAD_OPT).map(|(a, b)| a - b).collect();
    let form = 1.0 * e[0] * e[0]
        + 2.0 * e[1] * e[1]
        + 0.5 * e[2] * e[2]
        + 1.5 * e[3] * e[3]
        + 0.6 * e[0] * e[1]
        - 0.4 * e[2] * e[3]
        + 0.3 * e[1] * e[2];
    Eval::Feasible(1.0 - form)
}

/// Negated Rosenbrock-like valley, maximum 0 at (0.6, 0.36).
fn rosen2(x: &[f64]) -> Eval {
    let a = 0.6 - x[0];
    let b = x[1] - x[0] * x[0];
    Eval::Feasible(-(a * a + 10.0 * b * b))
}

/// Unconstrained maximum at x₀ = 1.2, so the box optimum is (1, 0.4, 0.6).
fn on_bound(x: &[f64]) -> Eval {
    Eval::Feasible(-((x[0] - 1.2).powi(2) + (x[1] - 0.4).powi(2) + 2.0 * (x[2] - 0.6).powi(2)))
}

/// Infeasible for x₀ + x₁ > 1, where the unconstrained maximum (0.8, 0.7) lies; the constrained
/// maximum is on the line, at (7/15, 8/15).
fn cut(x: &[f64]) -> Eval {
    if x[0] + x[1] > 1.0 {
        Eval::Infeasible {
            reason: "x0 + x1 > 1".into(),
        }
    } else {
        Eval::Feasible(-((x[0] - 0.8).powi(2) + 2.0 * (x[1] - 0.7).powi(2)))
    }
}
const CUT_OPT: [f64; 2] = [7.0 / 15.0, 8.0 / 15.0];

fn never_feasible(_: &[f64]) -> Eval {
    Eval::Infeasible {
        reason: "always".into(),
    }
}

fn dist_inf(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn pso() -> PsoSettings {
    PsoSettings {
        particles: 30,
        iterations: 60,
        seed: 7,
    }
}

fn nm() -> NmSettings {
    NmSettings {
        max_iter: 2000,
        initial_step: 0.2,
        tol: 1e-13,
    }
}

fn surrogate() -> SurrogateSettings {
    SurrogateSettings {
        initial_radius: 0.1,
        min_radius: 1e-5,
        max_iter: 200,
        seed: 5,
    }
}

fn combined() -> SearchSettings {
    SearchSettings {
        pso: PsoSettings {
            particles: 20,
            iterations: 25,
            seed: 11,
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
            seed: 13,
        },
    }
}

/// A few scattered feasible points, as a caller would pass them to the surrogate alone.
fn few_points(obj: &Synthetic, n: usize) -> Vec<(Vec<f64>, f64)> {
    (0..n)
        .map(|i| {
            let x: Vec<f64> = (0..obj.dim)
                .map(|k| (0.2 + 0.17 * (i + 2 * k) as f64) % 1.0)
                .collect();
            match (obj.f)(&x) {
                Eval::Feasible(v) => (x, v),
                Eval::Infeasible { .. } => panic!("test point infeasible"),
            }
        })
        .collect()
}

fn check(name: &str, obj: &Synthetic, r: &SearchResult, opt: &[f64], tol: f64) {
    let err = dist_inf(&r.best_x, opt);
    eprintln!(
        "{name}: {} evaluations, |x − x*|∞ = {err:.2e}, f = {:.10}",
        r.evaluations, r.best_value
    );
    assert!(err <= tol, "{name}: {:?} is {err:e} from {opt:?}", r.best_x);
    assert_eq!(obj.assert_points_in_box(), r.evaluations, "{name}: count");
    assert_eq!(
        r.history.last().map(|h| h.evaluation),
        Some(r.evaluations),
        "{name}: history ends at the last evaluation"
    );
    assert!(
        r.history
            .windows(2)
            .all(|w| w[0].best_value <= w[1].best_value && w[0].evaluation < w[1].evaluation),
        "{name}: history is monotone"
    );
}

#[test]
fn pso_finds_interior_optima() {
    // Tolerance 2e-3: argmin's swarm, 30 particles × 61 generations, no local polish; over seeds
    // 0..200 the worst error was 2.9e-4 (quad4) and 2.0e-4 (rosen2).
    let obj = Synthetic::new(4, quad4);
    let r = particle_swarm(&obj, pso(), None).unwrap();
    check("pso quad4", &obj, &r, &QUAD_OPT, 2e-3);
    assert!(r.history.iter().all(|h| h.phase == "pso"));
    assert_eq!(r.history.len(), 61, "one batch per generation");
    // At most one evaluation per particle and generation: a particle repeating an evaluated point
    // (held on a bound by argmin's clamping) is a memo hit (over seeds 0..200: 1824 to 1830).
    assert!(r.evaluations <= 30 * 61 && r.evaluations > 30 * 60);

    let obj = Synthetic::new(2, rosen2);
    let r = particle_swarm(&obj, pso(), None).unwrap();
    check("pso rosen2", &obj, &r, &[0.6, 0.36], 2e-3);
}

#[test]
fn pso_includes_the_start_point() {
    let obj = Synthetic::new(4, quad4);
    let settings = PsoSettings {
        particles: 5,
        iterations: 0,
        seed: 3,
    };
    let r = particle_swarm(&obj, settings, Some(&QUAD_OPT)).unwrap();
    assert_eq!(r.best_x, QUAD_OPT.to_vec());
    assert_eq!(r.best_value, 1.0);
    assert_eq!(obj.log.lock().unwrap()[0], QUAD_OPT.to_vec());
    assert_eq!(r.evaluations, 1 + 5);
    let batches: Vec<usize> = r.history.iter().map(|h| h.evaluation).collect();
    assert_eq!(
        batches,
        [1, 6],
        "the start, then the initial swarm, one batch each"
    );

    // With generations too, the swarm's best is never worse than the start.
    let start = [0.31, 0.69, 0.56, 0.21];
    let Eval::Feasible(f_start) = quad4(&start) else {
        unreachable!()
    };
    let obj = Synthetic::new(4, quad4);
    let settings = PsoSettings {
        iterations: 10,
        ..settings
    };
    let r = particle_swarm(&obj, settings, Some(&start)).unwrap();
    assert!(r.best_value >= f_start);
    assert_eq!(r.history[0].evaluation, 1);
    assert_eq!(r.history.len(), 1 + 1 + 10);
    assert!(r.evaluations <= 1 + 5 * 11);
    assert_eq!(obj.assert_points_in_box(), r.evaluations);
}

#[test]
fn nelder_mead_finds_interior_optima() {
    // Tolerance 1e-3: the simplex stops when the cost spread is below 1e-13, i.e. within ~1e-6 of
    // the optimum of these O(1)-curvature objectives.
    let obj = Synthetic::new(4, quad4);
    let r = nelder_mead(&obj, nm(), &[0.5; 4]).unwrap();
    check("nm quad4", &obj, &r, &QUAD_OPT, 1e-3);
    assert_eq!(r.history[0].evaluation, 5, "initial simplex is one batch");
    assert!(r.history.iter().all(|h| h.phase == "nelder-mead"));

    let obj = Synthetic::new(2, rosen2);
    let r = nelder_mead(&obj, nm(), &[0.2, 0.8]).unwrap();
    check("nm rosen2", &obj, &r, &[0.6, 0.36], 1e-3);
}

#[test]
fn surrogate_finds_interior_optima() {
    // Tolerance 1e-3: a quadratic model is exact for quad4 and asymptotically exact near the
    // optimum of rosen2; the trust region closes to 1e-7.
    let obj = Synthetic::new(4, quad4);
    let known = few_points(&obj, 4);
    let r = surrogate_trust_region(&obj, surrogate(), &known, &[0.5; 4]).unwrap();
    check("surrogate quad4", &obj, &r, &QUAD_OPT, 1e-3);
    assert!(r.history.iter().all(|h| h.phase == "surrogate"));

    let obj = Synthetic::new(2, rosen2);
    let known = few_points(&obj, 3);
    let r = surrogate_trust_region(&obj, surrogate(), &known, &[0.3, 0.5]).unwrap();
    check("surrogate rosen2", &obj, &r, &[0.6, 0.36], 1e-3);
}

#[test]
fn surrogate_with_zero_minimum_radius_still_terminates() {
    let obj = Synthetic::new(2, rosen2);
    let settings = SurrogateSettings {
        min_radius: 0.0,
        max_iter: 100_000,
        ..surrogate()
    };
    let r = surrogate_trust_region(&obj, settings, &[], &[0.3, 0.5]).unwrap();
    check(
        "surrogate rosen2, min radius 0",
        &obj,
        &r,
        &[0.6, 0.36],
        1e-3,
    );
}

#[test]
fn surrogate_evaluates_a_design_when_points_are_short() {
    // Nothing known: the start (1 evaluation), then a design of p − 1 = 14 points as one batch.
    let obj = Synthetic::new(4, quad4);
    let r = surrogate_trust_region(&obj, surrogate(), &[], &[0.5; 4]).unwrap();
    assert_eq!(r.history[0].evaluation, 1);
    assert_eq!(r.history[1].evaluation, 15);
    check("surrogate quad4 from nothing", &obj, &r, &QUAD_OPT, 1e-3);
}

#[test]
fn combined_finds_interior_optima() {
    let obj = Synthetic::new(4, quad4);
    let r = optimise(&obj, combined(), None).unwrap();
    check("optimise quad4", &obj, &r, &QUAD_OPT, 1e-3);
    let phases: Vec<&str> = r.history.iter().map(|h| h.phase).collect();
    let first = |p: &str| phases.iter().position(|q| *q == p);
    assert_eq!(first("pso"), Some(0));
    assert!(first("pso") < first("nelder-mead"));
    assert!(first("nelder-mead") < first("surrogate"));

    let obj = Synthetic::new(2, rosen2);
    let r = optimise(&obj, combined(), Some(&[0.1, 0.9])).unwrap();
    check("optimise rosen2", &obj, &r, &[0.6, 0.36], 1e-3);
}

#[test]
fn optimum_on_a_bound_is_reached_inside_the_box() {
    let opt = [1.0, 0.4, 0.6];
    let obj = Synthetic::new(3, on_bound);
    let r = particle_swarm(&obj, pso(), None).unwrap();
    // argmin clamps a particle that crosses the face onto it: the bound is reached exactly (so
    // over seeds 0..200; worst error 2.4e-5 in the other coordinates).
    check("pso bound", &obj, &r, &opt, 2e-3);
    assert_eq!(r.best_x[0], 1.0);

    let obj = Synthetic::new(3, on_bound);
    let r = nelder_mead(&obj, nm(), &[0.5; 3]).unwrap();
    check("nm bound", &obj, &r, &opt, 1e-3);
    assert!((r.best_x[0] - 1.0).abs() <= 1e-6);

    let obj = Synthetic::new(3, on_bound);
    let known = few_points(&obj, 3);
    let r = surrogate_trust_region(&obj, surrogate(), &known, &[0.5; 3]).unwrap();
    check("surrogate bound", &obj, &r, &opt, 1e-3);
    assert!((r.best_x[0] - 1.0).abs() <= 1e-6);

    let obj = Synthetic::new(3, on_bound);
    let r = optimise(&obj, combined(), None).unwrap();
    check("optimise bound", &obj, &r, &opt, 1e-3);
    assert!((r.best_x[0] - 1.0).abs() <= 1e-6);
}

#[test]
fn infeasible_region_is_never_returned() {
    let feasible = |x: &[f64]| x[0] + x[1] <= 1.0;

    let obj = Synthetic::new(2, cut);
    let r = particle_swarm(&obj, pso(), None).unwrap();
    eprintln!("pso cut: {:?} after {}", r.best_x, r.evaluations);
    assert!(feasible(&r.best_x));
    // Worst over seeds 0..200: 9.2e-3.
    assert!(dist_inf(&r.best_x, &CUT_OPT) <= 5e-2);
    assert_eq!(obj.assert_points_in_box(), r.evaluations);

    let obj = Synthetic::new(2, cut);
    let r = nelder_mead(&obj, nm(), &[0.2, 0.2]).unwrap();
    eprintln!("nm cut: {:?} after {}", r.best_x, r.evaluations);
    assert!(feasible(&r.best_x));

    let obj = Synthetic::new(2, cut);
    let known = few_points(&obj, 1);
    let r = surrogate_trust_region(&obj, surrogate(), &known, &[0.2, 0.2]).unwrap();
    eprintln!("surrogate cut: {:?} after {}", r.best_x, r.evaluations);
    assert!(feasible(&r.best_x));

    // Along the line the objective is flat to first order (its gradient is normal to the line at
    // the optimum), and the local phases stall against a boundary they only see as infeasible
    // points: x within 5e-3, f within 1e-4 of the maximum −1/6 (worst over swarm seeds 0..200:
    // 3.9e-3 and 4.7e-5; 3.6e-3 and 4.0e-5 over 0..60; seed 11 here: under 1e-3 and 1e-5).
    let obj = Synthetic::new(2, cut);
    let r = optimise(&obj, combined(), None).unwrap();
    check("optimise cut", &obj, &r, &CUT_OPT, 5e-3);
    assert!(feasible(&r.best_x));
    assert!(r.best_value <= -1.0 / 6.0 + 1e-15 && r.best_value >= -1.0 / 6.0 - 1e-4);
}

#[test]
fn no_feasible_point_is_an_error() {
    // Every point is infeasible, so every cost is INFEASIBLE_COST and the swarm drifts: at most
    // one evaluation per particle and generation, fewer where particles repeat a point on a bound
    // (over seeds 0..200 at most 44 fewer; 12 for this seed).
    let obj = Synthetic::new(2, never_feasible);
    match particle_swarm(&obj, pso(), None) {
        Err(SearchError::NoFeasiblePoint { evaluations }) => {
            assert!(
                evaluations <= 30 * 61 && evaluations > 30 * 58,
                "{evaluations}"
            );
            assert_eq!(obj.assert_points_in_box(), evaluations);
        }
        other => panic!("{other:?}"),
    }
    let obj = Synthetic::new(2, never_feasible);
    assert!(matches!(
        nelder_mead(&obj, nm(), &[0.5, 0.5]),
        Err(SearchError::NoFeasiblePoint { .. })
    ));
    let obj = Synthetic::new(2, never_feasible);
    assert_eq!(
        surrogate_trust_region(&obj, surrogate(), &[], &[0.5, 0.5]),
        Err(SearchError::NoFeasiblePoint { evaluations: 1 })
    );
    let obj = Synthetic::new(2, never_feasible);
    assert!(matches!(
        optimise(&obj, combined(), None),
        Err(SearchError::NoFeasiblePoint { .. })
    ));
    obj.assert_points_in_box();
}

#[test]
fn invalid_inputs_are_errors_not_panics() {
    let obj = Synthetic::new(2, quad4_2d);
    let bad = |r: Result<SearchResult, SearchError>| {
        assert!(matches!(r, Err(SearchError::InvalidInput(_))), "{r:?}")
    };
    bad(particle_swarm(
        &obj,
        PsoSettings {
            particles: 0,
            ..pso()
        },
        None,
    ));
    bad(particle_swarm(&obj, pso(), Some(&[0.5])));
    bad(particle_swarm(&obj, pso(), Some(&[0.5, 1.5])));
    bad(nelder_mead(&obj, nm(), &[0.5, f64::NAN]));
    bad(nelder_mead(
        &obj,
        NmSettings {
            initial_step: 0.0,
            ..nm()
        },
        &[0.5, 0.5],
    ));
    bad(surrogate_trust_region(
        &obj,
        SurrogateSettings {
            initial_radius: 2.0,
            ..surrogate()
        },
        &[],
        &[0.5, 0.5],
    ));
    bad(surrogate_trust_region(
        &obj,
        surrogate(),
        &[(vec![0.5, 0.5], f64::INFINITY)],
        &[0.5, 0.5],
    ));
    bad(optimise(&Synthetic::new(0, quad4_2d), combined(), None));
    assert_eq!(obj.assert_points_in_box(), 0);
}

fn quad4_2d(x: &[f64]) -> Eval {
    Eval::Feasible(-(x.iter().map(|v| (v - 0.5).powi(2)).sum::<f64>()))
}

/// Returns the wrong number of results.
struct Broken;

impl Objective for Broken {
    fn dim(&self) -> usize {
        2
    }
    fn evaluate_batch(&self, xs: &[Vec<f64>]) -> Vec<Eval> {
        vec![Eval::Feasible(0.0); xs.len().saturating_sub(1)]
    }
}

#[test]
fn broken_objective_is_an_error() {
    let broken = |r: Result<SearchResult, SearchError>| {
        assert!(matches!(r, Err(SearchError::BatchLength { .. })), "{r:?}")
    };
    broken(particle_swarm(&Broken, pso(), None));
    broken(nelder_mead(&Broken, nm(), &[0.5, 0.5]));
    broken(surrogate_trust_region(
        &Broken,
        surrogate(),
        &[],
        &[0.5, 0.5],
    ));
    broken(optimise(&Broken, combined(), None));
}

#[test]
fn results_are_deterministic_and_independent_of_parallel_evaluation() {
    let cases: [(Function, usize); 2] = [(quad4, 4), (cut, 2)];
    for (f, dim) in cases {
        let runs: Vec<[Result<SearchResult, SearchError>; 4]> = [
            Synthetic::new(dim, f),
            Synthetic::new(dim, f),
            Synthetic::parallel(dim, f),
        ]
        .iter()
        .map(|obj| {
            let start = vec![0.25; dim];
            let known: Vec<(Vec<f64>, f64)> = (0..3)
                .map(|i| {
                    let x = vec![0.1 + 0.1 * i as f64; dim];
                    match f(&x) {
                        Eval::Feasible(v) => (x, v),
                        Eval::Infeasible { .. } => unreachable!(),
                    }
                })
                .collect();
            [
                particle_swarm(obj, pso(), Some(&start)),
                nelder_mead(obj, nm(), &start),
                surrogate_trust_region(obj, surrogate(), &known, &start),
                optimise(obj, combined(), None),
            ]
        })
        .collect();
        for other in &runs[1..] {
            for (a, b) in runs[0].iter().zip(other) {
                let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
                assert_eq!(a.best_x, b.best_x);
                assert_eq!(a.best_value.to_bits(), b.best_value.to_bits());
                assert_eq!(a.evaluations, b.evaluations);
                assert_eq!(a.history, b.history);
                assert_eq!(a, b);
            }
        }
    }
    // A different seed gives a different swarm.
    let obj = Synthetic::new(4, quad4);
    let a = particle_swarm(&obj, pso(), None).unwrap();
    let b = particle_swarm(&obj, PsoSettings { seed: 8, ..pso() }, None).unwrap();
    assert_ne!(a.best_x, b.best_x);
}

#[test]
fn objective_can_be_a_trait_object() {
    let obj = Synthetic::new(4, quad4);
    let dynamic: &dyn Objective = &obj;
    let r = optimise(dynamic, SearchSettings::default(), None).unwrap();
    eprintln!(
        "default settings on quad4: {} evaluations, err {:.2e}",
        r.evaluations,
        dist_inf(&r.best_x, &QUAD_OPT)
    );
    assert!(dist_inf(&r.best_x, &QUAD_OPT) <= 1e-3);
}

// ---------------------------------------------------------------------------------------------
// Multi-start search (the plant optimiser's search).

/// A staircase with two basins, like the plant's: a broad hill at (0.7, 0.7) of height ≈ 1 made
/// of steps of 0.05 (floor of a smooth bump), and a narrow higher plateau-with-slope next to the
/// lower bound of x₁ (x₁ < 0.08, x₀ ∈ [0.2, 0.3]), maximum 1.2 + 0.1·0.3 = 1.23 at (0.3, 0).
/// Infeasible where x₀ + x₁ > 1.6.
fn staircase(x: &[f64]) -> Eval {
    if x[0] + x[1] > 1.6 {
        return Eval::Infeasible {
            reason: "cut".into(),
        };
    }
    let hill = 1.0 - 2.0 * ((x[0] - 0.7).powi(2) + (x[1] - 0.7).powi(2));
    let stepped = (hill / 0.05).floor() * 0.05 + 0.01 * x[0];
    if x[1] < 0.15 && (0.15..=0.35).contains(&x[0]) {
        return Eval::Feasible(1.2 + 0.1 * x[0] - 0.2 * x[1]);
    }
    Eval::Feasible(stepped)
}

fn multistart_settings(seed: u64) -> MultiStartSettings {
    MultiStartSettings {
        seed,
        ..MultiStartSettings::default()
    }
}

#[test]
fn multistart_finds_interior_optima() {
    let nm = NmSettings {
        max_iter: 200,
        initial_step: 0.05,
        tol: 1e-12,
    };
    let obj = Synthetic::new(4, quad4);
    let r = multistart(&obj, multistart_settings(0), nm, None).unwrap();
    check("multistart quad4", &obj, &r, &QUAD_OPT, 1e-3);
    let phases: Vec<&str> = r.history.iter().map(|h| h.phase).collect();
    assert_eq!(phases[0], "start-set");
    assert!(phases.contains(&"local") && phases.contains(&"polish"));

    let obj = Synthetic::new(2, cut);
    let r = multistart(&obj, multistart_settings(0), nm, Some(&[0.1, 0.1])).unwrap();
    check("multistart cut", &obj, &r, &CUT_OPT, 2e-3);

    let obj = Synthetic::new(3, on_bound);
    let r = multistart(&obj, multistart_settings(0), nm, None).unwrap();
    check("multistart bound", &obj, &r, &[1.0, 0.4, 0.6], 1e-3);
    assert_eq!(
        r.best_x[0], 1.0,
        "the compass search reaches a bound exactly"
    );
}

/// The narrow, higher basin of the staircase is found from every seed, and the result is the
/// same point (the seed only permutes the submission order of the start set).
#[test]
fn multistart_is_seed_independent_on_a_staircase() {
    let nm = NmSettings {
        max_iter: 60,
        initial_step: 0.05,
        tol: 1e-10,
    };
    let runs: Vec<SearchResult> = (0..6)
        .map(|seed| {
            let obj = Synthetic::new(2, staircase);
            let r = multistart(&obj, multistart_settings(seed), nm, Some(&[0.7, 0.7])).unwrap();
            assert_eq!(obj.assert_points_in_box(), r.evaluations);
            r
        })
        .collect();
    for r in &runs {
        eprintln!(
            "staircase: {:?} → {} ({} evaluations)",
            r.best_x, r.best_value, r.evaluations
        );
        assert!(r.best_value >= 1.2349, "{r:?}");
        assert_eq!(r.best_x, runs[0].best_x);
        assert_eq!(r.best_value.to_bits(), runs[0].best_value.to_bits());
        assert_eq!(r.evaluations, runs[0].evaluations);
    }
}

#[test]
fn multistart_is_independent_of_parallel_evaluation() {
    let nm = NmSettings {
        max_iter: 60,
        initial_step: 0.05,
        tol: 1e-10,
    };
    let a = multistart(
        &Synthetic::new(2, staircase),
        multistart_settings(3),
        nm,
        None,
    )
    .unwrap();
    let b = multistart(
        &Synthetic::parallel(2, staircase),
        multistart_settings(3),
        nm,
        None,
    )
    .unwrap();
    assert_eq!(a, b);
}

#[test]
fn multistart_invalid_settings_are_errors() {
    let nm = NmSettings::default();
    let obj = Synthetic::new(2, quad4_2d);
    for bad in [
        MultiStartSettings {
            start_points: 0,
            ..MultiStartSettings::default()
        },
        MultiStartSettings {
            local_searches: 0,
            ..MultiStartSettings::default()
        },
        MultiStartSettings {
            min_step: 0.0,
            ..MultiStartSettings::default()
        },
        MultiStartSettings {
            basin_separation: f64::NAN,
            ..MultiStartSettings::default()
        },
    ] {
        assert!(matches!(
            multistart(&obj, bad, nm, None),
            Err(SearchError::InvalidInput(_))
        ));
    }
    let obj = Synthetic::new(2, never_feasible);
    assert!(matches!(
        multistart(&obj, MultiStartSettings::default(), nm, None),
        Err(SearchError::NoFeasiblePoint { .. })
    ));
}
