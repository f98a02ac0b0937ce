//! The multigrid hierarchy: Galerkin coarsening of the 5-point operator on the free pixels,
//! red-black Gauss-Seidel smoothing and a symmetric W-cycle, used as the preconditioner of the
//! conjugate gradients in [`crate::Solver`].
//!
//! Every level holds the same kind of operator, a 5-point stencil with variable weights on a
//! grid of cells:
//!
//! `(A x)_p = d_p x_p - sum_{q 4-neighbour of p} w_pq x_q`
//!
//! At the finest level the cells are the pixels, `w_pq = 1` between two free pixels (0 when
//! either is fixed or outside the grid) and `d_p` is the number of neighbours `p` has inside the
//! grid: the standard 5-point Laplacian with zero flux through the border, fixed neighbours
//! moved to the right-hand side (Dirichlet elimination). Fixed pixels are not unknowns: `d_p = 0`.
//!
//! A coarse cell aggregates a 2 x 2 block of cells; it is an unknown when at least one child is.
//! With `P` the piecewise-constant interpolation restricted to the free children, the coarse
//! operator is exactly `A_c = P^T A P`: `w_IJ` sums the weights of the fine edges between the
//! blocks I and J, and `d_I` sums the children's `d` minus twice the weights inside the block.
//! So a coarse operator is again a 5-point stencil, and it keeps every Dirichlet coupling as
//! the excess of `d_I` over its weights, however thin the fixed curves are: no curve is lost
//! when coarsening. `A_c` is symmetric positive definite whenever `A` is (P has full column
//! rank).
//!
//! The cycle: one red-black Gauss-Seidel sweep (red then black), the residual restricted by
//! `P^T`, the coarse correction (two visits of the coarser level, a W-cycle), interpolated by
//! `P` and scaled by [`COARSE_CORRECTION_SCALE`], then one sweep in the reverse order (black
//! then red), so the cycle is a symmetric operator. Piecewise-constant interpolation
//! under-corrects smooth errors; the scale compensates (Braess, "Towards algebraic multigrid
//! for elliptic problems of second order", Computing 55, 1995). The W-cycle costs about twice
//! the coarse work of a V-cycle, little next to the finest level, and halves the iteration
//! count on curve images (6 instead of 13 at 700 x 700).
//!
//! Cells are stored with one ring of padding cells (weight 0, value 0) so the stencil needs no
//! bounds checks, and every cell holds four `f32` lanes: up to four colour channels are smoothed
//! in one pass over memory. The finest level is the one that costs: its smoothing, residual and
//! restriction run as one pass over the rows (a row is relaxed red, the row above it black, the
//! row above that gets its residual), and its interpolation and post-smoothing as another.

use crate::dense::{cholesky_in_place, cholesky_solve_lanes};
use crate::grid::try_refill;
use crate::DiffuseError;

/// Four channels of one cell.
pub(crate) type Px = [f32; 4];

pub(crate) const ZERO: Px = [0.0; 4];

/// The factor on the coarse-grid correction (see the module documentation). Below 2, so the
/// cycle stays a positive definite preconditioner; 1.6 gave the fewest iterations.
pub(crate) const COARSE_CORRECTION_SCALE: f32 = 1.6;

/// How many times each level visits the next coarser one: 2 is a W-cycle.
pub(crate) const COARSE_VISITS: usize = 2;

/// Coarsening stops at a level with at most this many cells, which is solved directly.
const COARSEST_CELLS: usize = 64;

/// The coefficients of one cell: `[1 / d, d, w_east, w_south]`, with `1 / d = 0` where the
/// cell is not an unknown (so relaxation leaves it at 0).
type Cell = [f32; 4];
const INVERSE: usize = 0;
const DIAGONAL: usize = 1;
const EAST: usize = 2;
const SOUTH: usize = 3;

/// The 5-point operator of one level on a padded grid.
#[derive(Default)]
pub(crate) struct Operator {
    pub width: usize,
    pub height: usize,
    /// `width + 2`: cells per padded row.
    pub stride: usize,
    cells: Vec<Cell>,
}

impl Operator {
    pub fn cell_count(&self) -> usize {
        self.stride * (self.height + 2)
    }

    /// The padded index of unpadded cell `(x, y)`.
    #[inline]
    pub fn index(&self, x: usize, y: usize) -> usize {
        (y + 1) * self.stride + x + 1
    }

