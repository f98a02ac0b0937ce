//! The diffusion problem's types, shared by the iterative solver ([`crate::Solver`]), the
//! incremental one ([`crate::Resolver`]) and the direct one ([`crate::solve_direct`]): the
//! options, what a solve did, the solution, and the checks of the inputs.

use crate::constraints::unit_to_u8;
use crate::constraints::Constraints;
use crate::grid::{try_filled, Grid};
use crate::simd::wide;
use crate::DiffuseError;

/// The iterative method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Conjugate gradients preconditioned by one symmetric multigrid W-cycle per iteration.
    Multigrid,
    /// Unpreconditioned BiCGSTAB (van der Vorst 1992), the solver of the XBSC paper; a baseline.
    BiCgStab,
}

/// How far to solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// Stop when, for every channel `c`, `||b_c - A u_c||_2 <= tolerance * max_k ||b_k||_2`,
    /// where `A` is the 5-point operator on the free pixels and `b` the right-hand side made of
    /// the fixed neighbours' values, or when that residual is down to what rounding the
    /// solution to `f32` leaves, `2^-24 (8 ||u_c||_2 + ||b_c||_2)`, should that be larger (on
    /// large grids with few fixed pixels). Relative, unitless; default `3e-5`, which keeps every free
    /// pixel within 5.3e-4 of the exact discrete solution on the three diffusion-curve test
    /// scenes at 700 x 700, from a zero start and from the previous solution after an edit
    /// (3.7 times under 0.5/255).
    pub tolerance: f32,
    /// Give up after this many iterations (the solution so far is returned, with
    /// `SolveStats::converged == false`). Default 200.
    pub max_iterations: usize,
    /// Default [`Method::Multigrid`].
    pub method: Method,
    /// The channels to solve, bit `c` for channel `c`; default all. The stopping test is
    /// still relative to every channel's `||b||`, so a channel solved alone comes out the same
    /// to the bit as in a solve of all of them: two solvers can share a problem's channels
    /// and put their solutions together (the editor's two workers do). The free pixels of the
    /// channels left out hold 0 in the [`Solution`], and its stats cover the channels solved.
    pub channels: u8,
}

impl SolveOptions {
    pub const DEFAULT: SolveOptions = SolveOptions {
        tolerance: 3e-5,
        max_iterations: 200,
        method: Method::Multigrid,
        channels: SolveOptions::ALL_CHANNELS,
    };

    /// Every channel, in [`SolveOptions::channels`].
    pub const ALL_CHANNELS: u8 = 0b1111;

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

    pub fn with_channels(self, channels: u8) -> Self {
        SolveOptions { channels, ..self }
    }

    /// Whether channel `channel` is solved (see [`SolveOptions::channels`]).
    pub fn solves(&self, channel: usize) -> bool {
        channel < 8 && self.channels & (1 << channel) != 0
    }

    pub(crate) fn validate(&self) -> Result<(), DiffuseError> {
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
    /// Whether the residual reached the tolerance, or the `f32` rounding floor where that is
    /// larger (see [`SolveOptions::tolerance`]; `residual` is then above the tolerance).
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

impl Solution {
    /// The picture as opaque 8-bit RGBA rows, top row first: the first three channels of each
    /// pixel clamped to `0..=1`, times 255 and rounded, and alpha 255 (a fourth channel is not
    /// written). [`DiffuseError::OutOfMemory`] when the image cannot be allocated.
    pub fn to_rgba8(&self) -> Result<Vec<u8>, DiffuseError> {
        let pixels = self.values.len() / self.channels.max(1);
        let mut rgba = try_filled(pixels * 4, 255u8)?;
        for (out, value) in rgba
            .chunks_exact_mut(4)
            .zip(self.values.chunks_exact(self.channels.max(1)))
        {
            for (byte, &v) in out[..3].iter_mut().zip(value) {
                *byte = unit_to_u8(v);
            }
        }
        Ok(rgba)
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
    if (0..grid.channels()).all(|channel| !options.solves(channel)) {
        return Err(DiffuseError::Options(format!(
            "channels {:#06b} selects none of the {} channels of the grid",
            options.channels,
            grid.channels()
        )));
    }
    if constraints.fixed_count() == 0 {
        return Err(DiffuseError::NoFixedPixels);
    }
    let (width, channels) = (grid.width() as usize, grid.channels());
    let fixed = constraints.fixed_mask();
    let fixed_values = constraints.values();
    // Nearly always every value is finite: one pass that vectorises, and the search only when
    // something is not (perhaps at a free pixel, which does not count).
    if !all_finite(fixed_values) {
        for (index, values) in fixed_values.chunks_exact(channels).enumerate() {
            if !fixed[index] {
                continue;
            }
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
        if let Some(position) = (!all_finite(warm))
            .then(|| warm.iter().position(|v| !v.is_finite()))
            .flatten()
        {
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

/// Whether every value is finite: the largest magnitude's bits below those of infinity (NaNs
/// are above), an integer maximum that vectorises.
fn all_finite(values: &[f32]) -> bool {
    let largest = wide(
        #[inline(always)]
        || {
            values
                .iter()
                .map(|v| v.to_bits() & 0x7fff_ffff)
                .fold(0, u32::max)
        },
    );
    largest < f32::INFINITY.to_bits()
}
