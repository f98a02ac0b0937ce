//! Galerkin coarsening: the operator `P^T A P` of a level on the 2 x 2 blocks of its cells,
//! row by row into the coarse level's planes, bands of rows on several threads.

use super::operator::{fill_plane_row, Operator, PlaneRows, RowStencils};
use crate::layout::Layout;
use crate::parallel::for_each_mut;

/// Coarse rows a band of the coarsening takes: enough work to be worth a task.
const BAND_ROWS: usize = 16;

/// The finer level of a coarsening: what gives its stencil rows in x order.
pub(super) enum Finer<'a> {
    /// The pixels, `fixed[y * width + x]` for a fixed pixel: their stencil rows are made as
    /// they are needed ([`super::operator::pixel_row`]) and written into the diagonal plane
    /// of `pixels` on the way (the pixels store nothing else).
    Pixels {
        fixed: &'a [bool],
        pixels: &'a mut Operator,
    },
    /// A coarse level, whose planes are complete.
    Level(&'a Operator),
}

/// Fills the planes of `coarse` with the Galerkin operator of `finer` (see the module
/// documentation of [`super`]), and at the pixels their own diagonal too. Every cell comes out
/// the same whatever the bands and the threads.
pub(super) fn coarsen(finer: Finer, coarse: &mut Operator) {
    let coarse_layout = coarse.layout;
    let (fixed, fine_layout, fine_planes, level) = match finer {
        Finer::Pixels { fixed, pixels } => {
            let layout = pixels.layout;
            let planes = &mut pixels.diagonal[..];
            (fixed, layout, Some(planes), None)
        }
        Finer::Level(op) => (&[][..], op.layout, None, Some(op)),
    };
    let fine_rows = |y: usize, out: [&mut [f32]; 3]| match level {
        Some(op) => op.stencil_row(y, out),
        None => {
            let size = (fine_layout.width, fine_layout.height);
            super::operator::pixel_row(fixed, size, y, out);
        }
    };
    let mut bands = bands(&coarse_layout, coarse, &fine_layout, fine_planes);
    for_each_mut(&mut bands, |band| {
        coarsen_band(band, &fine_layout, &coarse_layout, &fine_rows);
    });
}

/// A band of coarse rows and the slots of the planes it writes.
struct Band<'a> {
    /// The first coarse row.
    first: usize,
    coarse: [&'a mut [f32]; 4],
    /// The fine diagonal plane's rows of the band's children, at the pixels.
    fine: Option<&'a mut [f32]>,
}

/// The coarse rows in bands of [`BAND_ROWS`], each with the grid rows of the planes it
/// writes: `2 span` slots a coarse row from padded row 1 on, and at the pixels `4 span` slots
/// a coarse row of the fine diagonal (the last band's may end a row early, at an odd height).
fn bands<'a>(
    coarse_layout: &Layout,
    coarse: &'a mut Operator,
    fine_layout: &Layout,
    fine_planes: Option<&'a mut [f32]>,
) -> Vec<Band<'a>> {
    let (span, height) = (coarse_layout.span, coarse_layout.height);
    let rows = |plane: &'a mut [f32]| {
        plane[2 * span..2 * (height + 1) * span].chunks_mut(BAND_ROWS * 2 * span)
    };
    let plane = coarse_layout.plane_len();
    let (east, south) = coarse.weights.split_at_mut(plane);
    let coarse_rows = rows(&mut coarse.diagonal)
        .zip(rows(&mut coarse.inverse))
        .zip(rows(east).zip(rows(south)));
    let (fine_span, fine_height) = (fine_layout.span, fine_layout.height);
    let fine_rows = |plane: &'a mut [f32]| {
        plane[2 * fine_span..2 * (fine_height + 1) * fine_span]
            .chunks_mut(BAND_ROWS * 4 * fine_span)
    };
    let mut fine_rows = fine_planes.map(fine_rows);
    coarse_rows
        .enumerate()
        .map(|(index, ((d, i), (e, s)))| Band {
            first: index * BAND_ROWS,
            coarse: [d, i, e, s],
            fine: fine_rows.as_mut().and_then(Iterator::next),
        })
        .collect()
}

/// The coarse rows of `band`, from the stencil rows of the children that `fine_rows` gives.
fn coarsen_band(
    band: &mut Band,
    fine_layout: &Layout,
    coarse_layout: &Layout,
    fine_rows: &(impl Fn(usize, [&mut [f32]; 3]) + Sync),
) {
    let (fine_width, fine_height) = (fine_layout.width, fine_layout.height);
    let (span, fine_span) = (coarse_layout.span, fine_layout.span);
    let mut children = RowStencils::new(2, fine_width);
    let mut out = RowStencils::new(1, coarse_layout.width);
    let count = band.coarse[0].len() / (2 * span);
    for row in 0..count {
        let cy = band.first + row;
        for j in 0..2 {
            let y = 2 * cy + j;
            let part = children.row_mut(j, fine_width);
            if y >= fine_height {
                // A missing row of children (odd height) has the zero stencil.
                part.into_iter().for_each(|p| p.fill(0.0));
                continue;
            }
            fine_rows(y, part);
            if let Some(diagonal) = band.fine.as_mut() {
                let slots = (2 * row + j) * 2 * fine_span..(2 * row + j + 1) * 2 * fine_span;
                let rows = PlaneRows {
                    diagonal: &mut diagonal[slots],
                    inverse: &mut [],
                    east: &mut [],
                    south: &mut [],
                };
                fill_plane_row(fine_layout, y + 1, children.row(j, fine_width), rows);
            }
        }
        coarsen_row(
            children.row(0, fine_width),
            children.row(1, fine_width),
            out.row_mut(0, coarse_layout.width),
        );
        let slots = row * 2 * span..(row + 1) * 2 * span;
        let [diagonal, inverse, east, south] = &mut band.coarse;
        let rows = PlaneRows {
            diagonal: &mut diagonal[slots.clone()],
            inverse: &mut inverse[slots.clone()],
            east: &mut east[slots.clone()],
            south: &mut south[slots],
        };
        fill_plane_row(coarse_layout, cy + 1, out.row(0, coarse_layout.width), rows);
    }
}

/// A coarse row of stencils `[diagonal, east, south]` (x order, `width` cells) from the two
/// rows of children `first` and `second` (each `[diagonal, east, south]`, x order).
pub(super) fn coarsen_row(
    [d0, e0, s0]: [&[f32]; 3],
    [d1, e1, s1]: [&[f32]; 3],
    [diagonals, easts, souths]: [&mut [f32]; 3],
) {
    let width = diagonals.len();
    // Children (x, y) = (2 cx + i, 2 cy + j) as cij; a missing column (odd width) is 0.
    let child = |row: &[f32], x: usize| row.get(x).copied().unwrap_or(0.0);
    for cx in 0..width {
        let (x, x1) = (2 * cx, 2 * cx + 1);
        let diagonal_sum = d0[x] + child(d0, x1) + d1[x] + child(d1, x1);
        // The block's inner edges: c00-c10, c01-c11, c00-c01, c10-c11.
        let inner = e0[x] + e1[x] + s0[x] + child(s0, x1);
        diagonals[cx] = diagonal_sum - 2.0 * inner;
        easts[cx] = child(e0, x1) + child(e1, x1);
        souths[cx] = s1[x] + child(s1, x1);
    }
}
