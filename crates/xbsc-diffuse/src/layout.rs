//! Where the cells of a multigrid level sit in memory, and the per-channel dot products over
//! vectors in that layout: what the conjugate gradients in [`crate::solve`] and the multigrid
//! levels share.

use crate::simd::wide;

/// The widest SIMD register in `f32` lanes (AVX2).
pub(crate) const LANE_GROUP: usize = 8;

/// Where the cells of one level sit in memory (see the module documentation).
///
/// A *plane* holds one number per cell (a coefficient): colour row `(yp, colour)` starts at
/// slot `(2 yp + colour) span`, `yp` the padded row (`y + 1`). A vector of `channels` channels
/// puts the channels of each colour row one after the other: channel `k` of colour row
/// `(yp, colour)` starts at `((2 yp + colour) channels + k) span`. Slot 0 and the slots after a
/// colour row's cells are padding.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Layout {
    pub width: usize,
    pub height: usize,
    /// Slots per colour row: `ceil(width / 2)` cells and padding, a slot before them and at
    /// least one after (see [`Layout::lanes`]).
    pub span: usize,
}

impl Layout {
    pub(crate) fn new(width: usize, height: usize) -> Layout {
        Layout {
            width,
            height,
            span: width.div_ceil(2).next_multiple_of(LANE_GROUP) + 2,
        }
    }

    /// The slots from slot 1 on that the kernels run over in every colour row: all the cells
    /// and the padding after them, a multiple of [`LANE_GROUP`] so that the vectorised loops
    /// have no scalar remainder. Every kernel leaves the padding at 0 (its diagonal is 0).
    #[inline(always)]
    pub(crate) fn lanes(&self) -> usize {
        self.span - 2
    }

    /// Slots of one plane.
    pub(crate) fn plane_len(&self) -> usize {
        2 * (self.height + 2) * self.span
    }

    /// Slots of a vector of `channels` channels.
    pub(crate) fn len(&self, channels: usize) -> usize {
        channels * self.plane_len()
    }

    /// Cell `j` of colour row `(yp, colour)` is at `x = 2 j + shift`: red cells (colour 0) have
    /// `x + y` even.
    #[inline(always)]
    pub(crate) fn shift(yp: usize, colour: usize) -> usize {
        (yp + 1 + colour) & 1
    }

    /// The number of cells of colour row `(yp, colour)`.
    #[inline(always)]
    pub(crate) fn count(&self, yp: usize, colour: usize) -> usize {
        (self.width + 1 - Self::shift(yp, colour)) / 2
    }

    /// The first slot of colour row `(yp, colour)` of a plane.
    #[inline(always)]
    pub(crate) fn plane_row(&self, yp: usize, colour: usize) -> usize {
        (2 * yp + colour) * self.span
    }

    /// The first slot of channel `k` of colour row `(yp, colour)` of a vector.
    #[inline(always)]
    pub(crate) fn row(&self, channels: usize, yp: usize, colour: usize, k: usize) -> usize {
        ((2 * yp + colour) * channels + k) * self.span
    }

    /// The slot of channel `k` of cell `(x, y)` (unpadded) in a vector.
    #[inline]
    pub(crate) fn index(&self, channels: usize, x: usize, y: usize, k: usize) -> usize {
        self.row(channels, y + 1, (x + y) & 1, k) + 1 + x / 2
    }

    /// Copies channel `channel` of `values` (`channels` interleaved per cell, row by row) into
    /// the cells of the one-channel vector `x`; the padding is left as it is.
    pub(crate) fn scatter_channel(
        &self,
        values: &[f32],
        channels: usize,
        channel: usize,
        x: &mut [f32],
    ) {
        self.scatter_channels(values, channels, &[channel], &mut [x]);
    }

    /// [`Layout::scatter_channel`] for several channels at once, channel `selected[i]` into
    /// `xs[i]`, in one pass over `values`: a row of values is read once for all of them (the
    /// values are the larger buffer, and each pass over them costs the memory traffic of all
    /// their channels).
    pub(crate) fn scatter_channels<X: AsMut<[f32]>>(
        &self,
        values: &[f32],
        channels: usize,
        selected: &[usize],
        xs: &mut [X],
    ) {
        let row_len = self.width * channels;
        for yp in 1..=self.height {
            let source = &values[(yp - 1) * row_len..yp * row_len];
            for (x, &channel) in xs.iter_mut().zip(selected) {
                let x = x.as_mut();
                for colour in 0..2 {
                    let (n, shift) = (self.count(yp, colour), Self::shift(yp, colour));
                    let start = self.row(1, yp, colour, 0) + 1;
                    // The cells of this colour, two apart; `get`, not a slice: a row one cell
                    // wide has no cell at shift 1.
                    let first = source.get(shift * channels + channel..).unwrap_or_default();
                    let cells = first.chunks(2 * channels);
                    for (slot, cell) in x[start..start + n].iter_mut().zip(cells) {
                        *slot = cell[0];
                    }
                }
            }
        }
    }

