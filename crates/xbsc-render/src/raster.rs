//! A scan converter for triangles that carry attributes, used to give every covered pixel of a
//! stroke its mesh coordinates `(t, across)`.
//!
//! Pixel `(x, y)` has its centre at `(x + 0.5, y + 0.5)`. A pixel takes a triangle's
//! attributes when its centre lies inside the triangle or on its edge; the attributes are
//! interpolated with the centre's barycentric coordinates (affine interpolation, exact for the
//! 2D mesh, which has no perspective). Where triangles overlap, the last one drawn wins.

use crate::image::try_filled;
use crate::RenderError;

/// Two attributes a pixel, with a flag for the pixels that some triangle has reached.
#[derive(Clone, Debug)]
pub struct AttributeBuffer {
    width: usize,
    height: usize,
    values: Vec<[f32; 2]>,
    set: Vec<bool>,
    /// The rows and columns triangles have reached since the last clear, `(x0, y0, x1, y1)`
    /// end-exclusive: clearing only them keeps a small stroke's cost independent of the canvas.
    dirty: Option<(usize, usize, usize, usize)>,
}

impl AttributeBuffer {
    /// An empty buffer; the caller has checked the size (see [`crate::image::check_size`]).
    /// Allocated fallibly: an error when the memory is not there.
    pub fn new(width: u32, height: u32) -> Result<AttributeBuffer, RenderError> {
        let count = width as usize * height as usize;
        Ok(AttributeBuffer {
            width: width as usize,
            height: height as usize,
            values: try_filled(count, [0.0; 2], "the mesh attribute raster")?,
            set: try_filled(count, false, "the mesh attribute mask")?,
            dirty: None,
        })
    }

    /// Forgets every attribute, keeping the allocation.
    pub fn clear(&mut self) {
        if let Some((x0, y0, x1, y1)) = self.dirty.take() {
            for row in self.set[y0 * self.width..y1 * self.width].chunks_exact_mut(self.width) {
                row[x0..x1].fill(false);
            }
        }
    }

    /// The attributes of pixel `(x, y)`, if a triangle reached it.
    pub fn get(&self, x: usize, y: usize) -> Option<[f32; 2]> {
        let i = y * self.width + x;
        if x < self.width && y < self.height && self.set[i] {
            Some(self.values[i])
        } else {
            None
        }
    }

    /// The attributes of pixel `(x, y)` or, when no triangle reached its centre, of the nearest
    /// reached pixel at most `radius` pixels away (Chebyshev distance, nearest by Euclidean
    /// distance). Anti-aliased edges cover pixels whose centres lie just outside the mesh; they
    /// take their neighbours' attributes.
    pub fn get_or_nearest(&self, x: usize, y: usize, radius: usize) -> Option<[f32; 2]> {
        if let Some(value) = self.get(x, y) {
            return Some(value);
        }
        let mut best: Option<(usize, [f32; 2])> = None;
        for ny in y.saturating_sub(radius)..=(y + radius).min(self.height.saturating_sub(1)) {
            for nx in x.saturating_sub(radius)..=(x + radius).min(self.width.saturating_sub(1)) {
                if let Some(value) = self.get(nx, ny) {
                    let distance = nx.abs_diff(x).pow(2) + ny.abs_diff(y).pow(2);
                    if best.is_none_or(|(d, _)| distance < d) {
                        best = Some((distance, value));
                    }
                }
            }
        }
        best.map(|(_, value)| value)
    }

