//! The 5-point operator of one level: its stencils, row by row and in the layout's planes.

use super::galerkin::coarsen_row;
use crate::grid::try_refill;
use crate::layout::Layout;
use crate::simd::wide;
use crate::DiffuseError;

/// The 5-point operator of one level.
#[derive(Default)]
pub(crate) struct Operator {
    pub(crate) layout: Layout,
    /// `d_p`, 0 where `p` is not an unknown (where the kernels keep every vector at 0).
    pub(super) diagonal: Vec<f32>,
    /// `1 / d_p`, 0 where `p` is not an unknown: relaxation multiplies rather than divides.
    pub(super) inverse: Vec<f32>,
    /// The east and south weight planes, one after the other (a cell's west and north weights
    /// are its neighbours' east and south ones); empty at the pixels, whose weights are all 1.
    pub(super) weights: Vec<f32>,
    /// Every cell's stencil towards east and south, row by row: what coarsening reads. Empty
    /// at the pixels, whose rows are made from the fixed pixels as they are needed
    /// ([`Operator::set_pixels`]).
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
        if weighted {
            self.row_stencils.resize(width * height)?;
        } else {
            self.row_stencils = RowStencils::default();
        }
        let cells = self.layout.plane_len();
        try_refill(&mut self.diagonal, cells, 0.0)?;
        try_refill(&mut self.inverse, cells, 0.0)?;
        if weighted {
            try_refill(&mut self.weights, 2 * cells, 0.0)
        } else {
            self.weights = Vec::new();
            Ok(())
        }
    }

    /// Fills the planes from [`Operator::row_stencils`] (see [`Operator::fill_plane_row`]).
    pub(super) fn fill_planes(&mut self) {
        let width = self.layout.width;
        let stencils = std::mem::take(&mut self.row_stencils);
        for y in 0..self.layout.height {
            self.fill_plane_row(y, stencils.row(y, width));
        }
        self.row_stencils = stencils;
    }

    /// Fills row `y` of the planes from the row's stencils `[diagonal, east, south]`: `d`,
    /// `1 / d` and, at a coarse level, the east and south weights (the kernels read a cell's
    /// west and north weights as its neighbours' east and south ones).
    pub(super) fn fill_plane_row(&mut self, y: usize, [diagonals, easts, souths]: [&[f32]; 3]) {
        let layout = self.layout;
        let plane = layout.plane_len();
        let yp = y + 1;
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
            let (east, south) = (start, plane + start);
            for (weight, value) in self.weights[east..east + n].iter_mut().zip(cells(easts)) {
                *weight = value;
            }
            for (weight, value) in self.weights[south..south + n].iter_mut().zip(cells(souths)) {
                *weight = value;
            }
        }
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
        let i = y * layout.width + x;
        let stencils = &self.row_stencils;
        HalfStencil {
            diagonal: stencils.diagonal[i],
            east: stencils.east[i],
            south: stencils.south[i],
        }
    }

    /// `||x||_2` over the unknowns of a one-channel vector: per row in `f32`, with eight
    /// partial sums so that it vectorises, accumulated in `f64`.
    pub(crate) fn unknowns_norm(&self, x: &[f32]) -> f64 {
        wide(
            #[inline(always)]
            || self.unknowns_square(x),
        )
        .sqrt()
    }

    #[inline(always)]
    fn unknowns_square(&self, x: &[f32]) -> f64 {
        let span = self.layout.span;
        let mut square = 0.0f64;
        for (row, diagonal) in x.chunks_exact(span).zip(self.diagonal.chunks_exact(span)) {
            let mut partial = [0.0f32; 8];
            let (groups, diagonals) = (row.chunks_exact(8), diagonal.chunks_exact(8));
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
            square += f64::from(tail + partial.iter().sum::<f32>());
        }
        square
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
    /// unknowns), and the first coarse level's operator from them, when there is one: two
    /// rows of the pixels' stencils at a time, so that they are never all stored.
    pub(super) fn set_pixels(
        &mut self,
        fixed: &[bool],
        coarse: Option<&mut Operator>,
    ) -> Result<(), DiffuseError> {
        let (width, height) = (self.layout.width, self.layout.height);
        let mut rows = RowStencils::default();
        rows.resize(2 * width)?;
        let mut coarse = coarse;
        for y0 in (0..height).step_by(2) {
            for (j, y) in (y0..height.min(y0 + 2)).enumerate() {
                pixel_row(fixed, (width, height), y, rows.row_mut(j, width));
                self.fill_plane_row(y, rows.row(j, width));
            }
            if y0 + 1 >= height {
                // A missing row of children (odd height) has the zero stencil.
                for part in rows.row_mut(1, width) {
                    part.fill(0.0);
                }
            }
            if let Some(coarse) = coarse.as_mut() {
                coarsen_row(rows.row(0, width), rows.row(1, width), coarse, y0 / 2);
            }
        }
        if let Some(coarse) = coarse {
            coarse.fill_planes();
        }
        Ok(())
    }
}
