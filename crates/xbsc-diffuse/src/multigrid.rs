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
//! count on curve images (6 instead of 12 on the ladybug scene at 700 x 700).
//!
//! Cells are stored with one ring of padding cells (weight 0, value 0) so the stencil needs no
//! bounds checks, and every cell holds its channels side by side: all colour channels are
//! smoothed in one pass over memory. The finest level is the one that costs, and the solver is
//! bound by memory traffic there: its cells hold exactly the channels of the image (3 or 4
//! `f32`), its operator is one flag byte per pixel (the coarse levels, small, hold four lanes
//! and four `f32` coefficients), its smoothing, residual and restriction run as one pass over
//! the rows (a row is relaxed red, the row above it black, the row above that gets its
//! residual), and its interpolation and post-smoothing as another.

use crate::dense::{cholesky_in_place, cholesky_solve_lanes};
use crate::grid::try_refill;
use crate::DiffuseError;

/// The values of one cell, one lane per channel.
pub(crate) type Lanes<const N: usize> = [f32; N];

/// Four lanes: the cells of the coarse levels.
pub(crate) type Px = Lanes<4>;

pub(crate) const ZERO: Px = [0.0; 4];

/// The factor on the coarse-grid correction (see the module documentation). Below 2, so the
/// cycle stays a positive definite preconditioner; 1.6 gave the fewest iterations.
pub(crate) const COARSE_CORRECTION_SCALE: f32 = 1.6;

/// How many times each level visits the next coarser one: 2 is a W-cycle.
pub(crate) const COARSE_VISITS: usize = 2;

/// Coarsening stops at a level with at most this many cells, which is solved directly.
const COARSEST_CELLS: usize = 64;

/// The stencil of one cell: `(A x)_p = diagonal x_p - (east x_e + west x_w + south x_s + north x_n)`;
/// `inverse = 1 / diagonal`, 0 where the cell is not an unknown (so relaxation leaves it at 0).
#[derive(Clone, Copy)]
pub(crate) struct Stencil {
    inverse: f32,
    diagonal: f32,
    east: f32,
    west: f32,
    south: f32,
    north: f32,
}

/// Where a level keeps its stencils.
pub(crate) trait Coefficients: Default {
    fn resize(&mut self, cells: usize) -> Result<(), DiffuseError>;
    /// The stencil at padded index `p` of a grid with `stride` cells per row.
    fn stencil(&self, p: usize, stride: usize) -> Stencil;
}

/// The finest level's stencils, one byte per pixel: bits 0-2 the diagonal (the number of
/// neighbours inside the grid, 0 for a fixed pixel), bit 3 the east weight, bit 4 the south
/// weight (1 between two free pixels).
#[derive(Default)]
pub(crate) struct PixelFlags(Vec<u8>);

const EAST_BIT: u8 = 1 << 3;
const SOUTH_BIT: u8 = 1 << 4;
const INVERSE_OF_COUNT: [f32; 8] = [0.0, 1.0, 0.5, 1.0 / 3.0, 0.25, 0.0, 0.0, 0.0];

impl Coefficients for PixelFlags {
    fn resize(&mut self, cells: usize) -> Result<(), DiffuseError> {
        try_refill(&mut self.0, cells, 0)
    }

    #[inline(always)]
    fn stencil(&self, p: usize, stride: usize) -> Stencil {
        let flags = self.0[p];
        let bit = |value: u8, mask: u8| if value & mask != 0 { 1.0 } else { 0.0 };
        Stencil {
            inverse: INVERSE_OF_COUNT[usize::from(flags & 7)],
            diagonal: f32::from(flags & 7),
            east: bit(flags, EAST_BIT),
            west: bit(self.0[p - 1], EAST_BIT),
            south: bit(flags, SOUTH_BIT),
            north: bit(self.0[p - stride], SOUTH_BIT),
        }
    }
}

/// The coarse levels' stencils: `[1 / d, d, w_east, w_south]` per cell.
#[derive(Default)]
pub(crate) struct CellWeights(Vec<[f32; 4]>);

impl Coefficients for CellWeights {
    fn resize(&mut self, cells: usize) -> Result<(), DiffuseError> {
        try_refill(&mut self.0, cells, [0.0; 4])
    }

