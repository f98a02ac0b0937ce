//! `xbsc fit SAMPLES.json -o OUT.json`: fit pen, touch or mouse samples into one stroke.

use super::output::{self, Outputs};
use super::{files, CliError};
use std::path::{Path, PathBuf};
use std::time::Instant;
use xbsc::fit::{fit_stroke, read_samples, FitError, FitOptions, PressureMode};
use xbsc::{Canvas, Color, Scene, StrokeGeometry};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PressureArg {
    /// The samples' pressure (a sample without one counts as 0.5).
    Pen,
    /// Simulated from speed: faster is thinner.
    Speed,
    /// A constant width, the largest of --width.
    None,
}

#[derive(clap::Args)]
pub struct Args {
    /// The samples: {"samples": [{"x", "y", "pressure", "tiltX", "tiltY", "time"}, ...]}, only
    /// x and y required.
    pub samples: PathBuf,
    /// Where to write the scene with the new stroke (written atomically).
    #[arg(short, long, value_name = "OUT.json")]
    pub output: PathBuf,
    /// Append the stroke to this scene (default: a new scene, its canvas just large enough).
    #[arg(long, value_name = "IN.json")]
    pub scene: Option<PathBuf>,
    /// The largest distance from a sample to the skeleton, and of a radius from its target.
    #[arg(long, value_name = "PX", default_value_t = FitOptions::DEFAULT.tolerance, allow_hyphen_values = true)]
    pub tolerance: f64,
    /// The B-spline degree, 1 to 5.
    #[arg(long, value_name = "N", default_value_t = FitOptions::DEFAULT.degree)]
    pub degree: usize,
    /// The full width (both radii) at pressure 0 and at pressure 1, in pixels.
    #[arg(
        long,
        value_name = "MIN:MAX",
        default_value = "1:8",
        allow_hyphen_values = true
    )]
    pub width: String,
    /// G in width = MIN + (MAX - MIN) * pressure^G.
    #[arg(long, value_name = "G", default_value_t = FitOptions::DEFAULT.gamma, allow_hyphen_values = true)]
    pub gamma: f64,
    /// Where the pressure comes from (default: pen if every sample has a pressure, else speed).
    #[arg(long, value_enum)]
    pub pressure: Option<PressureArg>,
    /// The taper length at each end, in pixels (default: 0 with pen, 20 otherwise).
    #[arg(long, value_name = "PX", allow_hyphen_values = true)]
    pub taper: Option<f64>,
    /// The inner colours of side 1 and side 2 ("#rrggbb" or "#rrggbbaa"); one colour for both.
    #[arg(long, value_name = "C1,C2", default_value = "#000000,#000000")]
    pub color: String,
    /// The new stroke's id (default: "freehand", or "freehand-2", ... if taken).
    #[arg(long, value_name = "ID")]
    pub id: Option<String>,
    /// Print one JSON line: samples, control_points, max_error_px, rms_error_px, ms.
    #[arg(long)]
    pub stats: bool,
}

/// The margin around the stroke of a new scene's canvas, in pixels.
const CANVAS_MARGIN: f64 = 1.0;

/// What `xbsc fit` reads as samples.
const SAMPLES_JSON: &str = "pen samples (JSON, {\"samples\": [...]})";

pub fn run(args: Args) -> Result<(), CliError> {
    let mut inputs = vec![args.samples.as_path()];
    inputs.extend(args.scene.as_deref());
    let outputs = Outputs::check(&inputs, &[("-o", &args.output)])?;
    outputs.check_stdout_free(args.stats, "--stats")?;
    let (text, format) = files::read_text(&args.samples, "fit", SAMPLES_JSON)?;
    if !matches!(format, files::Format::Json | files::Format::Unknown) {
        return Err(files::wrong_format(
            &args.samples,
            "fit",
            SAMPLES_JSON,
            format,
        ));
    }
    let samples = read_samples(&text)
        .map_err(|errors| CliError::new(errors.in_file(&args.samples.display().to_string())))?;
    let options = FitOptions {
        tolerance: args.tolerance,
        degree: args.degree,
        width: parse_width(&args.width)?,
        gamma: args.gamma,
        pressure: match args.pressure {
            Some(PressureArg::Pen) => PressureMode::Pen,
            Some(PressureArg::Speed) => PressureMode::Speed,
            Some(PressureArg::None) => PressureMode::Constant,
            None => PressureMode::for_samples(&samples),
        },
        taper: args.taper,
        colors: parse_colors(&args.color)?,
        ..FitOptions::DEFAULT
    };
    let scene = args
        .scene
        .as_deref()
        .map(|path| files::read_scene_json(path, "fit"))
        .transpose()?;
    let id = stroke_id(args.id.as_deref(), scene.as_ref(), args.scene.as_deref())?;

    let start = Instant::now();
    let fit = fit_stroke(&samples, &options).map_err(|error| fit_error(&args.samples, error))?;
    let ms = start.elapsed().as_secs_f64() * 1e3;
    let mut stroke = fit.stroke;
    stroke.id = id;
    if !fit.stats.tolerance_met {
        output::print_error_line(&format!(
            "xbsc fit: warning: the tolerance {} px was not met: a sample is {:.3} px from the skeleton and a radius {:.3} px from its target with {} control points",
            options.tolerance, fit.stats.max_error_px, fit.stats.max_radius_error_px, fit.stats.control_points
        ));
    }

    let scene = match scene {
        Some(mut scene) => {
            scene.strokes.push(stroke);
            scene
        }
        None => new_scene(stroke)?,
    };
    // The stroke was checked by the fitter; the whole scene is checked again before writing.
    scene
        .validate()
        .map_err(|errors| CliError::new(format!("xbsc fit: internal error: {errors}")))?;
    outputs.write_all(&[Some(scene.to_json_string().as_bytes())])?;
    if args.stats {
        let line = serde_json::json!({
            "samples": fit.stats.samples,
            "control_points": fit.stats.control_points,
            "max_error_px": fit.stats.max_error_px,
            "rms_error_px": fit.stats.rms_error_px,
            "ms": ms,
        });
        output::print_line(&line.to_string())?;
    } else if !outputs.any_stdout() {
        // With the scene on stdout, the summary would corrupt it.
        output::print_line(&format!(
            "{}: {} samples fitted with {} control points{}",
            args.output.display(),
            fit.stats.samples,
            fit.stats.control_points,
            if fit.stats.dot { " (a dot)" } else { "" }
        ))?;
    }
    Ok(())
}

