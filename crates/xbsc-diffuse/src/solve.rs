//! Solving the diffusion problem: multigrid-preconditioned conjugate gradients on the free
//! pixels, and BiCGSTAB (the method of the XBSC paper) as a baseline.

use crate::constraints::Constraints;
use crate::grid::{try_filled, try_refill, Grid};
use crate::multigrid::{Hierarchy, Lanes};
use crate::DiffuseError;

/// The iterative method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Conjugate gradients preconditioned by one symmetric multigrid cycle per iteration (a
    /// V-cycle at the pixels, W-cycles on the coarse levels).
    Multigrid,
    /// Unpreconditioned BiCGSTAB (van der Vorst 1992), the solver of the XBSC paper; a baseline.
    BiCgStab,
}

/// How far to solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// Stop when, for every channel `c`, `||b_c - A u_c||_2 <= tolerance * max_k ||b_k||_2`,
    /// where `A` is the 5-point operator on the free pixels and `b` the right-hand side made of
    /// the fixed neighbours' values. Relative, unitless; default `3e-5`, which keeps every free
    /// pixel within 1.7e-4 of the exact discrete solution on the three diffusion-curve test
    /// scenes at 700 x 700 (more than 10 times under 0.5/255; `1e-4` saves an iteration on two
    /// of them but leaves up to 5e-4, and a warm start after an edit up to three times more).
    pub tolerance: f32,
    /// Give up after this many iterations (the solution so far is returned, with
    /// `SolveStats::converged == false`). Default 200.
    pub max_iterations: usize,
    /// Default [`Method::Multigrid`].
    pub method: Method,
}

impl SolveOptions {
    pub const DEFAULT: SolveOptions = SolveOptions {
        tolerance: 3e-5,
        max_iterations: 200,
        method: Method::Multigrid,
    };

    pub fn with_tolerance(self, tolerance: f32) -> Self {
        SolveOptions { tolerance, ..self }
    }

    pub fn with_max_iterations(self, max_iterations: usize) -> Self {
        SolveOptions {
            max_iterations,
            ..self
        }
    }

    pub fn with_method(self, method: Method) -> Self {
        SolveOptions { method, ..self }
    }

    fn validate(&self) -> Result<(), DiffuseError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(DiffuseError::Options(format!(
                "tolerance {} must be a number between 0 and 1 (exclusive)",
                self.tolerance
            )));
        }
        if self.max_iterations == 0 {
            return Err(DiffuseError::Options(
                "max_iterations must be at least 1".into(),
            ));
        }
        Ok(())
    }
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions::DEFAULT
    }
}

/// What a solve did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveStats {
    /// Iterations of the method (each multigrid iteration applies one multigrid cycle).
    pub iterations: usize,
    /// The final relative residual `max_c ||b_c - A u_c|| / max_c ||b_c||`, recomputed from the
    /// solution (0 when nothing was free).
    pub residual: f64,
    /// Whether the residual reached the tolerance.
    pub converged: bool,
    /// Multigrid levels (1 for BiCGSTAB).
    pub levels: usize,
    pub fixed_pixels: usize,
    /// The unknowns.
    pub free_pixels: usize,
}

/// The diffused image.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    pub width: u32,
    pub height: u32,
    pub channels: usize,
    /// `channels` interleaved values per pixel, row by row; fixed pixels hold exactly their
    /// fixed values.
    pub values: Vec<f32>,
    pub stats: SolveStats,
}

/// A solver with its buffers (the multigrid hierarchy and the iteration vectors) for repeated
/// solves of one grid size, as an editor does while the user drags. Memory is linear in the
/// pixel count: about 90 bytes per pixel for RGB, 115 for RGBA.
pub struct Solver {
    grid: Grid,
    hierarchy: Hierarchy,
    rgb: Vectors<3>,
    rgba: Vectors<4>,
}

/// The iteration vectors on the pixels (padded layout), one lane per channel.
#[derive(Default)]
struct Vectors<const N: usize> {
    u: Vec<Lanes<N>>,
    b: Vec<Lanes<N>>,
    r: Vec<Lanes<N>>,
    z: Vec<Lanes<N>>,
    p: Vec<Lanes<N>>,
    q: Vec<Lanes<N>>,
    /// One row, for the residual in the cycle.
    row: Vec<Lanes<N>>,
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
    /// tolerance the ladybug scene takes 4 iterations at 700 x 700 and at 2048 x 2048 from 0,
    /// and 4 and 3 from the previous solution after a short stroke is drawn: a warm start saves
    /// little, since the change an edit makes is as large as the coarse start's error.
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
        let cells = hierarchy.fine.cell_count();
        for buffer in [
            &mut self.u,
            &mut self.b,
            &mut self.r,
            &mut self.z,
            &mut self.p,
            &mut self.q,
        ] {
            // Every kernel writes all interior cells and none of the padding, which stays 0:
            // a buffer of the right size is reused as it is.
            if buffer.len() != cells {
                try_refill(buffer, cells, [0.0; N])?;
            }
        }
        try_refill(&mut self.row, hierarchy.fine.stride, [0.0; N])?;
        self.load(hierarchy, constraints, warm_start);