    pub fn is_unknown(&self, p: usize) -> bool {
        self.cells[p][DIAGONAL] > 0.0
    }

    fn resize(&mut self, width: usize, height: usize) -> Result<(), DiffuseError> {
        self.width = width;
        self.height = height;
        self.stride = width + 2;
        let cells = self.cell_count();
        try_refill(&mut self.cells, cells, [0.0; 4])
    }

    fn finish_diagonal(&mut self) {
        for cell in &mut self.cells {
            cell[INVERSE] = if cell[DIAGONAL] > 0.0 { 1.0 / cell[DIAGONAL] } else { 0.0 };
        }
    }

    /// `sum_q w_pq x_q`, the neighbours' part of the stencil at `p`.
    #[inline(always)]
    fn neighbours(&self, x: &[Px], p: usize) -> Px {
        let s = self.stride;
        let (c, w, n) = (&self.cells[p], self.cells[p - 1][EAST], self.cells[p - s][SOUTH]);
        let (xe, xw, xs, xn) = (&x[p + 1], &x[p - 1], &x[p + s], &x[p - s]);
        std::array::from_fn(|k| (c[EAST] * xe[k] + w * xw[k]) + (c[SOUTH] * xs[k] + n * xn[k]))
    }

    /// `(A x)_p`.
    #[inline(always)]
    fn stencil(&self, x: &[Px], p: usize) -> Px {
        let around = self.neighbours(x, p);
        let d = self.cells[p][DIAGONAL];
        std::array::from_fn(|k| d * x[p][k] - around[k])
    }

    /// `out = A x`.
    pub fn apply(&self, x: &[Px], out: &mut [Px]) {
        for y in 1..=self.height {
            for p in self.row(y) {
                out[p] = self.stencil(x, p);
            }
        }
    }

    /// `r = b - A x`.
    pub fn residual(&self, x: &[Px], b: &[Px], r: &mut [Px]) {
        for y in 1..=self.height {
            for p in self.row(y) {
                let ax = self.stencil(x, p);
                r[p] = std::array::from_fn(|k| b[p][k] - ax[k]);
            }
        }
    }

    /// The padded indices of the interior cells of padded row `y`.
    #[inline]
    fn row(&self, y: usize) -> std::ops::Range<usize> {
        y * self.stride + 1..y * self.stride + 1 + self.width
    }

    /// Gauss-Seidel on the cells of padded row `y` with `(x + y) % 2 == colour` (unpadded
    /// coordinates, the same parity as padded ones): `x_p = (b_p + sum_q w_pq x_q) / d_p`.
    #[inline]
    fn relax_row(&self, x: &mut [Px], b: &[Px], y: usize, colour: usize) {
        let row = self.row(y);
        let mut p = row.start + (colour + y + 1) % 2;
        while p < row.end {
            let around = self.neighbours(x, p);
            let inverse = self.cells[p][INVERSE];
            let bp = b[p];
            x[p] = std::array::from_fn(|k| inverse * (bp[k] + around[k]));
            p += 2;
        }
    }

    /// The red half-sweep of padded row `y` from `x = 0`: red cells `b / d`, black cells 0.
    #[inline]
    fn relax_row_from_zero(&self, x: &mut [Px], b: &[Px], y: usize) {
        let row = self.row(y);
        let red_first = (y + 1) % 2 == 0;
        for (offset, p) in row.enumerate() {
            let red = (offset % 2 == 0) == red_first;
            let inverse = if red { self.cells[p][INVERSE] } else { 0.0 };
            x[p] = b[p].map(|v| inverse * v);
        }
    }

