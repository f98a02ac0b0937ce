//! Freehand drawing: samples from a pen, a finger or a mouse fitted into one XBSC stroke.
//!
//! [`fit_stroke`] turns a sequence of [`Sample`]s into a clamped uniform B-spline of the chosen
//! degree, with as few control points as the tolerance allows, and its two radii per point:
//!
//! 1. **Targets** ([`width`]): consecutive repeats merged; each sample's full width from its
//!    pressure (pen, simulated from speed, or constant) by `MIN + (MAX − MIN) · p^G`, tapered at
//!    the ends, and split into two radii by the pen's tilt across the stroke.
//! 2. **Fit** ([`spline`]): least squares on the B-spline basis with the knots the scene format
//!    implies (uniform, from the count and the degree: the file stores no knots, so the fit
//!    chooses only the count), the ends interpolated, a small second-difference smoothing term,
//!    chord-length parameters refined by projection, positions and radii as four coordinates on
//!    one basis; the count grows until every sample is within the tolerance of the skeleton and
//!    every radius within the tolerance of its target.
//! 3. **Stroke**: round caps, the chosen colours on both sides; checked against the scene
//!    format's rules before it is returned.
//!
//! A tap (every sample within the tolerance of one short segment) gives a dot: a stroke
//! [`DOT_LENGTH`] long with round caps, as wide as the widest sample. Bad samples (NaN, out of
//! range, none at all) are an error naming the sample, never a panic: any `f64` input is
//! accepted ([`samples_from_flat`] is the entry for fuzzing).
//!
//! [`preview_stroke`] is the cheap stand-in for display while the pen moves: the same targets
//! as a degree-1 stroke through the samples thinned to a spacing, `O(samples)` and no solve.
//! The final fit happens on pen-up.
//!
//! Cost (criterion, `benches/fit.rs`, on the project's 2-core machine under a load average of 8
//! to 18): 200 samples 1.9 to 2.1 ms, 1,000 samples 6.6 to 11 ms, 10,000 samples 20 to 39 ms
//! (the count searched for on 1,000 of them, then fitted to all); the preview of 1,000 samples
//! 0.6 to 1.4 ms. Most of it is evaluating the basis and projecting the samples.

mod banded;
mod samples;
mod spline;
mod width;

pub use samples::{
    read_samples, samples_from_flat, validate_samples, Sample, FLAT_SAMPLE_LEN, MAX_SAMPLES,
};
pub use spline::MAX_FIT_POINTS;
pub use width::{
    PressureMode, ASSUMED_SAMPLE_INTERVAL, DEFAULT_TAPER, MAX_TARGET_SLOPE, PEN_DEFAULT_PRESSURE,
    SPEED_HALF_PRESSURE,
};

use crate::scene::validate::check_stroke;
use crate::scene::{
    Caps, Color, ColorMode, ControlPoint, OutlineMode, SceneErrors, Stroke, MAX_DEGREE, MAX_RADIUS,
    MIN_DEGREE,
};
use std::fmt;

/// The length of a dot's skeleton, in pixels, at most: short enough to look round, long
/// enough that its direction is defined. A tolerance below twice this shortens it.
pub const DOT_LENGTH: f64 = 0.5;
/// The least [`FitOptions::smoothing`]. The smoothing term is what keeps the normal equations
/// positive definite where a knot span holds no sample: its diagonal there is about
/// `6 · smoothing / (n + 1)` of the largest, and the solver takes a pivot below `1e-14` of the
/// largest for zero, so at the most points ([`MAX_FIT_POINTS`]) a smoothing below about 3e-11
/// can make the fit fail. The fuzzer found a failure at 1.9e-117 (and four samples, at 1e-30
/// too).
pub const MIN_SMOOTHING: f64 = 1e-6;
/// The id of a fitted stroke; callers rename it.
pub const DEFAULT_ID: &str = "freehand";

