//! LU factorisation of the iteration matrices `σ·I − J` (σ real or complex) with a banded block.
//!
//! The states are split into a dense *core* and a *band* (the order given by
//! [`super::JacobianPattern::with_band`]) whose block of `J` is banded with `kl` sub- and `ku`
//! super-diagonals; the core couples to the band only through a few columns. With the blocks
//!
//! ```text
//!     σI − J = [ A  B ]   core rows
//!              [ C  D ]   band rows
//! ```
//!
//! the band block D is factorised by banded LU with partial pivoting in compact band storage
//! (O(p·kl·(kl + ku)) for p band states), and the core by dense LU with partial pivoting of its Schur complement
//! `S = A − B·D⁻¹·C`, formed from the core columns of C that are not zero. A system without a band
//! is all core: plain dense LU. For the plant (11 core states, a tridiagonal pipe of 38) this is a
//! few thousand operations per factorisation against ≈ 40,000 for dense LU of order 49.

use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Sub};

use nalgebra::{Complex, DMatrix};

/// The arithmetic the factorisations need: real and complex doubles.
pub(crate) trait Scalar:
    Copy + PartialEq + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// The additive identity.
    const ZERO: Self;
    /// A real number as a scalar.
    fn real(x: f64) -> Self;
    /// |re| + |im|, the pivoting magnitude (as LINPACK and nalgebra use for complex pivots).
    fn norm1(self) -> f64;
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
    fn real(x: f64) -> Self {
        x
    }
    fn norm1(self) -> f64 {
        self.abs()
    }
}

impl Scalar for Complex<f64> {
    const ZERO: Self = Complex::new(0.0, 0.0);
    fn real(x: f64) -> Self {
        Complex::new(x, 0.0)
    }
    fn norm1(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
}

/// How the states split into a dense core and a band, and where the two blocks couple.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Layout {
    /// State indices of the core, ascending.
    core: Vec<usize>,
    /// State indices of the band block, in band order.
    band: Vec<usize>,
    /// Sub- and super-diagonals of the band block.
    kl: usize,
    ku: usize,
    /// Band positions of the band columns with entries in core rows (the non-zero columns of B).
    b_cols: Vec<usize>,
    /// Core positions of the core columns with entries in band rows (the non-zero columns of C).
    c_cols: Vec<usize>,
}

impl Layout {
    /// All `n` states in the core: dense LU.
    pub(crate) fn dense(n: usize) -> Self {
        Self {
            core: (0..n).collect(),
            band: Vec::new(),
            kl: 0,
            ku: 0,
            b_cols: Vec::new(),
            c_cols: Vec::new(),
        }
    }

    /// The split for the band `band` (state indices in band order, distinct) of a Jacobian
    /// whose column `j` has its structural non-zeros in the rows `rows_of_column[j]`.
    pub(crate) fn banded(rows_of_column: &[Vec<usize>], band: &[usize]) -> Self {
        let n = rows_of_column.len();
        // Position of each state: Ok(core position) or Err(band position).
        let mut place: Vec<Result<usize, usize>> = vec![Ok(0); n];
        for (pos, &j) in band.iter().enumerate() {
            place[j] = Err(pos);
        }
        let core: Vec<usize> = (0..n).filter(|&j| place[j].is_ok()).collect();
        for (pos, &j) in core.iter().enumerate() {
            place[j] = Ok(pos);
        }
        let (mut kl, mut ku) = (0, 0);
        let (mut b_cols, mut c_cols) = (Vec::new(), Vec::new());
        for (j, rows) in rows_of_column.iter().enumerate() {
            match place[j] {
                Ok(cj) => {
                    if rows.iter().any(|&i| place[i].is_err()) {
                        c_cols.push(cj);
                    }
                }
                Err(bj) => {
                    for &i in rows {
                        match place[i] {
                            Ok(_) => {
                                if b_cols.last() != Some(&bj) {
                                    b_cols.push(bj);
                                }
                            }
                            Err(bi) if bi > bj => kl = kl.max(bi - bj),
                            Err(bi) => ku = ku.max(bj - bi),
                        }
                    }
                }
            }
        }
        b_cols.sort_unstable();
        c_cols.sort_unstable();
        Self {
            core,
            band: band.to_vec(),
            kl,
            ku,
            b_cols,
            c_cols,
        }
    }

