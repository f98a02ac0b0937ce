//! The fused passes over the rows: smoothing with the restriction, the correction with the
//! smoothing, and the conjugate gradients' updates riding along; each in two bands of rows
//! side by side and the seam between them (see [`Rows`]).

use super::kernels::{PRODUCT, RESIDUAL};
use super::operator::Operator;
use super::transfer::{restrict_fine_row, restrict_row, Interpolation};
use super::COARSE_CORRECTION_SCALE;
use crate::grid::try_refill;
use crate::layout::{row_dot, Layout};
use crate::parallel::join;
use crate::simd::wide;
use crate::DiffuseError;
use std::ops::Range;

/// Levels with fewer rows run a pass in one part: two bands would cost more to start than
/// they save.
pub(super) const BAND_MIN_ROWS: usize = 128;

/// [`BAND_MIN_ROWS`], which the tests can change to compare a pass in bands with one in a
/// single part.
fn band_min_rows() -> usize {
    #[cfg(test)]
    {
        super::tests::BAND_MIN_ROWS.with(std::cell::Cell::get)
    }
    #[cfg(not(test))]
    {
        BAND_MIN_ROWS
    }
}

/// The rows a part of a pass covers.
///
/// A pass is a wavefront of `L + 1` stages: its step `i` applies stage `s` to padded row
/// `i - s`, for `s = 0..=L` in that order, and stage `s` of a row reads the rows above and
/// below it as stage `s - 1` left them (a red-black half-sweep reads its neighbours of the
/// other colour, which the half-sweep before relaxed). On a level of at least
/// [`BAND_MIN_ROWS`] rows a pass runs as three parts around an even seam row `m`: stage `s`
/// of [`Rows::Above`] covers the rows `1..m - 1 - s`, of [`Rows::Below`] the rows
/// `m + 1 + s..=height`, and the two run side by side; [`Rows::Seam`] then covers the
/// rest, `m - 1 - s..m + 1 + s`. Each part's boundary moves one row a stage, so every row a
/// stage reads was left by the stage before and not yet overwritten, by its own part or, in
/// the seam, by the parts before; the two bands read and write no slot in common (the upper
/// one writes up to row `m - 2` and reads row `m - 1`, the lower one writes from row `m + 1`
/// and reads row `m`). So every cell is computed from the same values as in one wavefront
/// over all rows, and the per-row sums are kept by colour row and added in row order
/// afterwards: the results are the same to the bit, on one thread or two. The seam row is
/// even and the stage counts are even, so the bands' restrictions start and end at the
/// blocks of the coarse level.
#[derive(Clone, Copy)]
pub(super) enum Rows {
    All,
    Above(usize),
    Below(usize),
    Seam(usize),
}

impl Rows {
    /// The seam row of a pass of `stages + 1` stages over a level `height` rows high, if it
    /// runs in bands.
    fn seam(height: usize, stages: usize) -> Option<usize> {
        (height >= band_min_rows().max(4 * stages + 8)).then_some((height / 2 + 1) & !1)
    }

    /// The padded rows that stage `stage` covers, of a level `height` rows high.
    #[inline(always)]
    fn stage(self, stage: usize, height: usize) -> Range<usize> {
        match self {
            Rows::All => 1..height + 1,
            Rows::Above(m) => 1..m - 1 - stage,
            Rows::Below(m) => m + 1 + stage..height + 1,
            Rows::Seam(m) => m - 1 - stage..m + 1 + stage,
        }
    }

    /// `op(stage, row)` for the stages `0..=stages` of the part's rows, in wavefront order.
    #[inline(always)]
    fn each(self, stages: usize, height: usize, mut op: impl FnMut(usize, usize)) {
        let first = self.stage(0, height).start;
        let last = (0..=stages)
            .map(|s| self.stage(s, height).end + s)
            .max()
            .unwrap_or(first);
        for i in first..last {
            for stage in 0..=stages {
                let Some(row) = i.checked_sub(stage) else {
                    break;
                };
                if self.stage(stage, height).contains(&row) {
                    op(stage, row);
                }
            }
        }
    }
}

/// How many sums a pass keeps per colour row: `p . A p`, `r . A p` and `A p . A p` in
/// [`Operator::update_direction`].
const SUM_ARRAYS: usize = 3;

