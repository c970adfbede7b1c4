//! Forward-difference Jacobians, dense and column-grouped (Curtis–Powell–Reid).

use std::cell::Cell;

use nalgebra::DMatrix;

use super::linear::Layout;
use super::{IntegrationError, ModelFault, OdeSystem};

/// √ε for f64 (2⁻²⁶), the relative forward-difference increment.
const SQRT_EPS: f64 = 1.490_116_119_384_765_6e-8;

/// What the integrator knows where it asks for a Jacobian, and a counter of the extra RHS
/// evaluations the finite-difference routines make (reported as [`super::Stats::n_rhs_jac`]).
#[derive(Debug)]
pub struct JacobianContext<'a> {
    f: &'a [f64],
    scale: &'a [f64],
    rhs_calls: Cell<usize>,
}

impl<'a> JacobianContext<'a> {
    /// Context for a Jacobian at a point where `f(t, y) = f`; `scale[j]` (> 0) is a typical
    /// magnitude of state j, the floor of its increment `√ε·max(|y_j|, scale_j)`.
    ///
    /// The integrator passes `atol_j / rtol`, the magnitude at which the absolute and relative
    /// tolerances balance (MODEL.md's atol list is rtol × the states' typical sizes). A floor of
    /// `atol_j` itself would be far too small for a state that starts at zero: with
    /// y' = −1e6·(y − cos t), y = 0, atol = 1e-10 the difference would drown in the round-off
    /// of f ≈ 1e6.
    pub fn new(f: &'a [f64], scale: &'a [f64]) -> Self {
        Self {
            f,
            scale,
            rhs_calls: Cell::new(0),
        }
    }

    /// `f(t, y)` at the Jacobian's point.
    pub fn f(&self) -> &[f64] {
        self.f
    }

    /// Typical state magnitudes, the floor of the increment scale.
    pub fn scale(&self) -> &[f64] {
        self.scale
    }

    /// RHS evaluations made through this context by the finite-difference routines.
    pub fn rhs_calls(&self) -> usize {
        self.rhs_calls.get()
    }

    /// Forward-difference increment for state `j` at value `y_j`, rounded so that
    /// `y_j + δ` is exact.
    fn increment(&self, j: usize, y_j: f64) -> f64 {
        let raw = SQRT_EPS * y_j.abs().max(self.scale[j]);
        let raw = if raw > 0.0 { raw } else { SQRT_EPS };
        (y_j + raw) - y_j
    }

    /// Evaluates `f(t, y)` into `out`, counting the call and rejecting non-finite values.
    fn eval<S: OdeSystem + ?Sized>(
        &self,
        system: &S,
        t: f64,
        y: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelFault> {
        self.rhs_calls.set(self.rhs_calls.get() + 1);
        system.rhs(t, y, out)?;
        match out.iter().position(|v| !v.is_finite()) {
            Some(i) => Err(ModelFault::new(format!(
                "non-finite derivative {} of state {i} in a finite-difference Jacobian at t = {t}",
                out[i]
            ))),
            None => Ok(()),
        }
    }

    fn check_dims(&self, n: usize, y: &[f64], jac: &DMatrix<f64>) {
        assert_eq!(y.len(), n, "y has the wrong length");
        assert_eq!(self.f.len(), n, "JacobianContext::f has the wrong length");
        assert_eq!(
            self.scale.len(),
            n,
            "JacobianContext::scale has the wrong length"
        );
        assert_eq!(jac.shape(), (n, n), "jac has the wrong shape");
    }
}

/// Dense forward-difference Jacobian: one RHS evaluation per column, increment
/// `δ_j = √ε·max(|y_j|, scale_j)` ([`JacobianContext::new`]), rounded so that `y_j + δ_j` is exact.
///
/// # Panics
/// If `y`, `ctx` or `jac` do not match `system.dim()`.
pub fn finite_difference_jacobian<S: OdeSystem + ?Sized>(
    system: &S,
    t: f64,
    y: &[f64],
    ctx: &JacobianContext<'_>,
    jac: &mut DMatrix<f64>,
) -> Result<(), ModelFault> {
    let n = system.dim();
    ctx.check_dims(n, y, jac);
    let mut yp = y.to_vec();
    let mut fp = vec![0.0; n];
    for j in 0..n {
        let delta = ctx.increment(j, y[j]);
        yp[j] = y[j] + delta;
        ctx.eval(system, t, &yp, &mut fp)?;
        yp[j] = y[j];
        for (i, (fpi, fi)) in fp.iter().zip(ctx.f).enumerate() {
            jac[(i, j)] = (fpi - fi) / delta;
        }
    }
    Ok(())
}

/// Forward-difference Jacobian with structurally independent columns perturbed together: one
/// RHS evaluation per column group of `pattern`; entries outside the pattern are set to zero.
///
/// # Panics
/// If `y`, `ctx`, `jac` or `pattern` do not match `system.dim()`.
pub fn grouped_finite_difference_jacobian<S: OdeSystem + ?Sized>(
    system: &S,
    t: f64,
    y: &[f64],
    pattern: &JacobianPattern,
    ctx: &JacobianContext<'_>,
    jac: &mut DMatrix<f64>,
) -> Result<(), ModelFault> {
    let n = system.dim();
    ctx.check_dims(n, y, jac);
    assert_eq!(pattern.dim, n, "JacobianPattern has the wrong dimension");
    jac.fill(0.0);
    let mut yp = y.to_vec();
    let mut fp = vec![0.0; n];
    let mut delta = vec![0.0; n];
    for group in &pattern.groups {
        for &j in group {
            delta[j] = ctx.increment(j, y[j]);
            yp[j] = y[j] + delta[j];
        }
        ctx.eval(system, t, &yp, &mut fp)?;
        for &j in group {
            yp[j] = y[j];
            for &i in &pattern.rows_of_column[j] {
                jac[(i, j)] = (fp[i] - ctx.f[i]) / delta[j];
            }
        }
    }
    Ok(())
}

/// Structural non-zeros of a Jacobian and a greedy Curtis–Powell–Reid grouping of its columns
/// (no two columns of a group share a row), so a grouped finite-difference Jacobian costs one
/// RHS evaluation per group instead of one per column.
///
/// A pattern may also name a *band* ([`JacobianPattern::with_band`]): states whose block of the
/// Jacobian is banded in the given order. The integrator then factorises its iteration matrices
/// by banded LU of that block and dense LU of the rest's Schur complement, and takes every entry
/// outside the pattern as zero there too.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JacobianPattern {
    dim: usize,
    rows_of_column: Vec<Vec<usize>>,
    groups: Vec<Vec<usize>>,
    /// The split of the states into dense core and band for the iteration matrices.
    layout: Layout,
}