/// How samples become a stroke. Public fields with defaults in [`FitOptions::DEFAULT`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// The largest distance from a sample to the skeleton, and the largest error of a radius,
    /// in pixels. Default 1.
    pub tolerance: f64,
    /// The B-spline degree, 1 to 5. Default 3.
    pub degree: usize,
    /// `[MIN, MAX]`, the full width `r1 + r2` at pressure 0 and 1, in pixels. Default `[1, 8]`.
    pub width: [f64; 2],
    /// `G` in `MIN + (MAX − MIN) · p^G`. Default 1.
    pub gamma: f64,
    /// Where the pressure comes from. Default [`PressureMode::Pen`].
    pub pressure: PressureMode,
    /// The taper length at each end, in pixels; `None` for the mode's default
    /// ([`PressureMode::default_taper`]: 0 for the pen, [`DEFAULT_TAPER`] otherwise).
    pub taper: Option<f64>,
    /// `k` of the tilt rule, 0 (tilt ignored) to 1. Default 1.
    pub tilt_strength: f64,
    /// The weight of the smoothing term relative to the samples, [`MIN_SMOOTHING`] to 1.
    /// Default 1e-3.
    pub smoothing: f64,
    /// The inner colours of side 1 and side 2. Default black on both.
    pub colors: [Color; 2],
}

impl FitOptions {
    pub const DEFAULT: FitOptions = FitOptions {
        tolerance: 1.0,
        degree: 3,
        width: [1.0, 8.0],
        gamma: 1.0,
        pressure: PressureMode::Pen,
        taper: None,
        tilt_strength: 1.0,
        smoothing: 1e-3,
        colors: [Color::BLACK; 2],
    };

    pub fn with_tolerance(self, tolerance: f64) -> FitOptions {
        FitOptions { tolerance, ..self }
    }

    pub fn with_degree(self, degree: usize) -> FitOptions {
        FitOptions { degree, ..self }
    }

    pub fn with_width(self, min: f64, max: f64) -> FitOptions {
        FitOptions {
            width: [min, max],
            ..self
        }
    }

    pub fn with_gamma(self, gamma: f64) -> FitOptions {
        FitOptions { gamma, ..self }
    }

    pub fn with_pressure(self, pressure: PressureMode) -> FitOptions {
        FitOptions { pressure, ..self }
    }

    pub fn with_taper(self, taper: f64) -> FitOptions {
        FitOptions {
            taper: Some(taper),
            ..self
        }
    }

    pub fn with_colors(self, colors: [Color; 2]) -> FitOptions {
        FitOptions { colors, ..self }
    }

    /// The first option that cannot be used, by field name.
    pub fn check(&self) -> Result<(), FitError> {
        let bad = |option: &'static str, message: String| Err(FitError::Option { option, message });
        if !(self.tolerance.is_finite() && self.tolerance >= 1e-3 && self.tolerance <= 1e3) {
            return bad(
                "tolerance",
                format!(
                    "must be a number of pixels from 0.001 to 1000, got {}",
                    self.tolerance
                ),
            );
        }
        if !(MIN_DEGREE..=MAX_DEGREE).contains(&self.degree) {
            return bad(
                "degree",
                format!(
                    "must be a whole number from {MIN_DEGREE} to {MAX_DEGREE}, got {}",
                    self.degree
                ),
            );
        }
        let [min, max] = self.width;
        let limit = 2.0 * MAX_RADIUS;
        if !(min.is_finite()
            && max.is_finite()
            && 0.0 <= min
            && min <= max
            && 0.0 < max
            && max <= limit)
        {
            return bad(
                "width",
                format!("must be MIN:MAX with 0 <= MIN <= MAX, 0 < MAX <= {limit} pixels, got {min}:{max}"),
            );
        }
        if !(self.gamma.is_finite() && (0.05..=20.0).contains(&self.gamma)) {
            return bad(
                "gamma",
                format!("must be a number from 0.05 to 20, got {}", self.gamma),
            );
        }
        if let Some(taper) = self.taper {
            if !(taper.is_finite() && taper >= 0.0) {
                return bad(
                    "taper",
                    format!("must be a finite number of pixels >= 0, got {taper}"),
                );
            }
        }
        if !(0.0..=1.0).contains(&self.tilt_strength) {
            return bad(
                "tilt_strength",
                format!("must be a number from 0 to 1, got {}", self.tilt_strength),
            );
        }
        if !(self.smoothing.is_finite() && (MIN_SMOOTHING..=1.0).contains(&self.smoothing)) {
            return bad(
                "smoothing",
                format!(
                    "must be a number from {MIN_SMOOTHING:e} to 1, got {}",
                    self.smoothing
                ),
            );
        }
        Ok(())
    }
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions::DEFAULT
    }
}