/// A pass's scratch for one level: rows for the kernels, for each of the two bands, and
/// the per-colour-row sums of its products.
#[derive(Default)]
pub(crate) struct Scratch {
    /// Two halves of `N + 1` rows of `span` slots, one for each band.
    rows: Vec<f32>,
    /// [`SUM_ARRAYS`] arrays of one sum per colour row of a vector (`2 N (height + 2)` each).
    sums: Vec<f32>,
    /// Whether the passes run in bands ([`Rows`]), on levels high enough.
    bands: bool,
}

impl Scratch {
    /// Sizes the scratch for `layout` and `channels` channels, reusing what it has; the passes
    /// run in bands with `bands` (worth it when a thread is free to take the second band).
    pub(crate) fn fit(
        &mut self,
        layout: &Layout,
        channels: usize,
        bands: bool,
    ) -> Result<(), DiffuseError> {
        self.bands = bands;
        let rows = 2 * (channels + 1) * layout.span;
        if self.rows.len() != rows {
            try_refill(&mut self.rows, rows, 0.0)?;
        }
        let sums = SUM_ARRAYS * layout.len(channels) / layout.span;
        if self.sums.len() != sums {
            try_refill(&mut self.sums, sums, 0.0)?;
        }
        Ok(())
    }

    /// The sums array `index` of the last pass.
    fn sums(&self, index: usize) -> &[f32] {
        let len = self.sums.len() / SUM_ARRAYS;
        &self.sums[index * len..(index + 1) * len]
    }
}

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

/// The slots of the vectors that a part of a pass writes, each from its `base` on.
struct Part<'a> {
    rows: Rows,
    /// The slot of the level's vectors where `x`, `b` and `u` start.
    base: usize,
    x: &'a mut [f32],
    b: &'a mut [f32],
    /// The conjugate gradients' solution, when the pass updates it.
    u: &'a mut [f32],
    /// The coarse right-hand side from the slot `coarse_base` on.
    coarse_b: &'a mut [f32],
    coarse_base: usize,
    scratch: &'a mut [f32],
    /// The [`SUM_ARRAYS`] arrays of sums of the colour rows, each from `base / span` on.
    sums: [&'a mut [f32]; SUM_ARRAYS],
}

/// The vectors of a pass in their three parts ([`Rows`]): the two bands, each with its own
/// slots, which run side by side, then the seam with all of them. `[x, b, u]` (`b` and `u`
/// empty when unused) are vectors of the level, `coarse_b` (empty when unused) of the coarser
/// level `coarse`.
fn in_parts<const N: usize>(
    layout: &Layout,
    stages: usize,
    [x, b, u]: [&mut [f32]; 3],
    coarse: Option<(&Layout, &mut [f32])>,
    scratch: &mut Scratch,
    part: impl Fn(Part) + Sync,
) {
    let span = layout.span;
    let len = scratch.sums.len() / SUM_ARRAYS;
    let mut arrays = scratch.sums.chunks_exact_mut(len);
    let mut sums: [&mut [f32]; SUM_ARRAYS] =
        std::array::from_fn(|_| arrays.next().expect("SUM_ARRAYS arrays"));
    let half = scratch.rows.len() / 2;
    let (rows, other_rows) = scratch.rows.split_at_mut(half);
    let (coarse_layout, coarse_b) = match coarse {
        Some((layout, b)) => (Some(layout), b),
        None => (None, &mut [][..]),
    };
    let seam = scratch.bands.then(|| Rows::seam(layout.height, stages));
    // Without a seam the pass runs over all rows at once; with one, the bands above and below
    // it side by side, then the seam's rows.
    let rows_left = match seam.flatten() {
        None => Rows::All,
        Some(m) => {
            let cut = layout.grid_row(N, m);
            // An empty vector (one the pass does not use) in two empty parts.
            fn split(v: &mut [f32], cut: usize) -> (&mut [f32], &mut [f32]) {
                let at = cut.min(v.len());
                v.split_at_mut(at)
            }
            let ((x0, x1), (b0, b1), (u0, u1)) = (
                split(&mut *x, cut),
                split(&mut *b, cut),
                split(&mut *u, cut),
            );
            // The coarse rows of the blocks above and below the seam's restriction.
            let (c0, c1, coarse_base) = match coarse_layout {
                Some(coarse) => {
                    let upper_end = coarse.grid_row(N, (m - 1 - stages) / 2 + 1);
                    let lower_start = coarse.grid_row(N, (m + stages) / 2 + 1);
                    let (upper, rest) = coarse_b.split_at_mut(upper_end);
                    (upper, &mut rest[lower_start - upper_end..], lower_start)
                }
                None => (&mut [][..], &mut [][..], 0),
            };
            let sum_cut = cut / span;
            let [(s0, s1), (t0, t1), (v0, v1)] = sums.each_mut().map(|s| s.split_at_mut(sum_cut));
            let upper = Part {
                rows: Rows::Above(m),
                base: 0,
                x: x0,
                b: b0,
                u: u0,
                coarse_b: c0,
                coarse_base: 0,
                scratch: &mut *rows,
                sums: [s0, t0, v0],
            };
            let lower = Part {
                rows: Rows::Below(m),
                base: cut,
                x: x1,
                b: b1,
                u: u1,
                coarse_b: c1,
                coarse_base,
                scratch: other_rows,
                sums: [s1, t1, v1],
            };
            join(|| part(upper), || part(lower));
            Rows::Seam(m)
        }
    };
    part(Part {
        rows: rows_left,
        base: 0,
        x,
        b,
        u,
        coarse_b,
        coarse_base: 0,
        scratch: rows,
        sums,
    });
}

