//! The row kernels: relaxation and the operator's product or residual on one colour row,
//! the loops the compiler vectorises.

use super::operator::Operator;
use crate::layout::Layout;
use crate::simd::wide;

/// The weights towards the four neighbours in one colour row's kernel: all 1 at the pixels
/// (every vector being 0 where a neighbour is not an unknown), stored at the coarse levels.
pub(super) trait Couplings: Copy {
    /// `w_east right + w_west left + w_south below + w_north above` at cell `j`.
    fn sum(&self, j: usize, left: f32, right: f32, above: f32, below: f32) -> f32;
}

#[derive(Clone, Copy)]
pub(super) struct UnitWeights;

impl Couplings for UnitWeights {
    #[inline(always)]
    fn sum(&self, _j: usize, left: f32, right: f32, above: f32, below: f32) -> f32 {
        (left + right) + (above + below)
    }
}

/// The weights of the `n` cells of one colour row: east, west, south, north. Only the east
/// and south weights are stored; a cell's west weight is the east weight of its left
/// neighbour, in the other colour's plane row at the neighbour's slot, and its north weight
/// the south weight of the cell above, likewise.
#[derive(Clone, Copy)]
pub(super) struct StoredWeights<'a>([&'a [f32]; 4]);

impl Couplings for StoredWeights<'_> {
    #[inline(always)]
    fn sum(&self, j: usize, left: f32, right: f32, above: f32, below: f32) -> f32 {
        let [east, west, south, north] = self.0;
        (east[j] * right + west[j] * left) + (south[j] * below + north[j] * above)
    }
}

/// The other colour's rows around a colour row, for one channel: the row above, the same grid
/// row and the row below.
#[derive(Clone, Copy)]
pub(super) struct Around<'a> {
    above: &'a [f32],
    same: &'a [f32],
    below: &'a [f32],
}

impl<'a> Around<'a> {
    /// The neighbours of the `n` cells from slot 1 on of a colour row with `shift`: left,
    /// right, above, below.
    #[inline(always)]
    pub(super) fn cells(self, n: usize, shift: usize) -> [&'a [f32]; 4] {
        [
            &self.same[shift..shift + n],
            &self.same[shift + 1..shift + 1 + n],
            &self.above[1..1 + n],
            &self.below[1..1 + n],
        ]
    }
}

