//! `xbsc deform`: squash or stretch strokes, keeping each stroke's area; markings follow.

use super::memory::{self, MemoryArgs, SelfCrossings};
use super::output::{self, Outputs};
use super::{files, CliError};
use std::path::PathBuf;
use std::time::Instant;
use xbsc::deform::{
    AnnealOptions, AreaKind, AreaMeasure, Axis, DeformOptions, DeformPlan, ExactOptions, Method,
    SceneConstraints, Selection, Squash, SquashMode, StatValue, StrokeReport,
};
use xbsc::Side;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// One common factor on the free radii, to a relative area error of 1e-9.
    Exact,
    /// The paper's simulated annealing (--iterations, --rate, --seed).
    Anneal,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ModeArg {
    /// Squash by F along the axis and stretch by 1/F across it, radii transformed with the
    /// shape, then the area restored: what an animator expects on every axis.
    Classic,
    /// The paper's: only the skeleton's control points scale along the axis, then the area is
    /// restored (a skeleton perpendicular to the axis does not move).
    Skeleton,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum AreaArg {
    /// The painted region, caps included: what you see.
    Region,
    /// The paper's sum of mesh triangle areas.
    Mesh,
}

/// The options shared by `deform` and `animate`: which strokes, which area, which method, and
/// what stays put. Each is optional so that `animate` can tell a given option from a default
/// (they only build a squash cycle there); the defaults are in the help.
#[derive(clap::Args)]
pub struct SolveArgs {
    /// A stroke to deform, by id (repeat for several; they share one pivot).
    #[arg(long = "stroke", value_name = "ID", conflicts_with = "all")]
    pub strokes: Vec<String>,
    /// Deform every stroke that is not a marking; markings follow their parents.
    #[arg(long)]
    pub all: bool,
    /// The axis to squash or stretch along: x, y, or an angle in degrees from +x toward +y
    /// (clockwise on screen) [default: y].
    #[arg(long, value_name = "x|y|ANGLE_DEG", allow_hyphen_values = true)]
    pub axis: Option<String>,
    /// The point that stays put (default: the centre of the bounding box of the deformed
    /// strokes' control points).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub pivot: Option<String>,
    /// How the area is restored [default: exact].
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// Which area is kept [default: region].
    #[arg(long, value_enum)]
    pub area: Option<AreaArg>,
    /// Annealing iterations (with --method anneal; default 1000).
    #[arg(long, value_name = "N")]
    pub iterations: Option<usize>,
    /// The largest relative change of a radius per annealing iteration, 0 < R < 1 (with
    /// --method anneal; default 0.05).
    #[arg(long, value_name = "R", allow_hyphen_values = true)]
    pub rate: Option<f64>,
    /// The annealing seed: the same seed gives the same result (with --method anneal; default 1).
    #[arg(long, value_name = "K")]
    pub seed: Option<u64>,
    /// Keep radius SIDE (1 or 2) of control point INDEX (from 0) of stroke ID (repeatable).
    #[arg(long = "lock", value_name = "ID:INDEX:SIDE")]
    pub locks: Vec<String>,
    /// Keep control point INDEX (from 0) of stroke ID in place (repeatable).
    #[arg(long = "fix", value_name = "ID:INDEX")]
    pub fixes: Vec<String>,
    /// The flattening tolerance of the area, in pixels [default: 0.1].
    #[arg(long, value_name = "PX")]
    pub tolerance: Option<f64>,
}

#[derive(clap::Args)]
pub struct Args {
    /// The scene file.
    pub scene: PathBuf,
    /// Where to write the deformed scene (a normal scene file; `-` for stdout).
    #[arg(short, long, value_name = "OUT.json")]
    pub output: PathBuf,
    /// What the squash does to the shape before the area is restored.
    #[arg(long, value_enum, default_value_t = ModeArg::Classic)]
    pub mode: ModeArg,
    /// Squash by this factor along the axis, 0 < F <= 1.
    #[arg(
        long,
        value_name = "F",
        required_unless_present = "stretch",
        conflicts_with = "stretch",
        allow_hyphen_values = true
    )]
    pub squash: Option<f64>,
    /// Stretch by this factor along the axis, F >= 1.
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub stretch: Option<f64>,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub memory: MemoryArgs,
    /// Print one JSON line per deformed stroke: stroke, area_before, area_after,
    /// relative_error, iterations, ms.
    #[arg(long)]
    pub stats: bool,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let factor = squash_factor(args.squash, args.stretch)?;
    let outputs = Outputs::check(&[&args.scene], &[("-o", &args.output)])?;
    outputs.check_stdout_free(args.stats, "--stats")?;
    let scene = files::read_scene_json(&args.scene, "deform")?;
    let (plan, squash, options) = args.solve.prepare(&scene, factor, args.mode, "deform")?;
    args.solve.check_memory(&args.memory, &plan)?;
    let mut deformed = plan.scene().clone();
    for k in 0..plan.solved_ids().len() {
        let start = Instant::now();
        let report = plan
            .deform_stroke(&mut deformed, k, &squash, &options)
            .map_err(|e| deform_error("deform", e))?;
        let ms = start.elapsed().as_secs_f64() * 1e3;
        let tolerance = xbsc::deform::ExactOptions::DEFAULT.relative_tolerance;
        if let Some(warning) = report.shortfall(tolerance) {
            output::print_error_line(&format!("xbsc deform: warning: {warning}"));
        }
        if args.stats {
            output::print_line(&stats_line(&report, ms))?;
        }
    }
    plan.follow_markings(&mut deformed)
        .map_err(|e| deform_error("deform", e))?;
    outputs.write_all(&[Some(deformed.to_json_string().as_bytes())])?;
    // With the scene on stdout, the summary would corrupt it.
    if !args.stats && !outputs.any_stdout() {
        output::print_line(&format!(
            "{}: {} deformed, {} following",
            args.output.display(),
            plan.solved_ids().collect::<Vec<_>>().join(", "),
            plan.follower_ids().len()
        ))?;
    }
    Ok(())
}

