//! Solving the diffusion problem: multigrid-preconditioned conjugate gradients on the free
//! pixels, and BiCGSTAB (the method of the XBSC paper) as a baseline.

use crate::constraints::Constraints;
use crate::grid::{try_filled, try_refill, Grid};
use crate::layout::channel_dots;
use crate::multigrid::Hierarchy;
use crate::problem::{validate, Method, Solution, SolveOptions, SolveStats};
use crate::DiffuseError;

/// A solver with its buffers (the multigrid hierarchy and the iteration vectors) for repeated
/// solves of one grid size, as an editor does while the user drags. Memory is linear in the
/// pixel count: about 100 bytes per pixel for RGB, 125 for RGBA.
pub struct Solver {
    grid: Grid,
    hierarchy: Hierarchy,
    rgb: Vectors<3>,
    rgba: Vectors<4>,
}

/// The iteration vectors on the pixels, `N` channels, in the finest level's layout (see
/// [`crate::multigrid::Layout`]).
#[derive(Default)]
struct Vectors<const N: usize> {
    u: Vec<f32>,
    b: Vec<f32>,
    r: Vec<f32>,
    z: Vec<f32>,
    p: Vec<f32>,
    /// One row, for the products of [`Hierarchy::update_direction`].
    row: Vec<f32>,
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

impl Solver {
    /// A solver for `width` x `height` grids with 3 or 4 channels; the size is validated as by
    /// [`Grid::new`]. Buffers are allocated on the first solve.
    pub fn new(width: u32, height: u32, channels: usize) -> Result<Self, DiffuseError> {
        Ok(Solver {
            grid: Grid::new(width, height, channels)?,
            hierarchy: Hierarchy::default(),
            rgb: Vectors::default(),
            rgba: Vectors::default(),
        })
    }

    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// Solves the Laplace equation on the free pixels of `constraints`, channel by channel (all
    /// channels in one pass over memory).
    ///
    /// The discrete problem: for every free pixel `p`, `sum_{q ~ p} (u_p - u_q) = 0` over its
    /// 4-neighbours `q` inside the grid (zero flux through the border), fixed pixels holding
    /// their values. `warm_start` (`width * height * channels` values, e.g. the previous
    /// solution) is the initial guess at the free pixels; without it the iteration starts from 0.
    /// Either way [`Method::Multigrid`] first adds the solution of the first coarse level's
    /// problem for the initial residual (nested iteration), then iterates. With the default
    /// tolerance the ladybug scene takes 2 iterations at 700 x 700 and at 2048 x 2048; with a
    /// short stroke drawn on it, 3 from 0 and 2 from the previous solution. A warm start saves
    /// no more, since the change an edit makes needs about as large a reduction (relative to
    /// the whole right-hand side) as the nested start leaves from 0; [`crate::Resolver::resolve`] saves
    /// more, by solving only the regions the edit touches.
    ///
    /// The system is symmetric positive definite as soon as one pixel is fixed: every 4-connected
    /// region of free pixels then touches a fixed pixel (its neighbours outside it are all fixed,
    /// and it has some unless it is the whole grid). With no fixed pixel any constant solves the
    /// problem, so that is an error, [`DiffuseError::NoFixedPixels`].
    ///
    /// Errors: the constraints were made for another grid, no pixel is fixed, a fixed or
    /// warm-start value is not finite, a warm start of the wrong length, options out of range.
    pub fn solve(
        &mut self,
        constraints: &Constraints,
        options: &SolveOptions,
        warm_start: Option<&[f32]>,
    ) -> Result<Solution, DiffuseError> {
        let grid = self.grid;
        validate(grid, constraints, options, warm_start)?;
        self.hierarchy.build(
            grid.width() as usize,
            grid.height() as usize,
            grid.channels(),
            constraints.fixed_mask(),
        )?;
        let mut stats = SolveStats {
            iterations: 0,
            residual: 0.0,
            converged: true,
            levels: self.hierarchy.depth(),
            fixed_pixels: constraints.fixed_count(),
            free_pixels: grid.pixel_count() - constraints.fixed_count(),
        };
        let values = match grid.channels() {
            3 => self.rgb.solve(
                &mut self.hierarchy,
                constraints,
                options,
                warm_start,
                &mut stats,
            )?,
            _ => self.rgba.solve(
                &mut self.hierarchy,
                constraints,
                options,
                warm_start,
                &mut stats,
            )?,
        };
        if options.method == Method::BiCgStab {
            stats.levels = 1;
        }
        Ok(Solution {
            width: grid.width(),
            height: grid.height(),
            channels: grid.channels(),
            values,
            stats,
        })
    }
}

impl<const N: usize> Vectors<N> {
    /// Solves with `hierarchy` built for `constraints`; fills in `stats` and returns the values.
    fn solve(
        &mut self,
        hierarchy: &mut Hierarchy,
        constraints: &Constraints,
        options: &SolveOptions,
        warm_start: Option<&[f32]>,
        stats: &mut SolveStats,
    ) -> Result<Vec<f32>, DiffuseError> {
        let layout = hierarchy.fine.layout;
        let span = layout.span;
        let cells = layout.len(N);
        for buffer in [
            &mut self.u,
            &mut self.b,
            &mut self.r,
            &mut self.z,
            &mut self.p,
        ] {
            // Every kernel writes all interior cells and none of the padding, which stays 0:
            // a buffer of the right size is reused as it is.
            if buffer.len() != cells {
                try_refill(buffer, cells, 0.0)?;
            }
        }
        try_refill(&mut self.row, span, 0.0)?;
        self.load(hierarchy, constraints, warm_start);

        let b_norm = norms::<N>(span, &self.b).into_iter().fold(0.0f64, f64::max);
        if stats.free_pixels > 0 {
            if b_norm == 0.0 {
                // A nonsingular system with a zero right-hand side: u = 0 exactly.
                self.u.fill(0.0);
            } else {
                let target = f64::from(options.tolerance) * b_norm;
                // The recurrences update the residual rather than recompute it, and in f32 the
                // two drift apart: when a method stops, check the true residual and restart
                // from it if it is still too large. "Too large" is above the tolerance and
                // above what rounding the solution to f32 leaves (see `rounding_floor`).
                let mut iterations = 0;
                // r = b - A u; from a zero start, b itself.
                let mut residual_norms = if warm_start.is_none() {
                    self.r.copy_from_slice(&self.b);
                    norms::<N>(span, &self.b)
                } else {
                    hierarchy.fine.residual::<N>(&self.u, &self.b, &mut self.r)
                };
                // Nested iteration (see `Hierarchy::add_coarse_solution`), for a cold start and
                // for the change a warm start leaves alike.
                let unconverged = residual_norms.iter().any(|&norm| norm > target);
                if options.method == Method::Multigrid && unconverged {
                    hierarchy.add_coarse_solution::<N>(&self.r, &mut self.u);
                    residual_norms = hierarchy.fine.residual::<N>(&self.u, &self.b, &mut self.r);
                }
                let b_norms = norms::<N>(span, &self.b);
                let (residual, converged) = loop {
                    let floor = rounding_floor::<N>(span, &self.u, &b_norms);
                    let thresholds = floor.map(|f| f.max(target));
                    let converged = residual_norms
                        .iter()
                        .zip(&thresholds)
                        .all(|(norm, threshold)| norm <= threshold);
                    if converged || iterations >= options.max_iterations {
                        let residual = residual_norms.into_iter().fold(0.0f64, f64::max);
                        break (residual / b_norm, converged);
                    }
                    let left = options.max_iterations - iterations;
                    iterations += match options.method {
                        Method::Multigrid => self.conjugate_gradients(hierarchy, &thresholds, left),
                        Method::BiCgStab => self.bicgstab(hierarchy, &thresholds, left),
                    };
                    residual_norms = hierarchy.fine.residual::<N>(&self.u, &self.b, &mut self.r);
                };
                stats.iterations = iterations;
                stats.residual = residual;
                stats.converged = converged;
            }
        }

        let grid = constraints.grid();
        let width = grid.width() as usize;
        let mut values = Vec::new();
        values
            .try_reserve_exact(grid.value_count())
            .map_err(|_| DiffuseError::OutOfMemory {
                bytes: grid.value_count() * std::mem::size_of::<f32>(),
            })?;
        // Row by row through a scratch row, so the fresh memory is written once, in order.
        let mut row = try_filled(width * N, 0.0f32)?;
        let fixed_values = constraints.values().chunks_exact(width * N);
        let fixed_rows = constraints.fixed_mask().chunks_exact(width);
        for (y, (fixed_row_values, fixed_row)) in fixed_values.zip(fixed_rows).enumerate() {
            layout.gather_row::<N>(&self.u, y, &mut row);
            for ((out, fixed_value), &is_fixed) in row
                .chunks_exact_mut(N)
                .zip(fixed_row_values.chunks_exact(N))
                .zip(fixed_row)
            {
                if is_fixed {
                    out.copy_from_slice(fixed_value);
                }
            }
            values.extend_from_slice(&row);
        }
        Ok(values)
    }

