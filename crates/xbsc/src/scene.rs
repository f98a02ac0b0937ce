//! The scene model: what a scene file holds once it has been parsed and validated.
//!
//! A model read with [`Scene::from_json_str`] has passed validation (see `docs/FORMAT.md`), so
//! geometry code may rely on it: finite coordinates within [`MAX_COORDINATE`], radii in
//! `0..=MAX_RADIUS`, at least `degree + 1` control points, `degree` in
//! `MIN_DEGREE..=MAX_DEGREE`, unique non-empty ids and an acyclic `parent` relation. A model
//! built in code can be checked the same way with [`Scene::validate`].

pub(crate) mod error;
pub(crate) mod json;
pub(crate) mod read;
pub(crate) mod validate;
mod write;

pub use error::{echo, SceneError, SceneErrors};

/// The value of the `format` field of every scene file.
pub const FORMAT_NAME: &str = "xbsc";
/// The version of the scene format this crate writes, and the newest it reads.
pub const FORMAT_VERSION: u32 = 2;
/// The oldest version this crate reads: a version 1 file reads exactly as it always did.
pub const MIN_FORMAT_VERSION: u32 = 1;
/// The version that added `animation` (version 2 is version 1 plus `animation`).
pub const ANIMATION_VERSION: u32 = 2;

/// The smallest and largest B-spline degree a stroke may have.
pub const MIN_DEGREE: usize = 1;
pub const MAX_DEGREE: usize = 5;
/// The degree of a stroke that does not give one (the paper's default, cubic).
pub const DEFAULT_DEGREE: usize = 3;
/// The fewest control points a stroke of `degree` may have: a clamped B-spline of degree `p`
/// needs `p + 1`.
pub const fn minimum_points(degree: usize) -> usize {
    degree + 1
}
/// The largest `|x|` and `|y|` of a control point, in canvas pixels.
pub const MAX_COORDINATE: f64 = 1e6;
/// The largest radius, in canvas pixels.
pub const MAX_RADIUS: f64 = 1e5;
/// The largest canvas width and height, in pixels; the diffusion solver holds a few floats a
/// pixel, so this bounds its memory to about a gigabyte.
pub const MAX_CANVAS_SIZE: f64 = 8192.0;
/// The largest `length` of a pointed cap, in units of the mean end radius.
pub const MAX_CAP_LENGTH: f64 = 100.0;
/// The largest `|u|` and `|v|` of a custom cap point, in units of the end radii.
pub const MAX_CAP_COORDINATE: f64 = 100.0;
/// The most points a custom cap may have.
pub const MAX_CAP_POINTS: usize = 64;
/// The largest scene file read, in bytes (64 MiB). The limit is checked before the text is
/// parsed: a larger text is refused whole.
pub const MAX_FILE_BYTES: usize = 64 << 20;
/// The most JSON values (every number, string, array, object, ... at any depth) a scene file may
/// hold, counted while it is parsed so that the tree built from it stays within a few hundred
/// megabytes. A control point is 9 values.
pub const MAX_JSON_VALUES: usize = 4_000_000;
/// The most strokes a scene may have.
pub const MAX_STROKES: usize = 100_000;
/// The most control points a stroke may have. The outline and the area of a stroke take time
/// and memory in proportion to its points; freehand strokes are fitted to far fewer.
pub const MAX_POINTS_PER_STROKE: usize = 10_000;
/// The most errors a [`SceneErrors`] lists; the rest are counted (`and K more errors`).
pub const MAX_REPORTED_ERRORS: usize = 100;
/// The most characters of a value from the file (a name, an id, a colour) echoed in a message;
/// a longer one is cut and ends with `…`.
pub const MAX_ECHO_CHARS: usize = 40;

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

    /// Reads `#rrggbb` (opaque) or `#rrggbbaa`, hex digits in either case.
    pub fn from_hex(text: &str) -> Option<Color> {
        let digits = text.strip_prefix('#')?;
        if !(digits.len() == 6 || digits.len() == 8)
            || !digits.bytes().all(|b| b.is_ascii_hexdigit())
        {
            return None;
        }
        let channel = |i: usize| u8::from_str_radix(&digits[i..i + 2], 16).ok();
        let alpha = if digits.len() == 8 { channel(6)? } else { 255 };
        Some(Color::rgba(channel(0)?, channel(2)?, channel(4)?, alpha))
    }

    /// `#rrggbb` when opaque, `#rrggbbaa` otherwise, lower case.
    pub fn to_hex(&self) -> String {
        if self.a == 255 {
            format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
        } else {
            format!("#{:02x}{:02x}{:02x}{:02x}", self.r, self.g, self.b, self.a)
        }
    }
}

/// The drawing surface, in canvas pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    pub width: f64,
    pub height: f64,
    pub background: Color,
    /// Where the diffused colours show.
    pub diffusion: DiffusionExtent,
}

