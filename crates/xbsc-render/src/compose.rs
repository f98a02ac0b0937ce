//! Compositing: a premultiplied floating-point RGBA buffer that strokes are laid onto with
//! the source-over operator, and the anti-aliased coverage masks that cut them out.

use crate::{Image, RenderError, Viewport};
use tiny_skia::{FillRule, Mask, PathBuilder, Transform};

/// A picture being composed: premultiplied RGBA in `0..=1`, one `[f32; 4]` a pixel.
///
/// Blending works on the sRGB-encoded values directly (no conversion to linear light), as SVG
/// and browsers do by default, so a render and its SVG export agree.
#[derive(Clone, Debug)]
pub struct Composition {
    width: u32,
    height: u32,
    data: Vec<[f32; 4]>,
}

impl Composition {
    /// A picture filled with one straight-alpha colour; the size has been checked by the
    /// [`Viewport`].
    pub fn new(viewport: &Viewport, background: xbsc::Color) -> Composition {
        let count = viewport.width as usize * viewport.height as usize;
        Composition {
            width: viewport.width,
            height: viewport.height,
            data: vec![premultiply(background); count],
        }
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// Lays a straight-alpha colour (channels in `0..=1`) over pixel `index`, its alpha scaled
    /// by `coverage`: `dst = src × a + dst × (1 − a)`.
    pub fn blend_over(&mut self, index: usize, rgba: [f32; 4], coverage: f32) {
        let alpha = (rgba[3] * coverage).clamp(0.0, 1.0);
        let dst = &mut self.data[index];
        for c in 0..3 {
            dst[c] = rgba[c] * alpha + dst[c] * (1.0 - alpha);
        }
        dst[3] = alpha + dst[3] * (1.0 - alpha);
    }

    /// Replaces pixel `index` by a straight-alpha colour.
    pub fn set(&mut self, index: usize, rgba: [f32; 4]) {
        let a = rgba[3].clamp(0.0, 1.0);
        self.data[index] = [rgba[0] * a, rgba[1] * a, rgba[2] * a, a];
    }

    /// The picture as straight-alpha RGBA8.
    pub fn to_image(&self) -> Result<Image, RenderError> {
        let mut pixels = Vec::with_capacity(self.data.len() * 4);
        for p in &self.data {
            let a = p[3];
            let unpremultiply = |v: f32| if a > 0.0 { v / a } else { 0.0 };
            pixels.extend_from_slice(&[
                unit_to_u8(unpremultiply(p[0])),
                unit_to_u8(unpremultiply(p[1])),
                unit_to_u8(unpremultiply(p[2])),
                unit_to_u8(a),
            ]);
        }
        Image::from_rgba(self.width, self.height, pixels)
    }
}

/// A colour's straight-alpha channels in `0..=1`.
pub fn unit_rgba(color: xbsc::Color) -> [f32; 4] {
    [color.r, color.g, color.b, color.a].map(|c| f32::from(c) / 255.0)
}

fn premultiply(color: xbsc::Color) -> [f32; 4] {
    let [r, g, b, a] = unit_rgba(color);
    [r * a, g * a, b * a, a]
}

pub fn unit_to_u8(value: f32) -> u8 {
    (value * 255.0).round().clamp(0.0, 255.0) as u8
}

/// The anti-aliased coverage of closed polygons (canvas coordinates) under the nonzero rule,
/// in output pixels. Polygons with fewer than three finite points are skipped; `None` when
/// nothing is left to fill.
pub fn coverage_mask(contours: &[Vec<[f64; 2]>], viewport: &Viewport) -> Option<Mask> {
    let path = contours_path(contours, viewport.scale)?;
    let mut mask = Mask::new(viewport.width, viewport.height)?;
    mask.fill_path(&path, FillRule::Winding, true, Transform::identity());
    Some(mask)
}

/// The closed polygons as one tiny-skia path in output pixels (`scale × canvas`).
pub fn contours_path(contours: &[Vec<[f64; 2]>], scale: f64) -> Option<tiny_skia::Path> {
    let mut builder = PathBuilder::new();
    for contour in contours {
        let points: Vec<[f32; 2]> = contour
            .iter()
            .map(|p| [(p[0] * scale) as f32, (p[1] * scale) as f32])
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .collect();
        if points.len() < 3 {
            continue;
        }
        builder.move_to(points[0][0], points[0][1]);
        for p in &points[1..] {
            builder.line_to(p[0], p[1]);
        }
        builder.close();
    }
    builder.finish()
}

/// The smallest pixel rectangle `(x0, y0, x1, y1)`, end-exclusive, holding every non-zero
/// coverage value, or `None` for an empty mask. Lets per-pixel work skip the rest.
pub fn mask_bounds(mask: &Mask) -> Option<(usize, usize, usize, usize)> {
    let (width, height) = (mask.width() as usize, mask.height() as usize);
    let data = mask.data();
    let mut bounds: Option<(usize, usize, usize, usize)> = None;
    for y in 0..height {
        let row = &data[y * width..(y + 1) * width];
        let Some(first) = row.iter().position(|&c| c != 0) else {
            continue;
        };
        let last = row.iter().rposition(|&c| c != 0).unwrap_or(first);
        bounds = Some(match bounds {
            None => (first, y, last + 1, y + 1),
            Some((x0, y0, x1, _)) => (x0.min(first), y0, x1.max(last + 1), y + 1),
        });
    }
    bounds
}

#[cfg(test)]
mod tests {
    use super::*;