/// A fitted stroke and how well it fits.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// A valid scene stroke with the id [`DEFAULT_ID`], round caps, the options' colours.
    pub stroke: Stroke,
    pub stats: FitStats,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitStats {
    /// The samples given.
    pub samples: usize,
    pub control_points: usize,
    /// The largest distance from a sample to the skeleton, in pixels (to the skeleton point
    /// at the sample's projected parameter: never below the distance to the whole skeleton).
    pub max_error_px: f64,
    pub rms_error_px: f64,
    /// The largest difference between a fitted radius and its target, in pixels.
    pub max_radius_error_px: f64,
    /// Whether both errors are within the tolerance. False only when the tolerance asks for
    /// more than [`MAX_FIT_POINTS`] control points, or more than four a sample.
    pub tolerance_met: bool,
    /// Whether the samples made a dot (a tap).
    pub dot: bool,
}

/// Why samples could not be fitted.
#[derive(Clone, Debug, PartialEq)]
pub enum FitError {
    /// The samples are wrong: every error, each naming its sample (`samples[3].x: …`).
    Samples(SceneErrors),
    /// An option cannot be used: its [`FitOptions`] field name and what is wrong.
    Option {
        option: &'static str,
        message: String,
    },
    /// The fitted stroke breaks a rule of the scene format (a control point beyond the
    /// coordinate range, for samples at its very edge).
    InvalidStroke(SceneErrors),
    /// The normal equations could not be solved (an internal failure).
    Singular,
}

impl fmt::Display for FitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FitError::Samples(errors) => write!(f, "{errors}"),
            FitError::Option { option, message } => write!(f, "{option}: {message}"),
            FitError::InvalidStroke(errors) => {
                let list: Vec<String> = errors.errors().iter().map(|e| e.to_string()).collect();
                write!(
                    f,
                    "the fitted stroke is not a valid scene stroke (samples at the edge of the coordinate range?): {}",
                    list.join("; ")
                )
            }
            FitError::Singular => {
                f.write_str("internal error: the least-squares system of the fit is singular")
            }
        }
    }
}

impl std::error::Error for FitError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            FitError::Samples(errors) | FitError::InvalidStroke(errors) => Some(errors),
            _ => None,
        }
    }
}

/// Fits `samples` into one stroke (see the module docs).
pub fn fit_stroke(samples: &[Sample], options: &FitOptions) -> Result<Fit, FitError> {
    let targets = checked_targets(samples, options)?;
    if let Some(fit) = dot(samples, &targets, options) {
        return Ok(fit);
    }
    let fit = spline::fit_spline(&targets, options).ok_or(FitError::Singular)?;
    let control: Vec<[f64; 4]> = fit
        .control
        .iter()
        .map(|c| {
            [
                c[0] + targets.origin[0],
                c[1] + targets.origin[1],
                c[2],
                c[3],
            ]
        })
        .collect();
    let stroke = build_stroke(&control, options.degree, options)?;
    Ok(Fit {
        stats: FitStats {
            samples: samples.len(),
            control_points: control.len(),
            max_error_px: fit.max_error,
            rms_error_px: fit.rms_error,
            max_radius_error_px: fit.max_radius_error,
            tolerance_met: fit.met,
            dot: false,
        },
        stroke,
    })
}

