//! The multigrid hierarchy: Galerkin coarsening of the 5-point operator on the free pixels,
//! red-black Gauss-Seidel smoothing and a symmetric cycle, used as the preconditioner of the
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
//! `P^T`, the coarse correction, interpolated by `P` and scaled by [`COARSE_CORRECTION_SCALE`],
//! then one sweep in the reverse order (black then red), so the cycle is a symmetric operator.
//! Piecewise-constant interpolation under-corrects smooth errors; the scale compensates
//! (Braess, "Towards algebraic multigrid for elliptic problems of second order", Computing 55,
//! 1995). The pixels visit the first coarse level once; every coarser level is visited twice
//! by the one above it (a W-cycle below the first coarse level). On the ladybug scene at
//! 700 x 700 from a zero start (no nested iteration) a V-cycle everywhere takes 12 iterations,
//! W-cycles everywhere 6, and this mix 7 in about 5% less time than all W: the first coarse
//! level, a quarter of the pixels, is the one whose second visit costs; below it a W-cycle
//! costs little and saves many iterations.
//!
//! A solve starts with nested iteration ([`Hierarchy::add_coarse_solution`]): the residual's
//! problem on the first coarse level, solved by a few cycles, interpolated to the pixels.
//!
//! After a red-black sweep the residual is 0 at the black cells (relaxed last, from their final
//! red neighbours), so the restriction computes it at the red cells only.
//!
//! Cells are stored with one ring of padding cells (weight 0, value 0) so the stencil needs no
//! neighbour test, and every cell holds its channels side by side: all colour channels are
//! smoothed in one pass over memory. The kernels work on row slices (the rows above, at and
//! below), so the compiler removes most bounds checks. The finest level is the one that
//! costs: its cells hold exactly the channels of the image (3 or 4 `f32`), its operator is one
//! flag byte per pixel, and since every vector is 0 at the fixed pixels and on the padding, its
//! kernels need no weights at all: the neighbours' sum is the plain sum of the four
//! neighbours, masked at the fixed pixels (see [`PixelFlags`]). The coarse levels, small, hold
//! four lanes and a whole stencil per cell. The finest level's smoothing, residual and
//! restriction run as one pass over the rows (a row is relaxed red, the row above it black, the
//! row above that gets its residual), and its interpolation and post-smoothing as another.

use crate::dense::{cholesky_in_place, cholesky_solve_lanes};
use crate::grid::try_refill;
use crate::DiffuseError;

/// The values of one cell, one lane per channel.
pub(crate) type Lanes<const N: usize> = [f32; N];

/// Four lanes: every cell of every level (an RGB pixel has a zero fourth lane), so that a cell
/// operation is one SIMD operation.
pub(crate) type Px = Lanes<4>;

pub(crate) const ZERO: Px = [0.0; 4];

/// The factor on the coarse-grid correction (see the module documentation). Below 2, so the
/// cycle stays a positive definite preconditioner; 1.6 gave the fewest iterations.
pub(crate) const COARSE_CORRECTION_SCALE: f32 = 1.6;

/// How many times each coarse level visits the next coarser one: 2 is a W-cycle. The pixels
/// visit the first coarse level once (see the module documentation).
pub(crate) const COARSE_VISITS: usize = 2;

/// Cycles on the first coarse level in [`Hierarchy::add_coarse_solution`]: 4 gave the fastest
/// solves on the ladybug scene (4 iterations at 700 x 700 and at 2048 x 2048; 2 cycles leave 5,
/// more than 4 cycles none fewer).
const NESTED_CYCLES: usize = 4;

/// Coarsening stops at a level with at most this many cells, which is solved directly.
const COARSEST_CELLS: usize = 64;

#[inline(always)]
fn add<const N: usize>(a: Lanes<N>, b: Lanes<N>) -> Lanes<N> {
    std::array::from_fn(|k| a[k] + b[k])
}

#[inline(always)]
fn sub<const N: usize>(a: Lanes<N>, b: Lanes<N>) -> Lanes<N> {
    std::array::from_fn(|k| a[k] - b[k])
}

