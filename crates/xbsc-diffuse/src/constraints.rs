//! The fixed pixels of a diffusion problem, and the rasteriser that puts curve colours on them.

use crate::grid::{try_copy, try_filled, Grid};
use crate::DiffuseError;

/// How far from a curve a pixel centre may lie and still take the curve's colour, in pixels.
///
/// Any 4-neighbour step between pixel centres that crosses a curve has one end within 0.5 px of
/// the crossing point, so a band of half-width 0.5 already blocks leaks through a closed curve
/// coloured on both sides; 1 px gives every side at least one full pixel.
pub const BAND_HALF_WIDTH: f64 = 1.0;

/// The fixed pixels of a diffusion problem and their values.
///
/// Fixed pixels are Dirichlet values; every other pixel is free and gets the solution of the
/// Laplace equation. Values are `channels` interleaved `f32` per pixel, colours in `0..=1`.
#[derive(Clone, Debug)]
pub struct Constraints {
    grid: Grid,
    fixed: Vec<bool>,
    values: Vec<f32>,
    /// Distance from the pixel centre to the curve that set it; `f32::INFINITY` when free. The
    /// nearest curve wins a pixel that several curves reach. Empty until a curve or
    /// [`Constraints::set_fixed`] writes one: a solve never reads it, and constraints read from
    /// an image ([`Constraints::from_rgba8`]) need not keep its 4 bytes a pixel. The empty list
    /// stands for 0 at the fixed pixels (no curve takes them) and `f32::INFINITY` at the free
    /// ones.
    claim_distance: Vec<f32>,
    fixed_count: usize,
}

/// A rectangle of pixels, `x0..=x1` by `y0..=y1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelBox {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

impl PixelBox {
    /// Whether pixel `(x, y)` is in the box.
    pub fn contains(&self, (x, y): (u32, u32)) -> bool {
        (self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)
    }

    /// Whether the two boxes share a pixel.
    pub fn meets(&self, other: &PixelBox) -> bool {
        self.x0 <= other.x1 && other.x0 <= self.x1 && self.y0 <= other.y1 && other.y0 <= self.y1
    }

    /// The smallest box holding both.
    pub fn union(&self, other: &PixelBox) -> PixelBox {
        PixelBox {
            x0: self.x0.min(other.x0),
            y0: self.y0.min(other.y0),
            x1: self.x1.max(other.x1),
            y1: self.y1.max(other.y1),
        }
    }
}

/// A polyline vertex after cleaning: finite position and its two optional side colours.
#[derive(Clone, Copy)]
struct Vertex {
    position: (f64, f64),
    left: Option<[f32; 4]>,
    right: Option<[f32; 4]>,
}

impl Constraints {
    /// An empty problem (every pixel free) of `width` x `height` pixels with 3 or 4 channels.
    /// The size is checked (see [`Grid::new`]) before anything is allocated.
    pub fn new(width: u32, height: u32, channels: usize) -> Result<Self, DiffuseError> {
        let grid = Grid::new(width, height, channels)?;
        Ok(Constraints {
            grid,
            fixed: try_filled(grid.pixel_count(), false)?,
            values: try_filled(grid.value_count(), 0.0)?,
            claim_distance: Vec::new(),
            fixed_count: 0,
        })
    }

    /// Reads the constraint image format of `xbsc diffuse`: 8-bit RGBA rows, top row first;
    /// a pixel with alpha 255 is fixed at its RGB colour (divided by 255), any other is free.
    /// The problem has 3 channels.
    pub fn from_rgba8(width: u32, height: u32, rgba: &[u8]) -> Result<Self, DiffuseError> {
        let grid = Grid::new(width, height, 3)?;
        if rgba.len() != grid.pixel_count() * 4 {
            return Err(DiffuseError::ImageSize {
                width,
                height,
                bytes: rgba.len(),
            });
        }
        let mut constraints = Constraints {
            grid,
            fixed: try_filled(grid.pixel_count(), false)?,
            values: try_filled(grid.value_count(), 0.0)?,
            claim_distance: Vec::new(),
            fixed_count: 0,
        };
        for (index, pixel) in rgba.chunks_exact(4).enumerate() {
            if pixel[3] == 255 {
                constraints.fixed[index] = true;
                for (value, &byte) in constraints.values[index * 3..index * 3 + 3]
                    .iter_mut()
                    .zip(pixel)
                {
                    *value = f32::from(byte) / 255.0;
                }
                constraints.fixed_count += 1;
            }
        }
        Ok(constraints)
    }

