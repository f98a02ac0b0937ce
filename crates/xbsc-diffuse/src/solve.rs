//! Solving the diffusion problem: multigrid-preconditioned conjugate gradients on the free
//! pixels, and BiCGSTAB (the method of the XBSC paper) as a baseline.
//!
//! The channels are independent problems with one operator: the hierarchy is built once, and
//! each channel is solved on its own, with vectors of one channel (a third of the memory of
//! all channels at once, and the smaller working set runs faster), each to its own
//! convergence. What a channel computes depends on nothing but its own data, so the result is
//! the same to the bit however many channels run at the same time: on native builds, as many
//! as rayon's pool has threads (`RAYON_NUM_THREADS`, or a pool the caller installs), each
//! with vectors of its own, up to [`SIDE_BY_SIDE_MAX_PIXELS`] pixels, one beyond; in
//! WebAssembly one. A round with fewer channels than threads (the third of RGB on two, or
//! every channel of a large grid) still uses them all: the passes over the larger levels run
//! in two bands of rows side by side, with the same result to the bit (see
//! `multigrid::passes::Rows`).

use crate::constraints::{unit_to_u8, Constraints};
use crate::grid::{touch_pages, try_copy, try_filled, try_refill, Grid};
use crate::layout::{channel_dots, Layout};
use crate::multigrid::{Hierarchy, Scratch, Workspace};
use crate::parallel::{for_each_mut, join, keeping_the_pool_awake, on_pool, threads};
use crate::problem::{validate, Method, Solution, SolveOptions, SolveStats};
use crate::simd::wide;
use crate::DiffuseError;
use std::borrow::Cow;
use std::sync::atomic::{AtomicBool, Ordering};

/// A solver with its buffers (the multigrid hierarchy and the iteration vectors) for repeated
/// solves of one grid size, as an editor does while the user drags. Memory is linear in the
/// pixel count: about 29 bytes a pixel on one thread (the hierarchy, 10: the pixels'
/// diagonal, 4, and the coarse levels' planes; one channel's vectors, 15, and its solution,
/// 4). On a grid of at most [`SIDE_BY_SIDE_MAX_PIXELS`] pixels each further channel's
/// solution is kept, 4 bytes a pixel (see [`solutions_kept`]), and each further thread adds
/// 15 (see [`channels_side_by_side`] and [`crate::MAX_PIXELS`]).
pub struct Solver {
    grid: Grid,
    hierarchy: Hierarchy,
    /// The vectors of the channels being solved, one set for each channel solved at the same
    /// time.
    spaces: Vec<ChannelSpace>,
    /// The solutions of a batch of channels (see [`solutions_kept`]), one per channel, in the
    /// finest level's layout: each holds the solution at the unknowns and the fixed values at
    /// the fixed pixels, so that the right-hand side needs no vector of its own (see
    /// [`ChannelSpace`]).
    solutions: Vec<Vec<f32>>,
}

/// One channel's iteration vectors on the pixels, all but its solution `u` (one of
/// [`Solver::solutions`]), in the finest level's layout (see [`crate::layout::Layout`]), and
/// the coarse levels' vectors.
///
/// `u` holds the solution at the unknowns and the fixed values at the fixed pixels, so that
/// the right-hand side needs no vector of its own: at an unknown `p`,
/// `b_p - (A u)_p = sum_q u_q - d_p u_p` over all four neighbours `q`, the fixed ones
/// included, which is minus the product of the kernels (they see every neighbour's value
/// and give 0 where `d_p = 0`). Every other vector is 0 off the unknowns.
#[derive(Default)]
struct ChannelSpace {
    r: Vec<f32>,
    z: Vec<f32>,
    p: Vec<f32>,
    /// For the passes over the pixels outside the cycle.
    scratch: Scratch,
    cycle: Workspace,
}

/// The most pixels on which a solve works on several channels side by side (about
/// 1448 x 1448). Beyond, it solves one channel at a time, each on all the threads (the passes
/// in bands of rows): a further channel's vectors cost 19 bytes a pixel, and on a large grid
/// the bands are nearly as fast. Measured on two threads, one-shot `xbsc diffuse` of the
/// ladybug: at 4096 x 4096 1.80 s against 1.75 s side by side; at 2048 x 2048 265 ms against
/// 255 ms (best of 6; medians 280 and 263), with a peak of 171 MB against 251 MB, so that size
/// takes the memory; at 700 x 700 34 ms against 29, where 10 MB are not worth it.
pub const SIDE_BY_SIDE_MAX_PIXELS: u64 = 1 << 21;

/// How many of `channels` channels a solve of a grid of `pixels` pixels works on at the same
/// time, on `threads` threads, each with vectors of its own: one a thread, up to
/// [`SIDE_BY_SIDE_MAX_PIXELS`] pixels; one beyond. What memory estimates need; the result is
/// the same to the bit whatever it is.
pub fn channels_side_by_side(pixels: u64, channels: usize, threads: usize) -> usize {
    if pixels > SIDE_BY_SIDE_MAX_PIXELS {
        1
    } else {
        threads.clamp(1, channels.max(1))
    }
}

