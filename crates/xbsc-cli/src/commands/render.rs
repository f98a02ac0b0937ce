//! `xbsc render SCENE -o OUT.png`: a scene (JSON), an SVG written by `xbsc export`, or a
//! diffusion-curve XML file (Orzan et al.), to a PNG.

use super::files::{self, Format};
use super::memory::{self, MemoryArgs, SelfCrossings};
use super::output::{self, Outputs};
use super::threads::ThreadArgs;
use super::CliError;
use std::path::{Path, PathBuf};
use std::time::Instant;
use xbsc_render::{
    orzan, DiffusionProblem, DomainSize, Image, OutputSize, RenderError, RenderMode, RenderOptions,
    Viewport,
};

#[derive(clap::Args)]
pub struct Args {
    /// The scene: a `.json` scene file, an `.svg` written by `xbsc export`, or a diffusion-curve
    /// `.xml` file (Orzan et al. 2008; diffuse mode only).
    pub scene: PathBuf,
    /// The PNG to write (`-` for stdout).
    #[arg(short, long)]
    pub output: PathBuf,
    /// outline (construction view), flat (filled strokes) or diffuse (diffused colours).
    #[arg(long, default_value = "diffuse")]
    pub mode: String,
    /// Output pixels per canvas pixel [default: 1].
    #[arg(long, conflicts_with = "width")]
    pub scale: Option<f64>,
    /// The output width in pixels; the height keeps the canvas's aspect ratio.
    #[arg(long)]
    pub width: Option<u32>,
    /// Print one JSON line: width, height, mode, fixed pixels, solver milliseconds, iterations.
    #[arg(long)]
    pub stats: bool,
    /// Also write the constraint image the diffuse render solved (alpha 255 = fixed), the
    /// format `xbsc diffuse` reads.
    #[arg(long, value_name = "C.png")]
    pub constraints: Option<PathBuf>,
    #[command(flatten)]
    pub memory: MemoryArgs,
    #[command(flatten)]
    pub threads: ThreadArgs,
    /// The most iterations the diffusion solver may take; a solve that stops there unconverged
    /// is reported on stderr (and in `--stats`).
    #[arg(long, value_name = "N", default_value_t = xbsc_diffuse::SolveOptions::DEFAULT.max_iterations)]
    pub max_iterations: usize,
}

/// What a render produced, with what `--stats` and `--constraints` report.
struct Output {
    image: Image,
    constraints: Option<Image>,
    fixed_pixels: Option<usize>,
    solver_ms: Option<f64>,
    iterations: Option<usize>,
    /// What the solver reached, for the warning and `--stats`.
    solve: Option<xbsc_diffuse::SolveStats>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let threads = args.threads.clone();
    threads
        .run(|| render_file(args))
        .map_err(|e| e.prefixed("xbsc render: "))
}