    /// Fills `b` (the sum of the fixed neighbours' values at each unknown, 0 elsewhere) and the
    /// initial `u` (the warm start or 0 at the unknowns, 0 elsewhere).
    fn load(
        &mut self,
        hierarchy: &Hierarchy,
        constraints: &Constraints,
        warm_start: Option<&[f32]>,
    ) {
        let fine = &hierarchy.fine;
        let layout = fine.layout;
        // f, the fixed values, in r until the iteration starts; `Constraints` keeps 0 at the
        // free pixels, so f is 0 at the unknowns. Since the diagonal is 0 where f is not and
        // the pixels' weights are all 1, (A f)_p at an unknown p is minus the sum of its fixed
        // neighbours' values: b = -A f.
        let f = &mut self.r;
        layout.scatter::<N>(constraints.values(), f);
        fine.apply_negated::<N>(f, &mut self.b);
        match warm_start {
            Some(warm) => {
                layout.scatter::<N>(warm, &mut self.u);
                fine.keep_unknowns::<N>(&mut self.u);
            }
            None => self.u.fill(0.0),
        }
    }

    /// Preconditioned conjugate gradients from `u` with `r = b - A u` not yet small enough, one
    /// independent recurrence per lane; returns the iteration count (at least 1).
    fn conjugate_gradients(
        &mut self,
        hierarchy: &mut Hierarchy,
        thresholds: &[f64; N],
        max_iterations: usize,
    ) -> usize {
        let Vectors {
            u, r, z, p, row, ..
        } = self;
        let mut rz = hierarchy.precondition::<N>(r, z);
        let mut beta = None;
        for iteration in 1..=max_iterations {
            let pq = hierarchy.fine.update_direction::<N>(z, beta, p, row);
            let alpha: [f32; N] = std::array::from_fn(|k| ratio(rz[k], pq[k]));
            // u += alpha p, r -= alpha A p, and the cycle's first half on the new r.
            let r_norm_squared = hierarchy.update_and_smooth::<N>(alpha, p, u, r, z);
            if converged(&r_norm_squared.map(f64::sqrt), thresholds) || iteration == max_iterations
            {
                return iteration;
            }
            let rz_new = hierarchy.finish_cycle::<N>(r, z);
            beta = Some(std::array::from_fn(|k| ratio(rz_new[k], rz[k])));
            rz = rz_new;
        }
        max_iterations
    }

