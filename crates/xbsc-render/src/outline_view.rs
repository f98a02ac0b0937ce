//! The outline mode: the construction view of the paper's Fig. 8.
//!
//! On a dark background: the control polygon, faint; the skeleton in white; side 1's envelope
//! in green and side 2's in purple; the caps in red (as the paper's Fig. 6 draws them); and at
//! each control point a white dot with its two concentric radius circles in the point's two
//! colours. Widths are in canvas pixels, scaled with the picture.

use crate::layers::{geometry_options, stroke_layers};
use crate::painter::{Painter, Rgba8};
use crate::{Image, RenderError, RenderOptions, Viewport};
use xbsc::{End, OutlinePart, Scene, Side};

pub const BACKGROUND: Rgba8 = [24, 24, 30, 255];
pub const CONTROL_POLYGON: Rgba8 = [255, 255, 255, 70];
pub const SKELETON: Rgba8 = [255, 255, 255, 255];
pub const SIDE_ONE: Rgba8 = [64, 220, 96, 255];
pub const SIDE_TWO: Rgba8 = [176, 96, 240, 255];
pub const CAP: Rgba8 = [240, 72, 72, 255];

/// Line width of the curves, in canvas pixels.
const CURVE_WIDTH: f64 = 1.5;
/// Line width of the control polygon and radius circles, in canvas pixels.
const THIN_WIDTH: f64 = 1.0;
/// Radius of a control point's dot, in canvas pixels.
const DOT_RADIUS: f64 = 2.5;

/// Draws the construction view of every stroke, in drawing order.
pub fn render_outline(
    scene: &Scene,
    viewport: &Viewport,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    let mut painter = Painter::new(viewport, BACKGROUND)?;
    for (stroke, geometry) in stroke_layers(scene, &geometry_options(viewport, options.tolerance)) {
        // Construction lines first, so that the curves stay visible where they coincide (a
        // round cap runs along its end point's radius circle).
        painter.polyline(
            stroke.points.iter().map(|p| [p.x, p.y]),
            false,
            CONTROL_POLYGON,
            THIN_WIDTH,
        );
        for point in &stroke.points {
            for side in 0..2 {
                let c = point.color[side];
                // Opaque, so that a transparent colour's circle still shows.
                painter.circle(
                    [point.x, point.y],
                    point.r[side],
                    [c.r, c.g, c.b, 255],
                    THIN_WIDTH,
                );
            }
        }
        let outline = &geometry.outline;
        let points = |part| outline.part(part).into_iter().map(|p| [p.x, p.y]);
        painter.polyline(
            points(OutlinePart::Envelope(Side::One)),
            false,
            SIDE_ONE,
            CURVE_WIDTH,
        );
        painter.polyline(
            points(OutlinePart::Envelope(Side::Two)),
            false,
            SIDE_TWO,
            CURVE_WIDTH,
        );
        painter.polyline(
            points(OutlinePart::Cap(End::Start)),
            false,
            CAP,
            CURVE_WIDTH,
        );
        painter.polyline(points(OutlinePart::Cap(End::End)), false, CAP, CURVE_WIDTH);
        let skeleton = geometry
            .tessellation
            .stations
            .iter()
            .map(|s| [s.point.x, s.point.y]);
        painter.polyline(skeleton, false, SKELETON, CURVE_WIDTH);
        for point in &stroke.points {
            painter.dot([point.x, point.y], DOT_RADIUS, SKELETON);
        }
    }
    painter.into_image()
}
