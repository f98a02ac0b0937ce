//! Freehand drawing for the editor's Pen tool: the samples cross as one `Float64Array`, six
//! numbers a sample (`x, y, pressure, tiltX, tiltY, time`, NaN where the pen gave none); the
//! options as JSON; the stroke comes back in the scene format's JSON.

use serde::Deserialize;
use wasm_bindgen::prelude::*;
use xbsc::fit::{samples_from_flat, FitOptions, PressureMode};
use xbsc::Color;

/// The Pen tool's settings (JSON, camelCase): see `FitRequest` in `web/src/core/types.ts`.
#[derive(Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
struct FitRequest {
    tolerance: f64,
    degree: usize,
    /// `[MIN, MAX]` full width in pixels.
    width: [f64; 2],
    gamma: f64,
    pressure: PressureName,
    /// `null` for the mode's default.
    taper: Option<f64>,
    /// The inner colours of side 1 and side 2.
    colors: [String; 2],
    /// The new stroke's id.
    id: String,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum PressureName {
    Pen,
    Speed,
    None,
}

/// The options and the id of a request. Errors are plain strings here (a `JsError` needs a
/// JavaScript host), so that the native tests can run this.
fn options(request_json: &str) -> Result<(FitOptions, String), String> {
    let request: FitRequest =
        serde_json::from_str(request_json).map_err(|e| format!("fit request: {e}"))?;
    let color = |text: &str| {
        Color::from_hex(text).ok_or_else(|| {
            format!("fit request: colors: expected \"#rrggbb\" or \"#rrggbbaa\", got {text:?}")
        })
    };
    let options = FitOptions {
        tolerance: request.tolerance,
        degree: request.degree,
        width: request.width,
        gamma: request.gamma,
        pressure: match request.pressure {
            PressureName::Pen => PressureMode::Pen,
            PressureName::Speed => PressureMode::Speed,
            PressureName::None => PressureMode::Constant,
        },
        taper: request.taper,
        colors: [color(&request.colors[0])?, color(&request.colors[1])?],
        ..FitOptions::DEFAULT
    };
    if request.id.is_empty() {
        return Err("fit request: id must not be empty".to_owned());
    }
    Ok((options, request.id))
}

/// Fits the samples into one stroke (the pen-up fit).
///
/// Returns `{"stroke": STROKE, "stats": {"samples", "controlPoints", "maxErrorPx",
/// "rmsErrorPx", "maxRadiusErrorPx", "toleranceMet", "dot"}}`, the stroke as the scene format
/// writes it. Throws with every error naming its sample (`samples[3].x: …`) or the option.
#[wasm_bindgen(js_name = fitStroke)]
pub fn fit_stroke(samples: &[f64], request_json: &str) -> Result<String, JsError> {
    fit_stroke_json(samples, request_json).map_err(|e| JsError::new(&e))
}

pub(crate) fn fit_stroke_json(samples: &[f64], request_json: &str) -> Result<String, String> {
    let (options, id) = options(request_json)?;
    let samples = samples_from_flat(samples).map_err(|e| e.to_string())?;
    let mut fit = xbsc::fit::fit_stroke(&samples, &options).map_err(|e| e.to_string())?;
    fit.stroke.id = id;
    let stats = fit.stats;
    Ok(format!(
        "{{\"stroke\": {}, \"stats\": {}}}",
        fit.stroke.to_json_string().trim_end(),
        serde_json::json!({
            "samples": stats.samples,
            "controlPoints": stats.control_points,
            "maxErrorPx": stats.max_error_px,
            "rmsErrorPx": stats.rms_error_px,
            "maxRadiusErrorPx": stats.max_radius_error_px,
            "toleranceMet": stats.tolerance_met,
            "dot": stats.dot,
        })
    ))
}

/// The cheap stroke to draw while the pen moves ([`xbsc::fit::preview_stroke`]), as the scene
/// format writes a stroke.
#[wasm_bindgen(js_name = previewStroke)]
pub fn preview_stroke(samples: &[f64], request_json: &str) -> Result<String, JsError> {
    preview_stroke_json(samples, request_json).map_err(|e| JsError::new(&e))
}

pub(crate) fn preview_stroke_json(samples: &[f64], request_json: &str) -> Result<String, String> {
    let (options, id) = options(request_json)?;
    let samples = samples_from_flat(samples).map_err(|e| e.to_string())?;
    let mut stroke = xbsc::fit::preview_stroke(&samples, &options).map_err(|e| e.to_string())?;
    stroke.id = id;
    Ok(stroke.to_json_string())
}