    /// The constraint image format of `xbsc diffuse`: 8-bit RGBA rows, top row first. A fixed
    /// pixel is written with its first three channels (clamped to `0..=1`, times 255, rounded)
    /// and alpha 255; a free pixel is `[0, 0, 0, 0]`. The fourth channel of a 4-channel problem
    /// is not written, since alpha marks the fixed pixels.
    pub fn to_rgba8(&self) -> Vec<u8> {
        let channels = self.grid.channels();
        let mut rgba = vec![0u8; self.grid.pixel_count() * 4];
        for (index, pixel) in rgba.chunks_exact_mut(4).enumerate() {
            if self.fixed[index] {
                for (byte, &value) in pixel
                    .iter_mut()
                    .zip(&self.values[index * channels..index * channels + 3])
                {
                    *byte = unit_to_u8(value);
                }
                pixel[3] = 255;
            }
        }
        rgba
    }

    pub fn grid(&self) -> Grid {
        self.grid
    }

    pub fn width(&self) -> u32 {
        self.grid.width()
    }

    pub fn height(&self) -> u32 {
        self.grid.height()
    }

    pub fn channels(&self) -> usize {
        self.grid.channels()
    }

    /// A copy, or [`DiffuseError::OutOfMemory`] where `clone` would abort: a session that keeps
    /// the last problem's constraints copies a whole picture's worth of them.
    pub fn try_clone(&self) -> Result<Constraints, DiffuseError> {
        let copy = |values: &[f32]| -> Result<Vec<f32>, DiffuseError> {
            let mut vector = Vec::new();
            try_copy(&mut vector, values)?;
            Ok(vector)
        };
        let mut fixed = Vec::new();
        try_copy(&mut fixed, &self.fixed)?;
        Ok(Constraints {
            grid: self.grid,
            fixed,
            values: copy(&self.values)?,
            claim_distance: copy(&self.claim_distance)?,
            fixed_count: self.fixed_count,
        })
    }

    /// The number of fixed pixels.
    pub fn fixed_count(&self) -> usize {
        self.fixed_count
    }

    /// One flag per pixel, row by row: `true` where the pixel is fixed.
    pub fn fixed_mask(&self) -> &[bool] {
        &self.fixed
    }

    /// The values, `channels` per pixel, row by row; meaningful only at fixed pixels (0 elsewhere).
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// The fixed-pixel flags and the values, for a solve that writes its solution over the
    /// values ([`crate::solve_owned`]).
    pub(crate) fn into_parts(self) -> (Vec<bool>, Vec<f32>) {
        (self.fixed, self.values)
    }

    /// Whether pixel `(x, y)` is fixed; `false` outside the grid.
    pub fn is_fixed(&self, x: u32, y: u32) -> bool {
        self.index(x, y).is_some_and(|index| self.fixed[index])
    }

    /// The fixed value of pixel `(x, y)`, or `None` when it is free or outside the grid.
    pub fn fixed_value(&self, x: u32, y: u32) -> Option<&[f32]> {
        let index = self.index(x, y).filter(|&index| self.fixed[index])?;
        let channels = self.grid.channels();
        Some(&self.values[index * channels..(index + 1) * channels])
    }

    /// Makes every pixel free again, keeping the allocation (for an editor redrawing each frame).
    pub fn clear(&mut self) {
        self.fixed.fill(false);
        self.values.fill(0.0);
        self.claim_distance.fill(f32::INFINITY);
        self.fixed_count = 0;
    }

    /// Fixes pixel `(x, y)` at `value` (one entry per channel; missing entries are 0, extra ones
    /// ignored), overriding any curve colour there. Pixels outside the grid are ignored, as a
    /// canvas clips what is drawn outside it.
    pub fn set_fixed(&mut self, x: u32, y: u32, value: &[f32]) {
        let Some(index) = self.index(x, y) else {
            return;
        };
        let channels = self.grid.channels();
        let mut padded = [0.0f32; 4];
        for (slot, &component) in padded.iter_mut().zip(value) {
            *slot = component;
        }
        self.write_pixel(index, &padded[..channels], 0.0);
        // A later curve never takes an explicitly set pixel.
        self.claims()[index] = f32::NEG_INFINITY;
    }

