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
//!
//! **Hidden pixels are skipped.** A pixel laid with alpha exactly 1 (an opaque colour, fully
//! covered) becomes that colour whatever was under it ([`Composition::blend_alpha`]), so what
//! the strokes below put there never shows. The strokes are therefore visited from the top
//! down, and each pixel they lay with alpha 1 is *sealed*: the strokes below neither colour it
//! nor rasterise their mesh there (a stroke whose every covered pixel is sealed costs only its
//! geometry and coverage). A blend of alpha 1 on a pixel no stroke above has touched is final
//! and goes straight onto the picture; every other blend (an anti-aliased edge, a translucent
//! colour, a pixel under an edge from above) is recorded, and the record is applied from the
//! bottom up, in drawing order, once the strokes below are done: the same operations, on the
//! same values, as the plain painter's algorithm minus the ones whose result is overwritten,
//! so the picture is the same to the bit. The record holds at most [`RECORD_PER_PIXEL`] blends
//! a picture pixel; the strokes below the point where it is full are painted directly, bottom
//! up, still skipping the sealed pixels. Each stroke's geometry is built when it is drawn and
//! dropped after, so the memory does not grow with the strokes.
//!
//! At 10,000 strokes on a 700² canvas every pixel lies under about 30 strokes, nearly all of
//! them hidden; painting each in full made the flat render slower than the diffuse one (whose
//! cost after the outlines is the canvas's, not the strokes').

use crate::compose::{blend_alpha, coverage_mask, Composition, Coverage};
use crate::image::{try_filled, try_with_capacity};
use crate::layers::{drawing_order, geometry_options, region_polygons};
use crate::raster::{AttributeBuffer, Clip};
use crate::{Image, RenderError, RenderOptions, Viewport};
use std::ops::ControlFlow;
use xbsc::{GeometryOptions, Scene, Stroke, StrokeGeometry};

/// How far, in pixels, an anti-aliased edge pixel looks for a pixel with mesh coordinates.
const EDGE_SEARCH_RADIUS: usize = 2;

/// The most recorded blends (20 bytes each) a pixel of the picture, on average: the record's
/// memory is `20 × RECORD_PER_PIXEL` bytes a pixel at most.
pub const RECORD_PER_PIXEL: f64 = 0.25;

/// Fills every stroke over the canvas background.
pub fn render_flat(
    scene: &Scene,
    viewport: &Viewport,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    let pixels = viewport.width as usize * viewport.height as usize;
    render_flat_recording(
        scene,
        viewport,
        options,
        (pixels as f64 * RECORD_PER_PIXEL) as usize,
    )
}

/// [`render_flat`] with room for `record` blends (0: the plain painter's algorithm).
fn render_flat_recording(
    scene: &Scene,
    viewport: &Viewport,
    options: &RenderOptions,
    record: usize,
) -> Result<Image, RenderError> {
    let mut picture = Composition::new(viewport, scene.canvas.background)?;
    let mut painter = Painter::new(viewport, geometry_options(viewport, options.tolerance))?;
    let order: Vec<&Stroke> = drawing_order(scene)
        .into_iter()
        .map(|index| &scene.strokes[index])
        .filter(|stroke| !stroke.hidden)
        .collect();

    // From the top down, while the record has room: the strokes `order[..direct]` are left.
    let mut recorded = try_with_capacity::<Blend>(record, "the recorded blends")?;
    // Where each recorded stroke's blends end, top stroke first.
    let mut ends = Vec::new();
    let mut direct = order.len();
    let top_down = order.iter().rev().copied().collect();
    each_layer(top_down, &painter.builder(), |stroke, layer| {
        if let Some(layer) = layer {
            if let Some(visible) = painter.find_visible(stroke, &layer) {
                if recorded.len() + visible.most_recorded > recorded.capacity() {
                    return Ok(ControlFlow::Break(()));
                }
                painter.paint(stroke, &layer, &mut picture, Some(&mut recorded))?;
                ends.push(recorded.len());
            }
        }
        direct -= 1;
        Ok(ControlFlow::Continue(()))
    })?;
    each_layer(
        order[..direct].to_vec(),
        &painter.builder(),
        |stroke, layer| {
            if let Some(layer) = layer {
                if painter.find_visible(stroke, &layer).is_some() {
                    painter.paint(stroke, &layer, &mut picture, None)?;
                }
            }
            Ok(ControlFlow::Continue(()))
        },
    )?;
    drop(painter);
    let mut end = recorded.len();
    for &start in ends.iter().rev().skip(1).chain([&0]) {
        for blend in &recorded[start..end] {
            picture.blend_alpha(blend.index as usize, blend.rgb, blend.alpha);
        }
        end = start;
    }
    drop(recorded);
    picture.to_image()
}