    #[inline(always)]
    fn stencil(&self, p: usize, stride: usize) -> Stencil {
        let [inverse, diagonal, east, south] = self.0[p];
        Stencil {
            inverse,
            diagonal,
            east,
            west: self.0[p - 1][2],
            south,
            north: self.0[p - stride][3],
        }
    }
}

/// The 5-point operator of one level on a padded grid.
#[derive(Default)]
pub(crate) struct Operator<C> {
    pub width: usize,
    pub height: usize,
    /// `width + 2`: cells per padded row.
    pub stride: usize,
    coefficients: C,
}

impl<C: Coefficients> Operator<C> {
    pub fn cell_count(&self) -> usize {
        self.stride * (self.height + 2)
    }

    /// The padded index of unpadded cell `(x, y)`.
    #[inline]
    pub fn index(&self, x: usize, y: usize) -> usize {
        (y + 1) * self.stride + x + 1
    }

    #[inline(always)]
    fn at(&self, p: usize) -> Stencil {
        self.coefficients.stencil(p, self.stride)
    }

    fn resize(&mut self, width: usize, height: usize) -> Result<(), DiffuseError> {
        self.width = width;
        self.height = height;
        self.stride = width + 2;
        let cells = self.cell_count();
        self.coefficients.resize(cells)
    }

    /// The padded indices of the interior cells of padded row `y`.
    #[inline]
    fn row(&self, y: usize) -> std::ops::Range<usize> {
        y * self.stride + 1..y * self.stride + 1 + self.width
    }

    /// `sum_q w_pq x_q`, the neighbours' part of the stencil at `p`.
    #[inline(always)]
    fn neighbours<const N: usize>(&self, s: &Stencil, x: &[Lanes<N>], p: usize) -> Lanes<N> {
        let stride = self.stride;
        let (xe, xw, xs, xn) = (&x[p + 1], &x[p - 1], &x[p + stride], &x[p - stride]);
        std::array::from_fn(|k| {
            (s.east * xe[k] + s.west * xw[k]) + (s.south * xs[k] + s.north * xn[k])
        })
    }

    /// `(A x)_p`.
    #[inline(always)]
    fn apply_at<const N: usize>(&self, x: &[Lanes<N>], p: usize) -> Lanes<N> {
        let s = self.at(p);
        let around = self.neighbours(&s, x, p);
        std::array::from_fn(|k| s.diagonal * x[p][k] - around[k])
    }

    /// `out = A x`.
    pub fn apply<const N: usize>(&self, x: &[Lanes<N>], out: &mut [Lanes<N>]) {
        for y in 1..=self.height {
            for p in self.row(y) {
                out[p] = self.apply_at(x, p);
            }
        }
    }

    /// `r = b - A x`.
    pub fn residual<const N: usize>(&self, x: &[Lanes<N>], b: &[Lanes<N>], r: &mut [Lanes<N>]) {
        for y in 1..=self.height {
            for p in self.row(y) {
                let ax = self.apply_at(x, p);
                r[p] = std::array::from_fn(|k| b[p][k] - ax[k]);
            }
        }
    }

    /// Gauss-Seidel on the cells of padded row `y` with `(x + y) % 2 == colour` (unpadded
    /// coordinates, the same parity as padded ones): `x_p = (b_p + sum_q w_pq x_q) / d_p`.
    #[inline]
    fn relax_row<const N: usize>(
        &self,
        x: &mut [Lanes<N>],
        b: &[Lanes<N>],
        y: usize,
        colour: usize,
    ) {
        let row = self.row(y);
        let mut p = row.start + (colour + y + 1) % 2;
        while p < row.end {
            let s = self.at(p);
            let around = self.neighbours(&s, x, p);
            let bp = b[p];
            x[p] = std::array::from_fn(|k| s.inverse * (bp[k] + around[k]));
            p += 2;
        }
    }

    /// The red half-sweep of padded row `y` from `x = 0`: red cells `b / d`, black cells 0.
    #[inline]
    fn relax_row_from_zero<const N: usize>(&self, x: &mut [Lanes<N>], b: &[Lanes<N>], y: usize) {
        let red_first = (y + 1) & 1 == 0;
        for (offset, p) in self.row(y).enumerate() {
            let red = (offset & 1 == 0) == red_first;
            let inverse = if red { self.at(p).inverse } else { 0.0 };
            x[p] = b[p].map(|v| inverse * v);
        }
    }

