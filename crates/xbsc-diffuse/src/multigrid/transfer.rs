//! The transfers between a level and the next coarser one: the restriction `P^T` (block
//! sums) and the interpolation `P` (piecewise constant on the unknowns).

use super::operator::Operator;
use crate::layout::Layout;

/// What a level interpolates: the next coarser level's layout and solution.
#[derive(Clone, Copy)]
pub(super) struct Interpolation<'a> {
    pub(super) layout: &'a Layout,
    pub(super) x: &'a [f32],
}

impl Operator {
    /// `x += s P coarse.x` on the unknowns of padded row `yp`, `x` the slots of the vector
    /// from `base` on. `scratch` holds `N` rows of `span` slots; the coarse row is put in x
    /// order there at the first fine row of a block, and reused at the second, so the rows
    /// must come in order, from the first of a block.
    #[inline(always)]
    pub(super) fn add_correction<const N: usize>(
        &self,
        x: &mut [f32],
        base: usize,
        yp: usize,
        scale: f32,
        scratch: &mut [f32],
        coarse: Interpolation,
    ) {
        let span = self.layout.span;
        if (yp - 1).is_multiple_of(2) {
            let coarse_yp = (yp - 1) / 2 + 1;
            for (k, out) in scratch.chunks_exact_mut(span).take(N).enumerate() {
                coarse_row_in_order::<N>(coarse.layout, coarse.x, coarse_yp, k, out);
            }
        }
        for (k, in_order) in scratch.chunks_exact(span).take(N).enumerate() {
            for colour in 0..2 {
                let n = self.layout.lanes();
                let diagonal = &self.diagonal_row(yp, colour)[1..1 + n];
                let start = self.layout.row(N, yp, colour, k) + 1 - base;
                let target = &mut x[start..start + n];
                let corrections = &in_order[..n];
                for j in 0..n {
                    let correction = if diagonal[j] > 0.0 {
                        scale * corrections[j]
                    } else {
                        0.0
                    };
                    target[j] += correction;
                }
            }
        }
    }
}

/// Adds channel `k` of the restriction of padded fine row `fine_yp` to `coarse_b` (the slots
/// of the coarse vector from `base` on): `values` in x order (coarse cell `cx` at `cx`, one
/// value per cell of the coarse row), the fine row's contribution to the blocks; the first
/// fine row of a block sets them, the second adds.
#[inline(always)]
pub(super) fn restrict_row<const N: usize>(
    coarse: &Layout,
    coarse_b: &mut [f32],
    base: usize,
    values: &[f32],
    fine_yp: usize,
    k: usize,
) {
    let coarse_yp = (fine_yp - 1) / 2 + 1;
    let first_of_block = (fine_yp - 1).is_multiple_of(2);
    let width = coarse.width;
    let values = &values[..width];
    // Even x belongs to the colour row with shift 0, odd x to the other.
    let even_colour = Layout::shift(coarse_yp, 0);
    let (red, black) = (
        coarse.row(N, coarse_yp, 0, k) + 1 - base,
        coarse.row(N, coarse_yp, 1, k) + 1 - base,
    );
    let (red_row, black_row) = coarse_b.split_at_mut(black);
    let (red_row, black_row) = (&mut red_row[red..], &mut black_row[..width / 2 + 1]);
    let (even, odd) = if even_colour == 0 {
        (red_row, black_row)
    } else {
        (black_row, red_row)
    };
    let pairs = values.chunks_exact(2);
    let last = pairs.remainder().first().copied();
    let targets = even.iter_mut().zip(odd.iter_mut());
    if first_of_block {
        for (pair, (e, o)) in pairs.zip(targets) {
            *e = pair[0];
            *o = pair[1];
        }
        if let Some(value) = last {
            even[width / 2] = value;
        }
    } else {
        for (pair, (e, o)) in pairs.zip(targets) {
            *e += pair[0];
            *o += pair[1];
        }
        if let Some(value) = last {
            even[width / 2] += value;
        }
    }
}

/// Channel `k` of coarse row `coarse_yp` of `coarse_x` in x order into `out` (`coarse.width`
/// values): the two colour rows interleaved.
#[inline(always)]
pub(super) fn coarse_row_in_order<const N: usize>(
    coarse: &Layout,
    coarse_x: &[f32],
    coarse_yp: usize,
    k: usize,
    out: &mut [f32],
) {
    let width = coarse.width;
    let out = &mut out[..width];
    let row = |colour: usize| {
        let start = coarse.row(N, coarse_yp, colour, k) + 1;
        &coarse_x[start..start + coarse.count(coarse_yp, colour)]
    };
    let (even, odd) = if Layout::shift(coarse_yp, 0) == 0 {
        (row(0), row(1))
    } else {
        (row(1), row(0))
    };
    let mut pairs = out.chunks_exact_mut(2);
    for (pair, (&e, &o)) in (&mut pairs).zip(even.iter().zip(odd)) {
        pair[0] = e;
        pair[1] = o;
    }
    if let Some(last) = pairs.into_remainder().first_mut() {
        *last = even[width / 2];
    }
}

/// Adds the restriction of padded fine row `yp` of `r` (on the level `fine`) to `coarse_b`
/// (the slots of the coarse vector from `base` on), by [`restrict_row`]; `scratch` holds a
/// coarse row.
#[inline(always)]
pub(super) fn restrict_fine_row<const N: usize>(
    fine: &Layout,
    r: &[f32],
    coarse: &Layout,
    coarse_b: &mut [f32],
    base: usize,
    scratch: &mut [f32],
    yp: usize,
) {
    for k in 0..N {
        // Both colours of the fine row, in block order: slot j of each is block j.
        let sums = &mut scratch[..coarse.width];
        sums.fill(0.0);
        for colour in 0..2 {
            let n = fine.count(yp, colour);
            let start = fine.row(N, yp, colour, k) + 1;
            for (sum, &value) in sums.iter_mut().zip(&r[start..start + n]) {
                *sum += value;
            }
        }
        restrict_row::<N>(coarse, coarse_b, base, sums, yp, k);
    }
}
