//! Solving again after an edit ([`Resolver::resolve`]): only the free regions the edit touches.
//!
//! The free pixels fall into regions, the 4-connected sets of free pixels, and each region's
//! solution depends on nothing but the fixed pixels around it: the discrete Laplace equation
//! couples a free pixel to its neighbours only, and the neighbours of a region that are not in
//! it are fixed. So after an edit (pixels fixed, freed or given other colours), a region that
//! contains no changed pixel and borders none has exactly its previous solution. Diffusion
//! curves often close up into many regions (the ladybug's constraints at 700 x 700 have 28); a
//! short stroke drawn on one touches one or two of them, and only their bounding box is solved
//! again, as a problem of its own in which every pixel outside them is fixed.
//!
//! That is exact only when the previous solution was converged; otherwise, or when the touched
//! regions span most of the grid, `resolve` solves the whole grid, warm-started.

use crate::constraints::Constraints;
use crate::grid::{try_copy, try_filled, Grid};
use crate::problem::{validate, Solution, SolveOptions, SolveStats};
use crate::solve::Solver;
use crate::DiffuseError;

/// Above this share of the grid's pixels, the touched regions' bounding box is not worth a
/// problem of its own: the whole grid is solved, warm-started.
const MAX_REGION_SHARE: f64 = 0.5;

/// A [`Solver`] and the problem it solved last, for solving again after an edit, as an editor
/// does while the user drags: [`Resolver::resolve`].
pub struct Resolver {
    solver: Solver,
    last: Option<LastSolve>,
}

/// What [`Resolver::resolve`] keeps of the problem it solved last.
#[derive(Clone, Debug, Default)]
struct LastSolve {
    fixed: Vec<bool>,
    /// The fixed values, as [`Constraints::values`] holds them.
    values: Vec<f32>,
    solution: Vec<f32>,
    stats: Option<SolveStats>,
}

/// The pixels to solve again: the touched regions and their bounding box, widened by the one
/// pixel of fixed border around them.
struct Touched {
    /// 1 at the pixels of the touched regions.
    member: Vec<u8>,
    /// `(x0, y0, x1, y1)`, inclusive; `None` when no free pixel is touched.
    bounds: Option<(usize, usize, usize, usize)>,
}

impl Resolver {
    /// A resolver for `width` x `height` grids with 3 or 4 channels (see [`Solver::new`]).
    pub fn new(width: u32, height: u32, channels: usize) -> Result<Self, DiffuseError> {
        Ok(Resolver {
            solver: Solver::new(width, height, channels)?,
            last: None,
        })
    }

    pub fn grid(&self) -> Grid {
        self.solver.grid()
    }

    /// Solves `constraints` after an edit of the problem this resolver solved last: only the free regions that the edit touches are solved again (see the module
    /// documentation), starting from the previous solution; the result is what
    /// [`Solver::solve`] would give, to the same tolerance. Without such a previous solution,
    /// or when it had not converged, this is `solve` warm-started from it, or cold.
    ///
    /// The stats' iterations, residual and levels are those of the problem solved: the
    /// touched regions' box, or the whole grid. Keeps a copy of the constraints and the
    /// solution (about 25 bytes a pixel for RGB) for the next call; [`Resolver::forget`] drops
    /// them.
    pub fn resolve(
        &mut self,
        constraints: &Constraints,
        options: &SolveOptions,
    ) -> Result<Solution, DiffuseError> {
        let last = self.last.take();
        let exact_start = last
            .as_ref()
            .filter(|last| last.stats.is_some_and(|stats| stats.converged));
        let solution = match exact_start {
            Some(last) => {
                validate(self.grid(), constraints, options, None)?;
                self.solve_touched(constraints, options, last)?
            }
            None => {
                let warm = last
                    .as_ref()
                    .map(|last| last.solution.as_slice())
                    .filter(|solution| solution.len() == constraints.values().len());
                self.solver.solve(constraints, options, warm)?
            }
        };
        // Into the last buffers when they fit: fresh ones of this size cost page faults.
        let mut kept = last.unwrap_or_default();
        try_copy(&mut kept.fixed, constraints.fixed_mask())?;
        try_copy(&mut kept.values, constraints.values())?;
        try_copy(&mut kept.solution, &solution.values)?;
        kept.stats = Some(solution.stats);
        self.last = Some(kept);
        Ok(solution)
    }

