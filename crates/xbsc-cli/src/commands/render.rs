//! `xbsc render SCENE -o OUT.png`: a scene (JSON) or an SVG written by `xbsc export`, to a PNG.

use super::files::{read_text, write_atomically};
use super::CliError;
use std::path::{Path, PathBuf};
use std::time::Instant;
use xbsc_render::{
    DiffusionProblem, DiffusionSession, Image, OutputSize, RenderError, RenderMode, RenderOptions,
};

#[derive(clap::Args)]
pub struct Args {
    /// The scene: a `.json` scene file or an `.svg` written by `xbsc export`.
    pub scene: PathBuf,
    /// The PNG to write.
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
}

/// What a render produced, with what `--stats` and `--constraints` report.
struct Output {
    image: Image,
    constraints: Option<Image>,
    fixed_pixels: Option<usize>,
    solver_ms: Option<f64>,
    iterations: Option<usize>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let mode: RenderMode = args
        .mode
        .parse()
        .map_err(|e: RenderError| CliError::new(format!("xbsc render: {e}")))?;
    if args.constraints.is_some() && mode != RenderMode::Diffuse {
        return Err(CliError::new(
            "xbsc render: --constraints needs --mode diffuse",
        ));
    }
    let options = RenderOptions::DEFAULT.with_size(output_size(args.scale, args.width));
    let scene = read_scene(&args.scene)?;
    let fail =
        |e: RenderError| CliError::new(format!("xbsc render: {}: {e}", args.scene.display()));
    let output = render(&scene, mode, &options).map_err(fail)?;

    write_atomically(&args.output, &output.image.encode_png().map_err(fail)?)?;
    if let (Some(path), Some(constraints)) = (&args.constraints, &output.constraints) {
        write_atomically(path, &constraints.encode_png().map_err(fail)?)?;
    }
    if args.stats {
        let stats = serde_json::json!({
            "width": output.image.width(),
            "height": output.image.height(),
            "mode": mode.name(),
            "fixed_pixels": output.fixed_pixels,
            "solver_ms": output.solver_ms,
            "iterations": output.iterations,
        });
        println!("{stats}");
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
) -> Result<Output, RenderError> {
    if mode != RenderMode::Diffuse {
        let image = xbsc_render::render_rgba(scene, mode, options)?;
        return Ok(Output {
            image,
            constraints: None,
            fixed_pixels: None,
            solver_ms: None,
            iterations: None,
        });
    }
    // The stages separately, to time the solve alone.
    let problem = DiffusionProblem::new(scene, options)?;
    let started = Instant::now();
    let solution = DiffusionSession::new().solve(&problem, options)?;
    let solver_ms = started.elapsed().as_secs_f64() * 1000.0;
    Ok(Output {
        image: problem.compose(solution.as_ref())?,
        constraints: Some(problem.constraint_image()?),
        fixed_pixels: Some(problem.constraints().fixed_count()),
        solver_ms: Some(solver_ms),
        iterations: Some(solution.map_or(0, |s| s.stats.iterations)),
    })
}

/// A scene from a JSON scene file, or from the metadata of an SVG written by `xbsc export`.
pub fn read_scene(path: &Path) -> Result<xbsc::Scene, CliError> {
    let text = read_text(path)?;
    let is_svg = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if is_svg {
        xbsc_render::scene_from_svg(&text)
            .map_err(|e| CliError::new(format!("xbsc render: {}: {e}", path.display())))
    } else {
        xbsc::Scene::from_json_str(&text)
            .map_err(|e| CliError::new(format!("xbsc render: {}:\n{e}", path.display())))
    }
}