/// How many of `channels` channels a solve of a grid of `pixels` pixels keeps the solutions of
/// together (4 bytes a pixel each): all of them up to [`SIDE_BY_SIDE_MAX_PIXELS`] pixels, one
/// beyond. A batch's fixed values are scattered to its solutions in one pass over the values,
/// and the solutions gathered back in one: each pass costs the memory traffic of all the
/// values' channels, however many it moves (measured at 700 x 700 RGB on two threads, the
/// passes of a channel at a time were about 4 ms of a 31 ms solve, on its critical path). What
/// memory estimates need; the result is the same to the bit whatever it is.
pub fn solutions_kept(pixels: u64, channels: usize) -> usize {
    if pixels > SIDE_BY_SIDE_MAX_PIXELS {
        1
    } else {
        channels.max(1)
    }
}

/// What the solve of one channel did.
#[derive(Clone, Copy, Debug, Default)]
struct ChannelOutcome {
    iterations: usize,
    /// `||b - A u||_2`, recomputed from the solution.
    residual: f64,
    converged: bool,
}

/// `solve` with a fresh [`Solver`]; see [`Solver::solve`].
pub fn solve(
    constraints: &Constraints,
    options: &SolveOptions,
    warm_start: Option<&[f32]>,
) -> Result<Solution, DiffuseError> {
    let grid = constraints.grid();
    Solver::new(grid.width(), grid.height(), grid.channels())?.solve(
        constraints,
        options,
        warm_start,
    )
}

/// [`solve`] for constraints that are not needed afterwards, as in a one-shot run: the
/// solution is written over their values (the fixed pixels keep theirs), so that the solve
/// holds one buffer of values instead of two (12 bytes a pixel for RGB). The same solution,
/// to the bit, as [`solve`] gives.
pub fn solve_owned(
    constraints: Constraints,
    options: &SolveOptions,
    warm_start: Option<&[f32]>,
) -> Result<Solution, DiffuseError> {
    let grid = constraints.grid();
    let mut solver = Solver::new(grid.width(), grid.height(), grid.channels())?;
    let (values, stats) =
        solver.solve_owned_into(constraints, options, warm_start, Output::Values)?;
    Ok(solver.solution(values, stats))
}

/// [`solve_owned`] with the picture written into `rgba` as [`Solution::to_rgba8`] makes it
/// (`width x height x 4` bytes, whatever they held before), the same bytes to the bit, in
/// place of the solution's values: a one-shot run that decoded the constraints from an image
/// can hand back that image's buffer, whose memory is in place already. The values of the
/// free pixels are then never written, and no picture is allocated: at 2048 x 2048 that
/// spares the first touch of 16 bytes a pixel, 67 MB (see `Output`).
///
/// Errors: those of [`solve`], and [`DiffuseError::ImageSize`] for a buffer of another size.
pub fn solve_owned_to_rgba8(
    constraints: Constraints,
    options: &SolveOptions,
    rgba: &mut [u8],
) -> Result<SolveStats, DiffuseError> {
    let grid = constraints.grid();
    Solver::new(grid.width(), grid.height(), grid.channels())?.solve_owned_to_rgba8(
        constraints,
        options,
        rgba,
    )
}

/// Where a solve puts the solution of each round of channels.
enum Output<'a> {
    /// Over the values of the free pixels.
    Values,
    /// As opaque 8-bit RGBA, the first three channels (see [`Solution::to_rgba8`]): the fixed
    /// pixels' bytes from their values, the free pixels' from the solution. A buffer of
    /// values is written only where the constraints set it (it is allocated zeroed, so the
    /// pages of the free pixels stay the system's zero page), and gathering into it would be
    /// the first write to most of its pages, while the other threads run: measured on a
    /// 2-core virtual machine at about 2.5 us a 4 KB page, 50 ms of a 360 ms solve at
    /// 2048 x 2048.
    Rgba8(&'a mut [u8]),
}

impl Solver {
    /// A solver for `width` x `height` grids with 3 or 4 channels; the size is validated as by
    /// [`Grid::new`]. Buffers are allocated on the first solve.
    pub fn new(width: u32, height: u32, channels: usize) -> Result<Self, DiffuseError> {
        Ok(Solver {
            grid: Grid::new(width, height, channels)?,
            hierarchy: Hierarchy::default(),
            spaces: Vec::new(),
            solutions: Vec::new(),
        })
    }

    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// [`solve_owned_to_rgba8`] with this solver, whose grid the constraints must have: one
    /// made ready by [`Solver::prepare`], or reused.
    pub fn solve_owned_to_rgba8(
        &mut self,
        constraints: Constraints,
        options: &SolveOptions,
        rgba: &mut [u8],
    ) -> Result<SolveStats, DiffuseError> {
        let grid = constraints.grid();
        if (0..grid.channels().min(3)).any(|channel| !options.solves(channel)) {
            return Err(DiffuseError::Options(format!(
                "channels {:#06b} leaves out a colour channel, which the picture needs",
                options.channels
            )));
        }
        if rgba.len() as u64 != grid.pixel_count() as u64 * 4 {
            return Err(DiffuseError::ImageSize {
                width: grid.width(),
                height: grid.height(),
                bytes: rgba.len(),
            });
        }
        let (_, stats) = self.solve_owned_into(constraints, options, None, Output::Rgba8(rgba))?;
        Ok(stats)
    }

