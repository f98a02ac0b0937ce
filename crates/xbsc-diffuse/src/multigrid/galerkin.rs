//! Galerkin coarsening: the operator `P^T A P` of a level on the 2 x 2 blocks of its cells.

use super::operator::Operator;

/// The Galerkin operator `P^T A P` of `fine` on the 2 x 2 blocks (see the module documentation).
pub(super) fn coarsen(fine: &Operator, coarse: &mut Operator) {
    let (fine_width, fine_height) = (fine.layout.width, fine.layout.height);
    // A missing row of children (odd height) has the zero stencil.
    let zeros = vec![0.0; fine_width];
    for cy in 0..coarse.layout.height {
        let first = fine.row_stencils.row(2 * cy, fine_width);
        let second = if 2 * cy + 1 < fine_height {
            fine.row_stencils.row(2 * cy + 1, fine_width)
        } else {
            [&zeros[..], &zeros[..], &zeros[..]]
        };
        coarsen_row(first, second, coarse, cy);
    }
    coarse.fill_planes();
}

/// Row `cy` of the coarse stencils of `coarse` from the two rows of children `first` and
/// `second` (each `[diagonal, east, south]`).
pub(super) fn coarsen_row(
    [d0, e0, s0]: [&[f32]; 3],
    [d1, e1, s1]: [&[f32]; 3],
    coarse: &mut Operator,
    cy: usize,
) {
    let width = coarse.layout.width;
    let [diagonals, easts, souths] = coarse.row_stencils.row_mut(cy, width);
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
