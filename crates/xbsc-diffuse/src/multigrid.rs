//! The multigrid hierarchy: Galerkin coarsening of the 5-point operator on the free pixels,
//! red-black Gauss-Seidel smoothing and a symmetric V-cycle, used as the preconditioner of the
//! conjugate gradients in [`crate::solve`].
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
//! rank), so the V-cycle with symmetric smoothing is a valid preconditioner for conjugate
//! gradients. Piecewise-constant interpolation under-corrects smooth errors; the coarse
//! correction is scaled by [`COARSE_CORRECTION_SCALE`] (Braess, "Towards algebraic multigrid
//! for elliptic problems of second order", Computing 55, 1995), which keeps the V-cycle
//! symmetric and, for a scale below 2, positive definite.
//!
//! Cells are stored with one ring of padding cells (weight 0, value 0) so the stencil needs no
//! bounds checks, and every cell holds four `f32` lanes: up to four colour channels are smoothed
//! in one pass over memory.

use crate::dense::{cholesky_in_place, cholesky_solve};
use crate::grid::try_refill;
use crate::DiffuseError;

/// Four channels of one cell.
pub(crate) type Px = [f32; 4];

pub(crate) const ZERO: Px = [0.0; 4];

/// The factor on the coarse-grid correction (see the module documentation).
pub(crate) const COARSE_CORRECTION_SCALE: f32 = 1.6;

/// Red-black Gauss-Seidel sweeps before and after the coarse correction.
pub(crate) const SMOOTHING_SWEEPS: usize = 1;

/// How many times each level visits the next coarser one: 2 is a W-cycle. The coarse levels
/// are small, so the second visit costs little and halves the iteration count.
pub(crate) const COARSE_VISITS: usize = 2;

/// Coarsening stops at a level with at most this many cells, which is solved directly.
const COARSEST_CELLS: usize = 256;

/// One level: a padded grid of cells with its 5-point operator.
#[derive(Default)]
pub(crate) struct Level {
    pub width: usize,
    pub height: usize,
    /// `width + 2`: cells per padded row.
    pub stride: usize,
    /// `d_p`; 0 where the cell is not an unknown.
    pub diagonal: Vec<f32>,
    /// `1 / d_p`; 0 where the cell is not an unknown, so smoothing leaves it at 0.
    pub inverse_diagonal: Vec<f32>,
    /// The weight between a cell and its east neighbour.
    pub east: Vec<f32>,
    /// The weight between a cell and its south neighbour.
    pub south: Vec<f32>,
    /// Solution, right-hand side and residual of the coarse problems (unused at level 0).
    pub x: Vec<Px>,
    pub b: Vec<Px>,
    pub r: Vec<Px>,
}

impl Level {
    pub fn cell_count(&self) -> usize {
        self.stride * (self.height + 2)
    }

    /// The padded index of unpadded cell `(x, y)`.
    #[inline]
    pub fn index(&self, x: usize, y: usize) -> usize {
        (y + 1) * self.stride + x + 1
    }

    fn resize(&mut self, width: usize, height: usize, with_vectors: bool) -> Result<(), DiffuseError> {
        self.width = width;
        self.height = height;
        self.stride = width + 2;
        let cells = self.cell_count();
        try_refill(&mut self.diagonal, cells, 0.0)?;
        try_refill(&mut self.inverse_diagonal, cells, 0.0)?;
        try_refill(&mut self.east, cells, 0.0)?;
        try_refill(&mut self.south, cells, 0.0)?;
        let vector_cells = if with_vectors { cells } else { 0 };
        try_refill(&mut self.x, vector_cells, ZERO)?;
        try_refill(&mut self.b, vector_cells, ZERO)?;
        try_refill(&mut self.r, vector_cells, ZERO)?;
        Ok(())
    }

    fn finish_diagonal(&mut self) {
        for (inverse, &d) in self.inverse_diagonal.iter_mut().zip(&self.diagonal) {
            *inverse = if d > 0.0 { 1.0 / d } else { 0.0 };
        }
    }