    /// The solve over the constraints' own values, the solution put in `output`; returns the
    /// values it leaves, for [`Solver::solution`].
    fn solve_owned_into(
        &mut self,
        constraints: Constraints,
        options: &SolveOptions,
        warm_start: Option<&[f32]>,
        output: Output,
    ) -> Result<(Vec<f32>, SolveStats), DiffuseError> {
        validate(self.grid, &constraints, options, warm_start)?;
        let fixed_count = constraints.fixed_count();
        let (fixed, mut values) = constraints.into_parts();
        let fixed = Cow::Owned(fixed);
        let stats =
            self.solve_values(fixed, fixed_count, &mut values, options, warm_start, output)?;
        Ok((values, stats))
    }

    /// Allocates what a solve of this solver's grid needs, and has the system give it memory
    /// (see [`crate::grid::touch_pages`]): the levels' planes and the vectors of the channels
    /// solved at the same time on rayon's pool ([`channels_side_by_side`]). A fresh buffer's first write to each 4 KB page costs a
    /// page fault; a solve that follows finds these in memory, as a solver reused across
    /// solves does. A one-shot run calls it on a thread that would otherwise wait, as the CLI
    /// does while it decodes the constraint image: measured at 700 x 700 on two threads, the
    /// faults took about 4.5 ms of a 29 ms solve. Once `stop` is set, the rest of the memory
    /// is left for the solve (the CLI stops when the image fails to decode, rather than fill
    /// gigabytes for nothing).
    pub fn prepare(&mut self, stop: Option<&AtomicBool>) -> Result<(), DiffuseError> {
        let (width, height) = (self.grid.width() as usize, self.grid.height() as usize);
        self.hierarchy.resize(width, height)?;
        self.channel_spaces(self.grid.channels());
        for space in &mut self.spaces {
            space.fit(&self.hierarchy, false)?;
        }
        self.solutions(Layout::new(width, height), self.grid.channels())?;
        // In pieces that rayon's threads share: one that finishes its own work (the CLI's
        // decoding) takes the rest.
        const PIECE_VALUES: usize = 1 << 16;
        let buffers = self.hierarchy.planes_mut();
        let buffers = buffers.chain(self.spaces.iter_mut().flat_map(ChannelSpace::vectors_mut));
        let buffers = buffers.chain(self.solutions.iter_mut().map(|u| &mut u[..]));
        let mut pieces: Vec<&mut [f32]> =
            buffers.flat_map(|b| b.chunks_mut(PIECE_VALUES)).collect();
        let stopped = || stop.is_some_and(|stop| stop.load(Ordering::Relaxed));
        for_each_mut(&mut pieces, |piece| {
            if !stopped() {
                touch_pages(piece);
            }
        });
        Ok(())
    }

    /// As many solutions, sized for `layout`, as a solve of `channels` channels keeps together
    /// ([`solutions_kept`]); returns that count. Every kernel writes all interior cells and
    /// none of the padding, which stays 0: a buffer of the right size is reused as it is.
    fn solutions(&mut self, layout: Layout, channels: usize) -> Result<usize, DiffuseError> {
        let kept = solutions_kept(self.grid.pixel_count() as u64, channels);
        self.solutions.truncate(kept);
        self.solutions.resize_with(kept, Vec::new);
        for u in &mut self.solutions {
            if u.len() != layout.len(1) {
                try_refill(u, layout.len(1), 0.0)?;
            }
        }
        Ok(kept)
    }

    /// As many channel spaces as a solve of `channels` channels works on at the same time;
    /// returns that count.
    fn channel_spaces(&mut self, channels: usize) -> usize {
        let grid = self.grid;
        let at_once = channels_side_by_side(grid.pixel_count() as u64, channels, threads());
        while self.spaces.len() < at_once {
            self.spaces.push(ChannelSpace::default());
        }
        self.spaces.truncate(at_once);
        at_once
    }

    /// Solves the Laplace equation on the free pixels of `constraints`, channel by channel.
    ///
    /// The discrete problem: for every free pixel `p`, `sum_{q ~ p} (u_p - u_q) = 0` over its
    /// 4-neighbours `q` inside the grid (zero flux through the border), fixed pixels holding
    /// their values. `warm_start` (`width * height * channels` values, e.g. the previous
    /// solution) is the initial guess at the free pixels; without it the iteration starts from 0.
    /// [`Method::Multigrid`] first adds the solution of the first coarse level's problem for
    /// the initial residual (nested iteration), unless a warm start's residual is already
    /// below what that leaves of a cold one (a tenth of `||b||`), then iterates. With the
    /// default tolerance the ladybug scene takes 2 iterations at 700 x 700 and at
    /// 2048 x 2048. The stopping test is relative to `||b||`, whatever the start, so a warm
    /// start after a small edit needs a smaller reduction than a cold one;
    /// [`crate::Resolver::resolve`] saves more, by solving only the regions the edit touches.
    ///
    /// The system is symmetric positive definite as soon as one pixel is fixed: every 4-connected
    /// region of free pixels then touches a fixed pixel (its neighbours outside it are all fixed,
    /// and it has some unless it is the whole grid). With no fixed pixel any constant solves the
    /// problem, so that is an error, [`DiffuseError::NoFixedPixels`].
    ///
    /// Errors: the constraints were made for another grid, no pixel is fixed, a fixed or
    /// warm-start value is not finite, a warm start of the wrong length, options out of range,
    /// and [`DiffuseError::OutOfMemory`] when a buffer cannot be allocated.
    pub fn solve(
        &mut self,
        constraints: &Constraints,
        options: &SolveOptions,
        warm_start: Option<&[f32]>,
    ) -> Result<Solution, DiffuseError> {
        validate(self.grid, constraints, options, warm_start)?;
        let mut values = Vec::new();
        try_copy(&mut values, constraints.values())?;
        let stats = self.solve_values(
            Cow::Borrowed(constraints.fixed_mask()),
            constraints.fixed_count(),
            &mut values,
            options,
            warm_start,
            Output::Values,
        )?;
        Ok(self.solution(values, stats))
    }