    /// Pre-smoothing and restriction in one pass over the rows: a red then a black half-sweep
    /// (from `x = 0` when `zero_start`), then `coarse_b = P^T (b - A x)`. `row_residual` is a
    /// scratch row of `stride` cells.
    fn smooth_and_restrict(
        &self,
        b: &[Px],
        x: &mut [Px],
        zero_start: bool,
        row_residual: &mut [Px],
        coarse: &Operator,
        coarse_b: &mut [Px],
    ) {
        let h = self.height;
        for i in 1..=h + 2 {
            if i <= h {
                if zero_start {
                    self.relax_row_from_zero(x, b, i);
                } else {
                    self.relax_row(x, b, i, 0);
                }
            }
            if (1..=h).contains(&(i - 1)) {
                self.relax_row(x, b, i - 1, 1);
            }
            if i >= 3 {
                // Row i - 2 is final: its neighbours' rows were relaxed in this step or before.
                let y = i - 2;
                for p in self.row(y) {
                    let ax = self.stencil(x, p);
                    row_residual[p - y * self.stride] = std::array::from_fn(|k| b[p][k] - ax[k]);
                }
                // Unpadded fine row y - 1 belongs to unpadded coarse row (y - 1) / 2.
                let coarse_row = coarse.index(0, (y - 1) / 2);
                let first_of_pair = (y - 1) % 2 == 0;
                for cx in 0..coarse.width {
                    let (a, c) = (row_residual[2 * cx + 1], row_residual[2 * cx + 2]);
                    let sum: Px = std::array::from_fn(|k| a[k] + c[k]);
                    let target = &mut coarse_b[coarse_row + cx];
                    if first_of_pair {
                        *target = sum;
                    } else {
                        *target = std::array::from_fn(|k| target[k] + sum[k]);
                    }
                }
            }
        }
    }

    /// Interpolation and post-smoothing in one pass over the rows: `x += s P coarse_x` on the
    /// unknowns, then a black and a red half-sweep. Returns the per-lane `b . x` of the result.
    fn correct_and_smooth(&self, b: &[Px], x: &mut [Px], coarse: &Operator, coarse_x: &[Px]) -> [f64; 4] {
        let h = self.height;
        let mut dot = [0.0f64; 4];
        for i in 1..=h + 2 {
            if i <= h {
                let coarse_row = coarse.index(0, (i - 1) / 2);
                for (offset, p) in self.row(i).enumerate() {
                    let scale = if self.cells[p][INVERSE] > 0.0 { COARSE_CORRECTION_SCALE } else { 0.0 };
                    let correction = coarse_x[coarse_row + offset / 2];
                    let old = x[p];
                    x[p] = std::array::from_fn(|k| old[k] + scale * correction[k]);
                }
            }
            if (1..=h).contains(&(i - 1)) {
                self.relax_row(x, b, i - 1, 1);
            }
            if i >= 3 {
                let y = i - 2;
                self.relax_row(x, b, y, 0);
                let mut partial = [0.0f32; 4];
                for p in self.row(y) {
                    for k in 0..4 {
                        partial[k] += b[p][k] * x[p][k];
                    }
                }
                for k in 0..4 {
                    dot[k] += f64::from(partial[k]);
                }
            }
        }
        dot
    }

    /// `p = z + beta p` (`p = z` without `beta`), `q = A p`; returns the per-lane `p . q`. One
    /// pass: row i of `p` is updated, then row i - 1 of `q` computed.
    pub fn update_direction_and_apply(&self, z: &[Px], beta: Option<[f32; 4]>, p: &mut [Px], q: &mut [Px]) -> [f64; 4] {
        let h = self.height;
        let mut dot = [0.0f64; 4];
        for i in 1..=h + 1 {
            if i <= h {
                for c in self.row(i) {
                    p[c] = match beta {
                        Some(beta) => std::array::from_fn(|k| z[c][k] + beta[k] * p[c][k]),
                        None => z[c],
                    };
                }
            }
            if i >= 2 {
                let mut partial = [0.0f32; 4];
                for c in self.row(i - 1) {
                    let value = self.stencil(p, c);
                    q[c] = value;
                    for k in 0..4 {
                        partial[k] += p[c][k] * value[k];
                    }
                }
                for k in 0..4 {
                    dot[k] += f64::from(partial[k]);
                }
            }
        }
        dot
    }
}

/// One level: its operator and, below the finest, its vectors.
#[derive(Default)]
pub(crate) struct Level {
    pub op: Operator,
    /// Solution and right-hand side of the coarse problems (empty at level 0).
    x: Vec<Px>,
    b: Vec<Px>,
    /// One row of residuals.
    row_residual: Vec<Px>,
}

/// The levels, finest first, and the factor of the coarsest one.
#[derive(Default)]
pub(crate) struct Hierarchy {
    pub levels: Vec<Level>,
    /// Padded indices of the unknowns of the coarsest level.
    coarsest_cells: Vec<usize>,
    /// Lower Cholesky factor of the coarsest operator on those unknowns.
    coarsest_factor: Vec<f64>,
    coarsest_rhs: Vec<[f64; 4]>,
}