/// Per channel, the sums of `sums` (one a colour row of a vector of `N` channels of
/// `layout`) over the rows `1..=height`, in row order.
fn channel_sums<const N: usize>(layout: &Layout, sums: &[f32]) -> [f64; N] {
    let mut total = [0.0f64; N];
    let rows = 2 * N * layout.height;
    for (m, &sum) in sums[2 * N..2 * N + rows].iter().enumerate() {
        total[m % N] += f64::from(sum);
    }
    total
}

impl Operator {
    /// Pre-smoothing and restriction in one pass over the rows: the red-black `sweeps`, then
    /// `coarse.b = P^T (b - A x)`. With `update`, each row of `b` first gets the conjugate
    /// gradients' update ([`Operator::update_row`]), and the per-channel `b . b` after it is
    /// returned (0 without).
    pub(super) fn smooth_and_restrict<const N: usize>(
        &self,
        b: &mut [f32],
        x: &mut [f32],
        sweeps: Sweeps,
        scratch: &mut Scratch,
        coarse: Restriction,
        update: Option<Update<N>>,
    ) -> [f64; N] {
        let stages = 2 * sweeps.count;
        let (alpha, p, u) = match update {
            Some(Update { alpha, p, u }) => (Some(alpha), p, u),
            None => (None, &[][..], &mut [][..]),
        };
        let coarse_part = Some((coarse.layout, &mut *coarse.b));
        in_parts::<N>(
            &self.layout,
            stages,
            [x, b, u],
            coarse_part,
            scratch,
            |part| {
                wide(
                    #[inline(always)]
                    || self.smooth_and_restrict_part::<N>(part, sweeps, coarse.layout, alpha, p),
                )
            },
        );
        match alpha {
            Some(_) => channel_sums::<N>(&self.layout, scratch.sums(0)),
            None => [0.0; N],
        }
    }

    #[inline(always)]
    fn smooth_and_restrict_part<const N: usize>(
        &self,
        part: Part,
        Sweeps { count, zero_start }: Sweeps,
        coarse: &Layout,
        alpha: Option<[f32; N]>,
        p: &[f32],
    ) {
        let Part {
            rows,
            base,
            x,
            b,
            u,
            coarse_b,
            coarse_base,
            scratch,
            sums: [sums, ..],
            ..
        } = part;
        let span = self.layout.span;
        let (scratch, product) = scratch.split_at_mut(span);
        let stages = 2 * count;
        rows.each(
            stages,
            self.layout.height,
            #[inline(always)]
            |stage, yp| {
                if stage == 0 {
                    if let Some(alpha) = alpha {
                        let update = RowUpdate {
                            alpha,
                            p,
                            u: &mut *u,
                            base,
                        };
                        self.update_row::<N>(yp, update, b, &mut product[..span], sums);
                    }
                }
                // Stage 2 s relaxes the red cells for sweep s, stage 2 s + 1 the black ones;
                // the last stage restricts the residual of the final row.
                if stage == stages {
                    // The black residual is 0 after the sweep; the red one is restricted.
                    let cells = coarse.width;
                    for k in 0..N {
                        // 0 past the cells (see `Layout::lanes`).
                        self.residual_row::<N, RESIDUAL>([x, b], base, yp, 0, k, scratch);
                        restrict_row::<N>(
                            coarse,
                            coarse_b,
                            coarse_base,
                            &scratch[1..1 + cells],
                            yp,
                            k,
                        );
                    }
                } else if stage == 0 && zero_start {
                    self.relax_row_from_zero::<N>(x, b, base, yp);
                } else {
                    // The colour as a constant, so that each call is compiled for its own.
                    match stage % 2 {
                        0 => self.relax_row::<N>(x, b, base, yp, 0),
                        _ => self.relax_row::<N>(x, b, base, yp, 1),
                    }
                }
            },
        );
    }