    fn viewport(width: u32, height: u32, scale: f64) -> Viewport {
        Viewport {
            width,
            height,
            scale,
        }
    }

    #[test]
    fn square_coverage_is_its_area() {
        let square = vec![[1.0, 1.0], [5.0, 1.0], [5.0, 5.0], [1.0, 5.0]];
        let mask = coverage_mask(&[square], &viewport(20, 20, 2.0)).unwrap();
        let total: f64 = mask.data().iter().map(|&c| f64::from(c) / 255.0).sum();
        assert!(
            (total - 64.0).abs() < 0.5,
            "covered {total} px², expected 8×8"
        );
        assert_eq!(mask_bounds(&mask), Some((2, 2, 10, 10)));
    }

    #[test]
    fn nonzero_rule_fills_overlaps_once() {
        let a = vec![[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]];
        let b = vec![[3.0, 3.0], [9.0, 3.0], [9.0, 9.0], [3.0, 9.0]];
        let mask = coverage_mask(&[a, b], &viewport(10, 10, 1.0)).unwrap();
        assert!(mask.data().iter().all(|&c| c == 0 || c == 255));
        let total = mask.data().iter().filter(|&&c| c == 255).count();
        assert_eq!(total, 36 + 36 - 9);
    }

    #[test]
    fn degenerate_contours_fill_nothing() {
        assert!(coverage_mask(&[vec![[0.0, 0.0], [1.0, 1.0]]], &viewport(4, 4, 1.0)).is_none());
        assert!(coverage_mask(&[], &viewport(4, 4, 1.0)).is_none());
    }

    #[test]
    fn blend_over_is_source_over() {
        let mut picture = Composition::new(&viewport(1, 1, 1.0), xbsc::Color::rgb(0, 0, 255));
        picture.blend_over(0, [1.0, 0.0, 0.0, 1.0], 0.5);
        assert_eq!(
            picture.to_image().unwrap().pixel(0, 0),
            Some([128, 0, 128, 255])
        );
        let mut clear = Composition::new(&viewport(1, 1, 1.0), xbsc::Color::rgba(0, 0, 0, 0));
        clear.blend_over(0, [1.0, 0.0, 0.0, 1.0], 0.5);
        assert_eq!(
            clear.to_image().unwrap().pixel(0, 0),
            Some([255, 0, 0, 128])
        );
    }
}