    /// Pre-smoothing and restriction in one pass over the rows: a red then a black half-sweep
    /// (from `x = 0` when `zero_start`), then `coarse_b = P^T (b - A x)` (lanes beyond `N` are 0).
    /// `row_residual` is a scratch row of `stride` cells.
    fn smooth_and_restrict<const N: usize>(
        &self,
        b: &[Lanes<N>],
        x: &mut [Lanes<N>],
        zero_start: bool,
        row_residual: &mut [Lanes<N>],
        coarse: &Operator<CellWeights>,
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
                let base = y * self.stride;
                for p in self.row(y) {
                    let ax = self.apply_at(x, p);
                    row_residual[p - base] = std::array::from_fn(|k| b[p][k] - ax[k]);
                }
                // Unpadded fine row y - 1 belongs to unpadded coarse row (y - 1) / 2.
                let coarse_row = coarse.index(0, (y - 1) / 2);
                let first_of_pair = (y - 1) & 1 == 0;
                let targets = &mut coarse_b[coarse_row..coarse_row + coarse.width];
                for (cx, target) in targets.iter_mut().enumerate() {
                    let (a, c) = (&row_residual[2 * cx + 1], &row_residual[2 * cx + 2]);
                    let keep = if first_of_pair { 0.0 } else { 1.0 };
                    *target = std::array::from_fn(|k| {
                        if k < N {
                            keep * target[k] + (a[k] + c[k])
                        } else {
                            0.0
                        }
                    });
                }
            }
        }
    }

    /// Interpolation and post-smoothing in one pass over the rows: `x += s P coarse_x` on the
    /// unknowns, then a black and a red half-sweep. Returns the per-lane `b . x` of the result.
    fn correct_and_smooth<const N: usize>(
        &self,
        b: &[Lanes<N>],
        x: &mut [Lanes<N>],
        coarse: &Operator<CellWeights>,
        coarse_x: &[Px],
    ) -> [f64; N] {
        let h = self.height;
        let mut dot = [0.0f64; N];
        for i in 1..=h + 2 {
            if i <= h {
                let coarse_row = coarse.index(0, (i - 1) / 2);
                for (offset, p) in self.row(i).enumerate() {
                    let scale = if self.at(p).inverse > 0.0 {
                        COARSE_CORRECTION_SCALE
                    } else {
                        0.0
                    };
                    let correction = &coarse_x[coarse_row + offset / 2];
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
                let mut partial = [0.0f32; N];
                for p in self.row(y) {
                    for k in 0..N {
                        partial[k] += b[p][k] * x[p][k];
                    }
                }
                for k in 0..N {
                    dot[k] += f64::from(partial[k]);
                }
            }
        }
        dot
    }

    /// `p = z + beta p` (`p = z` without `beta`), `q = A p`; returns the per-lane `p . q`. One
    /// pass: row i of `p` is updated, then row i - 1 of `q` computed.
    pub fn update_direction_and_apply<const N: usize>(
        &self,
        z: &[Lanes<N>],
        beta: Option<[f32; N]>,
        p: &mut [Lanes<N>],
        q: &mut [Lanes<N>],
    ) -> [f64; N] {
        let h = self.height;
        let mut dot = [0.0f64; N];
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
                let mut partial = [0.0f32; N];
                for c in self.row(i - 1) {
                    let value = self.apply_at(p, c);
                    q[c] = value;
                    for k in 0..N {
                        partial[k] += p[c][k] * value[k];
                    }
                }
                for k in 0..N {
                    dot[k] += f64::from(partial[k]);
                }
            }
        }
        dot
    }
}

/// A coarse level: its operator and vectors.
#[derive(Default)]
pub(crate) struct Level {
    pub op: Operator<CellWeights>,
    x: Vec<Px>,
    b: Vec<Px>,
    /// One row of residuals.
    row_residual: Vec<Px>,
}

/// The finest level (the pixels) and the coarse levels, and the factor of the coarsest one.
#[derive(Default)]
pub(crate) struct Hierarchy {
    pub fine: Operator<PixelFlags>,
    levels: Vec<Level>,
    coarsest: CoarsestFactor,
}

