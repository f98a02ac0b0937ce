//! A JSON tree that keeps what `serde_json::Value` drops: the order of an object's fields and
//! any field given twice, so that the reader can report duplicates instead of silently keeping
//! the last one, and the writer can put fields in a readable order.

use super::error::echo;
use super::MAX_JSON_VALUES;
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use std::borrow::Cow;
use std::cell::Cell;
use std::fmt;

/// Strings and field names borrow from the text read where they can (those without escapes,
/// nearly all), so that reading a scene of ten thousand strokes does not allocate a third of a
/// million small strings.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Json<'a> {
    Null,
    Bool(bool),
    Number(f64),
    String(Cow<'a, str>),
    Array(Vec<Json<'a>>),
    /// Fields in document order, duplicates kept.
    Object(Vec<(Cow<'a, str>, Json<'a>)>),
}

impl Json<'_> {
    /// What the value is, for messages: "a string", "an array", ...
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            Json::Null => "null",
            Json::Bool(_) => "a boolean",
            Json::Number(_) => "a number",
            Json::String(_) => "a string",
            Json::Array(_) => "an array",
            Json::Object(_) => "an object",
        }
    }

    /// The value as written compactly, cut short when long (see [`echo`]), for messages.
    pub(crate) fn excerpt(&self) -> String {
        let mut text = String::new();
        match self {
            // Only the start of a long string is needed.
            Json::String(s) => {
                format_string(&s[..floor_char_boundary(s, MAX_ECHO_BYTES)], &mut text)
            }
            _ => write_compact(self, &mut text),
        }
        echo(&text)
    }
}

/// Enough bytes of a string for any excerpt of it.
const MAX_ECHO_BYTES: usize = 4 * super::MAX_ECHO_CHARS;

/// The largest char boundary of `s` at or below `index`.
fn floor_char_boundary(s: &str, index: usize) -> usize {
    if index >= s.len() {
        return s.len();
    }
    (0..=index)
        .rev()
        .find(|&i| s.is_char_boundary(i))
        .unwrap_or(0)
}

/// Reads one JSON value, counting it and everything in it against a budget shared by the whole
/// document, so that a hostile file fails while it is parsed, not after its tree has filled
/// memory.
#[derive(Clone, Copy)]
struct Budgeted<'a> {
    left: &'a Cell<usize>,
    exceeded: &'a Cell<bool>,
    limit: usize,
}

impl<'de> DeserializeSeed<'de> for Budgeted<'_> {
    type Value = Json<'de>;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Json<'de>, D::Error> {
        match self.left.get().checked_sub(1) {
            Some(left) => self.left.set(left),
            None => {
                self.exceeded.set(true);
                let limit = self.limit;
                return Err(de::Error::custom(format!(
                    "more than {limit} values (numbers, strings, arrays, objects); a scene file may hold at most {limit}"
                )));
            }
        }
        deserializer.deserialize_any(JsonVisitor { budget: self })
    }
}

struct JsonVisitor<'a> {
    budget: Budgeted<'a>,
}

impl<'de> Visitor<'de> for JsonVisitor<'_> {
    type Value = Json<'de>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any JSON value")
    }

    fn visit_unit<E: de::Error>(self) -> Result<Json<'de>, E> {
        Ok(Json::Null)
    }

    fn visit_none<E: de::Error>(self) -> Result<Json<'de>, E> {
        Ok(Json::Null)
    }

    fn visit_bool<E: de::Error>(self, value: bool) -> Result<Json<'de>, E> {
        Ok(Json::Bool(value))
    }

    fn visit_i64<E: de::Error>(self, value: i64) -> Result<Json<'de>, E> {
        Ok(Json::Number(value as f64))
    }

    fn visit_u64<E: de::Error>(self, value: u64) -> Result<Json<'de>, E> {
        Ok(Json::Number(value as f64))
    }

    fn visit_f64<E: de::Error>(self, value: f64) -> Result<Json<'de>, E> {
        Ok(Json::Number(value))
    }

    fn visit_borrowed_str<E: de::Error>(self, value: &'de str) -> Result<Json<'de>, E> {
        Ok(Json::String(Cow::Borrowed(value)))
    }

    fn visit_str<E: de::Error>(self, value: &str) -> Result<Json<'de>, E> {
        Ok(Json::String(Cow::Owned(value.to_owned())))
    }

    fn visit_string<E: de::Error>(self, value: String) -> Result<Json<'de>, E> {
        Ok(Json::String(Cow::Owned(value)))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Json<'de>, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element_seed(self.budget)? {
            items.push(item);
        }
        Ok(Json::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Json<'de>, A::Error> {
        let mut fields = Vec::new();
        while let Some(key) = map.next_key_seed(Key)? {
            let value = map.next_value_seed(self.budget)?;
            fields.push((key, value));
        }
        Ok(Json::Object(fields))
    }
}