    fn solution(&self, values: Vec<f32>, stats: SolveStats) -> Solution {
        Solution {
            width: self.grid.width(),
            height: self.grid.height(),
            channels: self.grid.channels(),
            values,
            stats,
        }
    }

    /// The solve of validated inputs: `fixed` the fixed-pixel flags (`fixed_count` of them
    /// set; flags of its own are dropped once the hierarchy is built), `values` the fixed
    /// values at the fixed pixels and 0 elsewhere, as [`Constraints::values`] holds them,
    /// overwritten with the solution at the free pixels, or the picture written to `output`.
    /// On a thread of rayon's pool (see [`on_pool`]).
    fn solve_values(
        &mut self,
        fixed: Cow<[bool]>,
        fixed_count: usize,
        values: &mut [f32],
        options: &SolveOptions,
        warm_start: Option<&[f32]>,
        mut output: Output,
    ) -> Result<SolveStats, DiffuseError> {
        on_pool(move || {
            let grid = self.grid;
            let channels = grid.channels();
            let (width, height) = (grid.width() as usize, grid.height() as usize);
            // The channels asked for, in batches whose solutions are kept together (all of them
            // on a grid small enough, see `solutions_kept`): each batch's fixed values are
            // scattered to its solutions in one pass over the values, and gathered back in one.
            let selected: Vec<usize> = (0..channels).filter(|&c| options.solves(c)).collect();
            let layout = Layout::new(width, height);
            let kept = self.solutions(layout, selected.len())?;
            let mut batches = selected.chunks(kept.max(1));
            let first = batches.next().unwrap_or_default();
            // The right-hand side's norm and the first batch's scatter on the way, on a second
            // thread where there is one.
            let (hierarchy, solutions) = (&mut self.hierarchy, &mut self.solutions);
            let values_read: &[f32] = values;
            let (built, b_norms) = join(
                || hierarchy.build(width, height, &fixed),
                || {
                    layout.scatter_channels(values_read, channels, first, solutions);
                    rhs_norms(grid, &fixed, values_read)
                },
            );
            built?;
            let free_pixels = grid.pixel_count() - fixed_count;
            let b_norm = b_norms.into_iter().fold(0.0f64, f64::max);
            // The hierarchy holds what the channels need of the flags.
            drop(fixed);
            let target = f64::from(options.tolerance) * b_norm;
            // As many channels at a time as there are threads, each with its own vectors, on a
            // grid small enough.
            let at_once = self.channel_spaces(selected.len());
            let mut outcomes = Vec::with_capacity(selected.len());
            for (index, batch) in std::iter::once(first).chain(batches).enumerate() {
                let solutions = &mut self.solutions[..batch.len()];
                if index > 0 {
                    layout.scatter_channels(values, channels, batch, solutions);
                }
                let rounds = batch.chunks(at_once).zip(solutions.chunks_mut(at_once));
                for (round, solutions) in rounds {
                    let spaces = &mut self.spaces[..round.len()];
                    let problem = ChannelProblem {
                        hierarchy: &self.hierarchy,
                        channels,
                        options,
                        warm_start,
                        target,
                        free_pixels,
                        bands: round.len() < threads(),
                    };
                    let mut solve = || {
                        for_each_space(spaces, solutions, round, |space, u, channel| {
                            space.solve(&problem, channel, u)
                        })
                    };
                    // One channel in bands joins its two bands a few hundred times, each after
                    // a short serial stretch, and nothing else (see `keeping_the_pool_awake`).
                    let solved = if problem.bands && round.len() == 1 {
                        keeping_the_pool_awake(solve)
                    } else {
                        solve()
                    };
                    for result in solved {
                        outcomes.push(result?);
                    }
                }
                let solutions = &self.solutions[..batch.len()];
                match &mut output {
                    Output::Values => gather_channels(&self.hierarchy, solutions, batch, values),
                    Output::Rgba8(rgba) => gather_rgba8(&self.hierarchy, solutions, batch, rgba),
                }
            }
            let residual = outcomes.iter().map(|o| o.residual).fold(0.0f64, f64::max);
            let stats = SolveStats {
                iterations: outcomes.iter().map(|o| o.iterations).max().unwrap_or(0),
                residual: if b_norm > 0.0 { residual / b_norm } else { 0.0 },
                converged: outcomes.iter().all(|o| o.converged),
                levels: match options.method {
                    Method::Multigrid => self.hierarchy.depth(),
                    Method::BiCgStab => 1,
                },
                fixed_pixels: fixed_count,
                free_pixels,
            };
            Ok(stats)
        })
    }
}