    /// Puts channel `channel` of another solve of the last problem (`plane`: its values, one a
    /// pixel, row by row, the fixed pixels' included) into the last solution, which that
    /// solve's [`SolveOptions::channels`] left out here, with whether it converged: two
    /// resolvers that share a problem's channels and adopt each other's keep the same last
    /// solution as one resolver solving all of them, so their next solves are the same too.
    ///
    /// Errors: no last solution, a channel the grid does not have, a plane of another size.
    pub fn adopt_channel(
        &mut self,
        channel: usize,
        plane: &[f32],
        converged: bool,
    ) -> Result<(), DiffuseError> {
        let grid = self.grid();
        let channels = grid.channels();
        let Some(last) = self.last.as_mut() else {
            return Err(DiffuseError::Options(
                "no solve to adopt a channel into: resolve the problem first".into(),
            ));
        };
        if channel >= channels {
            return Err(DiffuseError::Options(format!(
                "channel {channel} is not one of the grid's {channels}"
            )));
        }
        if plane.len() != grid.pixel_count() {
            return Err(DiffuseError::Length {
                what: "adopted channel",
                expected: grid.pixel_count(),
                got: plane.len(),
            });
        }
        for (cell, &value) in last.solution.chunks_exact_mut(channels).zip(plane) {
            cell[channel] = value;
        }
        if let Some(stats) = &mut last.stats {
            stats.converged &= converged;
        }
        Ok(())
    }

    /// Forgets the previous solution that [`Resolver::resolve`] starts from.
    pub fn forget(&mut self) {
        self.last = None;
    }

    fn solve_touched(
        &mut self,
        constraints: &Constraints,
        options: &SolveOptions,
        last: &LastSolve,
    ) -> Result<Solution, DiffuseError> {
        let grid = self.grid();
        let (width, height, channels) = (
            grid.width() as usize,
            grid.height() as usize,
            grid.channels(),
        );
        let changed = changed_pixels(last, constraints, channels);
        let pixel_count = width * height;
        let Some(touched) = touched_regions(constraints, &changed, width, height)? else {
            return self
                .solver
                .solve(constraints, options, Some(&last.solution));
        };

        let mut values = Vec::new();
        try_copy(&mut values, &last.solution)?;
        let fixed = constraints.fixed_mask();
        let fixed_values = constraints.values();
        for &index in &changed {
            if fixed[index] {
                let cells = index * channels..(index + 1) * channels;
                values[cells.clone()].copy_from_slice(&fixed_values[cells]);
            }
        }
        // With no free pixel to solve again, the solution is the last one, and so is its
        // residual.
        let mut stats = SolveStats {
            iterations: 0,
            residual: last.stats.map_or(0.0, |stats| stats.residual),
            converged: true,
            levels: 0,
            fixed_pixels: constraints.fixed_count(),
            free_pixels: pixel_count - constraints.fixed_count(),
        };
        if let Some((x0, y0, x1, y1)) = touched.bounds {
            let (box_width, box_height) = (x1 + 1 - x0, y1 + 1 - y0);
            // The box as a problem of its own: the touched regions free, every other pixel
            // fixed (at its fixed value, or at its unchanged solution, which the touched
            // regions do not see: fixed pixels part them).
            let mut sub = Constraints::new(box_width as u32, box_height as u32, channels)?;
            let mut start = try_filled(box_width * box_height * channels, 0.0f32)?;
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let index = y * width + x;
                    let cells = index * channels..(index + 1) * channels;
                    let (sx, sy) = ((x - x0) as u32, (y - y0) as u32);
                    let sub_index = (y - y0) * box_width + (x - x0);
                    if touched.member[index] == 1 {
                        start[sub_index * channels..(sub_index + 1) * channels]
                            .copy_from_slice(&values[cells]);
                    } else {
                        sub.set_fixed(sx, sy, &values[cells]);
                    }
                }
            }
            let mut solver = Solver::new(box_width as u32, box_height as u32, channels)?;
            let solved = solver.solve(&sub, options, Some(&start))?;
            for y in y0..=y1 {
                let row = (y - y0) * box_width * channels;
                let source = &solved.values[row..row + box_width * channels];
                let target = (y * width + x0) * channels;
                values[target..target + box_width * channels].copy_from_slice(source);
            }
            stats = SolveStats {
                fixed_pixels: stats.fixed_pixels,
                free_pixels: stats.free_pixels,
                ..solved.stats
            };
        }
        Ok(Solution {
            width: grid.width(),
            height: grid.height(),
            channels,
            values,
            stats,
        })
    }
}

