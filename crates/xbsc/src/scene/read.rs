//! Reading a scene file: JSON text to a validated [`Scene`].
//!
//! Two passes, so that one run reports every error. The first walks the JSON tree and reports
//! what the JSON itself gets wrong (unknown, duplicate and missing fields, wrong types, bad
//! colours and names); where a value is wrong it puts a placeholder in the model and
//! remembers the path. The second is [`validate_scene`] on that model; its errors at or under a
//! remembered path are dropped, being about placeholders rather than about the file.

use super::error::echo;
use super::json::{self, Json};
use super::validate::{document_order, validate_scene};
use super::{
    Canvas, Cap, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, OutlineMode, Scene,
    SceneError, SceneErrors, Stroke, ANIMATION_VERSION, DEFAULT_DEGREE, FORMAT_NAME,
    FORMAT_VERSION, MAX_DEGREE, MAX_FILE_BYTES, MAX_POINTS_PER_STROKE, MAX_STROKES, MIN_DEGREE,
    MIN_FORMAT_VERSION,
};
use std::borrow::Cow;
use std::collections::HashSet;
use std::fmt::{self, Display};

pub(super) fn read_scene(text: &str) -> Result<Scene, SceneErrors> {
    if text.len() > MAX_FILE_BYTES {
        return Err(SceneErrors::single(SceneError::new(
            "",
            format!(
                "the text is {} bytes; a scene file may be at most {MAX_FILE_BYTES} bytes ({} MiB)",
                text.len(),
                MAX_FILE_BYTES >> 20
            ),
        )));
    }
    let tree =
        json::parse(text).map_err(|message| SceneErrors::single(SceneError::new("", message)))?;
    let mut reader = Reader::default();
    let scene = reader.scene(&tree);
    let mut errors = std::mem::take(&mut reader.errors);
    errors.extend(
        validate_scene(&scene)
            .into_iter()
            .filter(|error| reader.keeps(error)),
    );
    // Group by stroke, keeping each group's order: the reader's errors, then the validator's.
    errors.sort_by_key(|error| document_order(&error.path));
    match SceneErrors::from_vec(errors) {
        Some(errors) => Err(errors),
        None => Ok(scene),
    }
}

#[cfg(test)]
/// Whether `path` is `prefix` or lies under it (`a.b[1]` lies under `a.b` and under `a`, not
/// under `a.bc`); everything lies under the empty path.
fn is_within(path: &str, prefix: &str) -> bool {
    prefix.is_empty()
        || path == prefix
        || (path.starts_with(prefix)
            && matches!(path.as_bytes().get(prefix.len()), Some(b'.') | Some(b'[')))
}

/// `path` and every path it lies under (see [`is_within`]), longest first, down to the empty
/// path: `a.b[1]`, `a.b`, `a`, ``.
fn path_prefixes(path: &str) -> impl Iterator<Item = &str> {
    let cuts = path
        .char_indices()
        .filter(|&(_, c)| c == '.' || c == '[')
        .map(|(i, _)| i)
        .rev();
    std::iter::once(path)
        .chain(cuts.map(move |i| &path[..i]))
        .chain((!path.is_empty()).then_some(""))
}

/// `path.name`, or `path["odd name"]` for a name that is not an identifier (cut to a bounded
/// length, see [`echo`]).
pub(crate) fn field_path(path: &str, name: &str) -> String {
    let is_identifier = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '$')
        && !name.starts_with(|c: char| c.is_ascii_digit());
    if !is_identifier || name.chars().count() > super::MAX_ECHO_CHARS {
        let quoted = serde_json::to_string(&echo(name)).unwrap_or_default();
        format!("{path}[{quoted}]")
    } else if path.is_empty() {
        name.to_owned()
    } else {
        format!("{path}.{name}")
    }
}

pub(crate) fn index_path(path: &str, index: usize) -> String {
    format!("{path}[{index}]")
}

