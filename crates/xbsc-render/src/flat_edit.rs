//! The flat picture while a few strokes change again and again (the editor's drag of a point):
//! what the other strokes put under and over them is kept, so that each new version costs the
//! changed strokes' own geometry and painting, not the strokes around them.
//!
//! In drawing order, the changed strokes and the strokes between them are the *live* run; the
//! strokes before it are *below*, those after it *above*. The painter's algorithm lays, on each
//! pixel, the below strokes' blends, then the live ones', then the above ones'. So per tile of
//! [`TILE`] pixels a side, kept from the first time it is asked for:
//!
//! - the picture of the strokes below (premultiplied `f32`, exactly as the painter leaves it);
//! - what the strokes above do, from the top down as [`crate::flat`] records it: the pixels
//!   they seal (a blend of alpha 1) with their final value, and the blends they lay on the
//!   other pixels, in drawing order.
//!
//! A new version is then the kept picture below, the live strokes painted over it (skipping the
//! sealed pixels), the blends above applied and the sealed pixels set: the same operations on
//! the same values as the painter's algorithm on the whole scene, so the same picture to the
//! bit (`tests` below hold it to [`crate::flat::render_flat`]).

use std::collections::HashMap;
use std::ops::Range;

use crate::compose::{straight_rgba8, Composition};
use crate::flat::{
    paint_strokes, record_top_down, Blend, Kept, Layer, LayerBuilder, Painter, PixelWindow, SEALED,
};
use crate::image::try_filled;
use crate::layers::drawing_order;
use crate::{Image, RenderError, RenderOptions, Viewport};
use xbsc::{Scene, Stroke};

/// The side of the tiles a [`FlatEdit`] keeps, in output pixels: a drag's rectangle grows by
/// whole tiles, and a tile costs its strokes' painting once.
pub const TILE: usize = 32;

/// The strokes below and above a few changing strokes, kept tile by tile over a window of the
/// output. Made for the strokes of a scene that reach the window (the caller's choice: strokes
/// left out are taken to lay nothing there), and the ids of the strokes that will change.
pub struct FlatEdit {
    scene: Scene,
    builder: LayerBuilder,
    window: PixelWindow,
    /// Every stroke in drawing order (hidden ones too: a change may show them).
    order: Vec<usize>,
    /// The live run: positions in `order` from the first changed stroke to the last.
    live: Range<usize>,
    /// The changed strokes by id, with their index in the scene.
    changed: HashMap<String, usize>,
    /// Each stroke's layer (`None`: hidden, or it covers nothing) and its pixel box, built the
    /// first time a tile within the stroke's reach ([`reach`]) is asked for.
    layers: Vec<Option<Layer>>,
    boxes: Vec<Option<PixelWindow>>,
    built: Vec<bool>,
    reach: Vec<Option<PixelWindow>>,
    tiles: HashMap<(usize, usize), Tile>,
}

/// What the strokes below and above the live run leave on one tile.
struct Tile {
    window: PixelWindow,
    /// The picture of the strokes below.
    below: Composition,
    /// The strokes above: [`SEALED`] where they seal a pixel.
    state: Vec<u8>,
    /// The final value of each sealed pixel.
    sealed: Composition,
    /// The blends they lay on the pixels they do not seal, in drawing order.
    above: Vec<Blend>,
}

