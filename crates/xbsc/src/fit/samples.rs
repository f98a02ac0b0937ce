//! Input samples: what a pen, a finger or a mouse reports, read from a samples file or from a
//! flat array of numbers, and checked with errors that name their place (`samples[3].x: …`),
//! the same way a scene file's errors do.

use crate::scene::json::{self, Json};
use crate::scene::read::{field_path, index_path, Reader};
use crate::scene::validate::show;
use crate::scene::{SceneError, SceneErrors, MAX_COORDINATE};

/// The most samples one stroke may have: at 240 samples a second, over an hour of drawing.
pub const MAX_SAMPLES: usize = 1_000_000;

/// The numbers a sample takes in a flat array ([`samples_from_flat`]): `x`, `y`, `pressure`,
/// `tiltX`, `tiltY`, `time`.
pub const FLAT_SAMPLE_LEN: usize = 6;

/// One input sample, in canvas pixels, as a `PointerEvent` reports it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    pub x: f64,
    pub y: f64,
    /// How hard the pen presses, `0..=1`.
    pub pressure: Option<f64>,
    /// The pen's tilt in degrees, `-90..=90`: `tiltX` positive toward +x (right), `tiltY`
    /// positive toward +y (down on screen), as in a `PointerEvent`.
    pub tilt_x: Option<f64>,
    pub tilt_y: Option<f64>,
    /// Milliseconds, from any origin; never decreasing along the stroke.
    pub time: Option<f64>,
}

impl Sample {
    pub fn new(x: f64, y: f64) -> Sample {
        Sample {
            x,
            y,
            ..Sample::default()
        }
    }

    pub fn with_pressure(self, pressure: f64) -> Sample {
        Sample {
            pressure: Some(pressure),
            ..self
        }
    }

    pub fn with_tilt(self, tilt_x: f64, tilt_y: f64) -> Sample {
        Sample {
            tilt_x: Some(tilt_x),
            tilt_y: Some(tilt_y),
            ..self
        }
    }

    pub fn with_time(self, time: f64) -> Sample {
        Sample {
            time: Some(time),
            ..self
        }
    }
}

const DOCUMENT_FIELDS: &[&str] = &["samples"];
const SAMPLE_FIELDS: &[&str] = &["x", "y", "pressure", "tiltX", "tiltY", "time"];

/// Reads a samples file, `{"samples": [{"x": .., "y": .., "pressure": .., "tiltX": ..,
/// "tiltY": .., "time": ..}, …]}` (only `x` and `y` required), and checks it with
/// [`validate_samples`].
///
/// On failure, every error found, each naming its place (`samples[3].x`), with the scene
/// reader's rules: unknown and repeated fields, wrong types and missing fields are errors.
pub fn read_samples(text: &str) -> Result<Vec<Sample>, SceneErrors> {
    let tree =
        json::parse(text).map_err(|message| SceneErrors::single(SceneError::new("", message)))?;
    let mut reader = Reader::default();
    let samples = read_document(&mut reader, &tree);
    let mut errors = std::mem::take(&mut reader.errors);
    if let Some(samples) = &samples {
        errors.extend(
            validate_samples(samples)
                .into_iter()
                .filter(|error| reader.keeps(error)),
        );
    }
    match SceneErrors::from_vec(errors) {
        Some(errors) => Err(errors),
        None => Ok(samples.unwrap_or_default()),
    }
}

fn read_document(reader: &mut Reader, tree: &Json) -> Option<Vec<Sample>> {
    let object = reader.object(tree, "", "a samples file", DOCUMENT_FIELDS)?;
    let list = reader.required(&object, "", "samples")?;
    let Json::Array(items) = list else {
        reader.fail_expected("samples", "an array of samples", list);
        return None;
    };
    Some(
        items
            .iter()
            .enumerate()
            .map(|(i, item)| read_sample(reader, item, &index_path("samples", i)))
            .collect(),
    )
}

