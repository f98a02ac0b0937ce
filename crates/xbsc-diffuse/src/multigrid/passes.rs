//! The fused passes over the rows: smoothing with the restriction, the correction with the
//! smoothing, and the conjugate gradients' updates riding along.

use super::kernels::{PRODUCT, RESIDUAL};
use super::operator::Operator;
use super::transfer::restrict_row;
use super::COARSE_CORRECTION_SCALE;
use crate::layout::{row_dot, Layout};
use crate::simd::wide;

/// The red-black sweeps of a pass: how many, and whether the first starts from `x = 0`.
#[derive(Clone, Copy)]
pub(super) struct Sweeps {
    pub(super) count: usize,
    pub(super) zero_start: bool,
}

/// Where a pass restricts its residual to: the next coarser level's layout and right-hand side.
pub(super) struct Restriction<'a> {
    pub(super) layout: &'a Layout,
    pub(super) b: &'a mut [f32],
}

/// The conjugate gradients' update that [`Hierarchy::update_and_smooth`] applies on the way.
pub(super) struct Update<'a, const N: usize> {
    pub(crate) alpha: [f32; N],
    pub(crate) p: &'a [f32],
    pub(crate) u: &'a mut [f32],
}

impl Operator {
    /// Pre-smoothing and restriction in one pass over the rows: the red-black `sweeps`, then
    /// `coarse.b = P^T (b - A x)`. With `update`, each row of `b` first gets the conjugate
    /// gradients' update ([`Operator::update_row`]), and the per-channel `b . b` after it is
    /// returned (0 without). `scratch` holds `N` rows of `span` slots.
    pub(super) fn smooth_and_restrict<const N: usize>(
        &self,
        b: &mut [f32],
        x: &mut [f32],
        sweeps: Sweeps,
        scratch: &mut [f32],
        coarse: Restriction,
        update: Option<Update<N>>,
    ) -> [f64; N] {
        wide(
            #[inline(always)]
            || self.smooth_and_restrict_rows::<N>(b, x, sweeps, scratch, coarse, update),
        )
    }

    #[inline(always)]
    fn smooth_and_restrict_rows<const N: usize>(
        &self,
        b: &mut [f32],
        x: &mut [f32],
        Sweeps {
            count: sweeps,
            zero_start,
        }: Sweeps,
        scratch: &mut [f32],
        Restriction {
            layout: coarse,
            b: coarse_b,
        }: Restriction,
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
    pub(super) fn correct_and_smooth<const N: usize>(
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
    pub(super) fn correct_and_smooth_rows<const N: usize>(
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

    /// `p = z + beta p` (`p = z` without `beta`); returns the per-channel `p . A p`. One
    /// pass: row i of `p` is updated, then row i - 1 of `A p` computed (into `scratch`, a row
    /// of `span` slots) for the product; `A p` is not kept, [`Hierarchy::update_and_smooth`]
    /// computes it again rather than read it from memory.
    pub(crate) fn update_direction<const N: usize>(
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
    pub(super) fn update_direction_rows<const N: usize>(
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
    #[inline(always)]
    pub(super) fn update_row<const N: usize>(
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