    /// The band block's shape.
    fn shape(&self) -> BandShape {
        BandShape {
            p: self.band.len(),
            kl: self.kl,
            ku: self.ku,
        }
    }

    /// Number of states.
    fn dim(&self) -> usize {
        self.core.len() + self.band.len()
    }
}

/// Index of the last entry of largest pivoting magnitude among `rows` (as `Iterator::max_by`
/// picks it: a later row wins a tie), where `value(r)` is row r's candidate.
fn pivot_row<T: Scalar>(
    rows: std::ops::RangeInclusive<usize>,
    value: impl Fn(usize) -> T,
) -> usize {
    let mut best = *rows.start();
    let mut best_norm = value(best).norm1();
    for r in rows.skip(1) {
        let norm = value(r).norm1();
        if best_norm.total_cmp(&norm) != Ordering::Greater {
            (best, best_norm) = (r, norm);
        }
    }
    best
}

/// `target[c] = target[c] − l·source[c]` over the paired entries, in order.
fn eliminate<T: Scalar>(target: &mut [T], source: &[T], l: T) {
    for (t, s) in target.iter_mut().zip(source) {
        *t = *t - l * *s;
    }
}

/// Dense LU with partial pivoting of a row-major `k × k` matrix, in place; `false` if a pivot is
/// exactly zero.
fn dense_factor<T: Scalar>(a: &mut [T], piv: &mut [usize], k: usize) -> bool {
    for j in 0..k {
        let p = pivot_row(j..=k - 1, |r| a[r * k + j]);
        piv[j] = p;
        if a[p * k + j] == T::ZERO {
            return false;
        }
        // Only the active columns: the multipliers stay where they were computed, as the
        // solve applies each interchange just before its elimination step (LAPACK's order).
        if p != j {
            let (upper, lower) = a.split_at_mut(p * k);
            upper[j * k + j..(j + 1) * k].swap_with_slice(&mut lower[j..k]);
        }
        let (upper, lower) = a.split_at_mut((j + 1) * k);
        let top = &upper[j * k..];
        let pivot = top[j];
        for row in lower.chunks_exact_mut(k) {
            let l = row[j] / pivot;
            row[j] = l;
            if l != T::ZERO {
                eliminate(&mut row[j + 1..], &top[j + 1..], l);
            }
        }
    }
    true
}

/// Solves with the factors of [`dense_factor`], in place.
fn dense_solve<T: Scalar>(a: &[T], piv: &[usize], k: usize, x: &mut [T]) {
    for j in 0..k {
        x.swap(j, piv[j]);
        let (head, tail) = x.split_at_mut(j + 1);
        let xj = head[j];
        for (xi, row) in tail.iter_mut().zip(a[(j + 1) * k..].chunks_exact(k)) {
            *xi = *xi - row[j] * xj;
        }
    }
    for j in (0..k).rev() {
        let row = &a[j * k..(j + 1) * k];
        let mut s = x[j];
        for (r, xc) in row[j + 1..].iter().zip(&x[j + 1..]) {
            s = s - *r * *xc;
        }
        x[j] = s / row[j];
    }
}

/// Compact storage of a `p × p` band matrix for [`band_factor`]: row i holds the columns
/// i − kl ..= i + kl + ku (the upper factor's width after row interchanges) at
/// `i·w + (j + kl − i)`, w = 2·kl + ku + 1.
#[derive(Debug, Clone, Copy)]
struct BandShape {
    p: usize,
    kl: usize,
    ku: usize,
}

impl BandShape {
    /// Stored entries per row.
    fn width(self) -> usize {
        2 * self.kl + self.ku + 1
    }

    /// Position of entry (i, j), for i − kl ≤ j ≤ i + kl + ku.
    fn at(self, i: usize, j: usize) -> usize {
        i * self.width() + j + self.kl - i
    }
}