fn render_file(args: Args) -> Result<(), CliError> {
    let mode: RenderMode = args
        .mode
        .parse()
        .map_err(|e: RenderError| CliError::new(e.to_string()))?;
    if args.constraints.is_some() && mode != RenderMode::Diffuse {
        return Err(CliError::new("--constraints needs --mode diffuse"));
    }
    let mut targets = vec![("-o", args.output.as_path())];
    if let Some(path) = &args.constraints {
        targets.push(("--constraints", path.as_path()));
    }
    let outputs = Outputs::check(&[&args.scene], &targets)?;
    outputs.check_stdout_free(args.stats, "--stats")?;
    if args.max_iterations == 0 {
        return Err(CliError::new("--max-iterations must be at least 1"));
    }
    let options = RenderOptions::DEFAULT
        .with_size(output_size(args.scale, args.width))
        .with_solve(
            RenderOptions::DEFAULT
                .solve
                .with_max_iterations(args.max_iterations),
        );
    let fail = |e: RenderError| CliError::new(format!("{}: {e}", args.scene.display()));
    let (text, format) = files::read_text(&args.scene, "render", READS)?;
    let output = if is_diffusion_curves(&args.scene, format) {
        if mode != RenderMode::Diffuse {
            return Err(CliError::new(format!(
                "{}: a diffusion-curve file renders only in diffuse mode",
                args.scene.display()
            )));
        }
        let curves = orzan::parse(&text).map_err(|e| fail(e.into()))?;
        // Checks the size before anything is allocated.
        let viewport =
            Viewport::new(curves.image_width, curves.image_height, options.size).map_err(fail)?;
        check_memory(&args.memory, &viewport, mode, None)?;
        render_diffusion_curves(&curves, &viewport, &options, args.constraints.is_some())
            .map_err(fail)?
    } else {
        let scene = scene_from_text(&args.scene, &text, format, "render", READS)?;
        let viewport =
            Viewport::new(scene.canvas.width, scene.canvas.height, options.size).map_err(fail)?;
        let union = painted_crossings(&scene, mode);
        check_memory(&args.memory, &viewport, mode, union.as_ref())?;
        render(&scene, mode, &options, &args.memory, union.as_ref()).map_err(fail)?
    };

    let image = output.image.encode_png().map_err(fail)?;
    let constraints = match (&args.constraints, &output.constraints) {
        (Some(_), Some(constraints)) => Some(constraints.encode_png().map_err(fail)?),
        _ => None,
    };
    outputs.write_all(&[Some(&image), constraints.as_deref()])?;
    if let Some(stats) = output.solve.filter(|stats| !stats.converged) {
        output::print_error_line(&format!(
            "xbsc render: warning: the diffusion solver stopped after {} iterations at relative residual {:.2e}, above the tolerance {:.1e}: the colours may be off",
            stats.iterations, stats.residual, options.solve.tolerance
        ));
    }
    if args.stats {
        let stats = serde_json::json!({
            "width": output.image.width(),
            "height": output.image.height(),
            "mode": mode.name(),
            "fixed_pixels": output.fixed_pixels,
            "solver_ms": output.solver_ms,
            "iterations": output.iterations,
            "residual": output.solve.map(|s| s.residual),
            "converged": output.solve.map(|s| s.converged),
        });
        output::print_line(&stats.to_string())?;
    }
    Ok(())
}

/// `--scale` or `--width`; clap makes them exclusive.
pub fn output_size(scale: Option<f64>, width: Option<u32>) -> OutputSize {
    match (scale, width) {
        (_, Some(width)) => OutputSize::Width(width),
        (Some(scale), None) => OutputSize::Scale(scale),
        (None, None) => OutputSize::Scale(1.0),
    }
}

fn render(
    scene: &xbsc::Scene,
    mode: RenderMode,
    options: &RenderOptions,
    memory: &MemoryArgs,
    union: Option<&SelfCrossings>,
) -> Result<Output, RenderError> {
    if mode != RenderMode::Diffuse {
        let image = xbsc_render::render_rgba(scene, mode, options)?;
        return Ok(Output {
            image,
            constraints: None,
            fixed_pixels: None,
            solver_ms: None,
            iterations: None,
            solve: None,
        });
    }
    // The stages separately, to time the solve alone. The domain solved is known once the
    // geometry is, before the solver's memory is taken.
    let viewport = Viewport::new(scene.canvas.width, scene.canvas.height, options.size)?;
    let problem =
        DiffusionProblem::new_within(scene, options, admit_domain(memory, &viewport, union))?;
    let started = Instant::now();
    let solution = problem.solve(options)?;
    let solver_ms = started.elapsed().as_secs_f64() * 1000.0;
    Ok(Output {
        image: problem.compose(solution.as_ref())?,
        constraints: Some(problem.constraint_image()?),
        fixed_pixels: Some(problem.constraints().fixed_count()),
        solver_ms: Some(solver_ms),
        iterations: Some(solution.as_ref().map_or(0, |s| s.stats.iterations)),
        solve: solution.map(|s| s.stats),
    })
}

/// Refuses a render of `viewport` in `mode` that would need more memory than allowed, its
/// painted regions' unions costing `union` more ([`painted_crossings`]). A diffuse render is
/// counted as if its solve covered the picture alone, in RGB: what it needs at the least,
/// checked before anything is read further; [`admit_domain`] checks the domain solved once
/// the geometry gives it.
pub fn check_memory(
    memory: &MemoryArgs,
    viewport: &Viewport,
    mode: RenderMode,
    union: Option<&SelfCrossings>,
) -> Result<(), CliError> {
    let what = format!(
        "a {}x{} {} render",
        viewport.width,
        viewport.height,
        mode.name()
    );
    let pixels = u64::from(viewport.width) * u64::from(viewport.height);
    match mode {
        RenderMode::Diffuse => memory.check_diffuse(
            &what,
            pixels,
            pixels,
            3,
            rayon::current_num_threads(),
            union,
        ),
        _ => memory.check(&what, pixels, memory::FLAT_BYTES_PER_PIXEL, union),
    }
}

