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
//! The cycle: red-black Gauss-Seidel sweeps (red then black; two at the pixels, one on the
//! coarse levels), the residual restricted by `P^T`, the coarse correction, interpolated by `P`
//! and scaled by [`COARSE_CORRECTION_SCALE`], then as many sweeps in the reverse order (black
//! then red), so the cycle is a symmetric operator. Piecewise-constant interpolation
//! under-corrects smooth errors; the scale compensates (Braess, "Towards algebraic multigrid
//! for elliptic problems of second order", Computing 55, 1995). Every level solves its coarse
//! problem with two cycles of the level below (a W-cycle).
//!
//! A solve starts with nested iteration ([`Hierarchy::add_coarse_solution`]): full multigrid
//! on the residual's problem, from an exact solve on the coarsest level up to the first
//! coarse level, interpolated to the pixels.
//!
//! After a red-black sweep the residual is 0 at the black cells (relaxed last, from their final
//! red neighbours), so the restriction computes it at the red cells only.
//!
//! These choices were measured on the ladybug scene at 700 x 700 and 2048 x 2048: as they
//! are, 2 iterations of the conjugate gradients at both sizes; one sweep at the pixels, one
//! cycle on the first coarse level instead of two, or two nested cycles instead of three each
//! leave 3 iterations and take longer in all; more sweeps, or two on the coarse levels, save
//! no iteration.
//!
//! ## Memory layout
//!
//! Red-black Gauss-Seidel updates every other cell of a row, so a row of interleaved cells
//! would be read and written at a stride of two, which defeats SIMD. Instead every level keeps
//! its red and its black cells apart ([`Layout`]): each grid row is two *colour rows*, the red
//! cells then the black ones, each channel in a row of its own, with one padding slot at each
//! end and a padding grid row above and below (padding is 0). The cell `j` of a colour row sits
//! at `x = 2j + shift`; its neighbours of the other colour are the slots `j` of the rows above
//! and below and the slots `j - 1 + shift` and `j + shift` of its own row, so every kernel is a
//! plain loop over contiguous slices, which the compiler turns into full-width SIMD whatever
//! the channel count. The same layout makes the transfers simple: the block of coarse cell
//! `(cx, cy)` is slot `cx` of the four colour rows of grid rows `2 cy` and `2 cy + 1`.
//!
//! Every vector is 0 at the cells that are not unknowns (fixed pixels, coarse cells with no
//! free child, padding, the unused end slot of a short colour row), which lets the finest level
//! store no weights at all: between pixels the weight is 1, and the neighbours' sum is the
//! plain sum of the four neighbours, masked at the fixed pixels. The coarse levels store their
//! four weights per cell.
//!
//! The finest level's smoothing, residual and restriction run as one pass over the rows (a row
//! is relaxed red, the row above it black, and so on for the second sweep, the row above those
//! gets its residual), and its interpolation and post-smoothing as another; the conjugate
//! gradients' update of the solution and the residual rides along the first pass
//! ([`Hierarchy::update_and_smooth`]). Each pass runs through [`crate::simd::wide`], compiled
//! for AVX2 where the processor has it.

use crate::dense::{cholesky_in_place, cholesky_solve_lanes};
use crate::grid::try_refill;
use crate::simd::wide;
use crate::DiffuseError;

/// The factor on the coarse-grid correction (see the module documentation). Below 2, so the
/// cycle stays a positive definite preconditioner; 1.6 gave the fewest iterations.
const COARSE_CORRECTION_SCALE: f32 = 1.6;

/// How many cycles each level spends on the problem of the level below: 2 is a W-cycle (see
/// the module documentation).
const COARSE_VISITS: usize = 2;

/// Cycles on the first coarse level in the full multigrid of
/// [`Hierarchy::add_coarse_solution`] (one on each coarser level).
const NESTED_CYCLES: usize = 3;

/// Red-black sweeps before and after the coarse correction at the pixels.
const FINE_SWEEPS: usize = 2;

/// Red-black sweeps before and after the coarse correction on the coarse levels.
const COARSE_SWEEPS: usize = 1;

/// Coarsening stops at a level with at most this many cells, which is solved directly.
const COARSEST_CELLS: usize = 64;

/// The widest SIMD register in `f32` lanes (AVX2).
const LANE_GROUP: usize = 8;

/// Where the cells of one level sit in memory (see the module documentation).
///
/// A *plane* holds one number per cell (a coefficient): colour row `(yp, colour)` starts at
/// slot `(2 yp + colour) span`, `yp` the padded row (`y + 1`). A vector of `channels` channels
/// puts the channels of each colour row one after the other: channel `k` of colour row
/// `(yp, colour)` starts at `((2 yp + colour) channels + k) span`. Slot 0 and the slots after a
/// colour row's cells are padding.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Layout {
    pub width: usize,
    pub height: usize,
    /// Slots per colour row: `ceil(width / 2)` cells and padding, a slot before them and at
    /// least one after (see [`Layout::lanes`]).
    pub span: usize,
}

impl Layout {
    pub fn new(width: usize, height: usize) -> Layout {
        Layout {
            width,
            height,
            span: width.div_ceil(2).next_multiple_of(LANE_GROUP) + 2,
        }
    }

    /// The slots from slot 1 on that the kernels run over in every colour row: all the cells
    /// and the padding after them, a multiple of [`LANE_GROUP`] so that the vectorised loops
    /// have no scalar remainder. Every kernel leaves the padding at 0 (its diagonal is 0).
    #[inline(always)]
    pub fn lanes(&self) -> usize {
        self.span - 2
    }

    /// Slots of one plane.
    pub fn plane_len(&self) -> usize {
        2 * (self.height + 2) * self.span
    }

    /// Slots of a vector of `channels` channels.
    pub fn len(&self, channels: usize) -> usize {
        channels * self.plane_len()
    }

    /// Cell `j` of colour row `(yp, colour)` is at `x = 2 j + shift`: red cells (colour 0) have
    /// `x + y` even.
    #[inline(always)]
    pub fn shift(yp: usize, colour: usize) -> usize {
        (yp + 1 + colour) & 1
    }

    /// The number of cells of colour row `(yp, colour)`.
    #[inline(always)]
    pub fn count(&self, yp: usize, colour: usize) -> usize {
        (self.width + 1 - Self::shift(yp, colour)) / 2
    }

    /// The first slot of colour row `(yp, colour)` of a plane.
    #[inline(always)]
    pub fn plane_row(&self, yp: usize, colour: usize) -> usize {
        (2 * yp + colour) * self.span
    }

    /// The first slot of channel `k` of colour row `(yp, colour)` of a vector.
    #[inline(always)]
    pub fn row(&self, channels: usize, yp: usize, colour: usize, k: usize) -> usize {
        ((2 * yp + colour) * channels + k) * self.span
    }

    /// The slot of channel `k` of cell `(x, y)` (unpadded) in a vector.
    #[inline]
    pub fn index(&self, channels: usize, x: usize, y: usize, k: usize) -> usize {
        self.row(channels, y + 1, (x + y) & 1, k) + 1 + x / 2
    }

    /// Copies `values` (`N` interleaved per cell, row by row) into the cells of the vector
    /// `x`; the padding is left as it is.
    pub fn scatter<const N: usize>(&self, values: &[f32], x: &mut [f32]) {
        for yp in 1..=self.height {
            let source = &values[(yp - 1) * self.width * N..yp * self.width * N];
            for colour in 0..2 {
                let (n, shift) = (self.count(yp, colour), Self::shift(yp, colour));
                for k in 0..N {
                    let start = self.row(N, yp, colour, k) + 1;
                    // `skip`, not a slice: a row one cell wide has no cell at shift 1.
                    let cells = source.iter().skip(shift * N + k).step_by(2 * N);
                    for (slot, &value) in x[start..start + n].iter_mut().zip(cells) {
                        *slot = value;
                    }
                }
            }
        }
    }

