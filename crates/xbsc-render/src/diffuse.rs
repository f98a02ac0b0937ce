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
//! The stages are public so that a caller can time or cache them: [`DiffusionProblem::new`]
//! (geometry and constraints), [`DiffusionSession::solve`] (the solver, warm-started from the
//! previous solution), [`DiffusionProblem::compose`] (the picture).

use crate::compose::{coverage_mask, Composition};
use crate::layers::{geometry_options, region_polygons, stroke_layers};
use crate::{Image, RenderError, RenderOptions, Viewport};
use xbsc::{DiffusionExtent, Scene};
use xbsc_diffuse::{Constraints, Solution, SolveStats, Solver};

/// A scene's diffusion problem at one output size: the constraints and what to cut out.
pub struct DiffusionProblem {
    viewport: Viewport,
    constraints: Constraints,
    /// The union of the strokes' coverage, 0..=1 per pixel.
    coverage: Vec<f32>,
    background: xbsc::Color,
    extent: DiffusionExtent,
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
        options.check()?;
        let viewport = Viewport::new(scene.canvas.width, scene.canvas.height, options.size)?;
        let channels = if has_translucent_color(scene) { 4 } else { 3 };
        let mut constraints = Constraints::new(viewport.width, viewport.height, channels)
            .map_err(|e| RenderError::Diffusion(e.to_string()))?;
        let pixel_count = viewport.width as usize * viewport.height as usize;
        let mut coverage = vec![0.0f32; pixel_count];
        let scale = viewport.scale;
        let width = viewport.width as usize;
        for (_, geometry) in stroke_layers(scene, &geometry_options(&viewport, options.tolerance)) {
            if let Some(mask) = coverage_mask(&region_polygons(&geometry), &viewport) {
                for (index, (total, &c)) in coverage.iter_mut().zip(mask.data()).enumerate() {
                    if c == 0 {
                        continue;
                    }
                    // Painting order: this stroke covers the curves drawn before it, so their
                    // pixels whose centre it covers (coverage at least one half) are freed.
                    if c >= 128 {
                        constraints.set_free((index % width) as u32, (index / width) as u32);
                    }
                    // The union of independent coverages: 1 − Π(1 − c).
                    let c = f32::from(c) / 255.0;
                    *total = 1.0 - (1.0 - *total) * (1.0 - c);
                }
            }
            let vertices = &geometry.outline.vertices;
            let points: Vec<(f64, f64)> = vertices
                .iter()
                .map(|v| (v.position.x * scale, v.position.y * scale))
                .collect();
            let right: Vec<Option<[f32; 4]>> = vertices
                .iter()
                .map(|v| Some(v.inner.map(|c| c as f32)))
                .collect();
            let left: Vec<Option<[f32; 4]>> = vertices
                .iter()
                .map(|v| v.outer.map(|o| o.map(|c| c as f32)))
                .collect();
            constraints.draw_polyline(&points, &left, &right, true);
        }
        Ok(DiffusionProblem {
            viewport,
            constraints,
            coverage,
            background: scene.canvas.background,
            extent: scene.canvas.diffusion,
        })
    }

    pub fn viewport(&self) -> &Viewport {
        &self.viewport
    }

    pub fn constraints(&self) -> &Constraints {
        &self.constraints
    }

    /// The constraint image (see [`DiffusionReport::constraints`]).
    pub fn constraint_image(&self) -> Result<Image, RenderError> {
        Image::from_rgba(
            self.viewport.width,
            self.viewport.height,
            self.constraints.to_rgba8(),
        )
    }

    /// The picture from a solution of this problem; `None` (nothing fixed) gives the
    /// background alone.
    pub fn compose(&self, solution: Option<&Solution>) -> Result<Image, RenderError> {
        let mut picture = Composition::new(&self.viewport, self.background);
        let Some(solution) = solution else {
            return picture.to_image();
        };
        let pixel_count = self.coverage.len();
        let channels = solution.channels;
        if solution.values.len() != pixel_count * channels {
            return Err(RenderError::Size(format!(
                "a {}x{} solution with {channels} channels does not fit this {}x{} problem",
                solution.width, solution.height, self.viewport.width, self.viewport.height
            )));
        }
        for (index, value) in solution.values.chunks_exact(channels).enumerate() {
            let alpha = if channels == 4 { value[3] } else { 1.0 };
            let rgba = [value[0], value[1], value[2], alpha].map(|v| v.clamp(0.0, 1.0));
            let cover = match self.extent {
                DiffusionExtent::Canvas => 1.0,
                DiffusionExtent::Strokes => self.coverage[index],
            };
            if cover > 0.0 {
                picture.blend_over(index, rgba, cover);
            }
        }
        picture.to_image()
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

/// Keeps the solver's buffers and the last solution between renders, so that an editor
/// re-rendering after each edit starts the solve from the previous picture (warm start).
#[derive(Default)]
pub struct DiffusionSession {
    solver: Option<Solver>,
    previous: Option<Vec<f32>>,
}

impl DiffusionSession {
    pub fn new() -> DiffusionSession {
        DiffusionSession::default()
    }

    /// Forgets the previous solution (the next solve starts cold).
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// Solves `problem`, warm-started from the previous solution when it has the same size and
    /// channels. `None` when no pixel is fixed (nothing to diffuse).
    pub fn solve(
        &mut self,
        problem: &DiffusionProblem,
        options: &RenderOptions,
    ) -> Result<Option<Solution>, RenderError> {
        let constraints = &problem.constraints;
        if constraints.fixed_count() == 0 {
            self.previous = None;
            return Ok(None);
        }
        let grid = (
            constraints.width(),
            constraints.height(),
            constraints.channels(),
        );
        let fits = |solver: &Solver| {
            let g = solver.grid();
            (g.width(), g.height(), g.channels()) == grid
        };
        let solver = match &mut self.solver {
            Some(solver) if fits(solver) => solver,
            slot => {
                self.previous = None;
                slot.insert(
                    Solver::new(grid.0, grid.1, grid.2)
                        .map_err(|e| RenderError::Diffusion(e.to_string()))?,
                )
            }
        };
        let solution = solver
            .solve(constraints, &options.solve, self.previous.as_deref())
            .map_err(|e| RenderError::Diffusion(e.to_string()))?;
        self.previous = Some(solution.values.clone());
        Ok(Some(solution))
    }

    /// The whole diffuse render: problem, warm-started solve, picture.
    pub fn render(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<(Image, DiffusionReport), RenderError> {
        let problem = DiffusionProblem::new(scene, options)?;
        let solution = self.solve(&problem, options)?;
        let image = problem.compose(solution.as_ref())?;
        let report = DiffusionReport {
            constraints: problem.constraint_image()?,
            fixed_pixels: problem.constraints.fixed_count(),
            stats: solution.map(|s| s.stats),
        };
        Ok((image, report))
    }
}
