//! A symmetric positive definite banded system `A x = b`, solved by Cholesky factorisation,
//! for several right-hand sides at once.
//!
//! `A` is `m × m` with half-bandwidth `w` (`A_ij = 0` for `|i − j| > w`). Only the lower band
//! is stored, row by row: `A_ij` for `i − w <= j <= i`. The factor `A = L Lᵀ` has the same band
//! (Golub and Van Loan, *Matrix Computations*, 4th ed., algorithm 4.3.5):
//!
//! ```text
//! L_ij = (A_ij − Σ_{k = max(0, i−w)}^{j−1} L_ik L_jk) / L_jj     for max(0, i−w) <= j < i
//! L_ii = sqrt(A_ii − Σ_{k = max(0, i−w)}^{i−1} L_ik²)
//! ```
//!
//! then `L y = b` forward and `Lᵀ x = y` backward. The work is `O(m w²)` and the storage
//! `O(m w)`: for a B-spline fit `w` is the degree, so the solve costs next to nothing beside
//! assembling the normal equations.

#[derive(Clone, Debug)]
pub(crate) struct BandedSystem<const D: usize> {
    size: usize,
    width: usize,
    /// `band[i * (width + 1) + (i − j)] = A_ij`, then `L_ij` once factored.
    band: Vec<f64>,
    rhs: Vec<[f64; D]>,
}

impl<const D: usize> BandedSystem<D> {
    /// A zero system of `size` unknowns, each with `D` components, and half-bandwidth `width`.
    pub(crate) fn new(size: usize, width: usize) -> BandedSystem<D> {
        BandedSystem {
            size,
            width,
            band: vec![0.0; size * (width + 1)],
            rhs: vec![[0.0; D]; size],
        }
    }

    pub(crate) fn size(&self) -> usize {
        self.size
    }

    /// Adds `value` to `A_ij` and `A_ji` (`j <= i`, within the band; else ignored).
    #[inline]
    pub(crate) fn add(&mut self, i: usize, j: usize, value: f64) {
        debug_assert!(j <= i && i < self.size);
        if i - j <= self.width {
            self.band[i * (self.width + 1) + (i - j)] += value;
        }
    }

    /// Adds `value` to the right-hand side of unknown `i`.
    #[inline]
    pub(crate) fn add_rhs(&mut self, i: usize, value: [f64; D]) {
        for (r, v) in self.rhs[i].iter_mut().zip(value) {
            *r += v;
        }
    }

    /// The solution, or `None` when `A` is not (numerically) positive definite.
    pub(crate) fn solve(mut self) -> Option<Vec<[f64; D]>> {
        let (m, w) = (self.size, self.width);
        let stride = w + 1;
        let at = |i: usize, j: usize| i * stride + (i - j);
        // The largest diagonal entry sets the scale below which a pivot counts as zero.
        let scale = (0..m)
            .map(|i| self.band[at(i, i)].abs())
            .fold(0.0, f64::max);
        for i in 0..m {
            let lo = i.saturating_sub(w);
            for j in lo..i {
                let mut sum = self.band[at(i, j)];
                for k in lo.max(j.saturating_sub(w))..j {
                    sum -= self.band[at(i, k)] * self.band[at(j, k)];
                }
                self.band[at(i, j)] = sum / self.band[at(j, j)];
            }
            let mut diagonal = self.band[at(i, i)];
            for k in lo..i {
                diagonal -= self.band[at(i, k)] * self.band[at(i, k)];
            }
            if diagonal.is_nan() || diagonal <= 1e-14 * scale {
                return None;
            }
            self.band[at(i, i)] = diagonal.sqrt();
        }
        let mut x = self.rhs;
        for i in 0..m {
            for k in i.saturating_sub(w)..i {
                let l = self.band[at(i, k)];
                let xk = x[k];
                x[i].iter_mut().zip(xk).for_each(|(v, u)| *v -= l * u);
            }
            let l = self.band[at(i, i)];
            x[i].iter_mut().for_each(|v| *v /= l);
        }
        for i in (0..m).rev() {
            for k in i + 1..(i + w + 1).min(m) {
                let l = self.band[at(k, i)];
                let xk = x[k];
                x[i].iter_mut().zip(xk).for_each(|(v, u)| *v -= l * u);
            }
            let l = self.band[at(i, i)];
            x[i].iter_mut().for_each(|v| *v /= l);
        }
        Some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_banded_system_exactly() {
        // A = tridiagonal(-1, 4, -1) plus a second band 0.5, size 7; x known.
        let m = 7;
        let exact: Vec<[f64; 2]> = (0..m).map(|i| [i as f64 - 2.5, (i * i) as f64]).collect();
        let entry = |i: usize, j: usize| match i.abs_diff(j) {
            0 => 4.0,
            1 => -1.0,
            2 => 0.5,
            _ => 0.0,
        };
        let mut system = BandedSystem::<2>::new(m, 2);
        for i in 0..m {
            for j in i.saturating_sub(2)..=i {
                system.add(i, j, entry(i, j));
            }
            let mut b = [0.0; 2];
            for (j, xj) in exact.iter().enumerate() {
                b[0] += entry(i, j) * xj[0];
                b[1] += entry(i, j) * xj[1];
            }
            system.add_rhs(i, b);
        }
        let x = system.solve().unwrap();
        for (got, want) in x.iter().zip(&exact) {
            assert!((got[0] - want[0]).abs() < 1e-12 && (got[1] - want[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn refuses_a_singular_system() {
        let mut system = BandedSystem::<1>::new(2, 1);
        for (i, j) in [(0, 0), (1, 0), (1, 1)] {
            system.add(i, j, 1.0);
        }
        assert!(system.solve().is_none());
        assert_eq!(BandedSystem::<1>::new(0, 3).solve(), Some(vec![]));
    }
}