/// Where a diffused render shows the diffused colours.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DiffusionExtent {
    /// Inside the strokes only; the canvas background elsewhere.
    #[default]
    Strokes,
    /// Over the whole canvas, the look of Orzan et al.'s diffusion-curve images.
    Canvas,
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
    /// A tip `length` times the end radius beyond the end of the skeleton (the mean of the two
    /// sides' end radii), on the line of the skeleton's end tangent.
    Point { length: f64 },
    /// A curve in the end's local frame (see `docs/FORMAT.md`), so that it follows the stroke.
    /// Each point is `[u, v]`: `u` along the outward end tangent in units of the mean end
    /// radius; `v` toward side 1 in units of side 1's end radius when positive, toward side 2
    /// in units of side 2's end radius when negative. The cap is the clamped B-spline through
    /// side 1's envelope end, these points and side 2's envelope end.
    Custom { points: Vec<[f64; 2]> },
}

impl Cap {
    /// The default `length` of a pointed cap.
    pub const DEFAULT_POINT_LENGTH: f64 = 1.0;

    /// The name of the shape as the format spells it.
    pub fn shape_name(&self) -> &'static str {
        match self {
            Cap::Round => "round",
            Cap::Flat => "flat",
            Cap::Point { .. } => "point",
            Cap::Custom { .. } => "custom",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Caps {
    pub start: Cap,
    pub end: Cap,
}

impl Default for Caps {
    fn default() -> Self {
        Caps {
            start: Cap::Round,
            end: Cap::Round,
        }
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
    /// Hidden: kept in the file, not drawn; every render leaves it out.
    pub hidden: bool,
    /// Locked in the editor against canvas edits; no effect on geometry or renders.
    pub locked: bool,
}

impl Stroke {
    /// The stroke as JSON, exactly as [`Scene::to_json_string`] writes it inside `strokes`.
    pub fn to_json_string(&self) -> String {
        write::write_stroke(self)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub canvas: Canvas,
    pub strokes: Vec<Stroke>,
    /// Keys on a timeline (format version 2); `None` for a still scene.
    pub animation: Option<crate::animation::Animation>,
}

impl Scene {
    /// Reads and validates a scene file (format version 1 or 2, `docs/FORMAT.md`).
    ///
    /// On failure, every error found, each naming where it is (`strokes[2].points[1].r[0]`);
    /// nothing is repaired or guessed.
    /// A text longer than [`MAX_FILE_BYTES`], or holding more than [`MAX_JSON_VALUES`] values, is
    /// refused with one error naming the limit; a leading UTF-8 byte-order mark is skipped.
    pub fn from_json_str(text: &str) -> Result<Scene, SceneErrors> {
        read::read_scene(text)
    }

    /// Writes the scene as pretty-printed JSON that [`Scene::from_json_str`] reads back to an
    /// equal scene. Optional fields at their defaults are left out; `degree` is always written.
    /// A number that is not finite (only possible in a model that fails validation) is written
    /// as `null`, which the reader rejects.
    pub fn to_json_string(&self) -> String {
        write::write_scene(self)
    }

    /// The same JSON as [`Scene::to_json_string`] on one line (`{ "format": "xbsc", ... }`),
    /// for a program to read: faster to write, and as fast to parse.
    pub fn to_json_compact(&self) -> String {
        write::write_scene_compact(self)
    }

    /// Checks everything the format requires of a model that JSON cannot express by itself:
    /// ranges, point counts, ids and parents. For a model built or changed in code.
    pub fn validate(&self) -> Result<(), SceneErrors> {
        match SceneErrors::from_vec(validate::validate_scene(self)) {
            Some(errors) => Err(errors),
            None => Ok(()),
        }
    }

    /// The strokes that are markings inside another stroke.
    pub fn markings(&self) -> impl Iterator<Item = &Stroke> {
        self.strokes.iter().filter(|stroke| stroke.parent.is_some())
    }

    /// For each stroke, the index of its parent: the first stroke with the parent's id, `None`
    /// for a stroke that is not a marking or whose parent is missing. Linear in the strokes
    /// (one hash map of the ids), so that deep chains of markings cost no more than flat ones.
    pub fn parent_indices(&self) -> Vec<Option<usize>> {
        let mut index_of: std::collections::HashMap<&str, usize> =
            std::collections::HashMap::with_capacity(self.strokes.len());
        for (i, stroke) in self.strokes.iter().enumerate() {
            index_of.entry(stroke.id.as_str()).or_insert(i);
        }
        self.strokes
            .iter()
            .map(|stroke| {
                stroke
                    .parent
                    .as_deref()
                    .and_then(|parent| index_of.get(parent).copied())
            })
            .collect()
    }

    /// The stroke with this id, if any.
    pub fn stroke(&self, id: &str) -> Option<&Stroke> {
        self.strokes.iter().find(|stroke| stroke.id == id)
    }
}
