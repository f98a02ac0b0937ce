//! The diffuse mode: both envelopes and both caps of every stroke are diffusion curves
//! (Orzan et al. 2008, as the XBSC paper uses them), the colours in between solved by the
//! Laplace equation.
//!
//! Each stroke's closed outline is walked in its own order, which has the stroke's interior on
//! the walker's right (see [`xbsc::Outline`]), and drawn into the solver's constraints with
//! `right = inner colour` and `left = outer colour` (free where the outer colour is unset).
//! The interior of a stroke is free, so its two sides blend with no seam in the middle.
//!
//! Strokes are drawn in drawing order (file order, markings after their parents) with the
//! painter's model: before a stroke's outline is drawn, the pixels whose centre it covers are
//! freed, so the curves of the strokes below it do not show through. A stem drawn over an
//! apple is coloured by its own envelopes alone.
//!
//! What shows: inside the strokes the diffused colours, cut out by the union of the strokes'
//! anti-aliased coverage; outside, the canvas background, unless the canvas's `diffusion` is
//! `canvas`, where the diffused image shows everywhere. One solve covers all strokes, so
//! strokes side by side blend through their outer colours, and a marking's outline constrains
//! the colours of the parent around it.
//!
//! With `diffusion: canvas` the solution shows across the strokes' outlines too, where it
//! jumps from one side's colour to the other's between two pixels; left so, the edges would
//! be stair-stepped. Each pixel an outline crosses is instead blended from the two sides by
//! the outline's anti-aliased coverage ([`EdgeCoverage`]), as a filled path's edge is.
//!
//! The stages are public so that a caller can time or cache them: [`DiffusionProblem::new`]
//! (geometry and constraints), [`DiffusionProblem::solve`] or [`DiffusionSession::solve`] (the
//! solver, once or from the previous solution), [`DiffusionProblem::compose`] (the picture).

use crate::compose::{
    coverage_mask, over, premultiply, straight_rgba8, unit_to_u8, Composition, Coverage,
};
use crate::image::{try_filled, try_with_capacity};
use crate::layers::{drawn_indices, drawn_strokes, geometry_options, region_polygons};
use crate::{Image, RenderError, RenderOptions, Viewport};
use std::collections::HashMap;
use std::sync::Arc;
use xbsc::{DiffusionExtent, GeometryOptions, Scene, Stroke, StrokeGeometry};
use xbsc_diffuse::{Constraints, PixelBox, Resolver, Solution, SolveStats, BAND_HALF_WIDTH};

/// How much larger than the picture the solved domain may be, in pixels: the domain grows to
/// cover the strokes' outlines where they leave the picture, up to this many times the
/// picture's pixels (and the solver's [`xbsc_diffuse::MAX_PIXELS`]).
pub const MAX_DOMAIN_GROWTH: f64 = 16.0;

/// The size of the domain a diffuse render solves, for [`DiffusionProblem::new_within`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DomainSize {
    pub width: u32,
    pub height: u32,
    /// 3 (RGB) or 4 (RGBA, when some colour is translucent).
    pub channels: usize,
}

/// A scene's diffusion problem at one output size: the constraints and what to cut out.
pub struct DiffusionProblem {
    viewport: Viewport,
    /// The solved domain: the picture, grown to cover the outlines (see [`Domain`]).
    domain: Domain,
    constraints: Constraints,
    /// The union of the strokes' coverage, 0..=1 per pixel.
    coverage: Vec<f32>,
    background: xbsc::Color,
    extent: DiffusionExtent,
    /// With `diffusion: canvas`, how the topmost outline crosses each pixel.
    edges: Option<EdgeCoverage>,
}

/// Where strokes' outlines cross pixels, for anti-aliasing them in canvas diffusion.
///
/// Each pixel has an *owner*, the topmost stroke covering its centre (whose constraints hold
/// there), and possibly an *edge*: the topmost stroke whose outline crosses it, with that
/// stroke's coverage of the pixel. The two sides of the edge are the edge stroke's pixels and
/// the others; a neighbour owned by a third stroke (drawn later, over the edge's surroundings)
/// is on neither side and is left out.
#[derive(Clone)]
struct EdgeCoverage {
    width: usize,
    /// The topmost stroke covering each pixel's centre, [`NO_STROKE`] where none does.
    owner: Vec<u32>,
    /// The stroke whose outline crosses each pixel ([`NO_STROKE`] where none does)...
    edge: Vec<u32>,
    /// ... and its coverage of the pixel in 255ths (1..=254).
    coverage: Vec<u8>,
}

const NO_STROKE: u32 = u32::MAX;

/// The grid the diffusion is solved on: the picture's pixels with `left`, `top` (and more on
/// the right and bottom) added, so that the outlines of strokes reaching beyond the picture
/// still constrain the colours inside it. A stroke larger than the canvas has its envelopes
/// outside; solved on the picture alone, nothing would be fixed and the picture would be
/// blank.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Domain {
    left: u32,
    top: u32,
    width: u32,
    height: u32,
}

