//! Bounded weighted nonlinear least squares of the engine parameters against a load table
//! (MODEL.md §1.13): each row is the plant's own test-bed steady state
//! ([`solve_engine_at_power`]); Levenberg–Marquardt on the scaled parameters with the bounds by
//! projection (an active set of parameters held at a bound that the gradient pushes outward),
//! identifiability from the singular values of the scaled Jacobian, standard errors
//! s² (JᵀJ)⁻¹ and the correlation matrix.

use nalgebra::{DMatrix, DVector};

use super::params::{defined_imep_mcr, Param};
use super::table::{EngineTable, Measured};
use crate::params::Plant;
use crate::plant::steady::solve_engine_at_power;
use crate::plant::Ship;
use crate::units::kg_per_j_to_g_per_kwh;

/// Largest a-priori standard error of a fitted parameter, as a fraction of its scale, for the
/// table to count as determining it: beyond it the parameter is held at the study value.
pub const MAX_RELATIVE_SE: f64 = 0.2;
/// Most Levenberg–Marquardt iterations.
const MAX_ITERATIONS: usize = 200;
/// Relative step of the central-difference Jacobian in the scaled unknowns.
const FD_STEP: f64 = 1e-6;

/// The model's value of every measured column at every row (column units, rows × columns):
/// SFOC = G_f/P_B, P_s, T_exh = T_eo and G_a of the test-bed steady state (MODEL.md §1.13).
pub fn model_values(plant: &Plant, table: &EngineTable) -> Result<Vec<Vec<f64>>, String> {
    let cond = plant
        .conditions
        .first()
        .ok_or_else(|| "the study defines no loading condition".to_string())?;
    let ship = Ship::with_condition(plant, cond).map_err(|e| e.to_string())?;
    table
        .rows
        .iter()
        .map(|row| {
            let (x, sig) = solve_engine_at_power(&ship, row.n, row.p_b, None).map_err(|e| {
                format!(
                    "load {} % ({:.1} rpm, {:.0} kW): {e}",
                    row.load_pct,
                    row.n * 60.0,
                    row.p_b / 1e3
                )
            })?;
            Ok(table
                .measured
                .iter()
                .map(|m| match m {
                    Measured::Sfoc => kg_per_j_to_g_per_kwh(sig.cyl.g_f / sig.cyl.p_b),
                    Measured::ScavengePressure => x.p_s / 1e5,
                    Measured::ExhaustTemperature => sig.cyl.t_eo,
                    Measured::AirFlow => sig.g_a,
                })
                .collect())
        })
        .collect()
}

/// Engine air flow G_a of the test-bed state at the table's 100 % row [kg/s]: the definition of
/// G_nom (MODEL.md §3, §1.13).
pub fn rating_air_flow(plant: &Plant, table: &EngineTable) -> Result<f64, String> {
    let cond = plant
        .conditions
        .first()
        .ok_or_else(|| "the study defines no loading condition".to_string())?;
    let ship = Ship::with_condition(plant, cond).map_err(|e| e.to_string())?;
    let r = table
        .rating()
        .ok_or_else(|| format!("{}: no 100 % row", table.path.display()))?;
    solve_engine_at_power(&ship, r.n, r.p_b, None)
        .map(|(_, sig)| sig.g_a)
        .map_err(|e| format!("rating point: {e}"))
}

/// The least-squares problem over a set of parameters: the plant with everything else fixed.
pub struct Problem<'a> {
    /// The plant whose other values stay (rating and G_nom already set).
    pub base: Plant,
    /// The table fitted.
    pub table: &'a EngineTable,
    /// The parameters of the unknown vector θ.
    pub params: Vec<Param>,
    /// Scale of each θ component (value = θ × scale).
    pub scales: Vec<f64>,
}