    /// Unpreconditioned BiCGSTAB from `u` with `r = b - A u` not yet small enough, one
    /// independent recurrence per channel; returns the iteration count (at least 1).
    fn bicgstab(
        &mut self,
        hierarchy: &Hierarchy,
        thresholds: &[f64; N],
        max_iterations: usize,
    ) -> usize {
        let Vectors {
            u, r, z: r_hat, p, ..
        } = self;
        let op = &hierarchy.fine;
        let span = op.layout.span;
        let mut v = vec![0.0f32; r.len()];
        let mut s = vec![0.0f32; r.len()];
        let mut t = vec![0.0f32; r.len()];
        r_hat.copy_from_slice(r);
        p.fill(0.0);
        let mut rho = [1.0f64; N];
        let (mut alpha, mut omega) = ([1.0f32; N], [1.0f32; N]);
        // Rows of `span` slots, each of one channel.
        for iteration in 1..=max_iterations {
            let rho_new = channel_dots::<N>(span, r_hat, r);
            let beta: [f32; N] = std::array::from_fn(|k| {
                ratio(rho_new[k], rho[k]) * ratio(f64::from(alpha[k]), f64::from(omega[k]))
            });
            rho = rho_new;
            for ((k, p_row), (r_row, v_row)) in
                rows::<N>(p, span).zip(r.chunks_exact(span).zip(v.chunks_exact(span)))
            {
                for ((pi, ri), vi) in p_row.iter_mut().zip(r_row).zip(v_row) {
                    *pi = ri + beta[k] * (*pi - omega[k] * vi);
                }
            }
            op.apply::<N>(p, &mut v);
            let r_hat_v = channel_dots::<N>(span, r_hat, &v);
            alpha = std::array::from_fn(|k| ratio(rho[k], r_hat_v[k]));
            for ((k, s_row), (r_row, v_row)) in
                rows::<N>(&mut s, span).zip(r.chunks_exact(span).zip(v.chunks_exact(span)))
            {
                for ((si, ri), vi) in s_row.iter_mut().zip(r_row).zip(v_row) {
                    *si = ri - alpha[k] * vi;
                }
            }
            if converged(&norms::<N>(span, &s), thresholds) {
                for ((k, u_row), p_row) in rows::<N>(u, span).zip(p.chunks_exact(span)) {
                    for (ui, pi) in u_row.iter_mut().zip(p_row) {
                        *ui += alpha[k] * pi;
                    }
                }
                return iteration;
            }
            op.apply::<N>(&s, &mut t);
            let ts = channel_dots::<N>(span, &t, &s);
            let tt = channel_dots::<N>(span, &t, &t);
            omega = std::array::from_fn(|k| ratio(ts[k], tt[k]));
            for (((k, u_row), r_row), ((p_row, s_row), t_row)) in
                rows::<N>(u, span).zip(r.chunks_exact_mut(span)).zip(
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
            if converged(&norms::<N>(span, r), thresholds) {
                return iteration;
            }
        }
        max_iterations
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
/// below the 8-bit output's step).
fn rounding_floor<const N: usize>(span: usize, u: &[f32], b_norms: &[f64; N]) -> [f64; N] {
    let u_norms = norms::<N>(span, u);
    std::array::from_fn(|k| F32_ROUNDOFF * (8.0 * u_norms[k] + b_norms[k]))
}

/// Per-channel Euclidean norms of a vector with rows of `span` slots.
fn norms<const N: usize>(span: usize, a: &[f32]) -> [f64; N] {
    channel_dots::<N>(span, a, a).map(f64::sqrt)
}