impl Domain {
    /// The picture's pixels grown to the bounding box of those `outlines` (output pixels) whose
    /// own bounding box meets the picture, with a margin, as far as [`MAX_DOMAIN_GROWTH`]
    /// allows: beyond it every side's growth is cut in the same proportion. A stroke wholly
    /// outside the picture grows nothing (as before, it is clipped away), so one parked off
    /// the canvas does not slow every solve down.
    fn covering<'a>(
        viewport: &Viewport,
        outlines: impl IntoIterator<Item = &'a [(f64, f64)]>,
    ) -> Domain {
        let (w, h) = (f64::from(viewport.width), f64::from(viewport.height));
        let margin = 2.0 * xbsc_diffuse::BAND_HALF_WIDTH + 2.0;
        let (mut min_x, mut min_y, mut max_x, mut max_y) = (0.0f64, 0.0f64, w, h);
        for outline in outlines {
            let finite = outline
                .iter()
                .filter(|(x, y)| x.is_finite() && y.is_finite());
            let (lo_x, lo_y, hi_x, hi_y) = finite.fold(
                (
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ),
                |(a, b, c, d), &(x, y)| (a.min(x), b.min(y), c.max(x), d.max(y)),
            );
            if lo_x <= w && hi_x >= 0.0 && lo_y <= h && hi_y >= 0.0 {
                min_x = min_x.min(lo_x - margin);
                min_y = min_y.min(lo_y - margin);
                max_x = max_x.max(hi_x + margin);
                max_y = max_y.max(hi_y + margin);
            }
        }
        let grow = [-min_x, max_x - w, -min_y, max_y - h].map(|g| g.max(0.0).ceil());
        let budget = (MAX_DOMAIN_GROWTH * w * h).min(xbsc_diffuse::MAX_PIXELS as f64);
        let pixels = |f: f64| (w + f * (grow[0] + grow[1])) * (h + f * (grow[2] + grow[3]));
        // The largest share f of the growth within the budget (pixels(f) increases with f).
        let share = if pixels(1.0) <= budget {
            1.0
        } else {
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                if pixels(mid) <= budget {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            lo
        };
        let [left, right, top, bottom] = grow.map(|g| (g * share).floor() as u32);
        Domain {
            left,
            top,
            width: viewport.width + left + right,
            height: viewport.height + top + bottom,
        }
    }

    /// All of its pixels.
    fn all(&self) -> PixelBox {
        PixelBox {
            x0: 0,
            y0: 0,
            x1: self.width - 1,
            y1: self.height - 1,
        }
    }

    /// The pixels of `reach` (picture pixels, see [`StrokeRaster::reach`]) in the domain;
    /// `None` when it misses the domain.
    fn clip(&self, reach: Reach) -> Option<PixelBox> {
        let (x0, y0, x1, y1) = reach;
        let (left, top) = (i64::from(self.left), i64::from(self.top));
        // Saturating: an empty reach is (MAX, MAX, MIN, MIN), and a far vertex's is near them.
        let (x0, x1) = (
            x0.saturating_add(left).max(0),
            x1.saturating_add(left).min(i64::from(self.width) - 1),
        );
        let (y0, y1) = (
            y0.saturating_add(top).max(0),
            y1.saturating_add(top).min(i64::from(self.height) - 1),
        );
        (x0 <= x1 && y0 <= y1).then_some(PixelBox {
            x0: x0 as u32,
            y0: y0 as u32,
            x1: x1 as u32,
            y1: y1 as u32,
        })
    }

    /// The domain pixel of picture pixel `index` (row by row in a picture `width` wide).
    fn pixel(&self, index: usize, width: usize) -> (u32, u32) {
        (
            (index % width) as u32 + self.left,
            (index / width) as u32 + self.top,
        )
    }
}

impl EdgeCoverage {
    fn new(width: usize, height: usize) -> Result<EdgeCoverage, RenderError> {
        let count = width * height;
        Ok(EdgeCoverage {
            width,
            owner: try_filled(count, NO_STROKE, "the edge owners")?,
            edge: try_filled(count, NO_STROKE, "the edge strokes")?,
            coverage: try_filled(count, 0, "the edge coverage")?,
        })
    }

    /// Records stroke number `stroke`, laid over the ones before, `coverage` its coverage per
    /// pixel (0..=255), at the pixels `keep` admits.
    fn add_stroke(&mut self, stroke: u32, coverage: &Coverage, keep: impl Fn(usize) -> bool) {
        for (index, c) in coverage.covered(self.width).filter(|&(i, _)| keep(i)) {
            if c >= 128 {
                self.owner[index] = stroke;
            }
            match c {
                0 => {}
                // Covered whole: an outline below no longer shows here.
                255 => self.edge[index] = NO_STROKE,
                _ => {
                    self.edge[index] = stroke;
                    self.coverage[index] = c;
                }
            }
        }
    }

    /// Pixel `index` as before any stroke was recorded.
    fn clear(&mut self, index: usize) {
        self.owner[index] = NO_STROKE;
        self.edge[index] = NO_STROKE;
        self.coverage[index] = 0;
    }

    /// The straight-alpha colour at `index` with the outline crossing it anti-aliased:
    /// `values` holds `channels` values a pixel. The pixel's own value stands for its centre's
    /// side, the mean of its 4-neighbours on the other side for that side, and the two are
    /// mixed by the coverage (premultiplied, so that a transparent side adds no colour).
    /// Unchanged where no outline crosses or no neighbour is on the other side.
    fn blend(&self, values: &[f32], channels: usize, index: usize) -> [f32; 4] {
        let rgba = |i: usize| pixel_rgba(values, channels, i);
        let own = rgba(index);
        let stroke = self.edge[index];
        if stroke == NO_STROKE {
            return own;
        }
        let owner = self.owner[index];
        let centre_inside = owner == stroke;
        let width = self.width;
        let (x, count) = (index % width, self.owner.len());
        let neighbours = [
            (x > 0).then(|| index - 1),
            (x + 1 < width).then(|| index + 1),
            index.checked_sub(width),
            Some(index + width).filter(|&n| n < count),
        ];
        // Premultiplied sums of the other side.
        let (mut across, mut taken) = ([0.0f32; 4], 0);
        for n in neighbours.into_iter().flatten() {
            let other = self.owner[n];
            let is_across = if centre_inside {
                other != stroke
            } else {
                other == stroke
            };
            if is_across {
                let [r, g, b, a] = rgba(n);
                across = [
                    across[0] + r * a,
                    across[1] + g * a,
                    across[2] + b * a,
                    across[3] + a,
                ];
                taken += 1;
            }
        }
        if taken == 0 {
            return own;
        }
        let inside_share = f32::from(self.coverage[index]) / 255.0;
        let own_share = if centre_inside {
            inside_share
        } else {
            1.0 - inside_share
        };
        let other_share = (1.0 - own_share) / taken as f32;
        let premultiplied: [f32; 4] = std::array::from_fn(|k| {
            let own_value = if k == 3 { own[3] } else { own[k] * own[3] };
            own_share * own_value + other_share * across[k]
        });
        let alpha = premultiplied[3];
        if alpha <= 0.0 {
            return [0.0; 4];
        }
        [
            premultiplied[0] / alpha,
            premultiplied[1] / alpha,
            premultiplied[2] / alpha,
            alpha,
        ]
    }
}