#[inline(always)]
fn scale<const N: usize>(s: f32, a: Lanes<N>) -> Lanes<N> {
    std::array::from_fn(|k| s * a[k])
}

#[inline(always)]
fn mul<const N: usize>(a: Lanes<N>, b: Lanes<N>) -> Lanes<N> {
    std::array::from_fn(|k| a[k] * b[k])
}

/// The first `N` lanes of a coarse cell.
#[inline(always)]
fn narrow<const N: usize>(a: Px) -> Lanes<N> {
    std::array::from_fn(|k| a[k])
}

/// `N` lanes as a coarse cell, the others 0.
#[inline(always)]
fn widen<const N: usize>(a: Lanes<N>) -> Px {
    std::array::from_fn(|k| if k < N { a[k] } else { 0.0 })
}

/// Padded rows `y - 1`, `y` (mutable) and `y + 1` of `x`, `stride` cells each.
#[inline(always)]
fn rows_mut<T>(x: &mut [T], y: usize, stride: usize) -> (&[T], &mut [T], &[T]) {
    let (before, rest) = x.split_at_mut(y * stride);
    let (row, after) = rest.split_at_mut(stride);
    (&before[(y - 1) * stride..], row, &after[..stride])
}

/// Padded rows `y - 1`, `y` and `y + 1` of `x`, `stride` cells each.
#[inline(always)]
fn rows<T>(x: &[T], y: usize, stride: usize) -> (&[T], &[T], &[T]) {
    (
        &x[(y - 1) * stride..y * stride],
        &x[y * stride..(y + 1) * stride],
        &x[(y + 1) * stride..(y + 2) * stride],
    )
}

/// The first padded column of colour `colour` (0 red, 1 black) in padded row `y`: red cells
/// have `x + y` even (padded coordinates, the same parity as unpadded ones).
#[inline(always)]
fn first_of_colour(y: usize, colour: usize) -> usize {
    1 + (y + 1 + colour) % 2
}

/// The stencil of one cell: `(A x)_p = diagonal x_p - (east x_e + west x_w + south x_s + north x_n)`;
/// `inverse = 1 / diagonal`, 0 where the cell is not an unknown (so relaxation leaves it at 0).
#[derive(Clone, Copy, Default)]
pub(crate) struct Stencil {
    inverse: f32,
    diagonal: f32,
    east: f32,
    west: f32,
    south: f32,
    north: f32,
}

/// Where a level keeps its stencils, and the row kernels that read them. The padding of every
/// vector is 0; the finest level's kernels also need every vector to be 0 at the fixed pixels
/// (see [`PixelFlags`]), while the coarse levels' weights are 0 towards any cell that is not an
/// unknown, whatever its value.
pub(crate) trait Coefficients: Default {
    fn resize(&mut self, cells: usize) -> Result<(), DiffuseError>;
    /// The exact stencil at padded index `p` of a grid with `stride` cells per row.
    fn stencil(&self, p: usize, stride: usize) -> Stencil;
    /// `1 / d_p`, 0 where `p` is not an unknown.
    fn inverse(&self, p: usize) -> f32;
    /// The factor of the interpolated correction at `p`: 0 where a kernel needs the value to
    /// stay 0 (a fixed pixel), 1 elsewhere.
    fn correction_weight(&self, p: usize) -> f32;
    /// Gauss-Seidel on the cells `first, first + 2, ...` of padded row `y`:
    /// `x_p = (b_p + sum_q w_pq x_q) / d_p`.
    fn relax_row<const N: usize>(
        &self,
        stride: usize,
        y: usize,
        first: usize,
        x: &mut [Lanes<N>],
        b: &[Lanes<N>],
    );
    /// `out[i] = (A x)_p` at the cells `p = y * stride + i` of padded row `y`, `i = first,
    /// first + STEP, ...` (the interior only); `out` holds one row.
    fn apply_cells<const N: usize, const STEP: usize>(
        &self,
        stride: usize,
        y: usize,
        first: usize,
        x: &[Lanes<N>],
        out: &mut [Lanes<N>],
    );
}

