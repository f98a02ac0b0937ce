//! Anti-aliased lines, circles and dots on a tiny-skia pixmap, in canvas coordinates: every
//! position and width is multiplied by the viewport's scale, so a picture looks the same at any
//! resolution.

use crate::{Image, RenderError, Viewport};
use tiny_skia::{LineCap, LineJoin, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// A pixmap with the viewport's scale applied to everything drawn on it.
pub struct Painter {
    pixmap: Pixmap,
    scale: f32,
}

/// A straight-alpha 8-bit colour: `[r, g, b, a]`.
pub type Rgba8 = [u8; 4];

impl Painter {
    /// A painter filled with `background`; the viewport's size has been checked.
    pub fn new(viewport: &Viewport, background: Rgba8) -> Result<Painter, RenderError> {
        let size =
            tiny_skia::IntSize::from_wh(viewport.width, viewport.height).ok_or_else(|| {
                RenderError::Size(format!(
                    "cannot paint {}x{} pixels",
                    viewport.width, viewport.height
                ))
            })?;
        let bytes = viewport.width as usize * viewport.height as usize * 4;
        let canvas = crate::image::try_filled(bytes, 0u8, "the canvas pixels")?;
        let mut pixmap = Pixmap::from_vec(canvas, size).ok_or_else(|| {
            RenderError::Size(format!(
                "cannot paint {}x{} pixels",
                viewport.width, viewport.height
            ))
        })?;
        let [r, g, b, a] = background;
        pixmap.fill(tiny_skia::Color::from_rgba8(r, g, b, a));
        Ok(Painter {
            pixmap,
            scale: viewport.scale as f32,
        })
    }

    /// Strokes the polyline through `points` (canvas coordinates), `width` canvas pixels wide,
    /// with round joins and caps. Non-finite points are skipped; fewer than two draw nothing.
    pub fn polyline(
        &mut self,
        points: impl IntoIterator<Item = [f64; 2]>,
        closed: bool,
        color: Rgba8,
        width: f64,
    ) {
        let mut builder = PathBuilder::new();
        let mut count = 0;
        for [x, y] in points {
            let (x, y) = ((x as f32) * self.scale, (y as f32) * self.scale);
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            if count == 0 {
                builder.move_to(x, y);
            } else {
                builder.line_to(x, y);
            }
            count += 1;
        }
        if count < 2 {
            return;
        }
        if closed {
            builder.close();
        }
        if let Some(path) = builder.finish() {
            self.stroke(&path, color, width);
        }
    }

    /// Strokes the circle of `radius` about `center` (canvas units). Zero or non-finite radii
    /// draw nothing.
    pub fn circle(&mut self, center: [f64; 2], radius: f64, color: Rgba8, width: f64) {
        let path = self.circle_path(center, radius);
        if let Some(path) = path {
            self.stroke(&path, color, width);
        }
    }

    /// Fills the disk of `radius` about `center` (canvas units).
    pub fn dot(&mut self, center: [f64; 2], radius: f64, color: Rgba8) {
        if let Some(path) = self.circle_path(center, radius) {
            let paint = paint(color);
            self.pixmap.fill_path(
                &path,
                &paint,
                tiny_skia::FillRule::Winding,
                Transform::identity(),
                None,
            );
        }
    }

    /// The picture as straight-alpha RGBA8.
    pub fn into_image(self) -> Result<Image, RenderError> {
        let (width, height) = (self.pixmap.width(), self.pixmap.height());
        Image::from_rgba(width, height, self.pixmap.take_demultiplied())
    }

    fn circle_path(&self, center: [f64; 2], radius: f64) -> Option<tiny_skia::Path> {
        let (x, y, r) = (
            (center[0] as f32) * self.scale,
            (center[1] as f32) * self.scale,
            (radius as f32) * self.scale,
        );
        if !(x.is_finite() && y.is_finite() && r.is_finite() && r > 0.0) {
            return None;
        }
        PathBuilder::from_circle(x, y, r)
    }

    fn stroke(&mut self, path: &tiny_skia::Path, color: Rgba8, width: f64) {
        let stroke = Stroke {
            width: (width as f32 * self.scale).max(0.0),
            line_cap: LineCap::Round,
            line_join: LineJoin::Round,
            ..Stroke::default()
        };
        self.pixmap
            .stroke_path(path, &paint(color), &stroke, Transform::identity(), None);
    }
}

fn paint(color: Rgba8) -> Paint<'static> {
    let mut paint = Paint::default();
    let [r, g, b, a] = color;
    paint.set_color_rgba8(r, g, b, a);
    paint.anti_alias = true;
    paint
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_scaled_lines() {
        let viewport = Viewport {
            width: 40,
            height: 20,
            scale: 2.0,
        };
        let mut painter = Painter::new(&viewport, [0, 0, 0, 255]).unwrap();
        painter.polyline([[2.0, 5.0], [18.0, 5.0]], false, [255, 255, 255, 255], 2.0);
        let image = painter.into_image().unwrap();
        // The line runs at y = 10 px, 4 px wide: rows 8..12 are white in the middle.
        assert_eq!(image.pixel(20, 9), Some([255, 255, 255, 255]));
        assert_eq!(image.pixel(20, 10), Some([255, 255, 255, 255]));
        assert_eq!(image.pixel(20, 14), Some([0, 0, 0, 255]));
    }

    #[test]
    fn bad_input_draws_nothing() {
        let viewport = Viewport {
            width: 8,
            height: 8,
            scale: 1.0,
        };
        let mut painter = Painter::new(&viewport, [0, 0, 0, 255]).unwrap();
        painter.polyline([[f64::NAN, 1.0], [2.0, 2.0]], false, [255; 4], 1.0);
        painter.circle([4.0, 4.0], 0.0, [255; 4], 1.0);
        painter.circle([4.0, 4.0], f64::INFINITY, [255; 4], 1.0);
        painter.dot([4.0, 4.0], -1.0, [255; 4]);
        let image = painter.into_image().unwrap();
        assert!(image.pixels().chunks_exact(4).all(|p| p == [0, 0, 0, 255]));
    }
}