/// Pixel `index` of a solution with `channels` (3 or 4) values a pixel, as straight-alpha RGBA.
fn pixel_rgba(values: &[f32], channels: usize, index: usize) -> [f32; 4] {
    let v = &values[index * channels..(index + 1) * channels];
    [v[0], v[1], v[2], if channels == 4 { v[3] } else { 1.0 }]
}

/// What a diffuse render did, for `--stats` and `--constraints`.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffusionReport {
    /// The constraint image solved: fixed pixels opaque at their colour, free ones `[0, 0, 0, 0]`
    /// (the format `xbsc diffuse` reads).
    pub constraints: Image,
    pub fixed_pixels: usize,
    /// `None` when nothing was fixed (an empty scene) and no solve ran.
    pub stats: Option<SolveStats>,
}

impl DiffusionProblem {
    /// Builds every stroke's geometry and draws its outline into the constraints. RGBA (four
    /// channels) when some colour is not opaque, RGB otherwise.
    pub fn new(scene: &Scene, options: &RenderOptions) -> Result<DiffusionProblem, RenderError> {
        DiffusionProblem::new_within(scene, options, |_| Ok(()))
    }

    /// [`DiffusionProblem::new`], with `admit` asked before the constraints and the solver are
    /// allocated whether a domain of this size may be solved (the domain is known only once
    /// the geometry is: it grows beyond the picture to cover the outlines, up to
    /// [`MAX_DOMAIN_GROWTH`] times its pixels). Its refusal, a message that names the size
    /// and the limit, is the error ([`RenderError::Memory`]).
    pub fn new_within(
        scene: &Scene,
        options: &RenderOptions,
        admit: impl FnOnce(DomainSize) -> Result<(), String>,
    ) -> Result<DiffusionProblem, RenderError> {
        DiffusionProblem::build(scene, options, admit, None)
    }

    fn build(
        scene: &Scene,
        options: &RenderOptions,
        admit: impl FnOnce(DomainSize) -> Result<(), String>,
        kept: Option<&mut StrokeRasters>,
    ) -> Result<DiffusionProblem, RenderError> {
        let setting = Setting::new(scene, options)?;
        let Some(kept) = kept else {
            // A one-shot problem: nothing kept, each coverage made while its stroke is drawn.
            let rasters = drawn_strokes(scene)
                .map(|stroke| {
                    Arc::new(StrokeRaster::new(
                        stroke,
                        &setting.geometry,
                        &setting.viewport,
                    ))
                })
                .collect();
            let mut drawing = Drawing::begin(&setting, rasters, admit, &mut None)?;
            drawing.draw(usize::MAX)?;
            return Ok(drawing.finish(false)?.0);
        };
        let mut pass = kept.begin(scene, &setting);
        if let Err(e) = kept.rasterise(&mut pass, scene, &setting, usize::MAX) {
            kept.abandon(pass);
            return Err(e);
        }
        let rasters = kept.end(pass);
        let mut drawing = Drawing::begin(&setting, rasters, admit, &mut kept.last)?;
        drawing.draw(usize::MAX)?;
        let (problem, last) = drawing.finish(true)?;
        kept.last = last;
        Ok(problem)
    }

    /// Solves this problem once, from a cold start (see [`render_once`]); `None` when no pixel
    /// is fixed (nothing to diffuse).
    pub fn solve(&self, options: &RenderOptions) -> Result<Option<Solution>, RenderError> {
        if self.constraints.fixed_count() == 0 {
            return Ok(None);
        }
        Ok(Some(xbsc_diffuse::solve(
            &self.constraints,
            &options.solve,
            None,
        )?))
    }

    /// The picture and the report of a solve of this problem.
    fn finish(&self, solution: Option<Solution>) -> Result<(Image, DiffusionReport), RenderError> {
        let image = self.compose(solution.as_ref())?;
        let report = DiffusionReport {
            constraints: self.constraint_image()?,
            fixed_pixels: self.constraints.fixed_count(),
            stats: solution.map(|s| s.stats),
        };
        Ok((image, report))
    }

    pub fn viewport(&self) -> &Viewport {
        &self.viewport
    }

    pub fn constraints(&self) -> &Constraints {
        &self.constraints
    }

    /// The constraint image (see [`DiffusionReport::constraints`]): the whole solved domain,
    /// larger than the picture where strokes reach beyond it.
    pub fn constraint_image(&self) -> Result<Image, RenderError> {
        Image::from_rgba(
            self.domain.width,
            self.domain.height,
            self.constraints.to_rgba8(),
        )
    }

    /// The picture from a solution of this problem; `None` (nothing fixed) gives the
    /// background alone.
    pub fn compose(&self, solution: Option<&Solution>) -> Result<Image, RenderError> {
        let Some(solution) = solution else {
            return Composition::new(&self.viewport, self.background)?.to_image();
        };
        let pixel_count = self.coverage.len();
        let channels = solution.channels;
        let domain = self.domain;
        if (solution.width, solution.height) != (domain.width, domain.height)
            || solution.values.len() != domain.width as usize * domain.height as usize * channels
        {
            return Err(RenderError::Size(format!(
                "a {}x{} solution with {channels} channels does not fit this {}x{} problem",
                solution.width, solution.height, domain.width, domain.height
            )));
        }
        // The picture's part of the domain.
        let width = self.viewport.width as usize;
        let cropped;
        let values = if (domain.width, domain.height) == (self.viewport.width, self.viewport.height)
        {
            &solution.values[..]
        } else {
            let row = width * channels;
            cropped = (0..self.viewport.height as usize)
                .flat_map(|y| {
                    let start = ((y + domain.top as usize) * domain.width as usize
                        + domain.left as usize)
                        * channels;
                    solution.values[start..start + row].iter().copied()
                })
                .collect::<Vec<f32>>();
            &cropped[..]
        };
        // One pass to the RGBA8 pixels: each is the background with the solution laid over
        // it, as a `Composition` would blend and convert it, without its buffer of floats.
        let background = premultiply(self.background);
        let background_bytes = straight_rgba8(background);
        let mut pixels = try_filled(pixel_count * 4, 0u8, "the image pixels")?;
        for (index, out) in pixels.chunks_exact_mut(4).enumerate() {
            let cover = match self.extent {
                DiffusionExtent::Canvas => 1.0,
                DiffusionExtent::Strokes => self.coverage[index],
            };
            let crossed = self
                .edges
                .as_ref()
                .is_some_and(|edges| edges.edge[index] != NO_STROKE);
            let bytes = if cover == 1.0 && channels == 3 && !crossed {
                // Opaque and wholly covered, as most pixels are: the blend below gives each
                // channel's value itself (times 1, plus the background times 0) and alpha 1,
                // so the bytes are the values', to the bit.
                let v = &values[index * 3..index * 3 + 3];
                [unit_to_u8(v[0]), unit_to_u8(v[1]), unit_to_u8(v[2]), 255]
            } else if cover > 0.0 {
                let rgba = match &self.edges {
                    Some(edges) => edges.blend(values, channels, index),
                    None => pixel_rgba(values, channels, index),
                };
                straight_rgba8(over(background, rgba.map(|v| v.clamp(0.0, 1.0)), cover))
            } else {
                background_bytes
            };
            out.copy_from_slice(&bytes);
        }
        Image::from_rgba(self.viewport.width, self.viewport.height, pixels)
    }
}

