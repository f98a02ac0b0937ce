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
//! plain sum of the four neighbours, masked at the fixed pixels. Nor does it store `1 / d`: an
//! unknown pixel's `d` is the count of its neighbours inside the grid, the same along a row but
//! at its two ends, so relaxation takes it from the row. The coarse levels store their four
//! weights per cell and `1 / d`. A level keeps only these planes; coarsening reads the planes
//! of the level above, row by row, in bands of rows on rayon's pool.
//!
//! The finest level's smoothing, residual and restriction run as one pass over the rows (a row
//! is relaxed red, the row above it black, and so on for the second sweep, the row above those
//! gets its residual), and its interpolation and post-smoothing as another; the conjugate
//! gradients' update of the solution and the residual rides along the first pass
//! ([`Hierarchy::update_and_smooth`]). Each pass runs through [`crate::simd::wide`], compiled
//! for AVX2 where the processor has it.
//!
//! ## Bands
//!
//! A fused pass is a wavefront: its step `i` applies stage `s` (a half-sweep, the update, the
//! residual) to row `i - s`, and a stage reads the rows beside its own as the stage before
//! left them. When a solve leaves a thread free (the third channel of RGB on two), each
//! pass over a level of at least `passes::BAND_MIN_ROWS` rows runs as two bands of rows side
//! by side and then the seam between them: each band's edge moves one row away from the seam a stage, so a band reads nothing
//! the other writes, and the seam, done last, finds every row it reads at the stage it needs
//! ([`passes::Rows`]). Every cell is computed from the same values as in one wavefront, and
//! the sums a pass returns are kept a colour row each and added in row order: the result is
//! the same to the bit whether the bands run on one thread or two.

mod coarsest;
mod galerkin;
mod kernels;
mod operator;
mod passes;
#[cfg(test)]
mod tests;
mod transfer;

use crate::grid::try_refill;
use crate::layout::channel_dots;
use crate::DiffuseError;
use coarsest::{CoarsestFactor, CoarsestSolve};
use galerkin::{coarsen, Finer};
pub(crate) use operator::Operator;
pub(crate) use passes::Scratch;
use passes::{Restriction, Sweeps, Update};
use transfer::Interpolation;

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

/// Coarsening stops at a level with at most this many cells, which is solved directly, by its
/// banded Cholesky factor ([`crate::banded`]): about `4 n sqrt(n)` multiply-adds a solve for a
/// square level of `n` cells. The W-cycle solves the coarsest level `2^depth` times a cycle
/// (32 times at 700 x 700), and the levels of a few hundred cells cost each visit mostly the
/// start of their passes, so a direct solve there is cheaper than coarsening further: measured on
/// one thread at 700 x 700 (the coarsest level 22 x 22 instead of 6 x 6), the ladybug solved in
/// about 3 % less time, with the same iterations and residuals within 0.01 %; at 44 x 44
/// (2048 cells) the solves cost more than the levels below saved.
const COARSEST_CELLS: usize = 512;

/// A coarse level's vectors, in a [`Workspace`].
#[derive(Default)]
struct LevelVectors {
    x: Vec<f32>,
    b: Vec<f32>,
    /// For the transfers and the passes.
    scratch: Scratch,
}

/// The finest level (the pixels) and the coarse levels' operators, and the factor of the
/// coarsest one: what every channel's solve shares, read only. The vectors a cycle works on
/// are in a [`Workspace`], one for each solve that runs at the same time.
#[derive(Default)]
pub(crate) struct Hierarchy {
    pub(crate) fine: Operator,
    levels: Vec<Operator>,
    coarsest: CoarsestFactor,
}

/// The vectors of the coarse levels and the scratch rows that a cycle of a [`Hierarchy`]
/// works on, for `N` channels.
#[derive(Default)]
pub(crate) struct Workspace {
    levels: Vec<LevelVectors>,
    /// The finest level's scratch, for the transfers and the passes.
    fine_scratch: Scratch,
    /// The coarsest level's right-hand sides and solutions, a channel's after another.
    rhs: Vec<f64>,
}

impl Workspace {
    /// Sizes the vectors for `hierarchy` and `channels` channels, reusing those it has, the
    /// passes in bands with `bands` (see [`Scratch::fit`]). Every kernel writes all the cells
    /// it reads before it reads them, and leaves the padding at 0.
    pub(crate) fn fit(
        &mut self,
        hierarchy: &Hierarchy,
        channels: usize,
        bands: bool,
    ) -> Result<(), DiffuseError> {
        self.levels.truncate(hierarchy.levels.len());
        while self.levels.len() < hierarchy.levels.len() {
            self.levels.push(LevelVectors::default());
        }
        for (vectors, op) in self.levels.iter_mut().zip(&hierarchy.levels) {
            let len = op.layout.len(channels);
            if vectors.x.len() != len {
                try_refill(&mut vectors.x, len, 0.0)?;
                try_refill(&mut vectors.b, len, 0.0)?;
            }
            vectors.scratch.fit(&op.layout, channels, bands)?;
        }
        self.fine_scratch
            .fit(&hierarchy.fine.layout, channels, bands)?;
        try_refill(
            &mut self.rhs,
            hierarchy.coarsest.cells.len().max(1) * channels,
            0.0,
        )
    }

