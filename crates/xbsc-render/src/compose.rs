//! Compositing: a premultiplied floating-point RGBA buffer that strokes are laid onto with
//! the source-over operator, and the anti-aliased coverage masks that cut them out.

use crate::image::{try_filled, try_with_capacity};
use crate::{Image, RenderError, Viewport};
use tiny_skia::{FillRule, IntSize, Mask, PathBuilder, Transform};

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
    /// [`Viewport`], and the pixels are allocated fallibly.
    pub fn new(viewport: &Viewport, background: xbsc::Color) -> Result<Composition, RenderError> {
        Composition::filled(viewport.width, viewport.height, background)
    }

    /// A picture of `width × height` pixels filled with one straight-alpha colour (a window of
    /// a checked viewport), allocated fallibly.
    pub fn filled(
        width: u32,
        height: u32,
        background: xbsc::Color,
    ) -> Result<Composition, RenderError> {
        let count = width as usize * height as usize;
        Ok(Composition {
            width,
            height,
            data: try_filled(count, premultiply(background), "the picture")?,
        })
    }

    /// The premultiplied value of pixel `index`.
    pub fn pixel(&self, index: usize) -> [f32; 4] {
        self.data[index]
    }

    /// Replaces pixel `index` by a premultiplied value (one [`Composition::pixel`] gave).
    pub fn set_premultiplied(&mut self, index: usize, value: [f32; 4]) {
        self.data[index] = value;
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
        self.blend_alpha(
            index,
            [rgba[0], rgba[1], rgba[2]],
            blend_alpha(rgba[3], coverage),
        );
    }

    /// [`Composition::blend_over`] with the alpha already scaled by the coverage
    /// ([`blend_alpha`]): `dst = rgb × alpha + dst × (1 − alpha)`. With `alpha == 1` the result
    /// is `rgb` exactly, whatever was there (every value is finite).
    pub fn blend_alpha(&mut self, index: usize, rgb: [f32; 3], alpha: f32) {
        let dst = &mut self.data[index];
        *dst = over_alpha(*dst, rgb, alpha);
    }

    /// [`Composition::blend_alpha`] with alpha 1, without reading the pixel: `rgb × 1 + dst × 0`
    /// is `rgb + 0` (which turns a `-0` into `+0`) for every finite non-negative `dst`, and the
    /// picture holds no other values. Saves a memory read where the pixel is not in the cache.
    pub fn lay_opaque(&mut self, index: usize, rgb: [f32; 3]) {
        self.data[index] = [rgb[0] + 0.0, rgb[1] + 0.0, rgb[2] + 0.0, 1.0];
    }

    /// Replaces pixel `index` by a straight-alpha colour.
    pub fn set(&mut self, index: usize, rgba: [f32; 4]) {
        let a = rgba[3].clamp(0.0, 1.0);
        self.data[index] = [rgba[0] * a, rgba[1] * a, rgba[2] * a, a];
    }

    /// The picture as straight-alpha RGBA8.
    pub fn to_image(&self) -> Result<Image, RenderError> {
        let mut pixels = try_with_capacity(self.data.len() * 4, "the image pixels")?;
        for &p in &self.data {
            pixels.extend_from_slice(&straight_rgba8(p));
        }
        Image::from_rgba(self.width, self.height, pixels)
    }
}

/// A straight-alpha colour (channels in `0..=1`) laid over the premultiplied `dst`, its alpha
/// scaled by `coverage`: `dst = src × a + dst × (1 − a)` (source-over).
pub fn over(dst: [f32; 4], rgba: [f32; 4], coverage: f32) -> [f32; 4] {
    over_alpha(
        dst,
        [rgba[0], rgba[1], rgba[2]],
        blend_alpha(rgba[3], coverage),
    )
}

/// Source-over with the alpha already scaled by the coverage: `dst = rgb × alpha + dst × (1 −
/// alpha)`, the one blend formula of the flat and diffuse composition.
fn over_alpha(dst: [f32; 4], rgb: [f32; 3], alpha: f32) -> [f32; 4] {
    [
        rgb[0] * alpha + dst[0] * (1.0 - alpha),
        rgb[1] * alpha + dst[1] * (1.0 - alpha),
        rgb[2] * alpha + dst[2] * (1.0 - alpha),
        alpha + dst[3] * (1.0 - alpha),
    ]
}

/// The alpha [`Composition::blend_over`] lays a colour of alpha `alpha` with: scaled by the
/// pixel's coverage, clamped into `0..=1`.
pub fn blend_alpha(alpha: f32, coverage: f32) -> f32 {
    (alpha * coverage).clamp(0.0, 1.0)
}

/// A premultiplied pixel as straight-alpha RGBA8.
#[inline]
pub fn straight_rgba8(p: [f32; 4]) -> [u8; 4] {
    let a = p[3];
    if a == 1.0 {
        // Opaque, as most pixels are: a division by 1 would change nothing.
        return [unit_to_u8(p[0]), unit_to_u8(p[1]), unit_to_u8(p[2]), 255];
    }
    let unpremultiply = |v: f32| if a > 0.0 { v / a } else { 0.0 };
    [
        unit_to_u8(unpremultiply(p[0])),
        unit_to_u8(unpremultiply(p[1])),
        unit_to_u8(unpremultiply(p[2])),
        unit_to_u8(a),
    ]
}

