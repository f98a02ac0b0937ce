//! Where the cells of a multigrid level sit in memory, and the per-channel dot products over
//! vectors in that layout: what the conjugate gradients in [`crate::solve`] and the multigrid
//! levels share.

use crate::simd::{lanes_dot, wide};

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

    /// Copies channel `channel` of `values` (`channels` interleaved per cell, row by row, 3 or
    /// 4 of them) into the cells of the one-channel vector `x`; the padding is left as it is.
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
    /// their channels), a pair of cells (one of each colour) at a time.
    pub(crate) fn scatter_channels<X: AsMut<[f32]>>(
        &self,
        values: &[f32],
        channels: usize,
        selected: &[usize],
        xs: &mut [X],
    ) {
        // A grid has 3 or 4 channels (see `Grid::new`).
        debug_assert!(channels == 3 || channels == 4);
        match channels {
            3 => self.scatter_channels_with::<3, X>(values, selected, xs),
            _ => self.scatter_channels_with::<4, X>(values, selected, xs),
        }
    }

    fn scatter_channels_with<const STRIDE: usize, X: AsMut<[f32]>>(
        &self,
        values: &[f32],
        selected: &[usize],
        xs: &mut [X],
    ) {
        let count = self.width / 2;
        for (y, source) in values.chunks_exact(self.width * STRIDE).enumerate() {
            let yp = y + 1;
            // Cell x has colour (x + y) & 1: the even cells are of colour y & 1.
            let (even, odd) = (y & 1, 1 - (y & 1));
            let (even_start, odd_start) =
                (self.row(1, yp, even, 0) + 1, self.row(1, yp, odd, 0) + 1);
            for (x, &channel) in xs.iter_mut().zip(selected) {
                let x = x.as_mut();
                // The two colour rows of the grid row, one after the other.
                let (first, second) = x.split_at_mut(even_start.max(odd_start));
                let (even_slots, odd_slots) = if even_start < odd_start {
                    (
                        &mut first[even_start..even_start + count + 1],
                        &mut second[..count + 1],
                    )
                } else {
                    (
                        &mut second[..count + 1],
                        &mut first[odd_start..odd_start + count + 1],
                    )
                };
                let mut pairs = source.chunks_exact(2 * STRIDE);
                for ((pair, e), o) in (&mut pairs)
                    .zip(even_slots.iter_mut())
                    .zip(odd_slots.iter_mut())
                {
                    *e = pair[channel];
                    *o = pair[STRIDE + channel];
                }
                // The last cell of an odd row.
                if let Some(&value) = pairs.remainder().get(channel) {
                    even_slots[count] = value;
                }
            }
        }
    }

    /// Row `y` (unpadded) of one-channel vectors into a row of interleaved cells, `STRIDE`
    /// values each: for each `(x, channel)` of `vectors`, `put(value, slot, unknown)` for the
    /// value of `channel` of each cell of the row, its slot of `x`, and whether the cell is an
    /// unknown (where the plane `keep` is positive: the diagonal; always, without `keep`,
    /// which then is not read). The inverse of [`Layout::scatter_channels`], a row at a time.
    /// The row is written in order, a pair of cells (one of each colour) at a time with all
    /// their channels: a channel at a time, the stores would land `STRIDE` values apart.
    pub(crate) fn gather_row<T, const STRIDE: usize>(
        &self,
        vectors: &[(&[f32], usize)],
        keep: Option<&[f32]>,
        y: usize,
        row: &mut [T],
        put: impl Fn(&mut T, f32, bool),
    ) {
        let yp = y + 1;
        // Cell x has colour (x + y) & 1: the even cells are of colour y & 1.
        let (even, odd) = (y & 1, 1 - (y & 1));
        let count = self.width / 2;
        // The slots of the even and the odd cells, one past the pairs (the padding after the
        // cells, or the last cell of an odd row).
        let starts = [even, odd].map(|colour| self.row(1, yp, colour, 0) + 1);
        fn rows(x: &[f32], starts: [usize; 2], len: usize) -> [&[f32]; 2] {
            starts.map(|start| &x[start..start + len])
        }
        let rows = |x| rows(x, starts, count + 1);
        let mut sources: [([&[f32]; 2], usize); 4] = [([&[], &[]], 0); 4];
        for (source, &(x, channel)) in sources.iter_mut().zip(vectors) {
            *source = (rows(x), channel);
        }
        let sources = &sources[..vectors.len().min(4)];
        let unknowns = keep.map(rows);
        let unknown = |colour: usize, j: usize| unknowns.is_none_or(|k| k[colour][j] > 0.0);
        let mut pairs = row.chunks_exact_mut(2 * STRIDE);
        for (j, pair) in (&mut pairs).enumerate() {
            let (first, second) = (unknown(0, j), unknown(1, j));
            let (left, right) = pair.split_at_mut(STRIDE);
            for &([even_slots, odd_slots], channel) in sources {
                put(&mut left[channel], even_slots[j], first);
                put(&mut right[channel], odd_slots[j], second);
            }
        }
        // The last cell of an odd row.
        let last = pairs.into_remainder();
        if !last.is_empty() {
            let unknown = unknown(0, count);
            for &([even_slots, _], channel) in sources {
                put(&mut last[channel], even_slots[count], unknown);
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
    lanes_dot::<f32, 8>(a, b)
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
    fn a_scatter_and_a_gather_of_some_channels_give_back_their_values() {
        for (width, height) in [(1, 1), (1, 4), (2, 3), (7, 4), (8, 5), (19, 2)] {
            let layout = Layout::new(width, height);
            for channels in [3, 4] {
                let values: Vec<f32> = (0..width * height * channels)
                    .map(|i| i as f32 + 1.0)
                    .collect();
                for selected in [&[0, 1, 2][..], &[2], &[1, 3]] {
                    let selected: Vec<usize> =
                        selected.iter().copied().filter(|&c| c < channels).collect();
                    let mut xs = vec![vec![0.0f32; layout.len(1)]; selected.len()];
                    layout.scatter_channels(&values, channels, &selected, &mut xs);
                    for (x, &channel) in xs.iter().zip(&selected) {
                        for y in 0..height {
                            for column in 0..width {
                                let value = values[(y * width + column) * channels + channel];
                                assert_eq!(x[layout.index(1, column, y, 0)], value);
                            }
                        }
                        // Every cell's value once, and nothing in the padding.
                        assert_eq!(x.iter().filter(|&&v| v != 0.0).count(), width * height);
                    }
                    let vectors: Vec<(&[f32], usize)> = xs
                        .iter()
                        .map(|x| &x[..])
                        .zip(selected.iter().copied())
                        .collect();
                    let mut back = vec![0.0f32; values.len()];
                    for (y, row) in back.chunks_exact_mut(width * channels).enumerate() {
                        let put = |value: &mut f32, slot, unknown: bool| {
                            assert!(unknown);
                            *value = slot;
                        };
                        match channels {
                            3 => layout.gather_row::<_, 3>(&vectors, None, y, row, put),
                            _ => layout.gather_row::<_, 4>(&vectors, None, y, row, put),
                        }
                    }
                    for (i, (&got, &value)) in back.iter().zip(&values).enumerate() {
                        let wanted = if selected.contains(&(i % channels)) {
                            value
                        } else {
                            0.0
                        };
                        assert_eq!(got, wanted, "{width} x {height}, {channels} channels, {i}");
                    }
                }
            }
        }
    }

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