    /// Row `y` (unpadded) of the vector `x` into `values` (`N` interleaved per cell): the
    /// inverse of [`Layout::scatter`], a row at a time.
    pub fn gather_row<const N: usize>(&self, x: &[f32], y: usize, values: &mut [f32]) {
        let yp = y + 1;
        for colour in 0..2 {
            let (n, shift) = (self.count(yp, colour), Self::shift(yp, colour));
            for k in 0..N {
                let start = self.row(N, yp, colour, k) + 1;
                let cells = values.iter_mut().skip(shift * N + k).step_by(2 * N);
                for (value, &slot) in cells.zip(&x[start..start + n]) {
                    *value = slot;
                }
            }
        }
    }

    /// The first slot of grid row `yp` (both colours, all channels) of a vector; the row holds
    /// `2 channels span` slots.
    #[inline(always)]
    fn grid_row(&self, channels: usize, yp: usize) -> usize {
        2 * yp * channels * self.span
    }
}

/// `sum_j a_j b_j` in `f32` with eight partial sums, so that it vectorises; for one row.
#[inline(always)]
fn row_dot(a: &[f32], b: &[f32]) -> f32 {
    let mut partial = [0.0f32; 8];
    let (a_groups, b_groups) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f32 = a_groups
        .remainder()
        .iter()
        .zip(b_groups.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in a_groups.zip(b_groups) {
        for lane in 0..8 {
            partial[lane] += x[lane] * y[lane];
        }
    }
    tail + partial.iter().sum::<f32>()
}

/// Per-channel `a . b` of two vectors of `N` channels with rows of `span` slots, accumulated in
/// `f64` over the `f32` sums of the rows.
pub(crate) fn channel_dots<const N: usize>(span: usize, a: &[f32], b: &[f32]) -> [f64; N] {
    wide(
        #[inline(always)]
        || channel_dots_rows::<N>(span, a, b),
    )
}

#[inline(always)]
fn channel_dots_rows<const N: usize>(span: usize, a: &[f32], b: &[f32]) -> [f64; N] {
    let mut total = [0.0f64; N];
    for (m, (a_row, b_row)) in a.chunks_exact(span).zip(b.chunks_exact(span)).enumerate() {
        total[m % N] += f64::from(row_dot(a_row, b_row));
    }
    total
}

/// The weights towards the four neighbours in one colour row's kernel: all 1 at the pixels
/// (every vector being 0 where a neighbour is not an unknown), stored at the coarse levels.
trait Couplings: Copy {
    /// These couplings for the `n` cells from slot 1 on.
    fn cells(self, n: usize) -> Self;
    /// `w_east right + w_west left + w_south below + w_north above` at cell `j`.
    fn sum(&self, j: usize, left: f32, right: f32, above: f32, below: f32) -> f32;
}

#[derive(Clone, Copy)]
struct UnitWeights;

impl Couplings for UnitWeights {
    #[inline(always)]
    fn cells(self, _n: usize) -> Self {
        self
    }

    #[inline(always)]
    fn sum(&self, _j: usize, left: f32, right: f32, above: f32, below: f32) -> f32 {
        (left + right) + (above + below)
    }
}

/// One colour row of the four weight planes: east, west, south, north.
#[derive(Clone, Copy)]
struct StoredWeights<'a>([&'a [f32]; 4]);

impl Couplings for StoredWeights<'_> {
    #[inline(always)]
    fn cells(self, n: usize) -> Self {
        StoredWeights(self.0.map(|plane| &plane[1..1 + n]))
    }

    #[inline(always)]
    fn sum(&self, j: usize, left: f32, right: f32, above: f32, below: f32) -> f32 {
        let [east, west, south, north] = self.0;
        (east[j] * right + west[j] * left) + (south[j] * below + north[j] * above)
    }
}

/// The other colour's rows around a colour row, for one channel: the row above, the same grid
/// row and the row below.
#[derive(Clone, Copy)]
struct Around<'a> {
    above: &'a [f32],
    same: &'a [f32],
    below: &'a [f32],
}

impl<'a> Around<'a> {
    /// The neighbours of the `n` cells from slot 1 on of a colour row with `shift`: left,
    /// right, above, below.
    #[inline(always)]
    fn cells(self, n: usize, shift: usize) -> [&'a [f32]; 4] {
        [
            &self.same[shift..shift + n],
            &self.same[shift + 1..shift + 1 + n],
            &self.above[1..1 + n],
            &self.below[1..1 + n],
        ]
    }
}

/// `x_j = (b_j + sum of weighted neighbours) / d_j` on the `n` cells of a colour row, by the
/// stored inverse, which is 0 where `d_j = 0` (not an unknown).
#[inline(always)]
fn relax_cells<W: Couplings>(
    n: usize,
    shift: usize,
    target: &mut [f32],
    b: &[f32],
    around: Around,
    inverse: &[f32],
    weights: W,
) {
    let target = &mut target[1..1 + n];
    let b = &b[1..1 + n];
    let inverse = &inverse[1..1 + n];
    let [left, right, above, below] = around.cells(n, shift);
    let weights = weights.cells(n);
    for j in 0..n {
        let around = weights.sum(j, left[j], right[j], above[j], below[j]);
        target[j] = inverse[j] * (b[j] + around);
    }
}

/// `out_j = b_j - (A x)_j` ([`RESIDUAL`]), `(A x)_j` ([`PRODUCT`], `b` ignored) or
/// `-(A x)_j` ([`NEGATED_PRODUCT`], `b` ignored) on the `n` cells of a colour row.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn residual_cells<W: Couplings, const MODE: u8>(
    n: usize,
    shift: usize,
    out: &mut [f32],
    b: &[f32],
    x: &[f32],
    around: Around,
    diagonal: &[f32],
    weights: W,
) {
    let out = &mut out[1..1 + n];
    let b = &b[1..1 + n];
    let x = &x[1..1 + n];
    let diagonal = &diagonal[1..1 + n];
    let [left, right, above, below] = around.cells(n, shift);
    let weights = weights.cells(n);
    for j in 0..n {
        let around = weights.sum(j, left[j], right[j], above[j], below[j]);
        let around = if diagonal[j] > 0.0 { around } else { 0.0 };
        let ax = diagonal[j] * x[j] - around;
        out[j] = match MODE {
            RESIDUAL => b[j] - ax,
            PRODUCT => ax,
            _ => -ax,
        };
    }
}

/// What [`residual_cells`] computes.
const RESIDUAL: u8 = 0;
const PRODUCT: u8 = 1;
const NEGATED_PRODUCT: u8 = 2;

/// Colour row `target` (`span` slots) of `x`, mutable, and three other rows of it, starting at
/// the slots `others`.
#[inline(always)]
fn split_rows(
    x: &mut [f32],
    target: usize,
    span: usize,
    others: [usize; 3],
) -> (&mut [f32], [&[f32]; 3]) {
    let (before, rest) = x.split_at_mut(target);
    let (row, after) = rest.split_at_mut(span);
    let (before, after) = (&*before, &*after);
    let pick = |start: usize| -> &[f32] {
        if start < target {
            &before[start..start + span]
        } else {
            &after[start - target - span..start - target]
        }
    };
    (row, others.map(pick))
}

/// The 5-point operator of one level.
#[derive(Default)]
pub(crate) struct Operator {
    pub layout: Layout,
    /// `d_p`, 0 where `p` is not an unknown (where the kernels keep every vector at 0).
    diagonal: Vec<f32>,
    /// `1 / d_p`, 0 where `p` is not an unknown: relaxation multiplies rather than divides.
    inverse: Vec<f32>,
    /// The east, west, south and north weight planes, one after the other; empty at the
    /// pixels, whose weights are all 1.
    weights: Vec<f32>,
    /// Every cell's stencil towards east and south, row by row: what coarsening reads.
    row_stencils: RowStencils,
}

/// The stencils of a level's cells towards east and south, each part in its own array, row by
/// row (`width` values a row), so that building them and coarsening them vectorise.
#[derive(Default)]
struct RowStencils {
    diagonal: Vec<f32>,
    east: Vec<f32>,
    south: Vec<f32>,
}

impl RowStencils {
    fn resize(&mut self, cells: usize) -> Result<(), DiffuseError> {
        try_refill(&mut self.diagonal, cells, 0.0)?;
        try_refill(&mut self.east, cells, 0.0)?;
        try_refill(&mut self.south, cells, 0.0)
    }