/// A colour's straight-alpha channels in `0..=1`.
pub fn unit_rgba(color: xbsc::Color) -> [f32; 4] {
    [color.r, color.g, color.b, color.a].map(|c| f32::from(c) / 255.0)
}

pub fn premultiply(color: xbsc::Color) -> [f32; 4] {
    let [r, g, b, a] = unit_rgba(color);
    [r * a, g * a, b * a, a]
}

/// A channel in `0..=1` as a byte, rounded: the solver's conversion, so that a picture and a
/// constraint image round alike.
pub use xbsc_diffuse::unit_to_u8;

/// A stroke's anti-aliased coverage, kept only over the pixel rectangle its path can touch, so
/// that the per-stroke cost of a render follows the stroke's size, not the canvas's.
#[derive(Clone, Debug)]
pub struct Coverage {
    mask: Mask,
    /// The rectangle's top-left pixel in the output.
    x0: usize,
    y0: usize,
}

impl Coverage {
    /// The smallest pixel rectangle `(x0, y0, x1, y1)` of the output, end-exclusive, holding
    /// every non-zero coverage value, or `None` when nothing is covered.
    pub fn bounds(&self) -> Option<(usize, usize, usize, usize)> {
        let (x0, y0, x1, y1) = mask_bounds(&self.mask)?;
        Some((x0 + self.x0, y0 + self.y0, x1 + self.x0, y1 + self.y0))
    }

    /// The bytes it holds (one a pixel of its rectangle).
    pub fn byte_len(&self) -> usize {
        self.mask.data().len()
    }

    /// The coverage (0–255) of output pixel `(x, y)`; zero outside the rectangle.
    pub fn get(&self, x: usize, y: usize) -> u8 {
        let (width, height) = (self.mask.width() as usize, self.mask.height() as usize);
        match (x.checked_sub(self.x0), y.checked_sub(self.y0)) {
            (Some(mx), Some(my)) if mx < width && my < height => self.mask.data()[my * width + mx],
            _ => 0,
        }
    }

    /// The number of pixels in the rectangle.
    pub fn pixel_count(&self) -> usize {
        self.mask.width() as usize * self.mask.height() as usize
    }

    /// The rows of the rectangle: `(y, x0, coverage of pixels x0, x0 + 1, ...)` in output
    /// pixels, top to bottom.
    pub fn rows(&self) -> impl Iterator<Item = (usize, usize, &[u8])> + '_ {
        let width = self.mask.width() as usize;
        self.mask
            .data()
            .chunks_exact(width)
            .enumerate()
            .map(move |(my, row)| (my + self.y0, self.x0, row))
    }

    /// Every covered pixel as `(output index, coverage)`, row by row, for an output
    /// `output_width` pixels wide.
    pub fn covered(&self, output_width: usize) -> impl Iterator<Item = (usize, u8)> + '_ {
        let width = self.mask.width() as usize;
        self.mask
            .data()
            .chunks_exact(width)
            .enumerate()
            .flat_map(move |(my, row)| {
                let start = (my + self.y0) * output_width + self.x0;
                row.iter()
                    .enumerate()
                    .filter(|(_, &c)| c != 0)
                    .map(move |(mx, &c)| (start + mx, c))
            })
    }
}

