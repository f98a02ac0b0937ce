//! The coarsest level, solved directly: a dense Cholesky factor of its operator.

use super::operator::Operator;
use crate::dense::{cholesky_in_place, cholesky_solve_lanes};
use crate::grid::try_refill;
use crate::DiffuseError;

/// The direct solve of the coarsest level.
#[derive(Default)]
pub(super) struct CoarsestFactor {
    /// The unknowns `(x, y)` of the coarsest level.
    pub(super) cells: Vec<(usize, usize)>,
    /// Lower Cholesky factor of the coarsest operator on those unknowns.
    pub(super) factor: Vec<f64>,
}

impl CoarsestFactor {
    pub(super) fn build(&mut self, op: &Operator) -> Result<(), DiffuseError> {
        let layout = op.layout;
        self.cells.clear();
        for y in 0..layout.height {
            for x in 0..layout.width {
                if op.is_unknown(x, y) {
                    self.cells.push((x, y));
                }
            }
        }
        let n = self.cells.len();
        let mut position = vec![usize::MAX; layout.width * layout.height];
        for (i, &(x, y)) in self.cells.iter().enumerate() {
            position[y * layout.width + x] = i;
        }
        try_refill(&mut self.factor, n * n, 0.0)?;
        for (i, &(x, y)) in self.cells.iter().enumerate() {
            let s = op.half_stencil(x, y);
            self.factor[i * n + i] = f64::from(s.diagonal);
            for ((nx, ny), weight) in [((x + 1, y), s.east), ((x, y + 1), s.south)] {
                if weight != 0.0 {
                    let j = position[ny * layout.width + nx];
                    self.factor[i * n + j] = -f64::from(weight);
                    self.factor[j * n + i] = -f64::from(weight);
                }
            }
        }
        if !cholesky_in_place(&mut self.factor, n) {
            // Cannot happen for the Galerkin operator of a nonsingular problem; report it
            // rather than return a wrong answer.
            return Err(DiffuseError::Internal(
                "the coarsest multigrid operator is not positive definite",
            ));
        }
        Ok(())
    }
}

pub(super) struct CoarsestSolve<'a> {
    pub(super) cells: &'a [(usize, usize)],
    pub(super) factor: &'a [f64],
    pub(super) rhs: &'a mut [[f64; 4]],
}

impl CoarsestSolve<'_> {
    /// `x = A^-1 b` (at most 4 channels).
    pub(super) fn solve<const N: usize>(&mut self, op: &Operator, b: &[f32], x: &mut [f32]) {
        let layout = &op.layout;
        for (value, &(cx, cy)) in self.rhs.iter_mut().zip(self.cells) {
            *value = std::array::from_fn(|k| {
                if k < N {
                    f64::from(b[layout.index(N, cx, cy, k)])
                } else {
                    0.0
                }
            });
        }
        cholesky_solve_lanes(self.factor, self.cells.len(), self.rhs);
        x.fill(0.0);
        for (value, &(cx, cy)) in self.rhs.iter().zip(self.cells) {
            for k in 0..N {
                x[layout.index(N, cx, cy, k)] = value[k] as f32;
            }
        }
    }
}