impl FlatEdit {
    /// A session over `window` (output pixels at `options`' scale) for `scene`'s strokes that
    /// reach it, the strokes named `changed` about to change. An error names a changed id the
    /// scene does not hold, or a window outside the picture.
    pub fn new(
        scene: Scene,
        changed: &[String],
        options: &RenderOptions,
        window: PixelWindow,
    ) -> Result<FlatEdit, RenderError> {
        options.check()?;
        let viewport = Viewport::new(scene.canvas.width, scene.canvas.height, options.size)?;
        window.check(&viewport)?;
        let place: HashMap<&str, usize> = scene
            .strokes
            .iter()
            .enumerate()
            .map(|(i, s)| (s.id.as_str(), i))
            .collect();
        let mut changed_at = HashMap::new();
        for id in changed {
            let Some(&i) = place.get(id.as_str()) else {
                return Err(RenderError::Edit(format!(
                    "the scene holds no stroke \"{id}\" to change"
                )));
            };
            changed_at.insert(id.clone(), i);
        }
        let order = drawing_order(&scene);
        let positions = order
            .iter()
            .enumerate()
            .filter(|&(_, i)| changed_at.values().any(|c| c == i))
            .map(|(k, _)| k);
        let live = match (positions.clone().min(), positions.max()) {
            (Some(first), Some(last)) => first..last + 1,
            _ => return Err(RenderError::Edit("no stroke is named to change".into())),
        };
        let builder = LayerBuilder::new(&viewport, options);
        let count = scene.strokes.len();
        let reaches = scene.strokes.iter().map(|s| reach(s, &viewport)).collect();
        Ok(FlatEdit {
            layers: std::iter::repeat_with(|| None).take(count).collect(),
            boxes: vec![None; count],
            built: vec![false; count],
            reach: reaches,
            scene,
            builder,
            window,
            order,
            live,
            changed: changed_at,
            tiles: HashMap::new(),
        })
    }

    /// The window the session was made for.
    pub fn window(&self) -> PixelWindow {
        self.window
    }

    /// Puts `strokes` (new versions of changed strokes, by id, each with the parent it had) in
    /// place and returns the picture of the whole tiles that meet `rect`: their window and its
    /// pixels, RGBA8 straight alpha. `rect` must lie in the session's window.
    pub fn render(
        &mut self,
        strokes: Vec<Stroke>,
        rect: PixelWindow,
    ) -> Result<(PixelWindow, Image), RenderError> {
        for stroke in strokes {
            let Some(&i) = self.changed.get(&stroke.id) else {
                return Err(RenderError::Edit(format!(
                    "stroke \"{}\" is not one of those the session was made to change",
                    stroke.id
                )));
            };
            if stroke.parent != self.scene.strokes[i].parent {
                return Err(RenderError::Edit(format!(
                    "stroke \"{}\" has another parent: its place in the drawing order moved",
                    stroke.id
                )));
            }
            self.reach[i] = reach(&stroke, &self.builder.viewport());
            self.scene.strokes[i] = stroke;
            self.built[i] = false;
        }
        if rect.width == 0 || rect.height == 0 || !self.window.contains(&rect) {
            return Err(RenderError::Edit(format!(
                "the pixels {}x{} at ({}, {}) are not all in the session's window, {}x{} at ({}, {})",
                rect.width,
                rect.height,
                rect.x,
                rect.y,
                self.window.width,
                self.window.height,
                self.window.x,
                self.window.y
            )));
        }
        let w = self.window;
        let (tx0, ty0) = ((rect.x - w.x) / TILE, (rect.y - w.y) / TILE);
        let (tx1, ty1) = (
            (rect.right() - w.x).div_ceil(TILE),
            (rect.bottom() - w.y).div_ceil(TILE),
        );
        let out = PixelWindow {
            x: w.x + tx0 * TILE,
            y: w.y + ty0 * TILE,
            width: (tx1 * TILE).min(w.width) - tx0 * TILE,
            height: (ty1 * TILE).min(w.height) - ty0 * TILE,
        };
        let mut image = Image::filled(out.width as u32, out.height as u32, [0; 4])?;
        self.build_within(&out)?;
        // The tiles not kept yet, in one pass over their bounding box (a stroke's geometry is
        // rasterised once, not once a tile), then cut into tiles.
        let missing: Vec<(usize, usize)> = (ty0..ty1)
            .flat_map(|ty| (tx0..tx1).map(move |tx| (tx, ty)))
            .filter(|key| !self.tiles.contains_key(key))
            .collect();
        let missing_span = missing
            .iter()
            .map(|&(tx, ty)| self.tile_window(tx, ty))
            .reduce(|a, b| span(&a, &b));
        if let Some(window) = missing_span {
            let whole = self.build_tile(window)?;
            for ty in ty0..ty1 {
                for tx in tx0..tx1 {
                    let window = self.tile_window(tx, ty);
                    if !self.tiles.contains_key(&(tx, ty)) && whole.window.contains(&window) {
                        self.tiles.insert((tx, ty), whole.part(window)?);
                    }
                }
            }
        }
        for ty in ty0..ty1 {
            for tx in tx0..tx1 {
                let tile = &self.tiles[&(tx, ty)];
                let picture = self.compose(tile)?;
                let t = tile.window;
                for y in 0..t.height {
                    let from = ((t.y - out.y + y) * out.width + (t.x - out.x)) * 4;
                    let row = &mut image.pixels_mut()[from..from + t.width * 4];
                    for (x, pixel) in row.chunks_exact_mut(4).enumerate() {
                        pixel.copy_from_slice(&straight_rgba8(picture.pixel(y * t.width + x)));
                    }
                }
            }
        }
        Ok((out, image))
    }