fn fit_error(samples_path: &Path, error: FitError) -> CliError {
    match error {
        FitError::Samples(errors) => {
            CliError::new(errors.in_file(&samples_path.display().to_string()))
        }
        FitError::Option { option, message } => CliError::new(format!("--{option}: {message}")),
        other => CliError::new(format!("xbsc fit: {other}")),
    }
}

fn parse_width(text: &str) -> Result<[f64; 2], CliError> {
    let bad = || {
        CliError::new(format!(
            "--width takes MIN:MAX in pixels (finite numbers), got \"{text}\""
        ))
    };
    let (min, max) = text.split_once(':').ok_or_else(bad)?;
    let min: f64 = min.trim().parse().map_err(|_| bad())?;
    let max: f64 = max.trim().parse().map_err(|_| bad())?;
    Ok([min, max])
}

fn parse_colors(text: &str) -> Result<[Color; 2], CliError> {
    let color = |part: &str| {
        Color::from_hex(part.trim()).ok_or_else(|| {
            CliError::new(format!(
                "--color takes C1,C2 or C, each \"#rrggbb\" or \"#rrggbbaa\", got \"{text}\""
            ))
        })
    };
    let parts: Vec<&str> = text.split(',').collect();
    match parts.as_slice() {
        [one] => Ok([color(one)?; 2]),
        [c1, c2] => Ok([color(c1)?, color(c2)?]),
        _ => Err(CliError::new(format!(
            "--color takes C1,C2 or C, got {} colours in \"{text}\"",
            parts.len()
        ))),
    }
}

/// The id asked for (refused when the scene has it), or the first free of "freehand",
/// "freehand-2", ...
fn stroke_id(
    asked: Option<&str>,
    scene: Option<&Scene>,
    scene_path: Option<&Path>,
) -> Result<String, CliError> {
    let taken = |id: &str| scene.is_some_and(|s| s.stroke(id).is_some());
    match asked {
        Some("") => Err(CliError::new("--id must not be empty")),
        Some(id) if taken(id) => Err(CliError::new(format!(
            "--id: {} already has a stroke with id \"{id}\"",
            scene_path
                .map(|p| p.display().to_string())
                .unwrap_or_default()
        ))),
        Some(id) => Ok(id.to_owned()),
        None => {
            let base = xbsc::fit::DEFAULT_ID;
            let id = std::iter::once(base.to_owned())
                .chain((2..).map(|k| format!("{base}-{k}")))
                .find(|id| !taken(id))
                .unwrap_or_else(|| base.to_owned());
            Ok(id)
        }
    }
}

/// A scene holding `stroke` alone, its canvas reaching just past the stroke's outline (from
/// the origin: coordinates are not moved), white.
fn new_scene(stroke: xbsc::Stroke) -> Result<Scene, CliError> {
    let geometry = StrokeGeometry::new(&stroke, &xbsc::GeometryOptions::DEFAULT);
    let (right, bottom) = geometry
        .outline
        .points()
        .fold((0.0f64, 0.0f64), |(x, y), p| (x.max(p.x), y.max(p.y)));
    let limit = xbsc::scene::MAX_CANVAS_SIZE;
    let size = |edge: f64| (edge + CANVAS_MARGIN).ceil().clamp(1.0, limit);
    if right + CANVAS_MARGIN > limit || bottom + CANVAS_MARGIN > limit {
        output::print_error_line(&format!(
            "xbsc fit: warning: the stroke reaches ({right:.0}, {bottom:.0}), beyond the largest canvas ({limit} x {limit}); the canvas stops there (give --scene for another canvas)"
        ));
    }
    Ok(Scene {
        canvas: Canvas {
            width: size(right),
            height: size(bottom),
            background: Color::WHITE,
            diffusion: Default::default(),
        },
        strokes: vec![stroke],
        animation: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_and_colours_parse() {
        assert_eq!(parse_width("2:12.5").unwrap(), [2.0, 12.5]);
        assert!(parse_width("2").is_err());
        assert!(parse_width("a:3").is_err());
        let red = Color::rgb(255, 0, 0);
        assert_eq!(parse_colors("#ff0000").unwrap(), [red; 2]);
        assert_eq!(
            parse_colors("#ff0000, #000000").unwrap(),
            [red, Color::BLACK]
        );
        assert!(parse_colors("red").is_err());
        assert!(parse_colors("#ff0000,#ff0000,#ff0000").is_err());
    }
}