impl Problem<'_> {
    /// The plant at scaled parameters θ, with IMEP_MCR by its definition.
    pub fn plant_at(&self, theta: &[f64]) -> Plant {
        let mut plant = self.base.clone();
        for ((p, t), s) in self.params.iter().zip(theta).zip(&self.scales) {
            p.set(&mut plant.engine, t * s);
        }
        plant.engine.imep_mcr = defined_imep_mcr(&plant.engine);
        plant
    }

    /// Scaled residuals (model − measured)/σ, column by column.
    pub fn residuals(&self, theta: &[f64]) -> Result<DVector<f64>, String> {
        let model = model_values(&self.plant_at(theta), self.table)?;
        let t = self.table;
        let mut r = Vec::with_capacity(t.rows.len() * t.measured.len());
        for (k, m) in t.measured.iter().enumerate() {
            for (row, values) in t.rows.iter().zip(&model) {
                r.push((values[k] - row.values[k]) / m.sigma());
            }
        }
        Ok(DVector::from_vec(r))
    }

    /// Scaled bounds of θ.
    fn bounds(&self, j: usize) -> (f64, f64) {
        let (lo, hi) = self.params[j].bounds();
        (lo / self.scales[j], hi / self.scales[j])
    }

    /// Central-difference Jacobian of [`Problem::residuals`] (one-sided at a bound).
    pub fn jacobian(&self, theta: &[f64]) -> Result<DMatrix<f64>, String> {
        let m = self.table.rows.len() * self.table.measured.len();
        let mut jac = DMatrix::zeros(m, theta.len());
        for j in 0..theta.len() {
            let (lo, hi) = self.bounds(j);
            let h = FD_STEP * theta[j].abs().max(1.0);
            let up = (theta[j] + h).min(hi);
            let down = (theta[j] - h).max(lo);
            let at = |v: f64| {
                let mut t = theta.to_vec();
                t[j] = v;
                self.residuals(&t)
            };
            let col = (at(up)? - at(down)?) / (up - down);
            jac.set_column(j, &col);
        }
        Ok(jac)
    }

    /// θ projected into its bounds.
    fn project(&self, theta: &mut [f64]) {
        for (j, t) in theta.iter_mut().enumerate() {
            let (lo, hi) = self.bounds(j);
            *t = t.clamp(lo, hi);
        }
    }

    /// Whether θ_j sits at a bound.
    pub fn at_bound(&self, theta: &[f64], j: usize) -> bool {
        let (lo, hi) = self.bounds(j);
        theta[j] <= lo || theta[j] >= hi
    }
}

/// A converged least-squares fit.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Scaled parameters at the minimum.
    pub theta: Vec<f64>,
    /// Sum of squared scaled residuals.
    pub cost: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
}