/// What one stroke adds to a diffusion problem, made from the stroke and the output size alone:
/// its closed outline with each vertex's colours, its painted region and maybe its coverage.
struct StrokeRaster {
    /// The outline's vertices in output pixels (before the domain's offset), walked with the
    /// stroke's interior on the right.
    outline: Vec<(f64, f64)>,
    /// Each vertex's colours: the inner one on the right, the outer one on the left (`None`:
    /// free).
    right: Vec<Option<[f32; 4]>>,
    left: Vec<Option<[f32; 4]>>,
    /// The painted region's polygons, canvas coordinates.
    region: Vec<Vec<[f64; 2]>>,
    /// Its coverage when kept for the next problem (`None`: made for each problem, then
    /// dropped, as a one-shot render does); `Some(None)` covers no pixel.
    coverage: Option<Option<Coverage>>,
    /// With a kept coverage, the picture pixels (beyond the picture too) that the stroke can
    /// change in a problem: its coverage's and its outline's band; `None` when not known.
    reach: Option<Reach>,
}

/// A box of picture pixels `(x0, y0, x1, y1)`, inclusive, which may reach beyond the picture;
/// empty when `x0 > x1` or `y0 > y1`.
type Reach = (i64, i64, i64, i64);

/// The pixels `outline` (picture pixels) and `coverage` can change: every pixel within the
/// constraints' band of a vertex's box (with a pixel to spare), and the coverage's pixels.
fn reach_of(outline: &[(f64, f64)], coverage: Option<&Coverage>) -> Reach {
    let r = BAND_HALF_WIDTH + 1.0;
    let mut reach = match coverage.and_then(Coverage::bounds) {
        Some((x0, y0, x1, y1)) => (x0 as i64, y0 as i64, x1 as i64 - 1, y1 as i64 - 1),
        None => (i64::MAX, i64::MAX, i64::MIN, i64::MIN),
    };
    for &(x, y) in outline
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
    {
        reach = (
            reach.0.min((x - r).floor() as i64),
            reach.1.min((y - r).floor() as i64),
            reach.2.max((x + r).ceil() as i64),
            reach.3.max((y + r).ceil() as i64),
        );
    }
    reach
}

/// What a [`DiffusionSession`] keeps of the problem it built last, to draw again only what an
/// edit changes: its shape, its strokes' rasters in drawing order, and what they drew.
struct LastProblem {
    shape: (Domain, usize, DiffusionExtent),
    rasters: Vec<Arc<StrokeRaster>>,
    constraints: Constraints,
    coverage: Vec<f32>,
    edges: Option<EdgeCoverage>,
}

impl LastProblem {
    /// The domain pixels to draw again for `rasters` (in drawing order) in a problem of
    /// `shape`: those that the strokes which differ from the last problem's at the same place
    /// reach, before and after (`None` inside: nothing changed; strokes that swap places
    /// count as changed at both). `None` when the last problem is no start: another shape,
    /// strokes added or removed (every later one would change place), or a changed stroke
    /// whose reach is not known.
    fn changed(
        &self,
        shape: (Domain, usize, DiffusionExtent),
        rasters: &[Arc<StrokeRaster>],
    ) -> Option<Option<PixelBox>> {
        if self.shape != shape || self.rasters.len() != rasters.len() {
            return None;
        }
        let domain = shape.0;
        let mut dirty: Option<PixelBox> = None;
        for (was, is) in self.rasters.iter().zip(rasters) {
            if Arc::ptr_eq(was, is) {
                continue;
            }
            for raster in [was, is] {
                if let Some(reach) = domain.clip(raster.reach?) {
                    dirty = Some(dirty.map_or(reach, |dirty| dirty.union(&reach)));
                }
            }
        }
        Some(dirty)
    }
}

/// What building a problem needs of its scene and options.
#[derive(Clone, Copy, PartialEq)]
struct Setting {
    viewport: Viewport,
    /// 4 (RGBA) when some colour is not opaque, else 3.
    channels: usize,
    extent: DiffusionExtent,
    background: xbsc::Color,
    geometry: GeometryOptions,
    tolerance: f64,
}

impl Setting {
    fn new(scene: &Scene, options: &RenderOptions) -> Result<Setting, RenderError> {
        options.check()?;
        let viewport = Viewport::new(scene.canvas.width, scene.canvas.height, options.size)?;
        Ok(Setting {
            viewport,
            channels: if has_translucent_color(scene) { 4 } else { 3 },
            extent: scene.canvas.diffusion,
            background: scene.canvas.background,
            geometry: geometry_options(&viewport, options.tolerance),
            tolerance: options.tolerance,
        })
    }
}

