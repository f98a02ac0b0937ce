//! Banded Cholesky factorisation in `f64`: the coarsest multigrid level's direct solve, and the
//! least squares of the core's freehand fit (`xbsc::fit`), which share this one
//! implementation. A grid's 5-point operator with its unknowns numbered along the shorter side
//! couples each unknown only to those at most one line of the grid away, and the Cholesky
//! factor of a banded matrix keeps its band (Golub and Van Loan, "Matrix Computations", 4th
//! ed., algorithm 4.3.5):
//!
//! ```text
//! L_ij = (A_ij - sum_{k = max(0, i - b)}^{j - 1} L_ik L_jk) / L_jj     for max(0, i - b) <= j < i
//! L_ii = sqrt(A_ii - sum_{k = max(0, i - b)}^{i - 1} L_ik^2)
//! ```
//!
//! then `L y = b` forward and `L^T x = y` backward: for `n` unknowns and a half-bandwidth of
//! `b`, about `n b^2 / 2` multiply-adds to factor and `2 n b` to solve, against `n^3 / 6` and
//! `n^2` for the dense factor.

use crate::grid::try_refill;
use crate::simd::lanes_dot;
use crate::DiffuseError;

/// A symmetric positive definite matrix with `A[i][j] = 0` wherever `|i - j| > band`, then its
/// lower Cholesky factor `L`.
#[derive(Clone, Debug, Default)]
pub struct BandedCholesky {
    n: usize,
    band: usize,
    /// Row `i` holds `L[i][i - band..=i]`, `band + 1` values (those of columns below 0 are 0).
    lower: Vec<f64>,
}

impl BandedCholesky {
    /// A zero matrix of `n` unknowns and half-bandwidth `band`; see [`BandedCholesky::reset`].
    pub fn new(n: usize, band: usize) -> Result<Self, DiffuseError> {
        let mut matrix = BandedCholesky::default();
        matrix.reset(n, band)?;
        Ok(matrix)
    }

    /// Starts a matrix of `n` unknowns and half-bandwidth `band`, all 0 (reusing the storage);
    /// the caller sets its lower triangle with [`BandedCholesky::add`], then factors it.
    /// [`DiffuseError::OutOfMemory`] when `n (band + 1)` values cannot be allocated.
    pub fn reset(&mut self, n: usize, band: usize) -> Result<(), DiffuseError> {
        self.n = n;
        self.band = band;
        let len = n
            .checked_mul(band + 1)
            .ok_or(DiffuseError::OutOfMemory { bytes: usize::MAX })?;
        try_refill(&mut self.lower, len, 0.0)
    }

    /// The slot of `L[i][j]`, `i - band <= j <= i`.
    #[inline(always)]
    fn slot(&self, i: usize, j: usize) -> usize {
        i * (self.band + 1) + j + self.band - i
    }

    /// The number of unknowns.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Adds `value` to `A[i][j]` (and so to `A[j][i]`), `j <= i <= j + band`, `i` below the
    /// size. Returns `false`, changing nothing, for an entry outside the band or the matrix.
    pub fn add(&mut self, i: usize, j: usize, value: f64) -> bool {
        if j > i || i - j > self.band || i >= self.n {
            return false;
        }
        let slot = self.slot(i, j);
        self.lower[slot] += value;
        true
    }

    /// Factors the matrix in place, row by row (see the module documentation). Returns `false`
    /// when a pivot is not above `1e-14` times the largest diagonal entry: the matrix is not
    /// (numerically) positive definite.
    pub fn factor(&mut self) -> bool {
        let width = self.band + 1;
        let scale = (0..self.n)
            .map(|i| self.lower[i * width + self.band].abs())
            .fold(0.0, f64::max);
        let smallest = 1e-14 * scale;
        for i in 0..self.n {
            let first = i.saturating_sub(self.band);
            let (done, rest) = self.lower.split_at_mut(i * width);
            let row_i = &mut rest[..width];
            // Column m of row r sits at slot `m + band - r`: column `first` of row i at
            // `lead_i` (the diagonal at `band`).
            let lead_i = first + self.band - i;
            for k in first..i {
                let row_k = &done[k * width..(k + 1) * width];
                let (lead_k, len) = (first + self.band - k, k - first);
                let dot =
                    lanes_dot::<f64, 4>(&row_i[lead_i..lead_i + len], &row_k[lead_k..lead_k + len]);
                let ik = lead_i + len;
                row_i[ik] = (row_i[ik] - dot) / row_k[self.band];
            }
            let left = &row_i[lead_i..self.band];
            let pivot = row_i[self.band] - lanes_dot::<f64, 4>(left, left);
            // Also false for NaN.
            if pivot.partial_cmp(&smallest) != Some(std::cmp::Ordering::Greater) {
                return false;
            }
            row_i[self.band] = pivot.sqrt();
        }
        true
    }