/// The pixels whose constraint changed: fixed or freed, or fixed at another value.
fn changed_pixels(last: &LastSolve, constraints: &Constraints, channels: usize) -> Vec<usize> {
    let (fixed, values) = (constraints.fixed_mask(), constraints.values());
    let mut changed = Vec::new();
    for (index, (&was, &is)) in last.fixed.iter().zip(fixed).enumerate() {
        let cells = index * channels..(index + 1) * channels;
        if was != is || (is && last.values[cells.clone()] != values[cells]) {
            changed.push(index);
        }
    }
    changed
}

/// The free regions of `constraints` that contain or border a changed pixel, by flood fill;
/// `None` as soon as their bounding box holds more than [`MAX_REGION_SHARE`] of the grid (the
/// whole grid is solved then, and the rest of the fill would be wasted: the editor's eye has
/// one background region over most of its pixels, which every drag touches).
fn touched_regions(
    constraints: &Constraints,
    changed: &[usize],
    width: usize,
    height: usize,
) -> Result<Option<Touched>, DiffuseError> {
    let most = MAX_REGION_SHARE * (width * height) as f64;
    let fixed = constraints.fixed_mask();
    let mut member = try_filled(width * height, 0u8)?;
    let mut stack: Vec<usize> = Vec::new();
    let neighbours = |index: usize| {
        let (x, y) = (index % width, index / width);
        [
            (x > 0).then(|| index - 1),
            (x + 1 < width).then(|| index + 1),
            (y > 0).then(|| index - width),
            (y + 1 < height).then(|| index + width),
        ]
    };
    let visit = |index: usize, member: &mut Vec<u8>, stack: &mut Vec<usize>| {
        if !fixed[index] && member[index] == 0 {
            member[index] = 1;
            stack.push(index);
        }
    };
    for &index in changed {
        visit(index, &mut member, &mut stack);
        for neighbour in neighbours(index).into_iter().flatten() {
            visit(neighbour, &mut member, &mut stack);
        }
    }
    let mut bounds: Option<(usize, usize, usize, usize)> = None;
    while let Some(index) = stack.pop() {
        let (x, y) = (index % width, index / width);
        let (x0, y0, x1, y1) = match bounds {
            None => (x, y, x, y),
            Some((x0, y0, x1, y1)) => (x0.min(x), y0.min(y), x1.max(x), y1.max(y)),
        };
        // The box with its fixed border, as below.
        let (bx, by) = (
            (x1 + 1).min(width - 1) + 1 - x0.saturating_sub(1),
            (y1 + 1).min(height - 1) + 1 - y0.saturating_sub(1),
        );
        if (bx * by) as f64 > most {
            return Ok(None);
        }
        bounds = Some((x0, y0, x1, y1));
        for neighbour in neighbours(index).into_iter().flatten() {
            visit(neighbour, &mut member, &mut stack);
        }
    }
    // With the fixed border around the regions, for the box's problem.
    let bounds = bounds.map(|(x0, y0, x1, y1)| {
        (
            x0.saturating_sub(1),
            y0.saturating_sub(1),
            (x1 + 1).min(width - 1),
            (y1 + 1).min(height - 1),
        )
    });
    Ok(Some(Touched { member, bounds }))
}
