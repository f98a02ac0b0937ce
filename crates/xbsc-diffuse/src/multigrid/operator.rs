//! The 5-point operator of one level: its stencils, row by row and in the layout's planes.

use crate::grid::try_refill;
use crate::layout::Layout;
use crate::DiffuseError;

/// The 5-point operator of one level.
#[derive(Default)]
pub(crate) struct Operator {
    pub(crate) layout: Layout,
    /// `d_p`, 0 where `p` is not an unknown (where the kernels keep every vector at 0).
    pub(super) diagonal: Vec<f32>,
    /// `1 / d_p`, 0 where `p` is not an unknown: relaxation multiplies rather than divides.
    /// Empty at the pixels, where it is the same for the unknowns of a row but its ends
    /// ([`super::kernels::Inverse::Pixels`]).
    pub(super) inverse: Vec<f32>,
    /// The east and south weight planes, one after the other (a cell's west and north weights
    /// are its neighbours' east and south ones); empty at the pixels, whose weights are all 1.
    pub(super) weights: Vec<f32>,
}

/// The stencils of a few grid rows of a level towards east and south in x order, each part in
/// its own array (`width` values a row), so that making them and coarsening them vectorise:
/// what coarsening reads and writes, two rows of children and a coarse row at a time (the
/// levels keep only their planes).
#[derive(Default)]
pub(super) struct RowStencils {
    pub(super) diagonal: Vec<f32>,
    pub(super) east: Vec<f32>,
    pub(super) south: Vec<f32>,
}

impl RowStencils {
    /// `rows` rows of `width` cells, all 0 (a small scratch: a failed allocation aborts, as
    /// any small one does).
    pub(super) fn new(rows: usize, width: usize) -> RowStencils {
        let zeros = || vec![0.0; rows * width];
        RowStencils {
            diagonal: zeros(),
            east: zeros(),
            south: zeros(),
        }
    }

    /// Row `y` of a grid `width` cells wide: diagonal, east, south.
    pub(super) fn row(&self, y: usize, width: usize) -> [&[f32]; 3] {
        let cells = y * width..(y + 1) * width;
        [
            &self.diagonal[cells.clone()],
            &self.east[cells.clone()],
            &self.south[cells],
        ]
    }

    /// Row `y` of a grid `width` cells wide, mutable.
    pub(super) fn row_mut(&mut self, y: usize, width: usize) -> [&mut [f32]; 3] {
        let cells = y * width..(y + 1) * width;
        [
            &mut self.diagonal[cells.clone()],
            &mut self.east[cells.clone()],
            &mut self.south[cells],
        ]
    }
}

/// Row `y` of the pixels' stencils into `out` (diagonal, east, south), from `fixed`
/// (`fixed[y * width + x]` for a fixed pixel, the others unknowns) of a `width` x `height`
/// grid. Each part in a loop of its own that vectorises: a free pixel's diagonal counts its
/// neighbours inside the grid; a weight is 1 between two free pixels.
pub(super) fn pixel_row(
    fixed: &[bool],
    (width, height): (usize, usize),
    y: usize,
    [diagonals, easts, souths]: [&mut [f32]; 3],
) {
    let free = |is_fixed: &bool| if *is_fixed { 0.0 } else { 1.0 };
    let row = &fixed[y * width..(y + 1) * width];
    let vertical = f32::from(u8::from(y > 0) + u8::from(y + 1 < height));
    for (d, is_fixed) in diagonals.iter_mut().zip(row) {
        *d = free(is_fixed) * (vertical + 2.0);
    }
    // The ends have one horizontal neighbour fewer (a single column none).
    diagonals[0] -= free(&row[0]);
    diagonals[width - 1] -= free(&row[width - 1]);
    for (e, pair) in easts.iter_mut().zip(row.windows(2)) {
        *e = free(&pair[0]) * free(&pair[1]);
    }
    easts[width - 1] = 0.0;
    if y + 1 < height {
        let below = &fixed[(y + 1) * width..(y + 2) * width];
        for ((s, is_fixed), below) in souths.iter_mut().zip(row).zip(below) {
            *s = free(is_fixed) * free(below);
        }
    } else {
        souths.fill(0.0);
    }
}

/// `row[start]`, `row[start + 2]`, ...
pub(super) fn every_other(row: &[f32], start: usize) -> impl Iterator<Item = f32> + '_ {
    row[start..].iter().step_by(2).copied()
}

/// The stencil of one cell towards its east and south neighbours.
#[derive(Clone, Copy, Default)]
pub(super) struct HalfStencil {
    pub(super) diagonal: f32,
    pub(super) east: f32,
    pub(super) south: f32,
}
impl Operator {
    /// Sizes the planes for a `width` x `height` grid. Every cell is written by
    /// [`fill_plane_row`] and nothing else, so planes of the right size are kept as they are:
    /// their padding is still 0.
    pub(super) fn resize(
        &mut self,
        width: usize,
        height: usize,
        weighted: bool,
    ) -> Result<(), DiffuseError> {
        let layout = Layout::new(width, height);
        if layout == self.layout && weighted != self.weights.is_empty() && !self.diagonal.is_empty()
        {
            return Ok(());
        }
        self.layout = layout;
        let cells = self.layout.plane_len();
        try_refill(&mut self.diagonal, cells, 0.0)?;
        if weighted {
            try_refill(&mut self.inverse, cells, 0.0)?;
            try_refill(&mut self.weights, 2 * cells, 0.0)
        } else {
            self.inverse = Vec::new();
            self.weights = Vec::new();
            Ok(())
        }
    }

    /// The planes (for [`crate::Solver::prepare`]).
    pub(super) fn planes_mut(&mut self) -> [&mut [f32]; 3] {
        [&mut self.diagonal, &mut self.inverse, &mut self.weights]
    }