    /// `out = A x`.
    pub fn apply(&self, x: &[Px], out: &mut [Px]) {
        let s = self.stride;
        for y in 1..=self.height {
            for p in y * s + 1..y * s + 1 + self.width {
                out[p] = self.stencil(x, p, self.diagonal[p]);
            }
        }
    }

    /// `d_p x_p - sum w_pq x_q` at cell `p`.
    #[inline(always)]
    fn stencil(&self, x: &[Px], p: usize, diagonal: f32) -> Px {
        let s = self.stride;
        let (we, ww, ws, wn) = (self.east[p], self.east[p - 1], self.south[p], self.south[p - s]);
        let (c, e, w, so, n) = (x[p], x[p + 1], x[p - 1], x[p + s], x[p - s]);
        std::array::from_fn(|k| diagonal * c[k] - (we * e[k] + ww * w[k] + ws * so[k] + wn * n[k]))
    }

    /// `r = b - A x`.
    pub fn residual(&self, x: &[Px], b: &[Px], r: &mut [Px]) {
        let s = self.stride;
        for y in 1..=self.height {
            for p in y * s + 1..y * s + 1 + self.width {
                let ax = self.stencil(x, p, self.diagonal[p]);
                r[p] = std::array::from_fn(|k| b[p][k] - ax[k]);
            }
        }
    }

    /// One Gauss-Seidel half-sweep over the cells with `(x + y) % 2 == colour`.
    fn relax_colour(&self, x: &mut [Px], b: &[Px], colour: usize) {
        let s = self.stride;
        for y in 1..=self.height {
            // Unpadded (x, y) with (x + y) % 2 == colour: first x is (colour + y - 1) % 2.
            let first = (colour + y - 1) % 2;
            let mut p = y * s + 1 + first;
            let end = y * s + 1 + self.width;
            while p < end {
                let (we, ww, ws, wn) = (self.east[p], self.east[p - 1], self.south[p], self.south[p - s]);
                let (e, w, so, n) = (x[p + 1], x[p - 1], x[p + s], x[p - s]);
                let inverse = self.inverse_diagonal[p];
                let bp = b[p];
                x[p] = std::array::from_fn(|k| {
                    inverse * (bp[k] + we * e[k] + ww * w[k] + ws * so[k] + wn * n[k])
                });
                p += 2;
            }
        }
    }

    /// The first half-sweep from `x = 0`: the neighbours are all zero, so `x = b / d` on
    /// `colour` and 0 elsewhere.
    fn relax_colour_from_zero(&self, x: &mut [Px], b: &[Px], colour: usize) {
        let s = self.stride;
        x.fill(ZERO);
        for y in 1..=self.height {
            let first = (colour + y - 1) % 2;
            let mut p = y * s + 1 + first;
            let end = y * s + 1 + self.width;
            while p < end {
                let inverse = self.inverse_diagonal[p];
                x[p] = b[p].map(|v| inverse * v);
                p += 2;
            }
        }
    }
}