/// The direct solve of the coarsest level.
#[derive(Default)]
struct CoarsestFactor {
    /// Padded indices of the unknowns of the coarsest level.
    cells: Vec<usize>,
    /// Lower Cholesky factor of the coarsest operator on those unknowns.
    factor: Vec<f64>,
    rhs: Vec<[f64; 4]>,
}

impl Hierarchy {
    /// The number of levels, the finest included.
    pub fn depth(&self) -> usize {
        1 + self.levels.len()
    }

    /// Builds all levels for a `width` x `height` grid whose pixel `(x, y)` is fixed where
    /// `fixed[y * width + x]`, the others being the unknowns. Reuses the buffers it has.
    pub fn build(
        &mut self,
        width: usize,
        height: usize,
        fixed: &[bool],
    ) -> Result<(), DiffuseError> {
        let mut sizes = Vec::new();
        let (mut w, mut h) = (width, height);
        while w * h > COARSEST_CELLS && !(w == 1 && h == 1) {
            (w, h) = (w.div_ceil(2), h.div_ceil(2));
            sizes.push((w, h));
        }
        self.levels.truncate(sizes.len());
        while self.levels.len() < sizes.len() {
            self.levels.push(Level::default());
        }
        for (level, &(w, h)) in self.levels.iter_mut().zip(&sizes) {
            level.op.resize(w, h)?;
            let cells = level.op.cell_count();
            if level.x.len() != cells {
                try_refill(&mut level.x, cells, ZERO)?;
                try_refill(&mut level.b, cells, ZERO)?;
            }
            try_refill(&mut level.row_residual, level.op.stride, ZERO)?;
        }

        let fine = &mut self.fine;
        fine.resize(width, height)?;
        let stride = fine.stride;
        for y in 0..height {
            let row = &fixed[y * width..(y + 1) * width];
            let below = (y + 1 < height).then(|| &fixed[(y + 1) * width..(y + 2) * width]);
            let vertical = u8::from(y > 0) + u8::from(below.is_some());
            let start = (y + 1) * stride + 1;
            for (x, flags) in fine.coefficients.0[start..start + width]
                .iter_mut()
                .enumerate()
            {
                if row[x] {
                    continue;
                }
                let neighbours = vertical + u8::from(x > 0) + u8::from(x + 1 < width);
                let east = x + 1 < width && !row[x + 1];
                let south = below.is_some_and(|below| !below[x]);
                *flags = neighbours
                    | if east { EAST_BIT } else { 0 }
                    | if south { SOUTH_BIT } else { 0 };
            }
        }

        if let Some(first) = self.levels.first_mut() {
            coarsen(&self.fine, &mut first.op);
        }
        for depth in 1..self.levels.len() {
            let (finer, coarser) = self.levels.split_at_mut(depth);
            coarsen(&finer[depth - 1].op, &mut coarser[0].op);
        }
        match self.levels.last() {
            Some(level) => self.coarsest.build(&level.op),
            None => self.coarsest.build(&self.fine),
        }
    }

    /// `z = B b` on the pixels (padded layout), `B` the symmetric positive definite W-cycle
    /// from a zero start; returns the per-lane `b . z`. `row_residual` holds a row of pixels.
    pub fn precondition<const N: usize>(
        &mut self,
        b: &[Lanes<N>],
        z: &mut [Lanes<N>],
        row_residual: &mut [Lanes<N>],
    ) -> [f64; N] {
        let mut coarsest = CoarsestSolve {
            cells: &self.coarsest.cells,
            factor: &self.coarsest.factor,
            rhs: &mut self.coarsest.rhs,
        };
        let fine = &self.fine;
        let Some((next, rest)) = self.levels.split_first_mut() else {
            coarsest.solve(fine, b, z, true);
            let mut dot = [0.0f64; N];
            for (bp, zp) in b.iter().zip(z.iter()) {
                for k in 0..N {
                    dot[k] += f64::from(bp[k]) * f64::from(zp[k]);
                }
            }
            return dot;
        };
        fine.smooth_and_restrict(b, z, true, row_residual, &next.op, &mut next.b);
        visit_coarser(next, rest, &mut coarsest);
        fine.correct_and_smooth(b, z, &next.op, &next.x)
    }
}