        let b_norm = norms(&self.b).into_iter().fold(0.0f64, f64::max);
        if stats.free_pixels > 0 {
            if b_norm == 0.0 {
                // A nonsingular system with a zero right-hand side: u = 0 exactly.
                self.u.fill([0.0; N]);
            } else {
                let threshold = f64::from(options.tolerance) * b_norm;
                // The recurrences update the residual rather than recompute it, and in f32 the
                // two drift apart: when a method stops, check the true residual and restart
                // from it if it is still too large.
                let mut iterations = 0;
                // r = b - A u; from a zero start, b itself.
                let mut residual_norms = if warm_start.is_none() {
                    self.r.copy_from_slice(&self.b);
                    norms(&self.b)
                } else {
                    hierarchy.fine.residual(&self.u, &self.b, &mut self.r)
                };
                // Nested iteration (see `Hierarchy::add_coarse_solution`), for a cold start and
                // for the change a warm start leaves alike.
                let unconverged = residual_norms.iter().any(|&norm| norm > threshold);
                if options.method == Method::Multigrid && unconverged {
                    hierarchy.add_coarse_solution(&self.r, &mut self.u);
                    residual_norms = hierarchy.fine.residual(&self.u, &self.b, &mut self.r);
                }
                let residual = loop {
                    let residual = residual_norms.into_iter().fold(0.0f64, f64::max);
                    if residual <= threshold || iterations >= options.max_iterations {
                        break residual / b_norm;
                    }
                    let left = options.max_iterations - iterations;
                    iterations += match options.method {
                        Method::Multigrid => self.conjugate_gradients(hierarchy, threshold, left),
                        Method::BiCgStab => self.bicgstab(hierarchy, threshold, left),
                    };
                    residual_norms = hierarchy.fine.residual(&self.u, &self.b, &mut self.r);
                };
                stats.iterations = iterations;
                stats.residual = residual;
                stats.converged = residual <= f64::from(options.tolerance);
            }
        }

        let grid = constraints.grid();
        let width = grid.width() as usize;
        let fixed = constraints.fixed_mask();
        let fixed_values = constraints.values();
        let mut values = try_filled(grid.value_count(), 0.0f32)?;
        let fine = &hierarchy.fine;
        for (y, out_row) in values.chunks_exact_mut(width * N).enumerate() {
            let u_row = &self.u[fine.index(0, y)..fine.index(0, y) + width];
            let start = y * width;
            let fixed_row = &fixed[start..start + width];
            let fixed_row_values = &fixed_values[start * N..(start + width) * N];
            for (((out, u), &is_fixed), fixed_value) in out_row
                .chunks_exact_mut(N)
                .zip(u_row)
                .zip(fixed_row)
                .zip(fixed_row_values.chunks_exact(N))
            {
                for k in 0..N {
                    out[k] = if is_fixed { fixed_value[k] } else { u[k] };
                }
            }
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
        let grid = constraints.grid();
        let (width, height) = (grid.width() as usize, grid.height() as usize);
        let fixed = constraints.fixed_mask();
        let values = constraints.values();
        let value = |n: usize| -> Lanes<N> {
            if fixed[n] {
                std::array::from_fn(|k| values[n * N + k])
            } else {
                [0.0; N]
            }
        };
        for y in 0..height {
            let start = hierarchy.fine.index(0, y);
            for x in 0..width {
                let index = y * width + x;
                let p = start + x;
                if fixed[index] {
                    self.b[p] = [0.0; N];
                    self.u[p] = [0.0; N];
                    continue;
                }
                let mut sum = [0.0f32; N];
                let mut add = |n: usize| {
                    let v = value(n);
                    for k in 0..N {
                        sum[k] += v[k];
                    }
                };
                if x > 0 {
                    add(index - 1);
                }
                if x + 1 < width {
                    add(index + 1);
                }
                if y > 0 {
                    add(index - width);
                }
                if y + 1 < height {
                    add(index + width);
                }
                self.b[p] = sum;
                self.u[p] = match warm_start {
                    Some(warm) => std::array::from_fn(|k| warm[index * N + k]),
                    None => [0.0; N],
                };
            }
        }
    }