    /// Row `y` of a grid `width` cells wide: diagonal, east, south.
    fn row(&self, y: usize, width: usize) -> [&[f32]; 3] {
        let cells = y * width..(y + 1) * width;
        [
            &self.diagonal[cells.clone()],
            &self.east[cells.clone()],
            &self.south[cells],
        ]
    }
}

/// The conjugate gradients' update that [`Hierarchy::update_and_smooth`] applies on the way.
pub(crate) struct Update<'a, const N: usize> {
    pub alpha: [f32; N],
    pub p: &'a [f32],
    pub u: &'a mut [f32],
}

/// `row[start]`, `row[start + 2]`, ...
fn every_other(row: &[f32], start: usize) -> impl Iterator<Item = f32> + '_ {
    row[start..].iter().step_by(2).copied()
}

/// The stencil of one cell towards its east and south neighbours.
#[derive(Clone, Copy, Default)]
struct HalfStencil {
    diagonal: f32,
    east: f32,
    south: f32,
}

impl Operator {
    /// Sizes the planes for a `width` x `height` grid. Every cell is written by
    /// [`Operator::fill_planes`] and nothing else, so planes of the right size are kept as
    /// they are: their padding is still 0.
    fn resize(&mut self, width: usize, height: usize, weighted: bool) -> Result<(), DiffuseError> {
        let layout = Layout::new(width, height);
        if layout == self.layout && weighted != self.weights.is_empty() && !self.diagonal.is_empty()
        {
            return Ok(());
        }
        self.layout = layout;
        self.row_stencils.resize(width * height)?;
        let cells = self.layout.plane_len();
        try_refill(&mut self.diagonal, cells, 0.0)?;
        try_refill(&mut self.inverse, cells, 0.0)?;
        if weighted {
            try_refill(&mut self.weights, 4 * cells, 0.0)
        } else {
            self.weights = Vec::new();
            Ok(())
        }
    }

    /// Fills the planes from [`Operator::row_stencils`]: `d`, `1 / d` and, at a coarse level,
    /// the four weights (west and north being the east and south weights of the neighbours).
    fn fill_planes(&mut self) {
        let layout = self.layout;
        let (width, plane) = (layout.width, layout.plane_len());
        for yp in 1..=layout.height {
            let y = yp - 1;
            let [diagonals, easts, souths] = self.row_stencils.row(y, width);
            for colour in 0..2 {
                let (n, shift) = (layout.count(yp, colour), Layout::shift(yp, colour));
                let start = layout.plane_row(yp, colour) + 1;
                let cells = |row| every_other(row, shift);
                let slots = start..start + n;
                for ((d, inverse), diagonal) in self.diagonal[slots.clone()]
                    .iter_mut()
                    .zip(&mut self.inverse[slots.clone()])
                    .zip(cells(diagonals))
                {
                    *d = diagonal;
                    *inverse = if diagonal > 0.0 { 1.0 / diagonal } else { 0.0 };
                }
                if self.weights.is_empty() {
                    continue;
                }
                let [east, west, south, north] = [0, 1, 2, 3].map(|w| w * plane + start);
                for (weight, value) in self.weights[east..east + n].iter_mut().zip(cells(easts)) {
                    *weight = value;
                }
                for (weight, value) in self.weights[south..south + n].iter_mut().zip(cells(souths))
                {
                    *weight = value;
                }
                // West: the east weight of the cell to the left (none left of x = 0).
                let wests = &mut self.weights[west..west + n];
                if shift == 1 {
                    for (weight, value) in wests.iter_mut().zip(easts.iter().step_by(2)) {
                        *weight = *value;
                    }
                } else if let Some((first, rest)) = wests.split_first_mut() {
                    *first = 0.0;
                    for (weight, value) in rest.iter_mut().zip(easts[1..].iter().step_by(2)) {
                        *weight = *value;
                    }
                }
                // North: the south weight of the cell above (none above y = 0).
                let norths = &mut self.weights[north..north + n];
                if y > 0 {
                    let [_, _, above] = self.row_stencils.row(y - 1, width);
                    for (weight, value) in norths.iter_mut().zip(cells(above)) {
                        *weight = value;
                    }
                } else {
                    norths.fill(0.0);
                }
            }
        }
    }

    fn is_unknown(&self, x: usize, y: usize) -> bool {
        self.row_stencils.diagonal[y * self.layout.width + x] > 0.0
    }

    /// The stencil of cell `(x, y)` towards `(x + 1, y)` and `(x, y + 1)`; 0 outside the grid.
    fn half_stencil(&self, x: usize, y: usize) -> HalfStencil {
        let layout = &self.layout;
        if x >= layout.width || y >= layout.height {
            return HalfStencil::default();
        }
        let i = y * layout.width + x;
        let stencils = &self.row_stencils;
        HalfStencil {
            diagonal: stencils.diagonal[i],
            east: stencils.east[i],
            south: stencils.south[i],
        }
    }

    /// `x = 0` at the cells that are not unknowns (the fixed pixels of a warm start).
    pub fn keep_unknowns<const N: usize>(&self, x: &mut [f32]) {
        let span = self.layout.span;
        for (m, row) in x.chunks_exact_mut(span).enumerate() {
            // Vector row m is channel m % N of plane row m / N.
            let plane_row = m / N * span;
            let diagonal = &self.diagonal[plane_row..plane_row + span];
            for (value, &d) in row.iter_mut().zip(diagonal) {
                if d <= 0.0 {
                    *value = 0.0;
                }
            }
        }
    }

    /// The diagonal of colour row `(yp, colour)`.
    #[inline(always)]
    fn diagonal_row(&self, yp: usize, colour: usize) -> &[f32] {
        let start = self.layout.plane_row(yp, colour);
        &self.diagonal[start..start + self.layout.span]
    }

    /// The inverse diagonal of colour row `(yp, colour)`.
    #[inline(always)]
    fn inverse_row(&self, yp: usize, colour: usize) -> &[f32] {
        let start = self.layout.plane_row(yp, colour);
        &self.inverse[start..start + self.layout.span]
    }