/// Banded LU with partial pivoting (LAPACK's `gbtf2` order of operations), in place in the
/// compact storage of `shape`: the row interchanges widen the upper factor to `kl + ku`
/// super-diagonals. `false` if a pivot is exactly zero.
fn band_factor<T: Scalar>(a: &mut [T], piv: &mut [usize], shape: BandShape) -> bool {
    let BandShape { p, kl, ku } = shape;
    if (kl, ku) == (1, 1) {
        return tridiagonal_factor(&mut a[..4 * p], &mut piv[..p]);
    }
    let w = shape.width();
    for j in 0..p {
        let last_row = (j + kl).min(p - 1);
        let last_col = (j + kl + ku).min(p - 1);
        // Columns j..=last_col of row i are stored from `shape.at(i, j)` on, contiguously.
        let span = last_col - j + 1;
        let r = pivot_row(j..=last_row, |r| a[shape.at(r, j)]);
        piv[j] = r;
        if a[shape.at(r, j)] == T::ZERO {
            return false;
        }
        if r != j {
            let (upper, lower) = a.split_at_mut(shape.at(r, j));
            upper[shape.at(j, j)..shape.at(j, j) + span].swap_with_slice(&mut lower[..span]);
        }
        let (upper, lower) = a.split_at_mut((j + 1) * w);
        let top = &upper[shape.at(j, j)..shape.at(j, j) + span];
        let pivot = top[0];
        for i in j + 1..=last_row {
            let start = shape.at(i, j) - (j + 1) * w;
            let row = &mut lower[start..start + span];
            let l = row[0] / pivot;
            row[0] = l;
            if l != T::ZERO {
                eliminate(&mut row[1..], &top[1..], l);
            }
        }
    }
    true
}

/// Solves with the factors of [`band_factor`], in place.
fn band_solve<T: Scalar>(a: &[T], piv: &[usize], shape: BandShape, x: &mut [T]) {
    let BandShape { p, kl, ku } = shape;
    if (kl, ku) == (1, 1) {
        return tridiagonal_solve(a, piv, x);
    }
    for j in 0..p {
        x.swap(j, piv[j]);
        let xj = x[j];
        for i in j + 1..=(j + kl).min(p - 1) {
            x[i] = x[i] - a[shape.at(i, j)] * xj;
        }
    }
    for j in (0..p).rev() {
        let end = (j + kl + ku + 1).min(p);
        let row = &a[shape.at(j, j)..shape.at(j, j) + (end - j)];
        let mut s = x[j];
        for (r, xc) in row[1..].iter().zip(&x[j + 1..end]) {
            s = s - *r * *xc;
        }
        x[j] = s / row[0];
    }
}

/// [`band_factor`] for one sub- and one super-diagonal (rows of four: the columns i − 1 ..= i + 2),
/// with the same operations in the same order.
fn tridiagonal_factor<T: Scalar>(a: &mut [T], piv: &mut [usize]) -> bool {
    let p = piv.len();
    for (j, pivot_of_j) in piv.iter_mut().enumerate() {
        let (top, below) = (4 * j + 1, 4 * j + 4);
        let r = if j + 1 < p && a[top].norm1().total_cmp(&a[below].norm1()) != Ordering::Greater {
            j + 1
        } else {
            j
        };
        *pivot_of_j = r;
        if j + 1 == p {
            return a[top] != T::ZERO;
        }
        // Columns j ..= min(j + 2, p − 1) of rows j and j + 1.
        let span = (p - j).min(3);
        if r != j {
            for c in 0..span {
                a.swap(top + c, below + c);
            }
        }
        let pivot = a[top];
        if pivot == T::ZERO {
            return false;
        }
        let l = a[below] / pivot;
        a[below] = l;
        if l != T::ZERO {
            for c in 1..span {
                a[below + c] = a[below + c] - l * a[top + c];
            }
        }
    }
    true
}

/// [`band_solve`] for one sub- and one super-diagonal (rows of four: the columns i − 1 ..= i + 2),
/// with the same operations in the same order.
fn tridiagonal_solve<T: Scalar>(a: &[T], piv: &[usize], x: &mut [T]) {
    let p = x.len();
    let (a, piv) = (&a[..4 * p], &piv[..p]);
    for j in 0..p {
        x.swap(j, piv[j]);
        if j + 1 < p {
            x[j + 1] = x[j + 1] - a[4 * (j + 1)] * x[j];
        }
    }
    for j in (0..p).rev() {
        let row = &a[4 * j + 1..4 * j + 4];
        let mut s = x[j];
        if j + 1 < p {
            s = s - row[1] * x[j + 1];
            if j + 2 < p {
                s = s - row[2] * x[j + 2];
            }
        }
        x[j] = s / row[0];
    }
}