fn squash_factor(squash: Option<f64>, stretch: Option<f64>) -> Result<f64, CliError> {
    match (squash, stretch) {
        (Some(f), None) if f.is_finite() && f > 0.0 && f <= 1.0 => Ok(f),
        (Some(f), None) => Err(CliError::new(format!(
            "--squash takes a factor with 0 < F <= 1 (use --stretch for factors above 1), got {f}"
        ))),
        (None, Some(f)) if f.is_finite() && f >= 1.0 => Ok(f),
        (None, Some(f)) => Err(CliError::new(format!(
            "--stretch takes a finite factor F >= 1 (use --squash for factors below 1), got {f}"
        ))),
        _ => Err(CliError::new("give one of --squash F or --stretch F")),
    }
}

/// A deformation error, named by the subcommand that met it (`deform` or `animate`).
pub fn deform_error(subcommand: &str, error: xbsc::deform::DeformError) -> CliError {
    CliError::new(format!("xbsc {subcommand}: {error}"))
}

fn stats_line(report: &StrokeReport, ms: f64) -> String {
    let mut line = serde_json::Map::new();
    for (name, value) in report.stats() {
        let value = match value {
            StatValue::Text(text) => text.into(),
            StatValue::Number(number) => number.into(),
            StatValue::Count(count) => count.into(),
        };
        line.insert(name.to_owned(), value);
    }
    line.insert("ms".to_owned(), ms.into());
    serde_json::Value::Object(line).to_string()
}