/// A place in the document (`strokes[3].points[1].x`), written out only when an error names it:
/// a scene of ten thousand strokes has half a million places and, mostly, no error.
#[derive(Clone, Copy)]
pub(crate) enum Place<'a> {
    /// The field `name` of the place `owner` (written as [`field_path`] writes it).
    Field(&'a dyn Display, &'a str),
    /// The item `index` of the array at the place `owner`.
    Item(&'a dyn Display, usize),
}

impl Display for Place<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Place::Field(owner, name) => f.write_str(&field_path(&owner.to_string(), name)),
            Place::Item(owner, index) => write!(f, "{owner}[{index}]"),
        }
    }
}

/// The fields of one JSON object, looked up by name (the first occurrence; later ones have been
/// reported as duplicates).
pub(crate) struct Object<'a> {
    fields: &'a [(Cow<'a, str>, Json<'a>)],
}

impl<'a> Object<'a> {
    pub(crate) fn get(&self, name: &str) -> Option<&'a Json<'a>> {
        self.fields
            .iter()
            .find(|(key, _)| key == name)
            .map(|(_, value)| value)
    }
}

const SCENE_FIELDS: &[&str] = &[
    "$schema",
    "format",
    "version",
    "canvas",
    "strokes",
    "animation",
];
const CANVAS_FIELDS: &[&str] = &["width", "height", "background", "diffusion"];
const STROKE_FIELDS: &[&str] = &[
    "id",
    "parent",
    "hidden",
    "locked",
    "degree",
    "colorMode",
    "outlineMode",
    "caps",
    "points",
];
const CAPS_FIELDS: &[&str] = &["start", "end"];
const CAP_FIELDS: &[&str] = &["shape", "length", "points"];
const POINT_FIELDS: &[&str] = &["x", "y", "r", "color", "outer"];

const CAP_SHAPES: &[&str] = &["round", "flat", "point", "custom"];

#[derive(Default)]
pub(crate) struct Reader {
    pub(crate) errors: Vec<SceneError>,
    /// Paths whose value was wrong and replaced by a placeholder in the model.
    pub(crate) replaced: HashSet<String>,
    /// Paths whose own check depends on a replaced value elsewhere (a stroke's point count on
    /// its degree), so that the validator's verdict on them means nothing.
    unchecked: HashSet<String>,
}

impl Reader {
    /// Whether a validator's `error` still means something: it is not about a value the reader
    /// replaced by a placeholder (or anything under one), nor a check that depends on one.
    /// Linear in the number of errors: each looks up its own path's prefixes.
    pub(crate) fn keeps(&self, error: &SceneError) -> bool {
        !path_prefixes(&error.path).any(|prefix| self.replaced.contains(prefix))
            && !self.unchecked.contains(&error.path)
    }

    pub(crate) fn fail(&mut self, path: &(impl Display + ?Sized), message: impl Into<String>) {
        let path = path.to_string();
        self.errors.push(SceneError::new(path.as_str(), message));
        self.replaced.insert(path);
    }

    pub(crate) fn fail_expected(
        &mut self,
        path: &(impl Display + ?Sized),
        expected: &str,
        found: &Json,
    ) {
        let found = match found {
            Json::Null => "null".to_owned(),
            Json::Array(_) | Json::Object(_) => found.kind().to_owned(),
            _ => format!("{} {}", found.kind(), found.excerpt()),
        };
        self.fail(path, format!("expected {expected}, got {found}"));
    }

