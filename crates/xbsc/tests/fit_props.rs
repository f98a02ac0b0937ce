//! Property tests of the freehand fitter: random sample sequences (any `f64` among them, via
//! the flat entry the editor and fuzzing use) never panic, always give a valid scene stroke or
//! an error naming what is wrong, and meet the tolerance they report.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use xbsc::fit::{
    fit_stroke, preview_stroke, samples_from_flat, FitError, FitOptions, PressureMode,
};
use xbsc::kurbo::Point;
use xbsc::{Color, Scene, Skeleton};

const SEED: u64 = 0x05ee_df17;

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(SEED),
        failure_persistence: None,
        ..Config::default()
    }
}

fn mode() -> impl Strategy<Value = PressureMode> {
    prop_oneof![
        Just(PressureMode::Pen),
        Just(PressureMode::Speed),
        Just(PressureMode::Constant)
    ]
}

fn options() -> impl Strategy<Value = FitOptions> {
    (
        0.2..3.0f64,
        1usize..=5,
        0.0..4.0f64,
        4.0..30.0f64,
        0.3..3.0f64,
        mode(),
        0.0..30.0f64,
    )
        .prop_map(|(tolerance, degree, min, max, gamma, pressure, taper)| {
            FitOptions::DEFAULT
                .with_tolerance(tolerance)
                .with_degree(degree)
                .with_width(min, max)
                .with_gamma(gamma)
                .with_pressure(pressure)
                .with_taper(taper)
        })
}

/// A random walk of samples: steps of 0 to 12 px (0 repeats the sample), turning at random,
/// with pressure, tilt and time.
fn walk() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(
        (
            0.0..12.0f64,
            -1.5..1.5f64,
            0.0..=1.0f64,
            -60.0..60.0f64,
            -60.0..60.0f64,
            0.0..20.0f64,
            0u8..8,
        ),
        1..300,
    )
    .prop_map(|steps| {
        let (mut x, mut y, mut heading, mut time) = (300.0, 300.0, 0.0f64, 0.0);
        let mut flat = Vec::new();
        for (step, turn, pressure, tilt_x, tilt_y, dt, kind) in steps {
            heading += turn;
            let step = if kind == 0 { 0.0 } else { step };
            x += step * heading.cos();
            y += step * heading.sin();
            time += dt;
            let pressure = if kind == 1 { 0.0 } else { pressure };
            flat.extend([x, y, pressure, tilt_x, tilt_y, time]);
        }
        flat
    })
}

/// Any numbers at all, NaN and infinities included.
fn anything() -> impl Strategy<Value = Vec<f64>> {
    let value = prop_oneof![
        4 => -1e3..1e3f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-0.0),
        1 => any::<f64>(),
    ];
    prop::collection::vec(value, 0..60)
}

/// The largest distance from the samples to the stroke's skeleton, measured on a dense
/// polyline of it: independent of the fitter's own measure.
fn max_distance(stroke: &xbsc::Stroke, flat: &[f64]) -> f64 {
    let skeleton = Skeleton::new(stroke);
    let n = 4000;
    let polyline: Vec<Point> = (0..=n)
        .map(|k| skeleton.point(k as f64 / n as f64))
        .collect();
    flat.chunks_exact(6)
        .map(|s| {
            let q = Point::new(s[0], s[1]);
            polyline
                .windows(2)
                .map(|w| {
                    let ab = w[1] - w[0];
                    let f = if ab.hypot2() > 0.0 {
                        ((q - w[0]).dot(ab) / ab.hypot2()).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    (w[0] + ab * f - q).hypot()
                })
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

fn assert_valid(stroke: &xbsc::Stroke) {
    let scene = Scene {
        canvas: xbsc::Canvas {
            width: 100.0,
            height: 100.0,
            background: Color::WHITE,
            diffusion: Default::default(),
        },
        strokes: vec![stroke.clone()],
        animation: None,
    };
    scene.validate().unwrap();
    assert!(stroke.points.len() > stroke.degree);
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn random_walks_fit_within_the_tolerance_they_report(flat in walk(), options in options()) {
        let samples = samples_from_flat(&flat).unwrap();
        let fit = fit_stroke(&samples, &options).unwrap();
        assert_valid(&fit.stroke);
        let stats = fit.stats;
        prop_assert_eq!(stats.samples, samples.len());
        prop_assert!(stats.tolerance_met, "{:?}", stats);
        prop_assert!(stats.max_error_px <= options.tolerance);
        prop_assert!(stats.max_radius_error_px <= options.tolerance);
        prop_assert!(stats.rms_error_px <= stats.max_error_px + 1e-12);
        let measured = max_distance(&fit.stroke, &flat);
        // The dense polyline's chords are within a hair of the skeleton.
        prop_assert!(measured <= stats.max_error_px + 0.02, "{} > {:?}", measured, stats);
        let preview = preview_stroke(&samples, &options).unwrap();
        assert_valid(&preview);
    }

    #[test]
    fn any_numbers_give_a_stroke_or_an_error_naming_a_sample(flat in anything(), options in options()) {
        match samples_from_flat(&flat) {
            Err(errors) => prop_assert_eq!(errors.errors()[0].path.as_str(), "samples"),
            Ok(samples) => {
                for result in [
                    fit_stroke(&samples, &options).map(|fit| fit.stroke),
                    preview_stroke(&samples, &options),
                ] {
                    match result {
                        Ok(stroke) => assert_valid(&stroke),
                        Err(FitError::Samples(errors)) => {
                            for error in errors.errors() {
                                prop_assert!(error.path.starts_with("samples"), "{}", error);
                            }
                        }
                        Err(other) => prop_assert!(false, "unexpected error: {}", other),
                    }
                }
            }
        }
    }

    #[test]
    fn any_options_are_used_or_refused_by_name(
        tolerance in any::<f64>(), degree in 0usize..9, min in any::<f64>(), max in any::<f64>(),
        gamma in any::<f64>(), taper in any::<f64>(),
    ) {
        let options = FitOptions { tolerance, degree, width: [min, max], gamma, taper: Some(taper), ..FitOptions::DEFAULT };
        let samples = samples_from_flat(&[0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 50.0, 20.0, 0.5, 0.0, 0.0, 10.0]).unwrap();
        match fit_stroke(&samples, &options) {
            Ok(fit) => assert_valid(&fit.stroke),
            Err(FitError::Option { option, .. }) => {
                prop_assert!(["tolerance", "degree", "width", "gamma", "taper"].contains(&option));
            }
            Err(other) => prop_assert!(false, "unexpected error: {}", other),
        }
    }
}