/// The most self-crossing of the strokes whose painted region a render in `mode` computes:
/// the strokes drawn, in flat and diffuse mode (the outline view draws no region).
pub fn painted_crossings(scene: &xbsc::Scene, mode: RenderMode) -> Option<SelfCrossings<'_>> {
    match mode {
        RenderMode::Outline => None,
        _ => SelfCrossings::worst(scene.strokes.iter().filter(|s| !s.hidden)),
    }
}

/// The admission of a diffuse render's solved domain, once the geometry gives it (the picture
/// grown to cover the outlines; see `DiffusionProblem::new_within`): refused, with the figure,
/// when the picture's buffers, the domain's solve and `union` need more than allowed. `render`,
/// `export` and each frame of `animate` go through it.
pub fn admit_domain<'a>(
    memory: &'a MemoryArgs,
    viewport: &'a Viewport,
    union: Option<&'a SelfCrossings<'a>>,
) -> impl Fn(DomainSize) -> Result<(), String> + 'a {
    move |domain| {
        let what = format!(
            "a {}x{} diffuse render, solved on a {}x{} domain",
            viewport.width, viewport.height, domain.width, domain.height
        );
        let picture = u64::from(viewport.width) * u64::from(viewport.height);
        let pixels = u64::from(domain.width) * u64::from(domain.height);
        let threads = rayon::current_num_threads();
        memory
            .check_diffuse(&what, picture, pixels, domain.channels, threads, union)
            .map_err(|e| e.to_string())
    }
}

/// A diffusion-curve XML file (Orzan et al.), diffused with the same solver.
fn render_diffusion_curves(
    curves: &orzan::DiffusionCurves,
    viewport: &Viewport,
    options: &RenderOptions,
    with_constraints: bool,
) -> Result<Output, RenderError> {
    let started = Instant::now();
    let (image, stats) = curves.render(viewport.width, &options.solve)?;
    let solver_ms = started.elapsed().as_secs_f64() * 1000.0;
    let constraints = if with_constraints {
        let constraints = curves.constraints(viewport.width)?;
        Some(Image::from_rgba(
            constraints.width(),
            constraints.height(),
            constraints.to_rgba8(),
        )?)
    } else {
        None
    };
    Ok(Output {
        image,
        constraints,
        fixed_pixels: Some(stats.fixed_pixels),
        solver_ms: Some(solver_ms),
        iterations: Some(stats.iterations),
        solve: Some(stats),
    })
}

/// What `render` reads.
const READS: &str =
    "scene files (JSON), SVGs written by xbsc export and diffusion-curve files (XML)";

fn has_extension(path: &Path, extension: &str) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(extension))
}

/// A diffusion-curve file by its content, or by its name when the content says nothing clear.
fn is_diffusion_curves(path: &Path, format: Format) -> bool {
    match format {
        Format::DiffusionCurves => true,
        Format::Xml | Format::Unknown => has_extension(path, "xml"),
        _ => false,
    }
}

/// A scene from a JSON scene file, or from the metadata of an SVG written by `xbsc export`;
/// the format is told by the content, or by the name when the content says nothing clear.
pub fn read_scene(path: &Path, subcommand: &str, reads: &str) -> Result<xbsc::Scene, CliError> {
    let (text, format) = files::read_text(path, subcommand, reads)?;
    if format == Format::DiffusionCurves {
        return Err(files::wrong_format(path, subcommand, reads, format));
    }
    scene_from_text(path, &text, format, subcommand, reads)
}

fn scene_from_text(
    path: &Path,
    text: &str,
    format: Format,
    subcommand: &str,
    reads: &str,
) -> Result<xbsc::Scene, CliError> {
    let svg = match format {
        Format::Svg => true,
        Format::Xml if has_extension(path, "svg") => true,
        Format::Unknown => has_extension(path, "svg"),
        Format::Json => false,
        Format::Xml | Format::Png | Format::DiffusionCurves => {
            return Err(files::wrong_format(path, subcommand, reads, format));
        }
    };
    if svg {
        xbsc_render::scene_from_svg(text)
            .map_err(|e| CliError::new(format!("{}: {e}", path.display())))
    } else {
        files::parse_scene(path, text)
    }
}