/// The levels, finest first, and the factor of the coarsest one.
#[derive(Default)]
pub(crate) struct Hierarchy {
    pub levels: Vec<Level>,
    /// Padded indices of the unknowns of the coarsest level.
    coarsest_cells: Vec<usize>,
    /// Lower Cholesky factor of the coarsest operator on those unknowns.
    coarsest_factor: Vec<f64>,
    coarsest_rhs: Vec<f64>,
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
            level.resize(w, h, depth > 0)?;
        }

        let fine = &mut self.levels[0];
        for y in 0..height {
            for x in 0..width {
                if fixed[y * width + x] {
                    continue;
                }
                let p = fine.index(x, y);
                let neighbours = usize::from(x > 0) + usize::from(x + 1 < width) + usize::from(y > 0) + usize::from(y + 1 < height);
                fine.diagonal[p] = neighbours as f32;
                if x + 1 < width && !fixed[y * width + x + 1] {
                    fine.east[p] = 1.0;
                }
                if y + 1 < height && !fixed[(y + 1) * width + x] {
                    fine.south[p] = 1.0;
                }
            }
        }
        fine.finish_diagonal();

        for depth in 1..self.levels.len() {
            let (finer, coarser) = self.levels.split_at_mut(depth);
            coarsen(&finer[depth - 1], &mut coarser[0]);
        }
        self.factor_coarsest()
    }

    fn factor_coarsest(&mut self) -> Result<(), DiffuseError> {
        let level = self.levels.last().expect("a hierarchy has at least one level");
        self.coarsest_cells.clear();
        for y in 0..level.height {
            for x in 0..level.width {
                let p = level.index(x, y);
                if level.diagonal[p] > 0.0 {
                    self.coarsest_cells.push(p);
                }
            }
        }
        let n = self.coarsest_cells.len();
        let mut position = vec![usize::MAX; level.cell_count()];
        for (i, &p) in self.coarsest_cells.iter().enumerate() {
            position[p] = i;
        }
        try_refill(&mut self.coarsest_factor, n * n, 0.0)?;
        for (i, &p) in self.coarsest_cells.iter().enumerate() {
            self.coarsest_factor[i * n + i] = f64::from(level.diagonal[p]);
            for (q, weight) in [(p + 1, level.east[p]), (p + level.stride, level.south[p])] {
                if weight != 0.0 {
                    let j = position[q];
                    self.coarsest_factor[i * n + j] = -f64::from(weight);
                    self.coarsest_factor[j * n + i] = -f64::from(weight);
                }
            }
        }
        if !cholesky_in_place(&mut self.coarsest_factor, n) {
            // Cannot happen for the Galerkin operator of a problem without singular components;
            // report it rather than return a wrong answer.
            return Err(DiffuseError::Options(
                "internal error: the coarsest multigrid operator is not positive definite".into(),
            ));
        }
        try_refill(&mut self.coarsest_rhs, n, 0.0)?;
        Ok(())
    }

    /// Applies one symmetric V-cycle to `b` (level-0 layout) from a zero start: `z = B b`,
    /// with `B` symmetric positive definite. `scratch` is a level-0 sized buffer.
    pub fn precondition(&mut self, b: &[Px], z: &mut [Px], scratch: &mut [Px]) {
        let (fine, coarse) = self.levels.split_at_mut(1);
        cycle_level(&fine[0], b, z, scratch, coarse, &mut CoarsestSolve {
            cells: &self.coarsest_cells,
            factor: &self.coarsest_factor,
            rhs: &mut self.coarsest_rhs,
        }, true);
    }
}

struct CoarsestSolve<'a> {
    cells: &'a [usize],
    factor: &'a [f64],
    rhs: &'a mut [f64],
}

impl CoarsestSolve<'_> {
    /// `x = A^-1 b`.
    fn solve(&mut self, b: &[Px], x: &mut [Px]) {
        x.fill(ZERO);
        self.solve_add(b, x);
    }

    /// `x += A^-1 b`.
    fn solve_add(&mut self, b: &[Px], x: &mut [Px]) {
        let n = self.cells.len();
        for lane in 0..4 {
            for (value, &p) in self.rhs.iter_mut().zip(self.cells) {
                *value = f64::from(b[p][lane]);
            }
            cholesky_solve(self.factor, n, self.rhs);
            for (&value, &p) in self.rhs.iter().zip(self.cells) {
                x[p][lane] += value as f32;
            }
        }
    }
}

