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

/// A rectangle of output pixels: the columns `x..x + width` of the rows `y..y + height`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelWindow {
    pub x: usize,
    pub y: usize,
    pub width: usize,
    pub height: usize,
}

impl PixelWindow {
    /// Every pixel of the output.
    pub fn whole(viewport: &Viewport) -> PixelWindow {
        PixelWindow {
            x: 0,
            y: 0,
            width: viewport.width as usize,
            height: viewport.height as usize,
        }
    }

    pub fn right(&self) -> usize {
        self.x + self.width
    }

    pub fn bottom(&self) -> usize {
        self.y + self.height
    }

    pub fn pixel_count(&self) -> usize {
        self.width * self.height
    }

    /// Whether every pixel of `other` is one of these.
    pub fn contains(&self, other: &PixelWindow) -> bool {
        other.x >= self.x
            && other.y >= self.y
            && other.right() <= self.right()
            && other.bottom() <= self.bottom()
    }

    /// An error unless the window holds a pixel and lies within the output.
    pub(crate) fn check(&self, viewport: &Viewport) -> Result<(), RenderError> {
        if self.width == 0 || self.height == 0 || !PixelWindow::whole(viewport).contains(self) {
            return Err(RenderError::Size(format!(
                "the window of {}x{} pixels at ({}, {}) is empty or leaves the {}x{} picture",
                self.width, self.height, self.x, self.y, viewport.width, viewport.height
            )));
        }
        Ok(())
    }
}

/// Fills every stroke over the canvas background.
pub fn render_flat(
    scene: &Scene,
    viewport: &Viewport,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    render_flat_window(scene, viewport, options, PixelWindow::whole(viewport))
}

/// The pixels `window` of [`render_flat`]'s picture, to the bit, at a cost that follows the
/// window and the strokes that reach it.
pub fn render_flat_window(
    scene: &Scene,
    viewport: &Viewport,
    options: &RenderOptions,
    window: PixelWindow,
) -> Result<Image, RenderError> {
    window.check(viewport)?;
    render_flat_recording(
        scene,
        viewport,
        options,
        window,
        (window.pixel_count() as f64 * RECORD_PER_PIXEL) as usize,
    )
}

/// [`render_flat_window`] with room for `record` blends (0: the plain painter's algorithm).
fn render_flat_recording(
    scene: &Scene,
    viewport: &Viewport,
    options: &RenderOptions,
    window: PixelWindow,
    record: usize,
) -> Result<Image, RenderError> {
    let mut picture = Composition::filled(
        window.width as u32,
        window.height as u32,
        scene.canvas.background,
    )?;
    let mut painter = Painter::new(
        viewport,
        window,
        geometry_options(viewport, options.tolerance),
    )?;
    let order: Vec<usize> = drawing_order(scene)
        .into_iter()
        .filter(|&index| !scene.strokes[index].hidden)
        .collect();
    let mut layers = Built {
        scene,
        builder: painter.builder(),
    };
    paint_strokes(
        scene,
        order,
        &mut layers,
        &mut painter,
        &mut picture,
        record,
    )?;
    drop(painter);
    picture.to_image()
}

/// Paints the strokes `order` (indices into `scene.strokes`, the bottom one first) onto
/// `picture` as the painter's algorithm does, over the painter's window, with room for `record`
/// blends: from the top down while the record has room, then the strokes left directly, bottom
/// up, then the record bottom up. Pixels the painter's state holds [`SEALED`] already are left
/// as they are (something laid later covers them).
pub(crate) fn paint_strokes(
    scene: &Scene,
    order: Vec<usize>,
    layers: &mut dyn Layers,
    painter: &mut Painter,
    picture: &mut Composition,
    record: usize,
) -> Result<(), RenderError> {
    let mut recorded = try_with_capacity::<Blend>(record, "the recorded blends")?;
    // Where each recorded stroke's blends end, top stroke first.
    let mut ends = Vec::new();
    let top_down = order.iter().rev().copied().collect();
    let limit = recorded.capacity();
    let visited = record_top_down(
        scene,
        top_down,
        layers,
        painter,
        picture,
        (&mut recorded, &mut ends),
        Some(limit),
    )?;
    // The strokes `order[..direct]` are left.
    let direct = order.len() - visited;
    layers.each(order[..direct].to_vec(), &mut |index, layer| {
        if let Some(layer) = layer {
            let stroke = &scene.strokes[index];
            if painter.find_visible(stroke, layer).is_some() {
                painter.paint(stroke, layer, picture, None)?;
            }
        }
        Ok(ControlFlow::Continue(()))
    })?;
    apply_bottom_up(&recorded, &ends, |blend| {
        picture.blend_alpha(blend.index as usize, blend.rgb, blend.alpha);
    });
    Ok(())
}