    /// Preconditioned conjugate gradients from `u` with `r = b - A u` not yet small enough, one
    /// independent recurrence per lane; returns the iteration count (at least 1).
    fn conjugate_gradients(
        &mut self,
        hierarchy: &mut Hierarchy,
        threshold: f64,
        max_iterations: usize,
    ) -> usize {
        let Vectors {
            u, r, z, p, q, row, ..
        } = self;
        let mut rz = hierarchy.precondition(r, z, row);
        let mut beta = None;
        for iteration in 1..=max_iterations {
            let pq = hierarchy.fine.update_direction_and_apply(z, beta, p, q);
            let alpha: [f32; N] = std::array::from_fn(|k| ratio(rz[k], pq[k]));
            let r_norm_squared = update_solution_and_residual(u, r, p, q, alpha);
            if converged(&r_norm_squared.map(f64::sqrt), threshold) || iteration == max_iterations {
                return iteration;
            }
            let rz_new = hierarchy.precondition(r, z, row);
            beta = Some(std::array::from_fn(|k| ratio(rz_new[k], rz[k])));
            rz = rz_new;
        }
        max_iterations
    }

    /// Unpreconditioned BiCGSTAB from `u` with `r = b - A u` not yet small enough, one
    /// independent recurrence per lane; returns the iteration count (at least 1).
    fn bicgstab(&mut self, hierarchy: &Hierarchy, threshold: f64, max_iterations: usize) -> usize {
        let Vectors {
            u,
            r,
            z: r_hat,
            p,
            q: v,
            ..
        } = self;
        let op = &hierarchy.fine;
        let mut s = vec![[0.0f32; N]; r.len()];
        let mut t = vec![[0.0f32; N]; r.len()];
        r_hat.copy_from_slice(r);
        p.fill([0.0; N]);
        v.fill([0.0; N]);
        let mut rho = [1.0f64; N];
        let (mut alpha, mut omega) = ([1.0f32; N], [1.0f32; N]);
        for iteration in 1..=max_iterations {
            let rho_new = dot(r_hat, r);
            let beta: [f32; N] = std::array::from_fn(|k| {
                ratio(rho_new[k], rho[k]) * ratio(f64::from(alpha[k]), f64::from(omega[k]))
            });
            rho = rho_new;
            for ((pi, ri), vi) in p.iter_mut().zip(r.iter()).zip(v.iter()) {
                for k in 0..N {
                    pi[k] = ri[k] + beta[k] * (pi[k] - omega[k] * vi[k]);
                }
            }
            op.apply(p, v);
            let r_hat_v = dot(r_hat, v);
            alpha = std::array::from_fn(|k| ratio(rho[k], r_hat_v[k]));
            for ((si, ri), vi) in s.iter_mut().zip(r.iter()).zip(v.iter()) {
                for k in 0..N {
                    si[k] = ri[k] - alpha[k] * vi[k];
                }
            }
            if converged(&norms(&s), threshold) {
                for (ui, pi) in u.iter_mut().zip(p.iter()) {
                    for k in 0..N {
                        ui[k] += alpha[k] * pi[k];
                    }
                }
                return iteration;
            }
            op.apply(&s, &mut t);
            let ts = dot(&t, &s);
            let tt = dot(&t, &t);
            omega = std::array::from_fn(|k| ratio(ts[k], tt[k]));
            for (((ui, ri), (pi, si)), ti) in u
                .iter_mut()
                .zip(r.iter_mut())
                .zip(p.iter().zip(s.iter()))
                .zip(t.iter())
            {
                for k in 0..N {
                    ui[k] += alpha[k] * pi[k] + omega[k] * si[k];
                    ri[k] = si[k] - omega[k] * ti[k];
                }
            }
            if converged(&norms(r), threshold) {
                return iteration;
            }
        }
        max_iterations
    }
}

/// Checks the inputs of a solve on `grid` (see [`Solver::solve`] for the errors).
pub(crate) fn validate(
    grid: Grid,
    constraints: &Constraints,
    options: &SolveOptions,
    warm_start: Option<&[f32]>,
) -> Result<(), DiffuseError> {
    if constraints.grid() != grid {
        return Err(DiffuseError::GridMismatch {
            solver: (grid.width(), grid.height(), grid.channels()),
            constraints: (
                constraints.width(),
                constraints.height(),
                constraints.channels(),
            ),
        });
    }
    options.validate()?;
    if constraints.fixed_count() == 0 {
        return Err(DiffuseError::NoFixedPixels);
    }
    let (width, channels) = (grid.width() as usize, grid.channels());
    let fixed = constraints.fixed_mask();
    let fixed_values = constraints.values();
    for (index, values) in fixed_values.chunks_exact(channels).enumerate() {
        if fixed[index] {
            if let Some(channel) = values.iter().position(|v| !v.is_finite()) {
                return Err(DiffuseError::NonFiniteValue {
                    x: (index % width) as u32,
                    y: (index / width) as u32,
                    channel,
                });
            }
        }
    }
    if let Some(warm) = warm_start {
        if warm.len() != grid.value_count() {
            return Err(DiffuseError::Length {
                what: "warm start",
                expected: grid.value_count(),
                got: warm.len(),
            });
        }
        if let Some(position) = warm.iter().position(|v| !v.is_finite()) {
            let index = position / channels;
            return Err(DiffuseError::NonFiniteWarmStart {
                x: (index % width) as u32,
                y: (index / width) as u32,
                channel: position % channels,
            });
        }
    }
    Ok(())
}