/// The LU factors of `σ·I − J` in a [`Layout`], in buffers that are reused from one
/// factorisation to the next.
pub(crate) struct IterationLu<T> {
    /// LU of the Schur complement S (row-major, core × core) and its pivots.
    s: Vec<T>,
    s_piv: Vec<usize>,
    /// Banded LU of D (compact band storage) and its pivots.
    d: Vec<T>,
    d_piv: Vec<usize>,
    /// B restricted to its non-zero columns: `b[r * nb + m]` = B(r, b_cols[m]).
    b: Vec<T>,
    /// D⁻¹·C for the non-zero columns of C: `x[m * p + i]` = (D⁻¹C)(i, c_cols[m]).
    x: Vec<T>,
    /// Scratch for the core and band parts of a right-hand side.
    core_work: Vec<T>,
    band_work: Vec<T>,
}

impl<T: Scalar> IterationLu<T> {
    /// Buffers for the factors of a matrix in `layout` (not yet factorised).
    pub(crate) fn new(layout: &Layout) -> Self {
        let (k, p) = (layout.core.len(), layout.band.len());
        let (nb, nc) = (layout.b_cols.len(), layout.c_cols.len());
        Self {
            s: vec![T::ZERO; k * k],
            s_piv: vec![0; k],
            d: vec![T::ZERO; p * layout.shape().width()],
            d_piv: vec![0; p],
            b: vec![T::ZERO; k * nb],
            x: vec![T::ZERO; nc * p],
            core_work: vec![T::ZERO; k],
            band_work: vec![T::ZERO; p],
        }
    }

    /// Factorises `sigma·I − jac` in `layout` (the one of [`IterationLu::new`]); `false` if a
    /// pivot is exactly zero (the factors are then unusable).
    pub(crate) fn factor(&mut self, layout: &Layout, jac: &DMatrix<f64>, sigma: T) -> bool {
        let (k, p) = (layout.core.len(), layout.band.len());
        let nb = layout.b_cols.len();
        let entry = |i: usize, j: usize| {
            let v = T::real(-jac[(i, j)]);
            if i == j {
                v + sigma
            } else {
                v
            }
        };
        let shape = layout.shape();
        let d = &mut self.d;
        for (bi, &i) in layout.band.iter().enumerate() {
            let lo = bi.saturating_sub(layout.kl);
            let hi = (bi + layout.ku).min(p.saturating_sub(1));
            for bj in lo..=hi {
                d[shape.at(bi, bj)] = entry(i, layout.band[bj]);
            }
            // The row interchanges' fill-in space (no other stored entry outside the band
            // is ever read).
            for bj in hi + 1..=(bi + layout.kl + layout.ku).min(p.saturating_sub(1)) {
                d[shape.at(bi, bj)] = T::ZERO;
            }
        }
        if p > 0 && !band_factor(d, &mut self.d_piv, shape) {
            return false;
        }
        for (m, &cj) in layout.c_cols.iter().enumerate() {
            let col = &mut self.x[m * p..(m + 1) * p];
            for (bi, &i) in layout.band.iter().enumerate() {
                col[bi] = entry(i, layout.core[cj]);
            }
            band_solve(d, &self.d_piv, shape, col);
        }
        let (b, s, x) = (&mut self.b, &mut self.s, &self.x);
        for (r, &i) in layout.core.iter().enumerate() {
            for (m, &bj) in layout.b_cols.iter().enumerate() {
                b[r * nb + m] = entry(i, layout.band[bj]);
            }
            for (c, &j) in layout.core.iter().enumerate() {
                s[r * k + c] = entry(i, j);
            }
            for (m, &cj) in layout.c_cols.iter().enumerate() {
                let bx = (0..nb).fold(T::ZERO, |acc, q| {
                    acc + b[r * nb + q] * x[m * p + layout.b_cols[q]]
                });
                s[r * k + cj] = s[r * k + cj] - bx;
            }
        }
        dense_factor(s, &mut self.s_piv, k)
    }