impl CoarsestFactor {
    fn build<C: Coefficients>(&mut self, op: &Operator<C>) -> Result<(), DiffuseError> {
        self.cells.clear();
        for y in 0..op.height {
            for x in 0..op.width {
                let p = op.index(x, y);
                if op.at(p).diagonal > 0.0 {
                    self.cells.push(p);
                }
            }
        }
        let n = self.cells.len();
        let mut position = vec![usize::MAX; op.cell_count()];
        for (i, &p) in self.cells.iter().enumerate() {
            position[p] = i;
        }
        try_refill(&mut self.factor, n * n, 0.0)?;
        for (i, &p) in self.cells.iter().enumerate() {
            let s = op.at(p);
            self.factor[i * n + i] = f64::from(s.diagonal);
            for (q, weight) in [(p + 1, s.east), (p + op.stride, s.south)] {
                if weight != 0.0 {
                    let j = position[q];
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
        try_refill(&mut self.rhs, n, [0.0; 4])?;
        Ok(())
    }
}

struct CoarsestSolve<'a> {
    cells: &'a [usize],
    factor: &'a [f64],
    rhs: &'a mut [[f64; 4]],
}

impl CoarsestSolve<'_> {
    /// `x = A^-1 b`, or with `zero_start == false`, `x += A^-1 (b - A x)` (the same).
    fn solve<C: Coefficients, const N: usize>(
        &mut self,
        op: &Operator<C>,
        b: &[Lanes<N>],
        x: &mut [Lanes<N>],
        zero_start: bool,
    ) {
        for (value, &p) in self.rhs.iter_mut().zip(self.cells) {
            let residual: Lanes<N> = if zero_start {
                b[p]
            } else {
                let ax = op.apply_at(x, p);
                std::array::from_fn(|k| b[p][k] - ax[k])
            };
            *value = std::array::from_fn(|k| if k < N { f64::from(residual[k]) } else { 0.0 });
        }
        cholesky_solve_lanes(self.factor, self.cells.len(), self.rhs);
        if zero_start {
            x.fill([0.0; N]);
        }
        for (value, &p) in self.rhs.iter().zip(self.cells) {
            for k in 0..N {
                x[p][k] += value[k] as f32;
            }
        }
    }
}

/// Solves for `level.x` from `level.b` (already restricted) with two cycles from zero, or
/// exactly when `level` is the coarsest.
fn visit_coarser(level: &mut Level, coarser: &mut [Level], coarsest: &mut CoarsestSolve) {
    if coarser.is_empty() {
        coarsest.solve(&level.op, &level.b, &mut level.x, true);
        return;
    }
    for visit in 0..COARSE_VISITS {
        cycle(level, coarser, coarsest, visit == 0);
    }
}

/// One cycle on a coarse level: smoothing and restriction, the coarser level's correction,
/// interpolation and smoothing. Improves `level.x` (taken as 0 with `zero_start`).
fn cycle(level: &mut Level, coarser: &mut [Level], coarsest: &mut CoarsestSolve, zero_start: bool) {
    let (next, rest) = coarser.split_first_mut().expect("a coarser level");
    let Level {
        op,
        x,
        b,
        row_residual,
    } = level;
    op.smooth_and_restrict(b, x, zero_start, row_residual, &next.op, &mut next.b);
    visit_coarser(next, rest, coarsest);
    op.correct_and_smooth(b, x, &next.op, &next.x);
}

/// The Galerkin operator `P^T A P` of `fine` on the 2 x 2 blocks (see the module documentation).
fn coarsen<C: Coefficients>(fine: &Operator<C>, coarse: &mut Operator<CellWeights>) {
    for cy in 0..coarse.height {
        for cx in 0..coarse.width {
            let p00 = fine.index(2 * cx, 2 * cy);
            let (c00, c10, c01, c11) = (
                fine.at(p00),
                fine.at(p00 + 1),
                fine.at(p00 + fine.stride),
                fine.at(p00 + fine.stride + 1),
            );
            let diagonal_sum = c00.diagonal + c10.diagonal + c01.diagonal + c11.diagonal;
            let inner = c00.east + c01.east + c00.south + c10.south;
            let diagonal = diagonal_sum - 2.0 * inner;
            let inverse = if diagonal > 0.0 { 1.0 / diagonal } else { 0.0 };
            let q = coarse.index(cx, cy);
            coarse.coefficients.0[q] = [
                inverse,
                diagonal,
                c10.east + c11.east,
                c01.south + c11.south,
            ];
        }
    }
}