    /// Interpolation and post-smoothing in one pass over the rows: `x += s P coarse_x` on the
    /// unknowns, then a black and a red half-sweep, `sweeps` times. Returns the per-channel
    /// `b . x` of the result with `dots` (the conjugate gradients' `r . z` at the pixels), 0
    /// without (a coarse level's cycle needs none).
    pub(super) fn correct_and_smooth<const N: usize>(
        &self,
        b: &[f32],
        x: &mut [f32],
        sweeps: usize,
        scratch: &mut Scratch,
        coarse: Interpolation,
        dots: bool,
    ) -> [f64; N] {
        let stages = 2 * sweeps;
        in_parts::<N>(
            &self.layout,
            stages,
            [x, &mut [], &mut []],
            None,
            scratch,
            |part| {
                wide(
                    #[inline(always)]
                    || self.correct_and_smooth_part::<N>(part, b, sweeps, coarse, dots),
                )
            },
        );
        if dots {
            channel_sums::<N>(&self.layout, scratch.sums(0))
        } else {
            [0.0; N]
        }
    }

    #[inline(always)]
    fn correct_and_smooth_part<const N: usize>(
        &self,
        part: Part,
        b: &[f32],
        sweeps: usize,
        coarse: Interpolation,
        dots: bool,
    ) {
        let Part {
            rows,
            base,
            x,
            scratch,
            sums: [sums, ..],
            ..
        } = part;
        let span = self.layout.span;
        let stages = 2 * sweeps;
        let b = &b[base..];
        rows.each(
            stages,
            self.layout.height,
            #[inline(always)]
            |stage, yp| {
                if stage == 0 {
                    let scale = COARSE_CORRECTION_SCALE;
                    self.add_correction::<N>(x, base, yp, scale, scratch, coarse);
                    return;
                }
                // Stage 2 s + 1 relaxes the black cells of sweep s, stage 2 s + 2 the red ones.
                match stage % 2 {
                    0 => self.relax_row::<N>(x, b, base, yp, 0),
                    _ => self.relax_row::<N>(x, b, base, yp, 1),
                }
                if dots && stage == stages {
                    let start = self.layout.grid_row(N, yp) - base;
                    let end = start + 2 * N * span;
                    let rows = b[start..end]
                        .chunks_exact(span)
                        .zip(x[start..end].chunks_exact(span));
                    for (sum, (b_row, x_row)) in sums[start / span..].iter_mut().zip(rows) {
                        *sum = row_dot(b_row, x_row);
                    }
                }
            },
        );
    }

    /// `p = z + beta p` (`p = z` without `beta`); returns the per-channel dots of `A p` with
    /// `p`, with the residual `r` and with itself. One pass: row i of `p` is updated, then
    /// row i - 1 of `A p` computed (into a scratch row) for the dots; `A p` is not kept,
    /// [`Hierarchy::update_and_smooth`] computes it again rather than read it from memory.
    pub(crate) fn update_direction<const N: usize>(
        &self,
        z: &[f32],
        beta: Option<[f32; N]>,
        p: &mut [f32],
        r: &[f32],
        scratch: &mut Scratch,
    ) -> Direction<N> {
        in_parts::<N>(
            &self.layout,
            1,
            [p, &mut [], &mut []],
            None,
            scratch,
            |part| {
                wide(
                    #[inline(always)]
                    || self.update_direction_part::<N>(part, z, beta, r),
                )
            },
        );
        let [p_ap, r_ap, ap_ap] =
            [0, 1, 2].map(|i| channel_sums::<N>(&self.layout, scratch.sums(i)));
        Direction { p_ap, r_ap, ap_ap }
    }