    /// The coarse levels' vectors (for [`crate::Solver::prepare`]).
    pub(crate) fn vectors_mut(&mut self) -> impl Iterator<Item = &mut [f32]> {
        self.levels
            .iter_mut()
            .flat_map(|vectors| [&mut vectors.x[..], &mut vectors.b[..]])
    }
}

impl Hierarchy {
    /// The number of levels, the finest included.
    pub(crate) fn depth(&self) -> usize {
        1 + self.levels.len()
    }

    /// Sizes the levels' planes for a `width` x `height` grid, reusing those of the right size
    /// (see [`Operator::resize`]).
    pub(crate) fn resize(&mut self, width: usize, height: usize) -> Result<(), DiffuseError> {
        let mut sizes = Vec::new();
        let (mut w, mut h) = (width, height);
        while w * h > COARSEST_CELLS && !(w == 1 && h == 1) {
            (w, h) = (w.div_ceil(2), h.div_ceil(2));
            sizes.push((w, h));
        }
        self.levels.truncate(sizes.len());
        while self.levels.len() < sizes.len() {
            self.levels.push(Operator::default());
        }
        for (op, &(w, h)) in self.levels.iter_mut().zip(&sizes) {
            op.resize(w, h, true)?;
        }
        self.fine.resize(width, height, false)
    }

    /// Every level's planes (for [`crate::Solver::prepare`]), which [`Hierarchy::build`]
    /// writes in full.
    pub(crate) fn planes_mut(&mut self) -> impl Iterator<Item = &mut [f32]> {
        std::iter::once(&mut self.fine)
            .chain(&mut self.levels)
            .flat_map(Operator::planes_mut)
    }

    /// Builds all levels for a `width` x `height` grid whose pixel `(x, y)` is fixed where
    /// `fixed[y * width + x]`, the others being the unknowns. Reuses the buffers it has.
    pub(crate) fn build(
        &mut self,
        width: usize,
        height: usize,
        fixed: &[bool],
    ) -> Result<(), DiffuseError> {
        self.resize(width, height)?;
        let pixels = &mut self.fine;
        match self.levels.first_mut() {
            Some(first) => coarsen(Finer::Pixels { fixed, pixels }, first),
            None => pixels.set_pixels(fixed),
        }
        for depth in 1..self.levels.len() {
            let (finer, coarser) = self.levels.split_at_mut(depth);
            coarsen(Finer::Level(&finer[depth - 1]), &mut coarser[0]);
        }
        match self.levels.last() {
            Some(op) => self.coarsest.build(op),
            None => self.coarsest.build(&self.fine),
        }
    }

    /// `z = B r` on the pixels, `B` the symmetric positive definite cycle from a zero start;
    /// returns the per-channel `r . z`.
    pub(crate) fn precondition<const N: usize>(
        &self,
        workspace: &mut Workspace,
        r: &mut [f32],
        z: &mut [f32],
    ) -> [f64; N] {
        self.start_cycle::<N>(workspace, r, z, None);
        self.finish_cycle::<N>(workspace, r, z)
    }

    /// The conjugate gradients' update `u += alpha p`, `r -= alpha A p`, and the first half of
    /// the cycle `z = B r` on the new `r`, in one pass; returns the per-channel `r . r` after
    /// the update. If `r` is not yet small enough, [`Hierarchy::finish_cycle`] completes `z`.
    pub(crate) fn update_and_smooth<const N: usize>(
        &self,
        workspace: &mut Workspace,
        alpha: [f32; N],
        p: &[f32],
        u: &mut [f32],
        r: &mut [f32],
        z: &mut [f32],
    ) -> [f64; N] {
        self.start_cycle::<N>(workspace, r, z, Some(Update { alpha, p, u }))
    }

    /// The fine level's smoothing and restriction (after `update`, if any).
    fn start_cycle<const N: usize>(
        &self,
        workspace: &mut Workspace,
        r: &mut [f32],
        z: &mut [f32],
        update: Option<Update<N>>,
    ) -> [f64; N] {
        let fine = &self.fine;
        let scratch = &mut workspace.fine_scratch;
        match (self.levels.first(), workspace.levels.first_mut()) {
            (Some(next), Some(next_vectors)) => {
                let sweeps = Sweeps {
                    count: FINE_SWEEPS,
                    zero_start: true,
                };
                let coarse = Restriction {
                    layout: &next.layout,
                    b: &mut next_vectors.b,
                };
                fine.smooth_and_restrict::<N>(r, z, sweeps, scratch, coarse, update)
            }
            _ => {
                // No coarse level: the cycle is the exact solve, all in `finish_cycle`.
                match update {
                    Some(update) => fine.update::<N>(r, update, scratch),
                    None => [0.0; N],
                }
            }
        }
    }