    /// Makes pixel `(x, y)` free again, as if nothing had been drawn there; later curves may
    /// claim it. For painting order: a stroke drawn over others frees their curves' pixels
    /// inside it before drawing its own. Pixels outside the grid are ignored.
    pub fn set_free(&mut self, x: u32, y: u32) {
        let Some(index) = self.index(x, y) else {
            return;
        };
        if self.fixed[index] {
            self.fixed[index] = false;
            self.fixed_count -= 1;
        }
        let channels = self.grid.channels();
        self.values[index * channels..(index + 1) * channels].fill(0.0);
        if !self.claim_distance.is_empty() {
            self.claim_distance[index] = f32::INFINITY;
        }
    }

    /// The claim distances, made from the fixed pixels if they are not kept (see
    /// [`Constraints::claim_distance`]).
    fn claims(&mut self) -> &mut [f32] {
        if self.claim_distance.is_empty() {
            let fixed = &self.fixed;
            self.claim_distance = fixed
                .iter()
                .map(|&is_fixed| if is_fixed { 0.0 } else { f32::INFINITY })
                .collect();
        }
        &mut self.claim_distance
    }

    /// Rasterises a polyline whose vertices carry optional side colours.
    ///
    /// `points` are in pixels (pixel `(i, j)` has its centre at `(i + 0.5, j + 0.5)`, y down).
    /// `left[k]` and `right[k]` are the colours at vertex `k` on the left and on the right of
    /// the polyline as seen on screen while walking from vertex 0 to the last one. With y down,
    /// a pixel centre `c` near the segment `a -> b` is on the **left** when
    /// `cross(b - a, c - a) = (b.x - a.x)(c.y - a.y) - (b.y - a.y)(c.x - a.x) < 0`, on the
    /// right when it is `> 0`; a centre exactly on the curve gets the mean of the two colours
    /// (or the one that exists). Near a vertex the sign is taken against the mean of the two
    /// unit directions meeting there, so the outer wedge of a corner gets a side too.
    ///
    /// Every pixel whose centre lies within [`BAND_HALF_WIDTH`] of the polyline takes the colour
    /// of its side, linearly interpolated along the segment; where only one end of a segment
    /// has a colour on a side, that colour holds along the whole segment. `None` on both ends
    /// leaves that side free. Pixels beyond the two ends of an open polyline are not touched.
    /// A pixel reached by several curves keeps the colour of the nearest (the first drawn on a
    /// tie); [`Constraints::set_fixed`] pixels are never overwritten.
    ///
    /// `closed` adds the segment from the last vertex back to the first. Non-finite points are
    /// dropped, as are repeated points; missing colour entries (lists shorter than `points`)
    /// count as `None`. Fewer than two distinct points draw nothing.
    pub fn draw_polyline(
        &mut self,
        points: &[(f64, f64)],
        left: &[Option<[f32; 4]>],
        right: &[Option<[f32; 4]>],
        closed: bool,
    ) {
        let all = PixelBox {
            x0: 0,
            y0: 0,
            x1: self.grid.width() - 1,
            y1: self.grid.height() - 1,
        };
        self.draw_polyline_within(points, left, right, closed, all);
    }

    /// [`Constraints::draw_polyline`] writing only the pixels of `within`: each of them ends as
    /// the whole polyline's drawing leaves it, so a caller that redraws an edited part of a
    /// problem (the pixels of the box made free, then every curve that reaches the box drawn
    /// again in order) gets the problem a fresh drawing gives, to the bit.
    pub fn draw_polyline_within(
        &mut self,
        points: &[(f64, f64)],
        left: &[Option<[f32; 4]>],
        right: &[Option<[f32; 4]>],
        closed: bool,
        within: PixelBox,
    ) {
        let mut vertices: Vec<Vertex> = Vec::with_capacity(points.len());
        for (k, &position) in points.iter().enumerate() {
            if !(position.0.is_finite() && position.1.is_finite()) {
                continue;
            }
            if vertices
                .last()
                .is_some_and(|last| same_point(last.position, position))
            {
                continue;
            }
            vertices.push(Vertex {
                position,
                left: left.get(k).copied().flatten(),
                right: right.get(k).copied().flatten(),
            });
        }
        if closed
            && vertices.len() > 1
            && same_point(vertices[0].position, vertices[vertices.len() - 1].position)
        {
            vertices.pop();
        }
        let count = vertices.len();
        if count < 2 {
            return;
        }
        // Two points cannot enclose anything: a closed two-point polyline is drawn as open.
        let closed = closed && count >= 3;
        let segment_count = if closed { count } else { count - 1 };
        let direction = |k: usize| {
            let a = vertices[k].position;
            let b = vertices[(k + 1) % count].position;
            unit((b.0 - a.0, b.1 - a.1))
        };
        // The tangent at a vertex: the mean of the unit directions meeting there.
        let tangents: Vec<(f64, f64)> = (0..count)
            .map(|k| {
                let outgoing = if closed || k + 1 < count {
                    Some(direction(k))
                } else {
                    None
                };
                let incoming = if closed || k > 0 {
                    Some(direction((k + count - 1) % count))
                } else {
                    None
                };
                match (incoming, outgoing) {
                    (Some(i), Some(o)) => (i.0 + o.0, i.1 + o.1),
                    (Some(d), None) | (None, Some(d)) => d,
                    (None, None) => (0.0, 0.0),
                }
            })
            .collect();
        for segment in 0..segment_count {
            let start = vertices[segment];
            let end_index = (segment + 1) % count;
            let end = vertices[end_index];
            let open_start = !closed && segment == 0;
            let open_end = !closed && segment + 1 == segment_count;
            self.draw_segment(
                &start,
                &end,
                (tangents[segment], tangents[end_index]),
                (open_start, open_end),
                within,
            );
        }
    }