    /// Builds the layers not built yet of the strokes that may reach `window`.
    fn build_within(&mut self, window: &PixelWindow) -> Result<(), RenderError> {
        for i in 0..self.scene.strokes.len() {
            if !self.built[i] && self.reach[i].is_some_and(|r| meets(&r, window)) {
                (self.layers[i], self.boxes[i]) = self.build(i)?;
                self.built[i] = true;
            }
        }
        Ok(())
    }

    /// Stroke `i`'s layer and the pixels its coverage spans.
    fn build(&self, i: usize) -> Result<(Option<Layer>, Option<PixelWindow>), RenderError> {
        let stroke = &self.scene.strokes[i];
        if stroke.hidden {
            return Ok((None, None));
        }
        let layer = self.builder.layer(stroke)?;
        let pixels = layer
            .as_ref()
            .and_then(|l| l.coverage.bounds())
            .map(|(x0, y0, x1, y1)| PixelWindow {
                x: x0,
                y: y0,
                width: x1 - x0,
                height: y1 - y0,
            });
        Ok((layer, pixels))
    }

    fn tile_window(&self, tx: usize, ty: usize) -> PixelWindow {
        let w = self.window;
        let (x, y) = (w.x + tx * TILE, w.y + ty * TILE);
        PixelWindow {
            x,
            y,
            width: TILE.min(w.right() - x),
            height: TILE.min(w.bottom() - y),
        }
    }

    /// The strokes at `positions` of the drawing order whose pixels meet `window`.
    fn meeting(&self, positions: Range<usize>, window: &PixelWindow) -> Vec<usize> {
        self.order[positions]
            .iter()
            .copied()
            .filter(|&i| self.built[i] && self.boxes[i].is_some_and(|b| meets(&b, window)))
            .collect()
    }

    fn painter(&self, window: PixelWindow) -> Result<Painter, RenderError> {
        let viewport = self.builder.viewport();
        Painter::new(&viewport, window, self.builder.geometry)
    }

