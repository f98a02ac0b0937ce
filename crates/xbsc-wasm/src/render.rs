//! Pictures for the editor: the flat view, the live diffused view (a warm-started session
//! advanced a few solver iterations per animation frame), and PNG and SVG export.

use wasm_bindgen::prelude::*;
use wasm_bindgen::Clamped;
use xbsc::Scene;
use xbsc_render::flat::PixelWindow;
use xbsc_render::{DiffusionProblem, Image, RenderMode, RenderOptions};

use crate::parse;

pub(crate) fn render_error(e: xbsc_render::RenderError) -> JsError {
    JsError::new(&e.to_string())
}

fn mode(name: &str) -> Result<RenderMode, JsError> {
    name.parse::<RenderMode>().map_err(render_error)
}

fn picture(scene_json: &str, mode_name: &str, scale: f64) -> Result<Image, JsError> {
    let scene = parse(scene_json)?;
    let options = RenderOptions::DEFAULT.with_scale(scale);
    xbsc_render::render_rgba(&scene, mode(mode_name)?, &options).map_err(render_error)
}

/// The scene rendered in `mode` (`"outline"`, `"flat"` or `"diffuse"`) at `scale` output
/// pixels per canvas pixel: RGBA8, straight alpha, row-major from the top-left,
/// `round(width × scale) × round(height × scale) × 4` bytes.
#[wasm_bindgen]
pub fn render(scene_json: &str, mode: &str, scale: f64) -> Result<Clamped<Vec<u8>>, JsError> {
    Ok(Clamped(picture(scene_json, mode, scale)?.into_pixels()))
}

/// The pixels `width × height` at `(x, y)` of the scene's flat picture at `scale` output pixels
/// per canvas pixel, to the bit (the editor re-renders the part an edit touched): RGBA8,
/// straight alpha, row-major.
#[wasm_bindgen(js_name = renderFlatWindow)]
pub fn render_flat_window(
    scene_json: &str,
    scale: f64,
    x: u32,
    y: u32,
    width: u32,
    height: u32,
) -> Result<Clamped<Vec<u8>>, JsError> {
    let scene = parse(scene_json)?;
    let options = RenderOptions::DEFAULT.with_scale(scale);
    options.check().map_err(render_error)?;
    let viewport =
        xbsc_render::Viewport::new(scene.canvas.width, scene.canvas.height, options.size)
            .map_err(render_error)?;
    let window = pixel_window(x, y, width, height);
    let image = xbsc_render::flat::render_flat_window(&scene, &viewport, &options, window)
        .map_err(render_error)?;
    Ok(Clamped(image.into_pixels()))
}

/// The scene rendered in `mode` at one pixel per canvas pixel, as PNG file bytes (what the
/// CLI's `render` writes).
#[wasm_bindgen(js_name = exportPng)]
pub fn export_png(scene_json: &str, mode: &str) -> Result<Vec<u8>, JsError> {
    picture(scene_json, mode, 1.0)?
        .encode_png()
        .map_err(render_error)
}

/// The scene as an SVG document (the CLI's `export` output: filled outlines, the scene JSON in
/// its metadata so the file opens again).
#[wasm_bindgen(js_name = exportSvg)]
pub fn export_svg(scene_json: &str) -> Result<String, JsError> {
    let scene = parse(scene_json)?;
    xbsc_render::export_svg(&scene, &RenderOptions::DEFAULT).map_err(render_error)
}

/// The live diffused view: the scene's diffusion problem and a solver session that keeps its
/// last solution, so each edit starts from the previous picture. Free it when the view closes.
#[wasm_bindgen]
pub struct DiffusionSession {
    session: xbsc_render::DiffusionSession,
    scene: Scene,
    options: RenderOptions,
    /// Built on the first step after a change: the constraints of the current scene.
    problem: Option<DiffusionProblem>,
    /// The last step's solution (`None` inside: nothing was fixed), `None` before the first.
    solution: Option<Option<xbsc_render::Solution>>,
    /// Its picture, composed on the first [`DiffusionSession::pixels`] after the step.
    image: Option<Image>,
    converged: bool,
    /// The channels its steps solve (bits, as `SolveOptions::channels`): all, or a share of
    /// them when another session solves the rest ([`DiffusionSession::adopt`]).
    channels: u8,
}

#[wasm_bindgen]
impl DiffusionSession {
    /// A session for `scene_json` at `scale` output pixels per canvas pixel (the editor
    /// previews at a lower scale while the user drags: the cost is about proportional to the
    /// pixel count). Nothing is solved until [`DiffusionSession::step`].
    #[wasm_bindgen(constructor)]
    pub fn new(scene_json: &str, scale: f64) -> Result<DiffusionSession, JsError> {
        let scene = parse(scene_json)?;
        let options = RenderOptions::DEFAULT.with_scale(scale);
        // Check the size and scale now, so that a bad one fails here rather than mid-view.
        xbsc_render::Viewport::new(scene.canvas.width, scene.canvas.height, options.size)
            .map_err(render_error)?;
        Ok(DiffusionSession {
            session: xbsc_render::DiffusionSession::new(),
            scene,
            options,
            problem: None,
            solution: None,
            image: None,
            converged: false,
            channels: RenderOptions::DEFAULT.solve.channels,
        })
    }