impl Hierarchy {
    /// Builds all levels for a `width` x `height` grid whose pixel `(x, y)` is fixed where
    /// `fixed[y * width + x]`, the others being the unknowns. Reuses the buffers it has.
    pub fn build(&mut self, width: usize, height: usize, fixed: &[bool]) -> Result<(), DiffuseError> {
        let mut sizes = vec![(width, height)];
        while let Some(&(w, h)) = sizes.last() {
            if w * h <= COARSEST_CELLS || (w == 1 && h == 1) {
                break;
            }
            sizes.push((w.div_ceil(2), h.div_ceil(2)));
        }
        self.levels.truncate(sizes.len());
        while self.levels.len() < sizes.len() {
            self.levels.push(Level::default());
        }
        for (depth, (level, &(w, h))) in self.levels.iter_mut().zip(&sizes).enumerate() {
            level.op.resize(w, h)?;
            let vector_cells = if depth > 0 { level.op.cell_count() } else { 0 };
            if level.x.len() != vector_cells {
                try_refill(&mut level.x, vector_cells, ZERO)?;
                try_refill(&mut level.b, vector_cells, ZERO)?;
            }
            try_refill(&mut level.row_residual, level.op.stride, ZERO)?;
        }

        let fine = &mut self.levels[0].op;
        for y in 0..height {
            let row = &fixed[y * width..(y + 1) * width];
            let below = (y + 1 < height).then(|| &fixed[(y + 1) * width..(y + 2) * width]);
            let vertical = usize::from(y > 0) + usize::from(below.is_some());
            let start = fine.index(0, y);
            for (x, cell) in fine.cells[start..start + width].iter_mut().enumerate() {
                if row[x] {
                    continue;
                }
                let east = x + 1 < width && !row[x + 1];
                let south = below.is_some_and(|below| !below[x]);
                let neighbours = vertical + usize::from(x > 0) + usize::from(x + 1 < width);
                *cell = [1.0 / neighbours as f32, neighbours as f32, f32::from(u8::from(east)), f32::from(u8::from(south))];
            }
        }
        if width == 1 && height == 1 {
            // A lone pixel has no neighbours; it is fixed (there is at least one fixed pixel).
            let p = fine.index(0, 0);
            fine.cells[p] = [0.0; 4];
        }

        for depth in 1..self.levels.len() {
            let (finer, coarser) = self.levels.split_at_mut(depth);
            coarsen(&finer[depth - 1].op, &mut coarser[0].op);
        }
        self.factor_coarsest()
    }

    fn factor_coarsest(&mut self) -> Result<(), DiffuseError> {
        let op = &self.levels.last().expect("a hierarchy has at least one level").op;
        self.coarsest_cells.clear();
        for y in 0..op.height {
            for x in 0..op.width {
                let p = op.index(x, y);
                if op.is_unknown(p) {
                    self.coarsest_cells.push(p);
                }
            }
        }
        let n = self.coarsest_cells.len();
        let mut position = vec![usize::MAX; op.cell_count()];
        for (i, &p) in self.coarsest_cells.iter().enumerate() {
            position[p] = i;
        }
        try_refill(&mut self.coarsest_factor, n * n, 0.0)?;
        for (i, &p) in self.coarsest_cells.iter().enumerate() {
            let cell = op.cells[p];
            self.coarsest_factor[i * n + i] = f64::from(cell[DIAGONAL]);
            for (q, weight) in [(p + 1, cell[EAST]), (p + op.stride, cell[SOUTH])] {
                if weight != 0.0 {
                    let j = position[q];
                    self.coarsest_factor[i * n + j] = -f64::from(weight);
                    self.coarsest_factor[j * n + i] = -f64::from(weight);
                }
            }
        }
        if !cholesky_in_place(&mut self.coarsest_factor, n) {
            // Cannot happen for the Galerkin operator of a nonsingular problem; report it
            // rather than return a wrong answer.
            return Err(DiffuseError::Options(
                "internal error: the coarsest multigrid operator is not positive definite".into(),
            ));
        }
        try_refill(&mut self.coarsest_rhs, n, [0.0; 4])?;
        Ok(())
    }