/// `solve(space, solution, channels[i])` for the `i`-th of `spaces` and of `solutions`, each on
/// a thread of its own where there are threads; the results in order.
fn for_each_space<F>(
    spaces: &mut [ChannelSpace],
    solutions: &mut [Vec<f32>],
    channels: &[usize],
    solve: F,
) -> Vec<Result<ChannelOutcome, DiffuseError>>
where
    F: Fn(&mut ChannelSpace, &mut [f32], usize) -> Result<ChannelOutcome, DiffuseError> + Sync,
{
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        if spaces.len() > 1 {
            return spaces
                .par_iter_mut()
                .zip(solutions.par_iter_mut())
                .enumerate()
                .map(|(i, (space, u))| solve(space, u, channels[i]))
                .collect();
        }
    }
    spaces
        .iter_mut()
        .zip(solutions.iter_mut())
        .enumerate()
        .map(|(i, (space, u))| solve(space, u, channels[i]))
        .collect()
}

/// The channels `channels` of `values` (`grid.channels()` interleaved per pixel) at the free
/// pixels from `solutions`, one per channel. The fixed pixels keep their values.
fn gather_channels(
    hierarchy: &Hierarchy,
    solutions: &[Vec<f32>],
    channels: &[usize],
    values: &mut [f32],
) {
    let layout = hierarchy.fine.layout;
    let stride = values.len() / (layout.width * layout.height);
    let keep = Some(hierarchy.fine.diagonal_plane());
    let vectors = sources(solutions, channels);
    let put = |value: &mut f32, slot, unknown| {
        if unknown {
            *value = slot;
        }
    };
    // A grid has 3 or 4 channels (see `Grid::new`).
    for_each_row(values, layout.width * stride, |y, row| match stride {
        3 => layout.gather_row::<_, 3>(&vectors, keep, y, row, put),
        _ => layout.gather_row::<_, 4>(&vectors, keep, y, row, put),
    });
}

/// The channels `channels` (those of the first three) of the opaque RGBA picture `rgba` from
/// `solutions`, one per channel, rounded by [`unit_to_u8`] as [`Solution::to_rgba8`] rounds;
/// alpha 255 with the first channel. At the fixed pixels `u` holds their values (it starts as
/// them, and every update is 0 off the unknowns), so every pixel's byte comes from `u`, and
/// neither the values nor which pixels are fixed are read.
fn gather_rgba8(
    hierarchy: &Hierarchy,
    solutions: &[Vec<f32>],
    channels: &[usize],
    rgba: &mut [u8],
) {
    let layout = hierarchy.fine.layout;
    let vectors: Vec<(&[f32], usize)> = sources(solutions, channels)
        .into_iter()
        .filter(|&(_, channel)| channel < 3)
        .collect();
    let opaque = channels.contains(&0);
    for_each_row(rgba, layout.width * 4, |y, row| {
        let put = |byte: &mut u8, slot, _| *byte = unit_to_u8(slot);
        layout.gather_row::<_, 4>(&vectors, None, y, row, put);
        if opaque {
            row.iter_mut()
                .skip(3)
                .step_by(4)
                .for_each(|alpha| *alpha = 255);
        }
    });
}

/// The solutions with their channels, as [`Layout::gather_row`] takes them.
fn sources<'a>(solutions: &'a [Vec<f32>], channels: &[usize]) -> Vec<(&'a [f32], usize)> {
    solutions
        .iter()
        .zip(channels)
        .map(|(u, &channel)| (&u[..], channel))
        .collect()
}

/// `write(y, row)` for every row `y` of `out`, rows of `row_len`, by rows on several
/// threads where there are.
fn for_each_row<T: Send>(out: &mut [T], row_len: usize, write: impl Fn(usize, &mut [T]) + Sync) {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        if threads() > 1 {
            out.par_chunks_exact_mut(row_len)
                .enumerate()
                .for_each(|(y, row)| write(y, row));
            return;
        }
    }
    out.chunks_exact_mut(row_len)
        .enumerate()
        .for_each(|(y, row)| write(y, row));
}

/// What every channel's solve shares.
struct ChannelProblem<'a> {
    hierarchy: &'a Hierarchy,
    /// The channels per pixel of the warm start.
    channels: usize,
    options: &'a SolveOptions,
    warm_start: Option<&'a [f32]>,
    /// The residual norm every channel must reach: the tolerance times the largest channel's
    /// `||b||` (or the rounding floor, should that be larger).
    target: f64,
    free_pixels: usize,
    /// Whether the passes run in bands: when the round leaves threads free.
    bands: bool,
}

impl ChannelSpace {
    /// Sizes the vectors for `hierarchy`, reusing those of the right size, the passes in bands
    /// with `bands`.
    fn fit(&mut self, hierarchy: &Hierarchy, bands: bool) -> Result<(), DiffuseError> {
        let layout = hierarchy.fine.layout;
        let cells = layout.len(1);
        for buffer in [&mut self.r, &mut self.z, &mut self.p] {
            // Every kernel writes all interior cells and none of the padding, which stays 0:
            // a buffer of the right size is reused as it is.
            if buffer.len() != cells {
                try_refill(buffer, cells, 0.0)?;
            }
        }
        self.scratch.fit(&layout, 1, bands)?;
        self.cycle.fit(hierarchy, 1, bands)
    }