/// The second stage of a problem's build: the strokes' rasters drawn in drawing order into the
/// constraints and the coverage, a few at a time ([`Drawing::draw`]). After an edit of a few
/// strokes it starts from the last problem, with the pixels those strokes reach (before and
/// after) made free, and draws again only there; otherwise from an empty drawing.
struct Drawing {
    viewport: Viewport,
    domain: Domain,
    shape: (Domain, usize, DiffusionExtent),
    background: xbsc::Color,
    constraints: Constraints,
    coverage: Vec<f32>,
    edges: Option<EdgeCoverage>,
    rasters: Vec<Arc<StrokeRaster>>,
    /// The pixels drawn again (`None`: none, nothing changed).
    redrawn: Option<PixelBox>,
    /// The next raster to draw.
    next: usize,
}

impl Drawing {
    /// The drawing of `rasters` (in drawing order), once `admit` has accepted the domain they
    /// need; it starts from `last` (taken) when that is the problem before an edit of a few of
    /// them.
    fn begin(
        setting: &Setting,
        rasters: Vec<Arc<StrokeRaster>>,
        admit: impl FnOnce(DomainSize) -> Result<(), String>,
        last: &mut Option<LastProblem>,
    ) -> Result<Drawing, RenderError> {
        let Setting {
            viewport,
            channels,
            extent,
            ..
        } = *setting;
        let domain = Domain::covering(&viewport, rasters.iter().map(|r| &r.outline[..]));
        admit(DomainSize {
            width: domain.width,
            height: domain.height,
            channels,
        })
        .map_err(RenderError::Memory)?;
        let (width, pixel_count) = (
            viewport.width as usize,
            viewport.width as usize * viewport.height as usize,
        );
        let shape = (domain, channels, extent);
        let reuse = last.take().and_then(|last| {
            let changed = last.changed(shape, &rasters)?;
            Some((last, changed))
        });
        let (constraints, coverage, edges, redrawn) = match reuse {
            Some((last, changed)) => {
                let LastProblem {
                    mut constraints,
                    mut coverage,
                    mut edges,
                    ..
                } = last;
                if let Some(within) = changed {
                    for y in within.y0..=within.y1 {
                        for x in within.x0..=within.x1 {
                            constraints.set_free(x, y);
                            let (px, py) =
                                (x.wrapping_sub(domain.left), y.wrapping_sub(domain.top));
                            if px < viewport.width && py < viewport.height {
                                let index = py as usize * width + px as usize;
                                coverage[index] = 0.0;
                                if let Some(edges) = &mut edges {
                                    edges.clear(index);
                                }
                            }
                        }
                    }
                }
                (constraints, coverage, edges, changed)
            }
            None => (
                Constraints::new(domain.width, domain.height, channels)?,
                try_filled(pixel_count, 0.0f32, "the coverage raster")?,
                (extent == DiffusionExtent::Canvas)
                    .then(|| EdgeCoverage::new(width, viewport.height as usize))
                    .transpose()?,
                Some(domain.all()),
            ),
        };
        Ok(Drawing {
            viewport,
            domain,
            shape,
            background: setting.background,
            constraints,
            coverage,
            edges,
            rasters,
            redrawn,
            next: 0,
        })
    }

    /// Draws the next `strokes` strokes that reach the pixels drawn again; true once every one
    /// is drawn.
    fn draw(&mut self, strokes: usize) -> Result<bool, RenderError> {
        let Some(within) = self.redrawn else {
            return Ok(true);
        };
        let (domain, width) = (self.domain, self.viewport.width as usize);
        let offset = (f64::from(domain.left), f64::from(domain.top));
        let in_box = |index: usize| within.contains(domain.pixel(index, width));
        let mut drawn = 0;
        while self.next < self.rasters.len() {
            if drawn == strokes {
                return Ok(false);
            }
            let number = self.next;
            self.next += 1;
            let raster = &self.rasters[number];
            let reaches = raster
                .reach
                .is_none_or(|reach| domain.clip(reach).is_some_and(|reach| reach.meets(&within)));
            if !reaches {
                continue;
            }
            drawn += 1;
            // A kept coverage, or one made for this problem alone (see `MAX_KEPT_COVERAGE`).
            let made;
            let stroke_coverage = match &raster.coverage {
                Some(kept) => kept.as_ref(),
                None => {
                    made = coverage_mask(&raster.region, &self.viewport)?;
                    made.as_ref()
                }
            };
            if let Some(stroke_coverage) = stroke_coverage {
                if let Some(edges) = &mut self.edges {
                    edges.add_stroke(number as u32, stroke_coverage, in_box);
                }
                for (index, c) in stroke_coverage.covered(width).filter(|&(i, _)| in_box(i)) {
                    let total = &mut self.coverage[index];
                    // Painting order: this stroke covers the curves drawn before it, so their
                    // pixels whose centre it covers (coverage at least one half) are freed.
                    if c >= 128 {
                        let (x, y) = domain.pixel(index, width);
                        self.constraints.set_free(x, y);
                    }
                    // The union of independent coverages: 1 − Π(1 − c).
                    let c = f32::from(c) / 255.0;
                    *total = 1.0 - (1.0 - *total) * (1.0 - c);
                }
            }
            let points: Vec<(f64, f64)> = raster
                .outline
                .iter()
                .map(|&(x, y)| (x + offset.0, y + offset.1))
                .collect();
            self.constraints.draw_polyline_within(
                &points,
                &raster.left,
                &raster.right,
                true,
                within,
            );
        }
        Ok(true)
    }

    /// The problem drawn, and with `keep` a copy of it for the next build to start from.
    fn finish(self, keep: bool) -> Result<(DiffusionProblem, Option<LastProblem>), RenderError> {
        let last = if keep {
            Some(LastProblem {
                shape: self.shape,
                constraints: self.constraints.try_clone()?,
                coverage: {
                    let mut copy =
                        try_with_capacity(self.coverage.len(), "the kept coverage raster")?;
                    copy.extend_from_slice(&self.coverage);
                    copy
                },
                edges: self.edges.clone(),
                rasters: self.rasters,
            })
        } else {
            None
        };
        let problem = DiffusionProblem {
            viewport: self.viewport,
            domain: self.domain,
            constraints: self.constraints,
            coverage: self.coverage,
            background: self.background,
            extent: self.shape.2,
            edges: self.edges,
        };
        Ok((problem, last))
    }
}

