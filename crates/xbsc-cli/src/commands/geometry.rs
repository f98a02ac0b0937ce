//! `xbsc geometry SCENE [--samples N] [--tolerance T]`: a scene's geometry as JSON on stdout.
//!
//! ```text
//! {"strokes":[{"id":..,"degree":..,"knots":[..],
//!   "samples":[{"t":..,"skeleton":[x,y],"left":[x,y],"right":[x,y]},..],
//!   "outline":[[x,y],..],"area":{"mesh":A,"region":B}},..]}
//! ```
//!
//! `samples`: N parameters spaced evenly over the whole knot domain, both ends included;
//! `left` is side 1's envelope point, `right` side 2's (in the stroke's outline mode).
//! `outline`: the closed outline polyline within the tolerance, interior on the right when
//! walked in order (see `xbsc::Outline`). `area.mesh`: the paper's triangle-sum area;
//! `area.region`: the painted area, every covered point counted once. Canvas pixels throughout.

use super::memory::{self, MemoryArgs, SelfCrossings};
use super::{files, output, CliError};
use std::path::PathBuf;
use xbsc::geometry::{DEFAULT_SAMPLES, MAX_SAMPLES};
use xbsc::tessellation::MIN_TOLERANCE;
use xbsc::{GeometryOptions, Stroke, StrokeGeometry};

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (JSON, format version 1).
    pub scene: PathBuf,
    /// How many samples per stroke, spaced evenly in the parameter, first and last included.
    #[arg(long, default_value_t = DEFAULT_SAMPLES, value_name = "N")]
    pub samples: usize,
    /// The largest distance, in canvas pixels, between the outline polyline and the exact curve.
    #[arg(long, default_value_t = GeometryOptions::DEFAULT.tolerance, value_name = "PX")]
    pub tolerance: f64,
    #[command(flatten)]
    pub memory: MemoryArgs,
}

pub fn run(args: Args) -> Result<(), CliError> {
    if !(2..=MAX_SAMPLES).contains(&args.samples) {
        return Err(CliError::new(format!(
            "xbsc geometry: --samples must be from 2 to {MAX_SAMPLES} (the first and last are always included), got {}",
            args.samples
        )));
    }
    if !(args.tolerance.is_finite() && args.tolerance >= MIN_TOLERANCE) {
        return Err(CliError::new(format!(
            "xbsc geometry: --tolerance must be a number of pixels of at least {MIN_TOLERANCE}, got {}",
            args.tolerance
        )));
    }
    let scene = files::read_scene_json(&args.scene, "geometry")?;
    // Each stroke's painted area is a union, whose memory grows with the self-crossings: the
    // estimate `deform` and `render` make, before the work.
    let points: u64 = scene.strokes.iter().map(|s| s.points.len() as u64).sum();
    args.memory
        .check_with_union(
            "the geometry",
            memory::scene_estimate(points),
            format!(
                "{points} control points at {} bytes each",
                memory::DEFORM_BYTES_PER_POINT
            ),
            SelfCrossings::worst(&scene.strokes).as_ref(),
            "list fewer strokes",
        )
        .map_err(|e| e.prefixed("xbsc geometry: "))?;
    let options = GeometryOptions::tolerance(args.tolerance);
    let mut out = String::from("{\"strokes\":[");
    for (i, stroke) in scene.strokes.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        write_stroke(
            stroke,
            &StrokeGeometry::new(stroke, &options),
            args.samples,
            &mut out,
        );
    }
    out.push_str("]}\n");
    output::write_stdout(out.as_bytes()).map_err(|e| e.prefixed("xbsc geometry: "))
}

fn write_stroke(stroke: &Stroke, geometry: &StrokeGeometry, samples: usize, out: &mut String) {
    let skeleton = &geometry.skeleton;
    out.push_str("{\"id\":");
    push_string(&stroke.id, out);
    out.push_str(&format!(",\"degree\":{},\"knots\":[", skeleton.degree()));
    push_list(skeleton.knots().iter(), out, |&knot, out| {
        push_number(knot, out)
    });
    out.push_str("],\"samples\":[");
    push_list(geometry.samples(samples), out, |sample, out| {
        out.push_str("{\"t\":");
        push_number(sample.t, out);
        out.push_str(",\"skeleton\":");
        push_point(sample.skeleton, out);
        out.push_str(",\"left\":");
        push_point(sample.left, out);
        out.push_str(",\"right\":");
        push_point(sample.right, out);
        out.push('}');
    });
    out.push_str("],\"outline\":[");
    push_list(geometry.outline.points(), out, |point, out| {
        push_point(point, out)
    });
    out.push_str("],\"area\":{\"mesh\":");
    push_number(geometry.mesh_area(), out);
    out.push_str(",\"region\":");
    push_number(geometry.painted_area(), out);
    out.push_str("}}");
}

fn push_list<T>(
    items: impl Iterator<Item = T>,
    out: &mut String,
    mut write: impl FnMut(T, &mut String),
) {
    for (i, item) in items.enumerate() {
        if i > 0 {
            out.push(',');
        }
        write(item, out);
    }
}

/// `[x, y]`; takes anything that converts to a pair, so that this crate needs no kurbo.
fn push_point(point: impl Into<(f64, f64)>, out: &mut String) {
    let (x, y) = point.into();
    out.push('[');
    push_number(x, out);
    out.push(',');
    push_number(y, out);
    out.push(']');
}

/// The shortest decimal that reads back to the same `f64`; `null` for a non-finite value
/// (JSON has none), which the geometry of a validated scene never gives.
fn push_number(value: f64, out: &mut String) {
    out.push_str(&serde_json::to_string(&value).unwrap_or_else(|_| "null".to_owned()));
}

fn push_string(value: &str, out: &mut String) {
    out.push_str(&serde_json::to_string(value).unwrap_or_else(|_| "\"\"".to_owned()));
}