/// A field name, borrowed from the text where it has no escapes.
struct Key;

impl<'de> DeserializeSeed<'de> for Key {
    type Value = Cow<'de, str>;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Self::Value, D::Error> {
        deserializer.deserialize_str(self)
    }
}

impl<'de> Visitor<'de> for Key {
    type Value = Cow<'de, str>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a field name")
    }

    fn visit_borrowed_str<E: de::Error>(self, value: &'de str) -> Result<Self::Value, E> {
        Ok(Cow::Borrowed(value))
    }

    fn visit_str<E: de::Error>(self, value: &str) -> Result<Self::Value, E> {
        Ok(Cow::Owned(value.to_owned()))
    }

    fn visit_string<E: de::Error>(self, value: String) -> Result<Self::Value, E> {
        Ok(Cow::Owned(value))
    }
}

/// Parses JSON text, after a UTF-8 byte-order mark if there is one; on failure, a message
/// naming the line and column. At most [`MAX_JSON_VALUES`] values are read.
pub(crate) fn parse(text: &str) -> Result<Json<'_>, String> {
    parse_with_budget(text, MAX_JSON_VALUES)
}

fn parse_with_budget(text: &str, budget: usize) -> Result<Json<'_>, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let (left, exceeded) = (Cell::new(budget), Cell::new(false));
    let mut deserializer = serde_json::Deserializer::from_str(text);
    Budgeted {
        left: &left,
        exceeded: &exceeded,
        limit: budget,
    }
    .deserialize(&mut deserializer)
    .and_then(|value| deserializer.end().map(|()| value))
    .map_err(|error| {
        if exceeded.get() {
            return format!("the file is too large: {error}");
        }
        let hint = if error.to_string().starts_with("number out of range") {
            " (numbers must fit a 64-bit float)"
        } else {
            ""
        };
        format!("not valid JSON: {error}{hint}")
    })
}

/// Formats a number so that reading it back gives the same `f64`: whole numbers without a
/// fraction (`100`, not `100.0`), others in the shortest form that round-trips (ryu, via
/// serde_json). Non-finite numbers have no JSON form and are written as `null`.
pub(crate) fn format_number(value: f64, out: &mut String) {
    use std::fmt::Write;
    // 2^53: every whole number below it is exactly an i64 and prints exactly.
    const EXACT_INTEGER_LIMIT: f64 = 9_007_199_254_740_992.0;
    // Written into `out` directly (a `String`'s `fmt::Write` cannot fail): a scene of ten
    // thousand strokes has some three hundred thousand numbers.
    if value == 0.0 && value.is_sign_negative() {
        out.push_str("-0.0");
    } else if value.fract() == 0.0 && value.abs() < EXACT_INTEGER_LIMIT {
        let _ = write!(out, "{}", value as i64);
    } else {
        // serde_json's own form (the shortest that reads back), `None` when not finite.
        match serde_json::Number::from_f64(value) {
            Some(number) => {
                let _ = write!(out, "{number}");
            }
            None => out.push_str("null"),
        }
    }
}

fn format_string(value: &str, out: &mut String) {
    // JSON escapes only `"`, `\` and the control characters; most strings (ids, colours) have none.
    if !value.bytes().any(|b| b == b'"' || b == b'\\' || b < 0x20) {
        out.push('"');
        out.push_str(value);
        out.push('"');
        return;
    }
    // Serialising a &str cannot fail; the fallback keeps this total anyway.
    out.push_str(&serde_json::to_string(value).unwrap_or_else(|_| "\"\"".to_owned()));
}

/// One line, with a space after `,` and `:` and inside braces: `{ "x": 1, "r": [2, 3] }`.
pub(crate) fn write_compact(value: &Json<'_>, out: &mut String) {
    compact_until(value, out, usize::MAX);
}

/// [`write_compact`] if the text is at most `room` bytes long; otherwise false, with `out` as
/// it was. It stops as soon as the text is too long, so that asking of every container of a
/// deep tree whether it fits on a line costs a line's worth of writing, not the whole subtree.
fn write_compact_within(value: &Json<'_>, out: &mut String, room: usize) -> bool {
    let start = out.len();
    let fits = compact_until(value, out, start.saturating_add(room));
    if !fits {
        out.truncate(start);
    }
    fits
}

