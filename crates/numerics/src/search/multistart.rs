//! Multi-start phase (see [`super::multistart`]): a fixed Halton start set, basin selection,
//! lock-step compass searches, and a polish of the best basin.

use super::{MultiStartSettings, NmSettings, Objective, Recorder, SearchError};
use crate::rng::Rng;

/// The first `d` prime numbers (the Halton bases).
pub fn primes(d: usize) -> Vec<u64> {
    let mut out = Vec::with_capacity(d);
    let mut n = 2u64;
    while out.len() < d {
        if out.iter().all(|p| !n.is_multiple_of(*p)) {
            out.push(n);
        }
        n += 1;
    }
    out
}

/// Radical inverse of `i` in base `b` (van der Corput), in `[0, 1)`.
fn radical_inverse(mut i: u64, b: u64) -> f64 {
    let inv = 1.0 / b as f64;
    let mut f = inv;
    let mut r = 0.0;
    while i > 0 {
        r += f * (i % b) as f64;
        i /= b;
        f *= inv;
    }
    r
}

/// Point `i` (1-based) of the Halton sequence in `d` dimensions.
pub fn halton(i: u64, bases: &[u64]) -> Vec<f64> {
    bases.iter().map(|&b| radical_inverse(i, b)).collect()
}

fn dist_inf(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// One local search (basin): its current point, value and compass step.
#[derive(Debug, Clone)]
struct Basin {
    x: Vec<f64>,
    value: f64,
    step: f64,
    active: bool,
}

/// Poll points of a compass search at `x` with step `h`: `x ± h eᵢ`, clamped into the box,
/// without points equal to `x`.
fn poll(x: &[f64], h: f64) -> Vec<Vec<f64>> {
    let mut out = Vec::with_capacity(2 * x.len());
    for k in 0..x.len() {
        for sign in [1.0, -1.0] {
            let mut y = x.to_vec();
            y[k] = (x[k] + sign * h).clamp(0.0, 1.0);
            if y[k] != x[k] {
                out.push(y);
            }
        }
    }
    out
}

/// Lock-step compass searches of every active basin until all have converged or `rounds` are
/// spent. Each round is one batch: the poll points of every active basin.
fn compass<O: Objective + ?Sized>(
    recorder: &mut Recorder<'_, O>,
    basins: &mut [Basin],
    min_step: f64,
    rounds: usize,
    phase: &'static str,
) -> Result<(), SearchError> {
    for _ in 0..rounds {
        let polls: Vec<Vec<Vec<f64>>> = basins
            .iter()
            .map(|b| {
                if b.active {
                    poll(&b.x, b.step)
                } else {
                    Vec::new()
                }
            })
            .collect();
        let batch: Vec<Vec<f64>> = polls.iter().flatten().cloned().collect();
        if batch.is_empty() {
            break;
        }
        // A poll point matters only if it beats its basin's value: that is its floor.
        let floors: Vec<Option<f64>> = basins
            .iter()
            .zip(&polls)
            .flat_map(|(b, pts)| std::iter::repeat_n(Some(b.value), pts.len()))
            .collect();
        let values = recorder.evaluate_above(&batch, &floors, phase)?;
        let mut offset = 0;
        for (b, pts) in basins.iter_mut().zip(&polls) {
            let vals = &values[offset..offset + pts.len()];
            offset += pts.len();
            if !b.active {
                continue;
            }
            // Best poll point (first in poll order on ties).
            let mut best: Option<(usize, f64)> = None;
            for (j, v) in vals.iter().enumerate() {
                if let Some(v) = v {
                    if best.is_none_or(|(_, bv)| *v > bv) {
                        best = Some((j, *v));
                    }
                }
            }
            match best {
                Some((j, v)) if v > b.value => {
                    b.x = pts[j].clone();
                    b.value = v;
                }
                _ => {
                    b.step *= 0.5;
                    if b.step < min_step {
                        b.active = false;
                    }
                }
            }
        }
        // Basin bookkeeping: a search that has walked into another's neighbourhood (within the
        // larger of the two steps) follows the same basin; the worse of the two stops (the
        // later one on ties).
        for i in 0..basins.len() {
            if !basins[i].active {
                continue;
            }
            let merged = (0..basins.len()).any(|j| {
                j != i
                    && (basins[j].active || basins[j].value >= basins[i].value)
                    && dist_inf(&basins[i].x, &basins[j].x) <= basins[i].step.max(basins[j].step)
                    && (basins[j].value > basins[i].value
                        || (basins[j].value == basins[i].value && j < i))
            });
            if merged {
                basins[i].active = false;
            }
        }
        if basins.iter().all(|b| !b.active) {
            break;
        }
    }
    Ok(())
}

/// Fine scans of every axis through `x` (`points` evenly spaced values over `x_k ± width`,
/// clamped), one batch per axis; moves to a better point as soon as an axis scan finds one.
/// Returns the final point and value.
fn axis_scans<O: Objective + ?Sized>(
    recorder: &mut Recorder<'_, O>,
    mut x: Vec<f64>,
    mut value: f64,
    points: usize,
    width: f64,
) -> Result<(Vec<f64>, f64), SearchError> {
    if points < 2 {
        return Ok((x, value));
    }
    for k in 0..x.len() {
        let lo = (x[k] - width).max(0.0);
        let hi = (x[k] + width).min(1.0);
        let batch: Vec<Vec<f64>> = (0..points)
            .map(|j| {
                let mut y = x.clone();
                y[k] = lo + (hi - lo) * j as f64 / (points - 1) as f64;
                y
            })
            .collect();
        // A scan point matters only if it beats the point the scan starts from.
        let floors = vec![Some(value); batch.len()];
        let values = recorder.evaluate_above(&batch, &floors, "polish")?;
        for (y, v) in batch.into_iter().zip(values) {
            if let Some(v) = v {
                if v > value {
                    x = y;
                    value = v;
                }
            }
        }
    }
    Ok((x, value))
}

/// Runs the multi-start search (see [`super::multistart`]).
pub(super) fn run<O: Objective + ?Sized>(
    recorder: &mut Recorder<'_, O>,
    settings: &MultiStartSettings,
    nelder_mead: &NmSettings,
    start: Option<&[f64]>,
) -> Result<(), SearchError> {
    let set = start_set(recorder, settings, start)?;
    let mut basins = basins(recorder, settings, &set);
    if basins.is_empty() {
        return Err(SearchError::NoFeasiblePoint {
            evaluations: recorder.evaluations,
        });
    }
    // 3. Lock-step compass searches of all basins.
    compass(
        recorder,
        &mut basins,
        settings.min_step,
        settings.max_rounds,
        "local",
    )?;
    // 4. Polish of the best basin: Nelder–Mead (diagonal ridges), axis scans (steps of the
    //    staircase beyond the compass step), then a last compass search at a small step.
    let no_point = |r: &Recorder<'_, O>| SearchError::NoFeasiblePoint {
        evaluations: r.evaluations,
    };
    let (x, _) = recorder
        .lexicographic_best()
        .ok_or_else(|| no_point(recorder))?;
    if nelder_mead.max_iter > 0 {
        super::nelder_mead::run(recorder, nelder_mead, &x)?;
    }
    let (x, v) = recorder
        .lexicographic_best()
        .ok_or_else(|| no_point(recorder))?;
    let (x, v) = axis_scans(recorder, x, v, settings.scan_points, settings.scan_width)?;
    let mut last = [Basin {
        x,
        value: v,
        step: settings.scan_width / settings.scan_points.max(2) as f64,
        active: true,
    }];
    compass(
        recorder,
        &mut last,
        settings.min_step,
        settings.max_rounds,
        "polish",
    )?;
    // The reported best: the best feasible point with the seed-independent tie-break.
    recorder.best = recorder.lexicographic_best();
    Ok(())
}

