//! A scan converter for triangles that carry attributes, used to give every covered pixel of a
//! stroke its mesh coordinates `(t, across)`.
//!
//! Pixel `(x, y)` has its centre at `(x + 0.5, y + 0.5)`. A pixel takes a triangle's
//! attributes when its centre lies inside the triangle or on its edge; the attributes are
//! interpolated with the centre's barycentric coordinates (affine interpolation, exact for the
//! 2D mesh, which has no perspective). Where triangles overlap, the last one drawn wins.

/// Two attributes a pixel, with a flag for the pixels that some triangle has reached.
#[derive(Clone, Debug)]
pub struct AttributeBuffer {
    width: usize,
    height: usize,
    values: Vec<[f32; 2]>,
    set: Vec<bool>,
}

impl AttributeBuffer {
    /// An empty buffer; the caller has checked the size (see [`crate::image::check_size`]).
    pub fn new(width: u32, height: u32) -> AttributeBuffer {
        let count = width as usize * height as usize;
        AttributeBuffer {
            width: width as usize,
            height: height as usize,
            values: vec![[0.0; 2]; count],
            set: vec![false; count],
        }
    }

    /// Forgets every attribute, keeping the allocation.
    pub fn clear(&mut self) {
        self.set.fill(false);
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
        // A small tolerance, relative to the triangle's size, keeps shared edges watertight.
        let epsilon = -1e-9 * area.abs();
        for y in y0..=y1 {
            let py = y as f64 + 0.5;
            for x in x0..=x1 {
                let p = [x as f64 + 0.5, py];
                let wa = edge(b, c, p) / area;
                let wb = edge(c, a, p) / area;
                let wc = edge(a, b, p) / area;
                if wa * area.abs() < epsilon
                    || wb * area.abs() < epsilon
                    || wc * area.abs() < epsilon
                {
                    continue;
                }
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
        let mut buffer = AttributeBuffer::new(16, 16);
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
        let mut buffer = AttributeBuffer::new(10, 10);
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
        let mut cw = AttributeBuffer::new(8, 8);
        let mut ccw = AttributeBuffer::new(8, 8);
        cw.draw_triangle([[0.0, 0.0], [8.0, 0.0], [0.0, 8.0]], [[0.0; 2]; 3]);
        ccw.draw_triangle([[0.0, 0.0], [0.0, 8.0], [8.0, 0.0]], [[0.0; 2]; 3]);
        assert_eq!(cw.set, ccw.set);
        assert!(cw.set.iter().any(|&s| s));
    }

    #[test]
    fn degenerate_and_offscreen_triangles_draw_nothing() {
        let mut buffer = AttributeBuffer::new(8, 8);
        buffer.draw_triangle([[0.0, 0.0], [4.0, 4.0], [8.0, 8.0]], [[0.0; 2]; 3]);
        buffer.draw_triangle(
            [[-20.0, -20.0], [-10.0, -20.0], [-10.0, -10.0]],
            [[0.0; 2]; 3],
        );
        buffer.draw_triangle([[f64::NAN, 0.0], [4.0, 0.0], [0.0, 4.0]], [[0.0; 2]; 3]);
        assert!(buffer.set.iter().all(|&s| !s));
    }

    #[test]
    fn nearest_fills_edge_pixels() {
        let mut buffer = AttributeBuffer::new(8, 8);
        buffer.draw_triangle([[2.0, 2.0], [6.0, 2.0], [2.0, 6.0]], [[5.0, 7.0]; 3]);
        assert_eq!(buffer.get(7, 7), None);
        assert_eq!(buffer.get_or_nearest(1, 1, 2), Some([5.0, 7.0]));
        assert_eq!(buffer.get_or_nearest(7, 7, 1), None);
    }
}