/// `1 / d` on a colour row (`span` slots), 0 where `d = 0` (not an unknown).
#[derive(Clone, Copy)]
pub(super) enum Inverse<'a> {
    /// Stored, at the coarse levels.
    Stored(&'a [f32]),
    /// At the pixels, from the diagonal: every unknown of a grid row but its two ends has the
    /// same `d`, the count of its neighbours inside the grid, so `1 / d` is `inner` there (the
    /// caller corrects the ends, [`Operator::relax_row`]). Exactly the `1 / d` a stored plane
    /// would hold, without its 4 bytes a pixel.
    Pixels { diagonal: &'a [f32], inner: f32 },
}

/// `x_j = (b_j + sum of weighted neighbours) / d_j` on the `n` cells of a colour row, by
/// `inverse`, which is 0 where `d_j = 0` (not an unknown). `neighbours` are those of the
/// cells, from [`Around::cells`].
#[inline(always)]
pub(super) fn relax_cells<W: Couplings>(
    n: usize,
    target: &mut [f32],
    b: &[f32],
    neighbours: [&[f32]; 4],
    inverse: Inverse,
    weights: W,
) {
    let target = &mut target[1..1 + n];
    let b = &b[1..1 + n];
    let [left, right, above, below] = neighbours;
    match inverse {
        Inverse::Stored(inverse) => {
            let inverse = &inverse[1..1 + n];
            for j in 0..n {
                let around = weights.sum(j, left[j], right[j], above[j], below[j]);
                target[j] = inverse[j] * (b[j] + around);
            }
        }
        Inverse::Pixels { diagonal, inner } => {
            let diagonal = &diagonal[1..1 + n];
            for j in 0..n {
                let around = weights.sum(j, left[j], right[j], above[j], below[j]);
                let inverse = if diagonal[j] > 0.0 { inner } else { 0.0 };
                target[j] = inverse * (b[j] + around);
            }
        }
    }
}

/// `out_j = b_j - (A x)_j` ([`RESIDUAL`]), `(A x)_j` ([`PRODUCT`], `b` ignored) or
/// `-(A x)_j` ([`NEGATED_PRODUCT`], `b` ignored) on the `n` cells of a colour row.
/// `neighbours` are those of the cells, from [`Around::cells`].
#[inline(always)]
pub(super) fn residual_cells<W: Couplings, const MODE: u8>(
    n: usize,
    out: &mut [f32],
    b: &[f32],
    x: &[f32],
    neighbours: [&[f32]; 4],
    diagonal: &[f32],
    weights: W,
) {
    let out = &mut out[1..1 + n];
    let b = &b[1..1 + n];
    let x = &x[1..1 + n];
    let diagonal = &diagonal[1..1 + n];
    let [left, right, above, below] = neighbours;
    for j in 0..n {
        let around = weights.sum(j, left[j], right[j], above[j], below[j]);
        let around = if diagonal[j] > 0.0 { around } else { 0.0 };
        let ax = diagonal[j] * x[j] - around;
        out[j] = match MODE {
            RESIDUAL => b[j] - ax,
            PRODUCT => ax,
            _ => -ax,
        };
    }
}

/// `sum_j x_j^2` over the unknowns of a row (where `diagonal_j > 0`), in `f32` with eight
/// partial sums, so that it vectorises.
#[inline(always)]
pub(super) fn unknowns_square(x: &[f32], diagonal: &[f32]) -> f32 {
    let mut partial = [0.0f32; 8];
    let (groups, diagonals) = (x.chunks_exact(8), diagonal.chunks_exact(8));
    let masked = |v: f32, d: f32| if d > 0.0 { v } else { 0.0 };
    let tail: f32 = groups
        .remainder()
        .iter()
        .zip(diagonals.remainder())
        .map(|(&v, &d)| masked(v, d) * masked(v, d))
        .sum();
    for (values, diagonal) in groups.zip(diagonals) {
        for lane in 0..8 {
            let v = masked(values[lane], diagonal[lane]);
            partial[lane] += v * v;
        }
    }
    tail + partial.iter().sum::<f32>()
}

/// What [`residual_cells`] computes.
pub(super) const RESIDUAL: u8 = 0;
pub(super) const PRODUCT: u8 = 1;
pub(super) const NEGATED_PRODUCT: u8 = 2;

/// Colour row `target` (`span` slots) of `x`, mutable, and three other rows of it, starting at
/// the slots `others`.
#[inline(always)]
pub(super) fn split_rows(
    x: &mut [f32],
    target: usize,
    span: usize,
    others: [usize; 3],
) -> (&mut [f32], [&[f32]; 3]) {
    let (before, rest) = x.split_at_mut(target);
    let (row, after) = rest.split_at_mut(span);
    let (before, after) = (&*before, &*after);
    let pick = |start: usize| -> &[f32] {
        if start < target {
            &before[start..start + span]
        } else {
            &after[start - target - span..start - target]
        }
    };
    (row, others.map(pick))
}

impl Operator {
    /// The diagonal of colour row `(yp, colour)`.
    #[inline(always)]
    pub(super) fn diagonal_row(&self, yp: usize, colour: usize) -> &[f32] {
        let start = self.layout.plane_row(yp, colour);
        &self.diagonal[start..start + self.layout.span]
    }

    /// The inverse diagonal of colour row `(yp, colour)`.
    #[inline(always)]
    pub(super) fn inverse_row(&self, yp: usize, colour: usize) -> Inverse<'_> {
        if self.inverse.is_empty() {
            let (inner, _) = self.pixel_inverses(yp);
            return Inverse::Pixels {
                diagonal: self.diagonal_row(yp, colour),
                inner,
            };
        }
        let start = self.layout.plane_row(yp, colour);
        Inverse::Stored(&self.inverse[start..start + self.layout.span])
    }

    /// At the pixels, `1 / d` of an unknown of padded row `yp` inside the row and at its two
    /// ends: `d` counts the neighbours inside the grid.
    #[inline(always)]
    pub(super) fn pixel_inverses(&self, yp: usize) -> (f32, f32) {
        let (width, height) = (self.layout.width, self.layout.height);
        let vertical = usize::from(yp > 1) + usize::from(yp < height);
        let inverse = |count: usize| if count > 0 { 1.0 / count as f32 } else { 0.0 };
        (
            inverse(vertical + 2),
            inverse(vertical + usize::from(width > 1)),
        )
    }

    /// The slots from slot 1 on of the cells at the two ends of colour row `(yp, colour)` (the
    /// first and the last pixel of the grid row), where that row has them.
    #[inline(always)]
    pub(super) fn row_ends(&self, yp: usize, colour: usize) -> [Option<usize>; 2] {
        let shift = Layout::shift(yp, colour);
        let last = self.layout.width - 1;
        [
            (shift == 0).then_some(0),
            (last >= shift && (last - shift).is_multiple_of(2)).then(|| (last - shift) / 2),
        ]
    }

    /// The stored weights of colour row `(yp, colour)`, `None` at the pixels.
    #[inline(always)]
    pub(super) fn stored_weights(&self, yp: usize, colour: usize) -> Option<StoredWeights<'_>> {
        if self.weights.is_empty() {
            return None;
        }
        let layout = &self.layout;
        let (n, shift, plane) = (
            layout.lanes(),
            Layout::shift(yp, colour),
            layout.plane_len(),
        );
        let (east, south) = self.weights.split_at(plane);
        let other = 1 - colour;
        let own = layout.plane_row(yp, colour) + 1;
        // The left neighbour of cell j sits at slot j - 1 + shift of the other colour's row,
        // the cell above at slot j of the other colour's row above (see `Around::cells`).
        let left = layout.plane_row(yp, other) + shift;
        let above = layout.plane_row(yp - 1, other) + 1;
        Some(StoredWeights([
            &east[own..own + n],
            &east[left..left + n],
            &south[own..own + n],
            &south[above..above + n],
        ]))
    }

    /// The slots where the other colour's rows around colour row `(yp, colour)` of channel `k`
    /// start.
    #[inline(always)]
    pub(super) fn around_rows(
        &self,
        channels: usize,
        yp: usize,
        colour: usize,
        k: usize,
    ) -> [usize; 3] {
        let other = 1 - colour;
        let layout = &self.layout;
        [
            layout.row(channels, yp - 1, other, k),
            layout.row(channels, yp, other, k),
            layout.row(channels, yp + 1, other, k),
        ]
    }

    /// Gauss-Seidel on the cells of colour `colour` of padded row `yp`, all channels:
    /// `x_p = (b_p + sum_q w_pq x_q) / d_p`. `x` and `b` are the slots of the vectors from
    /// `base` on.
    #[inline(always)]
    pub(super) fn relax_row<const N: usize>(
        &self,
        x: &mut [f32],
        b: &[f32],
        base: usize,
        yp: usize,
        colour: usize,
    ) {
        let layout = &self.layout;
        let (n, shift, span) = (layout.lanes(), Layout::shift(yp, colour), layout.span);
        let inverse = self.inverse_row(yp, colour);
        let weights = self.stored_weights(yp, colour);
        for k in 0..N {
            let start = layout.row(N, yp, colour, k) - base;
            let others = self.around_rows(N, yp, colour, k).map(|row| row - base);
            let (target, [above, same, below]) = split_rows(x, start, span, others);
            let neighbours = Around { above, same, below }.cells(n, shift);
            let b = &b[start..start + span];
            match weights {
                None => relax_cells(n, target, b, neighbours, inverse, UnitWeights),
                Some(weights) => relax_cells(n, target, b, neighbours, inverse, weights),
            }
            if let Inverse::Pixels { diagonal, .. } = inverse {
                // The row's ends have a neighbour fewer: their own 1 / d.
                let (_, end) = self.pixel_inverses(yp);
                let [left, right, above, below] = neighbours;
                for j in self.row_ends(yp, colour).into_iter().flatten() {
                    let around = UnitWeights.sum(j, left[j], right[j], above[j], below[j]);
                    let inverse = if diagonal[1 + j] > 0.0 { end } else { 0.0 };
                    target[1 + j] = inverse * (b[1 + j] + around);
                }
            }
        }
    }

    /// The red half-sweep of padded row `yp` from `x = 0`: `x = b / d` at the red cells (the
    /// black cells are all overwritten by the black half-sweep that follows). `x` and `b` are
    /// the slots of the vectors from `base` on.
    #[inline(always)]
    pub(super) fn relax_row_from_zero<const N: usize>(
        &self,
        x: &mut [f32],
        b: &[f32],
        base: usize,
        yp: usize,
    ) {
        let n = self.layout.lanes();
        let inverse = self.inverse_row(yp, 0);
        for k in 0..N {
            let start = self.layout.row(N, yp, 0, k) + 1 - base;
            let (target, b) = (&mut x[start..start + n], &b[start..start + n]);
            match inverse {
                Inverse::Stored(inverse) => {
                    let inverse = &inverse[1..1 + n];
                    for j in 0..n {
                        target[j] = inverse[j] * b[j];
                    }
                }
                Inverse::Pixels { diagonal, inner } => {
                    let diagonal = &diagonal[1..1 + n];
                    for j in 0..n {
                        let inverse = if diagonal[j] > 0.0 { inner } else { 0.0 };
                        target[j] = inverse * b[j];
                    }
                    let (_, end) = self.pixel_inverses(yp);
                    for j in self.row_ends(yp, 0).into_iter().flatten() {
                        let inverse = if diagonal[j] > 0.0 { end } else { 0.0 };
                        target[j] = inverse * b[j];
                    }
                }
            }
        }
    }

    /// Channel `k` of colour row `(yp, colour)` of `b - A x` (`MODE`) or of `A x`, into
    /// `out` (`span` slots; the cells from slot 1 on are written, nothing else). `[x, b]` are
    /// the slots of the vectors from `base` on.
    #[inline(always)]
    pub(super) fn residual_row<const N: usize, const MODE: u8>(
        &self,
        [x, b]: [&[f32]; 2],
        base: usize,
        yp: usize,
        colour: usize,
        k: usize,
        out: &mut [f32],
    ) {
        let layout = &self.layout;
        let (n, shift, span) = (layout.lanes(), Layout::shift(yp, colour), layout.span);
        let diagonal = self.diagonal_row(yp, colour);
        let [above, same, below] = self
            .around_rows(N, yp, colour, k)
            .map(|start| &x[start - base..start - base + span]);
        let neighbours = Around { above, same, below }.cells(n, shift);
        let start = layout.row(N, yp, colour, k) - base;
        let (x_row, b_row) = (&x[start..start + span], &b[start..start + span]);
        match self.stored_weights(yp, colour) {
            None => {
                let weights = UnitWeights;
                residual_cells::<_, MODE>(n, out, b_row, x_row, neighbours, diagonal, weights)
            }
            Some(weights) => {
                residual_cells::<_, MODE>(n, out, b_row, x_row, neighbours, diagonal, weights)
            }
        }
    }

    /// `(A x)` at cell `(cx, cy)`, channel `k`, from the stencil: the reference of the tests.
    #[cfg(test)]
    pub(super) fn apply_at<const N: usize>(
        &self,
        x: &[f32],
        cx: usize,
        cy: usize,
        k: usize,
    ) -> f32 {
        let layout = &self.layout;
        let value = |x_at: usize, y_at: usize| x[layout.index(N, x_at, y_at, k)];
        let centre = self.half_stencil(cx, cy);
        let mut sum = centre.diagonal * value(cx, cy);
        if cx + 1 < layout.width {
            sum -= centre.east * value(cx + 1, cy);
        }
        if cy + 1 < layout.height {
            sum -= centre.south * value(cx, cy + 1);
        }
        if cx > 0 {
            sum -= self.half_stencil(cx - 1, cy).east * value(cx - 1, cy);
        }
        if cy > 0 {
            sum -= self.half_stencil(cx, cy - 1).south * value(cx, cy - 1);
        }
        sum
    }

    /// `out = A x`.
    pub(crate) fn apply<const N: usize>(&self, x: &[f32], out: &mut [f32]) {
        wide(
            #[inline(always)]
            || self.apply_rows::<N, PRODUCT>(x, out),
        )
    }

    #[inline(always)]
    pub(super) fn apply_rows<const N: usize, const MODE: u8>(&self, x: &[f32], out: &mut [f32]) {
        let span = self.layout.span;
        for yp in 1..=self.layout.height {
            for colour in 0..2 {
                for k in 0..N {
                    let start = self.layout.row(N, yp, colour, k);
                    self.residual_row::<N, MODE>(
                        [x, x],
                        0,
                        yp,
                        colour,
                        k,
                        &mut out[start..start + span],
                    );
                }
            }
        }
    }

    /// `r = b - A x`; returns the per-channel `||r||_2`. The reference of the tests; a solve
    /// keeps `b` in `x` instead ([`Operator::negated_product`]).
    #[cfg(test)]
    pub(crate) fn residual<const N: usize>(&self, x: &[f32], b: &[f32], r: &mut [f32]) -> [f64; N] {
        wide(
            #[inline(always)]
            || self.residual_rows::<N, RESIDUAL>(x, b, r),
        )
        .0
    }

    #[cfg(test)]
    #[inline(always)]
    fn residual_rows<const N: usize, const MODE: u8>(
        &self,
        x: &[f32],
        b: &[f32],
        r: &mut [f32],
    ) -> ([f64; N], [f64; N]) {
        let span = self.layout.span;
        let (mut squares, mut x_squares) = ([0.0f64; N], [0.0f64; N]);
        for yp in 1..=self.layout.height {
            for colour in 0..2 {
                let diagonal = self.diagonal_row(yp, colour);
                for k in 0..N {
                    let start = self.layout.row(N, yp, colour, k);
                    let row = &mut r[start..start + span];
                    self.residual_row::<N, MODE>([x, b], 0, yp, colour, k, row);
                    squares[k] += f64::from(crate::layout::row_dot(row, row));
                    let x_row = &x[start..start + span];
                    x_squares[k] += f64::from(unknowns_square(x_row, diagonal));
                }
            }
        }
        (squares.map(f64::sqrt), x_squares.map(f64::sqrt))
    }
}