/// `x = V(b)` on `level`, whose coarser levels are `coarser` (empty at the coarsest): smooth,
/// restrict the residual, correct from the coarser level (twice, a W-cycle, see
/// [`COARSE_VISITS`]), smooth in the reverse order. With `zero_start` the initial `x` is taken as
/// 0 whatever it holds; otherwise the cycle improves the given `x`.
fn cycle_level(
    level: &Level,
    b: &[Px],
    x: &mut [Px],
    r: &mut [Px],
    coarser: &mut [Level],
    coarsest: &mut CoarsestSolve,
    zero_start: bool,
) {
    let Some((next, rest)) = coarser.split_first_mut() else {
        if zero_start {
            coarsest.solve(b, x);
        } else {
            level.residual(x, b, r);
            coarsest.solve_add(r, x);
        }
        return;
    };
    let sweeps = knob("XS", SMOOTHING_SWEEPS);
    // Pre-smoothing: red then black; post-smoothing in the reverse order keeps B symmetric.
    if zero_start {
        level.relax_colour_from_zero(x, b, 0);
    } else {
        level.relax_colour(x, b, 0);
    }
    level.relax_colour(x, b, 1);
    for _ in 1..sweeps {
        level.relax_colour(x, b, 0);
        level.relax_colour(x, b, 1);
    }
    level.residual(x, b, r);
    restrict(level, r, next);
    {
        // Move the vectors out so that `next` can be borrowed as the operator meanwhile.
        let (mut nx, nb, mut nr) = (std::mem::take(&mut next.x), std::mem::take(&mut next.b), std::mem::take(&mut next.r));
        let visits = if rest.is_empty() { 1 } else { knob("XG", COARSE_VISITS) };
        for visit in 0..visits {
            cycle_level(next, &nb, &mut nx, &mut nr, rest, coarsest, visit == 0);
        }
        next.x = nx;
        next.b = nb;
        next.r = nr;
    }
    prolong_add(level, next, x);
    for _ in 0..sweeps {
        level.relax_colour(x, b, 1);
        level.relax_colour(x, b, 0);
    }
}

pub(crate) fn knob(name: &str, default: usize) -> usize { std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default) }
fn scale() -> f32 { std::env::var("XA").ok().and_then(|v| v.parse().ok()).unwrap_or(COARSE_CORRECTION_SCALE) }

/// `coarse.b[I] = sum of r over the children of I` (`P^T r`).
fn restrict(fine: &Level, r: &[Px], coarse: &mut Level) {
    for cy in 0..coarse.height {
        for cx in 0..coarse.width {
            let top = fine.index(2 * cx, 2 * cy);
            let bottom = top + fine.stride;
            let (a, b, c, d) = (r[top], r[top + 1], r[bottom], r[bottom + 1]);
            let q = coarse.index(cx, cy);
            coarse.b[q] = std::array::from_fn(|k| (a[k] + b[k]) + (c[k] + d[k]));
        }
    }
}

/// `x += s P x_c` on the free cells, `s` = [`COARSE_CORRECTION_SCALE`].
fn prolong_add(fine: &Level, coarse: &Level, x: &mut [Px]) {
    let sc = scale();
    for y in 0..fine.height {
        let coarse_row = coarse.index(0, y / 2);
        let row = fine.index(0, y);
        for fx in 0..fine.width {
            let p = row + fx;
            if fine.diagonal[p] > 0.0 {
                let correction = coarse.x[coarse_row + fx / 2];
                let old = x[p];
                x[p] = std::array::from_fn(|k| old[k] + sc * correction[k]);
            }
        }
    }
}

/// The Galerkin operator `P^T A P` of `fine` on the 2 x 2 blocks (see the module documentation).
fn coarsen(fine: &Level, coarse: &mut Level) {
    for cy in 0..coarse.height {
        for cx in 0..coarse.width {
            let p00 = fine.index(2 * cx, 2 * cy);
            let p10 = p00 + 1;
            let p01 = p00 + fine.stride;
            let p11 = p01 + 1;
            let diagonal_sum = fine.diagonal[p00] + fine.diagonal[p10] + fine.diagonal[p01] + fine.diagonal[p11];
            let inner = fine.east[p00] + fine.east[p01] + fine.south[p00] + fine.south[p10];
            let q = coarse.index(cx, cy);
            coarse.diagonal[q] = diagonal_sum - 2.0 * inner;
            coarse.east[q] = fine.east[p10] + fine.east[p11];
            coarse.south[q] = fine.south[p01] + fine.south[p11];
        }
    }
    coarse.finish_diagonal();
}