    /// The rest of the cycle after [`Hierarchy::start_cycle`]: the coarse correction and the
    /// post-smoothing; returns the per-channel `r . z`.
    pub(crate) fn finish_cycle<const N: usize>(
        &self,
        workspace: &mut Workspace,
        r: &[f32],
        z: &mut [f32],
    ) -> [f64; N] {
        let fine = &self.fine;
        let Workspace {
            levels,
            fine_scratch,
            rhs,
        } = workspace;
        let mut coarsest = CoarsestSolve {
            cells: &self.coarsest.cells,
            factor: &self.coarsest.factor,
            rhs,
        };
        if self.levels.is_empty() {
            coarsest.solve::<N>(fine, r, z);
            return channel_dots::<N>(fine.layout.span, r, z);
        }
        visit_coarser::<N>(&self.levels, levels, &mut coarsest);
        let next = Interpolation {
            layout: &self.levels[0].layout,
            x: &levels[0].x,
        };
        fine.correct_and_smooth::<N>(r, z, FINE_SWEEPS, fine_scratch, next, true)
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
    pub(crate) fn add_coarse_solution<const N: usize>(
        &self,
        workspace: &mut Workspace,
        r: &[f32],
        u: &mut [f32],
    ) {
        let fine = &self.fine;
        let Workspace {
            levels: vectors,
            fine_scratch,
            rhs,
        } = workspace;
        let Some(first) = self.levels.first() else {
            return;
        };
        let coarse = Restriction {
            layout: &first.layout,
            b: &mut vectors[0].b,
        };
        fine.restrict::<N>(r, coarse, fine_scratch);
        // The right-hand side on every coarser level.
        for depth in 1..self.levels.len() {
            let (finer, coarser) = vectors.split_at_mut(depth);
            let (finer, coarser) = (&mut finer[depth - 1], &mut coarser[0]);
            let coarse = Restriction {
                layout: &self.levels[depth].layout,
                b: &mut coarser.b,
            };
            self.levels[depth - 1].restrict::<N>(&finer.b, coarse, &mut finer.scratch);
        }
        let mut coarsest = CoarsestSolve {
            cells: &self.coarsest.cells,
            factor: &self.coarsest.factor,
            rhs,
        };
        // Full multigrid: the coarsest level exactly, then up, level by level: interpolate, cycle.
        let last = self.levels.len() - 1;
        {
            let level = &mut vectors[last];
            coarsest.solve::<N>(&self.levels[last], &level.b, &mut level.x);
        }
        for index in (0..last).rev() {
            let (upper, lower) = vectors.split_at_mut(index + 1);
            let (level, below) = (&mut upper[index], &lower[0]);
            let (op, below_op) = (&self.levels[index], &self.levels[index + 1]);
            level.x.fill(0.0);
            let below = Interpolation {
                layout: &below_op.layout,
                x: &below.x,
            };
            op.interpolate::<N>(&mut level.x, 1.0, below, &mut level.scratch);
            let cycles = if index == 0 { NESTED_CYCLES } else { 1 };
            for _ in 0..cycles {
                cycle::<N>(
                    &self.levels[index..],
                    &mut vectors[index..],
                    &mut coarsest,
                    false,
                );
            }
        }
        let first = Interpolation {
            layout: &first.layout,
            x: &vectors[0].x,
        };
        fine.interpolate::<N>(u, 1.0, first, fine_scratch);
    }
}

/// Solves for `vectors[0].x` from `vectors[0].b` (already restricted) on the level `ops[0]`:
/// [`COARSE_VISITS`] cycles from zero, or exactly when it is the coarsest. `ops` and `vectors`
/// are that level and the coarser ones.
fn visit_coarser<const N: usize>(
    ops: &[Operator],
    vectors: &mut [LevelVectors],
    coarsest: &mut CoarsestSolve,
) {
    if ops.len() == 1 {
        let level = &mut vectors[0];
        coarsest.solve::<N>(&ops[0], &level.b, &mut level.x);
        return;
    }
    for visit in 0..COARSE_VISITS {
        cycle::<N>(ops, vectors, coarsest, visit == 0);
    }
}

/// One cycle on the coarse level `ops[0]`: smoothing and restriction, the coarser level's
/// correction, interpolation and smoothing. Improves `vectors[0].x` (taken as 0 with
/// `zero_start`).
fn cycle<const N: usize>(
    ops: &[Operator],
    vectors: &mut [LevelVectors],
    coarsest: &mut CoarsestSolve,
    zero_start: bool,
) {
    let (op, next) = (&ops[0], &ops[1]);
    let (level, coarser) = vectors.split_first_mut().expect("a level");
    let LevelVectors { x, b, scratch } = level;
    let sweeps = Sweeps {
        count: COARSE_SWEEPS,
        zero_start,
    };
    let coarse = Restriction {
        layout: &next.layout,
        b: &mut coarser[0].b,
    };
    op.smooth_and_restrict::<N>(b, x, sweeps, scratch, coarse, None);
    visit_coarser::<N>(&ops[1..], coarser, coarsest);
    let next = Interpolation {
        layout: &next.layout,
        x: &coarser[0].x,
    };
    op.correct_and_smooth::<N>(b, x, COARSE_SWEEPS, scratch, next, false);
}