/// Paints `top_down` (the top stroke first) onto `picture` with a record: each blend of
/// alpha 1 on a [`FREE`] pixel laid, every other one pushed onto `record.0`, where each stroke's
/// blends end pushed onto `record.1`. Stops before a stroke whose blends might not fit in
/// `limit` blends (`None`: no limit). Returns how many strokes it went through.
pub(crate) fn record_top_down(
    scene: &Scene,
    top_down: Vec<usize>,
    layers: &mut dyn Layers,
    painter: &mut Painter,
    picture: &mut Composition,
    record: (&mut Vec<Blend>, &mut Vec<usize>),
    limit: Option<usize>,
) -> Result<usize, RenderError> {
    let (recorded, ends) = record;
    let mut visited = 0;
    layers.each(top_down, &mut |index, layer| {
        if let Some(layer) = layer {
            let stroke = &scene.strokes[index];
            if let Some(visible) = painter.find_visible(stroke, layer) {
                if limit.is_some_and(|limit| recorded.len() + visible.most_recorded > limit) {
                    return Ok(ControlFlow::Break(()));
                }
                painter.paint(stroke, layer, picture, Some(recorded))?;
                ends.push(recorded.len());
            }
        }
        visited += 1;
        Ok(ControlFlow::Continue(()))
    })?;
    Ok(visited)
}

/// Hands `apply` the blends `record_top_down` recorded, the bottom stroke's first: the order
/// the painter's algorithm lays them in.
pub(crate) fn apply_bottom_up(recorded: &[Blend], ends: &[usize], mut apply: impl FnMut(&Blend)) {
    let mut end = recorded.len();
    for &start in ends.iter().rev().skip(1).chain([&0]) {
        for blend in &recorded[start..end] {
            apply(blend);
        }
        end = start;
    }
}

/// What a painting pass does with each stroke (its index in the scene) and its layer.
pub(crate) type Visit<'v> =
    dyn FnMut(usize, Option<&Layer>) -> Result<ControlFlow<()>, RenderError> + 'v;

/// Where a painting pass gets the strokes' layers from.
pub(crate) trait Layers {
    /// Hands `visit` each stroke of `strokes` (indices into the scene) in order with its layer
    /// (`None`: it covers nothing), until it breaks.
    fn each(&mut self, strokes: Vec<usize>, visit: &mut Visit) -> Result<(), RenderError>;
}

/// Layers built as they are painted ([`each_layer`]) and dropped after.
struct Built<'s> {
    scene: &'s Scene,
    builder: LayerBuilder,
}

impl Layers for Built<'_> {
    fn each(&mut self, strokes: Vec<usize>, visit: &mut Visit) -> Result<(), RenderError> {
        each_layer(self.scene, strokes, &self.builder, visit)
    }
}

/// Layers built before, one a stroke of the scene.
pub(crate) struct Kept<'a>(pub &'a [Option<Layer>]);

impl Layers for Kept<'_> {
    fn each(&mut self, strokes: Vec<usize>, visit: &mut Visit) -> Result<(), RenderError> {
        for index in strokes {
            if visit(index, self.0[index].as_ref())?.is_break() {
                break;
            }
        }
        Ok(())
    }
}

/// How many strokes' layers the helper thread of [`each_layer`] may build ahead.
const LOOKAHEAD: usize = 32;

