//! Round trips through the freehand fitter: known strokes sampled (irregular spacing, 0.3 px
//! noise, pressure and tilt chosen so the width rules give back the stroke's radii), fitted,
//! and compared with what was sampled.

use xbsc::deform::rng::SplitMix64;
use xbsc::fit::{fit_stroke, preview_stroke, FitError, FitOptions, PressureMode, Sample};
use xbsc::kurbo::Point;
use xbsc::{Caps, Color, ColorMode, ControlPoint, OutlineMode, Scene, Skeleton, Stroke};

const WIDTH: [f64; 2] = [0.0, 40.0];

fn stroke(points: &[(f64, f64, f64, f64)], degree: usize) -> Stroke {
    Stroke {
        id: "original".into(),
        degree,
        color_mode: ColorMode::Linear,
        outline_mode: OutlineMode::Exact,
        caps: Caps::default(),
        points: points
            .iter()
            .map(|&(x, y, r1, r2)| ControlPoint {
                x,
                y,
                r: [r1, r2],
                color: [Color::BLACK; 2],
                outer: [None; 2],
            })
            .collect(),
        parent: None,
        hidden: false,
        locked: false,
    }
}

/// A dense polyline of the skeleton with each vertex's parameter.
fn dense(skeleton: &Skeleton, count: usize) -> Vec<(f64, Point)> {
    (0..=count)
        .map(|k| {
            let t = k as f64 / count as f64;
            (t, skeleton.point(t))
        })
        .collect()
}