    /// Overwrites `rhs` (all states, in state order) with the solution of `(σ·I − J)·v = rhs`,
    /// with the factors of the last successful [`IterationLu::factor`].
    pub(crate) fn solve(&mut self, layout: &Layout, rhs: &mut [T]) {
        debug_assert_eq!(rhs.len(), layout.dim());
        let (k, p) = (layout.core.len(), layout.band.len());
        let nb = layout.b_cols.len();
        let (r, z) = (&mut self.core_work, &mut self.band_work);
        for (zi, &i) in z.iter_mut().zip(&layout.band) {
            *zi = rhs[i];
        }
        if p > 0 {
            band_solve(&self.d, &self.d_piv, layout.shape(), z);
        }
        for (row, (ri, &i)) in r.iter_mut().zip(&layout.core).enumerate() {
            let bz = self.b[row * nb..(row + 1) * nb]
                .iter()
                .zip(&layout.b_cols)
                .fold(T::ZERO, |acc, (bq, &col)| acc + *bq * z[col]);
            *ri = rhs[i] - bz;
        }
        dense_solve(&self.s, &self.s_piv, k, r);
        for (m, &cj) in layout.c_cols.iter().enumerate() {
            let xc = r[cj];
            let x_col = &self.x[m * p..(m + 1) * p];
            for (zi, xi) in z.iter_mut().zip(x_col) {
                *zi = *zi - *xi * xc;
            }
        }
        for (ri, &i) in r.iter().zip(&layout.core) {
            rhs[i] = *ri;
        }
        for (zi, &i) in z.iter().zip(&layout.band) {
            rhs[i] = *zi;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 7-state system: core {0, 5}, band [1, 2, 3, 4, 6] tridiagonal, coupled through the
    /// band's ends; σI − J solved by the structured LU matches the dense LU of nalgebra.
    #[test]
    fn structured_solve_matches_dense_lu() {
        let n = 7;
        let band = [1, 2, 3, 4, 6];
        let mut nz = vec![
            (0, 0),
            (0, 5),
            (5, 0),
            (5, 5),
            (0, 1),
            (5, 6),
            (1, 5),
            (6, 0),
        ];
        for w in band.windows(2) {
            nz.extend([(w[0], w[1]), (w[1], w[0])]);
        }
        nz.extend(band.iter().map(|&i| (i, i)));
        let mut rows = vec![Vec::new(); n];
        for &(i, j) in &nz {
            rows[j].push(i);
        }
        let layout = Layout::banded(&rows, &band);
        assert_eq!((layout.kl, layout.ku), (1, 1));
        let mut jac = DMatrix::zeros(n, n);
        for (k, &(i, j)) in nz.iter().enumerate() {
            // Zero diagonal in the band: the pivoting has to swap rows.
            jac[(i, j)] = if i == j && i != 0 {
                0.0
            } else {
                1.0 + (k as f64).sin()
            };
        }
        let sigma = Complex::new(0.3, 2.0);
        let mut lu = IterationLu::new(&layout);
        assert!(lu.factor(&layout, &jac, sigma));
        let rhs: Vec<Complex<f64>> = (0..n)
            .map(|i| Complex::new(i as f64 + 1.0, (i as f64).cos()))
            .collect();
        let mut v = rhs.clone();
        lu.solve(&layout, &mut v);
        let m = DMatrix::from_fn(n, n, |i, j| {
            let d = if i == j {
                sigma
            } else {
                Complex::new(0.0, 0.0)
            };
            d - Complex::new(jac[(i, j)], 0.0)
        });
        let residual = &m * nalgebra::DVector::from_vec(v) - nalgebra::DVector::from_vec(rhs);
        assert!(residual.norm() < 1e-12, "{residual}");
        let mut dense = IterationLu::new(&Layout::dense(n));
        assert!(dense.factor(&Layout::dense(n), &jac, 0.7));
        let mut w = vec![1.0; n];
        dense.solve(&Layout::dense(n), &mut w);
        let m = DMatrix::from_fn(n, n, |i, j| f64::from(i == j) * 0.7 - jac[(i, j)]);
        let residual =
            &m * nalgebra::DVector::from_vec(w) - nalgebra::DVector::from_element(n, 1.0);
        assert!(residual.norm() < 1e-12, "{residual}");
    }

    #[test]
    fn singular_matrices_are_reported() {
        let jac = DMatrix::from_element(3, 3, 1.0);
        assert!(!IterationLu::new(&Layout::dense(3)).factor(&Layout::dense(3), &jac, 0.0));
    }
}
