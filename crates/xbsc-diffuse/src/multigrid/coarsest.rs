//! The coarsest level, solved directly: a banded Cholesky factor of its operator.

use super::operator::Operator;
use crate::banded::BandedCholesky;
use crate::simd::wide;
use crate::DiffuseError;

/// The direct solve of the coarsest level.
#[derive(Default)]
pub(super) struct CoarsestFactor {
    /// The unknowns `(x, y)` of the coarsest level, numbered along its shorter side (row by
    /// row on a level no wider than high, column by column otherwise), so that a cell's
    /// neighbours are at most one line of the level away in the numbering: the band.
    pub(super) cells: Vec<(usize, usize)>,
    /// The Cholesky factor of the coarsest operator on those unknowns.
    pub(super) factor: BandedCholesky,
}

impl CoarsestFactor {
    pub(super) fn build(&mut self, op: &Operator) -> Result<(), DiffuseError> {
        let layout = op.layout;
        let (width, height) = (layout.width, layout.height);
        self.cells.clear();
        if width <= height {
            for y in 0..height {
                for x in 0..width {
                    if op.is_unknown(x, y) {
                        self.cells.push((x, y));
                    }
                }
            }
        } else {
            for x in 0..width {
                for y in 0..height {
                    if op.is_unknown(x, y) {
                        self.cells.push((x, y));
                    }
                }
            }
        }
        let mut position = vec![usize::MAX; width * height];
        for (i, &(x, y)) in self.cells.iter().enumerate() {
            position[y * width + x] = i;
        }
        // The couplings: east and south of each unknown (the stencil is symmetric), as
        // (row, column) of the lower triangle, with the band they need.
        let mut couplings = Vec::new();
        let mut band = 0;
        for (i, &(x, y)) in self.cells.iter().enumerate() {
            let s = op.half_stencil(x, y);
            for ((nx, ny), weight) in [((x + 1, y), s.east), ((x, y + 1), s.south)] {
                if weight != 0.0 {
                    let j = position[ny * width + nx];
                    let (row, column) = (i.max(j), i.min(j));
                    band = band.max(row - column);
                    couplings.push((row, column, -f64::from(weight)));
                }
            }
        }
        self.factor.reset(self.cells.len(), band)?;
        let diagonal = self.cells.iter().enumerate().map(|(i, &(x, y))| {
            let d = f64::from(op.half_stencil(x, y).diagonal);
            (i, i, d)
        });
        for (row, column, value) in diagonal.chain(couplings) {
            // Within the band and the matrix by construction.
            let stored = self.factor.add(row, column, value);
            debug_assert!(stored);
        }
        if !wide(
            #[inline(always)]
            || self.factor.factor(),
        ) {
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
    pub(super) factor: &'a BandedCholesky,
    /// The right-hand sides and solutions, a channel's after another.
    pub(super) rhs: &'a mut [f64],
}

impl CoarsestSolve<'_> {
    /// `x = A^-1 b`, channel by channel.
    pub(super) fn solve<const N: usize>(&mut self, op: &Operator, b: &[f32], x: &mut [f32]) {
        let layout = &op.layout;
        let n = self.cells.len();
        x.fill(0.0);
        if n == 0 {
            return;
        }
        for (k, rhs) in self.rhs.chunks_exact_mut(n).take(N).enumerate() {
            for (value, &(cx, cy)) in rhs.iter_mut().zip(self.cells) {
                *value = f64::from(b[layout.index(N, cx, cy, k)]);
            }
            wide(
                #[inline(always)]
                || self.factor.solve(rhs),
            );
        }
        for (k, rhs) in self.rhs.chunks_exact(n).take(N).enumerate() {
            for (value, &(cx, cy)) in rhs.iter().zip(self.cells) {
                x[layout.index(N, cx, cy, k)] = *value as f32;
            }
        }
    }
}