/// Writes `value` compactly, stopping (false) once `out` is longer than `end` bytes.
fn compact_until(value: &Json<'_>, out: &mut String, end: usize) -> bool {
    match value {
        Json::Null => out.push_str("null"),
        Json::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Json::Number(n) => format_number(*n, out),
        Json::String(s) => format_string(s, out),
        Json::Array(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                if !compact_until(item, out, end) {
                    return false;
                }
            }
            out.push(']');
        }
        Json::Object(fields) if fields.is_empty() => out.push_str("{}"),
        Json::Object(fields) => {
            out.push_str("{ ");
            for (i, (key, item)) in fields.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                format_string(key, out);
                out.push_str(": ");
                if !compact_until(item, out, end) {
                    return false;
                }
            }
            out.push_str(" }");
        }
    }
    out.len() <= end
}

/// Pretty-prints with two-space indentation, keeping any array or object on one line when it
/// fits in `LINE_WIDTH` columns, so that a control point or a pair of caps reads as one line.
pub(crate) fn write_pretty(value: &Json<'_>, out: &mut String) {
    write_pretty_at(value, 0, 0, out);
    out.push('\n');
}

const LINE_WIDTH: usize = 100;

/// `indent`: the indentation of the line the value starts on; `column`: where on that line.
fn write_pretty_at(value: &Json<'_>, indent: usize, column: usize, out: &mut String) {
    let has_items = match value {
        Json::Array(items) => !items.is_empty(),
        Json::Object(fields) => !fields.is_empty(),
        _ => false,
    };
    if !has_items {
        write_compact(value, out);
        return;
    }
    // Strictly less than the line width: room for the comma that may follow.
    if let Some(room) = (LINE_WIDTH - 1).checked_sub(column) {
        if write_compact_within(value, out, room) {
            return;
        }
    }
    let inner = indent + 2;
    match value {
        Json::Array(items) => {
            out.push_str("[\n");
            for (i, item) in items.iter().enumerate() {
                push_indent(inner, out);
                write_pretty_at(item, inner, inner, out);
                out.push_str(if i + 1 < items.len() { ",\n" } else { "\n" });
            }
            push_indent(indent, out);
            out.push(']');
        }
        Json::Object(fields) => {
            out.push_str("{\n");
            for (i, (key, item)) in fields.iter().enumerate() {
                push_indent(inner, out);
                let start = out.len();
                format_string(key, out);
                out.push_str(": ");
                let key_width = out.len() - start;
                write_pretty_at(item, inner, inner + key_width, out);
                out.push_str(if i + 1 < fields.len() { ",\n" } else { "\n" });
            }
            push_indent(indent, out);
            out.push('}');
        }
        _ => write_compact(value, out),
    }
}