    /// Row `y` (unpadded) of the one-channel vector `x` into a row of interleaved cells,
    /// `stride` values each, `cells` starting at the first cell's value of the channel:
    /// `put(value, i, slot, unknown)` for the cell `i` of the row, its slot of `x`, and whether
    /// it is an unknown (where the plane `keep` is positive: the diagonal; always, without
    /// `keep`, which then is not read). The inverse of [`Layout::scatter_channel`], a row at a
    /// time.
    pub(crate) fn gather_channel_row<T>(
        &self,
        x: &[f32],
        keep: Option<&[f32]>,
        y: usize,
        stride: usize,
        cells: &mut [T],
        put: impl Fn(&mut T, usize, f32, bool),
    ) {
        let yp = y + 1;
        for colour in 0..2 {
            let (n, shift) = (self.count(yp, colour), Self::shift(yp, colour));
            let start = self.row(1, yp, colour, 0) + 1;
            // The cells of this colour, two apart (`get`, as in `scatter_channel`).
            let first = cells.get_mut(shift * stride..).unwrap_or_default();
            let cells = first.chunks_mut(2 * stride).zip(&x[start..start + n]);
            match keep {
                Some(keep) => {
                    for (j, ((cell, &slot), &keep)) in
                        cells.zip(&keep[start..start + n]).enumerate()
                    {
                        put(&mut cell[0], 2 * j + shift, slot, keep > 0.0);
                    }
                }
                None => {
                    for (j, (cell, &slot)) in cells.enumerate() {
                        put(&mut cell[0], 2 * j + shift, slot, true);
                    }
                }
            }
        }
    }

    /// The first slot of grid row `yp` (both colours, all channels) of a vector; the row holds
    /// `2 channels span` slots.
    #[inline(always)]
    pub(crate) fn grid_row(&self, channels: usize, yp: usize) -> usize {
        2 * yp * channels * self.span
    }
}

/// `sum_j a_j b_j` in `f32` with eight partial sums, so that it vectorises; for one row.
#[inline(always)]
pub(crate) fn row_dot(a: &[f32], b: &[f32]) -> f32 {
    let mut partial = [0.0f32; 8];
    let (a_groups, b_groups) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f32 = a_groups
        .remainder()
        .iter()
        .zip(b_groups.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in a_groups.zip(b_groups) {
        for lane in 0..8 {
            partial[lane] += x[lane] * y[lane];
        }
    }
    tail + partial.iter().sum::<f32>()
}

/// Per-channel `a . b` of two vectors of `N` channels with rows of `span` slots, accumulated in
/// `f64` over the `f32` sums of the rows.
pub(crate) fn channel_dots<const N: usize>(span: usize, a: &[f32], b: &[f32]) -> [f64; N] {
    wide(
        #[inline(always)]
        || channel_dots_rows::<N>(span, a, b),
    )
}

#[inline(always)]
fn channel_dots_rows<const N: usize>(span: usize, a: &[f32], b: &[f32]) -> [f64; N] {
    let mut total = [0.0f64; N];
    for (m, (a_row, b_row)) in a.chunks_exact(span).zip(b.chunks_exact(span)).enumerate() {
        total[m % N] += f64::from(row_dot(a_row, b_row));
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layout_gives_every_cell_its_own_slot_and_leaves_padding_between() {
        for (width, height) in [(1, 1), (2, 3), (7, 4), (8, 5)] {
            let layout = Layout::new(width, height);
            let mut seen = vec![false; layout.len(3)];
            for y in 0..height {
                for x in 0..width {
                    let (yp, colour) = (y + 1, (x + y) & 1);
                    let j = x / 2;
                    assert_eq!(2 * j + Layout::shift(yp, colour), x);
                    assert!(j < layout.count(yp, colour));
                    for k in 0..3 {
                        let slot = layout.index(3, x, y, k);
                        assert!(!seen[slot], "({x}, {y}) channel {k} shares a slot");
                        seen[slot] = true;
                        // Never the first or the last slot of a colour row.
                        let column = slot % layout.span;
                        assert!(column >= 1 && column + 1 < layout.span);
                    }
                }
            }
            let cells: usize = (1..=height)
                .map(|yp| layout.count(yp, 0) + layout.count(yp, 1))
                .sum();
            assert_eq!(cells, width * height);
        }
    }
}