/// The distance from `q` to the polyline, and the parameter of the closest point (linear
/// within a segment): an independent measure of the distance to a skeleton.
fn distance_to(polyline: &[(f64, Point)], q: Point) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0);
    for pair in polyline.windows(2) {
        let ((ta, a), (tb, b)) = (pair[0], pair[1]);
        let ab = b - a;
        let f = if ab.hypot2() > 0.0 {
            ((q - a).dot(ab) / ab.hypot2()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = (a + ab * f - q).hypot();
        if d < best.0 {
            best = (d, ta + f * (tb - ta));
        }
    }
    best
}

/// The tilt (degrees) whose shadow on the screen is `h` (|h| <= 1): the inverse of the tilt
/// rule's `h = (a_x, a_y)/|a|`, `a ∝ (tan tiltX, tan tiltY, 1)`.
fn tilt_for(h: [f64; 2]) -> (f64, f64) {
    let z = (1.0 - h[0] * h[0] - h[1] * h[1]).max(0.0).sqrt();
    (h[0].atan2(z).to_degrees(), h[1].atan2(z).to_degrees())
}

struct Sampled {
    samples: Vec<Sample>,
    /// The parameter on the original each sample came from.
    params: Vec<f64>,
}

/// Samples `original` along its arc length, steps of 0.5 to 4.5 px at random, each position
/// moved by up to `noise` px in x and in y; the pressure and tilt give back its radii under
/// `WIDTH` with gamma 1 and tilt strength 1.
fn sample(original: &Stroke, noise: f64, seed: u64) -> Sampled {
    sample_spaced(original, noise, seed, 1.0)
}

/// [`sample`] with the steps scaled by `spacing`.
fn sample_spaced(original: &Stroke, noise: f64, seed: u64, spacing: f64) -> Sampled {
    let skeleton = Skeleton::new(original);
    let polyline = dense(&skeleton, 20_000);
    let mut rng = SplitMix64::new(seed);
    let mut samples = Vec::new();
    let mut params = Vec::new();
    let mut k = 0;
    let mut travelled = 0.0;
    let mut next = 0.0;
    let mut time = 0.0;
    loop {
        let (t, p) = polyline[k];
        if travelled >= next || k == polyline.len() - 1 {
            let r = skeleton.radius(t);
            let width = r[0] + r[1];
            let tangent = skeleton.tangent(t);
            let n1 = [tangent.y, -tangent.x];
            let lean = (r[0] - r[1]) / width;
            let (tilt_x, tilt_y) = tilt_for([lean * n1[0], lean * n1[1]]);
            let jitter = |rng: &mut SplitMix64| (rng.next_f64() * 2.0 - 1.0) * noise;
            let x = p.x + jitter(&mut rng);
            let y = p.y + jitter(&mut rng);
            samples.push(
                Sample::new(x, y)
                    .with_pressure((width - WIDTH[0]) / (WIDTH[1] - WIDTH[0]))
                    .with_tilt(tilt_x, tilt_y)
                    .with_time(time),
            );
            params.push(t);
            time += 4.0;
            next = travelled + spacing * (0.5 + 4.0 * rng.next_f64());
        }
        if k == polyline.len() - 1 {
            break;
        }
        travelled += (polyline[k + 1].1 - p).hypot();
        k += 1;
    }
    Sampled { samples, params }
}

fn options() -> FitOptions {
    FitOptions::DEFAULT
        .with_width(WIDTH[0], WIDTH[1])
        .with_pressure(PressureMode::Pen)
}

/// Fits the samples of `original` and checks the three properties; returns the
/// control-point count.
fn round_trip(name: &str, original: &Stroke, noise: f64) -> usize {
    round_trip_spaced(name, original, noise, 1.0)
}

fn round_trip_spaced(name: &str, original: &Stroke, noise: f64, spacing: f64) -> usize {
    let sampled = sample_spaced(original, noise, 7, spacing);
    let options = options();
    let fit = fit_stroke(&sampled.samples, &options).unwrap();
    let stats = fit.stats;
    assert!(stats.tolerance_met, "{name}: {stats:?}");
    assert!(!stats.dot);
    assert_eq!(stats.samples, sampled.samples.len());

    // Within the tolerance of the samples, measured independently on a dense polyline.
    let fitted = Skeleton::new(&fit.stroke);
    let polyline = dense(&fitted, 20_000);
    let mut worst: f64 = 0.0;
    for s in &sampled.samples {
        worst = worst.max(distance_to(&polyline, Point::new(s.x, s.y)).0);
    }
    assert!(
        worst <= options.tolerance + 0.01,
        "{name}: a sample is {worst} px from the skeleton"
    );
    assert!(
        worst <= stats.max_error_px + 0.01,
        "{name}: {worst} vs {stats:?}"
    );

    // The radii within 5 % of the original's where they vary smoothly (away from the ends,
    // where the tilt's window of samples is cut short).
    let original_skeleton = Skeleton::new(original);
    let mut worst_radius: f64 = 0.0;
    let n = sampled.samples.len();
    for (i, s) in sampled.samples.iter().enumerate() {
        if i < n / 20 || i > n - n / 20 {
            continue;
        }
        let want = original_skeleton.radius(sampled.params[i]);
        let (_, t) = distance_to(&polyline, Point::new(s.x, s.y));
        let got = fitted.radius(t);
        for side in 0..2 {
            let relative = (got[side] - want[side]).abs() / want[side].max(1.0);
            worst_radius = worst_radius.max(relative);
        }
    }
    assert!(worst_radius <= 0.05, "{name}: radius off by {worst_radius}");

    // Far fewer control points than samples.
    let count = fit.stroke.points.len();
    assert!(
        count * 10 <= n,
        "{name}: {count} control points for {n} samples"
    );

    // And the result is a valid scene stroke.
    let scene = Scene {
        canvas: xbsc::Canvas {
            width: 1000.0,
            height: 1000.0,
            background: Color::WHITE,
            diffusion: Default::default(),
        },
        strokes: vec![fit.stroke.clone()],
        animation: None,
    };
    scene.validate().unwrap();
    count
}

#[test]
fn straight_stroke_with_symmetric_radii() {
    let original = stroke(
        &[
            (100.0, 100.0, 6.0, 6.0),
            (300.0, 125.0, 6.0, 6.0),
            (500.0, 150.0, 6.0, 6.0),
        ],
        1,
    );
    let count = round_trip("straight", &original, 0.3);
    assert!(count <= 5, "{count}");
}

#[test]
fn s_curve_with_asymmetric_radii() {
    let original = stroke(
        &[
            (100.0, 300.0, 4.0, 8.0),
            (200.0, 100.0, 6.0, 9.0),
            (350.0, 100.0, 10.0, 6.0),
            (450.0, 500.0, 12.0, 4.0),
            (600.0, 500.0, 8.0, 5.0),
            (700.0, 300.0, 6.0, 6.0),
        ],
        3,
    );
    round_trip("S-curve", &original, 0.3);
}

#[test]
fn a_loop() {
    let original = stroke(
        &[
            (100.0, 400.0, 5.0, 5.0),
            (400.0, 400.0, 6.0, 4.0),
            (500.0, 200.0, 7.0, 3.0),
            (300.0, 100.0, 7.0, 3.0),
            (200.0, 250.0, 6.0, 4.0),
            (450.0, 450.0, 5.0, 5.0),
            (700.0, 400.0, 5.0, 5.0),
        ],
        3,
    );
    round_trip("loop", &original, 0.3);
}

#[test]
fn a_spiral() {
    let points: Vec<(f64, f64, f64, f64)> = (0..24)
        .map(|k| {
            let angle = k as f64 * 0.6;
            let radius = 30.0 + 12.0 * angle;
            let width = 3.0 + 0.25 * k as f64;
            (
                500.0 + radius * angle.cos(),
                500.0 + radius * angle.sin(),
                width,
                width * 0.6,
            )
        })
        .collect();
    let original = stroke(&points, 3);
    round_trip("spiral", &original, 0.3);
}

#[test]
fn dense_samples_fit_with_about_as_many_points() {
    // Ten times denser: past the fitter's subset search (1,000 samples).
    let points: Vec<(f64, f64, f64, f64)> = (0..12)
        .map(|k| {
            let angle = k as f64 * 0.6;
            (
                400.0 + (30.0 + 12.0 * angle) * angle.cos(),
                400.0 + (30.0 + 12.0 * angle) * angle.sin(),
                4.0 + 0.3 * k as f64,
                3.0,
            )
        })
        .collect();
    let original = stroke(&points, 3);
    let sparse = round_trip_spaced("sparse spiral", &original, 0.3, 1.0);
    let dense = round_trip_spaced("dense spiral", &original, 0.3, 0.1);
    assert!(sample_spaced(&original, 0.3, 7, 0.1).samples.len() > 1500);
    assert!(
        dense * 2 <= sparse * 3,
        "{dense} vs {sparse} control points"
    );
}

#[test]
fn without_noise_the_fit_is_close_to_the_original_skeleton() {
    let original = stroke(
        &[
            (100.0, 300.0, 4.0, 4.0),
            (200.0, 100.0, 4.0, 4.0),
            (350.0, 100.0, 4.0, 4.0),
            (450.0, 500.0, 4.0, 4.0),
        ],
        3,
    );
    let sampled = sample(&original, 0.0, 3);
    let fit = fit_stroke(&sampled.samples, &options().with_tolerance(0.25)).unwrap();
    let fitted = dense(&Skeleton::new(&fit.stroke), 20_000);
    for (_, p) in dense(&Skeleton::new(&original), 500) {
        let (d, _) = distance_to(&fitted, p);
        assert!(d <= 0.3, "the original is {d} px from the fit");
    }
}

#[test]
fn a_tap_is_a_round_dot() {
    for samples in [
        vec![Sample::new(50.0, 60.0).with_pressure(0.5)],
        vec![Sample::new(50.0, 60.0); 12],
        vec![
            Sample::new(50.0, 60.0).with_pressure(0.2),
            Sample::new(50.3, 60.1).with_pressure(0.5),
            Sample::new(50.1, 59.8).with_pressure(0.3),
        ],
    ] {
        let fit = fit_stroke(&samples, &options()).unwrap();
        assert!(fit.stats.dot && fit.stats.tolerance_met, "{:?}", fit.stats);
        let stroke = &fit.stroke;
        assert_eq!(stroke.points.len(), 4);
        assert_eq!(stroke.caps, Caps::default());
        // As wide as the widest sample, nearly round: area close to a disk's.
        let r = stroke.points[0].r[0];
        let area = xbsc::painted_area(stroke, 0.05);
        let disk = std::f64::consts::PI * r * r;
        assert!(
            r > 0.0 && (area - disk).abs() <= 0.05 * disk,
            "{area} vs {disk}"
        );
        let centre = Point::new(stroke.points[0].x, stroke.points[0].y);
        assert!((centre - Point::new(50.0, 60.0)).hypot() < 1.0);
    }
}

#[test]
fn pen_down_without_pressure_or_held_still_makes_no_blot_or_spike() {
    let line = |i: usize| Sample::new(100.0 + i as f64 * 3.0, 200.0);
    let mut samples = Vec::new();
    // Touch-down: zero pressure, then the pen held still while the pressure rises past the
    // stroke's, then a steady stroke at 0.3.
    samples.push(line(0).with_pressure(0.0));
    for p in [0.0, 0.4, 0.9, 1.0, 0.6, 0.3] {
        samples.push(line(0).with_pressure(p));
    }
    for i in 1..60 {
        samples.push(line(i).with_pressure(0.3));
    }
    samples.push(line(59).with_pressure(0.0));
    let fit = fit_stroke(&samples, &options()).unwrap();
    let expected = (WIDTH[0] + (WIDTH[1] - WIDTH[0]) * 0.3) / 2.0;
    for point in &fit.stroke.points {
        for r in point.r {
            assert!(
                (r - expected).abs() <= 0.05 * expected,
                "{:?}",
                fit.stroke.points
            );
        }
    }
}

#[test]
fn bad_samples_are_errors_that_name_the_sample() {
    let mut samples: Vec<Sample> = (0..5).map(|i| Sample::new(i as f64, 0.0)).collect();
    samples[3].x = f64::NAN;
    samples[4].pressure = Some(2.0);
    let error = fit_stroke(&samples, &options()).unwrap_err();
    let FitError::Samples(errors) = &error else {
        panic!("{error:?}")
    };
    let paths: Vec<&str> = errors.errors().iter().map(|e| e.path.as_str()).collect();
    assert_eq!(paths, ["samples[3].x", "samples[4].pressure"]);
    assert_eq!(
        fit_stroke(&[], &options()).unwrap_err().to_string(),
        "samples: no samples: a stroke needs at least one"
    );
    let error = fit_stroke(&samples[..2], &options().with_tolerance(0.0)).unwrap_err();
    assert!(
        matches!(
            error,
            FitError::Option {
                option: "tolerance",
                ..
            }
        ),
        "{error}"
    );
    let error = fit_stroke(&samples[..2], &options().with_width(5.0, 2.0)).unwrap_err();
    assert!(error.to_string().starts_with("width: "), "{error}");
}

#[test]
fn a_fit_beyond_the_coordinate_range_is_an_error_not_a_bad_stroke() {
    // Samples on the format's edge; the curve through them overshoots it.
    let samples = [
        Sample::new(999_999.5, -999_999.9),
        Sample::new(1_000_000.0, -1_000_000.0),
        Sample::new(999_990.0, -999_995.0),
    ];
    let error = fit_stroke(&samples, &options()).unwrap_err();
    assert!(matches!(error, FitError::InvalidStroke(_)), "{error:?}");
    assert!(
        error
            .to_string()
            .contains("stroke.points[1].x: coordinate must be"),
        "{error}"
    );
}

#[test]
fn mouse_strokes_taper_and_thin_with_speed() {
    // A mouse stroke, no pressure: slow, then fast.
    let mut samples = Vec::new();
    let mut x = 100.0;
    for i in 0..120 {
        samples.push(Sample::new(x, 300.0 + 40.0 * (x / 80.0).sin()).with_time(i as f64 * 8.0));
        x += if i < 60 { 1.0 } else { 12.0 };
    }
    let options = FitOptions::DEFAULT
        .with_width(2.0, 20.0)
        .with_pressure(PressureMode::Speed);
    let fit = fit_stroke(&samples, &options).unwrap();
    assert!(fit.stats.tolerance_met);
    let skeleton = Skeleton::new(&fit.stroke);
    let width = |t: f64| {
        let r = skeleton.radius(t);
        r[0] + r[1]
    };
    // Tapered to MIN at both ends (within the radius tolerance), thinner where faster.
    assert!(
        width(0.0) <= 2.0 + 2.0 * options.tolerance,
        "{}",
        width(0.0)
    );
    assert!(
        width(1.0) <= 2.0 + 2.0 * options.tolerance,
        "{}",
        width(1.0)
    );
    // The slow part is the first 60 of 780 px; the taper ends 20 px in.
    assert!(
        width(0.05) > width(0.5) + 5.0,
        "{} vs {}",
        width(0.05),
        width(0.5)
    );
    let constant = fit_stroke(
        &samples,
        &options
            .with_pressure(PressureMode::Constant)
            .with_taper(0.0),
    )
    .unwrap();
    for point in &constant.stroke.points {
        assert!((point.r[0] - 10.0).abs() < 1e-6 && (point.r[1] - 10.0).abs() < 1e-6);
    }
}

#[test]
fn the_preview_follows_the_samples_cheaply() {
    let original = stroke(
        &[
            (100.0, 100.0, 5.0, 5.0),
            (300.0, 300.0, 5.0, 5.0),
            (500.0, 100.0, 5.0, 5.0),
        ],
        2,
    );
    let sampled = sample(&original, 0.0, 5);
    let preview = preview_stroke(&sampled.samples, &options()).unwrap();
    assert_eq!(preview.degree, 1);
    assert!(preview.points.len() < sampled.samples.len());
    let first = &sampled.samples[0];
    let last = sampled.samples.last().unwrap();
    assert_eq!(
        (preview.points[0].x, preview.points[0].y),
        (first.x, first.y)
    );
    let end = preview.points.last().unwrap();
    assert_eq!((end.x, end.y), (last.x, last.y));
    let polyline = dense(&Skeleton::new(&preview), 20_000);
    for s in &sampled.samples {
        assert!(distance_to(&polyline, Point::new(s.x, s.y)).0 < 0.5);
    }
    assert!(preview_stroke(&[Sample::new(1.0, 1.0)], &options()).is_ok());
}

/// Found by the `fit` fuzz target (crash-45f29c46): a smoothing weight of 1.9e-117, which the
/// option check allowed (above 0), left the normal equations numerically singular, and the fit
/// failed with the internal error. The check now names the option; the least allowed value fits.
#[test]
fn fuzz_fit_45f29c46_a_vanishing_smoothing_is_an_option_error_not_a_singular_fit() {
    let samples = [
        Sample::new(0.0, 0.0)
            .with_pressure(0.0)
            .with_tilt(0.0, 0.0)
            .with_time(0.0),
        Sample::new(-46.91939538826372, 331.3170580303842)
            .with_pressure(6.63123685e-316)
            .with_tilt(0.0, 0.0)
            .with_time(0.0),
        Sample {
            tilt_y: Some(-90.0),
            time: Some(29.0),
            ..Sample::new(-46.91939538826372, 331.3170580303842)
        },
        Sample::new(-45.16423026448298, 330.3582069531758)
            .with_pressure(0.53)
            .with_tilt(-16.0, -16.0)
            .with_time(38.0),
    ];
    let mut options = FitOptions::DEFAULT
        .with_tolerance(0.1)
        .with_degree(1)
        .with_width(0.0, 64.0)
        .with_gamma(0.05);
    options.tilt_strength = 0.0;
    options.smoothing = 1.8836287073827084e-117;
    match fit_stroke(&samples, &options) {
        Err(FitError::Option { option, message }) => {
            assert_eq!(option, "smoothing");
            assert!(message.contains("from 1e-6 to 1"), "{message}");
        }
        other => panic!("expected the smoothing option error, got {other:?}"),
    }
    options.smoothing = xbsc::fit::MIN_SMOOTHING;
    let fit = fit_stroke(&samples, &options).unwrap();
    assert!(fit.stats.tolerance_met, "{:?}", fit.stats);
    assert_eq!(fit.stroke.degree, 1);
}
