//! From samples to the targets the fit approximates: the positions (repeats merged), their
//! arc lengths, and each sample's two radii from pressure (or speed), taper and tilt.
//!
//! **Pressure to width.** The full width `w = r1 + r2` of a sample is
//!
//! ```text
//! w = MIN + (MAX − MIN) · p^G
//! ```
//!
//! with `p` the pressure in `0..=1` ([`PressureMode`] says where it comes from), `MIN` and `MAX`
//! the width range and `G` the gamma (`< 1` widens light strokes, `> 1` thins them).
//!
//! **Taper.** At arc length `d` from the nearer end, with taper length `T` (at most half the
//! stroke), the width becomes `MIN + (w − MIN) · e(d / T)` with the ease-out
//! `e(u) = u (2 − u)` for `u < 1` (1 beyond): the end is `MIN` wide and the width reaches `w`
//! with zero slope at `T`.
//!
//! **Tilt.** A pen leaning over lays its side on the paper, as a pencil does in shading: the
//! stroke widens on the side the pen leans toward. With the tilt angles `tx = tiltX`,
//! `ty = tiltY` of a `PointerEvent`, the pen's axis from the tip up points along
//! `a = (sin tx cos ty, cos tx sin ty, cos tx cos ty)` (the direction `(tan tx, tan ty, 1)`),
//! so its shadow on the screen is `h = (a_x, a_y) / |a|`, of length `sin θ` for a pen `θ` away
//! from upright. Across the stroke, with `N1` side 1's unit normal (on the left when walking
//! the stroke on screen, `N1 = (T.y, −T.x)`), the lean is `λ = k (h · N1)` in `−1..=1`, `k`
//! the tilt strength, and
//!
//! ```text
//! r1 = w/2 · (1 + λ)        r2 = w/2 · (1 − λ)
//! ```
//!
//! so the full width still follows the pressure, the opposite tilt swaps the sides, and a pen
//! upright or leaning along the stroke gives equal radii. `T` is the direction of the samples
//! over a window of `max(2, MAX / 2)` pixels each way.
//!
//! **Slope.** A radius can change no faster than [`MAX_TARGET_SLOPE`] pixels per pixel along
//! the stroke: each side's targets are lowered, never raised, to the largest such profile
//! below them (`r_i ← min_j r_j + k |s_i − s_j|`, by a forward and a backward pass). Faster
//! changes (a pressure jump between two samples a pixel apart) have no envelope to draw (see
//! [`MAX_RADIUS_SLOPE`](crate::MAX_RADIUS_SLOPE)) and would cost the fit a control point per
//! sample.

use super::{FitOptions, Sample};

/// Where the pressure `p` of the width rule comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PressureMode {
    /// The samples' `pressure`; a sample without one counts as 0.5 (what a `PointerEvent`
    /// reports for a pressed button without pressure sensing). Zero pressure at the start or
    /// the end of the stroke (a pen touching down or lifting) takes the nearest non-zero
    /// pressure, so that the stroke has no hairline spike at its ends.
    Pen,
    /// Simulated from speed, for a mouse: `p = 1 / (1 + v / V)`, `v` the speed in px/ms over
    /// a few samples and `V` = [`SPEED_HALF_PRESSURE`]: faster is thinner.
    Speed,
    /// `p = 1`: the constant width `MAX` (the CLI's `none`).
    Constant,
}

impl PressureMode {
    /// Pen when every sample has a pressure, speed otherwise: the CLI's default.
    pub fn for_samples(samples: &[Sample]) -> PressureMode {
        if !samples.is_empty() && samples.iter().all(|s| s.pressure.is_some()) {
            PressureMode::Pen
        } else {
            PressureMode::Speed
        }
    }

    /// The taper length used when none is given: 0 with pen pressure (which shapes the ends
    /// already), [`DEFAULT_TAPER`] otherwise.
    pub fn default_taper(self) -> f64 {
        match self {
            PressureMode::Pen => 0.0,
            PressureMode::Speed | PressureMode::Constant => DEFAULT_TAPER,
        }
    }
}

