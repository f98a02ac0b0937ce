use std::fmt;

/// Why a render or an export failed. Each message names what is wrong and where.
#[derive(Clone, Debug, PartialEq)]
pub enum RenderError {
    /// The requested output size is zero, too large, or does not match the pixels given.
    Size(String),
    /// Reading or writing a PNG failed.
    Png(String),
    /// A stroke's geometry could not be built (the message names the stroke).
    Geometry(String),
    /// An SVG could not be read back: not XML, or no scene in its metadata.
    Svg(String),
    /// A diffusion-curve XML file could not be read.
    Xml(String),
    /// The scene embedded in an SVG, or given as text, is not a valid scene.
    Scene(String),
    /// The diffusion problem could not be built or solved.
    Diffusion(String),
    /// The option values are out of range (the message names the option).
    Options(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Size(message) => write!(f, "bad image size: {message}"),
            RenderError::Png(message) => write!(f, "PNG: {message}"),
            RenderError::Geometry(message) => write!(f, "geometry: {message}"),
            RenderError::Svg(message) => write!(f, "SVG: {message}"),
            RenderError::Xml(message) => write!(f, "diffusion-curve XML: {message}"),
            RenderError::Scene(message) => write!(f, "scene: {message}"),
            RenderError::Diffusion(message) => write!(f, "diffusion: {message}"),
            RenderError::Options(message) => write!(f, "render options: {message}"),
        }
    }
}

impl std::error::Error for RenderError {}