/// Steps 1 and 1b of [`run`]: the start set (the start point, canonical index 0, and Halton
/// points 1..=n, submitted in a seeded order) and the projections of the best start points onto
/// every face of the box (the optimum of a staircase cut by constraints often sits on a bound),
/// each evaluated as one batch. Returns every point of the set in canonical order.
fn start_set<O: Objective + ?Sized>(
    recorder: &mut Recorder<'_, O>,
    settings: &MultiStartSettings,
    start: Option<&[f64]>,
) -> Result<Vec<Vec<f64>>, SearchError> {
    let d = recorder.dim;
    let bases = primes(d);
    // 1. Start set: the start point (canonical index 0) and Halton points 1..=n; the seed only
    //    permutes the order in which they are submitted.
    let mut set: Vec<Vec<f64>> = Vec::with_capacity(settings.start_points + 1);
    if let Some(x) = start {
        set.push(x.to_vec());
    }
    set.extend((1..=settings.start_points as u64).map(|i| halton(i, &bases)));
    let mut order: Vec<usize> = (0..set.len()).collect();
    let mut rng = Rng::new(settings.seed);
    for i in (1..order.len()).rev() {
        let j = rng.below(i + 1);
        order.swap(i, j);
    }
    let submitted: Vec<Vec<f64>> = order.iter().map(|&i| set[i].clone()).collect();
    recorder.evaluate(&submitted, "start-set")?;
    // 1b. Faces: the projections of the best start points onto every face of the box (the
    //     optimum of a staircase cut by constraints often sits on a bound), one batch.
    let first: Vec<Option<f64>> = set
        .iter()
        .map(|x| recorder.memo.get(&super::point_key(x)).copied().flatten())
        .collect();
    let mut top: Vec<(usize, f64)> = first
        .iter()
        .enumerate()
        .filter_map(|(i, v)| v.map(|v| (i, v)))
        .collect();
    top.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut faces: Vec<Vec<f64>> = Vec::new();
    for &(i, _) in top.iter().take(settings.local_searches) {
        for k in 0..d {
            for bound in [0.0, 1.0] {
                let mut y = set[i].clone();
                y[k] = bound;
                faces.push(y);
            }
        }
    }
    recorder.evaluate(&faces, "start-set")?;
    set.extend(faces);
    Ok(set)
}

