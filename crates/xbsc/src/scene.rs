//! The scene model: what a scene file holds once it has been parsed and validated.
//!
//! Every value here has passed validation (see `docs/FORMAT.md`), so geometry code may rely on
//! it: finite coordinates, radii in `0..=MAX_RADIUS`, at least `degree + 1` control points,
//! `degree` in `1..=5`, unique ids and an acyclic `parent` relation.

/// An sRGB colour with straight (not premultiplied) alpha, 8 bits a channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Color {
    pub r: u8,
    pub g: u8,
    pub b: u8,
    pub a: u8,
}

impl Color {
    pub const WHITE: Color = Color::rgb(255, 255, 255);
    pub const BLACK: Color = Color::rgb(0, 0, 0);

    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color { r, g, b, a: 255 }
    }

    pub const fn rgba(r: u8, g: u8, b: u8, a: u8) -> Color {
        Color { r, g, b, a }
    }
}

/// The drawing surface, in canvas pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    pub width: f64,
    pub height: f64,
    pub background: Color,
}

/// How colours spread across a stroke, from side 1 to side 2 (the paper's φ).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColorMode {
    /// By position between the two envelopes.
    #[default]
    Linear,
    /// By distance from the skeleton: the mean of the two colours on the skeleton, each side's
    /// own colour on its envelope.
    Radial,
}

/// How an envelope is computed from the skeleton and a side's radius.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OutlineMode {
    /// The envelope of the family of disks, which accounts for how fast the radius changes.
    #[default]
    Exact,
    /// The plain normal offset `c(t) ± r(t) n(t)`.
    Offset,
}

/// The shape of one end of a stroke (the paper's cap functions h¹ and h²).
#[derive(Clone, Debug, PartialEq)]
pub enum Cap {
    /// A half-disk; with unequal radii, a curve whose radius moves smoothly from one side's to
    /// the other's, tangent to both envelopes.
    Round,
    /// The straight segment between the two envelope ends.
    Flat,
    /// A tip `length` times the end radius beyond the end of the skeleton.
    Point { length: f64 },
    /// A curve in the end's local frame (see `docs/FORMAT.md`), so that it follows the stroke.
    Custom { points: Vec<[f64; 2]> },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Caps {
    pub start: Cap,
    pub end: Cap,
}

impl Default for Caps {
    fn default() -> Self {
        Caps { start: Cap::Round, end: Cap::Round }
    }
}

/// One control point: a position, two radii, two inner colours and two optional outer colours.
/// Index 0 is side 1 (on the left when walking from the first control point to the last, as
/// seen on screen with y pointing down), index 1 is side 2.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlPoint {
    pub x: f64,
    pub y: f64,
    pub r: [f64; 2],
    pub color: [Color; 2],
    pub outer: [Option<Color>; 2],
}

#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    pub id: String,
    pub degree: usize,
    pub color_mode: ColorMode,
    pub outline_mode: OutlineMode,
    pub caps: Caps,
    pub points: Vec<ControlPoint>,
    /// The id of the stroke this one is a marking inside of.
    pub parent: Option<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub canvas: Canvas,
    pub strokes: Vec<Stroke>,
}