    /// Solve only the channels `channels` (bit `c` for channel `c`; those beyond the
    /// problem's 3 or 4 do not count) from the next step on: another session of the same
    /// scene solves the rest, and each adopts the other's ([`DiffusionSession::channel`],
    /// [`DiffusionSession::adopt`]). What the two hold after that is, to the bit, what one
    /// session solving every channel holds, and so are their next steps.
    #[wasm_bindgen(js_name = solveChannels)]
    pub fn solve_channels(&mut self, channels: u8) {
        self.channels = channels;
    }

    /// The channel count of the last step's problem (3, or 4 when a colour is translucent;
    /// 0 before the first step or when nothing was fixed).
    #[wasm_bindgen(js_name = channelCount)]
    pub fn channel_count(&self) -> u32 {
        match &self.solution {
            Some(Some(solution)) => solution.channels as u32,
            _ => 0,
        }
    }

    /// Channel `channel` of the last step's solution: one value a pixel of the solved domain
    /// (the picture, grown where strokes reach beyond it), row by row.
    pub fn channel(&self, channel: u32) -> Result<Vec<f32>, JsError> {
        let solution = self.solved(channel)?;
        Ok(solution
            .values
            .iter()
            .skip(channel as usize)
            .step_by(solution.channels)
            .copied()
            .collect())
    }

    /// Put another session's [`DiffusionSession::channel`] of the same step (a channel this
    /// one's [`DiffusionSession::solve_channels`] leaves out) into the solution, with whether
    /// that step converged: the picture and the next step use it.
    pub fn adopt(&mut self, channel: u32, plane: &[f32], converged: bool) -> Result<(), JsError> {
        let channels = self.solved(channel)?.channels;
        self.session
            .adopt_channel(channel as usize, plane, converged)
            .map_err(render_error)?;
        if let Some(Some(solution)) = &mut self.solution {
            for (cell, &value) in solution.values.chunks_exact_mut(channels).zip(plane) {
                cell[channel as usize] = value;
            }
        }
        self.converged &= converged;
        self.image = None;
        Ok(())
    }

    /// Replace the scene. The next step solves its problem warm-started from the current
    /// solution (a new canvas size starts cold). The scene it has already (a switch back to
    /// the view, or a solve made ahead of one) keeps its problem, solution and picture.
    pub fn update(&mut self, scene_json: &str) -> Result<(), JsError> {
        let scene = parse(scene_json)?;
        if scene == self.scene {
            return Ok(());
        }
        self.scene = scene;
        self.problem = None;
        self.converged = false;
        Ok(())
    }

    /// Build the current scene's problem (the strokes' rasters and constraints) now, which the
    /// next [`DiffusionSession::step`] would do first: the editor builds the full resolution's
    /// while a drag's previews leave its worker idle, so that the solve after the release
    /// starts at once. Nothing when it is built already.
    pub fn build(&mut self) -> Result<(), JsError> {
        if self.problem.is_none() {
            // Only the strokes changed since the last problem are rasterised again.
            self.problem = Some(
                self.session
                    .problem(&self.scene, &self.options)
                    .map_err(render_error)?,
            );
        }
        Ok(())
    }

    /// Build a part of the current scene's problem: at most `strokes` strokes (at least one)
    /// rasterised or drawn, those unchanged since the last problem not counting (see
    /// `xbsc_render::DiffusionSession::problem_in_steps`); true once it is built. The editor's
    /// worker builds a problem ahead of a switch so, answering requests between the parts; a
    /// later [`DiffusionSession::build`] or [`DiffusionSession::step`] goes on from where the
    /// parts left it.
    #[wasm_bindgen(js_name = buildSome)]
    pub fn build_some(&mut self, strokes: u32) -> Result<bool, JsError> {
        if self.problem.is_none() {
            self.problem = self
                .session
                .problem_in_steps(&self.scene, &self.options, strokes as usize)
                .map_err(render_error)?;
        }
        Ok(self.problem.is_some())
    }

    /// Run at most `max_iterations` iterations of the solver (at least one; each a
    /// conjugate-gradient step preconditioned by one multigrid W-cycle); true once the solver
    /// has reached its tolerance for the current scene. The picture is composed by the next
    /// [`DiffusionSession::pixels`].
    pub fn step(&mut self, max_iterations: u32) -> Result<bool, JsError> {
        if self.converged && self.solution.is_some() {
            return Ok(true);
        }
        let options = self.options;
        self.build()?;
        let Some(problem) = self.problem.as_ref() else {
            return Err(JsError::new("the diffusion problem could not be built"));
        };
        let step_options = options.with_solve(
            options
                .solve
                .with_max_iterations(max_iterations.max(1) as usize)
                .with_channels(self.channels),
        );
        let solution = self
            .session
            .solve(problem, &step_options)
            .map_err(render_error)?;
        self.converged = solution.as_ref().is_none_or(|s| s.stats.converged);
        self.solution = Some(solution);
        self.image = None;
        Ok(self.converged)
    }