    /// The stored weights of colour row `(yp, colour)`, `None` at the pixels.
    #[inline(always)]
    fn stored_weights(&self, yp: usize, colour: usize) -> Option<StoredWeights<'_>> {
        if self.weights.is_empty() {
            return None;
        }
        let start = self.layout.plane_row(yp, colour);
        let (span, plane) = (self.layout.span, self.layout.plane_len());
        Some(StoredWeights(std::array::from_fn(|w| {
            &self.weights[w * plane + start..w * plane + start + span]
        })))
    }

    /// The slots where the other colour's rows around colour row `(yp, colour)` of channel `k`
    /// start.
    #[inline(always)]
    fn around_rows(&self, channels: usize, yp: usize, colour: usize, k: usize) -> [usize; 3] {
        let other = 1 - colour;
        let layout = &self.layout;
        [
            layout.row(channels, yp - 1, other, k),
            layout.row(channels, yp, other, k),
            layout.row(channels, yp + 1, other, k),
        ]
    }

    /// Gauss-Seidel on the cells of colour `colour` of padded row `yp`, all channels:
    /// `x_p = (b_p + sum_q w_pq x_q) / d_p`.
    #[inline(always)]
    fn relax_row<const N: usize>(&self, x: &mut [f32], b: &[f32], yp: usize, colour: usize) {
        let layout = &self.layout;
        let (n, shift, span) = (layout.lanes(), Layout::shift(yp, colour), layout.span);
        let inverse = self.inverse_row(yp, colour);
        let weights = self.stored_weights(yp, colour);
        for k in 0..N {
            let start = layout.row(N, yp, colour, k);
            let (target, [above, same, below]) =
                split_rows(x, start, span, self.around_rows(N, yp, colour, k));
            let around = Around { above, same, below };
            let b = &b[start..start + span];
            match weights {
                None => relax_cells(n, shift, target, b, around, inverse, UnitWeights),
                Some(weights) => relax_cells(n, shift, target, b, around, inverse, weights),
            }
        }
    }

    /// The red half-sweep of padded row `yp` from `x = 0`: `x = b / d` at the red cells (the
    /// black cells are all overwritten by the black half-sweep that follows).
    #[inline(always)]
    fn relax_row_from_zero<const N: usize>(&self, x: &mut [f32], b: &[f32], yp: usize) {
        let n = self.layout.lanes();
        let inverse = &self.inverse_row(yp, 0)[1..1 + n];
        for k in 0..N {
            let start = self.layout.row(N, yp, 0, k) + 1;
            let (target, b) = (&mut x[start..start + n], &b[start..start + n]);
            for j in 0..n {
                target[j] = inverse[j] * b[j];
            }
        }
    }

    /// Channel `k` of colour row `(yp, colour)` of `b - A x` (`MODE`) or of `A x`, into
    /// `out` (`span` slots; the cells from slot 1 on are written, nothing else).
    #[inline(always)]
    fn residual_row<const N: usize, const MODE: u8>(
        &self,
        x: &[f32],
        b: &[f32],
        yp: usize,
        colour: usize,
        k: usize,
        out: &mut [f32],
    ) {
        let layout = &self.layout;
        let (n, shift, span) = (layout.lanes(), Layout::shift(yp, colour), layout.span);
        let diagonal = self.diagonal_row(yp, colour);
        let [above, same, below] = self
            .around_rows(N, yp, colour, k)
            .map(|start| &x[start..start + span]);
        let around = Around { above, same, below };
        let start = layout.row(N, yp, colour, k);
        let (x_row, b_row) = (&x[start..start + span], &b[start..start + span]);
        match self.stored_weights(yp, colour) {
            None => residual_cells::<_, MODE>(
                n,
                shift,
                out,
                b_row,
                x_row,
                around,
                diagonal,
                UnitWeights,
            ),
            Some(w) => residual_cells::<_, MODE>(n, shift, out, b_row, x_row, around, diagonal, w),
        }
    }

    /// `(A x)` at cell `(cx, cy)`, channel `k`, from the stencil: the reference of the tests.
    #[cfg(test)]
    fn apply_at<const N: usize>(&self, x: &[f32], cx: usize, cy: usize, k: usize) -> f32 {
        let layout = &self.layout;
        let value = |x_at: usize, y_at: usize| x[layout.index(N, x_at, y_at, k)];
        let centre = self.half_stencil(cx, cy);
        let mut sum = centre.diagonal * value(cx, cy);
        if cx + 1 < layout.width {
            sum -= centre.east * value(cx + 1, cy);
        }
        if cy + 1 < layout.height {
            sum -= centre.south * value(cx, cy + 1);
        }
        if cx > 0 {
            sum -= self.half_stencil(cx - 1, cy).east * value(cx - 1, cy);
        }
        if cy > 0 {
            sum -= self.half_stencil(cx, cy - 1).south * value(cx, cy - 1);
        }
        sum
    }

    /// `out = A x`.
    pub fn apply<const N: usize>(&self, x: &[f32], out: &mut [f32]) {
        wide(
            #[inline(always)]
            || self.apply_rows::<N, PRODUCT>(x, out),
        )
    }

    /// `out = -A x`.
    pub fn apply_negated<const N: usize>(&self, x: &[f32], out: &mut [f32]) {
        wide(
            #[inline(always)]
            || self.apply_rows::<N, NEGATED_PRODUCT>(x, out),
        )
    }

    #[inline(always)]
    fn apply_rows<const N: usize, const MODE: u8>(&self, x: &[f32], out: &mut [f32]) {
        let span = self.layout.span;
        for yp in 1..=self.layout.height {
            for colour in 0..2 {
                for k in 0..N {
                    let start = self.layout.row(N, yp, colour, k);
                    self.residual_row::<N, MODE>(
                        x,
                        x,
                        yp,
                        colour,
                        k,
                        &mut out[start..start + span],
                    );
                }
            }
        }
    }

    /// `r = b - A x`; returns the per-channel `||r||_2`.
    pub fn residual<const N: usize>(&self, x: &[f32], b: &[f32], r: &mut [f32]) -> [f64; N] {
        wide(
            #[inline(always)]
            || self.residual_rows::<N>(x, b, r),
        )
    }

    #[inline(always)]
    fn residual_rows<const N: usize>(&self, x: &[f32], b: &[f32], r: &mut [f32]) -> [f64; N] {
        let span = self.layout.span;
        let mut squares = [0.0f64; N];
        for yp in 1..=self.layout.height {
            for colour in 0..2 {
                for (k, square) in squares.iter_mut().enumerate() {
                    let start = self.layout.row(N, yp, colour, k);
                    let row = &mut r[start..start + span];
                    self.residual_row::<N, RESIDUAL>(x, b, yp, colour, k, row);
                    *square += f64::from(row_dot(row, row));
                }
            }
        }
        squares.map(f64::sqrt)
    }

    /// Pre-smoothing and restriction in one pass over the rows: `sweeps` red-black sweeps
    /// (from `x = 0` when `zero_start`), then `coarse_b = P^T (b - A x)`. With `update`, each
    /// row of `b` first gets the conjugate gradients' update ([`Operator::update_row`]), and
    /// the per-channel `b . b` after it is returned (0 without). `scratch` holds `N` rows of
    /// `span` slots.
    #[allow(clippy::too_many_arguments)]
    fn smooth_and_restrict<const N: usize>(
        &self,
        b: &mut [f32],
        x: &mut [f32],
        zero_start: bool,
        sweeps: usize,
        scratch: &mut [f32],
        coarse: &Layout,
        coarse_b: &mut [f32],
        update: Option<Update<N>>,
    ) -> [f64; N] {
        wide(
            #[inline(always)]
            || {
                self.smooth_and_restrict_rows::<N>(
                    b, x, zero_start, sweeps, scratch, coarse, coarse_b, update,
                )
            },
        )
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn smooth_and_restrict_rows<const N: usize>(
        &self,
        b: &mut [f32],
        x: &mut [f32],
        zero_start: bool,
        sweeps: usize,
        scratch: &mut [f32],
        coarse: &Layout,
        coarse_b: &mut [f32],
        mut update: Option<Update<N>>,
    ) -> [f64; N] {
        let h = self.layout.height;
        let span = self.layout.span;
        let (scratch, product) = scratch.split_at_mut(span);
        let mut squares = [0.0f64; N];
        let row = |i: usize, offset: usize| i.checked_sub(offset).filter(|y| (1..=h).contains(y));
        for i in 1..=h + 2 * sweeps {
            if let (Some(update), true) = (update.as_mut(), i <= h) {
                self.update_row::<N>(i, update, b, &mut product[..span], &mut squares);
            }
            let b = &*b;
            // Sweep s relaxes red row i - 2 s, then black row i - 2 s - 1: each reads rows
            // that the sweep before has finished, and that this one has not reached.
            for sweep in 0..sweeps {
                if let Some(yp) = row(i, 2 * sweep) {
                    if zero_start && sweep == 0 {
                        self.relax_row_from_zero::<N>(x, b, yp);
                    } else {
                        self.relax_row::<N>(x, b, yp, 0);
                    }
                }
                if let Some(yp) = row(i, 2 * sweep + 1) {
                    self.relax_row::<N>(x, b, yp, 1);
                }
            }
            if let Some(yp) = row(i, 2 * sweeps) {
                // Row yp is final: its neighbours' rows were relaxed in this step or before.
                // The black residual is 0 after the sweep; the red one is restricted.
                let cells = coarse.width;
                for k in 0..N {
                    // 0 past the cells (see `Layout::lanes`).
                    self.residual_row::<N, RESIDUAL>(x, b, yp, 0, k, scratch);
                    restrict_row::<N>(coarse, coarse_b, &scratch[1..1 + cells], yp, k);
                }
            }
        }
        squares
    }

    /// Interpolation and post-smoothing in one pass over the rows: `x += s P coarse_x` on the
    /// unknowns, then a black and a red half-sweep. Returns the per-channel `b . x` of the
    /// result. `scratch` holds `N` rows of `span` slots.
    fn correct_and_smooth<const N: usize>(
        &self,
        b: &[f32],
        x: &mut [f32],
        sweeps: usize,
        scratch: &mut [f32],
        coarse: &Layout,
        coarse_x: &[f32],
    ) -> [f64; N] {
        wide(
            #[inline(always)]
            || self.correct_and_smooth_rows::<N>(b, x, sweeps, scratch, coarse, coarse_x),
        )
    }

    #[inline(always)]
    fn correct_and_smooth_rows<const N: usize>(
        &self,
        b: &[f32],
        x: &mut [f32],
        sweeps: usize,
        scratch: &mut [f32],
        coarse: &Layout,
        coarse_x: &[f32],
    ) -> [f64; N] {
        let h = self.layout.height;
        let span = self.layout.span;
        let row = |i: usize, offset: usize| i.checked_sub(offset).filter(|y| (1..=h).contains(y));
        let mut dot = [0.0f64; N];
        for i in 1..=h + 2 * sweeps {
            if i <= h {
                self.add_correction::<N>(x, i, COARSE_CORRECTION_SCALE, scratch, coarse, coarse_x);
            }
            // Sweep s relaxes black row i - 2 s - 1, then red row i - 2 s - 2.
            for sweep in 0..sweeps {
                if let Some(yp) = row(i, 2 * sweep + 1) {
                    self.relax_row::<N>(x, b, yp, 1);
                }
                if let Some(yp) = row(i, 2 * sweep + 2) {
                    self.relax_row::<N>(x, b, yp, 0);
                }
            }
            if let Some(yp) = row(i, 2 * sweeps) {
                let start = self.layout.grid_row(N, yp);
                let end = start + 2 * N * span;
                for (m, (b_row, x_row)) in b[start..end]
                    .chunks_exact(span)
                    .zip(x[start..end].chunks_exact(span))
                    .enumerate()
                {
                    dot[m % N] += f64::from(row_dot(b_row, x_row));
                }
            }
        }
        dot
    }

    /// `x += s P coarse_x` on the unknowns of padded row `yp`. `scratch` holds `N` rows of
    /// `span` slots; the coarse row is put in x order there at the first fine row of a block,
    /// and reused at the second, so the rows must come in order.
    #[inline(always)]
    fn add_correction<const N: usize>(
        &self,
        x: &mut [f32],
        yp: usize,
        scale: f32,
        scratch: &mut [f32],
        coarse: &Layout,
        coarse_x: &[f32],
    ) {
        let span = self.layout.span;
        if (yp - 1).is_multiple_of(2) {
            let coarse_yp = (yp - 1) / 2 + 1;
            for (k, out) in scratch.chunks_exact_mut(span).take(N).enumerate() {
                coarse_row_in_order::<N>(coarse, coarse_x, coarse_yp, k, out);
            }
        }
        for (k, in_order) in scratch.chunks_exact(span).take(N).enumerate() {
            for colour in 0..2 {
                let n = self.layout.lanes();
                let diagonal = &self.diagonal_row(yp, colour)[1..1 + n];
                let start = self.layout.row(N, yp, colour, k) + 1;
                let target = &mut x[start..start + n];
                let corrections = &in_order[..n];
                for j in 0..n {
                    let correction = if diagonal[j] > 0.0 {
                        scale * corrections[j]
                    } else {
                        0.0
                    };
                    target[j] += correction;
                }
            }
        }
    }

    /// `p = z + beta p` (`p = z` without `beta`); returns the per-channel `p . A p`. One
    /// pass: row i of `p` is updated, then row i - 1 of `A p` computed (into `scratch`, a row
    /// of `span` slots) for the product; `A p` is not kept, [`Hierarchy::update_and_smooth`]
    /// computes it again rather than read it from memory.
    pub fn update_direction<const N: usize>(
        &self,
        z: &[f32],
        beta: Option<[f32; N]>,
        p: &mut [f32],
        scratch: &mut [f32],
    ) -> [f64; N] {
        wide(
            #[inline(always)]
            || self.update_direction_rows::<N>(z, beta, p, scratch),
        )
    }

    #[inline(always)]
    fn update_direction_rows<const N: usize>(
        &self,
        z: &[f32],
        beta: Option<[f32; N]>,
        p: &mut [f32],
        scratch: &mut [f32],
    ) -> [f64; N] {
        let h = self.layout.height;
        let span = self.layout.span;
        let row_len = 2 * N * span;
        let product = &mut scratch[..span];
        let mut dot = [0.0f64; N];
        for i in 1..=h + 1 {
            if i <= h {
                let start = self.layout.grid_row(N, i);
                let (z_rows, p_rows) = (&z[start..start + row_len], &mut p[start..start + row_len]);
                match beta {
                    Some(beta) => {
                        for (m, (p_row, z_row)) in p_rows
                            .chunks_exact_mut(span)
                            .zip(z_rows.chunks_exact(span))
                            .enumerate()
                        {
                            let beta = beta[m % N];
                            for (pc, &zc) in p_row.iter_mut().zip(z_row) {
                                *pc = zc + beta * *pc;
                            }
                        }
                    }
                    None => p_rows.copy_from_slice(z_rows),
                }
            }
            if i >= 2 {
                let yp = i - 1;
                for colour in 0..2 {
                    for (k, dot) in dot.iter_mut().enumerate() {
                        let start = self.layout.row(N, yp, colour, k);
                        self.residual_row::<N, PRODUCT>(p, p, yp, colour, k, product);
                        let cells = 1..1 + self.layout.lanes();
                        let p_row = &p[start..start + span];
                        *dot += f64::from(row_dot(&p_row[cells.clone()], &product[cells]));
                    }
                }
            }
        }
        dot
    }

    /// The conjugate gradients' update of padded row `yp`: `u += alpha p`, `r -= alpha A p`
    /// (`A p` computed into `product`, a row of `span` slots); adds the row's `r . r` to
    /// `squares`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn update_row<const N: usize>(
        &self,
        yp: usize,
        update: &mut Update<N>,
        r: &mut [f32],
        product: &mut [f32],
        squares: &mut [f64; N],
    ) {
        for colour in 0..2 {
            let n = self.layout.lanes();
            for (k, square) in squares.iter_mut().enumerate() {
                let alpha = update.alpha[k];
                let start = self.layout.row(N, yp, colour, k);
                self.residual_row::<N, PRODUCT>(update.p, update.p, yp, colour, k, product);
                let cells = start + 1..start + 1 + n;
                let r_row = &mut r[cells.clone()];
                for (ri, &qi) in r_row.iter_mut().zip(&product[1..1 + n]) {
                    *ri -= alpha * qi;
                }
                *square += f64::from(row_dot(r_row, r_row));
                for (ui, &pi) in update.u[cells.clone()].iter_mut().zip(&update.p[cells]) {
                    *ui += alpha * pi;
                }
            }
        }
    }
}