/// Step 2 of [`run`]: the basins, the best points of `set`, each at least `basin_separation`
/// (∞-norm) from every basin already chosen; ranked by value, ties by canonical index.
fn basins<O: Objective + ?Sized>(
    recorder: &Recorder<'_, O>,
    settings: &MultiStartSettings,
    set: &[Vec<f64>],
) -> Vec<Basin> {
    let values: Vec<Option<f64>> = set
        .iter()
        .map(|x| recorder.memo.get(&super::point_key(x)).copied().flatten())
        .collect();
    // 2. Basins: the best start points, each at least `basin_separation` (∞-norm) from every
    //    start already chosen; ranked by value, ties by canonical index.
    let mut ranked: Vec<(usize, f64)> = values
        .iter()
        .enumerate()
        .filter_map(|(i, v)| v.map(|v| (i, v)))
        .collect();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut basins: Vec<Basin> = Vec::new();
    for (i, v) in ranked {
        if basins.len() >= settings.local_searches {
            break;
        }
        if basins
            .iter()
            .all(|b| dist_inf(&b.x, &set[i]) >= settings.basin_separation)
        {
            basins.push(Basin {
                x: set[i].clone(),
                value: v,
                step: settings.initial_step,
                active: true,
            });
        }
    }
    basins
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halton_points_are_the_textbook_ones() {
        let b = primes(3);
        assert_eq!(b, vec![2, 3, 5]);
        assert_eq!(halton(1, &b), vec![0.5, 1.0 / 3.0, 0.2]);
        assert_eq!(halton(2, &b), vec![0.25, 2.0 / 3.0, 0.4]);
        assert!((halton(3, &b)[0] - 0.75).abs() < 1e-15);
    }

    #[test]
    fn poll_stays_in_the_box() {
        let p = poll(&[0.0, 0.95], 0.1);
        assert_eq!(p.len(), 3);
        assert!(p.iter().flatten().all(|v| (0.0..=1.0).contains(v)));
    }
}