/// Hands `visit` each of `strokes` in order with its layer ([`LayerBuilder::layer`]), until it
/// breaks. With more than one thread allowed (`--threads`, `RAYON_NUM_THREADS`: rayon's
/// count; one in WebAssembly), the layers (geometry, painted region and coverage, about a third of a flat render)
/// are built on a second thread while `visit` paints: the same layers, the same picture.
fn each_layer(
    scene: &Scene,
    strokes: Vec<usize>,
    builder: &LayerBuilder,
    visit: &mut Visit,
) -> Result<(), RenderError> {
    // No threads in WebAssembly.
    let threads = if cfg!(target_arch = "wasm32") {
        1
    } else {
        rayon::current_num_threads()
    };
    if threads < 2 || strokes.len() < 2 {
        for index in strokes {
            let layer = builder.layer(&scene.strokes[index])?;
            if visit(index, layer.as_ref())?.is_break() {
                break;
            }
        }
        return Ok(());
    }
    std::thread::scope(|scope| {
        let (sender, receiver) = std::sync::mpsc::sync_channel(LOOKAHEAD);
        scope.spawn(move || {
            for index in strokes {
                // The receiver is gone once `visit` breaks or fails: stop.
                if sender
                    .send((index, builder.layer(&scene.strokes[index])))
                    .is_err()
                {
                    break;
                }
            }
        });
        for (index, layer) in receiver {
            if visit(index, layer?.as_ref())?.is_break() {
                break;
            }
        }
        Ok(())
    })
}

/// What a stroke's [`Layer`] is built with.
#[derive(Clone, Copy)]
pub(crate) struct LayerBuilder {
    viewport: Viewport,
    pub(crate) geometry: GeometryOptions,
}

impl LayerBuilder {
    pub(crate) fn new(viewport: &Viewport, options: &RenderOptions) -> LayerBuilder {
        LayerBuilder {
            viewport: *viewport,
            geometry: geometry_options(viewport, options.tolerance),
        }
    }

    pub(crate) fn viewport(&self) -> Viewport {
        self.viewport
    }

    /// The stroke's geometry and coverage; `None` when it covers no pixel of the picture.
    pub(crate) fn layer(&self, stroke: &Stroke) -> Result<Option<Layer>, RenderError> {
        let geometry = StrokeGeometry::new(stroke, &self.geometry);
        let coverage = coverage_mask(&region_polygons(&geometry), &self.viewport)?;
        Ok(coverage.map(|coverage| Layer { geometry, coverage }))
    }
}

/// One source-over blend of a stroke's colour onto a pixel of the window (see
/// [`Composition::blend_alpha`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Blend {
    pub(crate) index: u32,
    pub(crate) rgb: [f32; 3],
    pub(crate) alpha: f32,
}

/// One stroke's geometry and coverage.
pub(crate) struct Layer {
    geometry: StrokeGeometry,
    pub(crate) coverage: Coverage,
}

/// What [`Painter::find_visible`] found of a stroke.
struct Visible {
    /// At most how many blends painting it top down records.
    most_recorded: usize,
}

/// A pixel that no stroke above has laid a blend on.
pub(crate) const FREE: u8 = 0;
/// A pixel that strokes above have laid blends on, none of alpha 1.
const COVERED: u8 = 1;
/// A pixel that a stroke above has laid with alpha 1: what is below never shows.
pub(crate) const SEALED: u8 = 2;

/// What strokes are painted with over a window of the output: the mesh attribute raster and
/// each pixel's state.
pub(crate) struct Painter {
    width: usize,
    height: usize,
    window: PixelWindow,
    viewport: Viewport,
    geometry: GeometryOptions,
    attributes: AttributeBuffer,
    /// [`FREE`], [`COVERED`] or [`SEALED`] a pixel of the window, from the strokes painted top
    /// down.
    pub(crate) state: Vec<u8>,
    /// The stroke's first row to colour, and each row's columns to colour from there on
    /// (end-exclusive, empty rows `(usize::MAX, 0)`), from [`Painter::find_visible`].
    top: usize,
    visible: Vec<(usize, usize)>,
    /// The columns to rasterise the mesh in, row by row (kept to reuse the allocation).
    clip: Vec<(usize, usize)>,
}