/// Adds channel `k` of the restriction of padded fine row `fine_yp` to `coarse_b`: `values` in
/// x order (coarse cell `cx` at `cx`, one value per cell of the coarse row), the fine row's
/// contribution to the blocks; the first fine row of a block sets them, the second adds.
#[inline(always)]
fn restrict_row<const N: usize>(
    coarse: &Layout,
    coarse_b: &mut [f32],
    values: &[f32],
    fine_yp: usize,
    k: usize,
) {
    let coarse_yp = (fine_yp - 1) / 2 + 1;
    let first_of_block = (fine_yp - 1).is_multiple_of(2);
    let width = coarse.width;
    let values = &values[..width];
    // Even x belongs to the colour row with shift 0, odd x to the other.
    let even_colour = Layout::shift(coarse_yp, 0);
    let (red, black) = (
        coarse.row(N, coarse_yp, 0, k) + 1,
        coarse.row(N, coarse_yp, 1, k) + 1,
    );
    let (red_row, black_row) = coarse_b.split_at_mut(black);
    let (red_row, black_row) = (&mut red_row[red..], &mut black_row[..width / 2 + 1]);
    let (even, odd) = if even_colour == 0 {
        (red_row, black_row)
    } else {
        (black_row, red_row)
    };
    let pairs = values.chunks_exact(2);
    let last = pairs.remainder().first().copied();
    let targets = even.iter_mut().zip(odd.iter_mut());
    if first_of_block {
        for (pair, (e, o)) in pairs.zip(targets) {
            *e = pair[0];
            *o = pair[1];
        }
        if let Some(value) = last {
            even[width / 2] = value;
        }
    } else {
        for (pair, (e, o)) in pairs.zip(targets) {
            *e += pair[0];
            *o += pair[1];
        }
        if let Some(value) = last {
            even[width / 2] += value;
        }
    }
}