    #[inline(always)]
    fn update_direction_part<const N: usize>(
        &self,
        part: Part,
        z: &[f32],
        beta: Option<[f32; N]>,
        r: &[f32],
    ) {
        let Part {
            rows,
            base,
            x: p,
            scratch,
            sums: [p_ap, r_ap, ap_ap],
            ..
        } = part;
        let span = self.layout.span;
        let row_len = 2 * N * span;
        let product = &mut scratch[..span];
        rows.each(
            1,
            self.layout.height,
            #[inline(always)]
            |stage, yp| {
                if stage == 0 {
                    let start = self.layout.grid_row(N, yp);
                    let z_rows = &z[start..start + row_len];
                    let p_rows = &mut p[start - base..start - base + row_len];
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
                    return;
                }
                let cells = 1..1 + self.layout.lanes();
                for colour in 0..2 {
                    for k in 0..N {
                        let at = self.layout.row(N, yp, colour, k);
                        let start = at - base;
                        self.residual_row::<N, PRODUCT>([p, p], base, yp, colour, k, product);
                        let ap = &product[cells.clone()];
                        let p_row = &p[start..start + span];
                        let r_row = &r[at..at + span];
                        p_ap[start / span] = row_dot(&p_row[cells.clone()], ap);
                        r_ap[start / span] = row_dot(&r_row[cells.clone()], ap);
                        ap_ap[start / span] = row_dot(ap, ap);
                    }
                }
            },
        );
    }

    /// `u += alpha p`, the conjugate gradients' last step (see [`Operator::update_row`]).
    pub(crate) fn add_scaled<const N: usize>(&self, u: &mut [f32], alpha: [f32; N], p: &[f32]) {
        let span = self.layout.span;
        wide(
            #[inline(always)]
            || {
                for (m, (u_row, p_row)) in u
                    .chunks_exact_mut(span)
                    .zip(p.chunks_exact(span))
                    .enumerate()
                {
                    let alpha = alpha[m % N];
                    for (ui, &pi) in u_row.iter_mut().zip(p_row) {
                        *ui += alpha * pi;
                    }
                }
            },
        );
    }

    /// `coarse.b = P^T r`, the sums of `r` over the blocks, in parts ([`Rows`]).
    pub(super) fn restrict<const N: usize>(
        &self,
        r: &[f32],
        coarse: Restriction,
        scratch: &mut Scratch,
    ) {
        let (fine, layout) = (&self.layout, coarse.layout);
        let vectors = [&mut [][..], &mut [], &mut []];
        in_parts::<N>(
            fine,
            0,
            vectors,
            Some((layout, coarse.b)),
            scratch,
            |part| {
                let Part {
                    rows,
                    coarse_b,
                    coarse_base,
                    scratch,
                    ..
                } = part;
                rows.each(0, fine.height, |_, yp| {
                    restrict_fine_row::<N>(fine, r, layout, coarse_b, coarse_base, scratch, yp);
                });
            },
        );
    }

    /// `x += scale P coarse.x` on the unknowns of every row, in parts ([`Rows`]).
    pub(super) fn interpolate<const N: usize>(
        &self,
        x: &mut [f32],
        scale: f32,
        coarse: Interpolation,
        scratch: &mut Scratch,
    ) {
        let vectors = [x, &mut [], &mut []];
        in_parts::<N>(&self.layout, 0, vectors, None, scratch, |part| {
            let Part {
                rows,
                base,
                x,
                scratch,
                ..
            } = part;
            rows.each(0, self.layout.height, |_, yp| {
                self.add_correction::<N>(x, base, yp, scale, scratch, coarse);
            });
        });
    }

    /// The conjugate gradients' update alone, `u += alpha p`, `r -= alpha A p`, in one part;
    /// returns the per-channel `r . r` after it.
    pub(super) fn update<const N: usize>(
        &self,
        r: &mut [f32],
        Update { alpha, p, u }: Update<N>,
        scratch: &mut Scratch,
    ) -> [f64; N] {
        let span = self.layout.span;
        let Scratch { rows, sums, .. } = scratch;
        for yp in 1..=self.layout.height {
            let update = RowUpdate {
                alpha,
                p,
                u: &mut *u,
                base: 0,
            };
            self.update_row::<N>(yp, update, r, &mut rows[..span], sums);
        }
        channel_sums::<N>(&self.layout, sums)
    }

