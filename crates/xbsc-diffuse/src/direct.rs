//! A direct solve of the same discrete system as [`crate::Solver`]: sparse Cholesky by nested
//! dissection (George, "Nested dissection of a regular finite element mesh", SIAM J. Numer.
//! Anal. 10, 1973) with a multifrontal factorisation (Duff and Reid, ACM TOMS 9, 1983), in
//! `f64`. Exact up to rounding; the reference the iterative solver is tested against.
//!
//! The grid is split recursively by a middle row or column (the separator), which is
//! eliminated after the two halves. Each separator's dense front holds the separator's unknowns
//! and the unknowns just outside its rectangle (which belong to enclosing separators). For an
//! `n`-pixel grid the factor has `O(n log n)` entries and costs `O(n^1.5)` operations: a
//! 700 x 700 grid takes a few seconds and a few hundred MB.

use crate::constraints::Constraints;
use crate::dense::cholesky_in_place;
use crate::grid::try_filled;
use crate::problem::{validate, Solution, SolveOptions, SolveStats};
use crate::DiffuseError;

/// Rectangles with at most this many pixels are eliminated whole.
const LEAF_PIXELS: usize = 32;

/// Solves the diffusion problem of `constraints` exactly (up to `f64` rounding). The errors are
/// those of [`crate::Solver::solve`].
pub fn solve_direct(constraints: &Constraints) -> Result<Solution, DiffuseError> {
    let grid = constraints.grid();
    validate(grid, constraints, &SolveOptions::DEFAULT, None)?;
    let (width, height, channels) = (
        grid.width() as usize,
        grid.height() as usize,
        grid.channels(),
    );
    let fixed = constraints.fixed_mask();
    let fixed_values = constraints.values();
    let unknown: Vec<bool> = fixed.iter().map(|&f| !f).collect();

    let mut system = System {
        width,
        height,
        channels,
        unknown: &unknown,
        rhs: try_filled(grid.pixel_count() * channels, 0.0f64)?,
        position: try_filled(grid.pixel_count(), u32::MAX)?,
        nodes: Vec::new(),
    };
    for y in 0..height {
        for x in 0..width {
            let index = y * width + x;
            if fixed[index] {
                continue;
            }
            for n in system.neighbours(x, y) {
                if fixed[n] {
                    for c in 0..channels {
                        system.rhs[index * channels + c] +=
                            f64::from(fixed_values[n * channels + c]);
                    }
                }
            }
        }
    }
    system.eliminate(Rect {
        x0: 0,
        x1: width,
        y0: 0,
        y1: height,
    })?;

    // Back substitution, enclosing separators first: x_S = L11^-T (y_S - L21^T x_B).
    let mut solution = try_filled(grid.pixel_count() * channels, 0.0f64)?;
    for node in system.nodes.iter().rev() {
        let (m, k) = (node.eliminated.len(), node.boundary.len());
        let mut y = node.forward.clone();
        for (b, &pixel) in node.boundary.iter().enumerate() {
            for i in 0..m {
                let l = node.l21[b * m + i];
                for c in 0..channels {
                    y[i * channels + c] -= l * solution[pixel * channels + c];
                }
            }
        }
        let _ = k;
        for i in (0..m).rev() {
            let pivot = node.l11[i * m + i];
            for c in 0..channels {
                y[i * channels + c] /= pivot;
            }
            for t in 0..i {
                let l = node.l11[i * m + t];
                for c in 0..channels {
                    y[t * channels + c] -= l * y[i * channels + c];
                }
            }
        }
        for (i, &pixel) in node.eliminated.iter().enumerate() {
            solution[pixel * channels..(pixel + 1) * channels]
                .copy_from_slice(&y[i * channels..(i + 1) * channels]);
        }
    }

    let mut values = try_filled(grid.value_count(), 0.0f32)?;
    for (index, out) in values.chunks_exact_mut(channels).enumerate() {
        let range = index * channels..(index + 1) * channels;
        if fixed[index] {
            out.copy_from_slice(&fixed_values[range]);
        } else {
            for (o, &v) in out.iter_mut().zip(&solution[range]) {
                *o = v as f32;
            }
        }
    }
    let free_pixels = grid.pixel_count() - constraints.fixed_count();
    Ok(Solution {
        width: grid.width(),
        height: grid.height(),
        channels,
        values,
        stats: SolveStats {
            iterations: 0,
            residual: 0.0,
            converged: true,
            levels: 0,
            fixed_pixels: constraints.fixed_count(),
            free_pixels,
        },
    })
}