    /// Draws one triangle, positions in pixels, one attribute pair a corner. Degenerate
    /// (zero-area) and non-finite triangles draw nothing.
    pub fn draw_triangle(&mut self, positions: [[f64; 2]; 3], attributes: [[f64; 2]; 3]) {
        let [a, b, c] = positions;
        let area = edge(a, b, c);
        if !area.is_finite()
            || area.abs() < 1e-12
            || attributes.iter().flatten().any(|v| !v.is_finite())
        {
            return;
        }
        let min_x = a[0].min(b[0]).min(c[0]);
        let max_x = a[0].max(b[0]).max(c[0]);
        let min_y = a[1].min(b[1]).min(c[1]);
        let max_y = a[1].max(b[1]).max(c[1]);
        // Columns whose centre x + 0.5 lies in [min_x, max_x].
        let Some((x0, x1)) = pixel_span(min_x, max_x, self.width) else {
            return;
        };
        let Some((y0, y1)) = pixel_span(min_y, max_y, self.height) else {
            return;
        };
        self.dirty = Some(match self.dirty {
            None => (x0, y0, x1 + 1, y1 + 1),
            Some((dx0, dy0, dx1, dy1)) => {
                (dx0.min(x0), dy0.min(y0), dx1.max(x1 + 1), dy1.max(y1 + 1))
            }
        });
        // A small tolerance, relative to the triangle's size, keeps shared edges watertight. With
        // the edge values signed by the orientation, a centre is inside when all three are at
        // least `-1e-9 |area|`; its barycentric weights are the edge values over the area.
        let epsilon = -1e-9 * area.abs();
        let orientation = area.signum();
        let inverse_area = 1.0 / area;
        for y in y0..=y1 {
            let py = y as f64 + 0.5;
            // Only the columns near where this row's centre line crosses the triangle: each
            // pixel is still decided by the same edge tests, so shared edges stay watertight.
            let Some((row_x0, row_x1)) = row_span([a, b, c], py, x0, x1) else {
                continue;
            };
            for x in row_x0..=row_x1 {
                let p = [x as f64 + 0.5, py];
                let (ea, eb, ec) = (edge(b, c, p), edge(c, a, p), edge(a, b, p));
                if ea * orientation < epsilon
                    || eb * orientation < epsilon
                    || ec * orientation < epsilon
                {
                    continue;
                }
                let (wa, wb, wc) = (ea * inverse_area, eb * inverse_area, ec * inverse_area);
                let i = y * self.width + x;
                self.values[i] = [
                    (wa * attributes[0][0] + wb * attributes[1][0] + wc * attributes[2][0]) as f32,
                    (wa * attributes[0][1] + wb * attributes[1][1] + wc * attributes[2][1]) as f32,
                ];
                self.set[i] = true;
            }
        }
    }
}

/// The columns `x0..=x1` (within `first..=last`) whose centres may lie in the triangle on the
/// horizontal line `y = py`: the line's intersection with the triangle, from the crossings of
/// its three edges, widened by one pixel on each side against rounding; `None` when the line
/// misses the triangle.
fn row_span(corners: [[f64; 2]; 3], py: f64, first: usize, last: usize) -> Option<(usize, usize)> {
    let mut low = f64::INFINITY;
    let mut high = f64::NEG_INFINITY;
    for (i, p) in corners.iter().enumerate() {
        let q = corners[(i + 1) % 3];
        let (y_min, y_max) = (p[1].min(q[1]), p[1].max(q[1]));
        if py < y_min || py > y_max {
            continue;
        }
        if p[1] == q[1] {
            low = low.min(p[0].min(q[0]));
            high = high.max(p[0].max(q[0]));
        } else {
            let x = p[0] + (py - p[1]) * (q[0] - p[0]) / (q[1] - p[1]);
            low = low.min(x);
            high = high.max(x);
        }
    }
    if low > high {
        return None;
    }
    // Centres `x + 0.5` in `[low, high]`, one more column each side.
    let x0 = ((low - 0.5).ceil() - 1.0).max(first as f64);
    let x1 = ((high - 0.5).floor() + 1.0).min(last as f64);
    (x0 <= x1).then_some((x0 as usize, x1 as usize))
}