/// How many strokes' layers the helper thread of [`each_layer`] may build ahead.
const LOOKAHEAD: usize = 32;

/// Hands `visit` each of `strokes` in order with its layer ([`LayerBuilder::layer`]), until it
/// breaks. With more than one thread allowed (`--threads`, `RAYON_NUM_THREADS`: rayon's
/// count; one in WebAssembly), the layers (geometry, painted region and coverage, about a third of a flat render)
/// are built on a second thread while `visit` paints: the same layers, the same picture.
fn each_layer<'s>(
    strokes: Vec<&'s Stroke>,
    builder: &LayerBuilder,
    mut visit: impl FnMut(&'s Stroke, Option<Layer>) -> Result<ControlFlow<()>, RenderError>,
) -> Result<(), RenderError> {
    // No threads in WebAssembly.
    let threads = if cfg!(target_arch = "wasm32") {
        1
    } else {
        rayon::current_num_threads()
    };
    if threads < 2 || strokes.len() < 2 {
        for stroke in strokes {
            if visit(stroke, builder.layer(stroke)?)?.is_break() {
                break;
            }
        }
        return Ok(());
    }
    std::thread::scope(|scope| {
        let (sender, receiver) = std::sync::mpsc::sync_channel(LOOKAHEAD);
        scope.spawn(move || {
            for stroke in strokes {
                // The receiver is gone once `visit` breaks or fails: stop.
                if sender.send((stroke, builder.layer(stroke))).is_err() {
                    break;
                }
            }
        });
        for (stroke, layer) in receiver {
            if visit(stroke, layer?)?.is_break() {
                break;
            }
        }
        Ok(())
    })
}

/// What a stroke's [`Layer`] is built with.
struct LayerBuilder {
    viewport: Viewport,
    geometry: GeometryOptions,
}

impl LayerBuilder {
    /// The stroke's geometry and coverage; `None` when it covers no pixel of the picture.
    fn layer(&self, stroke: &Stroke) -> Result<Option<Layer>, RenderError> {
        let geometry = StrokeGeometry::new(stroke, &self.geometry);
        let coverage = coverage_mask(&region_polygons(&geometry), &self.viewport)?;
        Ok(coverage.map(|coverage| Layer { geometry, coverage }))
    }
}

/// One source-over blend of a stroke's colour onto a pixel (see [`Composition::blend_alpha`]).
#[derive(Clone, Copy, Debug)]
struct Blend {
    index: u32,
    rgb: [f32; 3],
    alpha: f32,
}

/// One stroke's geometry and coverage.
struct Layer {
    geometry: StrokeGeometry,
    coverage: Coverage,
}

/// What [`Painter::find_visible`] found of a stroke.
struct Visible {
    /// At most how many blends painting it top down records.
    most_recorded: usize,
}

/// A pixel that no stroke above has laid a blend on.
const FREE: u8 = 0;
/// A pixel that strokes above have laid blends on, none of alpha 1.
const COVERED: u8 = 1;
/// A pixel that a stroke above has laid with alpha 1: what is below never shows.
const SEALED: u8 = 2;

/// What strokes are painted with: the mesh attribute raster and each pixel's state.
struct Painter {
    width: usize,
    height: usize,
    viewport: Viewport,
    geometry: GeometryOptions,
    attributes: AttributeBuffer,
    /// [`FREE`], [`COVERED`] or [`SEALED`] a pixel, from the strokes painted top down.
    state: Vec<u8>,
    /// The stroke's first row to colour, and each row's columns to colour from there on
    /// (end-exclusive, empty rows `(usize::MAX, 0)`), from [`Painter::find_visible`].
    top: usize,
    visible: Vec<(usize, usize)>,
    /// The columns to rasterise the mesh in, row by row (kept to reuse the allocation).
    clip: Vec<(usize, usize)>,
}