impl JacobianPattern {
    /// Pattern of a `dim × dim` Jacobian whose possibly non-zero entries are the `(row, column)`
    /// pairs in `nonzeros` (duplicates allowed). An entry ∂f_i/∂y_j that is left out is taken
    /// as exactly zero.
    pub fn new(
        dim: usize,
        nonzeros: impl IntoIterator<Item = (usize, usize)>,
    ) -> Result<Self, IntegrationError> {
        let mut rows_of_column = vec![Vec::new(); dim];
        for (i, j) in nonzeros {
            if i >= dim || j >= dim {
                return Err(IntegrationError::InvalidInput {
                    reason: format!(
                        "Jacobian pattern entry ({i}, {j}) outside a {dim}×{dim} matrix"
                    ),
                });
            }
            rows_of_column[j].push(i);
        }
        for rows in &mut rows_of_column {
            rows.sort_unstable();
            rows.dedup();
        }
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut rows_taken: Vec<Vec<bool>> = Vec::new();
        for (j, rows) in rows_of_column.iter().enumerate() {
            let free = rows_taken
                .iter()
                .position(|taken| rows.iter().all(|&i| !taken[i]));
            let g = free.unwrap_or_else(|| {
                groups.push(Vec::new());
                rows_taken.push(vec![false; dim]);
                groups.len() - 1
            });
            groups[g].push(j);
            for &i in rows {
                rows_taken[g][i] = true;
            }
        }
        Ok(Self {
            dim,
            rows_of_column,
            groups,
            layout: Layout::dense(dim),
        })
    }

    /// The same pattern with the states `band` (distinct indices, in band order) as its banded
    /// block; the band's widths follow from the pattern. Worth it when the band is long and
    /// narrow and couples to the other states through few rows and columns, as a pipe discretised
    /// by the method of lines does.
    pub fn with_band(mut self, band: Vec<usize>) -> Result<Self, IntegrationError> {
        let mut seen = vec![false; self.dim];
        for &j in &band {
            if j >= self.dim || seen[j] {
                return Err(IntegrationError::InvalidInput {
                    reason: format!(
                        "band state {j} is outside the {0}×{0} pattern or repeated",
                        self.dim
                    ),
                });
            }
            seen[j] = true;
        }
        self.layout = if band.is_empty() {
            Layout::dense(self.dim)
        } else {
            Layout::banded(&self.rows_of_column, &band)
        };
        Ok(self)
    }

    /// The split of the states into dense core and band for the iteration matrices.
    pub(crate) fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Dimension of the Jacobian.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Column groups: each is a set of columns with disjoint row patterns.
    pub fn groups(&self) -> &[Vec<usize>] {
        &self.groups
    }
}