/// Bounded Levenberg–Marquardt from θ0 (module docs): stops when a step changes θ by less than
/// 1e-12 (relative) or no damped step lowers the cost any more.
pub fn levenberg_marquardt(problem: &Problem<'_>, theta0: &[f64]) -> Result<Solution, String> {
    let mut theta = theta0.to_vec();
    problem.project(&mut theta);
    let mut r = problem.residuals(&theta)?;
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let n = theta.len();
    for it in 0..MAX_ITERATIONS {
        if n == 0 || cost == 0.0 {
            return Ok(Solution {
                theta,
                cost,
                iterations: it,
            });
        }
        let jac = problem.jacobian(&theta)?;
        let grad = jac.transpose() * &r;
        let a = jac.transpose() * &jac;
        // Parameters at a bound that the descent direction −g pushes outward stay there.
        let active: Vec<usize> = (0..n)
            .filter(|&j| {
                let (lo, hi) = problem.bounds(j);
                !((theta[j] <= lo && grad[j] > 0.0) || (theta[j] >= hi && grad[j] < 0.0))
            })
            .collect();
        let mut accepted = false;
        while lambda < 1e12 {
            let k = active.len();
            let dmax = active.iter().map(|&j| a[(j, j)]).fold(0.0, f64::max);
            let m = DMatrix::from_fn(k, k, |p, q| {
                let (i, j) = (active[p], active[q]);
                let d = if i == j {
                    lambda * a[(i, i)].max(1e-12 * dmax)
                } else {
                    0.0
                };
                a[(i, j)] + d
            });
            let g = DVector::from_fn(k, |p, _| -grad[active[p]]);
            let Some(step) = m.cholesky().map(|c| c.solve(&g)) else {
                lambda *= 4.0;
                continue;
            };
            let mut trial = theta.clone();
            for (p, &j) in active.iter().enumerate() {
                trial[j] += step[p];
            }
            problem.project(&mut trial);
            match problem.residuals(&trial) {
                Ok(rt) if rt.norm_squared() < cost => {
                    let change = trial
                        .iter()
                        .zip(&theta)
                        .map(|(a, b)| (a - b).abs() / b.abs().max(1.0))
                        .fold(0.0, f64::max);
                    theta = trial;
                    r = rt;
                    cost = r.norm_squared();
                    lambda = (lambda / 3.0).max(1e-12);
                    accepted = true;
                    if change < 1e-12 {
                        return Ok(Solution {
                            theta,
                            cost,
                            iterations: it + 1,
                        });
                    }
                    break;
                }
                _ => lambda *= 4.0,
            }
        }
        if !accepted {
            return Ok(Solution {
                theta,
                cost,
                iterations: it + 1,
            });
        }
    }
    Err(format!(
        "the engine fit did not converge in {MAX_ITERATIONS} Levenberg–Marquardt iterations (cost {cost:.4e})"
    ))
}

/// A-priori variances (σ-scaled residuals, s² = 1) of the columns `cols` of `jac`, from its
/// singular values (the smallest floored at 1e-14 of the largest, so an exactly collinear set
/// gives huge, ordered variances instead of infinities).
pub fn prior_variances(jac: &DMatrix<f64>, cols: &[usize]) -> Vec<f64> {
    if cols.is_empty() {
        return Vec::new();
    }
    let sub = DMatrix::from_fn(jac.nrows(), cols.len(), |i, j| jac[(i, cols[j])]);
    let svd = sub.svd(false, true);
    let Some(v_t) = svd.v_t else {
        return vec![f64::INFINITY; cols.len()];
    };
    let smax = svd.singular_values.max();
    (0..cols.len())
        .map(|j| {
            (0..svd.singular_values.len())
                .map(|k| {
                    let s = svd.singular_values[k].max(1e-14 * smax).max(1e-300);
                    v_t[(k, j)] * v_t[(k, j)] / (s * s)
                })
                .sum()
        })
        .collect()
}

/// Splits the columns `cols` of the scaled Jacobian into those the table determines and those it
/// cannot (a-priori relative standard error above [`MAX_RELATIVE_SE`]), holding the worst one at a
/// time. Returns (determined, held with their a-priori relative standard error).
pub fn identifiable(jac: &DMatrix<f64>, cols: &[usize]) -> (Vec<usize>, Vec<(usize, f64)>) {
    let mut free = cols.to_vec();
    let mut held = Vec::new();
    loop {
        let var = prior_variances(jac, &free);
        let worst = var
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, v)| (k, v.sqrt()));
        match worst {
            Some((k, se)) if se > MAX_RELATIVE_SE => held.push((free.remove(k), se)),
            _ => return (free, held),
        }
    }
}

/// Covariance s² (JᵀJ)⁻¹ of the scaled unknowns `cols` (None if JᵀJ is singular).
pub fn covariance(jac: &DMatrix<f64>, cols: &[usize], s2: f64) -> Option<DMatrix<f64>> {
    let sub = DMatrix::from_fn(jac.nrows(), cols.len(), |i, j| jac[(i, cols[j])]);
    let jtj = sub.transpose() * &sub;
    jtj.try_inverse().map(|inv| inv * s2)
}