    /// The vectors, the coarse levels' included (for [`Solver::prepare`]).
    fn vectors_mut(&mut self) -> impl Iterator<Item = &mut [f32]> {
        let fine = [&mut self.r[..], &mut self.z, &mut self.p];
        fine.into_iter().chain(self.cycle.vectors_mut())
    }

    /// Solves channel `channel` of `problem` into `u`, which holds its fixed values at the
    /// fixed pixels and 0 elsewhere (as [`Layout::scatter_channels`] leaves it).
    fn solve(
        &mut self,
        problem: &ChannelProblem,
        channel: usize,
        u: &mut [f32],
    ) -> Result<ChannelOutcome, DiffuseError> {
        let hierarchy = problem.hierarchy;
        let layout = hierarchy.fine.layout;
        self.fit(hierarchy, problem.bands)?;
        let fine = &hierarchy.fine;
        // u = f, the fixed values (`Constraints` keeps 0 at the free pixels): then
        // r = b - A u = b.
        let channels = problem.channels;
        let (b_norms, _) = fine.negated_product::<1>(u, &mut self.r, &mut self.scratch);

        let mut outcome = ChannelOutcome {
            converged: true,
            ..ChannelOutcome::default()
        };
        if problem.free_pixels == 0 || b_norms[0] == 0.0 {
            // Nothing free, or a nonsingular system with a zero right-hand side: u = 0 exactly
            // at the unknowns.
            return Ok(outcome);
        }
        let options = problem.options;
        let target = problem.target;
        // The recurrences update the residual rather than recompute it, and in f32 the two
        // drift apart: when a method stops, check the true residual and restart from it if it
        // is still too large. "Too large" is above the target and above what rounding the
        // solution to f32 leaves (see `rounding_floor`).
        let mut iterations = 0;
        // `||u||_2` over the unknowns, for the rounding floor: 0 while `u = f`.
        let (mut residual_norms, mut u_norms) = (b_norms, [0.0]);
        if let Some(warm) = problem.warm_start {
            // The warm start at the unknowns (z as scratch), the fixed values kept.
            layout.scatter_channel(warm, channels, channel, &mut self.z);
            fine.keep_unknowns::<1>(&mut self.z);
            for (u, &w) in u.iter_mut().zip(&self.z) {
                *u += w;
            }
            (residual_norms, u_norms) =
                fine.negated_product::<1>(u, &mut self.r, &mut self.scratch);
        }
        // Nested iteration (see `Hierarchy::add_coarse_solution`), for a cold start, and for
        // a warm start still far from the answer. A warm start after a small edit begins
        // below what the nested start leaves of a cold one: its residual sits along the
        // changed curves, where the coarse level sees little of it, and the coarse solve
        // would cost more than a conjugate-gradient step and gain less.
        let far = residual_norms[0] > NESTED_START_REACH * b_norms[0];
        if options.method == Method::Multigrid && residual_norms[0] > target && far {
            hierarchy.add_coarse_solution::<1>(&mut self.cycle, &self.r, u);
            (residual_norms, u_norms) =
                fine.negated_product::<1>(u, &mut self.r, &mut self.scratch);
        }
        loop {
            let floor = rounding_floor(&u_norms, &b_norms);
            let thresholds = floor.map(|f| f.max(target));
            let converged = converged(&residual_norms, &thresholds);
            if converged || iterations >= options.max_iterations {
                outcome.iterations = iterations;
                outcome.residual = residual_norms[0];
                outcome.converged = converged;
                return Ok(outcome);
            }
            let left = options.max_iterations - iterations;
            iterations += match options.method {
                Method::Multigrid => {
                    self.conjugate_gradients(hierarchy, u, residual_norms, &thresholds, left)
                }
                Method::BiCgStab => self.bicgstab(hierarchy, u, &thresholds, left)?,
            };
            (residual_norms, u_norms) =
                fine.negated_product::<1>(u, &mut self.r, &mut self.scratch);
        }
    }