/// The anti-aliased coverage of closed polygons (canvas coordinates) under the nonzero rule,
/// in output pixels. Polygons with fewer than three finite points are skipped; `None` when
/// nothing is left to fill or the polygons lie outside the output. The mask (the polygons'
/// pixel box) is allocated fallibly: an error when the memory is not there.
pub fn coverage_mask(
    contours: &[Vec<[f64; 2]>],
    viewport: &Viewport,
) -> Result<Option<Coverage>, RenderError> {
    let Some(path) = contours_path(contours, viewport.scale) else {
        return Ok(None);
    };
    // The path's pixels, one more on each side for the anti-aliased edge, clipped to the output.
    let bounds = path.bounds();
    let clip = |low: f32, high: f32, size: u32| -> Option<(u32, u32)> {
        let first = (low.floor() - 1.0).max(0.0);
        let last = (high.ceil() + 1.0).min(size as f32);
        (first < last).then_some((first as u32, last as u32))
    };
    let (Some((x0, x1)), Some((y0, y1))) = (
        clip(bounds.left(), bounds.right(), viewport.width),
        clip(bounds.top(), bounds.bottom(), viewport.height),
    ) else {
        return Ok(None);
    };
    let (w, h) = (x1 - x0, y1 - y0);
    let data = try_filled(w as usize * h as usize, 0u8, "a coverage mask")?;
    let Some(mut mask) = IntSize::from_wh(w, h).and_then(|size| Mask::from_vec(data, size)) else {
        return Ok(None);
    };
    let shift = Transform::from_translate(-(x0 as f32), -(y0 as f32));
    mask.fill_path(&path, FillRule::Winding, true, shift);
    Ok(Some(Coverage {
        mask,
        x0: x0 as usize,
        y0: y0 as usize,
    }))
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
fn mask_bounds(mask: &Mask) -> Option<(usize, usize, usize, usize)> {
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
        let coverage = coverage_mask(&[square], &viewport(20, 20, 2.0))
            .unwrap()
            .unwrap();
        let total: f64 = coverage
            .covered(20)
            .map(|(_, c)| f64::from(c) / 255.0)
            .sum();
        assert!(
            (total - 64.0).abs() < 0.5,
            "covered {total} px², expected 8×8"
        );
        assert_eq!(coverage.bounds(), Some((2, 2, 10, 10)));
        assert_eq!(coverage.get(5, 5), 255);
        assert_eq!(coverage.get(0, 0), 0);
        assert_eq!(coverage.get(19, 19), 0);
    }

    #[test]
    fn nonzero_rule_fills_overlaps_once() {
        let a = vec![[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]];
        let b = vec![[3.0, 3.0], [9.0, 3.0], [9.0, 9.0], [3.0, 9.0]];
        let coverage = coverage_mask(&[a, b], &viewport(10, 10, 1.0))
            .unwrap()
            .unwrap();
        assert!(coverage.covered(10).all(|(_, c)| c == 255));
        assert_eq!(coverage.covered(10).count(), 36 + 36 - 9);
    }

    #[test]
    fn degenerate_contours_fill_nothing() {
        assert!(
            coverage_mask(&[vec![[0.0, 0.0], [1.0, 1.0]]], &viewport(4, 4, 1.0))
                .unwrap()
                .is_none()
        );
        assert!(coverage_mask(&[], &viewport(4, 4, 1.0)).unwrap().is_none());
        let outside = vec![[10.0, 10.0], [12.0, 10.0], [12.0, 12.0]];
        assert!(coverage_mask(&[outside], &viewport(4, 4, 1.0))
            .unwrap()
            .is_none());
    }

    /// The bounded mask gives each output pixel the coverage a whole-output mask gives it, for
    /// a shape that crosses the output's edges.
    #[test]
    fn bounded_coverage_equals_a_whole_output_fill() {
        let triangle = vec![[-3.3, 2.7], [13.9, 5.2], [6.1, 11.8]];
        let view = viewport(12, 9, 1.0);
        let coverage = coverage_mask(std::slice::from_ref(&triangle), &view)
            .unwrap()
            .unwrap();
        let mut whole = Mask::new(12, 9).unwrap();
        let path = contours_path(&[triangle], 1.0).unwrap();
        whole.fill_path(&path, FillRule::Winding, true, Transform::identity());
        for y in 0..9 {
            for x in 0..12 {
                assert_eq!(
                    coverage.get(x, y),
                    whole.data()[y * 12 + x],
                    "pixel ({x}, {y})"
                );
            }
        }
        let covered: Vec<(usize, u8)> = coverage.covered(12).collect();
        let expected: Vec<(usize, u8)> = whole
            .data()
            .iter()
            .enumerate()
            .filter(|(_, &c)| c != 0)
            .map(|(i, &c)| (i, c))
            .collect();
        assert_eq!(covered, expected);
    }

    #[test]
    fn blend_over_is_source_over() {
        let mut picture =
            Composition::new(&viewport(1, 1, 1.0), xbsc::Color::rgb(0, 0, 255)).unwrap();
        picture.blend_over(0, [1.0, 0.0, 0.0, 1.0], 0.5);
        assert_eq!(
            picture.to_image().unwrap().pixel(0, 0),
            Some([128, 0, 128, 255])
        );
        let mut clear =
            Composition::new(&viewport(1, 1, 1.0), xbsc::Color::rgba(0, 0, 0, 0)).unwrap();
        clear.blend_over(0, [1.0, 0.0, 0.0, 1.0], 0.5);
        assert_eq!(
            clear.to_image().unwrap().pixel(0, 0),
            Some([255, 0, 0, 128])
        );
    }

    /// Laying an opaque colour without reading the pixel gives the blend's bits, over any
    /// picture and for a colour with a negative zero.
    #[test]
    fn lay_opaque_is_a_blend_of_alpha_one() {
        for background in [
            xbsc::Color::rgba(0, 0, 0, 0),
            xbsc::Color::rgb(13, 200, 255),
        ] {
            let mut blended = Composition::new(&viewport(2, 1, 1.0), background).unwrap();
            blended.blend_over(1, [0.3, 0.9, 0.1, 0.7], 0.4);
            let mut laid = blended.clone();
            for rgb in [[0.25, 1.0, 0.0], [-0.0, 0.5, 1.0 / 3.0]] {
                for index in 0..2 {
                    blended.blend_alpha(index, rgb, 1.0);
                    laid.lay_opaque(index, rgb);
                    let bits = |p: &Composition| p.data[index].map(f32::to_bits);
                    assert_eq!(bits(&blended), bits(&laid), "{rgb:?} at {index}");
                }
            }
        }
    }
}
