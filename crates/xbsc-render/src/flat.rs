//! The flat mode: each stroke filled with its own colours, without diffusion.
//!
//! Per stroke, in drawing order (file order, markings over their parents):
//!
//! 1. the painted region ([`StrokeGeometry::region_contours`](xbsc::StrokeGeometry)) is filled
//!    anti-aliased with the non-zero rule, giving each pixel its coverage;
//! 2. the mesh triangles are scan-converted with their vertex attributes `(t, across)`, giving
//!    each covered pixel centre its mesh coordinates (edge pixels whose centre lies outside the
//!    mesh take the nearest covered pixel's);
//! 3. the pixel's colour is [`Skeleton::color_at`](xbsc::Skeleton::color_at)`(t, across,
//!    colorMode)`: along the stroke by the B-spline basis, across it from side 1 to side 2;
//! 4. that colour is laid over the picture with source-over, its alpha times the coverage.

use crate::compose::{coverage_mask, Composition};
use crate::layers::{geometry_options, region_polygons, stroke_layers};
use crate::raster::AttributeBuffer;
use crate::{Image, RenderError, RenderOptions, Viewport};
use xbsc::Scene;

/// How far, in pixels, an anti-aliased edge pixel looks for a pixel with mesh coordinates.
const EDGE_SEARCH_RADIUS: usize = 2;

/// Fills every stroke over the canvas background.
pub fn render_flat(
    scene: &Scene,
    viewport: &Viewport,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    let mut picture = Composition::new(viewport, scene.canvas.background)?;
    let mut attributes = AttributeBuffer::new(viewport.width, viewport.height)?;
    let scale = viewport.scale;
    let width = viewport.width as usize;
    for (stroke, geometry) in stroke_layers(scene, &geometry_options(viewport, options.tolerance)) {
        let Some(coverage) = coverage_mask(&region_polygons(&geometry), viewport)? else {
            continue;
        };
        let Some((x0, y0, x1, y1)) = coverage.bounds() else {
            continue;
        };
        attributes.clear();
        let mesh = &geometry.mesh;
        for triangle in &mesh.triangles {
            let corners = triangle.map(|i| &mesh.vertices[i as usize]);
            attributes.draw_triangle(
                corners.map(|v| [v.position.x * scale, v.position.y * scale]),
                corners.map(|v| [v.t, v.across]),
            );
        }
        for y in y0..y1 {
            for x in x0..x1 {
                let index = y * width + x;
                let cover = coverage.get(x, y);
                if cover == 0 {
                    continue;
                }
                let Some([t, across]) = attributes.get_or_nearest(x, y, EDGE_SEARCH_RADIUS) else {
                    continue;
                };
                let color =
                    geometry
                        .skeleton
                        .color_at(f64::from(t), f64::from(across), stroke.color_mode);
                picture.blend_over(index, color.map(|c| c as f32), f32::from(cover) / 255.0);
            }
        }
    }
    picture.to_image()
}