fn read_sample(reader: &mut Reader, value: &Json, path: &str) -> Sample {
    let mut sample = Sample::default();
    let Some(object) = reader.object(value, path, "a sample", SAMPLE_FIELDS) else {
        return sample;
    };
    if let Some(x) = reader.required(&object, path, "x") {
        sample.x = reader.number(x, &field_path(path, "x"));
    }
    if let Some(y) = reader.required(&object, path, "y") {
        sample.y = reader.number(y, &field_path(path, "y"));
    }
    let mut optional = |name: &str| {
        object
            .get(name)
            .map(|value| reader.number(value, &field_path(path, name)))
    };
    sample.pressure = optional("pressure");
    sample.tilt_x = optional("tiltX");
    sample.tilt_y = optional("tiltY");
    sample.time = optional("time");
    sample
}

/// Samples from a flat array of [`FLAT_SAMPLE_LEN`] numbers a sample, `[x, y, pressure,
/// tiltX, tiltY, time, …]`, where NaN in an optional place means "not given": the layout the
/// editor sends through the wasm facade. Any `f64` is accepted here; [`validate_samples`] (run
/// by the fitter) says what is wrong with the values.
pub fn samples_from_flat(values: &[f64]) -> Result<Vec<Sample>, SceneErrors> {
    if !values.len().is_multiple_of(FLAT_SAMPLE_LEN) {
        return Err(SceneErrors::single(SceneError::new(
            "samples",
            format!(
                "expected {FLAT_SAMPLE_LEN} numbers a sample (x, y, pressure, tiltX, tiltY, time), got {} numbers",
                values.len()
            ),
        )));
    }
    let given = |v: f64| (!v.is_nan()).then_some(v);
    Ok(values
        .chunks_exact(FLAT_SAMPLE_LEN)
        .map(|s| Sample {
            x: s[0],
            y: s[1],
            pressure: given(s[2]),
            tilt_x: given(s[3]),
            tilt_y: given(s[4]),
            time: given(s[5]),
        })
        .collect())
}

/// Every error in the values of `samples`, in order: none at all or more than
/// [`MAX_SAMPLES`]; a coordinate that is not finite or beyond [`MAX_COORDINATE`]; a pressure
/// outside `0..=1`; a tilt outside `-90..=90` degrees; a time that is not finite or goes
/// backwards.
pub fn validate_samples(samples: &[Sample]) -> Vec<SceneError> {
    let mut errors = Vec::new();
    if samples.is_empty() {
        errors.push(SceneError::new(
            "samples",
            "no samples: a stroke needs at least one",
        ));
        return errors;
    }
    if samples.len() > MAX_SAMPLES {
        errors.push(SceneError::new(
            "samples",
            format!(
                "at most {MAX_SAMPLES} samples a stroke, got {}",
                samples.len()
            ),
        ));
        return errors;
    }
    let mut last_time: Option<(f64, usize)> = None;
    for (i, sample) in samples.iter().enumerate() {
        let path = index_path("samples", i);
        for (name, value) in [("x", sample.x), ("y", sample.y)] {
            if !(value.is_finite() && value.abs() <= MAX_COORDINATE) {
                errors.push(SceneError::new(
                    field_path(&path, name),
                    format!(
                        "coordinate must be a finite number with |{name}| <= {}, got {}",
                        show(MAX_COORDINATE),
                        show(value)
                    ),
                ));
            }
        }
        if let Some(pressure) = sample.pressure {
            if !(0.0..=1.0).contains(&pressure) {
                errors.push(SceneError::new(
                    field_path(&path, "pressure"),
                    format!(
                        "pressure must be a number from 0 to 1, got {}",
                        show(pressure)
                    ),
                ));
            }
        }
        for (name, tilt) in [("tiltX", sample.tilt_x), ("tiltY", sample.tilt_y)] {
            if let Some(tilt) = tilt {
                if !(-90.0..=90.0).contains(&tilt) {
                    errors.push(SceneError::new(
                        field_path(&path, name),
                        format!(
                            "tilt must be a number of degrees from -90 to 90, got {}",
                            show(tilt)
                        ),
                    ));
                }
            }
        }
        if let Some(time) = sample.time {
            if !time.is_finite() {
                errors.push(SceneError::new(
                    field_path(&path, "time"),
                    format!(
                        "time must be a finite number of milliseconds, got {}",
                        show(time)
                    ),
                ));
                continue;
            }
            if let Some((before, j)) = last_time {
                if time < before {
                    errors.push(SceneError::new(
                        field_path(&path, "time"),
                        format!(
                            "time must not go backwards: {} ms after {} ms at samples[{j}]",
                            show(time),
                            show(before)
                        ),
                    ));
                }
            }
            last_time = Some((time, i));
        }
    }
    errors
}