impl StrokeRaster {
    fn new(stroke: &Stroke, geometry: &GeometryOptions, viewport: &Viewport) -> StrokeRaster {
        let geometry = StrokeGeometry::new(stroke, geometry);
        let scale = viewport.scale;
        let vertices = &geometry.outline.vertices;
        StrokeRaster {
            outline: vertices
                .iter()
                .map(|v| (v.position.x * scale, v.position.y * scale))
                .collect(),
            right: vertices
                .iter()
                .map(|v| Some(v.inner.map(|c| c as f32)))
                .collect(),
            left: vertices
                .iter()
                .map(|v| v.outer.map(|o| o.map(|c| c as f32)))
                .collect(),
            region: region_polygons(&geometry),
            coverage: None,
            reach: None,
        }
    }
}

/// The coverage masks a [`DiffusionSession`] keeps between problems, in bytes per picture
/// pixel at most: beyond it (strokes many times the picture's size in all) the remaining
/// strokes' coverage is made again for each problem, so the memory kept stays a small multiple
/// of the picture's.
const MAX_KEPT_COVERAGE: usize = 32;

/// The [`StrokeRaster`]s of the problem a session built last, by stroke id, each with the
/// stroke it was made from: a stroke equal to its record is not rasterised again, so an edit of
/// one stroke of many rebuilds that stroke's geometry and coverage alone.
#[derive(Default)]
struct StrokeRasters {
    /// The picture size and the tolerance they were made at.
    made_for: Option<(Viewport, f64)>,
    by_id: HashMap<String, (Stroke, Arc<StrokeRaster>)>,
    /// The problem built last (about 21 bytes a pixel for RGB, 30 with canvas diffusion).
    last: Option<LastProblem>,
}

/// A pass of [`StrokeRasters`] over a scene's drawn strokes, in drawing order, a few strokes at
/// a time ([`StrokeRasters::rasterise`]).
struct RasterPass {
    /// The drawn strokes' indices in the scene, in drawing order.
    order: Vec<usize>,
    /// The next of `order` to rasterise.
    next: usize,
    /// The rasters of the strokes passed, by id (the kept ones once the pass ends).
    made: HashMap<String, (Stroke, Arc<StrokeRaster>)>,
    /// The same, in drawing order.
    rasters: Vec<Arc<StrokeRaster>>,
    /// The bytes of the coverage masks kept so far.
    kept_bytes: usize,
}

impl StrokeRasters {
    /// A pass over `scene`'s drawn strokes; the rasters kept are forgotten when made for
    /// another picture size or tolerance.
    fn begin(&mut self, scene: &Scene, setting: &Setting) -> RasterPass {
        let made_for = Some((setting.viewport, setting.tolerance));
        if self.made_for != made_for {
            self.by_id.clear();
            self.last = None;
            self.made_for = made_for;
        }
        RasterPass {
            order: drawn_indices(scene),
            next: 0,
            made: HashMap::new(),
            rasters: Vec::new(),
            kept_bytes: 0,
        }
    }

    /// Takes the pass `strokes` rasters further (of the strokes that changed: an unchanged one
    /// takes its kept raster, which does not count); true once every drawn stroke has its
    /// raster. `scene` is the pass's.
    fn rasterise(
        &mut self,
        pass: &mut RasterPass,
        scene: &Scene,
        setting: &Setting,
        strokes: usize,
    ) -> Result<bool, RenderError> {
        let viewport = &setting.viewport;
        let budget = MAX_KEPT_COVERAGE * viewport.width as usize * viewport.height as usize;
        let mut made = 0;
        while let Some(&index) = pass.order.get(pass.next) {
            let stroke = &scene.strokes[index];
            let raster = match self.by_id.remove(&stroke.id) {
                Some((was, raster)) if was == *stroke => raster,
                _ => {
                    if made == strokes {
                        return Ok(false);
                    }
                    made += 1;
                    let mut raster = StrokeRaster::new(stroke, &setting.geometry, viewport);
                    let coverage = coverage_mask(&raster.region, viewport)?;
                    let bytes = coverage.as_ref().map_or(0, Coverage::byte_len);
                    if pass.kept_bytes + bytes <= budget {
                        raster.reach = Some(reach_of(&raster.outline, coverage.as_ref()));
                        raster.coverage = Some(coverage);
                    }
                    Arc::new(raster)
                }
            };
            if let Some(Some(coverage)) = &raster.coverage {
                pass.kept_bytes += coverage.byte_len();
            }
            pass.made
                .insert(stroke.id.clone(), (stroke.clone(), Arc::clone(&raster)));
            pass.rasters.push(raster);
            pass.next += 1;
        }
        Ok(true)
    }

    /// The rasters of a whole pass, in drawing order; they are the ones kept from now on (the
    /// strokes no longer in the scene are forgotten).
    fn end(&mut self, pass: RasterPass) -> Vec<Arc<StrokeRaster>> {
        self.by_id = pass.made;
        pass.rasters
    }

    /// Gives up a pass, keeping what it made (and what it had not reached yet).
    fn abandon(&mut self, pass: RasterPass) {
        self.by_id.extend(pass.made);
    }
}

/// Whether any colour the constraints would carry has alpha below 255.
fn has_translucent_color(scene: &Scene) -> bool {
    scene.strokes.iter().flat_map(|s| &s.points).any(|p| {
        p.color
            .iter()
            .chain(p.outer.iter().flatten())
            .any(|c| c.a < 255)
    })
}

/// Keeps a [`Resolver`] (the solver, its buffers and its last solution) between renders, so
/// that an editor re-rendering after each edit solves again only the regions the edit touches.
/// A render from the command line, solved once, is [`render_once`].
#[derive(Default)]
pub struct DiffusionSession {
    resolver: Option<Resolver>,
    /// The strokes of the last problem built, rasterised ([`DiffusionSession::problem`]).
    rasters: StrokeRasters,
    /// A problem being built in steps ([`DiffusionSession::problem_in_steps`]).
    building: Option<Building>,
}

