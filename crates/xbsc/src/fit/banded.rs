//! A symmetric positive definite banded system `A x = b`, for several right-hand sides at once:
//! the normal equations of the fit, factored by the banded Cholesky of the diffusion solver
//! ([`xbsc_diffuse::banded`], whose documentation gives the method), one implementation for
//! both.
//!
//! `A` is `m × m` with half-bandwidth `w` (`A_ij = 0` for `|i − j| > w`). The work is
//! `O(m w²)` and the storage `O(m w)`: for a B-spline fit `w` is the degree, so the solve costs
//! next to nothing beside assembling the normal equations.

use xbsc_diffuse::banded::BandedCholesky;

#[derive(Clone, Debug)]
pub(crate) struct BandedSystem<const D: usize> {
    matrix: BandedCholesky,
    rhs: Vec<[f64; D]>,
}

impl<const D: usize> BandedSystem<D> {
    /// A zero system of `size` unknowns, each with `D` components, and half-bandwidth `width`;
    /// `None` when its memory cannot be had.
    pub(crate) fn new(size: usize, width: usize) -> Option<BandedSystem<D>> {
        Some(BandedSystem {
            matrix: BandedCholesky::new(size, width).ok()?,
            rhs: vec![[0.0; D]; size],
        })
    }

    pub(crate) fn size(&self) -> usize {
        self.matrix.size()
    }

    /// Adds `value` to `A_ij` and `A_ji` (`j <= i`, within the band; else ignored).
    #[inline]
    pub(crate) fn add(&mut self, i: usize, j: usize, value: f64) {
        debug_assert!(j <= i && i < self.size());
        self.matrix.add(i, j, value);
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
        if !self.matrix.factor() {
            return None;
        }
        let mut component = vec![0.0; self.size()];
        for d in 0..D {
            for (value, rhs) in component.iter_mut().zip(&self.rhs) {
                *value = rhs[d];
            }
            self.matrix.solve(&mut component);
            for (value, rhs) in component.iter().zip(&mut self.rhs) {
                rhs[d] = *value;
            }
        }
        Some(self.rhs)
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
        let mut system = BandedSystem::<2>::new(m, 2).unwrap();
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
        let mut system = BandedSystem::<1>::new(2, 1).unwrap();
        for (i, j) in [(0, 0), (1, 0), (1, 1)] {
            system.add(i, j, 1.0);
        }
        assert!(system.solve().is_none());
        assert_eq!(BandedSystem::<1>::new(0, 3).unwrap().solve(), Some(vec![]));
    }
}