/// The pressure a sample without one has in [`PressureMode::Pen`].
pub const PEN_DEFAULT_PRESSURE: f64 = 0.5;
/// The speed, in px/ms, at which the simulated pressure is one half.
pub const SPEED_HALF_PRESSURE: f64 = 1.0;
/// The time between samples assumed where the samples carry no usable `time`, in ms (60 Hz).
pub const ASSUMED_SAMPLE_INTERVAL: f64 = 1000.0 / 60.0;
/// The taper length of the speed and constant modes when none is given, in pixels.
pub const DEFAULT_TAPER: f64 = 20.0;
/// The fastest a target radius may change along the stroke, in pixels per pixel.
pub const MAX_TARGET_SLOPE: f64 = 0.5;
/// How many samples each way the speed is measured over.
const SPEED_WINDOW: usize = 3;

/// The samples ready to fit, in a frame centred on their bounding box (for conditioning).
#[derive(Clone, Debug)]
pub(crate) struct Targets {
    pub origin: [f64; 2],
    /// Positions relative to `origin`, consecutive repeats merged.
    pub points: Vec<[f64; 2]>,
    /// Arc length along the polyline of `points`, from 0.
    pub arclen: Vec<f64>,
    /// `[r1, r2]` of each point, taper and tilt applied.
    pub radii: Vec<[f64; 2]>,
    /// The largest full width before taper: the width of a dot.
    pub dot_width: f64,
}

impl Targets {
    /// Every `step`-th target and the last.
    pub(crate) fn every(&self, step: usize) -> Targets {
        let last = self.points.len() - 1;
        let keep: Vec<usize> = (0..last).step_by(step.max(1)).chain([last]).collect();
        Targets {
            origin: self.origin,
            points: keep.iter().map(|&i| self.points[i]).collect(),
            arclen: keep.iter().map(|&i| self.arclen[i]).collect(),
            radii: keep.iter().map(|&i| self.radii[i]).collect(),
            dot_width: self.dot_width,
        }
    }
}

pub(crate) fn targets(samples: &[Sample], options: &FitOptions) -> Targets {
    let merged = merge_repeats(samples);
    let (lo, hi) = merged.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), s| {
            (
                [lo[0].min(s.x), lo[1].min(s.y)],
                [hi[0].max(s.x), hi[1].max(s.y)],
            )
        },
    );
    let origin = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    let points: Vec<[f64; 2]> = merged
        .iter()
        .map(|s| [s.x - origin[0], s.y - origin[1]])
        .collect();
    let mut arclen = Vec::with_capacity(points.len());
    let mut length = 0.0;
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            length += distance(points[i - 1], *p);
        }
        arclen.push(length);
    }
    let pressures = pressures(&merged, &arclen, options.pressure);
    let [min, max] = options.width;
    let mut widths: Vec<f64> = pressures
        .iter()
        .map(|p| min + (max - min) * p.powf(options.gamma))
        .collect();
    let dot_width = widths.iter().copied().fold(min, f64::max);
    let taper = options
        .taper
        .unwrap_or(options.pressure.default_taper())
        .min(length / 2.0);
    if taper > 0.0 {
        for (w, s) in widths.iter_mut().zip(&arclen) {
            let u = (s.min(length - s) / taper).clamp(0.0, 1.0);
            *w = min + (*w - min) * u * (2.0 - u);
        }
    }
    let mut radii = tilted_radii(&merged, &points, &arclen, &widths, options);
    limit_slope(&mut radii, &arclen);
    Targets {
        origin,
        points,
        arclen,
        radii,
        dot_width,
    }
}

