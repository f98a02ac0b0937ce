//! Diffusion of colours on a pixel grid: the Laplace equation with fixed pixels, as in diffusion
//! curves (Orzan, Bousseau, Winnemöller, Barla, Thollot, Salesin, "Diffusion Curves: A Vector
//! Representation for Smooth-Shaded Images", SIGGRAPH 2008).
//!
//! Curves carry colours on their two sides; [`Constraints::draw_polyline`] turns them into fixed
//! pixels; [`solve`] fills every other pixel with the solution of the discrete Laplace equation
//! (the 5-point stencil, zero flux through the image border), per colour channel, by conjugate
//! gradients preconditioned with a multigrid W-cycle whose coarse levels keep the thin fixed
//! curves (Galerkin coarsening, see [`Solver`]); [`solve_owned`] is the one-shot solve that
//! writes the solution over the constraints' own values. A [`Solver`] keeps its buffers for
//! repeated solves and takes a warm start; after an edit, a [`Resolver`] solves again only the
//! free regions the edit touches. [`solve_direct`] solves the same system exactly (sparse
//! Cholesky), the reference of the tests; [`Method::BiCgStab`] is the XBSC paper's method, a
//! baseline for the benchmarks.
//!
//! The crate is generic: it knows nothing of strokes or files. No I/O, no clocks. On native
//! builds the colour channels are solved side by side on rayon's pool (the result is the same
//! to the bit for any thread count); the WebAssembly build has one thread.

pub mod banded;
mod constraints;
mod dense;
mod direct;
mod error;
mod grid;
mod layout;
mod multigrid;
mod parallel;
mod problem;
mod resolve;
mod simd;
mod solve;

pub use constraints::{unit_to_u8, Constraints, PixelBox, BAND_HALF_WIDTH};
pub use direct::solve_direct;
pub use error::DiffuseError;
pub use grid::{Grid, MAX_PIXELS};
pub use problem::{Method, Solution, SolveOptions, SolveStats};
pub use resolve::Resolver;
pub use solve::{
    channels_side_by_side, solutions_kept, solve, solve_owned, solve_owned_to_rgba8, Solver,
    SIDE_BY_SIDE_MAX_PIXELS,
};