    /// The conjugate gradients' update of padded row `yp`: `u += alpha p`, `r -= alpha A p`
    /// (`A p` computed into `product`, a row of `span` slots), `r` and `u` the slots of the
    /// vectors from `update.base` on; sets the row's sums of `r . r` in `sums` (one a colour
    /// row, from `update.base / span` on).
    #[inline(always)]
    pub(super) fn update_row<const N: usize>(
        &self,
        yp: usize,
        update: RowUpdate<N>,
        r: &mut [f32],
        product: &mut [f32],
        sums: &mut [f32],
    ) {
        let RowUpdate { alpha, p, u, base } = update;
        let span = self.layout.span;
        for colour in 0..2 {
            let n = self.layout.lanes();
            for (k, &alpha) in alpha.iter().enumerate() {
                let at = self.layout.row(N, yp, colour, k);
                self.residual_row::<N, PRODUCT>([p, p], 0, yp, colour, k, product);
                let start = at - base;
                let cells = start + 1..start + 1 + n;
                let r_row = &mut r[cells.clone()];
                for (ri, &qi) in r_row.iter_mut().zip(&product[1..1 + n]) {
                    *ri -= alpha * qi;
                }
                sums[start / span] = row_dot(r_row, r_row);
                for (ui, &pi) in u[cells].iter_mut().zip(&p[at + 1..at + 1 + n]) {
                    *ui += alpha * pi;
                }
            }
        }
    }

    /// `out = -A x` at the unknowns, the values of `x` off the unknowns (fixed pixels) taken as
    /// neighbours; returns the per-channel `||out||_2`, and `||x||_2` over the unknowns on the
    /// way. With `x` holding the fixed values at the fixed pixels, `out` is the residual
    /// `b - A x` of the unknowns (see [`crate::Solver`]).
    pub(crate) fn negated_product<const N: usize>(
        &self,
        x: &[f32],
        out: &mut [f32],
        scratch: &mut Scratch,
    ) -> ([f64; N], [f64; N]) {
        in_parts::<N>(
            &self.layout,
            0,
            [out, &mut [], &mut []],
            None,
            scratch,
            |part| {
                wide(
                    #[inline(always)]
                    || self.negated_product_part::<N>(part, x),
                )
            },
        );
        (
            channel_sums::<N>(&self.layout, scratch.sums(0)).map(f64::sqrt),
            channel_sums::<N>(&self.layout, scratch.sums(1)).map(f64::sqrt),
        )
    }

    #[inline(always)]
    fn negated_product_part<const N: usize>(&self, part: Part, x: &[f32]) {
        use super::kernels::{unknowns_square, NEGATED_PRODUCT};
        let Part {
            rows,
            base,
            x: out,
            sums: [sums, other_sums, _],
            ..
        } = part;
        let span = self.layout.span;
        rows.each(
            0,
            self.layout.height,
            #[inline(always)]
            |_, yp| {
                for colour in 0..2 {
                    let diagonal = self.diagonal_row(yp, colour);
                    for k in 0..N {
                        let at = self.layout.row(N, yp, colour, k);
                        let start = at - base;
                        let row = &mut out[start..start + span];
                        self.residual_row::<N, NEGATED_PRODUCT>([x, x], 0, yp, colour, k, row);
                        sums[start / span] = row_dot(row, row);
                        other_sums[start / span] = unknowns_square(&x[at..at + span], diagonal);
                    }
                }
            },
        );
    }
}

/// What [`Operator::update_direction`] returns, per channel: `p . A p` for the step length,
/// and `r . A p` and `A p . A p`, with which the conjugate gradients foresee the residual after
/// the step, `||r - alpha A p||^2 = r . r - 2 alpha r . A p + alpha^2 A p . A p`.
pub(crate) struct Direction<const N: usize> {
    pub(crate) p_ap: [f64; N],
    pub(crate) r_ap: [f64; N],
    pub(crate) ap_ap: [f64; N],
}

/// The conjugate gradients' update of one row: `alpha` and `p` (all of it), and `u`, the
/// slots of the solution from `base` on.
pub(super) struct RowUpdate<'a, 'b, const N: usize> {
    pub(super) alpha: [f32; N],
    pub(super) p: &'a [f32],
    pub(super) u: &'b mut [f32],
    pub(super) base: usize,
}
