//! Particle swarm phase (see [`super::particle_swarm`]).

use super::rng::Rng;
use super::{Objective, PsoSettings, Recorder, SearchError};

const PHASE: &str = "pso";

/// `a` is strictly better than `b`: feasible beats infeasible, then the larger value wins.
fn better(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a > b,
        (Some(_), None) => true,
        (None, _) => false,
    }
}

/// Index of the best of `values` (the first one on ties).
fn best_index(values: &[Option<f64>]) -> usize {
    let mut best = 0;
    for (i, v) in values.iter().enumerate().skip(1) {
        if better(*v, values[best]) {
            best = i;
        }
    }
    best
}

/// `n` points of a Latin hypercube in `[0, 1)^d`: each axis is cut into `n` strata, each stratum
/// holds one point, placed uniformly inside it.
fn latin_hypercube(n: usize, d: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
    let mut points = vec![vec![0.0; d]; n];
    for k in 0..d {
        let mut strata: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            strata.swap(i, rng.below(i + 1));
        }
        for (point, stratum) in points.iter_mut().zip(strata) {
            point[k] = (stratum as f64 + rng.uniform()) / n as f64;
        }
    }
    points
}

/// Runs the swarm, recording every evaluation in `recorder`.
pub(super) fn run<O: Objective + ?Sized>(
    recorder: &mut Recorder<'_, O>,
    settings: &PsoSettings,
    start: Option<&[f64]>,
) -> Result<(), SearchError> {
    let inertia = 1.0 / (2.0 * std::f64::consts::LN_2);
    let acceleration = 0.5 + std::f64::consts::LN_2;

    let d = recorder.dim;
    let mut rng = Rng::new(settings.seed);
    let mut positions = latin_hypercube(settings.particles, d, &mut rng);
    if let (Some(x), Some(first)) = (start, positions.first_mut()) {
        first.copy_from_slice(x);
    }
    let mut velocities: Vec<Vec<f64>> = positions
        .iter()
        .map(|x| x.iter().map(|xk| rng.uniform() - xk).collect())
        .collect();

    let values = recorder.evaluate(&positions, PHASE)?;
    let mut personal = positions.clone();
    let mut personal_values = values;
    let mut global = best_index(&personal_values);

    for _ in 0..settings.iterations {
        let leader = personal_values[global].map(|_| personal[global].clone());
        for ((x, v), p) in positions.iter_mut().zip(&mut velocities).zip(&personal) {
            for k in 0..d {
                let cognitive = acceleration * rng.uniform() * (p[k] - x[k]);
                let social = leader
                    .as_ref()
                    .map_or(0.0, |g| acceleration * rng.uniform() * (g[k] - x[k]));
                v[k] = inertia * v[k] + cognitive + social;
                let moved = x[k] + v[k];
                if moved < 0.0 {
                    x[k] = 0.0;
                    v[k] *= -0.5;
                } else if moved > 1.0 {
                    x[k] = 1.0;
                    v[k] *= -0.5;
                } else {
                    x[k] = moved;
                }
            }
        }
        let values = recorder.evaluate(&positions, PHASE)?;
        for (i, value) in values.into_iter().enumerate() {
            if better(value, personal_values[i]) {
                personal[i].clone_from(&positions[i]);
                personal_values[i] = value;
            }
        }
        global = best_index(&personal_values);
    }
    Ok(())
}