    fn build_tile(&self, window: PixelWindow) -> Result<Tile, RenderError> {
        let background = self.scene.canvas.background;
        let (width, height) = (window.width as u32, window.height as u32);
        let mut painter = self.painter(window)?;
        let mut layers = Kept(&self.layers);
        // The strokes above, from the top down, every blend recorded.
        let mut top_down = self.meeting(self.live.end..self.order.len(), &window);
        top_down.reverse();
        let mut sealed = Composition::filled(width, height, background)?;
        let (mut recorded, mut ends) = (Vec::new(), Vec::new());
        record_top_down(
            &self.scene,
            top_down,
            &mut layers,
            &mut painter,
            &mut sealed,
            (&mut recorded, &mut ends),
            None,
        )?;
        let state = painter.state.clone();
        // A sealed pixel's blends make its final value whatever lies below (the first one has
        // alpha 1); the others wait for the live strokes.
        let mut above = Vec::new();
        crate::flat::apply_bottom_up(&recorded, &ends, |blend| {
            if state[blend.index as usize] == SEALED {
                sealed.blend_alpha(blend.index as usize, blend.rgb, blend.alpha);
            } else {
                above.push(*blend);
            }
        });
        drop(recorded);
        // The strokes below, skipping the pixels sealed above.
        let below_order = self.meeting(0..self.live.start, &window);
        let mut below = Composition::filled(width, height, background)?;
        let record = window.pixel_count() * 4;
        paint_strokes(
            &self.scene,
            below_order,
            &mut layers,
            &mut painter,
            &mut below,
            record,
        )?;
        Ok(Tile {
            window,
            below,
            state,
            sealed,
            above,
        })
    }

    /// The tile's picture with the live strokes as they are now.
    fn compose(&self, tile: &Tile) -> Result<Composition, RenderError> {
        let mut picture = tile.below.clone();
        let mut painter = self.painter(tile.window)?;
        painter.state.copy_from_slice(&tile.state);
        let live = self.meeting(self.live.clone(), &tile.window);
        // Plainly, bottom up: no record and no sealing among the live strokes.
        paint_strokes(
            &self.scene,
            live,
            &mut Kept(&self.layers),
            &mut painter,
            &mut picture,
            0,
        )?;
        for blend in &tile.above {
            picture.blend_alpha(blend.index as usize, blend.rgb, blend.alpha);
        }
        for (index, &state) in tile.state.iter().enumerate() {
            if state == SEALED {
                picture.set_premultiplied(index, tile.sealed.pixel(index));
            }
        }
        Ok(picture)
    }
}

impl Tile {
    /// The pixels `window` (within this tile's) as a tile of their own.
    fn part(&self, window: PixelWindow) -> Result<Tile, RenderError> {
        let (width, height) = (window.width as u32, window.height as u32);
        let (dx, dy) = (window.x - self.window.x, window.y - self.window.y);
        let from = |i: usize| (i / window.width + dy) * self.window.width + i % window.width + dx;
        let mut below = Composition::filled(width, height, xbsc::Color::WHITE)?;
        let mut sealed = Composition::filled(width, height, xbsc::Color::WHITE)?;
        let mut state = try_filled(window.pixel_count(), 0, "a tile's sealed pixels")?;
        for (i, s) in state.iter_mut().enumerate() {
            below.set_premultiplied(i, self.below.pixel(from(i)));
            sealed.set_premultiplied(i, self.sealed.pixel(from(i)));
            *s = self.state[from(i)];
        }
        let above = self
            .above
            .iter()
            .filter_map(|blend| {
                let (x, y) = (
                    blend.index as usize % self.window.width,
                    blend.index as usize / self.window.width,
                );
                let inside =
                    (dx..dx + window.width).contains(&x) && (dy..dy + window.height).contains(&y);
                inside.then(|| Blend {
                    index: ((y - dy) * window.width + x - dx) as u32,
                    ..*blend
                })
            })
            .collect();
        Ok(Tile {
            window,
            below,
            state,
            sealed,
            above,
        })
    }
}

/// The smallest window holding both.
fn span(a: &PixelWindow, b: &PixelWindow) -> PixelWindow {
    let (x, y) = (a.x.min(b.x), a.y.min(b.y));
    PixelWindow {
        x,
        y,
        width: a.right().max(b.right()) - x,
        height: a.bottom().max(b.bottom()) - y,
    }
}

fn meets(a: &PixelWindow, b: &PixelWindow) -> bool {
    a.x < b.right() && b.x < a.right() && a.y < b.bottom() && b.y < a.bottom()
}