/// Channel `k` of coarse row `coarse_yp` of `coarse_x` in x order into `out` (`coarse.width`
/// values): the two colour rows interleaved.
#[inline(always)]
fn coarse_row_in_order<const N: usize>(
    coarse: &Layout,
    coarse_x: &[f32],
    coarse_yp: usize,
    k: usize,
    out: &mut [f32],
) {
    let width = coarse.width;
    let out = &mut out[..width];
    let row = |colour: usize| {
        let start = coarse.row(N, coarse_yp, colour, k) + 1;
        &coarse_x[start..start + coarse.count(coarse_yp, colour)]
    };
    let (even, odd) = if Layout::shift(coarse_yp, 0) == 0 {
        (row(0), row(1))
    } else {
        (row(1), row(0))
    };
    let mut pairs = out.chunks_exact_mut(2);
    for (pair, (&e, &o)) in (&mut pairs).zip(even.iter().zip(odd)) {
        pair[0] = e;
        pair[1] = o;
    }
    if let Some(last) = pairs.into_remainder().first_mut() {
        *last = even[width / 2];
    }
}

/// A coarse level: its operator and vectors.
#[derive(Default)]
pub(crate) struct Level {
    pub op: Operator,
    x: Vec<f32>,
    b: Vec<f32>,
    /// `N + 1` rows of `span` slots, for the transfers and the products.
    scratch: Vec<f32>,
}

/// The finest level (the pixels) and the coarse levels, and the factor of the coarsest one.
#[derive(Default)]
pub(crate) struct Hierarchy {
    pub fine: Operator,
    levels: Vec<Level>,
    coarsest: CoarsestFactor,
    /// `N + 1` rows of the finest level's `span` slots, for the transfers and the products.
    fine_scratch: Vec<f32>,
}

/// The direct solve of the coarsest level.
#[derive(Default)]
struct CoarsestFactor {
    /// The unknowns `(x, y)` of the coarsest level.
    cells: Vec<(usize, usize)>,
    /// Lower Cholesky factor of the coarsest operator on those unknowns.
    factor: Vec<f64>,
    rhs: Vec<[f64; 4]>,
}

impl Hierarchy {
    /// The number of levels, the finest included.
    pub fn depth(&self) -> usize {
        1 + self.levels.len()
    }

    /// Builds all levels for a `width` x `height` grid of `channels` channels whose pixel
    /// `(x, y)` is fixed where `fixed[y * width + x]`, the others being the unknowns. Reuses
    /// the buffers it has.
    pub fn build(
        &mut self,
        width: usize,
        height: usize,
        channels: usize,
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
            level.op.resize(w, h, true)?;
            let len = level.op.layout.len(channels);
            if level.x.len() != len {
                try_refill(&mut level.x, len, 0.0)?;
                try_refill(&mut level.b, len, 0.0)?;
            }
            try_refill(
                &mut level.scratch,
                (channels + 1) * level.op.layout.span,
                0.0,
            )?;
        }

        let fine = &mut self.fine;
        fine.resize(width, height, false)?;
        try_refill(
            &mut self.fine_scratch,
            (channels + 1) * fine.layout.span,
            0.0,
        )?;
        // Row by row, each part in a loop of its own that vectorises: a free pixel's diagonal
        // counts its neighbours inside the grid; a weight is 1 between two free pixels.
        let free = |is_fixed: &bool| if *is_fixed { 0.0 } else { 1.0 };
        let stencils = &mut fine.row_stencils;
        for y in 0..height {
            let cells = y * width..(y + 1) * width;
            let row = &fixed[cells.clone()];
            let vertical = f32::from(u8::from(y > 0) + u8::from(y + 1 < height));
            let diagonals = &mut stencils.diagonal[cells.clone()];
            for (d, is_fixed) in diagonals.iter_mut().zip(row) {
                *d = free(is_fixed) * (vertical + 2.0);
            }
            // The ends have one horizontal neighbour fewer (a single column none).
            diagonals[0] -= free(&row[0]);
            diagonals[width - 1] -= free(&row[width - 1]);
            let easts = &mut stencils.east[cells.clone()];
            for (e, pair) in easts.iter_mut().zip(row.windows(2)) {
                *e = free(&pair[0]) * free(&pair[1]);
            }
            easts[width - 1] = 0.0;
            let souths = &mut stencils.south[cells];
            if y + 1 < height {
                let below = &fixed[(y + 1) * width..(y + 2) * width];
                for ((s, is_fixed), below) in souths.iter_mut().zip(row).zip(below) {
                    *s = free(is_fixed) * free(below);
                }
            } else {
                souths.fill(0.0);
            }
        }
        fine.fill_planes();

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

    /// `z = B r` on the pixels, `B` the symmetric positive definite cycle from a zero start;
    /// returns the per-channel `r . z`.
    pub fn precondition<const N: usize>(&mut self, r: &mut [f32], z: &mut [f32]) -> [f64; N] {
        self.start_cycle::<N>(r, z, None);
        self.finish_cycle::<N>(r, z)
    }

    /// The conjugate gradients' update `u += alpha p`, `r -= alpha A p`, and the first half of
    /// the cycle `z = B r` on the new `r`, in one pass; returns the per-channel `r . r` after
    /// the update. If `r` is not yet small enough, [`Hierarchy::finish_cycle`] completes `z`.
    pub fn update_and_smooth<const N: usize>(
        &mut self,
        alpha: [f32; N],
        p: &[f32],
        u: &mut [f32],
        r: &mut [f32],
        z: &mut [f32],
    ) -> [f64; N] {
        self.start_cycle::<N>(r, z, Some(Update { alpha, p, u }))
    }

    /// The fine level's smoothing and restriction (after `update`, if any).
    fn start_cycle<const N: usize>(
        &mut self,
        r: &mut [f32],
        z: &mut [f32],
        update: Option<Update<N>>,
    ) -> [f64; N] {
        let fine = &self.fine;
        let scratch = &mut self.fine_scratch;
        match self.levels.first_mut() {
            Some(next) => fine.smooth_and_restrict::<N>(
                r,
                z,
                true,
                FINE_SWEEPS,
                scratch,
                &next.op.layout,
                &mut next.b,
                update,
            ),
            None => {
                // No coarse level: the cycle is the exact solve, all in `finish_cycle`.
                let mut squares = [0.0; N];
                if let Some(mut update) = update {
                    let span = fine.layout.span;
                    for yp in 1..=fine.layout.height {
                        fine.update_row::<N>(
                            yp,
                            &mut update,
                            r,
                            &mut scratch[..span],
                            &mut squares,
                        );
                    }
                }
                squares
            }
        }
    }

    /// The rest of the cycle after [`Hierarchy::start_cycle`]: the coarse correction and the
    /// post-smoothing; returns the per-channel `r . z`.
    pub fn finish_cycle<const N: usize>(&mut self, r: &[f32], z: &mut [f32]) -> [f64; N] {
        let mut coarsest = CoarsestSolve {
            cells: &self.coarsest.cells,
            factor: &self.coarsest.factor,
            rhs: &mut self.coarsest.rhs,
        };
        let fine = &self.fine;
        let Some((next, rest)) = self.levels.split_first_mut() else {
            coarsest.solve::<N>(fine, r, z);
            return channel_dots::<N>(fine.layout.span, r, z);
        };
        let scratch = &mut self.fine_scratch;
        visit_coarser::<N>(next, rest, &mut coarsest);
        fine.correct_and_smooth::<N>(r, z, FINE_SWEEPS, scratch, &next.op.layout, &next.x)
    }