/// A problem a [`DiffusionSession`] is building in steps, with the scene and options it is for.
struct Building {
    scene: Scene,
    options: RenderOptions,
    setting: Setting,
    stage: BuildStage,
}

enum BuildStage {
    Rasterising(RasterPass),
    Drawing(Box<Drawing>),
}

/// Where a step of a [`Building`] left it.
enum Progress {
    Built(DiffusionProblem),
    Going(Building),
}

impl DiffusionSession {
    pub fn new() -> DiffusionSession {
        DiffusionSession::default()
    }

    /// The diffusion problem of `scene` ([`DiffusionProblem::new`]), rasterising again only the
    /// strokes that changed since the last problem this session built: the others' outlines,
    /// colours and coverage are kept (the coverage up to [`MAX_KEPT_COVERAGE`] bytes a
    /// picture pixel).
    pub fn problem(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<DiffusionProblem, RenderError> {
        self.problem_within(scene, options, |_| Ok(()))
    }

    /// [`DiffusionSession::problem`], the domain first admitted by `admit` (see
    /// [`DiffusionProblem::new_within`]).
    ///
    /// A build of the same scene and options begun in steps
    /// ([`DiffusionSession::problem_in_steps`]) is taken to its end (its domain admitted then,
    /// if it was already past that point); any other is given up.
    pub fn problem_within(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
        admit: impl FnOnce(DomainSize) -> Result<(), String>,
    ) -> Result<DiffusionProblem, RenderError> {
        match self.building.take() {
            Some(building) if building.scene == *scene && building.options == *options => {
                let mut admit = Some(admit);
                let mut building = building;
                loop {
                    match self.advance(building, usize::MAX, &mut admit)? {
                        Progress::Built(problem) => return Ok(problem),
                        Progress::Going(going) => building = going,
                    }
                }
            }
            other => {
                if let Some(building) = other {
                    self.abandon(building);
                }
                DiffusionProblem::build(scene, options, admit, Some(&mut self.rasters))
            }
        }
    }

    /// [`DiffusionSession::problem`] in steps, so that a caller with other work (the editor's
    /// worker, answering requests between them) can build a large problem a little at a time:
    /// each call rasterises or draws at most `strokes` strokes (at least one; the strokes
    /// unchanged since the last problem cost almost nothing and do not count) and gives the
    /// problem once it is built. A call for another scene or options than the build under way
    /// gives that one up and begins again; the problem is, to the bit, the one
    /// [`DiffusionSession::problem`] builds.
    pub fn problem_in_steps(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
        strokes: usize,
    ) -> Result<Option<DiffusionProblem>, RenderError> {
        let building = match self.building.take() {
            Some(building) if building.scene == *scene && building.options == *options => building,
            other => {
                if let Some(building) = other {
                    self.abandon(building);
                }
                let setting = Setting::new(scene, options)?;
                Building {
                    stage: BuildStage::Rasterising(self.rasters.begin(scene, &setting)),
                    scene: scene.clone(),
                    options: *options,
                    setting,
                }
            }
        };
        let mut admit_all = None::<fn(DomainSize) -> Result<(), String>>;
        match self.advance(building, strokes.max(1), &mut admit_all)? {
            Progress::Built(problem) => Ok(Some(problem)),
            Progress::Going(building) => {
                self.building = Some(building);
                Ok(None)
            }
        }
    }

    /// `building` taken `strokes` strokes further, through at most one stage's end; `admit`
    /// (when given) is asked for its domain before it draws again. A failure gives it up.
    fn advance(
        &mut self,
        building: Building,
        strokes: usize,
        admit: &mut Option<impl FnOnce(DomainSize) -> Result<(), String>>,
    ) -> Result<Progress, RenderError> {
        let Building {
            scene,
            options,
            setting,
            stage,
        } = building;
        let mut drawing = match stage {
            BuildStage::Rasterising(mut pass) => {
                match self.rasters.rasterise(&mut pass, &scene, &setting, strokes) {
                    Ok(true) => {}
                    Ok(false) => {
                        return Ok(Progress::Going(Building {
                            scene,
                            options,
                            setting,
                            stage: BuildStage::Rasterising(pass),
                        }))
                    }
                    Err(e) => {
                        self.rasters.abandon(pass);
                        return Err(e);
                    }
                }
                let rasters = self.rasters.end(pass);
                let admit = admit.take();
                Box::new(Drawing::begin(
                    &setting,
                    rasters,
                    |size| admit.map_or(Ok(()), |admit| admit(size)),
                    &mut self.rasters.last,
                )?)
            }
            BuildStage::Drawing(drawing) => {
                if let Some(admit) = admit.take() {
                    admit(DomainSize {
                        width: drawing.domain.width,
                        height: drawing.domain.height,
                        channels: setting.channels,
                    })
                    .map_err(RenderError::Memory)?;
                }
                drawing
            }
        };
        if !drawing.draw(strokes)? {
            return Ok(Progress::Going(Building {
                scene,
                options,
                setting,
                stage: BuildStage::Drawing(drawing),
            }));
        }
        let (problem, last) = drawing.finish(true)?;
        self.rasters.last = last;
        Ok(Progress::Built(problem))
    }

    /// Gives up a build in steps, keeping the rasters it made.
    fn abandon(&mut self, building: Building) {
        if let BuildStage::Rasterising(pass) = building.stage {
            self.rasters.abandon(pass);
        }
    }

    /// Forgets the previous solution (the next solve starts cold).
    pub fn reset(&mut self) {
        if let Some(resolver) = &mut self.resolver {
            resolver.forget();
        }
    }

    /// Solves `problem`, from the previous solution when it has the same size and channels.
    /// `None` when no pixel is fixed (nothing to diffuse).
    pub fn solve(
        &mut self,
        problem: &DiffusionProblem,
        options: &RenderOptions,
    ) -> Result<Option<Solution>, RenderError> {
        let constraints = &problem.constraints;
        if constraints.fixed_count() == 0 {
            self.reset();
            return Ok(None);
        }
        let grid = constraints.grid();
        let resolver = match &mut self.resolver {
            Some(resolver) if resolver.grid() == grid => resolver,
            slot => slot.insert(Resolver::new(grid.width(), grid.height(), grid.channels())?),
        };
        Ok(Some(resolver.resolve(constraints, &options.solve)?))
    }

    /// Puts channel `channel` of another session's solve of the same problem (`plane`: one
    /// value a pixel of the solved domain, row by row) into the solution this session starts
    /// its next solve from, which its own solve left out ([`xbsc_diffuse::SolveOptions::channels`]),
    /// with whether that solve converged (see [`Resolver::adopt_channel`]).
    pub fn adopt_channel(
        &mut self,
        channel: usize,
        plane: &[f32],
        converged: bool,
    ) -> Result<(), RenderError> {
        match &mut self.resolver {
            Some(resolver) => Ok(resolver.adopt_channel(channel, plane, converged)?),
            None => Err(RenderError::from(xbsc_diffuse::DiffuseError::Options(
                "no solve to adopt a channel into: solve the problem first".into(),
            ))),
        }
    }

    /// One frame of a sequence in `mode`: a diffuse frame through this session (its solve
    /// starts from the previous frame's), any other mode as [`crate::render_rgba`] renders it.
    /// `xbsc animate`, the editor's export and Python's `xbsc.animate` render their frames so.
    pub fn render_frame(
        &mut self,
        scene: &Scene,
        mode: crate::RenderMode,
        options: &RenderOptions,
    ) -> Result<Image, RenderError> {
        self.render_frame_within(scene, mode, options, |_| Ok(()))
    }

    /// [`DiffusionSession::render_frame`], a diffuse frame's domain first admitted by `admit`
    /// (see [`DiffusionProblem::new_within`]).
    pub fn render_frame_within(
        &mut self,
        scene: &Scene,
        mode: crate::RenderMode,
        options: &RenderOptions,
        admit: impl FnOnce(DomainSize) -> Result<(), String>,
    ) -> Result<Image, RenderError> {
        match mode {
            crate::RenderMode::Diffuse => self
                .render_within(scene, options, admit)
                .map(|(image, _)| image),
            _ => crate::render_rgba(scene, mode, options),
        }
    }

    /// The whole diffuse render: problem, solve from the previous solution, picture.
    pub fn render(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<(Image, DiffusionReport), RenderError> {
        self.render_within(scene, options, |_| Ok(()))
    }

    /// [`DiffusionSession::render`], the domain first admitted by `admit`.
    pub fn render_within(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
        admit: impl FnOnce(DomainSize) -> Result<(), String>,
    ) -> Result<(Image, DiffusionReport), RenderError> {
        let problem = self.problem_within(scene, options, admit)?;
        let solution = self.solve(&problem, options)?;
        problem.finish(solution)
    }
}

/// The whole diffuse render, solved once from a cold start: nothing is kept for a next solve,
/// which saves the copies a [`DiffusionSession`] keeps.
pub fn render_once(
    scene: &Scene,
    options: &RenderOptions,
) -> Result<(Image, DiffusionReport), RenderError> {
    render_once_within(scene, options, |_| Ok(()))
}

/// [`render_once`], the domain first admitted by `admit` (see
/// [`DiffusionProblem::new_within`]).
pub fn render_once_within(
    scene: &Scene,
    options: &RenderOptions,
    admit: impl FnOnce(DomainSize) -> Result<(), String>,
) -> Result<(Image, DiffusionReport), RenderError> {
    let problem = DiffusionProblem::new_within(scene, options, admit)?;
    let solution = problem.solve(options)?;
    problem.finish(solution)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The composition's blend for every pixel, with no shortcut: what
    /// [`DiffusionProblem::compose`] must give to the bit.
    fn composed_slowly(problem: &DiffusionProblem, solution: &Solution) -> Vec<u8> {
        let (domain, viewport) = (problem.domain, problem.viewport);
        let (width, channels) = (viewport.width as usize, solution.channels);
        // The picture's part of the domain.
        let picture: Vec<f32> = (0..viewport.height as usize)
            .flat_map(|y| {
                let start = ((y + domain.top as usize) * domain.width as usize
                    + domain.left as usize)
                    * channels;
                solution.values[start..start + width * channels].to_vec()
            })
            .collect();
        let background = premultiply(problem.background);
        let mut pixels = Vec::new();
        for index in 0..problem.coverage.len() {
            let cover = match problem.extent {
                DiffusionExtent::Canvas => 1.0,
                DiffusionExtent::Strokes => problem.coverage[index],
            };
            let pixel = if cover > 0.0 {
                let rgba = match &problem.edges {
                    Some(edges) => edges.blend(&picture, channels, index),
                    None => pixel_rgba(&picture, channels, index),
                };
                over(background, rgba.map(|v| v.clamp(0.0, 1.0)), cover)
            } else {
                background
            };
            pixels.extend_from_slice(&straight_rgba8(pixel));
        }
        pixels
    }

    #[test]
    fn the_composition_is_the_blend_of_every_pixel_to_the_bit() {
        // The apple (strokes' extent: covered, partly covered and bare pixels), the eye (canvas
        // diffusion: edges), the apple on a translucent background, and with a translucent
        // colour (four channels), at a small scale.
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let read = |name: &str| {
            let text = std::fs::read_to_string(root.join(format!("{name}.json"))).unwrap();
            Scene::from_json_str(&text).unwrap()
        };
        let mut on_glass = read("apple");
        on_glass.canvas.background.a = 90;
        let mut translucent = read("apple");
        translucent.strokes[1].points[0].color[0].a = 128;
        for (name, scene) in [
            ("apple", read("apple")),
            ("eye", read("eye")),
            ("apple on glass", on_glass),
            ("translucent apple", translucent),
        ] {
            let options = RenderOptions::DEFAULT.with_scale(0.3);
            let problem = DiffusionProblem::new(&scene, &options).unwrap();
            let solution = problem.solve(&options).unwrap().unwrap();
            let fast = problem.compose(Some(&solution)).unwrap();
            let slow = composed_slowly(&problem, &solution);
            let differing = fast
                .pixels()
                .iter()
                .zip(&slow)
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(fast.pixels().len(), slow.len(), "{name}");
            assert_eq!(differing, 0, "{name}: {differing} bytes differ");
        }
    }
}