fn push_indent(width: usize, out: &mut String) {
    for _ in 0..width {
        out.push(' ');
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn number(value: f64) -> String {
        let mut out = String::new();
        format_number(value, &mut out);
        out
    }

    #[test]
    fn numbers_are_short_and_read_back_exactly() {
        assert_eq!(number(100.0), "100");
        assert_eq!(number(-3.0), "-3");
        assert_eq!(number(1.5), "1.5");
        assert_eq!(number(-0.0), "-0.0");
        assert_eq!(number(f64::NAN), "null");
        assert_eq!(number(f64::INFINITY), "null");
        for value in [
            0.1 + 0.2,
            1e-300,
            123456.789,
            9_007_199_254_740_993.0,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            let text = number(value);
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                value.to_bits(),
                "{text}"
            );
            assert_eq!(parse(&text).unwrap(), Json::Number(value), "{text}");
        }
    }

    #[test]
    fn short_containers_stay_on_one_line_and_long_ones_break() {
        let point = Json::Object(vec![
            ("x".into(), Json::Number(1.0)),
            (
                "r".into(),
                Json::Array(vec![Json::Number(2.0), Json::Number(3.0)]),
            ),
        ]);
        let mut out = String::new();
        write_pretty(&point, &mut out);
        assert_eq!(out, "{ \"x\": 1, \"r\": [2, 3] }\n");
        let long = Json::Array((0..40).map(|i| Json::Number(f64::from(i))).collect());
        let mut out = String::new();
        write_pretty(&Json::Object(vec![("k".into(), long.clone())]), &mut out);
        assert!(out.starts_with("{\n  \"k\": [\n    0,\n    1,\n"), "{out}");
        assert!(out.lines().all(|line| line.len() < LINE_WIDTH));
        assert_eq!(parse(&out).unwrap(), Json::Object(vec![("k".into(), long)]));
    }

    #[test]
    fn a_container_that_does_not_fit_is_measured_only_as_far_as_the_line() {
        let long = Json::Array((0..1000).map(|i| Json::Number(f64::from(i))).collect());
        let mut out = String::from("kept");
        assert!(!write_compact_within(&long, &mut out, 50));
        assert_eq!(out, "kept");
        assert!(write_compact_within(
            &Json::Array(vec![Json::Null]),
            &mut out,
            6
        ));
        assert_eq!(out, "kept[null]");
        assert!(!write_compact_within(
            &Json::Array(vec![Json::Null]),
            &mut out,
            5
        ));
        assert_eq!(out, "kept[null]");
    }

    #[test]
    fn nested_containers_break_only_where_they_do_not_fit() {
        // A scene-like tree: the outer containers break, the points stay on one line each.
        let point = |i: u32| {
            Json::Object(vec![
                ("x".into(), Json::Number(f64::from(i) + 0.5)),
                (
                    "color".into(),
                    Json::Array(vec![Json::String("#a\"b".into()); 2]),
                ),
            ])
        };
        let stroke = |i: u32| {
            Json::Object(vec![
                ("id".into(), Json::String(format!("s{i}").into())),
                ("points".into(), Json::Array((0..4).map(point).collect())),
            ])
        };
        let tree = Json::Object(vec![(
            "strokes".into(),
            Json::Array((0..3).map(stroke).collect()),
        )]);
        let mut out = String::new();
        write_pretty(&tree, &mut out);
        assert!(out.lines().all(|line| line.len() < LINE_WIDTH), "{out}");
        assert!(
            out.contains("\n        { \"x\": 0.5, \"color\": [\"#a\\\"b\", \"#a\\\"b\"] },\n"),
            "{out}"
        );
        assert_eq!(parse(&out).unwrap(), tree);
        let mut compact = String::new();
        write_compact(&tree, &mut compact);
        assert_eq!(parse(&compact).unwrap(), tree);
        assert!(!compact.contains('\n'));
    }

    #[test]
    fn plain_strings_are_borrowed_and_escaped_ones_decoded() {
        let text = r#"{"plain": "abc", "a\"b": "c\nd\u00e9"}"#;
        let Json::Object(fields) = parse(text).unwrap() else {
            panic!("not an object")
        };
        assert!(matches!(&fields[0].0, Cow::Borrowed("plain")));
        assert!(matches!(&fields[0].1, Json::String(Cow::Borrowed("abc"))));
        assert_eq!(fields[1].0, "a\"b");
        assert_eq!(fields[1].1, Json::String("c\nd\u{e9}".into()));
    }

    #[test]
    fn duplicate_fields_are_kept_in_order() {
        let tree = parse(r#"{"a": 1, "b": 2, "a": 3}"#).unwrap();
        let Json::Object(fields) = tree else {
            panic!("not an object")
        };
        let keys: Vec<&str> = fields.iter().map(|(k, _)| k.as_ref()).collect();
        assert_eq!(keys, ["a", "b", "a"]);
    }

    #[test]
    fn excerpts_are_cut_short() {
        let long = Json::String("x".repeat(1_000_000).into());
        let excerpt = long.excerpt();
        assert_eq!(excerpt.chars().count(), 40);
        assert!(excerpt.ends_with('…'));
        assert_eq!(
            Json::String("é".repeat(50).into())
                .excerpt()
                .chars()
                .count(),
            40
        );
    }

    #[test]
    fn a_byte_order_mark_is_skipped() {
        assert_eq!(
            parse("\u{feff}[1]").unwrap(),
            Json::Array(vec![Json::Number(1.0)])
        );
    }

    #[test]
    fn values_are_counted_while_reading_at_every_depth() {
        // 1 array + 3 numbers; 1 object + 1 array + 2 numbers.
        assert!(parse_with_budget("[1, 2, 3]", 4).is_ok());
        let error = parse_with_budget("[1, 2, 3]", 3).unwrap_err();
        assert!(error.contains("more than 3 values"), "{error}");
        assert!(error.contains("line 1 column"), "{error}");
        assert!(parse_with_budget(r#"{"a": [1, 2]}"#, 4).is_ok());
        assert!(parse_with_budget(r#"{"a": [1, 2]}"#, 3).is_err());
    }
}