    /// Preconditioned conjugate gradients from `u` with `r = b - A u` (of norm `r_norms`) not
    /// yet small enough; returns the iteration count (at least 1). The caller checks the true
    /// residual after.
    ///
    /// The last step updates `u` alone. Which step is the last is foreseen from the dots of
    /// `A p` that the direction's pass computes: the recurrence's residual after the step is
    /// `||r - alpha A p||^2 = r . r - 2 alpha r . A p + alpha^2 A p . A p`. A step that
    /// reaches the thresholds (or the iteration limit) needs neither the new residual nor the
    /// cycle's first half on it, which [`Hierarchy::update_and_smooth`] would compute: the
    /// heaviest pass over the pixels, saved once a solve.
    fn conjugate_gradients(
        &mut self,
        hierarchy: &Hierarchy,
        u: &mut [f32],
        r_norms: [f64; 1],
        thresholds: &[f64; 1],
        max_iterations: usize,
    ) -> usize {
        let ChannelSpace {
            r,
            z,
            p,
            scratch,
            cycle,
        } = self;
        let mut rr = r_norms.map(|n| n * n);
        let mut rz = hierarchy.precondition::<1>(cycle, r, z);
        let mut beta = None;
        for iteration in 1..=max_iterations {
            let direction = hierarchy.fine.update_direction::<1>(z, beta, p, r, scratch);
            let alpha = [ratio(rz[0], direction.p_ap[0])];
            let a = f64::from(alpha[0]);
            let foreseen = rr[0] - 2.0 * a * direction.r_ap[0] + a * a * direction.ap_ap[0];
            if converged(&[foreseen.max(0.0).sqrt()], thresholds) || iteration == max_iterations {
                hierarchy.fine.add_scaled::<1>(u, alpha, p);
                return iteration;
            }
            // u += alpha p, r -= alpha A p, and the cycle's first half on the new r.
            let r_norm_squared = hierarchy.update_and_smooth::<1>(cycle, alpha, p, u, r, z);
            if converged(&r_norm_squared.map(f64::sqrt), thresholds) {
                return iteration;
            }
            let rz_new = hierarchy.finish_cycle::<1>(cycle, r, z);
            beta = Some([ratio(rz_new[0], rz[0])]);
            rz = rz_new;
            rr = r_norm_squared;
        }
        max_iterations
    }

    /// Unpreconditioned BiCGSTAB from `u` with `r = b - A u` not yet small enough; returns
    /// the iteration count (at least 1).
    fn bicgstab(
        &mut self,
        hierarchy: &Hierarchy,
        u: &mut [f32],
        thresholds: &[f64; 1],
        max_iterations: usize,
    ) -> Result<usize, DiffuseError> {
        let ChannelSpace { r, z: r_hat, p, .. } = self;
        let op = &hierarchy.fine;
        let span = op.layout.span;
        let mut v = try_filled(r.len(), 0.0f32)?;
        let mut s = try_filled(r.len(), 0.0f32)?;
        let mut t = try_filled(r.len(), 0.0f32)?;
        r_hat.copy_from_slice(r);
        p.fill(0.0);
        let mut rho = [1.0f64; 1];
        let (mut alpha, mut omega) = ([1.0f32; 1], [1.0f32; 1]);
        // Rows of `span` slots, each of one channel.
        for iteration in 1..=max_iterations {
            let rho_new = channel_dots::<1>(span, r_hat, r);
            let beta: [f32; 1] = std::array::from_fn(|k| {
                ratio(rho_new[k], rho[k]) * ratio(f64::from(alpha[k]), f64::from(omega[k]))
            });
            rho = rho_new;
            for ((k, p_row), (r_row, v_row)) in
                rows::<1>(p, span).zip(r.chunks_exact(span).zip(v.chunks_exact(span)))
            {
                for ((pi, ri), vi) in p_row.iter_mut().zip(r_row).zip(v_row) {
                    *pi = ri + beta[k] * (*pi - omega[k] * vi);
                }
            }
            op.apply::<1>(p, &mut v);
            let r_hat_v = channel_dots::<1>(span, r_hat, &v);
            alpha = std::array::from_fn(|k| ratio(rho[k], r_hat_v[k]));
            for ((k, s_row), (r_row, v_row)) in
                rows::<1>(&mut s, span).zip(r.chunks_exact(span).zip(v.chunks_exact(span)))
            {
                for ((si, ri), vi) in s_row.iter_mut().zip(r_row).zip(v_row) {
                    *si = ri - alpha[k] * vi;
                }
            }
            if converged(&norms(span, &s), thresholds) {
                for ((k, u_row), p_row) in rows::<1>(u, span).zip(p.chunks_exact(span)) {
                    for (ui, pi) in u_row.iter_mut().zip(p_row) {
                        *ui += alpha[k] * pi;
                    }
                }
                return Ok(iteration);
            }
            op.apply::<1>(&s, &mut t);
            let ts = channel_dots::<1>(span, &t, &s);
            let tt = channel_dots::<1>(span, &t, &t);
            omega = std::array::from_fn(|k| ratio(ts[k], tt[k]));
            for (((k, u_row), r_row), ((p_row, s_row), t_row)) in
                rows::<1>(u, span).zip(r.chunks_exact_mut(span)).zip(
                    p.chunks_exact(span)
                        .zip(s.chunks_exact(span))
                        .zip(t.chunks_exact(span)),
                )
            {
                for (((ui, ri), (pi, si)), ti) in u_row
                    .iter_mut()
                    .zip(r_row.iter_mut())
                    .zip(p_row.iter().zip(s_row))
                    .zip(t_row)
                {
                    *ui += alpha[k] * pi + omega[k] * si;
                    *ri = si - omega[k] * ti;
                }
            }
            if converged(&norms(span, r), thresholds) {
                return Ok(iteration);
            }
        }
        Ok(max_iterations)
    }
}

/// The rows of `span` slots of a vector with `N` channels, each with its channel.
fn rows<const N: usize>(x: &mut [f32], span: usize) -> impl Iterator<Item = (usize, &mut [f32])> {
    x.chunks_exact_mut(span)
        .enumerate()
        .map(|(m, row)| (m % N, row))
}