/// Consecutive samples at exactly the same place become one, at that place, with the last
/// sample's pressure, tilt and time: a pen held still while the pressure settles leaves no
/// blot of the pressure it passed through.
fn merge_repeats(samples: &[Sample]) -> Vec<Sample> {
    let mut merged: Vec<Sample> = Vec::with_capacity(samples.len());
    for sample in samples {
        match merged.last_mut() {
            Some(last) if last.x == sample.x && last.y == sample.y => {
                *last = Sample {
                    x: last.x,
                    y: last.y,
                    ..*sample
                };
            }
            _ => merged.push(*sample),
        }
    }
    merged
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The pressure `p` of each sample, in `0..=1`.
fn pressures(samples: &[Sample], arclen: &[f64], mode: PressureMode) -> Vec<f64> {
    match mode {
        PressureMode::Constant => vec![1.0; samples.len()],
        PressureMode::Pen => {
            let mut p: Vec<f64> = samples
                .iter()
                .map(|s| s.pressure.unwrap_or(PEN_DEFAULT_PRESSURE))
                .collect();
            if let (Some(first), Some(last)) = (
                p.iter().position(|&v| v > 0.0),
                p.iter().rposition(|&v| v > 0.0),
            ) {
                let (start, end) = (p[first], p[last]);
                p[..first].fill(start);
                p[last + 1..].fill(end);
            }
            p
        }
        PressureMode::Speed => {
            let n = samples.len();
            let times: Option<Vec<f64>> = samples.iter().map(|s| s.time).collect();
            let times = match times {
                Some(t) if n > 1 && t[n - 1] > t[0] => t,
                _ => (0..n).map(|i| i as f64 * ASSUMED_SAMPLE_INTERVAL).collect(),
            };
            (0..n)
                .map(|i| {
                    let (a, b) = (
                        i.saturating_sub(SPEED_WINDOW),
                        (i + SPEED_WINDOW).min(n - 1),
                    );
                    let dt = times[b] - times[a];
                    let dt = if dt > 0.0 {
                        dt
                    } else {
                        (b - a) as f64 * ASSUMED_SAMPLE_INTERVAL
                    };
                    let speed = if b > a {
                        (arclen[b] - arclen[a]) / dt
                    } else {
                        0.0
                    };
                    1.0 / (1.0 + speed / SPEED_HALF_PRESSURE)
                })
                .collect()
        }
    }
}

/// `[r1, r2]` from each full width and the tilt rule of the module docs.
fn tilted_radii(
    samples: &[Sample],
    points: &[[f64; 2]],
    arclen: &[f64],
    widths: &[f64],
    options: &FitOptions,
) -> Vec<[f64; 2]> {
    let window = (options.width[1] / 2.0).max(2.0);
    let tilted = options.tilt_strength > 0.0
        && samples
            .iter()
            .any(|s| s.tilt_x.is_some_and(|t| t != 0.0) || s.tilt_y.is_some_and(|t| t != 0.0));
    widths
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            let lean = if tilted {
                let s = &samples[i];
                let h = tilt_shadow(s.tilt_x.unwrap_or(0.0), s.tilt_y.unwrap_or(0.0));
                let a = point_at(points, arclen, arclen[i] - window);
                let b = point_at(points, arclen, arclen[i] + window);
                let (tx, ty) = (b[0] - a[0], b[1] - a[1]);
                let length = tx.hypot(ty);
                if length > 0.0 {
                    // N1 = (T.y, −T.x).
                    let n1 = [ty / length, -tx / length];
                    (options.tilt_strength * (h[0] * n1[0] + h[1] * n1[1])).clamp(-1.0, 1.0)
                } else {
                    0.0
                }
            } else {
                0.0
            };
            [w / 2.0 * (1.0 + lean), w / 2.0 * (1.0 - lean)]
        })
        .collect()
}

/// Lowers each side's radii to the largest profile of slope at most [`MAX_TARGET_SLOPE`]
/// below them.
fn limit_slope(radii: &mut [[f64; 2]], arclen: &[f64]) {
    for i in 1..radii.len() {
        let step = MAX_TARGET_SLOPE * (arclen[i] - arclen[i - 1]);
        let before = radii[i - 1];
        for (r, b) in radii[i].iter_mut().zip(before) {
            *r = r.min(b + step);
        }
    }
    for i in (0..radii.len().saturating_sub(1)).rev() {
        let step = MAX_TARGET_SLOPE * (arclen[i + 1] - arclen[i]);
        let after = radii[i + 1];
        for (r, a) in radii[i].iter_mut().zip(after) {
            *r = r.min(a + step);
        }
    }
}