#[derive(Clone, Copy)]
struct Rect {
    x0: usize,
    x1: usize,
    y0: usize,
    y1: usize,
}

impl Rect {
    fn area(&self) -> usize {
        (self.x1 - self.x0) * (self.y1 - self.y0)
    }
}

/// The factor of one front: `eliminated` (m unknowns) then `boundary` (k unknowns).
struct Node {
    eliminated: Vec<usize>,
    boundary: Vec<usize>,
    /// Lower Cholesky factor of the eliminated block, m x m row-major.
    l11: Vec<f64>,
    /// `L21 = F21 L11^-T`, k x m row-major.
    l21: Vec<f64>,
    /// `L11^-1 rhs_S`, m x channels.
    forward: Vec<f64>,
}

/// What a front passes to its parent: the Schur complement on its boundary.
struct Update {
    boundary: Vec<usize>,
    /// k x k row-major.
    matrix: Vec<f64>,
    /// k x channels.
    rhs: Vec<f64>,
}

struct System<'a> {
    width: usize,
    height: usize,
    channels: usize,
    unknown: &'a [bool],
    /// The right-hand side per pixel (sum of the fixed neighbours' values).
    rhs: Vec<f64>,
    /// Position of a pixel in the current front, `u32::MAX` when not in it.
    position: Vec<u32>,
    nodes: Vec<Node>,
}