/// Twice the signed area of triangle `(a, b, p)`: positive when `p` is on the left of `a → b`
/// in a y-up frame (on the right as seen on screen with y down).
fn edge(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// The pixel indices `i` in `0..len` with `min <= i + 0.5 <= max`, or `None` if there are none.
fn pixel_span(min: f64, max: f64, len: usize) -> Option<(usize, usize)> {
    if len == 0 {
        return None;
    }
    let first = (min - 0.5).ceil().max(0.0);
    let last = (max - 0.5).floor().min(len as f64 - 1.0);
    if first > last {
        return None;
    }
    Some((first as usize, last as usize))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_affine_attributes_exactly() {
        // Attributes equal to the position: every covered pixel holds its own centre.
        let mut buffer = AttributeBuffer::new(16, 16).unwrap();
        let corners = [[1.0, 1.0], [15.0, 2.0], [3.0, 14.0]];
        buffer.draw_triangle(corners, corners);
        let mut covered = 0;
        for y in 0..16 {
            for x in 0..16 {
                if let Some([u, v]) = buffer.get(x, y) {
                    covered += 1;
                    assert!((f64::from(u) - (x as f64 + 0.5)).abs() < 1e-4);
                    assert!((f64::from(v) - (y as f64 + 0.5)).abs() < 1e-4);
                }
            }
        }
        // The triangle's area is (14·13 − 1·2)/2 = 90 px²; pixel-centre sampling counts close to it.
        assert!((covered as f64 - 90.0).abs() < 8.0, "covered {covered}");
    }

    #[test]
    fn two_triangles_of_a_square_leave_no_gap() {
        let mut buffer = AttributeBuffer::new(10, 10).unwrap();
        let (a, b, c, d) = ([0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]);
        buffer.draw_triangle([a, b, c], [[0.0; 2]; 3]);
        buffer.draw_triangle([a, c, d], [[1.0; 2]; 3]);
        for y in 0..10 {
            for x in 0..10 {
                assert!(buffer.get(x, y).is_some(), "gap at {x},{y}");
            }
        }
    }

    #[test]
    fn orientation_does_not_matter() {
        let mut cw = AttributeBuffer::new(8, 8).unwrap();
        let mut ccw = AttributeBuffer::new(8, 8).unwrap();
        cw.draw_triangle([[0.0, 0.0], [8.0, 0.0], [0.0, 8.0]], [[0.0; 2]; 3]);
        ccw.draw_triangle([[0.0, 0.0], [0.0, 8.0], [8.0, 0.0]], [[0.0; 2]; 3]);
        assert_eq!(cw.set, ccw.set);
        assert!(cw.set.iter().any(|&s| s));
    }

    #[test]
    fn degenerate_and_offscreen_triangles_draw_nothing() {
        let mut buffer = AttributeBuffer::new(8, 8).unwrap();
        buffer.draw_triangle([[0.0, 0.0], [4.0, 4.0], [8.0, 8.0]], [[0.0; 2]; 3]);
        buffer.draw_triangle(
            [[-20.0, -20.0], [-10.0, -20.0], [-10.0, -10.0]],
            [[0.0; 2]; 3],
        );
        buffer.draw_triangle([[f64::NAN, 0.0], [4.0, 0.0], [0.0, 4.0]], [[0.0; 2]; 3]);
        assert!(buffer.set.iter().all(|&s| !s));
    }

    #[test]
    fn clear_forgets_every_pixel_drawn_since_the_last_clear() {
        let mut buffer = AttributeBuffer::new(12, 12).unwrap();
        buffer.draw_triangle([[1.0, 1.0], [5.0, 1.0], [1.0, 5.0]], [[0.0; 2]; 3]);
        buffer.draw_triangle([[7.0, 6.0], [11.0, 11.0], [6.0, 11.0]], [[1.0; 2]; 3]);
        assert!(buffer.get(1, 1).is_some() && buffer.get(8, 9).is_some());
        buffer.clear();
        assert!((0..12).all(|y| (0..12).all(|x| buffer.get(x, y).is_none())));
        buffer.draw_triangle([[0.0, 0.0], [12.0, 0.0], [0.0, 12.0]], [[2.0; 2]; 3]);
        buffer.clear();
        assert!((0..12).all(|y| (0..12).all(|x| buffer.get(x, y).is_none())));
    }

    #[test]
    fn nearest_fills_edge_pixels() {
        let mut buffer = AttributeBuffer::new(8, 8).unwrap();
        buffer.draw_triangle([[2.0, 2.0], [6.0, 2.0], [2.0, 6.0]], [[5.0, 7.0]; 3]);
        assert_eq!(buffer.get(7, 7), None);
        assert_eq!(buffer.get_or_nearest(1, 1, 2), Some([5.0, 7.0]));
        assert_eq!(buffer.get_or_nearest(7, 7, 1), None);
    }
}
