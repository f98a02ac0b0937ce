//! The freehand fitter: samples as the editor sends them (a flat array of `f64`, through
//! `samples_from_flat`), fitted by `fit_stroke` and previewed by `preview_stroke`. Never a
//! panic; bad samples or options are the error that names them; a fitted stroke is a valid
//! scene stroke with the asked degree, finite statistics, and within the tolerance when it says
//! so.
#![no_main]

use libfuzzer_sys::fuzz_target;
use xbsc::fit::{preview_stroke, samples_from_flat, validate_samples, FLAT_SAMPLE_LEN};
use xbsc::{fit_stroke, Canvas, Color, DiffusionExtent, FitError, Scene};
use xbsc_fuzz::FuzzSamples;

fuzz_target!(|input: FuzzSamples| {
    let FuzzSamples { flat, options } = input;
    let samples = match samples_from_flat(&flat) {
        Ok(samples) => samples,
        Err(errors) => {
            assert!(!flat.len().is_multiple_of(FLAT_SAMPLE_LEN), "{errors}");
            return;
        }
    };
    assert_eq!(samples.len() * FLAT_SAMPLE_LEN, flat.len());
    let bad_samples = !validate_samples(&samples).is_empty();
    let bad_options = options.check().is_err();
    let fit = fit_stroke(&samples, &options);
    let preview = preview_stroke(&samples, &options);
    for result in [fit.as_ref().map(|f| &f.stroke), preview.as_ref()] {
        match result {
            Err(FitError::Option { .. }) => assert!(bad_options),
            Err(FitError::Samples(_)) => assert!(bad_samples && !bad_options),
            // A control point beyond the coordinate range, for samples at its edge.
            Err(FitError::InvalidStroke(_)) => assert!(!bad_samples && !bad_options),
            Err(FitError::Singular) => panic!("singular fit: {samples:?} {options:?}"),
            Ok(stroke) => {
                assert!(!bad_samples && !bad_options);
                let scene = Scene {
                    canvas: Canvas {
                        width: 100.0,
                        height: 100.0,
                        background: Color::WHITE,
                        diffusion: DiffusionExtent::Strokes,
                    },
                    strokes: vec![stroke.clone()],
                    animation: None,
                };
                assert!(scene.validate().is_ok(), "{stroke:?}");
            }
        }
    }
    // A tap previews as its dot; anything else as a degree-1 stroke.
    if let (Ok(fit), Ok(preview)) = (&fit, &preview) {
        if fit.stats.dot {
            assert_eq!(preview, &fit.stroke);
        } else {
            assert_eq!(preview.degree, 1);
        }
    }
    if let Ok(fit) = fit {
        let stats = fit.stats;
        assert_eq!(fit.stroke.degree, options.degree);
        assert_eq!(stats.samples, samples.len());
        assert_eq!(stats.control_points, fit.stroke.points.len());
        assert!(stats.control_points <= xbsc::fit::MAX_FIT_POINTS.max(options.degree + 1));
        for error in [
            stats.max_error_px,
            stats.rms_error_px,
            stats.max_radius_error_px,
        ] {
            assert!(error.is_finite() && error >= 0.0, "{stats:?}");
        }
        assert!(stats.rms_error_px <= stats.max_error_px * (1.0 + 1e-12) + 1e-300);
        if stats.tolerance_met {
            assert!(stats.max_error_px <= options.tolerance, "{stats:?}");
            assert!(stats.max_radius_error_px <= options.tolerance, "{stats:?}");
        }
    }
});