/// The shadow on the screen of a unit vector along the pen's axis, from the tip up: length
/// `sin θ` for a pen `θ` from upright (see the module docs).
pub(crate) fn tilt_shadow(tilt_x_degrees: f64, tilt_y_degrees: f64) -> [f64; 2] {
    let (sx, cx) = tilt_x_degrees.to_radians().sin_cos();
    let (sy, cy) = tilt_y_degrees.to_radians().sin_cos();
    let axis = [sx * cy, cx * sy, cx * cy];
    let length = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if length > 1e-12 {
        [axis[0] / length, axis[1] / length]
    } else {
        [0.0, 0.0]
    }
}

/// The point at arc length `s` (clamped) along the polyline.
fn point_at(points: &[[f64; 2]], arclen: &[f64], s: f64) -> [f64; 2] {
    let last = points.len() - 1;
    let s = s.clamp(0.0, arclen[last]);
    let j = arclen.partition_point(|&a| a <= s).clamp(1, last.max(1));
    if last == 0 {
        return points[0];
    }
    let (a, b) = (arclen[j - 1], arclen[j]);
    let f = if b > a { (s - a) / (b - a) } else { 0.0 };
    [
        points[j - 1][0] + f * (points[j][0] - points[j - 1][0]),
        points[j - 1][1] + f * (points[j][1] - points[j - 1][1]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(pressure: PressureMode) -> FitOptions {
        FitOptions {
            pressure,
            width: [2.0, 10.0],
            ..FitOptions::DEFAULT
        }
    }

    fn line(n: usize) -> Vec<Sample> {
        (0..n).map(|i| Sample::new(i as f64 * 2.0, 0.0)).collect()
    }

    #[test]
    fn pressure_curve_and_zero_pressure_ends() {
        // 20 px apart: no width change here is faster than the slope limit.
        let mut samples: Vec<Sample> = [0.0, 0.0, 0.25, 1.0, 0.0]
            .into_iter()
            .enumerate()
            .map(|(i, p)| Sample::new(i as f64 * 20.0, 0.0).with_pressure(p))
            .collect();
        samples.push(Sample::new(100.0, 0.0)); // no pressure: 0.5
        let o = FitOptions {
            gamma: 2.0,
            ..options(PressureMode::Pen)
        };
        let t = targets(&samples, &o);
        let widths: Vec<f64> = t.radii.iter().map(|r| r[0] + r[1]).collect();
        // p = 0.25 at both leading zeros; the trailing zero is followed by 0.5, so it stays 0.
        let w = |p: f64| 2.0 + 8.0 * p * p;
        let expected = [w(0.25), w(0.25), w(0.25), w(1.0), w(0.0), w(0.5)];
        for (got, want) in widths.iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "{widths:?}");
        }
        assert_eq!(t.radii[0][0], t.radii[0][1]);
        assert!((t.dot_width - 10.0).abs() < 1e-12);
    }

    #[test]
    fn radii_change_no_faster_than_the_slope_limit() {
        let samples: Vec<Sample> = line(11)
            .into_iter()
            .enumerate()
            .map(|(i, s)| s.with_pressure(if i == 5 { 1.0 } else { 0.25 }))
            .collect();
        let t = targets(&samples, &options(PressureMode::Pen));
        // A spike of radius 5 among radii 2, 2 px from its neighbours: cut to 2 + 0.5 * 2.
        assert_eq!(t.radii[5], [3.0, 3.0]);
        assert_eq!(t.radii[4], [2.0, 2.0]);
    }

    #[test]
    fn repeats_merge_with_the_last_values() {
        let samples = [
            Sample::new(0.0, 0.0).with_pressure(0.1),
            Sample::new(0.0, 0.0).with_pressure(0.9),
            Sample::new(0.0, 0.0).with_pressure(0.4),
            Sample::new(3.0, 4.0).with_pressure(0.4),
        ];
        let t = targets(&samples, &options(PressureMode::Pen));
        assert_eq!(t.points.len(), 2);
        assert_eq!(t.arclen, [0.0, 5.0]);
        assert!((t.radii[0][0] + t.radii[0][1] - (2.0 + 8.0 * 0.4)).abs() < 1e-12);
    }

    #[test]
    fn speed_thins_and_taper_points_the_ends() {
        // Slow then fast, with times: the fast half is thinner.
        let mut samples = Vec::new();
        let mut x = 0.0;
        for i in 0..60 {
            samples.push(Sample::new(x, 0.0).with_time(i as f64 * 10.0));
            x += if i < 30 { 1.0 } else { 20.0 };
        }
        let o = FitOptions {
            taper: Some(0.0),
            ..options(PressureMode::Speed)
        };
        let t = targets(&samples, &o);
        let width = |i: usize| t.radii[i][0] + t.radii[i][1];
        // 0.1 px/ms: p = 1/1.1; 2 px/ms: p = 1/3.
        assert!(
            (width(10) - (2.0 + 8.0 / 1.1)).abs() < 1e-9,
            "{}",
            width(10)
        );
        assert!(
            (width(50) - (2.0 + 8.0 / 3.0)).abs() < 1e-9,
            "{}",
            width(50)
        );
        let constant = targets(&line(41), &options(PressureMode::Constant));
        let width = |i: usize| constant.radii[i][0] + constant.radii[i][1];
        // The default taper is 20 px; the line is 80 px long.
        assert!((width(0) - 2.0).abs() < 1e-12);
        assert!(
            (width(5) - (2.0 + 8.0 * 0.75)).abs() < 1e-12,
            "{}",
            width(5)
        );
        assert!((width(20) - 10.0).abs() < 1e-12);
        assert!((width(40) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn tilt_widens_the_side_the_pen_leans_toward() {
        // Left to right on screen: side 1 is up (−y). A pen leaning up (tiltY < 0) widens side 1.
        let lean = |tilt_y: f64| {
            let samples: Vec<Sample> = line(20)
                .into_iter()
                .map(|s| s.with_pressure(1.0).with_tilt(0.0, tilt_y))
                .collect();
            targets(&samples, &options(PressureMode::Pen)).radii[10]
        };
        let up = lean(-30.0);
        assert!(
            (up[0] - 5.0 * 1.5).abs() < 1e-9 && (up[1] - 5.0 * 0.5).abs() < 1e-9,
            "{up:?}"
        );
        let down = lean(30.0);
        assert!((down[0] - up[1]).abs() < 1e-12 && (down[1] - up[0]).abs() < 1e-12);
        assert_eq!(lean(0.0), [5.0, 5.0]);
        // Leaning along the stroke changes nothing.
        let samples: Vec<Sample> = line(20)
            .into_iter()
            .map(|s| s.with_pressure(1.0).with_tilt(40.0, 0.0))
            .collect();
        let along = targets(&samples, &options(PressureMode::Pen)).radii[10];
        assert!((along[0] - 5.0).abs() < 1e-12 && (along[1] - 5.0).abs() < 1e-12);
    }

    #[test]
    fn tilt_shadow_has_the_length_of_the_lean() {
        let h = tilt_shadow(30.0, 0.0);
        assert!((h[0] - 0.5).abs() < 1e-12 && h[1].abs() < 1e-12);
        let h = tilt_shadow(45.0, 45.0);
        // (tan, tan, 1) = (1, 1, 1)/sqrt(3).
        assert!((h[0] - 1.0 / 3f64.sqrt()).abs() < 1e-12 && (h[1] - h[0]).abs() < 1e-12);
        assert_eq!(tilt_shadow(90.0, 90.0), [0.0, 0.0]);
    }
}
