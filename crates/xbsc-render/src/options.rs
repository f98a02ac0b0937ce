//! What a render is asked for: the mode, the output size and the tolerances.

use crate::image::check_size;
use crate::RenderError;
use std::fmt;
use std::str::FromStr;
pub use xbsc_diffuse::SolveOptions;

/// Which picture of a scene to make.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum RenderMode {
    /// The construction view of the paper's Fig. 8: skeleton, envelopes, caps and control points.
    Outline,
    /// Each stroke filled with its colours interpolated along and across it.
    Flat,
    /// The envelopes and caps as diffusion curves, the colours solved by the Laplace equation.
    #[default]
    Diffuse,
}

impl RenderMode {
    pub const ALL: [RenderMode; 3] = [RenderMode::Outline, RenderMode::Flat, RenderMode::Diffuse];

    pub fn name(self) -> &'static str {
        match self {
            RenderMode::Outline => "outline",
            RenderMode::Flat => "flat",
            RenderMode::Diffuse => "diffuse",
        }
    }
}

impl fmt::Display for RenderMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for RenderMode {
    type Err = RenderError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        RenderMode::ALL
            .into_iter()
            .find(|mode| mode.name() == text)
            .ok_or_else(|| {
                RenderError::Options(format!(
                    "unknown mode {text:?}; expected outline, flat or diffuse"
                ))
            })
    }
}

/// How large the output is, relative to the scene's canvas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OutputSize {
    /// Output pixels per canvas pixel.
    Scale(f64),
    /// The output width in pixels; the height keeps the canvas's aspect ratio.
    Width(u32),
}

impl Default for OutputSize {
    fn default() -> Self {
        OutputSize::Scale(1.0)
    }
}

/// The options of a render. Public fields; start from [`RenderOptions::DEFAULT`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    pub size: OutputSize,
    /// The largest distance, in output pixels, between a curve and the polyline drawn for it.
    /// Default 0.1 px; the cost of the geometry grows as `1 / sqrt(tolerance)`.
    pub tolerance: f64,
    /// How far the diffuse mode solves (see [`SolveOptions`]; its defaults).
    pub solve: SolveOptions,
}

impl RenderOptions {
    pub const DEFAULT: RenderOptions = RenderOptions {
        size: OutputSize::Scale(1.0),
        tolerance: 0.1,
        solve: SolveOptions::DEFAULT,
    };

    pub fn with_size(self, size: OutputSize) -> RenderOptions {
        RenderOptions { size, ..self }
    }

    pub fn with_scale(self, scale: f64) -> RenderOptions {
        self.with_size(OutputSize::Scale(scale))
    }

    pub fn with_width(self, width: u32) -> RenderOptions {
        self.with_size(OutputSize::Width(width))
    }

    pub fn with_tolerance(self, tolerance: f64) -> RenderOptions {
        RenderOptions { tolerance, ..self }
    }

    pub fn with_solve(self, solve: SolveOptions) -> RenderOptions {
        RenderOptions { solve, ..self }
    }

    /// Checks the option values that do not depend on the scene (the solver checks its own).
    pub fn check(&self) -> Result<(), RenderError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(RenderError::Options(format!(
                "tolerance must be a positive number of pixels, not {}",
                self.tolerance
            )));
        }
        Ok(())
    }
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions::DEFAULT
    }
}

/// The map from canvas coordinates to output pixels: `pixel = scale × canvas`, y down, the
/// canvas's top-left at the output's top-left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    pub width: u32,
    pub height: u32,
    pub scale: f64,
}

impl Viewport {
    /// The output size for a canvas of `canvas_width × canvas_height`: each side is the scaled
    /// side rounded to the nearest pixel. Errors, before anything is allocated, when a side
    /// would be zero or the image too large (see [`check_size`]).
    pub fn new(
        canvas_width: f64,
        canvas_height: f64,
        size: OutputSize,
    ) -> Result<Viewport, RenderError> {
        if !(canvas_width.is_finite()
            && canvas_height.is_finite()
            && canvas_width > 0.0
            && canvas_height > 0.0)
        {
            return Err(RenderError::Size(format!(
                "the canvas is {canvas_width}x{canvas_height}; both sides must be positive"
            )));
        }
        let scale = match size {
            OutputSize::Scale(scale) => {
                if !(scale.is_finite() && scale > 0.0) {
                    return Err(RenderError::Size(format!(
                        "scale must be a positive number, not {scale}"
                    )));
                }
                scale
            }
            OutputSize::Width(0) => {
                return Err(RenderError::Size(
                    "width must be at least 1 pixel".to_string(),
                ))
            }
            OutputSize::Width(width) => f64::from(width) / canvas_width,
        };
        let width = (canvas_width * scale).round();
        let height = (canvas_height * scale).round();
        // Compare as floats first: a huge scale must not wrap when cast.
        let limit = f64::from(crate::image::MAX_SIDE);
        if width > limit || height > limit {
            return Err(RenderError::Size(format!(
                "scale {scale} gives a {width}x{height} pixel image; at most {} pixels a side are allowed",
                crate::image::MAX_SIDE
            )));
        }
        let (width, height) = (width as u32, height as u32);
        check_size(width, height)?;
        Ok(Viewport {
            width,
            height,
            scale,
        })
    }

    /// The tolerance in canvas units that gives `pixels` in the output.
    pub fn canvas_tolerance(&self, pixels: f64) -> f64 {
        pixels / self.scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_parse_by_name() {
        for mode in RenderMode::ALL {
            assert_eq!(mode.name().parse::<RenderMode>().unwrap(), mode);
        }
        assert!("wire".parse::<RenderMode>().is_err());
    }

    #[test]
    fn width_keeps_aspect() {
        let v = Viewport::new(700.0, 350.0, OutputSize::Width(1400)).unwrap();
        assert_eq!((v.width, v.height, v.scale), (1400, 700, 2.0));
    }

    #[test]
    fn scale_rounds_sides() {
        let v = Viewport::new(100.0, 33.0, OutputSize::Scale(1.5)).unwrap();
        assert_eq!((v.width, v.height), (150, 50));
    }

    #[test]
    fn zero_and_huge_sizes_are_errors() {
        assert!(Viewport::new(100.0, 100.0, OutputSize::Scale(0.0)).is_err());
        assert!(Viewport::new(100.0, 100.0, OutputSize::Scale(-1.0)).is_err());
        assert!(Viewport::new(100.0, 100.0, OutputSize::Scale(f64::NAN)).is_err());
        assert!(
            Viewport::new(100.0, 100.0, OutputSize::Scale(0.001)).is_err(),
            "rounds to 0x0"
        );
        assert!(Viewport::new(100.0, 100.0, OutputSize::Scale(1e30)).is_err());
        assert!(
            Viewport::new(100.0, 100.0, OutputSize::Scale(100.0)).is_err(),
            "10000^2 > 2^26 pixels"
        );
        assert!(Viewport::new(100.0, 100.0, OutputSize::Width(0)).is_err());
        assert!(Viewport::new(1000.0, 1.0, OutputSize::Width(20000)).is_err());
    }

    #[test]
    fn bad_options_are_named() {
        let error = RenderOptions::DEFAULT
            .with_tolerance(0.0)
            .check()
            .unwrap_err();
        assert!(error.to_string().contains("tolerance"));
        assert!(RenderOptions::DEFAULT.check().is_ok());
    }
}