    /// Checks that `value` is an object whose fields are all in `known`, each given once.
    pub(crate) fn object<'a>(
        &mut self,
        value: &'a Json<'a>,
        path: &(impl Display + ?Sized),
        what: &str,
        known: &[&str],
    ) -> Option<Object<'a>> {
        let Json::Object(fields) = value else {
            self.fail_expected(path, &format!("{what} (an object)"), value);
            return None;
        };
        // Which known fields were seen: linear however many fields the object has.
        let mut seen = vec![false; known.len()];
        for (key, _) in fields {
            // Written out only for an error: most objects have none.
            let key_path = || Place::Field(&path, key);
            match known.iter().position(|name| name == key) {
                None => {
                    let hint = match closest_name(key, known) {
                        Some(name) => format!(" (did you mean `{name}`?)"),
                        None => String::new(),
                    };
                    self.fail(
                        &key_path(),
                        format!(
                            "unknown field `{}` in {what}{hint}; expected one of: {}",
                            // Control characters escaped: a message is one line.
                            echo(key).escape_debug(),
                            known.join(", ")
                        ),
                    );
                }
                Some(k) if seen[k] => {
                    self.fail(
                        &key_path(),
                        format!("field `{key}` is given more than once"),
                    );
                }
                Some(k) => seen[k] = true,
            }
        }
        Some(Object { fields })
    }

    pub(crate) fn required<'a>(
        &mut self,
        object: &Object<'a>,
        path: &(impl Display + ?Sized),
        name: &str,
    ) -> Option<&'a Json<'a>> {
        let value = object.get(name);
        if value.is_none() {
            self.fail(
                &Place::Field(&path, name),
                format!("missing required field `{name}`"),
            );
        }
        value
    }

    /// A number, or 0 as a placeholder.
    pub(crate) fn number(&mut self, value: &Json, path: &(impl Display + ?Sized)) -> f64 {
        match value {
            Json::Number(n) => *n,
            _ => {
                self.fail_expected(path, "a number", value);
                0.0
            }
        }
    }

    pub(crate) fn string<'a>(
        &mut self,
        value: &'a Json,
        path: &(impl Display + ?Sized),
    ) -> Option<&'a str> {
        match value {
            Json::String(text) => Some(text),
            _ => {
                self.fail_expected(path, "a string", value);
                None
            }
        }
    }

    /// `true` or `false`; `false` as a placeholder.
    fn boolean(&mut self, value: &Json, path: &(impl Display + ?Sized)) -> bool {
        match value {
            Json::Bool(b) => *b,
            _ => {
                self.fail_expected(path, "true or false", value);
                false
            }
        }
    }

    /// A colour, or black as a placeholder.
    pub(crate) fn color(&mut self, value: &Json, path: &(impl Display + ?Sized)) -> Color {
        let parsed = match value {
            Json::String(text) => Color::from_hex(text),
            _ => None,
        };
        parsed.unwrap_or_else(|| {
            self.fail_expected(path, "a colour \"#rrggbb\" or \"#rrggbbaa\"", value);
            Color::BLACK
        })
    }

    /// One of the names in `options`, or `None` (reported).
    pub(crate) fn name<T: Copy>(
        &mut self,
        value: &Json,
        path: &(impl Display + ?Sized),
        options: &[(&str, T)],
    ) -> Option<T> {
        let found = match value {
            Json::String(text) => options
                .iter()
                .find(|(name, _)| name == text)
                .map(|(_, v)| *v),
            _ => None,
        };
        if found.is_none() {
            let names: Vec<String> = options
                .iter()
                .map(|(name, _)| format!("\"{name}\""))
                .collect();
            self.fail_expected(path, &format!("one of {}", names.join(", ")), value);
        }
        found
    }

    /// An array of exactly two items read by `item`; placeholders when it is not one.
    pub(crate) fn pair<T: Clone>(
        &mut self,
        value: &Json,
        path: &(impl Display + ?Sized),
        items: &str,
        placeholder: T,
        mut item: impl FnMut(&mut Self, &Json, &Place<'_>) -> T,
    ) -> [T; 2] {
        match value {
            Json::Array(values) if values.len() == 2 => [
                item(self, &values[0], &Place::Item(&path, 0)),
                item(self, &values[1], &Place::Item(&path, 1)),
            ],
            Json::Array(values) => {
                let count = values.len();
                let noun = if count == 1 { "item" } else { "items" };
                self.fail(
                    path,
                    format!("expected an array of 2 {items}, got {count} {noun}"),
                );
                [placeholder.clone(), placeholder]
            }
            _ => {
                self.fail_expected(path, &format!("an array of 2 {items}"), value);
                [placeholder.clone(), placeholder]
            }
        }
    }

    fn scene(&mut self, value: &Json) -> Scene {
        let mut scene = Scene {
            canvas: placeholder_canvas(),
            strokes: Vec::new(),
            animation: None,
        };
        let Some(object) = self.object(value, "", "a scene", SCENE_FIELDS) else {
            return scene;
        };
        if let Some(schema) = object.get("$schema") {
            self.string(schema, "$schema");
        }
        if let Some(format) = self.required(&object, "", "format") {
            if format != &Json::String(FORMAT_NAME.into()) {
                self.fail_expected(
                    "format",
                    &format!("\"{FORMAT_NAME}\" (this is not an XBSC scene file)"),
                    format,
                );
            }
        }
        let mut version_read = None;
        if let Some(version) = self.required(&object, "", "version") {
            let versions = format!("{MIN_FORMAT_VERSION} to {FORMAT_VERSION}");
            match version {
                Json::Number(n)
                    if n.fract() == 0.0
                        && (f64::from(MIN_FORMAT_VERSION)..=f64::from(FORMAT_VERSION))
                            .contains(n) =>
                {
                    version_read = Some(*n as u32)
                }
                Json::Number(n) => self.fail(
                    "version",
                    format!("unsupported version {n}; this reader reads versions {versions}"),
                ),
                _ => self.fail_expected(
                    "version",
                    &format!("a version number ({versions})"),
                    version,
                ),
            }
        }
        if let Some(canvas) = self.required(&object, "", "canvas") {
            scene.canvas = self.canvas(canvas, "canvas");
        }
        if let Some(strokes) = self.required(&object, "", "strokes") {
            match strokes {
                Json::Array(items) if items.len() > MAX_STROKES => self.fail(
                    "strokes",
                    too_many(items.len(), "strokes", "a scene", MAX_STROKES),
                ),
                Json::Array(items) => {
                    scene.strokes = items
                        .iter()
                        .enumerate()
                        .map(|(i, item)| self.stroke(item, &Place::Item(&"strokes", i)))
                        .collect();
                }
                _ => self.fail_expected("strokes", "an array of strokes", strokes),
            }
        }
        if let Some(animation) = object.get("animation") {
            match version_read {
                Some(version) if version < ANIMATION_VERSION => self.fail(
                    "animation",
                    format!(
                        "an animation needs version {ANIMATION_VERSION} or later; this file says version {version} (see docs/FORMAT.md, \"Versions\")"
                    ),
                ),
                _ => scene.animation = Some(self.animation(animation, "animation")),
            }
        }
        scene
    }

    fn canvas(&mut self, value: &Json, path: &str) -> Canvas {
        let mut canvas = placeholder_canvas();
        let Some(object) = self.object(value, path, "the canvas", CANVAS_FIELDS) else {
            return canvas;
        };
        if let Some(width) = self.required(&object, path, "width") {
            canvas.width = self.number(width, &field_path(path, "width"));
        }
        if let Some(height) = self.required(&object, path, "height") {
            canvas.height = self.number(height, &field_path(path, "height"));
        }
        if let Some(background) = object.get("background") {
            canvas.background = self.color(background, &field_path(path, "background"));
        }
        if let Some(diffusion) = object.get("diffusion") {
            let options = [
                ("strokes", DiffusionExtent::Strokes),
                ("canvas", DiffusionExtent::Canvas),
            ];
            canvas.diffusion = self
                .name(diffusion, &field_path(path, "diffusion"), &options)
                .unwrap_or_default();
        }
        canvas
    }

    fn stroke(&mut self, value: &Json, path: &Place<'_>) -> Stroke {
        let mut stroke = Stroke {
            id: String::new(),
            degree: DEFAULT_DEGREE,
            color_mode: ColorMode::default(),
            outline_mode: OutlineMode::default(),
            caps: Caps::default(),
            points: Vec::new(),
            parent: None,
            hidden: false,
            locked: false,
        };
        let Some(object) = self.object(value, path, "a stroke", STROKE_FIELDS) else {
            // Without this the placeholder would also fail "needs at least 4 points".
            stroke.degree = MIN_DEGREE;
            stroke.points = vec![placeholder_point(); MIN_DEGREE + 1];
            return stroke;
        };
        if let Some(id) = self.required(&object, path, "id") {
            stroke.id = self
                .string(id, &Place::Field(path, "id"))
                .unwrap_or_default()
                .to_owned();
        }
        match object.get("parent") {
            None | Some(Json::Null) => {}
            Some(parent) => {
                stroke.parent = self
                    .string(parent, &Place::Field(path, "parent"))
                    .map(str::to_owned)
            }
        }
        if let Some(hidden) = object.get("hidden") {
            stroke.hidden = self.boolean(hidden, &Place::Field(path, "hidden"));
        }
        if let Some(locked) = object.get("locked") {
            stroke.locked = self.boolean(locked, &Place::Field(path, "locked"));
        }
        if let Some(degree) = object.get("degree") {
            let errors_before = self.errors.len();
            stroke.degree = self.degree(degree, &Place::Field(path, "degree"));
            if self.errors.len() > errors_before {
                self.unchecked
                    .insert(Place::Field(path, "points").to_string());
            }
        }
        if let Some(mode) = object.get("colorMode") {
            let options = [("linear", ColorMode::Linear), ("radial", ColorMode::Radial)];
            stroke.color_mode = self
                .name(mode, &Place::Field(path, "colorMode"), &options)
                .unwrap_or_default();
        }
        if let Some(mode) = object.get("outlineMode") {
            let options = [
                ("exact", OutlineMode::Exact),
                ("offset", OutlineMode::Offset),
            ];
            stroke.outline_mode = self
                .name(mode, &Place::Field(path, "outlineMode"), &options)
                .unwrap_or_default();
        }
        if let Some(caps) = object.get("caps") {
            stroke.caps = self.caps(caps, &Place::Field(path, "caps"));
        }
        if let Some(points) = self.required(&object, path, "points") {
            let points_path = Place::Field(path, "points");
            match points {
                Json::Array(items) if items.len() > MAX_POINTS_PER_STROKE => {
                    self.fail(
                        &points_path,
                        too_many(
                            items.len(),
                            "control points",
                            "a stroke",
                            MAX_POINTS_PER_STROKE,
                        ),
                    );
                    // Without this the placeholder would also fail "needs at least N points".
                    self.unchecked.insert(points_path.to_string());
                }
                Json::Array(items) => {
                    stroke.points = items
                        .iter()
                        .enumerate()
                        .map(|(i, item)| self.point(item, &Place::Item(&points_path, i)))
                        .collect();
                }
                _ => self.fail_expected(&points_path, "an array of control points", points),
            }
        }
        stroke
    }

    /// A whole number, checked against the range here only when it could not be a `usize`;
    /// the validator checks `MIN_DEGREE..=MAX_DEGREE`. The placeholder is the smallest degree.
    fn degree(&mut self, value: &Json, path: &Place<'_>) -> usize {
        match value {
            Json::Number(n) if n.fract() == 0.0 && (0.0..=1e9).contains(n) => *n as usize,
            Json::Number(n) => {
                self.fail(
                    path,
                    format!(
                        "degree must be a whole number from {MIN_DEGREE} to {MAX_DEGREE}, got {n}"
                    ),
                );
                MIN_DEGREE
            }
            _ => {
                self.fail_expected(
                    path,
                    &format!("a whole number from {MIN_DEGREE} to {MAX_DEGREE}"),
                    value,
                );
                MIN_DEGREE
            }
        }
    }

    fn caps(&mut self, value: &Json, path: &Place<'_>) -> Caps {
        let mut caps = Caps::default();
        let Some(object) = self.object(value, path, "the caps", CAPS_FIELDS) else {
            return caps;
        };
        if let Some(start) = object.get("start") {
            caps.start = self.cap(start, &Place::Field(path, "start"));
        }
        if let Some(end) = object.get("end") {
            caps.end = self.cap(end, &Place::Field(path, "end"));
        }
        caps
    }

    fn cap(&mut self, value: &Json, path: &Place<'_>) -> Cap {
        let Some(object) = self.object(value, path, "a cap", CAP_FIELDS) else {
            return Cap::Round;
        };
        let shape_path = Place::Field(path, "shape");
        let shape = match self.required(&object, path, "shape") {
            Some(Json::String(name)) if CAP_SHAPES.contains(&name.as_ref()) => name.as_ref(),
            Some(Json::String(name)) => {
                let hint = closest_name(name, CAP_SHAPES)
                    .map(|s| format!(" (did you mean \"{s}\"?)"))
                    .unwrap_or_default();
                self.fail(
                    &shape_path,
                    format!(
                        "unknown cap shape \"{}\"{hint}; expected one of: {}",
                        echo(name),
                        CAP_SHAPES.join(", ")
                    ),
                );
                return Cap::Round;
            }
            Some(other) => {
                self.fail_expected(
                    &shape_path,
                    "a cap shape (round, flat, point or custom)",
                    other,
                );
                return Cap::Round;
            }
            None => return Cap::Round,
        };
        for (field, owner) in [("length", "point"), ("points", "custom")] {
            if shape != owner && object.get(field).is_some() {
                self.fail(
                    &Place::Field(path, field),
                    format!("field `{field}` belongs to shape \"{owner}\", not to \"{shape}\""),
                );
            }
        }
        match shape {
            "flat" => Cap::Flat,
            "point" => {
                let length = match object.get("length") {
                    Some(length) => self.number(length, &Place::Field(path, "length")),
                    None => Cap::DEFAULT_POINT_LENGTH,
                };
                Cap::Point { length }
            }
            "custom" => {
                let points_path = Place::Field(path, "points");
                let points = match self.required(&object, path, "points") {
                    Some(Json::Array(items)) => items
                        .iter()
                        .enumerate()
                        .map(|(i, item)| {
                            self.pair(
                                item,
                                &Place::Item(&points_path, i),
                                "numbers [u, v]",
                                0.0,
                                |reader, v, p| reader.number(v, p),
                            )
                        })
                        .collect(),
                    Some(other) => {
                        self.fail_expected(&points_path, "an array of [u, v] points", other);
                        Vec::new()
                    }
                    None => Vec::new(),
                };
                Cap::Custom { points }
            }
            _ => Cap::Round,
        }
    }

    fn point(&mut self, value: &Json, path: &Place<'_>) -> ControlPoint {
        let mut point = placeholder_point();
        let Some(object) = self.object(value, path, "a control point", POINT_FIELDS) else {
            return point;
        };
        if let Some(x) = self.required(&object, path, "x") {
            point.x = self.number(x, &Place::Field(path, "x"));
        }
        if let Some(y) = self.required(&object, path, "y") {
            point.y = self.number(y, &Place::Field(path, "y"));
        }
        if let Some(r) = self.required(&object, path, "r") {
            point.r = self.pair(
                r,
                &Place::Field(path, "r"),
                "radii (side 1, side 2)",
                0.0,
                |reader, v, p| reader.number(v, p),
            );
        }
        if let Some(color) = self.required(&object, path, "color") {
            point.color = self.pair(
                color,
                &Place::Field(path, "color"),
                "colours (side 1, side 2)",
                Color::BLACK,
                |reader, v, p| reader.color(v, p),
            );
        }
        if let Some(outer) = object.get("outer") {
            point.outer = self.pair(
                outer,
                &Place::Field(path, "outer"),
                "colours or nulls (side 1, side 2)",
                None,
                |reader, v, p| match v {
                    Json::Null => None,
                    _ => Some(reader.color(v, p)),
                },
            );
        }
        point
    }
}