    /// The picture of the last step, RGBA8 `width × height × 4` (the background alone before
    /// the first step).
    pub fn pixels(&mut self) -> Result<Clamped<Vec<u8>>, JsError> {
        if self.image.is_none() {
            if let (Some(problem), Some(solution)) = (&self.problem, &self.solution) {
                self.image = Some(problem.compose(solution.as_ref()).map_err(render_error)?);
            }
        }
        match &self.image {
            Some(image) => Ok(Clamped(image.pixels().to_vec())),
            None => {
                let (w, h) = (self.width(), self.height());
                let c = self.scene.canvas.background;
                let image = Image::filled(w, h, [c.r, c.g, c.b, c.a]).map_err(render_error)?;
                Ok(Clamped(image.into_pixels()))
            }
        }
    }

    /// Output width in pixels (the canvas width times the scale, rounded as the renderer does).
    pub fn width(&self) -> u32 {
        self.viewport().map_or(0, |v| v.width)
    }

    pub fn height(&self) -> u32 {
        self.viewport().map_or(0, |v| v.height)
    }
}

impl DiffusionSession {
    /// The last step's solution, when it has channel `channel`.
    fn solved(&self, channel: u32) -> Result<&xbsc_render::Solution, JsError> {
        match &self.solution {
            Some(Some(solution)) if (channel as usize) < solution.channels => Ok(solution),
            Some(Some(solution)) => Err(JsError::new(&format!(
                "channel {channel} is not one of the solution's {}",
                solution.channels
            ))),
            _ => Err(JsError::new("no solution to take a channel of: step first")),
        }
    }

    fn viewport(&self) -> Option<xbsc_render::Viewport> {
        xbsc_render::Viewport::new(
            self.scene.canvas.width,
            self.scene.canvas.height,
            self.options.size,
        )
        .ok()
    }
}

/// The scene an SVG written by Export (`xbsc export`) carries in its metadata, validated like a
/// scene file and returned as the core writes it: the same code `xbsc render` reads SVG with.
#[wasm_bindgen(js_name = sceneFromSvg)]
pub fn scene_from_svg(svg: &str) -> Result<String, JsError> {
    Ok(xbsc_render::scene_from_svg(svg)
        .map_err(render_error)?
        .to_json_compact())
}

/// The flat picture while a few strokes change again and again (the editor's drag of a
/// point): the strokes below and above them are kept tile by tile
/// ([`xbsc_render::flat_edit`]), so that each new version costs the changed strokes only.
/// Free it when the edit is over.
#[wasm_bindgen]
pub struct FlatEdit {
    edit: xbsc_render::flat_edit::FlatEdit,
    last: PixelWindow,
}

#[wasm_bindgen]
impl FlatEdit {
    /// A session for the strokes of `scene_json` (those that reach the window: the others are
    /// taken to lay nothing there) over the output pixels `width × height` at `(x, y)`, at
    /// `scale` output pixels per canvas pixel; the strokes named `changed` will change.
    #[wasm_bindgen(constructor)]
    pub fn new(
        scene_json: &str,
        changed: Vec<String>,
        scale: f64,
        x: u32,
        y: u32,
        width: u32,
        height: u32,
    ) -> Result<FlatEdit, JsError> {
        let window = pixel_window(x, y, width, height);
        let options = RenderOptions::DEFAULT.with_scale(scale);
        let edit =
            xbsc_render::flat_edit::FlatEdit::new(parse(scene_json)?, &changed, &options, window)
                .map_err(render_error)?;
        Ok(FlatEdit { edit, last: window })
    }

    /// Put the new versions of changed strokes in place (`changed_json`: a scene holding them,
    /// each with its parent) and return the picture of the whole tiles that meet the pixels
    /// `width × height` at `(x, y)`, which must lie in the session's window: RGBA8, straight
    /// alpha; where it lies and its size are `x`, `y`, `width` and `height` after the call.
    pub fn render(
        &mut self,
        changed_json: &str,
        x: u32,
        y: u32,
        width: u32,
        height: u32,
    ) -> Result<Clamped<Vec<u8>>, JsError> {
        let changed = parse(changed_json)?;
        let (out, image) = self
            .edit
            .render(changed.strokes, pixel_window(x, y, width, height))
            .map_err(render_error)?;
        self.last = out;
        Ok(Clamped(image.into_pixels()))
    }

    /// The left column of the last picture (the session's window before the first).
    #[wasm_bindgen(getter)]
    pub fn x(&self) -> u32 {
        self.last.x as u32
    }

    #[wasm_bindgen(getter)]
    pub fn y(&self) -> u32 {
        self.last.y as u32
    }

    #[wasm_bindgen(getter)]
    pub fn width(&self) -> u32 {
        self.last.width as u32
    }

    #[wasm_bindgen(getter)]
    pub fn height(&self) -> u32 {
        self.last.height as u32
    }
}

fn pixel_window(x: u32, y: u32, width: u32, height: u32) -> PixelWindow {
    PixelWindow {
        x: x as usize,
        y: y as usize,
        width: width as usize,
        height: height as usize,
    }
}
