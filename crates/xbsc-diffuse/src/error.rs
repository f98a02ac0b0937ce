use std::fmt;

/// Why a diffusion problem could not be built or solved. Each message names what is wrong and
/// where.
#[derive(Clone, Debug, PartialEq)]
pub enum DiffuseError {
    /// Width or height is zero.
    ZeroSize { width: u32, height: u32 },
    /// More pixels than [`crate::MAX_PIXELS`]; refused before anything is allocated.
    TooLarge {
        width: u32,
        height: u32,
        max_pixels: u64,
    },
    /// The channel count is not 3 (RGB) or 4 (RGBA).
    Channels { channels: usize },
    /// No pixel is fixed, so the Laplace equation has no unique solution.
    NoFixedPixels,
    /// A fixed value is NaN or infinite.
    NonFiniteValue { x: u32, y: u32, channel: usize },
    /// A warm start (or another buffer) has the wrong length.
    Length {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// A warm-start value is NaN or infinite.
    NonFiniteWarmStart { x: u32, y: u32, channel: usize },
    /// An RGBA image (the constraints' own, or the buffer a picture is written to) does not
    /// match its stated size.
    ImageSize {
        width: u32,
        height: u32,
        bytes: usize,
    },
    /// The solver was built for another grid than the constraints given to it.
    GridMismatch {
        solver: (u32, u32, usize),
        constraints: (u32, u32, usize),
    },
    /// An option is out of range (the message names it).
    Options(String),
    /// The buffers could not be allocated.
    OutOfMemory { bytes: usize },
    /// A failure of the solver itself, not of its input (a bug: please report it).
    Internal(&'static str),
}

impl fmt::Display for DiffuseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DiffuseError::ZeroSize { width, height } => {
                write!(
                    f,
                    "grid size {width}x{height}: width and height must be at least 1"
                )
            }
            DiffuseError::TooLarge {
                width,
                height,
                max_pixels,
            } => write!(
                f,
                "grid size {width}x{height} has {} pixels, more than the maximum of {max_pixels}",
                u64::from(*width) * u64::from(*height)
            ),
            DiffuseError::Channels { channels } => {
                write!(
                    f,
                    "{channels} colour channels: only 3 (RGB) or 4 (RGBA) are supported"
                )
            }
            DiffuseError::NoFixedPixels => write!(
                f,
                "no fixed pixel: the diffusion needs at least one pixel of known colour \
                 (in a constraint image, one pixel with alpha 255)"
            ),
            DiffuseError::NonFiniteValue { x, y, channel } => {
                write!(
                    f,
                    "fixed pixel ({x}, {y}) channel {channel} is not a finite number"
                )
            }
            DiffuseError::Length {
                what,
                expected,
                got,
            } => {
                write!(f, "{what} has {got} values, expected {expected}")
            }
            DiffuseError::NonFiniteWarmStart { x, y, channel } => {
                write!(
                    f,
                    "warm start at pixel ({x}, {y}) channel {channel} is not a finite number"
                )
            }
            DiffuseError::ImageSize {
                width,
                height,
                bytes,
            } => write!(
                f,
                "an RGBA image of {width}x{height} pixels needs {} bytes, got {bytes}",
                u64::from(*width) * u64::from(*height) * 4
            ),
            DiffuseError::GridMismatch {
                solver,
                constraints,
            } => write!(
                f,
                "solver built for {}x{} with {} channels, constraints are {}x{} with {} channels",
                solver.0, solver.1, solver.2, constraints.0, constraints.1, constraints.2
            ),
            DiffuseError::Options(message) => write!(f, "solve options: {message}"),
            DiffuseError::Internal(message) => write!(f, "internal error: {message}"),
            DiffuseError::OutOfMemory { bytes } => {
                let gib = *bytes as f64 / f64::from(1u32 << 30);
                write!(
                    f,
                    "out of memory: could not allocate {gib:.2} GiB ({bytes} bytes) for the \
                     diffusion solver's grids"
                )
            }
        }
    }
}

impl std::error::Error for DiffuseError {}