    /// Nested iteration, the start of a solve: `u += P x_1` at the unknowns, `x_1` an
    /// approximate solution of `A_1 x_1 = P^T r` on the first coarse level, the Galerkin problem
    /// of the residual `r = b - A u` (nothing when there is no coarse level). `x_1` comes from
    /// full multigrid: the right-hand side restricted to every level, the coarsest solved
    /// exactly, then level by level upwards the solution interpolated and improved by cycles
    /// ([`NESTED_CYCLES`] on the first coarse level, one below).
    ///
    /// `P x_1` is close to the energy projection of the error onto the piecewise-constant
    /// functions, so what is left is mostly the jumps between blocks, which the first smoothing
    /// removes.
    pub fn add_coarse_solution<const N: usize>(&mut self, r: &[f32], u: &mut [f32]) {
        let fine = &self.fine;
        let Some(first) = self.levels.first_mut() else {
            return;
        };
        let first_layout = first.op.layout;
        restrict_all::<N>(
            &fine.layout,
            r,
            &first_layout,
            &mut first.b,
            &mut self.fine_scratch,
        );
        // The right-hand side on every coarser level.
        for depth in 1..self.levels.len() {
            let (finer, coarser) = self.levels.split_at_mut(depth);
            let (finer, coarser) = (&mut finer[depth - 1], &mut coarser[0]);
            let layout = coarser.op.layout;
            restrict_all::<N>(
                &finer.op.layout,
                &finer.b,
                &layout,
                &mut coarser.b,
                &mut finer.scratch,
            );
        }
        let mut coarsest = CoarsestSolve {
            cells: &self.coarsest.cells,
            factor: &self.coarsest.factor,
            rhs: &mut self.coarsest.rhs,
        };
        // Full multigrid: the coarsest level exactly, then up, level by level: interpolate, cycle.
        let last = self.levels.len() - 1;
        {
            let level = &mut self.levels[last];
            coarsest.solve::<N>(&level.op, &level.b, &mut level.x);
        }
        for index in (0..last).rev() {
            let (upper, lower) = self.levels.split_at_mut(index + 1);
            let (level, below) = (&mut upper[index], &lower[0]);
            level.x.fill(0.0);
            for yp in 1..=level.op.layout.height {
                level.op.add_correction::<N>(
                    &mut level.x,
                    yp,
                    1.0,
                    &mut level.scratch,
                    &below.op.layout,
                    &below.x,
                );
            }
            let cycles = if index == 0 { NESTED_CYCLES } else { 1 };
            for _ in 0..cycles {
                cycle::<N>(level, lower, &mut coarsest, false);
            }
        }
        let first = &self.levels[0];
        for yp in 1..=fine.layout.height {
            fine.add_correction::<N>(u, yp, 1.0, &mut self.fine_scratch, &first_layout, &first.x);
        }
    }
}

/// `coarse_b = P^T r`: the sums of `r` over the blocks.
fn restrict_all<const N: usize>(
    fine: &Layout,
    r: &[f32],
    coarse: &Layout,
    coarse_b: &mut [f32],
    scratch: &mut [f32],
) {
    for yp in 1..=fine.height {
        for k in 0..N {
            // Both colours of the fine row, in block order: slot j of each is block j.
            let sums = &mut scratch[..coarse.width];
            sums.fill(0.0);
            for colour in 0..2 {
                let n = fine.count(yp, colour);
                let start = fine.row(N, yp, colour, k) + 1;
                for (sum, &value) in sums.iter_mut().zip(&r[start..start + n]) {
                    *sum += value;
                }
            }
            restrict_row::<N>(coarse, coarse_b, sums, yp, k);
        }
    }
}

impl CoarsestFactor {
    fn build(&mut self, op: &Operator) -> Result<(), DiffuseError> {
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
        try_refill(&mut self.rhs, n, [0.0; 4])?;
        Ok(())
    }
}

struct CoarsestSolve<'a> {
    cells: &'a [(usize, usize)],
    factor: &'a [f64],
    rhs: &'a mut [[f64; 4]],
}