    /// The diagonal plane: positive exactly at the unknowns.
    pub(crate) fn diagonal_plane(&self) -> &[f32] {
        &self.diagonal
    }

    pub(super) fn is_unknown(&self, x: usize, y: usize) -> bool {
        self.diagonal[self.layout.index(1, x, y, 0)] > 0.0
    }

    /// The stencil of cell `(x, y)` towards `(x + 1, y)` and `(x, y + 1)`; 0 outside the grid.
    pub(super) fn half_stencil(&self, x: usize, y: usize) -> HalfStencil {
        let layout = &self.layout;
        if x >= layout.width || y >= layout.height {
            return HalfStencil::default();
        }
        if self.weights.is_empty() {
            // The pixels: weight 1 between two unknowns.
            let both = |x1: usize, y1: usize| {
                let inside = x1 < layout.width && y1 < layout.height;
                f32::from(u8::from(
                    inside && self.is_unknown(x, y) && self.is_unknown(x1, y1),
                ))
            };
            return HalfStencil {
                diagonal: self.diagonal[layout.index(1, x, y, 0)],
                east: both(x + 1, y),
                south: both(x, y + 1),
            };
        }
        let i = layout.index(1, x, y, 0);
        HalfStencil {
            diagonal: self.diagonal[i],
            east: self.weights[i],
            south: self.weights[layout.plane_len() + i],
        }
    }

    /// `x = 0` at the cells that are not unknowns (the fixed pixels of a warm start).
    pub(crate) fn keep_unknowns<const N: usize>(&self, x: &mut [f32]) {
        let span = self.layout.span;
        for (m, row) in x.chunks_exact_mut(span).enumerate() {
            // Vector row m is channel m % N of plane row m / N.
            let plane_row = m / N * span;
            let diagonal = &self.diagonal[plane_row..plane_row + span];
            for (value, &d) in row.iter_mut().zip(diagonal) {
                if d <= 0.0 {
                    *value = 0.0;
                }
            }
        }
    }

    /// The pixels' planes from `fixed` (`fixed[y * width + x]` for a fixed pixel, the others
    /// unknowns), when there is no coarse level; otherwise coarsening writes them on its way
    /// ([`super::galerkin::Finer::Pixels`]).
    pub(super) fn set_pixels(&mut self, fixed: &[bool]) {
        let layout = self.layout;
        let mut row = RowStencils::new(1, layout.width);
        let rows = 2 * layout.span;
        let planes = self.diagonal.chunks_exact_mut(rows);
        for (y, diagonal) in planes.skip(1).take(layout.height).enumerate() {
            pixel_row(
                fixed,
                (layout.width, layout.height),
                y,
                row.row_mut(0, layout.width),
            );
            let rows = PlaneRows {
                diagonal,
                inverse: &mut [],
                east: &mut [],
                south: &mut [],
            };
            fill_plane_row(&layout, y + 1, row.row(0, layout.width), rows);
        }
    }

    /// Row `y` of a coarse level's stencils in x order into `[diagonal, east, south]`
    /// (`width` cells each), read from its planes.
    pub(super) fn stencil_row(&self, y: usize, [diagonals, easts, souths]: [&mut [f32]; 3]) {
        let layout = &self.layout;
        let (yp, plane) = (y + 1, layout.plane_len());
        for colour in 0..2 {
            let (n, shift) = (layout.count(yp, colour), Layout::shift(yp, colour));
            let start = layout.plane_row(yp, colour) + 1;
            let cells = start..start + n;
            let parts = [
                (&mut *diagonals, &self.diagonal[cells.clone()]),
                (&mut *easts, &self.weights[cells.clone()]),
                (
                    &mut *souths,
                    &self.weights[plane + start..plane + start + n],
                ),
            ];
            for (out, values) in parts {
                for (slot, &value) in out[shift..].iter_mut().step_by(2).zip(values) {
                    *slot = value;
                }
            }
        }
    }
}

/// The two colour rows of one grid row (`2 span` slots) in each of a level's planes;
/// `inverse`, `east` and `south` are empty at the pixels.
pub(super) struct PlaneRows<'a> {
    pub(super) diagonal: &'a mut [f32],
    pub(super) inverse: &'a mut [f32],
    pub(super) east: &'a mut [f32],
    pub(super) south: &'a mut [f32],
}

/// Fills padded row `yp` of a level's planes (`rows`) from the row's stencils
/// `[diagonal, east, south]` in x order: `d` and, at a coarse level, `1 / d` and the east and
/// south weights (the kernels read a cell's west and north weights as its neighbours' east and
/// south ones).
pub(super) fn fill_plane_row(
    layout: &Layout,
    yp: usize,
    [diagonals, easts, souths]: [&[f32]; 3],
    rows: PlaneRows,
) {
    let span = layout.span;
    for colour in 0..2 {
        let (n, shift) = (layout.count(yp, colour), Layout::shift(yp, colour));
        let start = colour * span + 1;
        let cells = |row| every_other(row, shift);
        let slots = start..start + n;
        for (d, diagonal) in rows.diagonal[slots.clone()]
            .iter_mut()
            .zip(cells(diagonals))
        {
            *d = diagonal;
        }
        if rows.inverse.is_empty() {
            continue;
        }
        for (inverse, &d) in rows.inverse[slots.clone()]
            .iter_mut()
            .zip(&rows.diagonal[slots.clone()])
        {
            *inverse = if d > 0.0 { 1.0 / d } else { 0.0 };
        }
        for (weight, value) in rows.east[slots.clone()].iter_mut().zip(cells(easts)) {
            *weight = value;
        }
        for (weight, value) in rows.south[slots].iter_mut().zip(cells(souths)) {
            *weight = value;
        }
    }
}