impl Painter {
    pub(crate) fn new(
        viewport: &Viewport,
        window: PixelWindow,
        geometry: GeometryOptions,
    ) -> Result<Painter, RenderError> {
        Ok(Painter {
            width: viewport.width as usize,
            height: viewport.height as usize,
            window,
            viewport: *viewport,
            geometry,
            attributes: AttributeBuffer::new(0, 0)?,
            state: try_filled(window.pixel_count(), FREE, "the sealed pixels")?,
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

    /// Finds the stroke's pixels in the window to colour, those it covers that are not sealed,
    /// for [`Painter::paint`]; `None` when there are none.
    fn find_visible(&mut self, stroke: &Stroke, layer: &Layer) -> Option<Visible> {
        let window = self.window;
        // A translucent control point may make any pixel translucent.
        let opaque = stroke
            .points
            .iter()
            .all(|point| point.color.iter().all(|c| c.a == 255));
        self.visible.clear();
        let mut top = None;
        let mut most_recorded = 0;
        for (y, x0, row) in layer.coverage.rows() {
            if y < window.y || y >= window.bottom() {
                continue;
            }
            let first = x0.max(window.x);
            let end = (x0 + row.len()).min(window.right());
            let mut span: Option<(usize, usize)> = None;
            if first < end {
                let row = &row[first - x0..end - x0];
                let start = (y - window.y) * window.width + (first - window.x);
                let state = &self.state[start..][..row.len()];
                for (i, (&cover, &state)) in row.iter().zip(state).enumerate() {
                    if cover == 0 || state == SEALED {
                        continue;
                    }
                    // Only a blend of alpha below 1, or one over blends from above, is recorded.
                    if !opaque || cover < 255 || state == COVERED {
                        most_recorded += 1;
                    }
                    let x = first + i;
                    span = Some(span.map_or((x, x + 1), |(from, _)| (from, x + 1)));
                }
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

    /// Colours the pixels [`Painter::find_visible`] found. Straight onto the picture (the
    /// window's pixels) without `record`; with it, from the top down: a blend of alpha 1 on a
    /// [`FREE`] pixel goes onto the picture (still the background there, and what is below
    /// will not show), every other blend into `record`, and the pixels' states follow.
    fn paint(
        &mut self,
        stroke: &Stroke,
        layer: &Layer,
        picture: &mut Composition,
        mut record: Option<&mut Vec<Blend>>,
    ) -> Result<(), RenderError> {
        let width = self.width;
        let window = self.window;
        let (y0, y1) = (self.top, self.top + self.visible.len());
        // The mesh only where those pixels, or the neighbours an edge pixel takes its
        // attributes from, lie: each row's span widened by the search radius, and merged with
        // the spans of the rows within the radius above and below. Those neighbours may lie
        // outside the window: the raster reaches them as the whole picture's does.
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
            let row_start = (y - window.y) * window.width;
            for x in first..end {
                let cover = row[x - row_x0];
                let index = row_start + (x - window.x);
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
pub(crate) mod random_scene;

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
        let window = PixelWindow::whole(&viewport);
        render_flat_recording(scene, &viewport, &options, window, record).unwrap()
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

    /// A window of the picture is those pixels of the whole picture, to the bit, with the
    /// record roomy or full; a window that leaves the picture or holds nothing is an error.
    #[test]
    fn a_window_is_the_same_pixels_as_the_whole_picture() {
        let scene = mixed_scene(200, 5);
        let options = RenderOptions::DEFAULT;
        let viewport = Viewport::new(700.0, 700.0, OutputSize::Scale(0.8)).unwrap();
        let whole = render(&scene, 0.8, 2_000_000);
        for window in [
            PixelWindow {
                x: 0,
                y: 0,
                width: 560,
                height: 560,
            },
            PixelWindow {
                x: 131,
                y: 77,
                width: 90,
                height: 203,
            },
            PixelWindow {
                x: 555,
                y: 559,
                width: 5,
                height: 1,
            },
        ] {
            for record in [2_000_000, 50, 0] {
                let part =
                    render_flat_recording(&scene, &viewport, &options, window, record).unwrap();
                assert_eq!(
                    (part.width() as usize, part.height() as usize),
                    (window.width, window.height)
                );
                for y in 0..window.height {
                    let row = &part.pixels()[y * window.width * 4..][..window.width * 4];
                    let from = ((window.y + y) * 560 + window.x) * 4;
                    assert!(
                        row == &whole.pixels()[from..from + window.width * 4],
                        "{window:?} row {y}"
                    );
                }
            }
        }
        for bad in [
            PixelWindow {
                x: 500,
                y: 0,
                width: 61,
                height: 10,
            },
            PixelWindow {
                x: 0,
                y: 0,
                width: 0,
                height: 10,
            },
        ] {
            let error = render_flat_window(&scene, &viewport, &options, bad).unwrap_err();
            assert!(
                error.to_string().contains("leaves the 560x560 picture"),
                "{error}"
            );
        }
    }
}