/// `numerator / denominator`, or 0 when that is not a finite number (a channel that has
/// converged exactly).
fn ratio(numerator: f64, denominator: f64) -> f32 {
    let value = numerator / denominator;
    if value.is_finite() {
        value as f32
    } else {
        0.0
    }
}

fn converged<const L: usize>(norms: &[f64; L], thresholds: &[f64; L]) -> bool {
    norms.iter().zip(thresholds).all(|(n, t)| n <= t)
}

/// What the nested start leaves of a cold start's residual, about: `||b - A u|| / ||b||` after
/// it was 0.07 to 0.09 on the channels of the editor's eye. A warm start whose residual is
/// already below this share of `||b||` starts the iteration from it directly (measured on the
/// eye after a drag: the coarse solve took 10-15 ms a channel, more than a conjugate-gradient
/// step, and took the residual from 0.88 to 0.55 only, about 1.5% of `||b||` to 1%).
const NESTED_START_REACH: f64 = 0.1;

/// The unit roundoff of `f32`, `2^-24`.
const F32_ROUNDOFF: f64 = f32::EPSILON as f64 / 2.0;

/// Per channel, the residual norm that storing the solution in `f32` leaves by itself:
/// `2^-24 (8 ||u||_2 + ||b||_2)`, `2^-24` the unit roundoff. The residual of `fl(u)` is about
/// `|| |A| |u| ||` times the roundoff (Higham, "Accuracy and Stability of Numerical
/// Algorithms", 2nd ed., §7.1 and §12.1, the normwise backward error of a computed solution),
/// and `|| |A| |u| ||_2 <= (max d_p + ||W||_2) ||u||_2 <= 8 ||u||_2` for the 5-point operator
/// (diagonal at most 4, a neighbour weight matrix whose row and column sums are at most 4).
///
/// The iteration cannot go below it, whatever it does. A tolerance relative to `||b||` alone
/// asks for less than it on a large grid with few constraints (`||b||` counts only the pixels
/// beside fixed ones, `||u||` grows with the square root of the pixel count): one short curve
/// on a 6000 x 6000 canvas needs a residual of 7e-4, and the floor is 1e-3 there, so the
/// conjugate gradients restarted from the true residual to the iteration limit. A residual at
/// the floor is a solution as accurate as `f32` holds (a pixel is off by a few roundoffs, far
/// below the 8-bit output's step). `u_norms` are the `||u||_2` over the unknowns.
fn rounding_floor(u_norms: &[f64; 1], b_norms: &[f64; 1]) -> [f64; 1] {
    std::array::from_fn(|k| F32_ROUNDOFF * (8.0 * u_norms[k] + b_norms[k]))
}

/// The Euclidean norm of a one-channel vector with rows of `span` slots.
fn norms(span: usize, a: &[f32]) -> [f64; 1] {
    channel_dots::<1>(span, a, a).map(f64::sqrt)
}

/// Per channel, `||b||_2` of the right-hand side `b` (the sum of the fixed neighbours' values
/// at each free pixel), from the constraints; in `f64`. Row by row, a pixel visited only when
/// it is free and has a fixed neighbour (a pass over the flags that vectorises finds them).
fn rhs_norms(grid: Grid, fixed: &[bool], values: &[f32]) -> [f64; 4] {
    let (width, height, channels) = (
        grid.width() as usize,
        grid.height() as usize,
        grid.channels(),
    );
    let mut squares = [0.0f64; 4];
    let mut beside = vec![false; width];
    // The row beyond the border: nothing fixed.
    let outside = vec![false; width];
    for y in 0..height {
        let row = &fixed[y * width..(y + 1) * width];
        let above = if y > 0 {
            &fixed[(y - 1) * width..y * width]
        } else {
            &outside
        };
        let below = if y + 1 < height {
            &fixed[(y + 1) * width..(y + 2) * width]
        } else {
            &outside
        };
        // beside[x]: free, with a fixed neighbour; plain loops over the flags, which vectorise.
        wide(
            #[inline(always)]
            || {
                for (((flag, &at), &a), &b) in beside.iter_mut().zip(row).zip(above).zip(below) {
                    *flag = !at & (a | b);
                }
                for (flag, pair) in beside[1..].iter_mut().zip(row.windows(2)) {
                    *flag |= !pair[1] & pair[0];
                }
                for (flag, pair) in beside.iter_mut().zip(row.windows(2)) {
                    *flag |= !pair[0] & pair[1];
                }
            },
        );
        for x in beside
            .iter()
            .enumerate()
            .filter(|(_, &f)| f)
            .map(|(x, _)| x)
        {
            let index = y * width + x;
            let mut sum = [0.0f64; 4];
            let neighbours = [
                (x > 0).then(|| index - 1),
                (x + 1 < width).then(|| index + 1),
                (y > 0).then(|| index - width),
                (y + 1 < height).then(|| index + width),
            ];
            for q in neighbours.into_iter().flatten().filter(|&q| fixed[q]) {
                for (s, &v) in sum
                    .iter_mut()
                    .zip(&values[q * channels..(q + 1) * channels])
                {
                    *s += f64::from(v);
                }
            }
            for (square, s) in squares.iter_mut().zip(sum) {
                *square += s * s;
            }
        }
    }
    squares.map(f64::sqrt)
}