    /// `z = B b` for the finest level (padded layout), `B` the symmetric positive definite
    /// W-cycle from a zero start; returns the per-lane `b . z`.
    pub fn precondition(&mut self, b: &[Px], z: &mut [Px]) -> [f64; 4] {
        let mut coarsest = CoarsestSolve {
            cells: &self.coarsest_cells,
            factor: &self.coarsest_factor,
            rhs: &mut self.coarsest_rhs,
        };
        let (fine, coarser) = self.levels.split_at_mut(1);
        let fine = &mut fine[0];
        if coarser.is_empty() {
            coarsest.solve(&fine.op, b, z, true);
            let mut dot = [0.0f64; 4];
            for (bp, zp) in b.iter().zip(z.iter()) {
                for k in 0..4 {
                    dot[k] += f64::from(bp[k]) * f64::from(zp[k]);
                }
            }
            return dot;
        }
        cycle(&fine.op, &mut fine.row_residual, b, z, coarser, &mut coarsest, true)
    }
}

struct CoarsestSolve<'a> {
    cells: &'a [usize],
    factor: &'a [f64],
    rhs: &'a mut [[f64; 4]],
}

impl CoarsestSolve<'_> {
    /// `x = A^-1 b`, or with `zero_start == false`, `x += A^-1 (b - A x)` (the same).
    fn solve(&mut self, op: &Operator, b: &[Px], x: &mut [Px], zero_start: bool) {
        for (value, &p) in self.rhs.iter_mut().zip(self.cells) {
            let residual = if zero_start {
                b[p]
            } else {
                let ax = op.stencil(x, p);
                std::array::from_fn(|k| b[p][k] - ax[k])
            };
            *value = residual.map(f64::from);
        }
        cholesky_solve_lanes(self.factor, self.cells.len(), self.rhs);
        if zero_start {
            x.fill(ZERO);
        }
        for (value, &p) in self.rhs.iter().zip(self.cells) {
            for k in 0..4 {
                x[p][k] += value[k] as f32;
            }
        }
    }
}

/// One cycle on the level `op` (whose coarser levels are `coarser`, not empty): smoothing and
/// restriction, two visits of the coarser level, interpolation and smoothing. Improves `x`
/// (taken as 0 with `zero_start`); returns the per-lane `b . x`.
fn cycle(
    op: &Operator,
    row_residual: &mut [Px],
    b: &[Px],
    x: &mut [Px],
    coarser: &mut [Level],
    coarsest: &mut CoarsestSolve,
    zero_start: bool,
) -> [f64; 4] {
    let (next, rest) = coarser.split_first_mut().expect("a coarser level");
    op.smooth_and_restrict(b, x, zero_start, row_residual, &next.op, &mut next.b);
    for visit in 0..COARSE_VISITS {
        let zero = visit == 0;
        if rest.is_empty() {
            coarsest.solve(&next.op, &next.b, &mut next.x, zero);
            // The coarsest solve is exact: a second visit would change nothing.
            break;
        }
        let Level { op: next_op, x: next_x, b: next_b, row_residual: next_row } = next;
        cycle(next_op, next_row, next_b, next_x, rest, coarsest, zero);
    }
    op.correct_and_smooth(b, x, &next.op, &next.x)
}

/// The Galerkin operator `P^T A P` of `fine` on the 2 x 2 blocks (see the module documentation).
fn coarsen(fine: &Operator, coarse: &mut Operator) {
    for cy in 0..coarse.height {
        for cx in 0..coarse.width {
            let p00 = fine.index(2 * cx, 2 * cy);
            let (c00, c10, c01, c11) =
                (fine.cells[p00], fine.cells[p00 + 1], fine.cells[p00 + fine.stride], fine.cells[p00 + fine.stride + 1]);
            let diagonal_sum = c00[DIAGONAL] + c10[DIAGONAL] + c01[DIAGONAL] + c11[DIAGONAL];
            let inner = c00[EAST] + c01[EAST] + c00[SOUTH] + c10[SOUTH];
            let q = coarse.index(cx, cy);
            coarse.cells[q] = [0.0, diagonal_sum - 2.0 * inner, c10[EAST] + c11[EAST], c01[SOUTH] + c11[SOUTH]];
        }
    }
    coarse.finish_diagonal();
}
