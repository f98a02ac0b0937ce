use std::fmt;

use crate::orzan::OrzanError;
use xbsc::SceneErrors;
use xbsc_diffuse::DiffuseError;

/// Why a render or an export failed. Each message names what is wrong and where; the errors of
/// the scene reader, the diffusion-curve reader and the solver are kept as they are, as the
/// [`source`](std::error::Error::source).
#[derive(Clone, Debug, PartialEq)]
pub enum RenderError {
    /// The requested output size is zero, too large, or does not match the pixels given.
    Size(String),
    /// Reading or writing a PNG failed.
    Png(String),
    /// An SVG could not be read back: not XML, or no scene in its metadata.
    Svg(String),
    /// A diffusion-curve XML file could not be read.
    Xml(OrzanError),
    /// The scene embedded in an SVG is not a valid scene.
    Scene(SceneErrors),
    /// The diffusion problem could not be built or solved.
    Diffusion(DiffuseError),
    /// The option values are out of range (the message names the option).
    Options(String),
    /// The caller's memory allowance refused the solve (the message gives the estimate and
    /// the limit; see [`crate::DiffusionProblem::new_within`]).
    Memory(String),
    /// A flat edit session ([`crate::flat::FlatEdit`]) was asked for what it was not made for
    /// (the message names the stroke or the pixels).
    Edit(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Size(message) => write!(f, "bad image size: {message}"),
            RenderError::Png(message) => write!(f, "PNG: {message}"),
            RenderError::Svg(message) => write!(f, "SVG: {message}"),
            RenderError::Xml(error) => write!(f, "diffusion-curve XML: {error}"),
            RenderError::Scene(errors) => {
                write!(f, "the scene in the SVG's metadata is not valid:\n{errors}")
            }
            RenderError::Diffusion(error) => write!(f, "diffusion: {error}"),
            RenderError::Options(message) => write!(f, "render options: {message}"),
            RenderError::Memory(message) => f.write_str(message),
            RenderError::Edit(message) => write!(f, "flat edit: {message}"),
        }
    }
}

impl std::error::Error for RenderError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            RenderError::Xml(error) => Some(error),
            RenderError::Scene(errors) => Some(errors),
            RenderError::Diffusion(error) => Some(error),
            RenderError::Size(_) | RenderError::Png(_) | RenderError::Svg(_) => None,
            RenderError::Options(_) | RenderError::Memory(_) | RenderError::Edit(_) => None,
        }
    }
}

impl From<DiffuseError> for RenderError {
    fn from(error: DiffuseError) -> Self {
        RenderError::Diffusion(error)
    }
}

impl From<OrzanError> for RenderError {
    fn from(error: OrzanError) -> Self {
        RenderError::Xml(error)
    }
}

impl From<SceneErrors> for RenderError {
    fn from(errors: SceneErrors) -> Self {
        RenderError::Scene(errors)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error;

    #[test]
    fn the_causes_are_kept_as_the_source() {
        let error = RenderError::from(DiffuseError::NoFixedPixels);
        let source = error.source().expect("a source");
        assert_eq!(source.to_string(), DiffuseError::NoFixedPixels.to_string());
        assert!(error.to_string().starts_with("diffusion: no fixed pixel"));
        let xml = RenderError::from(OrzanError {
            line: Some(3),
            message: "no curves".into(),
        });
        assert_eq!(xml.to_string(), "diffusion-curve XML: line 3: no curves");
        assert!(xml.source().is_some());
        assert!(RenderError::Size("zero".into()).source().is_none());
    }
}
