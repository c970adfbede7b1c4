//! Quadratic-surrogate trust-region phase (see [`super::surrogate_trust_region`]).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector, SymmetricEigen, SVD};

use super::{point_key, Objective, Recorder, SearchError, SurrogateSettings};
use crate::rng::Rng;

const PHASE: &str = "surrogate";
/// A fit is well poised if its smallest singular value is at least this fraction of the largest.
const POISED_RATIO: f64 = 1e-5;
/// Singular values below this fraction of the largest are treated as zero (minimum-norm fit).
const TRUNCATION_RATIO: f64 = 1e-10;
/// Fit points closer than this fraction of the radius to an already selected point are skipped.
const SPACING_RATIO: f64 = 0.1;
/// Model gains at or below this fraction of `max(|f|, 1)` count as "no predicted improvement".
const GAIN_FLOOR: f64 = 1e-12;
/// Smallest trust-region radius ever used, whatever the settings' minimum.
const RADIUS_FLOOR: f64 = 1e-12;

/// Number of coefficients of a full quadratic in `d` variables.
fn coefficient_count(d: usize) -> usize {
    (d + 1) * (d + 2) / 2
}

/// Regressors of `q(u) = c + gᵀu + ½uᵀHu`: `1`, `uᵢ`, then `½uᵢ²` and `uᵢuⱼ` (`i < j`) by rows
/// of the upper triangle of `H`.
fn features(u: &[f64]) -> Vec<f64> {
    let d = u.len();
    let mut row = Vec::with_capacity(coefficient_count(d));
    row.push(1.0);
    row.extend_from_slice(u);
    for i in 0..d {
        for j in i..d {
            row.push(if i == j {
                0.5 * u[i] * u[i]
            } else {
                u[i] * u[j]
            });
        }
    }
    row
}

/// The non-constant part of the surrogate, `gᵀu + ½uᵀHu`, in scaled coordinates.
struct Quadratic {
    g: DVector<f64>,
    h: DMatrix<f64>,
}

impl Quadratic {
    /// Predicted improvement `q(u) − q(0)`.
    fn gain(&self, u: &[f64]) -> f64 {
        let u = DVector::from_column_slice(u);
        self.g.dot(&u) + 0.5 * u.dot(&(&self.h * &u))
    }
}

struct Fit {
    model: Quadratic,
    /// Enough points, not nearly degenerate.
    poised: bool,
}

/// Least-squares quadratic through `(u, y)` pairs (minimum-norm if rank deficient); `None` if
/// the SVD fails or the coefficients are not finite.
fn fit(us: &[Vec<f64>], ys: &[f64], d: usize) -> Option<Fit> {
    let p = coefficient_count(d);
    let rows: Vec<Vec<f64>> = us.iter().map(|u| features(u)).collect();
    let a = DMatrix::from_fn(rows.len(), p, |i, j| rows[i][j]);
    let b = DVector::from_column_slice(ys);
    let svd = SVD::try_new(a, true, true, f64::EPSILON, 10_000)?;
    let largest = svd.singular_values.max();
    let smallest = svd.singular_values.min();
    let poised = rows.len() >= p && smallest > POISED_RATIO * largest;
    let coefficients = svd.solve(&b, TRUNCATION_RATIO * largest).ok()?;
    if coefficients.iter().any(|c| !c.is_finite()) {
        return None;
    }
    let g = DVector::from_fn(d, |i, _| coefficients[1 + i]);
    let mut h = DMatrix::zeros(d, d);
    let mut index = 1 + d;
    for i in 0..d {
        for j in i..d {
            h[(i, j)] = coefficients[index];
            h[(j, i)] = coefficients[index];
            index += 1;
        }
    }
    Some(Fit {
        model: Quadratic { g, h },
        poised,
    })
}