/// `got 150000 strokes; a scene may have at most 100000`.
pub(crate) fn too_many(count: usize, items: &str, owner: &str, limit: usize) -> String {
    format!("{owner} may have at most {limit} {items}, got {count}")
}

fn placeholder_canvas() -> Canvas {
    Canvas {
        width: 1.0,
        height: 1.0,
        background: Color::WHITE,
        diffusion: DiffusionExtent::default(),
    }
}

fn placeholder_point() -> ControlPoint {
    ControlPoint {
        x: 0.0,
        y: 0.0,
        r: [0.0; 2],
        color: [Color::BLACK; 2],
        outer: [None; 2],
    }
}

/// The known name a misspelt one most likely meant: the same letters ignoring case, `_` and
/// `-`, or at most two edits away.
pub(crate) fn closest_name<'a>(name: &str, known: &[&'a str]) -> Option<&'a str> {
    let normalise = |s: &str| {
        s.chars()
            .filter(|c| *c != '_' && *c != '-')
            .collect::<String>()
            .to_lowercase()
    };
    // Levenshtein distance is at least the difference in length: a long name is near nothing.
    let longest = known.iter().map(|k| k.len()).max().unwrap_or(0);
    if name.len() > 2 * longest + 2 {
        return None;
    }
    let wanted = normalise(name);
    if let Some(exact) = known.iter().find(|k| normalise(k) == wanted) {
        return Some(exact);
    }
    known
        .iter()
        .map(|k| (edit_distance(&wanted, &normalise(k)), *k))
        .filter(|(distance, _)| *distance <= 2)
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, k)| k)
}

