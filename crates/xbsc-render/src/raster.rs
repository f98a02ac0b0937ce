//! A scan converter for triangles that carry attributes, used to give every covered pixel of a
//! stroke its mesh coordinates `(t, across)`.
//!
//! Pixel `(x, y)` has its centre at `(x + 0.5, y + 0.5)`. A pixel takes a triangle's
//! attributes when its centre lies inside the triangle or on its edge; the attributes are
//! interpolated with the centre's barycentric coordinates (affine interpolation, exact for the
//! 2D mesh, which has no perspective). Where triangles overlap, the last one drawn wins.

use crate::image::try_filled;
use crate::RenderError;

/// Two attributes a pixel, with a flag for the pixels that some triangle has reached, over a
/// window of the output: the pixels `left..left + width` by `top..top + height`, in output
/// coordinates. A stroke's window is its own pixel box, so its cost follows its size, not the
/// canvas's, and the buffer stays in the cache.
#[derive(Clone, Debug)]
pub struct AttributeBuffer {
    left: usize,
    top: usize,
    width: usize,
    height: usize,
    values: Vec<[f32; 2]>,
    set: Vec<bool>,
}

impl AttributeBuffer {
    /// An empty buffer over the pixels `0..width` by `0..height`; the caller has checked the
    /// size (see [`crate::image::check_size`]). Allocated fallibly: an error when the memory is
    /// not there.
    pub fn new(width: u32, height: u32) -> Result<AttributeBuffer, RenderError> {
        let mut buffer = AttributeBuffer {
            left: 0,
            top: 0,
            width: 0,
            height: 0,
            values: Vec::new(),
            set: Vec::new(),
        };
        buffer.reset(0, 0, width as usize, height as usize)?;
        Ok(buffer)
    }

    /// Forgets every attribute and moves the window to the pixels `left..left + width` by
    /// `top..top + height`, keeping the allocation where it is large enough (growing it
    /// fallibly where not).
    pub fn reset(
        &mut self,
        left: usize,
        top: usize,
        width: usize,
        height: usize,
    ) -> Result<(), RenderError> {
        let count = width * height;
        if count > self.values.len() {
            self.values = try_filled(count, [0.0; 2], "the mesh attribute raster")?;
            self.set = try_filled(count, false, "the mesh attribute mask")?;
        }
        self.set[..count].fill(false);
        (self.left, self.top, self.width, self.height) = (left, top, width, height);
        Ok(())
    }

    /// The attributes of pixel `(x, y)`, if a triangle reached it.
    pub fn get(&self, x: usize, y: usize) -> Option<[f32; 2]> {
        let (wx, wy) = (x.checked_sub(self.left)?, y.checked_sub(self.top)?);
        let i = wy * self.width + wx;
        (wx < self.width && wy < self.height && self.set[i]).then(|| self.values[i])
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
        let (right, bottom) = (self.left + self.width, self.top + self.height);
        for ny in y.saturating_sub(radius).max(self.top)..(y + radius + 1).min(bottom) {
            for nx in x.saturating_sub(radius).max(self.left)..(x + radius + 1).min(right) {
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
        self.draw_triangle_in(positions, attributes, None);
    }

    /// [`AttributeBuffer::draw_triangle`], setting only the pixels inside `clip` (all with
    /// `None`). A pixel inside gets the same attributes as without the clip: each pixel is
    /// decided by its own edge tests.
    pub fn draw_triangle_in(
        &mut self,
        positions: [[f64; 2]; 3],
        attributes: [[f64; 2]; 3],
        clip: Option<Clip>,
    ) {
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
        // Columns whose centre x + 0.5 lies in [min_x, max_x], rows likewise, within the window
        // and the clip.
        let Some((x0, x1)) = pixel_span(min_x, max_x, self.left, self.left + self.width) else {
            return;
        };
        let (mut top, mut bottom) = (self.top, self.top + self.height);
        if let Some(clip) = clip {
            (top, bottom) = (top.max(clip.top), bottom.min(clip.top + clip.rows.len()));
        }
        let Some((y0, y1)) = pixel_span(min_y, max_y, top, bottom) else {
            return;
        };
        // A small tolerance, relative to the triangle's size, keeps shared edges watertight. With
        // the edge values signed by the orientation, a centre is inside when all three are at
        // least `-1e-9 |area|`; its barycentric weights are the edge values over the area.
        let epsilon = -1e-9 * area.abs();
        let orientation = area.signum();
        let inverse_area = 1.0 / area;
        let crossings = [(a, b), (b, c), (c, a)].map(|(p, q)| Crossing::new(p, q));
        for y in y0..=y1 {
            let (first, end) = clip.map_or((x0, x1 + 1), |clip| {
                let (left, right) = clip.rows[y - clip.top];
                (left.max(x0), right.min(x1 + 1))
            });
            if first >= end {
                continue;
            }
            let py = y as f64 + 0.5;
            // Only the columns near where this row's centre line crosses the triangle: each
            // pixel is still decided by the same edge tests, so shared edges stay watertight.
            let Some((row_x0, row_x1)) = row_span(&crossings, py, first, end - 1) else {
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
                let i = (y - self.top) * self.width + (x - self.left);
                self.values[i] = [
                    (wa * attributes[0][0] + wb * attributes[1][0] + wc * attributes[2][0]) as f32,
                    (wa * attributes[0][1] + wb * attributes[1][1] + wc * attributes[2][1]) as f32,
                ];
                self.set[i] = true;
            }
        }
    }
}

/// The pixels a triangle may set: row `top + i` from column `rows[i].0` up to, not including,
/// `rows[i].1`; no row outside `top..top + rows.len()`.
#[derive(Clone, Copy, Debug)]
pub struct Clip<'a> {
    pub top: usize,
    pub rows: &'a [(usize, usize)],
}

/// One edge of a triangle, set up once for the rows it crosses.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    y_min: f64,
    y_max: f64,
    /// A point of the edge and `dx / dy` along it; a horizontal edge has its x range instead.
    x: f64,
    y: f64,
    slope: f64,
    horizontal: Option<(f64, f64)>,
}