fn distance_inf(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Indices into `pool` of the fit points: nearest first within ∞-distance `2r` of `centre`,
/// spaced at least `SPACING_RATIO · r` apart, at most `limit` of them. The `2r` test has a slack
/// of a few ulps of 1, so that design points at exactly `2r` from a new incumbent are not lost to
/// rounding at small radii.
fn select(pool: &[(Vec<f64>, f64)], centre: &[f64], radius: f64, limit: usize) -> Vec<usize> {
    let reach = 2.0 * radius + 4.0 * f64::EPSILON;
    let mut candidates: Vec<(f64, usize)> = pool
        .iter()
        .enumerate()
        .map(|(i, (x, _))| (distance_inf(x, centre), i))
        .filter(|(dist, _)| *dist <= reach)
        .collect();
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut chosen: Vec<usize> = Vec::with_capacity(limit);
    for (_, i) in candidates {
        if chosen.len() == limit {
            break;
        }
        let spaced = chosen
            .iter()
            .all(|&c| distance_inf(&pool[c].0, &pool[i].0) >= SPACING_RATIO * radius);
        if spaced {
            chosen.push(i);
        }
    }
    chosen
}

/// `p − 1` points around `centre` that, with the centre, determine a full quadratic: per axis two
/// distinct steps of size `h = min(r, 1/2)` or `h/2` (`±h` in an order drawn from `rng`, or `h/2`
/// and `h` towards the inside when one side would leave the box), and per pair of axes the sum of
/// their first steps.
fn design(centre: &[f64], radius: f64, rng: &mut Rng) -> Vec<Vec<f64>> {
    let h = radius.min(0.5);
    let steps: Vec<(f64, f64)> = centre
        .iter()
        .map(|&c| {
            if c + h > 1.0 {
                (-h, -0.5 * h)
            } else if c - h < 0.0 {
                (h, 0.5 * h)
            } else if rng.below(2) == 0 {
                (h, -h)
            } else {
                (-h, h)
            }
        })
        .collect();
    let shifted = |moves: &[(usize, f64)]| {
        let mut x = centre.to_vec();
        for &(k, s) in moves {
            x[k] = (x[k] + s).clamp(0.0, 1.0);
        }
        x
    };
    let d = centre.len();
    let mut points = Vec::with_capacity(coefficient_count(d) - 1);
    for (k, &(first, second)) in steps.iter().enumerate() {
        points.push(shifted(&[(k, first)]));
        points.push(shifted(&[(k, second)]));
    }
    for i in 0..d {
        for j in i + 1..d {
            points.push(shifted(&[(i, steps[i].0), (j, steps[j].0)]));
        }
    }
    points
}

/// Maximiser of the concave part of `model` over the box `lower ≤ u ≤ upper`, by a clarabel QP:
/// minimise `½uᵀPu − gᵀu` with `P` the projection of `−H` onto the PSD cone (negative
/// eigenvalues clipped to zero). `None` if the eigen-decomposition or the QP fails.
// Matches another crate's enum: its other variants are all handled alike.
#[allow(clippy::wildcard_enum_match_arm)]
fn maximise(model: &Quadratic, lower: &[f64], upper: &[f64]) -> Option<Vec<f64>> {
    let d = lower.len();
    let eigen = SymmetricEigen::try_new(-&model.h, f64::EPSILON, 10_000)?;
    let clipped = eigen.eigenvalues.map(|l| l.max(0.0));
    let p_dense =
        &eigen.eigenvectors * DMatrix::from_diagonal(&clipped) * eigen.eigenvectors.transpose();
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..d {
        for i in 0..=j {
            let v = 0.5 * (p_dense[(i, j)] + p_dense[(j, i)]);
            if v != 0.0 {
                rows.push(i);
                cols.push(j);
                vals.push(v);
            }
        }
    }
    let p = CscMatrix::new_from_triplets(d, d, rows, cols, vals);
    let q: Vec<f64> = model.g.iter().map(|g| -g).collect();
    // u ≤ upper and −u ≤ −lower: A = [I; −I], b = [upper; −lower], A u + s = b, s ≥ 0.
    let a = CscMatrix::new_from_triplets(
        2 * d,
        d,
        (0..2 * d).collect(),
        (0..d).chain(0..d).collect(),
        std::iter::repeat_n(1.0, d)
            .chain(std::iter::repeat_n(-1.0, d))
            .collect(),
    );
    let b: Vec<f64> = upper
        .iter()
        .copied()
        .chain(lower.iter().map(|l| -l))
        .collect();
    let cones = [SupportedConeT::NonnegativeConeT(2 * d)];
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        _ => return None,
    }
    let u: Vec<f64> = solver
        .solution
        .x
        .iter()
        .zip(lower.iter().zip(upper))
        .map(|(u, (l, h))| u.clamp(*l, *h))
        .collect();
    u.iter().all(|v| v.is_finite()).then_some(u)
}