/// The finest level's stencils, one byte per pixel: bits 0-2 the diagonal (the number of
/// neighbours inside the grid, 0 for a fixed pixel), bit 3 the east weight, bit 4 the south
/// weight (1 between two free pixels).
///
/// The kernels use only the diagonal: a fixed pixel's value is 0 in every vector, and so is
/// the padding, so `sum_q w_pq x_q` is the plain sum of the four neighbours, and `(A x)_p` is
/// masked to 0 at fixed pixels. The weight bits serve the coarsening.
#[derive(Default)]
pub(crate) struct PixelFlags(Vec<u8>);

const EAST_BIT: u8 = 1 << 3;
const SOUTH_BIT: u8 = 1 << 4;
const INVERSE_OF_COUNT: [f32; 8] = [0.0, 1.0, 0.5, 1.0 / 3.0, 0.25, 0.0, 0.0, 0.0];
const DIAGONAL_OF_COUNT: [f32; 8] = [0.0, 1.0, 2.0, 3.0, 4.0, 0.0, 0.0, 0.0];
const UNKNOWN_OF_COUNT: [f32; 8] = [0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0];

impl Coefficients for PixelFlags {
    fn resize(&mut self, cells: usize) -> Result<(), DiffuseError> {
        try_refill(&mut self.0, cells, 0)
    }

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

    #[inline(always)]
    fn inverse(&self, p: usize) -> f32 {
        INVERSE_OF_COUNT[usize::from(self.0[p] & 7)]
    }

    #[inline(always)]
    fn correction_weight(&self, p: usize) -> f32 {
        UNKNOWN_OF_COUNT[usize::from(self.0[p] & 7)]
    }

    #[inline(always)]
    fn relax_row<const N: usize>(
        &self,
        stride: usize,
        y: usize,
        first: usize,
        x: &mut [Lanes<N>],
        b: &[Lanes<N>],
    ) {
        let flags = &self.0[y * stride..(y + 1) * stride];
        let b = &b[y * stride..(y + 1) * stride];
        let (above, row, below) = rows_mut(x, y, stride);
        let mut i = first;
        while i + 1 < stride {
            let inverse = INVERSE_OF_COUNT[usize::from(flags[i] & 7)];
            let around = add(add(row[i - 1], row[i + 1]), add(above[i], below[i]));
            row[i] = scale(inverse, add(b[i], around));
            i += 2;
        }
    }

    #[inline(always)]
    fn apply_cells<const N: usize, const STEP: usize>(
        &self,
        stride: usize,
        y: usize,
        first: usize,
        x: &[Lanes<N>],
        out: &mut [Lanes<N>],
    ) {
        let flags = &self.0[y * stride..(y + 1) * stride];
        let (above, row, below) = rows(x, y, stride);
        let out = &mut out[..stride];
        for i in (first..stride - 1).step_by(STEP) {
            let count = usize::from(flags[i] & 7);
            let around = add(add(row[i - 1], row[i + 1]), add(above[i], below[i]));
            out[i] = sub(
                scale(DIAGONAL_OF_COUNT[count], row[i]),
                scale(UNKNOWN_OF_COUNT[count], around),
            );
        }
    }
}

/// The coarse levels' stencils, whole.
#[derive(Default)]
pub(crate) struct CellWeights(Vec<Stencil>);

impl Coefficients for CellWeights {
    fn resize(&mut self, cells: usize) -> Result<(), DiffuseError> {
        try_refill(&mut self.0, cells, Stencil::default())
    }

    fn stencil(&self, p: usize, _stride: usize) -> Stencil {
        self.0[p]
    }

    #[inline(always)]
    fn inverse(&self, p: usize) -> f32 {
        self.0[p].inverse
    }

    /// A coarse cell that is not an unknown may take a correction: its weights are 0, so no
    /// neighbour reads it, and relaxation resets it to 0.
    #[inline(always)]
    fn correction_weight(&self, _p: usize) -> f32 {
        1.0
    }