impl Painter {
    fn new(viewport: &Viewport, geometry: GeometryOptions) -> Result<Painter, RenderError> {
        let count = viewport.width as usize * viewport.height as usize;
        Ok(Painter {
            width: viewport.width as usize,
            height: viewport.height as usize,
            viewport: *viewport,
            geometry,
            attributes: AttributeBuffer::new(0, 0)?,
            state: try_filled(count, FREE, "the sealed pixels")?,
            top: 0,
            visible: Vec::new(),
            clip: Vec::new(),
        })
    }

    /// What the strokes' layers are built with.
    fn builder(&self) -> LayerBuilder {
        LayerBuilder {
            viewport: self.viewport,
            geometry: self.geometry,
        }
    }

    /// Finds the stroke's pixels to colour, those it covers that are not sealed, for
    /// [`Painter::paint`]; `None` when there are none.
    fn find_visible(&mut self, stroke: &Stroke, layer: &Layer) -> Option<Visible> {
        let width = self.width;
        // A translucent control point may make any pixel translucent.
        let opaque = stroke
            .points
            .iter()
            .all(|point| point.color.iter().all(|c| c.a == 255));
        self.visible.clear();
        let mut top = None;
        let mut most_recorded = 0;
        for (y, x0, row) in layer.coverage.rows() {
            let state = &self.state[y * width + x0..][..row.len()];
            let mut span: Option<(usize, usize)> = None;
            for (i, (&cover, &state)) in row.iter().zip(state).enumerate() {
                if cover == 0 || state == SEALED {
                    continue;
                }
                // Only a blend of alpha below 1, or one over blends from above, is recorded.
                if !opaque || cover < 255 || state == COVERED {
                    most_recorded += 1;
                }
                span = Some(span.map_or((x0 + i, x0 + i + 1), |(first, _)| (first, x0 + i + 1)));
            }
            match span {
                Some(span) => {
                    top.get_or_insert(y);
                    self.visible.push(span);
                }
                None if top.is_some() => self.visible.push((usize::MAX, 0)),
                None => {}
            }
        }
        while self.visible.last() == Some(&(usize::MAX, 0)) {
            self.visible.pop();
        }
        self.top = top?;
        Some(Visible { most_recorded })
    }

    /// Colours the pixels [`Painter::find_visible`] found. Straight onto the picture without
    /// `record`; with it, from the top down: a blend of alpha 1 on a [`FREE`] pixel goes onto
    /// the picture (still the background there, and what is below will not show), every other
    /// blend into `record`, and the pixels' states follow.
    fn paint(
        &mut self,
        stroke: &Stroke,
        layer: &Layer,
        picture: &mut Composition,
        mut record: Option<&mut Vec<Blend>>,
    ) -> Result<(), RenderError> {
        let width = self.width;
        let (y0, y1) = (self.top, self.top + self.visible.len());
        // The mesh only where those pixels, or the neighbours an edge pixel takes its
        // attributes from, lie: each row's span widened by the search radius, and merged with
        // the spans of the rows within the radius above and below.
        let reach = EDGE_SEARCH_RADIUS;
        let clip_top = y0.saturating_sub(reach);
        let clip_bottom = (y1 + reach).min(self.height);
        let visible = &self.visible;
        self.clip.clear();
        self.clip.extend((clip_top..clip_bottom).map(|y| {
            let near = y.saturating_sub(reach).max(y0)..(y + reach + 1).min(y1);
            near.map(|row| visible[row - y0])
                .filter(|&(first, end)| first < end)
                .fold((usize::MAX, 0), |(a, b), (first, end)| {
                    (
                        a.min(first.saturating_sub(reach)),
                        b.max((end + reach).min(width)),
                    )
                })
        }));
        let (left, right) = self
            .clip
            .iter()
            .fold((usize::MAX, 0), |(a, b), &(first, end)| {
                (a.min(first), b.max(end))
            });
        self.attributes.reset(
            left.min(right),
            clip_top,
            right.saturating_sub(left),
            clip_bottom - clip_top,
        )?;
        let scale = self.viewport.scale;
        let mesh = &layer.geometry.mesh;
        for triangle in &mesh.triangles {
            let corners = triangle.map(|i| &mesh.vertices[i as usize]);
            self.attributes.draw_triangle_in(
                corners.map(|v| [v.position.x * scale, v.position.y * scale]),
                corners.map(|v| [v.t, v.across]),
                Some(Clip {
                    top: clip_top,
                    rows: &self.clip,
                }),
            );
        }
        for (y, row_x0, row) in layer.coverage.rows() {
            let Some(&(first, end)) = y.checked_sub(y0).and_then(|i| self.visible.get(i)) else {
                continue;
            };
            for x in first..end {
                let cover = row[x - row_x0];
                let index = y * width + x;
                let state = self.state[index];
                if cover == 0 || state == SEALED {
                    continue;
                }
                let Some([t, across]) = self.attributes.get_or_nearest(x, y, reach) else {
                    continue;
                };
                let color = layer.geometry.skeleton.color_at(
                    f64::from(t),
                    f64::from(across),
                    stroke.color_mode,
                );
                let [r, g, b, a] = color.map(|c| c as f32);
                let (rgb, alpha) = ([r, g, b], blend_alpha(a, f32::from(cover) / 255.0));
                let Some(record) = record.as_deref_mut() else {
                    picture.blend_alpha(index, rgb, alpha);
                    continue;
                };
                if alpha == 1.0 && state == FREE {
                    picture.lay_opaque(index, rgb);
                } else {
                    if record.len() == record.capacity() {
                        // Beyond `find_visible`'s bound only if an opaque stroke's colour
                        // rounds below alpha 1; still right, with more memory.
                        record.try_reserve(1).map_err(|_| {
                            RenderError::Size("out of memory: the recorded blends".into())
                        })?;
                    }
                    record.push(Blend {
                        index: index as u32,
                        rgb,
                        alpha,
                    });
                }
                self.state[index] = if alpha == 1.0 { SEALED } else { COVERED };
            }
        }
        Ok(())
    }
}