#[cfg(test)]
mod tests {
    use super::*;

    fn messages(text: &str) -> Vec<String> {
        read_samples(text)
            .unwrap_err()
            .errors()
            .iter()
            .map(|e| e.to_string())
            .collect()
    }

    #[test]
    fn reads_required_and_optional_fields() {
        let samples = read_samples(
            r#"{"samples": [{"x": 1, "y": 2}, {"x": 3.5, "y": -4, "pressure": 0.5, "tiltX": -30, "tiltY": 10, "time": 16}]}"#,
        )
        .unwrap();
        assert_eq!(samples[0], Sample::new(1.0, 2.0));
        assert_eq!(
            samples[1],
            Sample::new(3.5, -4.0)
                .with_pressure(0.5)
                .with_tilt(-30.0, 10.0)
                .with_time(16.0)
        );
    }

    #[test]
    fn every_error_names_its_place() {
        let errors = messages(
            r#"{"samples": [{"x": 1, "y": 2}, {"x": 1, "y": 2}, {"x": 1, "y": 2},
                {"y": 2, "pressure": 1.5}, {"x": "a", "y": 2, "tilt": 3}, {"x": 1, "y": 2, "y": 3}]}"#,
        );
        assert_eq!(
            errors,
            [
                "samples[3].x: missing required field `x`",
                "samples[4].tilt: unknown field `tilt` in a sample (did you mean `tiltX`?); expected one of: x, y, pressure, tiltX, tiltY, time",
                "samples[4].x: expected a number, got a string \"a\"",
                "samples[5].y: field `y` is given more than once",
                "samples[3].pressure: pressure must be a number from 0 to 1, got 1.5",
            ]
        );
        assert_eq!(
            messages(r#"{"samples": []}"#),
            ["samples: no samples: a stroke needs at least one"]
        );
        assert_eq!(
            messages(r#"{"points": []}"#)[0],
            "points: unknown field `points` in a samples file; expected one of: samples"
        );
        assert!(messages("[1,")[0].starts_with("not valid JSON"));
        assert_eq!(
            messages(r#"{"samples": [{"x": 1, "y": 2, "time": 5}, {"x": 2, "y": 2, "time": 4}]}"#),
            ["samples[1].time: time must not go backwards: 4 ms after 5 ms at samples[0]"]
        );
    }

    #[test]
    fn flat_arrays_read_nan_as_absent_and_any_value_is_checked() {
        let nan = f64::NAN;
        let samples =
            samples_from_flat(&[1.0, 2.0, nan, nan, nan, nan, 3.0, 4.0, 0.5, 10.0, nan, 7.0])
                .unwrap();
        assert_eq!(samples[0], Sample::new(1.0, 2.0));
        assert_eq!(samples[1].pressure, Some(0.5));
        assert_eq!(samples[1].tilt_x, Some(10.0));
        assert_eq!(samples[1].tilt_y, None);
        assert!(samples_from_flat(&[1.0; 7]).is_err());
        let bad =
            samples_from_flat(&[nan, f64::INFINITY, 2.0, 95.0, -95.0, f64::INFINITY]).unwrap();
        let paths: Vec<String> = validate_samples(&bad).into_iter().map(|e| e.path).collect();
        assert_eq!(
            paths,
            [
                "samples[0].x",
                "samples[0].y",
                "samples[0].pressure",
                "samples[0].tiltX",
                "samples[0].tiltY",
                "samples[0].time"
            ]
        );
    }
}