    #[inline(always)]
    fn relax_row<const N: usize>(
        &self,
        stride: usize,
        y: usize,
        first: usize,
        x: &mut [Lanes<N>],
        b: &[Lanes<N>],
    ) {
        let stencils = &self.0[y * stride..(y + 1) * stride];
        let b = &b[y * stride..(y + 1) * stride];
        let (above, row, below) = rows_mut(x, y, stride);
        let mut i = first;
        while i + 1 < stride {
            let s = stencils[i];
            let around = add(
                add(scale(s.east, row[i + 1]), scale(s.west, row[i - 1])),
                add(scale(s.south, below[i]), scale(s.north, above[i])),
            );
            row[i] = scale(s.inverse, add(b[i], around));
            i += 2;
        }
    }

    #[inline(always)]
    fn apply_cells<const N: usize, const STEP: usize>(
        &self,
        stride: usize,
        y: usize,
        first: usize,
        x: &[Lanes<N>],
        out: &mut [Lanes<N>],
    ) {
        let stencils = &self.0[y * stride..(y + 1) * stride];
        let (above, row, below) = rows(x, y, stride);
        let out = &mut out[..stride];
        for i in (first..stride - 1).step_by(STEP) {
            let s = stencils[i];
            let around = add(
                add(scale(s.east, row[i + 1]), scale(s.west, row[i - 1])),
                add(scale(s.south, below[i]), scale(s.north, above[i])),
            );
            out[i] = sub(scale(s.diagonal, row[i]), around);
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

    /// The padded row `y` of `x`.
    #[inline(always)]
    fn row<'a, T>(&self, x: &'a [T], y: usize) -> &'a [T] {
        &x[y * self.stride..(y + 1) * self.stride]
    }

    /// `(A x)_p` from the exact stencil, for the few cells of the coarsest level.
    fn apply_at<const N: usize>(&self, x: &[Lanes<N>], p: usize) -> Lanes<N> {
        let s = self.at(p);
        let stride = self.stride;
        let around = add(
            add(scale(s.east, x[p + 1]), scale(s.west, x[p - 1])),
            add(scale(s.south, x[p + stride]), scale(s.north, x[p - stride])),
        );
        sub(scale(s.diagonal, x[p]), around)
    }

    /// `out = A x`.
    pub fn apply<const N: usize>(&self, x: &[Lanes<N>], out: &mut [Lanes<N>]) {
        let stride = self.stride;
        for y in 1..=self.height {
            let out_row = &mut out[y * stride..(y + 1) * stride];
            self.coefficients
                .apply_cells::<N, 1>(stride, y, 1, x, out_row);
        }
    }

    /// Row `y` of `b - A x` into `out` (one row).
    #[inline(always)]
    fn residual_row<const N: usize>(
        &self,
        x: &[Lanes<N>],
        b: &[Lanes<N>],
        y: usize,
        out: &mut [Lanes<N>],
    ) {
        let stride = self.stride;
        let out = &mut out[..stride];
        self.coefficients.apply_cells::<N, 1>(stride, y, 1, x, out);
        let b = self.row(b, y);
        for (r, &bp) in out[1..stride - 1].iter_mut().zip(&b[1..stride - 1]) {
            *r = sub(bp, *r);
        }
    }

    /// Row `y` of `b - A x` into `out` (one row) right after a red-black sweep, which leaves
    /// the residual 0 at the black cells (they were relaxed last, from their final red
    /// neighbours): computed at the red cells only, 0 at the others.
    #[inline(always)]
    fn red_residual_row<const N: usize>(
        &self,
        x: &[Lanes<N>],
        b: &[Lanes<N>],
        y: usize,
        out: &mut [Lanes<N>],
    ) {
        let stride = self.stride;
        let out = &mut out[..stride];
        out.fill([0.0; N]);
        let red = first_of_colour(y, 0);
        self.coefficients
            .apply_cells::<N, 2>(stride, y, red, x, out);
        let b = self.row(b, y);
        for (r, &bp) in out[red..stride - 1]
            .iter_mut()
            .zip(&b[red..stride - 1])
            .step_by(2)
        {
            *r = sub(bp, *r);
        }
    }