    fn draw_segment(
        &mut self,
        start: &Vertex,
        end: &Vertex,
        (start_tangent, end_tangent): ((f64, f64), (f64, f64)),
        (open_start, open_end): (bool, bool),
        within: PixelBox,
    ) {
        let left_colours = (start.left, end.left);
        let right_colours = (start.right, end.right);
        if left_colours == (None, None) && right_colours == (None, None) {
            return;
        }
        let (a, b) = (start.position, end.position);
        let d = (b.0 - a.0, b.1 - a.1);
        let length_squared = d.0 * d.0 + d.1 * d.1;
        if !(length_squared > 0.0 && length_squared.is_finite()) {
            return;
        }
        let r = BAND_HALF_WIDTH;
        let width = f64::from(self.grid.width());
        let height = f64::from(self.grid.height());
        // Pixel i has its centre at i + 0.5: the centres within [lo, hi] are ceil(lo - 0.5)..=floor(hi - 0.5).
        let x_first = (a.0.min(b.0) - r - 0.5).ceil().max(f64::from(within.x0));
        let x_last = (a.0.max(b.0) + r - 0.5)
            .floor()
            .min(width - 1.0)
            .min(f64::from(within.x1));
        let y_first = (a.1.min(b.1) - r - 0.5).ceil().max(f64::from(within.y0));
        let y_last = (a.1.max(b.1) + r - 0.5)
            .floor()
            .min(height - 1.0)
            .min(f64::from(within.y1));
        if x_first > x_last || y_first > y_last {
            return;
        }
        let channels = self.grid.channels();
        let (x_first, x_last, y_first, y_last) =
            (x_first as u32, x_last as u32, y_first as u32, y_last as u32);
        for y in y_first..=y_last {
            let cy = f64::from(y) + 0.5;
            for x in x_first..=x_last {
                let cx = f64::from(x) + 0.5;
                let offset = (cx - a.0, cy - a.1);
                let t = (offset.0 * d.0 + offset.1 * d.1) / length_squared;
                let (closest, side_direction, from) = if t < 0.0 {
                    if open_start {
                        continue;
                    }
                    (a, start_tangent, a)
                } else if t > 1.0 {
                    if open_end {
                        continue;
                    }
                    (b, end_tangent, b)
                } else {
                    ((a.0 + t * d.0, a.1 + t * d.1), d, a)
                };
                let distance = ((cx - closest.0).powi(2) + (cy - closest.1).powi(2)).sqrt();
                if distance > r {
                    continue;
                }
                let index = y as usize * self.grid.width() as usize + x as usize;
                let distance = distance as f32;
                if distance >= self.claims()[index] {
                    continue;
                }
                let cross = side_direction.0 * (cy - from.1) - side_direction.1 * (cx - from.0);
                let t = t.clamp(0.0, 1.0) as f32;
                let colour = if cross < 0.0 {
                    side_colour(left_colours, t)
                } else if cross > 0.0 {
                    side_colour(right_colours, t)
                } else {
                    match (side_colour(left_colours, t), side_colour(right_colours, t)) {
                        (Some(l), Some(r)) => Some(std::array::from_fn(|k| 0.5 * (l[k] + r[k]))),
                        (l, r) => l.or(r),
                    }
                };
                if let Some(colour) = colour {
                    self.write_pixel(index, &colour[..channels], distance);
                }
            }
        }
    }

    fn write_pixel(&mut self, index: usize, value: &[f32], distance: f32) {
        let channels = self.grid.channels();
        if !self.fixed[index] {
            self.fixed[index] = true;
            self.fixed_count += 1;
        }
        self.values[index * channels..(index + 1) * channels].copy_from_slice(value);
        self.claims()[index] = distance;
    }