impl CoarsestSolve<'_> {
    /// `x = A^-1 b` (at most 4 channels).
    fn solve<const N: usize>(&mut self, op: &Operator, b: &[f32], x: &mut [f32]) {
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

/// Solves for `level.x` from `level.b` (already restricted): [`COARSE_VISITS`] cycles from
/// zero, or exactly when `level` is the coarsest.
fn visit_coarser<const N: usize>(
    level: &mut Level,
    coarser: &mut [Level],
    coarsest: &mut CoarsestSolve,
) {
    if coarser.is_empty() {
        coarsest.solve::<N>(&level.op, &level.b, &mut level.x);
        return;
    }
    for visit in 0..COARSE_VISITS {
        cycle::<N>(level, coarser, coarsest, visit == 0);
    }
}

/// One cycle on a coarse level: smoothing and restriction, the coarser level's correction,
/// interpolation and smoothing. Improves `level.x` (taken as 0 with `zero_start`).
fn cycle<const N: usize>(
    level: &mut Level,
    coarser: &mut [Level],
    coarsest: &mut CoarsestSolve,
    zero_start: bool,
) {
    let (next, rest) = coarser.split_first_mut().expect("a coarser level");
    let Level { op, x, b, scratch } = level;
    let (layout, sweeps) = (&next.op.layout, COARSE_SWEEPS);
    op.smooth_and_restrict::<N>(b, x, zero_start, sweeps, scratch, layout, &mut next.b, None);
    visit_coarser::<N>(next, rest, coarsest);
    op.correct_and_smooth::<N>(b, x, sweeps, scratch, &next.op.layout, &next.x);
}

/// The Galerkin operator `P^T A P` of `fine` on the 2 x 2 blocks (see the module documentation).
fn coarsen(fine: &Operator, coarse: &mut Operator) {
    let (fine_width, fine_height) = (fine.layout.width, fine.layout.height);
    let width = coarse.layout.width;
    // A missing row of children (odd height) has the zero stencil.
    let zeros = vec![0.0; fine_width];
    for cy in 0..coarse.layout.height {
        let [d0, e0, s0] = fine.row_stencils.row(2 * cy, fine_width);
        let [d1, e1, s1] = if 2 * cy + 1 < fine_height {
            fine.row_stencils.row(2 * cy + 1, fine_width)
        } else {
            [&zeros[..], &zeros[..], &zeros[..]]
        };
        let cells = cy * width..(cy + 1) * width;
        let stencils = &mut coarse.row_stencils;
        let (diagonals, easts, souths) = (
            &mut stencils.diagonal[cells.clone()],
            &mut stencils.east[cells.clone()],
            &mut stencils.south[cells],
        );
        // Children (x, y) = (2 cx + i, 2 cy + j) as cij; a missing column (odd width) is 0.
        let child = |row: &[f32], x: usize| row.get(x).copied().unwrap_or(0.0);
        for cx in 0..width {
            let (x, x1) = (2 * cx, 2 * cx + 1);
            let diagonal_sum = d0[x] + child(d0, x1) + d1[x] + child(d1, x1);
            // The block's inner edges: c00-c10, c01-c11, c00-c01, c10-c11.
            let inner = e0[x] + e1[x] + s0[x] + child(s0, x1);
            diagonals[cx] = diagonal_sum - 2.0 * inner;
            easts[cx] = child(e0, x1) + child(e1, x1);
            souths[cx] = s1[x] + child(s1, x1);
        }
    }
    coarse.fill_planes();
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

    /// A hierarchy for a `width` x `height` grid of `N` channels with about a third of the
    /// pixels fixed, the first always.
    fn hierarchy<const N: usize>(width: usize, height: usize, seed: u64) -> Hierarchy {
        let mut rng = Lcg(seed);
        let mut fixed: Vec<bool> = (0..width * height).map(|_| rng.unit() < 0.3).collect();
        // At least one, so that the problem is nonsingular even on a tiny grid.
        fixed[0] = true;
        let mut hierarchy = Hierarchy::default();
        hierarchy.build(width, height, N, &fixed).unwrap();
        hierarchy
    }

    /// Random values at the unknowns of `op`, 0 elsewhere (the solver's invariant).
    fn random_vector<const N: usize>(op: &Operator, rng: &mut Lcg) -> Vec<f32> {
        let layout = op.layout;
        let mut x = vec![0.0; layout.len(N)];
        for y in 0..layout.height {
            for column in 0..layout.width {
                if op.is_unknown(column, y) {
                    for k in 0..N {
                        x[layout.index(N, column, y, k)] = rng.unit() - 0.5;
                    }
                }
            }
        }
        x
    }

    fn assert_close(a: f32, b: f32, what: &str) {
        assert!((a - b).abs() < 1e-5, "{what}: {a} against {b}");
    }

    #[test]
    fn the_layout_gives_every_cell_its_own_slot_and_leaves_padding_between() {
        for (width, height) in [(1, 1), (2, 3), (7, 4), (8, 5)] {
            let layout = Layout::new(width, height);
            let mut seen = vec![false; layout.len(3)];
            for y in 0..height {
                for x in 0..width {
                    let (yp, colour) = (y + 1, (x + y) & 1);
                    let j = x / 2;
                    assert_eq!(2 * j + Layout::shift(yp, colour), x);
                    assert!(j < layout.count(yp, colour));
                    for k in 0..3 {
                        let slot = layout.index(3, x, y, k);
                        assert!(!seen[slot], "({x}, {y}) channel {k} shares a slot");
                        seen[slot] = true;
                        // Never the first or the last slot of a colour row.
                        let column = slot % layout.span;
                        assert!(column >= 1 && column + 1 < layout.span);
                    }
                }
            }
            let cells: usize = (1..=height)
                .map(|yp| layout.count(yp, 0) + layout.count(yp, 1))
                .sum();
            assert_eq!(cells, width * height);
        }
    }

    #[test]
    fn the_row_kernels_apply_the_exact_stencils() {
        for (width, height) in [(13, 9), (12, 10), (1, 7), (6, 1)] {
            let hierarchy = hierarchy::<3>(width, height, 1);
            let mut rng = Lcg(2);
            let mut operators = vec![&hierarchy.fine];
            operators.extend(hierarchy.levels.iter().map(|level| &level.op));
            for op in operators {
                let layout = op.layout;
                let x = random_vector::<3>(op, &mut rng);
                let mut out = vec![0.0; layout.len(3)];
                op.apply::<3>(&x, &mut out);
                for y in 0..layout.height {
                    for column in 0..layout.width {
                        for k in 0..3 {
                            assert_close(
                                out[layout.index(3, column, y, k)],
                                op.apply_at::<3>(&x, column, y, k),
                                &format!("{width}x{height}, cell ({column}, {y}) channel {k}"),
                            );
                        }
                    }
                }
                // A x stays 0 off the cells (padding and unused slots).
                let mut on_cells = vec![false; out.len()];
                for y in 0..layout.height {
                    for column in 0..layout.width {
                        for k in 0..3 {
                            on_cells[layout.index(3, column, y, k)] = true;
                        }
                    }
                }
                for (slot, (&value, &cell)) in out.iter().zip(&on_cells).enumerate() {
                    assert!(
                        cell || value == 0.0,
                        "slot {slot} off the cells holds {value}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_coarse_operator_is_the_galerkin_product() {
        // A_c x_c = P^T A P x_c, P the piecewise-constant interpolation onto the unknowns.
        let hierarchy = hierarchy::<4>(11, 14, 3);
        let mut rng = Lcg(4);
        let (fine, coarse) = (&hierarchy.fine, &hierarchy.levels[0].op);
        let (fl, cl) = (fine.layout, coarse.layout);
        let xc = random_vector::<4>(coarse, &mut rng);
        let mut x = vec![0.0; fl.len(4)];
        for y in 0..fl.height {
            for column in 0..fl.width {
                if fine.is_unknown(column, y) {
                    for k in 0..4 {
                        x[fl.index(4, column, y, k)] = xc[cl.index(4, column / 2, y / 2, k)];
                    }
                }
            }
        }
        let mut ax = vec![0.0; fl.len(4)];
        fine.apply::<4>(&x, &mut ax);
        let mut restricted = vec![0.0f32; cl.len(4)];
        for y in 0..fl.height {
            for column in 0..fl.width {
                for k in 0..4 {
                    restricted[cl.index(4, column / 2, y / 2, k)] += ax[fl.index(4, column, y, k)];
                }
            }
        }
        let mut axc = vec![0.0; cl.len(4)];
        coarse.apply::<4>(&xc, &mut axc);
        for y in 0..cl.height {
            for column in 0..cl.width {
                for k in 0..4 {
                    let q = cl.index(4, column, y, k);
                    assert_close(axc[q], restricted[q], &format!("cell ({column}, {y})"));
                }
            }
        }
    }

    #[test]
    fn the_nested_iteration_leaves_a_residual_orthogonal_to_the_coarse_space() {
        // 12 x 10 pixels coarsen once, to 6 x 5 cells, solved exactly: then P^T (b - A u) = 0
        // after u = P A_1^-1 P^T b (Galerkin orthogonality).
        let mut hierarchy = hierarchy::<3>(12, 10, 7);
        assert_eq!(hierarchy.depth(), 2);
        let mut rng = Lcg(8);
        let b = random_vector::<3>(&hierarchy.fine, &mut rng);
        let mut u = vec![0.0; hierarchy.fine.layout.len(3)];
        hierarchy.add_coarse_solution::<3>(&b, &mut u);
        let (fine, coarse) = (&hierarchy.fine, &hierarchy.levels[0].op);
        let (fl, cl) = (fine.layout, coarse.layout);
        let mut r = vec![0.0; fl.len(3)];
        fine.residual::<3>(&u, &b, &mut r);
        let mut restricted = vec![0.0f32; cl.len(3)];
        let mut restricted_b = vec![0.0f32; cl.len(3)];
        for y in 0..fl.height {
            for column in 0..fl.width {
                for k in 0..3 {
                    let (p, q) = (fl.index(3, column, y, k), cl.index(3, column / 2, y / 2, k));
                    restricted[q] += r[p];
                    restricted_b[q] += b[p];
                }
            }
        }
        let size = |v: &[f32]| v.iter().fold(0.0f32, |m, &x| m.max(x.abs()));
        assert!(size(&restricted_b) > 0.1);
        assert!(size(&restricted) < 1e-5, "{}", size(&restricted));
        assert!(u.iter().any(|&v| v != 0.0));
        // The correction leaves the fixed pixels at 0.
        for y in 0..fl.height {
            for column in 0..fl.width {
                if !fine.is_unknown(column, y) {
                    assert_eq!(u[fl.index(3, column, y, 0)], 0.0);
                }
            }
        }
    }

    #[test]
    fn a_red_black_sweep_leaves_no_residual_at_the_black_cells() {
        // What lets the restriction compute the residual at the red cells only.
        let hierarchy = hierarchy::<3>(12, 10, 5);
        let mut rng = Lcg(6);
        let fine = &hierarchy.fine;
        let layout = fine.layout;
        let b = random_vector::<3>(fine, &mut rng);
        let mut x = vec![0.0; layout.len(3)];
        for yp in 1..=layout.height {
            fine.relax_row_from_zero::<3>(&mut x, &b, yp);
        }
        for yp in 1..=layout.height {
            fine.relax_row::<3>(&mut x, &b, yp, 1);
        }
        let mut r = vec![0.0; layout.len(3)];
        fine.residual::<3>(&x, &b, &mut r);
        let mut red_residual = 0.0f32;
        for y in 0..layout.height {
            for column in 0..layout.width {
                let value = r[layout.index(3, column, y, 0)].abs();
                if (column + y) & 1 == 1 {
                    assert!(value < 1e-5, "black ({column}, {y}): {value}");
                } else {
                    red_residual = red_residual.max(value);
                }
            }
        }
        assert!(red_residual > 1e-3, "the red residual is {red_residual}");
    }

    #[test]
    fn a_preconditioner_cycle_is_symmetric() {
        // (B b1) . b2 == b1 . (B b2): what the conjugate gradients need of it.
        let mut hierarchy = hierarchy::<3>(37, 29, 9);
        assert!(hierarchy.depth() >= 3);
        let mut rng = Lcg(10);
        let mut b1 = random_vector::<3>(&hierarchy.fine, &mut rng);
        let mut b2 = random_vector::<3>(&hierarchy.fine, &mut rng);
        let len = hierarchy.fine.layout.len(3);
        let (mut z1, mut z2) = (vec![0.0; len], vec![0.0; len]);
        hierarchy.precondition::<3>(&mut b1, &mut z1);
        hierarchy.precondition::<3>(&mut b2, &mut z2);
        let span = hierarchy.fine.layout.span;
        let (a, b) = (
            channel_dots::<3>(span, &z1, &b2),
            channel_dots::<3>(span, &b1, &z2),
        );
        for k in 0..3 {
            assert!(
                (a[k] - b[k]).abs() < 1e-4 * a[k].abs().max(1.0),
                "channel {k}: {} against {}",
                a[k],
                b[k]
            );
        }
    }
}