    /// `r = b - A x`; returns the per-lane `||r||_2`.
    pub fn residual<const N: usize>(
        &self,
        x: &[Lanes<N>],
        b: &[Lanes<N>],
        r: &mut [Lanes<N>],
    ) -> [f64; N] {
        let stride = self.stride;
        let mut squares = [0.0f64; N];
        for y in 1..=self.height {
            let row = &mut r[y * stride..(y + 1) * stride];
            self.residual_row(x, b, y, row);
            let partial = row
                .iter()
                .fold([0.0; N], |sum, &value| add(sum, mul(value, value)));
            for k in 0..N {
                squares[k] += f64::from(partial[k]);
            }
        }
        squares.map(f64::sqrt)
    }

    #[inline(always)]
    fn relax_row<const N: usize>(
        &self,
        x: &mut [Lanes<N>],
        b: &[Lanes<N>],
        y: usize,
        colour: usize,
    ) {
        let first = first_of_colour(y, colour);
        self.coefficients.relax_row(self.stride, y, first, x, b);
    }

    /// The red half-sweep of padded row `y` from `x = 0`: red cells `b / d`, black cells 0.
    #[inline]
    fn relax_row_from_zero<const N: usize>(&self, x: &mut [Lanes<N>], b: &[Lanes<N>], y: usize) {
        let stride = self.stride;
        let base = y * stride;
        let red = first_of_colour(y, 0);
        let b_row = &b[base..base + stride];
        let x_row = &mut x[base..base + stride];
        for i in 1..stride - 1 {
            x_row[i] = if (i + red) & 1 == 0 {
                scale(self.coefficients.inverse(base + i), b_row[i])
            } else {
                [0.0; N]
            };
        }
    }