impl Crossing {
    fn new(p: [f64; 2], q: [f64; 2]) -> Crossing {
        let horizontal = (p[1] == q[1]).then(|| (p[0].min(q[0]), p[0].max(q[0])));
        Crossing {
            y_min: p[1].min(q[1]),
            y_max: p[1].max(q[1]),
            x: p[0],
            y: p[1],
            slope: if horizontal.is_some() {
                0.0
            } else {
                (q[0] - p[0]) / (q[1] - p[1])
            },
            horizontal,
        }
    }
}

/// The columns `x0..=x1` (within `first..=last`) whose centres may lie in the triangle on the
/// horizontal line `y = py`: the line's intersection with the triangle, from the crossings of
/// its three edges, widened by one pixel on each side against rounding; `None` when the line
/// misses the triangle.
fn row_span(
    crossings: &[Crossing; 3],
    py: f64,
    first: usize,
    last: usize,
) -> Option<(usize, usize)> {
    let mut low = f64::INFINITY;
    let mut high = f64::NEG_INFINITY;
    for crossing in crossings {
        if py < crossing.y_min || py > crossing.y_max {
            continue;
        }
        let (from, to) = crossing.horizontal.unwrap_or_else(|| {
            let x = crossing.x + (py - crossing.y) * crossing.slope;
            (x, x)
        });
        low = low.min(from);
        high = high.max(to);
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

/// The pixel indices `i` in `low..high` with `min <= i + 0.5 <= max`, or `None` if there are
/// none.
fn pixel_span(min: f64, max: f64, low: usize, high: usize) -> Option<(usize, usize)> {
    if high <= low {
        return None;
    }
    let first = (min - 0.5).ceil().max(low as f64);
    let last = (max - 0.5).floor().min(high as f64 - 1.0);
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
    fn reset_forgets_every_pixel_drawn_before() {
        let mut buffer = AttributeBuffer::new(12, 12).unwrap();
        buffer.draw_triangle([[1.0, 1.0], [5.0, 1.0], [1.0, 5.0]], [[0.0; 2]; 3]);
        buffer.draw_triangle([[7.0, 6.0], [11.0, 11.0], [6.0, 11.0]], [[1.0; 2]; 3]);
        assert!(buffer.get(1, 1).is_some() && buffer.get(8, 9).is_some());
        buffer.reset(0, 0, 12, 12).unwrap();
        assert!((0..12).all(|y| (0..12).all(|x| buffer.get(x, y).is_none())));
        buffer.draw_triangle([[0.0, 0.0], [12.0, 0.0], [0.0, 12.0]], [[2.0; 2]; 3]);
        buffer.reset(0, 0, 12, 12).unwrap();
        assert!((0..12).all(|y| (0..12).all(|x| buffer.get(x, y).is_none())));
    }

    /// A window and a clip leave every pixel inside both as the whole buffer draws it, and
    /// nothing outside.
    #[test]
    fn windows_and_clips_change_no_pixel_inside_them() {
        let triangles = [
            [[1.3, 2.2], [17.9, 4.1], [6.5, 15.7]],
            [[17.9, 4.1], [19.2, 18.8], [6.5, 15.7]],
            [[3.0, 9.0], [12.0, 1.0], [14.0, 19.5]],
        ];
        let draw = |buffer: &mut AttributeBuffer, clip: Option<Clip>| {
            for (k, corners) in triangles.iter().enumerate() {
                let attributes = corners.map(|[x, y]| [x + k as f64, y * 2.0]);
                buffer.draw_triangle_in(*corners, attributes, clip);
            }
        };
        let mut whole = AttributeBuffer::new(20, 20).unwrap();
        draw(&mut whole, None);
        let rows: Vec<(usize, usize)> = (0..12).map(|i| (2 + i % 5, 9 + i)).collect();
        let mut part = AttributeBuffer::new(0, 0).unwrap();
        part.reset(3, 4, 14, 13).unwrap();
        draw(
            &mut part,
            Some(Clip {
                top: 5,
                rows: &rows,
            }),
        );
        let mut inside = 0;
        for y in 0..20 {
            for x in 0..20 {
                let in_window = (3..17).contains(&x) && (4..17).contains(&y);
                let in_clip = (5..17).contains(&y) && {
                    let (first, end) = rows[y - 5];
                    (first..end).contains(&x)
                };
                if in_window && in_clip {
                    assert_eq!(part.get(x, y), whole.get(x, y), "pixel ({x}, {y})");
                    inside += usize::from(whole.get(x, y).is_some());
                } else {
                    assert_eq!(part.get(x, y), None, "pixel ({x}, {y})");
                }
            }
        }
        assert!(inside > 40, "{inside} pixels drawn inside");
        // Moved, the window forgets what was drawn.
        part.reset(0, 0, 20, 20).unwrap();
        assert!((0..20).all(|y| (0..20).all(|x| part.get(x, y).is_none())));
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