/// Output pixels that hold every pixel the stroke can cover ([`xbsc::hit::reach`] in output
/// pixels; the coverage takes one pixel more each side for the anti-aliased edge, two here);
/// `None`: none of the picture's.
fn reach(stroke: &Stroke, viewport: &Viewport) -> Option<PixelWindow> {
    let box_ = xbsc::hit::reach(stroke)?;
    let scale = viewport.scale;
    let to_pixels = |low: f64, high: f64, size: u32| -> Option<(usize, usize)> {
        let first = (low * scale - 2.0).floor().max(0.0);
        let end = (high * scale + 2.0).ceil().min(f64::from(size));
        (first < end).then_some((first as usize, end as usize))
    };
    let (left, right) = to_pixels(box_.x0, box_.x1, viewport.width)?;
    let (top, bottom) = to_pixels(box_.y0, box_.y1, viewport.height)?;
    Some(PixelWindow {
        x: left,
        y: top,
        width: right - left,
        height: bottom - top,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flat::{random_scene, render_flat};
    use crate::OutputSize;
    use xbsc::Color;

    fn viewport(scene: &Scene, scale: f64) -> Viewport {
        Viewport::new(
            scene.canvas.width,
            scene.canvas.height,
            OutputSize::Scale(scale),
        )
        .unwrap()
    }

    /// `rect` of the picture `whole` (`width` pixels a row).
    fn crop(whole: &Image, rect: PixelWindow) -> Vec<u8> {
        let width = whole.width() as usize;
        (rect.y..rect.bottom())
            .flat_map(|y| {
                let from = (y * width + rect.x) * 4;
                whole.pixels()[from..from + rect.width * 4].to_vec()
            })
            .collect()
    }

    /// A drag of one stroke's middle point (and a translucent stroke, a hidden one and a
    /// marking among the others): each version of the tiles equals the whole scene's render
    /// at those pixels, to the bit, and an undo gives the first picture back.
    #[test]
    fn each_version_is_the_painters_picture() {
        for (scale, dragged, also) in [(1.0, 40, None), (0.7, 13, Some(90))] {
            let mut scene = random_scene::random_scene(160, 21);
            for (i, stroke) in scene.strokes.iter_mut().enumerate() {
                match i % 9 {
                    2 => {
                        for point in &mut stroke.points {
                            point.color = point.color.map(|c| Color { a: 170, ..c });
                        }
                    }
                    5 => stroke.hidden = true,
                    _ => {}
                }
            }
            scene.strokes[7].parent = Some(scene.strokes[dragged].id.clone());
            let options = RenderOptions::DEFAULT.with_scale(scale);
            let viewport = viewport(&scene, scale);
            let window = PixelWindow::whole(&viewport);
            let mut ids = vec![scene.strokes[dragged].id.clone()];
            ids.extend(also.map(|i: usize| scene.strokes[i].id.clone()));
            let mut edit = FlatEdit::new(scene.clone(), &ids, &options, window).unwrap();
            let original = scene.clone();
            let mut current = scene.clone();
            for step in 0..4 {
                let mut changed = Vec::new();
                for id in &ids {
                    let stroke = current.strokes.iter_mut().find(|s| &s.id == id).unwrap();
                    if step == 3 {
                        *stroke = original
                            .strokes
                            .iter()
                            .find(|s| &s.id == id)
                            .unwrap()
                            .clone();
                    } else {
                        stroke.points[2].x += 9.0 * (step as f64 + 1.0);
                        stroke.points[2].y -= 5.0;
                        stroke.points[1].r[0] += 3.0;
                    }
                    changed.push(stroke.clone());
                }
                let rect = PixelWindow {
                    x: 100,
                    y: 60,
                    width: 230,
                    height: 300,
                };
                let rect = PixelWindow {
                    width: rect.width.min(window.width - rect.x),
                    height: rect.height.min(window.height - rect.y),
                    ..rect
                };
                let (out, image) = edit.render(changed, rect).unwrap();
                assert!(out.contains(&rect) && window.contains(&out), "{out:?}");
                let whole = render_flat(&current, &viewport, &options).unwrap();
                assert!(
                    image.pixels() == crop(&whole, out).as_slice(),
                    "scale {scale}, step {step}"
                );
            }
        }
    }

    #[test]
    fn what_it_was_not_made_for_is_an_error() {
        let scene = random_scene::random_scene(20, 3);
        let options = RenderOptions::DEFAULT;
        let window = PixelWindow {
            x: 10,
            y: 20,
            width: 100,
            height: 100,
        };
        let unknown = FlatEdit::new(scene.clone(), &["nobody".into()], &options, window);
        assert!(unknown.err().unwrap().to_string().contains("\"nobody\""));
        let none = FlatEdit::new(scene.clone(), &[], &options, window);
        assert!(none.err().unwrap().to_string().contains("no stroke"));
        let mut edit = FlatEdit::new(
            scene.clone(),
            &[scene.strokes[3].id.clone()],
            &options,
            window,
        )
        .unwrap();
        let other = edit.render(vec![scene.strokes[4].clone()], window);
        assert!(other.err().unwrap().to_string().contains("s4"));
        let mut adopted = scene.strokes[3].clone();
        adopted.parent = Some("s0".into());
        let moved = edit.render(vec![adopted], window);
        assert!(moved.err().unwrap().to_string().contains("another parent"));
        let outside = PixelWindow { x: 50, ..window };
        let error = edit.render(vec![], outside).err().unwrap().to_string();
        assert!(error.contains("not all in the session's window"), "{error}");
        let ok = edit.render(vec![scene.strokes[3].clone()], window).unwrap();
        assert_eq!(ok.0, window);
    }

    /// The reach of a stroke holds every pixel its coverage has, whatever its caps.
    #[test]
    fn the_reach_holds_the_coverage() {
        use xbsc::Cap;
        let mut scene = random_scene::random_scene(300, 9);
        for (i, stroke) in scene.strokes.iter_mut().enumerate() {
            let cap = match i % 5 {
                0 => Cap::Round,
                1 => Cap::Flat,
                2 => Cap::Point { length: 2.5 },
                3 => Cap::Custom {
                    points: vec![[1.5, 0.8], [2.2, -1.4]],
                },
                _ => Cap::Custom {
                    points: vec![[0.3, 2.0]],
                },
            };
            stroke.caps.end = cap.clone();
            if i % 2 == 0 {
                stroke.caps.start = cap;
            }
            if i % 11 == 0 {
                // A dot: every point in one place.
                let p = stroke.points[0].clone();
                stroke
                    .points
                    .iter_mut()
                    .for_each(|q| (q.x, q.y) = (p.x, p.y));
            }
        }
        for scale in [1.0, 0.45, 2.0] {
            let options = RenderOptions::DEFAULT.with_scale(scale);
            let viewport = viewport(&scene, scale);
            let builder = LayerBuilder::new(&viewport, &options);
            let mut checked = 0;
            for stroke in &scene.strokes {
                let Some(layer) = builder.layer(stroke).unwrap() else {
                    continue;
                };
                let Some((x0, y0, x1, y1)) = layer.coverage.bounds() else {
                    continue;
                };
                let r = reach(stroke, &viewport).expect("a covering stroke has a reach");
                let covered = PixelWindow {
                    x: x0,
                    y: y0,
                    width: x1 - x0,
                    height: y1 - y0,
                };
                assert!(
                    r.contains(&covered),
                    "{}: {covered:?} beyond {r:?}",
                    stroke.id
                );
                checked += 1;
            }
            assert!(checked > 250, "{checked} strokes checked");
        }
    }
}