    /// Pre-smoothing and restriction in one pass over the rows: a red then a black half-sweep
    /// (from `x = 0` when `zero_start`), then `coarse_b = P^T (b - A x)`.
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
                self.red_residual_row(x, b, y, row_residual);
                // Unpadded fine row y - 1 belongs to unpadded coarse row (y - 1) / 2.
                let coarse_row = coarse.index(0, (y - 1) / 2);
                let targets = &mut coarse_b[coarse_row..coarse_row + coarse.width];
                let pairs = row_residual[1..].chunks(2);
                if (y - 1) & 1 == 0 {
                    for (target, pair) in targets.iter_mut().zip(pairs) {
                        *target = widen(pair.iter().fold([0.0; N], |sum, &r| add(sum, r)));
                    }
                } else {
                    for (target, pair) in targets.iter_mut().zip(pairs) {
                        *target = pair.iter().fold(*target, |sum, &r| add(sum, widen(r)));
                    }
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
        let stride = self.stride;
        let mut dot = [0.0f64; N];
        for i in 1..=h + 2 {
            if i <= h {
                let coarse_row = coarse.index(0, (i - 1) / 2);
                let corrections = &coarse_x[coarse_row..coarse_row + coarse.width];
                let base = i * stride;
                let x_row = &mut x[base + 1..base + 1 + self.width];
                for (offset, (value, correction)) in x_row
                    .iter_mut()
                    .zip(corrections.iter().flat_map(|c| [c, c]))
                    .enumerate()
                {
                    let weight = self.coefficients.correction_weight(base + 1 + offset);
                    *value = add(
                        *value,
                        scale(COARSE_CORRECTION_SCALE * weight, narrow(*correction)),
                    );
                }
            }
            if (1..=h).contains(&(i - 1)) {
                self.relax_row(x, b, i - 1, 1);
            }
            if i >= 3 {
                let y = i - 2;
                self.relax_row(x, b, y, 0);
                let mut partial = [0.0; N];
                for (&bp, &xp) in self.row(b, y).iter().zip(self.row(x, y)) {
                    partial = add(partial, mul(bp, xp));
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
        beta: Option<Lanes<N>>,
        p: &mut [Lanes<N>],
        q: &mut [Lanes<N>],
    ) -> [f64; N] {
        let h = self.height;
        let stride = self.stride;
        let mut dot = [0.0f64; N];
        for i in 1..=h + 1 {
            if i <= h {
                let z_row = self.row(z, i);
                let p_row = &mut p[i * stride..(i + 1) * stride];
                match beta {
                    Some(beta) => {
                        for (pc, &zc) in p_row.iter_mut().zip(z_row) {
                            let old = *pc;
                            *pc = std::array::from_fn(|k| zc[k] + beta[k] * old[k]);
                        }
                    }
                    None => p_row.copy_from_slice(z_row),
                }
            }
            if i >= 2 {
                let y = i - 1;
                let q_row = &mut q[y * stride..(y + 1) * stride];
                self.coefficients
                    .apply_cells::<N, 1>(stride, y, 1, p, q_row);
                let mut partial = [0.0; N];
                for (&pc, &qc) in self.row(p, y).iter().zip(q_row.iter()) {
                    partial = add(partial, mul(pc, qc));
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

    /// `z = B b` on the pixels (padded layout), `B` the symmetric positive definite cycle from a
    /// zero start; returns the per-lane `b . z`. `row_residual` holds a row of pixels.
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
        visit_coarser(next, rest, &mut coarsest, 1);
        fine.correct_and_smooth(b, z, &next.op, &next.x)
    }
}

impl Hierarchy {
    /// Nested iteration, the start of a solve: `u += P x_1` at the unknowns, with `x_1` from
    /// [`NESTED_CYCLES`] cycles from zero on the first coarse level for `A_1 x_1 = P^T r`, the
    /// Galerkin problem of the residual `r = b - A u` (nothing when there is no coarse level).
    ///
    /// `P x_1` is close to the energy projection of the error onto the piecewise-constant
    /// functions, so what is left is mostly the jumps between blocks, which the first smoothing
    /// removes: from a zero start on the ladybug scene at 700 x 700 the conjugate gradients then
    /// need 4 iterations instead of 7, for the price of about one.
    pub fn add_coarse_solution<const N: usize>(&mut self, r: &[Lanes<N>], u: &mut [Lanes<N>]) {
        let fine = &self.fine;
        let Some((first, rest)) = self.levels.split_first_mut() else {
            return;
        };
        first.b.fill(ZERO);
        for y in 0..fine.height {
            for column in 0..fine.width {
                let q = first.op.index(column / 2, y / 2);
                first.b[q] = add(first.b[q], widen(r[fine.index(column, y)]));
            }
        }
        let mut coarsest = CoarsestSolve {
            cells: &self.coarsest.cells,
            factor: &self.coarsest.factor,
            rhs: &mut self.coarsest.rhs,
        };
        if rest.is_empty() {
            coarsest.solve(&first.op, &first.b, &mut first.x, true);
        } else {
            for cycle_index in 0..NESTED_CYCLES {
                cycle(first, rest, &mut coarsest, 1, cycle_index == 0);
            }
        }
        for y in 0..fine.height {
            let coarse_row = first.op.index(0, y / 2);
            let corrections = &first.x[coarse_row..coarse_row + first.op.width];
            let base = fine.index(0, y);
            let u_row = &mut u[base..base + fine.width];
            for (offset, (value, correction)) in u_row
                .iter_mut()
                .zip(corrections.iter().flat_map(|c| [c, c]))
                .enumerate()
            {
                let weight = fine.coefficients.correction_weight(base + offset);
                *value = add(*value, scale(weight, narrow(*correction)));
            }
        }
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
            let residual = if zero_start {
                b[p]
            } else {
                sub(b[p], op.apply_at(x, p))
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

/// Solves for `level.x` from `level.b` (already restricted) with cycles from zero, one at
/// `depth` 1 (the first coarse level) and [`COARSE_VISITS`] below, or exactly when `level` is
/// the coarsest.
fn visit_coarser(
    level: &mut Level,
    coarser: &mut [Level],
    coarsest: &mut CoarsestSolve,
    depth: usize,
) {
    if coarser.is_empty() {
        coarsest.solve(&level.op, &level.b, &mut level.x, true);
        return;
    }
    let visits = if depth == 1 { 1 } else { COARSE_VISITS };
    for visit in 0..visits {
        cycle(level, coarser, coarsest, depth, visit == 0);
    }
}

/// One cycle on a coarse level: smoothing and restriction, the coarser level's correction,
/// interpolation and smoothing. Improves `level.x` (taken as 0 with `zero_start`).
fn cycle(
    level: &mut Level,
    coarser: &mut [Level],
    coarsest: &mut CoarsestSolve,
    depth: usize,
    zero_start: bool,
) {
    let (next, rest) = coarser.split_first_mut().expect("a coarser level");
    let Level {
        op,
        x,
        b,
        row_residual,
    } = level;
    op.smooth_and_restrict(b, x, zero_start, row_residual, &next.op, &mut next.b);
    visit_coarser(next, rest, coarsest, depth + 1);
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
            coarse.coefficients.0[q] = Stencil {
                inverse,
                diagonal,
                east: c10.east + c11.east,
                west: 0.0,
                south: c01.south + c11.south,
                north: 0.0,
            };
        }
    }
    // The west and north weights are the east and south weights of the neighbours (0 on the
    // padding), kept in each stencil so that a kernel reads one record per cell.
    let stride = coarse.stride;
    let stencils = &mut coarse.coefficients.0;
    for q in stride + 1..stencils.len() - stride {
        stencils[q].west = stencils[q - 1].east;
        stencils[q].north = stencils[q - stride].south;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic generator in `[0, 1)` (a 64-bit LCG), so the tests need no dependency.
    struct Lcg(u64);

    impl Lcg {
        fn unit(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    /// A hierarchy for a `width` x `height` grid with about a third of the pixels fixed.
    fn hierarchy(width: usize, height: usize, seed: u64) -> (Hierarchy, Vec<bool>) {
        let mut rng = Lcg(seed);
        let fixed: Vec<bool> = (0..width * height).map(|_| rng.unit() < 0.3).collect();
        let mut hierarchy = Hierarchy::default();
        hierarchy.build(width, height, &fixed).unwrap();
        (hierarchy, fixed)
    }

    /// Random values at the unknowns of `op`, 0 elsewhere (the solver's invariant).
    fn random_vector<C: Coefficients, const N: usize>(
        op: &Operator<C>,
        rng: &mut Lcg,
    ) -> Vec<Lanes<N>> {
        let mut x = vec![[0.0; N]; op.cell_count()];
        for y in 0..op.height {
            for column in 0..op.width {
                let p = op.index(column, y);
                if op.at(p).diagonal > 0.0 {
                    x[p] = std::array::from_fn(|_| rng.unit() - 0.5);
                }
            }
        }
        x
    }

    fn assert_close<const N: usize>(a: Lanes<N>, b: Lanes<N>, what: &str) {
        for k in 0..N {
            assert!((a[k] - b[k]).abs() < 1e-5, "{what}: {a:?} against {b:?}");
        }
    }

    #[test]
    fn the_row_kernels_apply_the_exact_stencils() {
        let (hierarchy, _) = hierarchy(13, 9, 1);
        let mut rng = Lcg(2);
        let fine = &hierarchy.fine;
        let x = random_vector::<_, 3>(fine, &mut rng);
        let mut out = vec![[0.0; 3]; fine.cell_count()];
        fine.apply(&x, &mut out);
        for y in 0..fine.height {
            for column in 0..fine.width {
                let p = fine.index(column, y);
                assert_close(
                    out[p],
                    fine.apply_at(&x, p),
                    &format!("pixel ({column}, {y})"),
                );
            }
        }
        let coarse = &hierarchy.levels[0].op;
        let x = random_vector::<_, 4>(coarse, &mut rng);
        let mut out = vec![ZERO; coarse.cell_count()];
        coarse.apply(&x, &mut out);
        for y in 0..coarse.height {
            for column in 0..coarse.width {
                let p = coarse.index(column, y);
                assert_close(
                    out[p],
                    coarse.apply_at(&x, p),
                    &format!("cell ({column}, {y})"),
                );
            }
        }
    }

    #[test]
    fn the_coarse_operator_is_the_galerkin_product() {
        // A_c x_c = P^T A P x_c, P the piecewise-constant interpolation onto the unknowns.
        let (hierarchy, _) = hierarchy(11, 14, 3);
        let mut rng = Lcg(4);
        let (fine, coarse) = (&hierarchy.fine, &hierarchy.levels[0].op);
        let xc = random_vector::<_, 4>(coarse, &mut rng);
        let mut x = vec![ZERO; fine.cell_count()];
        for y in 0..fine.height {
            for column in 0..fine.width {
                let p = fine.index(column, y);
                if fine.at(p).diagonal > 0.0 {
                    x[p] = xc[coarse.index(column / 2, y / 2)];
                }
            }
        }
        let mut ax = vec![ZERO; fine.cell_count()];
        fine.apply(&x, &mut ax);
        let mut restricted = vec![ZERO; coarse.cell_count()];
        for y in 0..fine.height {
            for column in 0..fine.width {
                let q = coarse.index(column / 2, y / 2);
                restricted[q] = add(restricted[q], ax[fine.index(column, y)]);
            }
        }
        let mut axc = vec![ZERO; coarse.cell_count()];
        coarse.apply(&xc, &mut axc);
        for y in 0..coarse.height {
            for column in 0..coarse.width {
                let q = coarse.index(column, y);
                assert_close(axc[q], restricted[q], &format!("cell ({column}, {y})"));
            }
        }
    }

    #[test]
    fn the_nested_iteration_leaves_a_residual_orthogonal_to_the_coarse_space() {
        // 12 x 10 pixels coarsen once, to 6 x 5 cells, solved exactly: then P^T (b - A u) = 0
        // after u = P A_1^-1 P^T b (Galerkin orthogonality).
        let (mut hierarchy, _) = hierarchy(12, 10, 7);
        assert_eq!(hierarchy.depth(), 2);
        let mut rng = Lcg(8);
        let b = random_vector::<_, 3>(&hierarchy.fine, &mut rng);
        let mut u = vec![[0.0; 3]; hierarchy.fine.cell_count()];
        hierarchy.add_coarse_solution(&b, &mut u);
        let (fine, coarse) = (&hierarchy.fine, &hierarchy.levels[0].op);
        let mut r = vec![[0.0; 3]; fine.cell_count()];
        fine.residual(&u, &b, &mut r);
        let mut restricted = vec![[0.0f32; 3]; coarse.cell_count()];
        let mut restricted_b = vec![[0.0f32; 3]; coarse.cell_count()];
        for y in 0..fine.height {
            for column in 0..fine.width {
                let (p, q) = (fine.index(column, y), coarse.index(column / 2, y / 2));
                restricted[q] = add(restricted[q], r[p]);
                restricted_b[q] = add(restricted_b[q], b[p]);
            }
        }
        let size = |v: &[Lanes<3>]| v.iter().flatten().fold(0.0f32, |m, &x| m.max(x.abs()));
        assert!(size(&restricted_b) > 0.1);
        assert!(size(&restricted) < 1e-5, "{}", size(&restricted));
        assert!(u.iter().flatten().any(|&v| v != 0.0));
    }

    #[test]
    fn a_red_black_sweep_leaves_no_residual_at_the_black_cells() {
        // What lets the restriction compute the residual at the red cells only.
        let (hierarchy, _) = hierarchy(12, 10, 5);
        let mut rng = Lcg(6);
        let fine = &hierarchy.fine;
        let b = random_vector::<_, 3>(fine, &mut rng);
        let mut x = vec![[0.0; 3]; fine.cell_count()];
        for y in 1..=fine.height {
            fine.relax_row_from_zero(&mut x, &b, y);
        }
        for y in 1..=fine.height {
            fine.relax_row(&mut x, &b, y, 1);
        }
        let mut full = vec![[0.0; 3]; fine.stride];
        let mut red_only = vec![[0.0; 3]; fine.stride];
        let mut red_residual = 0.0f32;
        for y in 1..=fine.height {
            fine.residual_row(&x, &b, y, &mut full);
            fine.red_residual_row(&x, &b, y, &mut red_only);
            for i in 1..=fine.width {
                assert_close(full[i], red_only[i], &format!("padded ({i}, {y})"));
                if (i + y) & 1 == 0 {
                    red_residual = red_residual.max(full[i][0].abs());
                }
            }
        }
        assert!(red_residual > 1e-3, "the red residual is {red_residual}");
    }
}