impl SolveArgs {
    /// The options given, as the command line spells them.
    pub fn given(&self) -> Vec<&'static str> {
        [
            (!self.strokes.is_empty(), "--stroke"),
            (self.all, "--all"),
            (self.axis.is_some(), "--axis"),
            (self.pivot.is_some(), "--pivot"),
            (self.method.is_some(), "--method"),
            (self.area.is_some(), "--area"),
            (self.iterations.is_some(), "--iterations"),
            (self.rate.is_some(), "--rate"),
            (self.seed.is_some(), "--seed"),
            (!self.locks.is_empty(), "--lock"),
            (!self.fixes.is_empty(), "--fix"),
            (self.tolerance.is_some(), "--tolerance"),
        ]
        .into_iter()
        .filter_map(|(given, flag)| given.then_some(flag))
        .collect()
    }

    /// The method: exact, or annealing with its settings; annealing's settings without
    /// `--method anneal` are an error.
    pub fn method(&self) -> Result<Method, CliError> {
        match self.method.unwrap_or(MethodArg::Exact) {
            MethodArg::Exact => {
                for (given, flag) in [
                    (self.iterations.is_some(), "--iterations"),
                    (self.rate.is_some(), "--rate"),
                    (self.seed.is_some(), "--seed"),
                ] {
                    if given {
                        return Err(CliError::new(format!(
                            "{flag} applies to --method anneal only"
                        )));
                    }
                }
                Ok(Method::Exact(ExactOptions::DEFAULT))
            }
            MethodArg::Anneal => {
                let defaults = AnnealOptions::DEFAULT;
                Ok(Method::Anneal(AnnealOptions {
                    iterations: self.iterations.unwrap_or(defaults.iterations),
                    rate: self.rate.unwrap_or(defaults.rate),
                    seed: self.seed.unwrap_or(defaults.seed),
                }))
            }
        }
    }

    pub fn area_kind(&self) -> AreaKind {
        match self.area.unwrap_or(AreaArg::Region) {
            AreaArg::Region => AreaKind::Painted,
            AreaArg::Mesh => AreaKind::Mesh,
        }
    }

    pub fn axis(&self) -> Result<Axis, CliError> {
        parse_axis(self.axis.as_deref().unwrap_or("y"))
    }

    pub fn pivot(&self) -> Result<Option<xbsc::deform::Point>, CliError> {
        self.pivot
            .as_deref()
            .map(|pivot| {
                parse_numbers::<2>(pivot, "--pivot", "X,Y").map(|[x, y]| kurbo_point(x, y))
            })
            .transpose()
    }

    /// The locks as (stroke, point, side) and the fixes as (stroke, point).
    #[allow(clippy::type_complexity)]
    pub fn constraints(&self) -> Result<(Vec<(&str, usize, Side)>, Vec<(&str, usize)>), CliError> {
        let locks = self
            .locks
            .iter()
            .map(|l| parse_lock(l))
            .collect::<Result<_, _>>()?;
        let fixes = self
            .fixes
            .iter()
            .map(|f| parse_fix(f))
            .collect::<Result<_, _>>()?;
        Ok((locks, fixes))
    }

    /// `--stroke ID ...` or `--all`, one of which is needed.
    pub fn selection(&self) -> Result<Selection, CliError> {
        if self.all {
            Ok(Selection::All)
        } else if self.strokes.is_empty() {
            Err(CliError::new(
                "give the strokes to deform: --stroke ID (repeatable) or --all",
            ))
        } else {
            Ok(Selection::Strokes(self.strokes.clone()))
        }
    }

    /// Checks the options against `scene` and prepares the plan for a squash by `factor`.
    pub fn prepare(
        &self,
        scene: &xbsc::Scene,
        factor: f64,
        mode: ModeArg,
        subcommand: &str,
    ) -> Result<(DeformPlan, Squash, DeformOptions), CliError> {
        let fail = |e| deform_error(subcommand, e);
        let selection = self.selection()?;
        let tolerance = self
            .tolerance
            .unwrap_or(xbsc::GeometryOptions::DEFAULT.tolerance);
        let options = DeformOptions {
            method: self.method()?,
            area: AreaMeasure::new(self.area_kind()).with_tolerance(tolerance),
        };
        options.check().map_err(fail)?;
        let mut squash = Squash::new(factor)
            .with_axis(self.axis()?)
            .with_mode(mode.squash_mode());
        if let Some(pivot) = self.pivot()? {
            squash = squash.with_pivot(pivot);
        }
        squash.check().map_err(fail)?;
        let mut constraints = SceneConstraints::default();
        let (locks, fixes) = self.constraints()?;
        for (id, index, side) in locks {
            constraints.lock_radius(id, index, side);
        }
        for (id, index) in fixes {
            constraints.fix_point(id, index);
        }
        let plan = DeformPlan::new(scene, &selection, &constraints).map_err(fail)?;
        Ok((plan, squash, options))
    }
}

impl SolveArgs {
    /// Refuses, before the work, a deformation of `plan` estimated to need more memory than
    /// allowed: see [`check_deform_memory`].
    pub fn check_memory(&self, memory: &MemoryArgs, plan: &DeformPlan) -> Result<(), CliError> {
        check_deform_memory(memory, plan.scene(), plan.solved_ids(), self.area_kind())
    }
}

/// Refuses, before the work, a deformation of the strokes `solved` of `scene` estimated to need
/// more memory than allowed ([`memory::scene_estimate`]): the scene's control points, and for
/// the painted area the union of the solved stroke whose control polygon crosses itself most
/// ([`SelfCrossings`], as `render` and `geometry` count it). `xbsc deform` and the deformation
/// tracks of `xbsc animate` both go through it.
pub fn check_deform_memory<'a>(
    memory: &MemoryArgs,
    scene: &'a xbsc::Scene,
    solved: impl IntoIterator<Item = &'a str>,
    area: AreaKind,
) -> Result<(), CliError> {
    let points: u64 = scene.strokes.iter().map(|s| s.points.len() as u64).sum();
    let union = match area {
        AreaKind::Painted => {
            let solved: std::collections::HashSet<&str> = solved.into_iter().collect();
            SelfCrossings::worst(
                scene
                    .strokes
                    .iter()
                    .filter(|s| solved.contains(s.id.as_str())),
            )
        }
        AreaKind::Mesh => None,
    };
    memory.check_with_union(
        "the deformation",
        memory::scene_estimate(points),
        format!(
            "{points} control points at {} bytes each",
            memory::DEFORM_BYTES_PER_POINT
        ),
        union.as_ref(),
        "deform fewer strokes (or keep the mesh area, --area mesh, which needs no union)",
    )
}