    /// Solves `L L^T x = b` in place, `b` of the matrix's size, after
    /// [`BandedCholesky::factor`]: forward by rows (a dot product of each row's band), then
    /// backward by columns (each solved unknown taken out of the rows above it).
    pub fn solve(&self, b: &mut [f64]) {
        debug_assert_eq!(b.len(), self.n);
        let (band, width) = (self.band, self.band + 1);
        for i in 0..self.n {
            let first = i.saturating_sub(band);
            let row = &self.lower[i * width..(i + 1) * width];
            let dot = lanes_dot::<f64, 4>(&row[first + band - i..band], &b[first..i]);
            b[i] = (b[i] - dot) / row[band];
        }
        for i in (0..self.n).rev() {
            let first = i.saturating_sub(band);
            let row = &self.lower[i * width..(i + 1) * width];
            let value = b[i] / row[band];
            b[i] = value;
            for (bk, &lik) in b[first..i].iter_mut().zip(&row[first + band - i..band]) {
                *bk -= lik * value;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::{cholesky_in_place, cholesky_solve};

    /// A deterministic generator in `[0, 1)`.
    fn unit(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A random symmetric, strictly diagonally dominant (so positive definite) matrix of
    /// half-bandwidth `band`, dense and row-major.
    fn banded_matrix(n: usize, band: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in i.saturating_sub(band)..i {
                let value = unit(&mut state) - 0.5;
                a[i * n + j] = value;
                a[j * n + i] = value;
            }
        }
        for i in 0..n {
            let off: f64 = (0..n).filter(|&j| j != i).map(|j| a[i * n + j].abs()).sum();
            a[i * n + i] = off + 0.5 + unit(&mut state);
        }
        a
    }

    #[test]
    fn the_banded_solve_is_the_dense_one() {
        for (n, band) in [(1, 0), (5, 0), (7, 1), (30, 4), (61, 9), (40, 39), (12, 12)] {
            let a = banded_matrix(n, band, 3 + n as u64);
            let mut banded = BandedCholesky::default();
            banded.reset(n, band).unwrap();
            for i in 0..n {
                for j in i.saturating_sub(band)..=i {
                    assert!(banded.add(i, j, a[i * n + j]));
                }
            }
            assert!(banded.factor());
            let mut dense = a.clone();
            assert!(cholesky_in_place(&mut dense, n));
            let mut state = 99;
            let b: Vec<f64> = (0..n).map(|_| unit(&mut state) - 0.5).collect();
            let (mut x_banded, mut x_dense) = (b.clone(), b.clone());
            banded.solve(&mut x_banded);
            cholesky_solve(&dense, n, &mut x_dense);
            for (got, want) in x_banded.iter().zip(&x_dense) {
                assert!(
                    (got - want).abs() < 1e-12,
                    "{n}, {band}: {got} against {want}"
                );
            }
            // And it solves the system: A x = b.
            for i in 0..n {
                let ax: f64 = (0..n).map(|j| a[i * n + j] * x_banded[j]).sum();
                assert!((ax - b[i]).abs() < 1e-10, "{n}, {band}: row {i}");
            }
        }
    }

    #[test]
    fn an_indefinite_banded_matrix_is_refused() {
        let mut banded = BandedCholesky::default();
        banded.reset(3, 1).unwrap();
        for (i, j, value) in [
            (0, 0, 1.0),
            (1, 0, 2.0),
            (1, 1, 1.0),
            (2, 1, 0.5),
            (2, 2, 1.0),
        ] {
            assert!(banded.add(i, j, value));
        }
        assert!(!banded.factor());
        // Singular: refused rather than solved with a pivot of rounding error.
        let mut singular = BandedCholesky::new(2, 1).unwrap();
        for (i, j) in [(0, 0), (1, 0), (1, 1)] {
            assert!(singular.add(i, j, 1.0));
        }
        assert!(!singular.factor());
        // Entries outside the band or the matrix are refused.
        assert!(!singular.add(2, 0, 1.0) && !singular.add(0, 1, 1.0) && !singular.add(5, 5, 1.0));
        assert!(BandedCholesky::new(0, 3).unwrap().factor());
    }
}