/// The scale benchmarks' scenes, for the tests.
#[cfg(test)]
#[path = "../benches/support/random_scene.rs"]
mod random_scene;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::OutputSize;
    use xbsc::Color;

    use super::random_scene;

    /// A random scene with translucent strokes, hidden strokes and markings among the opaque.
    fn mixed_scene(count: usize, seed: u64) -> Scene {
        let mut scene = random_scene::random_scene(count, seed);
        for (i, stroke) in scene.strokes.iter_mut().enumerate() {
            match i % 7 {
                // Translucent on one control point only, or everywhere.
                1 => stroke.points[2].color[1].a = 90,
                2 => {
                    for point in &mut stroke.points {
                        point.color = point.color.map(|c| Color { a: 200, ..c });
                    }
                }
                3 => stroke.hidden = true,
                _ => {}
            }
        }
        // A marking drawn over a parent that comes later in the file.
        let parent = scene.strokes[count - 1].id.clone();
        scene.strokes[4].parent = Some(parent);
        scene
    }

    fn render(scene: &Scene, scale: f64, record: usize) -> Image {
        let options = RenderOptions::DEFAULT;
        let viewport = Viewport::new(
            scene.canvas.width,
            scene.canvas.height,
            OutputSize::Scale(scale),
        )
        .unwrap();
        render_flat_recording(scene, &viewport, &options, record).unwrap()
    }

    /// Skipping the hidden pixels changes nothing: the picture equals the plain painter's
    /// algorithm (nothing recorded, nothing sealed) to the bit, whether every stroke fits in
    /// the record or only the top ones do.
    #[test]
    fn skipping_hidden_pixels_gives_the_painters_picture() {
        for (count, seed, scale) in [(300, 3, 1.0), (120, 8, 0.6), (60, 11, 1.7)] {
            let scene = mixed_scene(count, seed);
            let plain = render(&scene, scale, 0);
            for record in [2_000_000, 20_000, 1] {
                let recorded = render(&scene, scale, record);
                assert!(
                    plain == recorded,
                    "{count} strokes, scale {scale}, record {record}"
                );
            }
            // The strokes show: more than a twentieth of the picture is painted.
            let pixels = plain.pixels().chunks_exact(4);
            let painted = pixels.filter(|p| p != &[255; 4]).count();
            assert!(painted > plain.pixels().len() / 4 / 20, "{painted} painted");
        }
    }
}