    fn index(&self, x: u32, y: u32) -> Option<usize> {
        (x < self.grid.width() && y < self.grid.height())
            .then(|| y as usize * self.grid.width() as usize + x as usize)
    }
}

/// The colour of one side at parameter `t` of a segment whose ends carry `colours`.
fn side_colour(colours: (Option<[f32; 4]>, Option<[f32; 4]>), t: f32) -> Option<[f32; 4]> {
    match colours {
        (Some(a), Some(b)) => Some(std::array::from_fn(|k| a[k] + (b[k] - a[k]) * t)),
        (a, b) => a.or(b),
    }
}

fn same_point(a: (f64, f64), b: (f64, f64)) -> bool {
    (a.0 - b.0).abs() <= 1e-9 && (a.1 - b.1).abs() <= 1e-9
}

fn unit(v: (f64, f64)) -> (f64, f64) {
    let length = (v.0 * v.0 + v.1 * v.1).sqrt();
    if length > 0.0 {
        (v.0 / length, v.1 / length)
    } else {
        (0.0, 0.0)
    }
}

/// `0..=1` to `0..=255`, rounded (halves up); NaN maps to 0. The rounding is spelled out
/// (`round` is a library call on the baseline x86-64 target and in WebAssembly, which keeps a
/// loop over an image from vectorising): `x - trunc(x)` is exact for `0 <= x <= 255`. The
/// renderer's pictures are made with it too.
#[inline]
pub fn unit_to_u8(value: f32) -> u8 {
    if value.is_nan() {
        return 0;
    }
    let scaled = value.clamp(0.0, 1.0) * 255.0;
    let whole = scaled as u8;
    whole + u8::from(scaled - f32::from(whole) >= 0.5)
}

#[cfg(test)]
mod tests {
    use super::{unit_to_u8, Constraints};

    /// A fallible copy holds what the original holds: the fixed pixels, their values, the
    /// count, and the curve claims a later curve is drawn against.
    #[test]
    fn a_fallible_copy_is_the_original() {
        let mut original = Constraints::new(5, 4, 3).unwrap();
        original.set_fixed(1, 2, &[0.25, 0.5, 1.0]);
        original.draw_polyline(
            &[(0.0, 0.5), (4.5, 3.5)],
            &[Some([1.0, 0.0, 0.0, 1.0]); 2],
            &[Some([0.0, 0.0, 1.0, 1.0]); 2],
            true,
        );
        let copy = original.try_clone().unwrap();
        assert_eq!(copy.fixed_count(), original.fixed_count());
        assert!(copy.fixed_count() > 1);
        assert_eq!(copy.values(), original.values());
        for (x, y) in (0..5).flat_map(|x| (0..4).map(move |y| (x, y))) {
            assert_eq!(copy.is_fixed(x, y), original.is_fixed(x, y), "({x}, {y})");
        }
        // The claims came along: a second curve is judged against the first curve's distances.
        let mut a = original.clone();
        let mut b = copy;
        for c in [&mut a, &mut b] {
            c.draw_polyline(
                &[(0.0, 3.0), (4.5, 0.0)],
                &[Some([0.0, 1.0, 0.0, 1.0]); 2],
                &[Some([0.0, 1.0, 0.0, 1.0]); 2],
                true,
            );
        }
        assert_eq!(a.values(), b.values());
    }

    /// The reference: `f32::round`, halves away from zero.
    fn rounded(value: f32) -> u8 {
        if value.is_nan() {
            0
        } else {
            (value.clamp(0.0, 1.0) * 255.0).round() as u8
        }
    }

    #[test]
    fn the_byte_of_a_unit_value_is_the_rounded_one() {
        let mut values = vec![f32::NAN, -1.0, -0.0, 0.0, 1.0, 2.0, f32::INFINITY];
        // Around every half step, where rounding decides, a few values either side.
        for k in 0..255 {
            let half = (k as f32 + 0.5) / 255.0;
            let mut below = half;
            let mut above = half;
            for _ in 0..4 {
                below = f32::from_bits(below.to_bits() - 1);
                above = f32::from_bits(above.to_bits() + 1);
                values.extend([below, above]);
            }
            values.push(half);
        }
        // And a spread over the whole range.
        values.extend((0..=1_000_000).map(|i| i as f32 / 1_000_000.0));
        for value in values {
            assert_eq!(unit_to_u8(value), rounded(value), "{value:e}");
        }
    }
}