/// Levenshtein distance, by characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut current = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != *cb);
            current[j + 1] = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
        }
        previous = current;
    }
    previous[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_nest_at_segment_boundaries_only() {
        assert!(is_within(
            "strokes[1].points[2].r[0]",
            "strokes[1].points[2]"
        ));
        assert!(is_within("strokes[1].points", "strokes[1].points"));
        assert!(is_within("canvas.width", ""));
        assert!(!is_within("strokes[1].pointsy", "strokes[1].points"));
        assert!(!is_within("strokes[10]", "strokes[1]"));
        assert!(!is_within("strokes", "strokes[1]"));
    }

    fn scene_with_strokes(strokes: &str) -> String {
        format!(
            r#"{{"format": "xbsc", "version": 1, "canvas": {{"width": 10, "height": 10}}, "strokes": [{strokes}]}}"#
        )
    }

    #[test]
    fn a_text_over_the_size_limit_is_refused_naming_the_limit_and_the_size() {
        let text = " ".repeat(MAX_FILE_BYTES + 1);
        let errors = read_scene(&text).unwrap_err();
        let message = errors.to_string();
        assert_eq!(errors.len(), 1);
        assert!(
            message.contains(&format!("{} bytes", MAX_FILE_BYTES + 1)),
            "{message}"
        );
        assert!(
            message.contains(&format!("at most {MAX_FILE_BYTES} bytes (64 MiB)")),
            "{message}"
        );
    }

    #[test]
    fn too_many_strokes_or_points_is_one_error_naming_the_limit() {
        let strokes = vec!["1"; MAX_STROKES + 1].join(",");
        let errors = read_scene(&scene_with_strokes(&strokes)).unwrap_err();
        assert_eq!(errors.len(), 1, "{errors}");
        assert_eq!(errors.errors()[0].path, "strokes");
        assert!(
            errors.to_string().contains(&format!(
                "at most {MAX_STROKES} strokes, got {}",
                MAX_STROKES + 1
            )),
            "{errors}"
        );
        let points = vec!["1"; MAX_POINTS_PER_STROKE + 1].join(",");
        let stroke = format!(r#"{{"id": "a", "points": [{points}]}}"#);
        let errors = read_scene(&scene_with_strokes(&stroke)).unwrap_err();
        assert_eq!(errors.len(), 1, "{errors}");
        assert_eq!(errors.errors()[0].path, "strokes[0].points");
        assert!(
            errors.to_string().contains("at most 10000 control points"),
            "{errors}"
        );
    }

    #[test]
    fn many_wrong_strokes_are_each_reported_once_and_the_report_is_bounded() {
        // Each empty stroke misses its id and its points; the validator's "id must not be
        // empty" on the placeholder is about the placeholder and dropped.
        let strokes = vec!["{}"; 30_000].join(",");
        let errors = read_scene(&scene_with_strokes(&strokes)).unwrap_err();
        assert_eq!(errors.len(), crate::scene::MAX_REPORTED_ERRORS);
        assert_eq!(errors.len() + errors.omitted(), 60_000);
        assert_eq!(errors.errors()[0].path, "strokes[0].id");
        assert_eq!(errors.errors()[1].path, "strokes[0].points");
        let strokes = vec!["1"; 100_000].join(",");
        let errors = read_scene(&scene_with_strokes(&strokes)).unwrap_err();
        assert_eq!(errors.len() + errors.omitted(), 100_000);
        assert!(errors.to_string().ends_with("and 99900 more errors"));
    }

    #[test]
    fn a_long_unknown_field_name_is_echoed_cut() {
        let name = "q".repeat(1 << 20);
        let text = format!(
            r#"{{"format": "xbsc", "version": 1, "canvas": {{"width": 10, "height": 10, "{name}": 1}}, "strokes": []}}"#
        );
        let message = read_scene(&text).unwrap_err().to_string();
        assert!(message.len() < 1000, "{} bytes", message.len());
        assert!(message.contains("unknown field `qqq"), "{message}");
        assert!(message.contains('…'), "{message}");
    }

    #[test]
    fn prefixes_are_the_paths_a_path_lies_under() {
        let prefixes: Vec<&str> = path_prefixes("strokes[1].points[2].r[0]").collect();
        assert_eq!(
            prefixes,
            [
                "strokes[1].points[2].r[0]",
                "strokes[1].points[2].r",
                "strokes[1].points[2]",
                "strokes[1].points",
                "strokes[1]",
                "strokes",
                ""
            ]
        );
        for prefix in &prefixes {
            assert!(is_within("strokes[1].points[2].r[0]", prefix));
        }
        assert_eq!(path_prefixes("").collect::<Vec<_>>(), [""]);
    }

    #[test]
    fn field_paths_quote_names_that_are_not_identifiers() {
        assert_eq!(field_path("", "canvas"), "canvas");
        assert_eq!(field_path("canvas", "width"), "canvas.width");
        assert_eq!(field_path("", "$schema"), "$schema");
        assert_eq!(field_path("canvas", "my size"), "canvas[\"my size\"]");
        assert_eq!(field_path("canvas", "2x"), "canvas[\"2x\"]");
        assert_eq!(field_path("canvas", ""), "canvas[\"\"]");
    }

    #[test]
    fn suggestions_find_near_misses_only() {
        let known = STROKE_FIELDS;
        assert_eq!(closest_name("colour_mode", known), Some("colorMode"));
        assert_eq!(closest_name("ColorMode", known), Some("colorMode"));
        assert_eq!(closest_name("point", known), Some("points"));
        assert_eq!(closest_name("degre", known), Some("degree"));
        assert_eq!(closest_name("width", known), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("same", "same"), 0);
    }
}