impl System<'_> {
    fn neighbours(&self, x: usize, y: usize) -> impl Iterator<Item = usize> {
        let (w, h) = (self.width, self.height);
        let index = y * w + x;
        [
            (x > 0).then(|| index - 1),
            (x + 1 < w).then(|| index + 1),
            (y > 0).then(|| index - w),
            (y + 1 < h).then(|| index + w),
        ]
        .into_iter()
        .flatten()
    }

    /// Eliminates every unknown of `rect`, recording the factors in `self.nodes` (children
    /// first), and returns the Schur complement on the unknowns around `rect`.
    fn eliminate(&mut self, rect: Rect) -> Result<Update, DiffuseError> {
        let (eliminated_rect, children) = if rect.area() <= LEAF_PIXELS {
            (rect, Vec::new())
        } else if rect.x1 - rect.x0 >= rect.y1 - rect.y0 {
            let xm = (rect.x0 + rect.x1) / 2;
            (
                Rect {
                    x0: xm,
                    x1: xm + 1,
                    ..rect
                },
                vec![Rect { x1: xm, ..rect }, Rect { x0: xm + 1, ..rect }],
            )
        } else {
            let ym = (rect.y0 + rect.y1) / 2;
            (
                Rect {
                    y0: ym,
                    y1: ym + 1,
                    ..rect
                },
                vec![Rect { y1: ym, ..rect }, Rect { y0: ym + 1, ..rect }],
            )
        };
        let mut updates = Vec::with_capacity(2);
        for child in children {
            if child.area() > 0 {
                updates.push(self.eliminate(child)?);
            }
        }

        let w = self.width;
        let mut eliminated = Vec::new();
        for y in eliminated_rect.y0..eliminated_rect.y1 {
            for x in eliminated_rect.x0..eliminated_rect.x1 {
                if self.unknown[y * w + x] {
                    eliminated.push(y * w + x);
                }
            }
        }
        let mut boundary = Vec::new();
        let mut ring = |x: usize, y: usize| {
            if x < w && y < self.height && self.unknown[y * w + x] {
                boundary.push(y * w + x);
            }
        };
        for y in rect.y0..rect.y1 {
            if rect.x0 > 0 {
                ring(rect.x0 - 1, y);
            }
            ring(rect.x1, y);
        }
        for x in rect.x0..rect.x1 {
            if rect.y0 > 0 {
                ring(x, rect.y0 - 1);
            }
            ring(x, rect.y1);
        }

        let (m, k, channels) = (eliminated.len(), boundary.len(), self.channels);
        for (i, &pixel) in eliminated.iter().chain(&boundary).enumerate() {
            self.position[pixel] = i as u32;
        }
        let mut f11 = try_filled(m * m, 0.0f64)?;
        let mut f21 = try_filled(k * m, 0.0f64)?;
        let mut f22 = try_filled(k * k, 0.0f64)?;
        let mut rhs = try_filled((m + k) * channels, 0.0f64)?;
        for (i, &pixel) in eliminated.iter().enumerate() {
            let (x, y) = (pixel % w, pixel / w);
            f11[i * m + i] += self.neighbours(x, y).count() as f64;
            for q in self.neighbours(x, y) {
                let j = self.position[q];
                if j == u32::MAX || !self.unknown[q] {
                    continue;
                }
                let j = j as usize;
                if j < m {
                    f11[i * m + j] -= 1.0;
                } else {
                    f21[(j - m) * m + i] -= 1.0;
                }
            }
            for c in 0..channels {
                rhs[i * channels + c] += self.rhs[pixel * channels + c];
            }
        }
        for update in &updates {
            let local: Vec<usize> = update
                .boundary
                .iter()
                .map(|&p| self.position[p] as usize)
                .collect();
            let kc = local.len();
            for (a, &i) in local.iter().enumerate() {
                for (b, &j) in local.iter().enumerate() {
                    let value = update.matrix[a * kc + b];
                    match (i < m, j < m) {
                        (true, true) => f11[i * m + j] += value,
                        (false, true) => f21[(i - m) * m + j] += value,
                        (false, false) => f22[(i - m) * k + (j - m)] += value,
                        (true, false) => {} // the upper block mirrors f21
                    }
                }
                for c in 0..channels {
                    rhs[i * channels + c] += update.rhs[a * channels + c];
                }
            }
        }
        for &pixel in eliminated.iter().chain(&boundary) {
            self.position[pixel] = u32::MAX;
        }

        if !cholesky_in_place(&mut f11, m) {
            return Err(DiffuseError::Internal(
                "the diffusion matrix is not positive definite",
            ));
        }
        let l11 = f11;
        // L21 row b: forward substitution against L11.
        let mut l21 = f21;
        for b in 0..k {
            let row = &mut l21[b * m..(b + 1) * m];
            for j in 0..m {
                let lj = &l11[j * m..j * m + j];
                let dot: f64 = row[..j].iter().zip(lj).map(|(p, q)| p * q).sum();
                row[j] = (row[j] - dot) / l11[j * m + j];
            }
        }
        // Schur complement F22 - L21 L21^T.
        for a in 0..k {
            for b in 0..=a {
                let dot: f64 = l21[a * m..(a + 1) * m]
                    .iter()
                    .zip(&l21[b * m..(b + 1) * m])
                    .map(|(p, q)| p * q)
                    .sum();
                f22[a * k + b] -= dot;
                if a != b {
                    f22[b * k + a] = f22[a * k + b];
                }
            }
        }
        // Forward elimination of the right-hand side.
        let (rhs_s, rhs_b) = rhs.split_at_mut(m * channels);
        for i in 0..m {
            for t in 0..i {
                let l = l11[i * m + t];
                for c in 0..channels {
                    rhs_s[i * channels + c] -= l * rhs_s[t * channels + c];
                }
            }
            for c in 0..channels {
                rhs_s[i * channels + c] /= l11[i * m + i];
            }
        }
        for b in 0..k {
            for i in 0..m {
                let l = l21[b * m + i];
                for c in 0..channels {
                    rhs_b[b * channels + c] -= l * rhs_s[i * channels + c];
                }
            }
        }
        let update = Update {
            boundary: boundary.clone(),
            matrix: f22,
            rhs: rhs_b.to_vec(),
        };
        let forward = rhs_s.to_vec();
        self.nodes.push(Node {
            eliminated,
            boundary,
            l11,
            l21,
            forward,
        });
        Ok(update)
    }
}