impl ModeArg {
    pub fn squash_mode(self) -> SquashMode {
        match self {
            ModeArg::Classic => SquashMode::Classic,
            ModeArg::Skeleton => SquashMode::Skeleton,
        }
    }
}

fn kurbo_point(x: f64, y: f64) -> xbsc::deform::Point {
    xbsc::deform::Point::new(x, y)
}

fn parse_axis(text: &str) -> Result<Axis, CliError> {
    match text.trim().to_ascii_lowercase().as_str() {
        "x" => Ok(Axis::X),
        "y" => Ok(Axis::Y),
        other => match other.parse::<f64>() {
            Ok(degrees) if degrees.is_finite() => Ok(Axis::Degrees(degrees)),
            _ => Err(CliError::new(format!(
                "--axis takes x, y or an angle in degrees, got \"{text}\""
            ))),
        },
    }
}

fn parse_numbers<const N: usize>(
    text: &str,
    flag: &str,
    shape: &str,
) -> Result<[f64; N], CliError> {
    let bad = || {
        CliError::new(format!(
            "{flag} takes {shape} (finite numbers), got \"{text}\""
        ))
    };
    let values: Vec<f64> = text
        .split(',')
        .map(|part| part.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    let values: [f64; N] = values.try_into().map_err(|_| bad())?;
    if values.iter().all(|v| v.is_finite()) {
        Ok(values)
    } else {
        Err(bad())
    }
}

/// `ID:INDEX:SIDE`, split from the right so that ids may hold colons.
fn parse_lock(text: &str) -> Result<(&str, usize, Side), CliError> {
    let bad = |why: &str| {
        CliError::new(format!(
            "--lock takes ID:INDEX:SIDE with SIDE 1 or 2, got \"{text}\": {why}"
        ))
    };
    let mut parts = text.rsplitn(3, ':');
    let (side, index, id) = match (parts.next(), parts.next(), parts.next()) {
        (Some(side), Some(index), Some(id)) if !id.is_empty() => (side, index, id),
        _ => return Err(bad("expected three parts")),
    };
    let index = index
        .trim()
        .parse::<usize>()
        .map_err(|_| bad("INDEX must be a whole number from 0"))?;
    let side = match side.trim() {
        "1" => Side::One,
        "2" => Side::Two,
        _ => return Err(bad("SIDE must be 1 or 2")),
    };
    Ok((id, index, side))
}

/// `ID:INDEX`, split from the right.
fn parse_fix(text: &str) -> Result<(&str, usize), CliError> {
    let bad = |why: &str| CliError::new(format!("--fix takes ID:INDEX, got \"{text}\": {why}"));
    let (id, index) = text
        .rsplit_once(':')
        .ok_or_else(|| bad("expected two parts"))?;
    if id.is_empty() {
        return Err(bad("the id is empty"));
    }
    let index = index
        .trim()
        .parse::<usize>()
        .map_err(|_| bad("INDEX must be a whole number from 0"))?;
    Ok((id, index))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locks_and_fixes_parse_from_the_right() {
        assert_eq!(parse_lock("vase:3:2").unwrap(), ("vase", 3, Side::Two));
        assert_eq!(parse_lock("a:b:0:1").unwrap(), ("a:b", 0, Side::One));
        assert!(parse_lock("vase:3:0").is_err());
        assert!(parse_lock("vase:x:1").is_err());
        assert!(parse_lock("3:1").is_err());
        assert_eq!(parse_fix("vase:7").unwrap(), ("vase", 7));
        assert!(parse_fix("vase").is_err());
        assert!(parse_fix(":1").is_err());
    }

    #[test]
    fn axes_and_pivots_parse() {
        assert_eq!(parse_axis("X").unwrap(), Axis::X);
        assert_eq!(parse_axis("-30").unwrap(), Axis::Degrees(-30.0));
        assert!(parse_axis("z").is_err());
        assert_eq!(
            parse_numbers::<2>("1.5, -2", "--pivot", "X,Y").unwrap(),
            [1.5, -2.0]
        );
        assert!(parse_numbers::<2>("1,2,3", "--pivot", "X,Y").is_err());
        assert!(parse_numbers::<2>("inf,2", "--pivot", "X,Y").is_err());
    }

    #[test]
    fn squash_and_stretch_factors_are_checked() {
        assert_eq!(squash_factor(Some(0.6), None).unwrap(), 0.6);
        assert_eq!(squash_factor(None, Some(1.5)).unwrap(), 1.5);
        for (squash, stretch) in [
            (Some(1.5), None),
            (Some(0.0), None),
            (None, Some(0.5)),
            (None, Some(f64::NAN)),
        ] {
            assert!(squash_factor(squash, stretch).is_err());
        }
    }
}