/// Cells between `f64` accumulations of the `f32` partial sums.
const CHUNK: usize = 1024;

/// Floats in one SIMD-friendly group: whole cells of 3 or of 4 lanes (4 or 3 cells).
const WIDE: usize = 12;

/// `u += alpha p`, `r -= alpha q` per lane; returns the per-lane `r . r` after the update.
///
/// On the flat arrays in groups of [`WIDE`] floats, `alpha` repeated along a group, so the
/// compiler uses full-width SIMD whatever the lane count.
fn update_solution_and_residual<const N: usize>(
    u: &mut [Lanes<N>],
    r: &mut [Lanes<N>],
    p: &[Lanes<N>],
    q: &[Lanes<N>],
    alpha: [f32; N],
) -> [f64; N] {
    let alpha_wide: [f32; WIDE] = std::array::from_fn(|j| alpha[j % N]);
    let mut total = [0.0f64; N];
    for (((uc, rc), pc), qc) in u
        .chunks_mut(CHUNK)
        .zip(r.chunks_mut(CHUNK))
        .zip(p.chunks(CHUNK))
        .zip(q.chunks(CHUNK))
    {
        let (uc, rc) = (uc.as_flattened_mut(), rc.as_flattened_mut());
        let (pc, qc) = (pc.as_flattened(), qc.as_flattened());
        let mut partial = [0.0f32; WIDE];
        let mut groups = uc
            .chunks_exact_mut(WIDE)
            .zip(rc.chunks_exact_mut(WIDE))
            .zip(pc.chunks_exact(WIDE).zip(qc.chunks_exact(WIDE)));
        for ((ug, rg), (pg, qg)) in &mut groups {
            // Fixed-size groups, so the loop below is straight-line SIMD code.
            let ug: &mut [f32; WIDE] = ug.try_into().expect("a whole group");
            let rg: &mut [f32; WIDE] = rg.try_into().expect("a whole group");
            let pg: &[f32; WIDE] = pg.try_into().expect("a whole group");
            let qg: &[f32; WIDE] = qg.try_into().expect("a whole group");
            *ug = std::array::from_fn(|j| ug[j] + alpha_wide[j] * pg[j]);
            let residual: [f32; WIDE] = std::array::from_fn(|j| rg[j] - alpha_wide[j] * qg[j]);
            *rg = residual;
            partial = std::array::from_fn(|j| partial[j] + residual[j] * residual[j]);
        }
        // The cells past the last whole group (fewer than WIDE floats, a whole number of cells).
        let done = uc.len() / WIDE * WIDE;
        for j in done..uc.len() {
            uc[j] += alpha_wide[j % WIDE] * pc[j];
            rc[j] -= alpha_wide[j % WIDE] * qc[j];
            partial[j % WIDE] += rc[j] * rc[j];
        }
        for (j, value) in partial.iter().enumerate() {
            total[j % N] += f64::from(*value);
        }
    }
    total
}

/// `numerator / denominator`, or 0 when that is not a finite number (a lane that has converged
/// exactly).
fn ratio(numerator: f64, denominator: f64) -> f32 {
    let value = numerator / denominator;
    if value.is_finite() {
        value as f32
    } else {
        0.0
    }
}

fn converged<const L: usize>(norms: &[f64; L], threshold: f64) -> bool {
    norms.iter().all(|&n| n <= threshold)
}

/// Per-lane dot product, accumulated in `f64` over chunks of `f32` sums.
fn dot<const L: usize>(a: &[Lanes<L>], b: &[Lanes<L>]) -> [f64; L] {
    let mut total = [0.0f64; L];
    for (ac, bc) in a.chunks(CHUNK).zip(b.chunks(CHUNK)) {
        let mut partial = [0.0f32; L];
        for (x, y) in ac.iter().zip(bc) {
            for k in 0..L {
                partial[k] += x[k] * y[k];
            }
        }
        for k in 0..L {
            total[k] += f64::from(partial[k]);
        }
    }
    total
}

/// Per-lane Euclidean norms.
fn norms<const L: usize>(a: &[Lanes<L>]) -> [f64; L] {
    dot(a, a).map(f64::sqrt)
}
