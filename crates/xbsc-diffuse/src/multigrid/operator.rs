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
    pub(super) inverse: Vec<f32>,
    /// The east, west, south and north weight planes, one after the other; empty at the
    /// pixels, whose weights are all 1.
    pub(super) weights: Vec<f32>,
    /// Every cell's stencil towards east and south, row by row: what coarsening reads.
    pub(super) row_stencils: RowStencils,
}

/// The stencils of a level's cells towards east and south, each part in its own array, row by
/// row (`width` values a row), so that building them and coarsening them vectorise.
#[derive(Default)]
pub(super) struct RowStencils {
    pub(super) diagonal: Vec<f32>,
    pub(super) east: Vec<f32>,
    pub(super) south: Vec<f32>,
}

impl RowStencils {
    pub(super) fn resize(&mut self, cells: usize) -> Result<(), DiffuseError> {
        try_refill(&mut self.diagonal, cells, 0.0)?;
        try_refill(&mut self.east, cells, 0.0)?;
        try_refill(&mut self.south, cells, 0.0)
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
    /// [`Operator::fill_planes`] and nothing else, so planes of the right size are kept as
    /// they are: their padding is still 0.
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
        self.row_stencils.resize(width * height)?;
        let cells = self.layout.plane_len();
        try_refill(&mut self.diagonal, cells, 0.0)?;
        try_refill(&mut self.inverse, cells, 0.0)?;
        if weighted {
            try_refill(&mut self.weights, 4 * cells, 0.0)
        } else {
            self.weights = Vec::new();
            Ok(())
        }
    }

    /// Fills the planes from [`Operator::row_stencils`]: `d`, `1 / d` and, at a coarse level,
    /// the four weights (west and north being the east and south weights of the neighbours).
    pub(super) fn fill_planes(&mut self) {
        let layout = self.layout;
        let (width, plane) = (layout.width, layout.plane_len());
        for yp in 1..=layout.height {
            let y = yp - 1;
            let [diagonals, easts, souths] = self.row_stencils.row(y, width);
            for colour in 0..2 {
                let (n, shift) = (layout.count(yp, colour), Layout::shift(yp, colour));
                let start = layout.plane_row(yp, colour) + 1;
                let cells = |row| every_other(row, shift);
                let slots = start..start + n;
                for ((d, inverse), diagonal) in self.diagonal[slots.clone()]
                    .iter_mut()
                    .zip(&mut self.inverse[slots.clone()])
                    .zip(cells(diagonals))
                {
                    *d = diagonal;
                    *inverse = if diagonal > 0.0 { 1.0 / diagonal } else { 0.0 };
                }
                if self.weights.is_empty() {
                    continue;
                }
                let [east, west, south, north] = [0, 1, 2, 3].map(|w| w * plane + start);
                for (weight, value) in self.weights[east..east + n].iter_mut().zip(cells(easts)) {
                    *weight = value;
                }
                for (weight, value) in self.weights[south..south + n].iter_mut().zip(cells(souths))
                {
                    *weight = value;
                }
                // West: the east weight of the cell to the left (none left of x = 0).
                let wests = &mut self.weights[west..west + n];
                if shift == 1 {
                    for (weight, value) in wests.iter_mut().zip(easts.iter().step_by(2)) {
                        *weight = *value;
                    }
                } else if let Some((first, rest)) = wests.split_first_mut() {
                    *first = 0.0;
                    for (weight, value) in rest.iter_mut().zip(easts[1..].iter().step_by(2)) {
                        *weight = *value;
                    }
                }
                // North: the south weight of the cell above (none above y = 0).
                let norths = &mut self.weights[north..north + n];
                if y > 0 {
                    let [_, _, above] = self.row_stencils.row(y - 1, width);
                    for (weight, value) in norths.iter_mut().zip(cells(above)) {
                        *weight = value;
                    }
                } else {
                    norths.fill(0.0);
                }
            }
        }
    }

    pub(super) fn is_unknown(&self, x: usize, y: usize) -> bool {
        self.row_stencils.diagonal[y * self.layout.width + x] > 0.0
    }

    /// The stencil of cell `(x, y)` towards `(x + 1, y)` and `(x, y + 1)`; 0 outside the grid.
    pub(super) fn half_stencil(&self, x: usize, y: usize) -> HalfStencil {
        let layout = &self.layout;
        if x >= layout.width || y >= layout.height {
            return HalfStencil::default();
        }
        let i = y * layout.width + x;
        let stencils = &self.row_stencils;
        HalfStencil {
            diagonal: stencils.diagonal[i],
            east: stencils.east[i],
            south: stencils.south[i],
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
}