/// Runs the trust-region iterations from the best known point, recording every evaluation.
pub(super) fn run<O: Objective + ?Sized>(
    recorder: &mut Recorder<'_, O>,
    settings: &SurrogateSettings,
    start: &[f64],
) -> Result<(), SearchError> {
    recorder.evaluate(&[start.to_vec()], PHASE)?;
    let d = recorder.dim;
    let limit = 2 * coefficient_count(d);
    let mut rng = Rng::new(settings.seed);
    let mut radius = settings.initial_radius;
    let mut last_design: Option<(Vec<u64>, u64)> = None;
    for _ in 0..settings.max_iter {
        if radius < settings.min_radius.max(RADIUS_FLOOR) {
            break;
        }
        let Some((centre, f_centre)) = recorder.best.clone() else {
            break;
        };
        let chosen = select(&recorder.feasible, &centre, radius, limit);
        let (us, ys): (Vec<Vec<f64>>, Vec<f64>) = chosen
            .iter()
            .map(|&i| {
                let (x, f) = &recorder.feasible[i];
                let u = x
                    .iter()
                    .zip(&centre)
                    .map(|(xk, ck)| (xk - ck) / radius)
                    .collect();
                (u, f - f_centre)
            })
            .unzip();
        let fitted = fit(&us, &ys, d);
        let design_key = (point_key(&centre), radius.to_bits());
        let needs_design = fitted.as_ref().is_none_or(|f| !f.poised);
        if needs_design && last_design.as_ref() != Some(&design_key) {
            recorder.evaluate(&design(&centre, radius, &mut rng), PHASE)?;
            last_design = Some(design_key);
            continue;
        }
        let Some(Fit { model, .. }) = fitted else {
            radius *= 0.5;
            continue;
        };
        let lower: Vec<f64> = centre.iter().map(|c| (-c / radius).max(-1.0)).collect();
        let upper: Vec<f64> = centre
            .iter()
            .map(|c| ((1.0 - c) / radius).min(1.0))
            .collect();
        let Some(u) = maximise(&model, &lower, &upper) else {
            radius *= 0.5;
            continue;
        };
        let predicted = model.gain(&u);
        let candidate: Vec<f64> = centre
            .iter()
            .zip(&u)
            .map(|(c, uk)| (c + radius * uk).clamp((c - radius).max(0.0), (c + radius).min(1.0)))
            .collect();
        if predicted <= GAIN_FLOOR * f_centre.abs().max(1.0)
            || point_key(&candidate) == point_key(&centre)
        {
            radius *= 0.1;
            continue;
        }
        let value = recorder
            .evaluate(&[candidate], PHASE)?
            .first()
            .copied()
            .flatten();
        match value {
            None => radius *= 0.5,
            Some(f) => {
                let rho = (f - f_centre) / predicted;
                if rho < 0.25 {
                    radius *= 0.5;
                } else if rho > 0.75 {
                    radius = (2.0 * radius).min(1.0);
                }
            }
        }
    }
    Ok(())
}