/// The stroke to show while the pen moves: the fit's targets as a degree-1 stroke through the
/// samples thinned to `max(1, 2 · tolerance)` pixels apart (and the last), round caps. `O(n)`
/// with no solve, so cheap enough to call on every frame; a tap previews as its dot.
pub fn preview_stroke(samples: &[Sample], options: &FitOptions) -> Result<Stroke, FitError> {
    let targets = checked_targets(samples, options)?;
    if let Some(fit) = dot(samples, &targets, options) {
        return Ok(fit.stroke);
    }
    let spacing = (2.0 * options.tolerance).max(1.0);
    let last = targets.points.len() - 1;
    let mut control = Vec::new();
    let mut next = 0.0;
    for (i, (p, r)) in targets.points.iter().zip(&targets.radii).enumerate() {
        let s = targets.arclen[i];
        if i == 0 || i == last || (s >= next && targets.arclen[last] - s >= spacing / 2.0) {
            control.push([
                p[0] + targets.origin[0],
                p[1] + targets.origin[1],
                r[0],
                r[1],
            ]);
            next = s + spacing;
        }
    }
    build_stroke(&control, 1, options)
}

fn checked_targets(samples: &[Sample], options: &FitOptions) -> Result<width::Targets, FitError> {
    options.check()?;
    if let Some(errors) = SceneErrors::from_vec(validate_samples(samples)) {
        return Err(FitError::Samples(errors));
    }
    Ok(width::targets(samples, options))
}

/// The dot for a tap: `None` unless every sample is within the tolerance of its skeleton.
fn dot(samples: &[Sample], targets: &width::Targets, options: &FitOptions) -> Option<Fit> {
    let length = DOT_LENGTH.min(options.tolerance / 2.0);
    let half = length / 2.0;
    // The segment from (−half, 0) to (half, 0) in the targets' frame, centred on the samples.
    let errors = targets.points.iter().map(|p| {
        let along = p[0].clamp(-half, half);
        (p[0] - along).hypot(p[1])
    });
    let max_error = errors.clone().fold(0.0, f64::max);
    if targets.points.len() > 1 && max_error > options.tolerance {
        return None;
    }
    let rms = (errors.map(|e| e * e).sum::<f64>() / targets.points.len() as f64).sqrt();
    let p = options.degree;
    let radius = targets.dot_width / 2.0;
    let control: Vec<[f64; 4]> = (0..=p)
        .map(|j| {
            let x = -half + length * j as f64 / p as f64;
            [x + targets.origin[0], targets.origin[1], radius, radius]
        })
        .collect();
    let stroke = build_stroke(&control, p, options).ok()?;
    Some(Fit {
        stats: FitStats {
            samples: samples.len(),
            control_points: control.len(),
            max_error_px: max_error,
            rms_error_px: rms,
            max_radius_error_px: 0.0,
            tolerance_met: max_error <= options.tolerance,
            dot: true,
        },
        stroke,
    })
}

fn build_stroke(
    control: &[[f64; 4]],
    degree: usize,
    options: &FitOptions,
) -> Result<Stroke, FitError> {
    let stroke = Stroke {
        id: DEFAULT_ID.to_owned(),
        degree,
        color_mode: ColorMode::Linear,
        outline_mode: OutlineMode::Exact,
        caps: Caps::default(),
        points: control
            .iter()
            .map(|c| ControlPoint {
                x: c[0],
                y: c[1],
                r: [c[2], c[3]],
                color: options.colors,
                outer: [None; 2],
            })
            .collect(),
        parent: None,
        hidden: false,
        locked: false,
    };
    let mut errors = Vec::new();
    check_stroke(&stroke, "stroke", &mut errors);
    match SceneErrors::from_vec(errors) {
        Some(errors) => Err(FitError::InvalidStroke(errors)),
        None => Ok(stroke),
    }
}
