//! Errors found while reading or validating a scene.

use super::{MAX_ECHO_CHARS, MAX_REPORTED_ERRORS};
use std::fmt;

/// `text` as a message may echo it: at most [`MAX_ECHO_CHARS`] characters, the last of a longer
/// text replaced by `…`. Every message that quotes a value from a file (a stroke's id, a field
/// name) quotes it through this, so a hostile file cannot make an error message of megabytes.
pub fn echo(text: &str) -> String {
    match text.char_indices().nth(MAX_ECHO_CHARS) {
        None => text.to_owned(),
        Some(_) => {
            let end = text
                .char_indices()
                .nth(MAX_ECHO_CHARS - 1)
                .map_or(text.len(), |(i, _)| i);
            format!("{}…", &text[..end])
        }
    }
}

/// One thing wrong with a scene: where it is and what is wrong.
///
/// `path` names the offending value the way it is reached from the document's top, in
/// JavaScript notation: `strokes[2].points[1].r[0]`. It is empty for an error about the
/// document as a whole (text that is not JSON, or JSON that is not an object).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    pub path: String,
    pub message: String,
}

impl SceneError {
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError {
            path: path.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for SceneError {
    /// `path: message`, or the message alone for a document-wide error.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for SceneError {}

/// The errors found in a scene, in document order: the first [`MAX_REPORTED_ERRORS`], and how
/// many more there were; never empty.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneErrors {
    errors: Vec<SceneError>,
    omitted: usize,
}

impl SceneErrors {
    /// Wraps a list of errors, keeping the first [`MAX_REPORTED_ERRORS`] and counting the rest;
    /// `None` when the list is empty, so that a `SceneErrors` always reports something.
    pub fn from_vec(mut errors: Vec<SceneError>) -> Option<SceneErrors> {
        if errors.is_empty() {
            return None;
        }
        let omitted = errors.len().saturating_sub(MAX_REPORTED_ERRORS);
        errors.truncate(MAX_REPORTED_ERRORS);
        Some(SceneErrors { errors, omitted })
    }

    pub fn single(error: SceneError) -> SceneErrors {
        SceneErrors {
            errors: vec![error],
            omitted: 0,
        }
    }

    /// The errors listed (at most [`MAX_REPORTED_ERRORS`]).
    pub fn errors(&self) -> &[SceneError] {
        &self.errors
    }

    pub fn into_vec(self) -> Vec<SceneError> {
        self.errors
    }

    /// How many errors are listed.
    pub fn len(&self) -> usize {
        self.errors.len()
    }

    /// How many errors were found beyond those listed.
    pub fn omitted(&self) -> usize {
        self.omitted
    }

    /// `and K more errors` when some were not listed.
    pub fn more_line(&self) -> Option<String> {
        match self.omitted {
            0 => None,
            1 => Some("and 1 more error".to_owned()),
            k => Some(format!("and {k} more errors")),
        }
    }

    /// Every error a line, each as `FILE: path: message`, then `FILE: and K more errors` when
    /// some were not listed: how a scene file's errors are reported (`xbsc validate`, the
    /// Python package's `Scene.load`). No trailing newline.
    pub fn in_file(&self, file: &str) -> String {
        let mut lines: Vec<String> = self.errors.iter().map(|e| format!("{file}: {e}")).collect();
        lines.extend(self.more_line().map(|more| format!("{file}: {more}")));
        lines.join("\n")
    }

    /// Always false: a `SceneErrors` holds at least one error. Present for clippy's sake.
    pub fn is_empty(&self) -> bool {
        self.errors.is_empty()
    }
}

impl fmt::Display for SceneErrors {
    /// One error a line, then `and K more errors` when some were not listed; no trailing
    /// newline.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, error) in self.errors.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{error}")?;
        }
        if let Some(more) = self.more_line() {
            write!(f, "\n{more}")?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneErrors {}

impl<'a> IntoIterator for &'a SceneErrors {
    type Item = &'a SceneError;
    type IntoIter = std::slice::Iter<'a, SceneError>;

    fn into_iter(self) -> Self::IntoIter {
        self.errors.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echoes_are_cut_with_an_ellipsis() {
        assert_eq!(echo("short"), "short");
        let exact = "x".repeat(MAX_ECHO_CHARS);
        assert_eq!(echo(&exact), exact);
        let cut = echo(&"é".repeat(1_000_000));
        assert_eq!(cut.chars().count(), MAX_ECHO_CHARS);
        assert!(cut.ends_with('…'));
    }

    #[test]
    fn the_report_lists_the_first_errors_and_counts_the_rest() {
        let many: Vec<SceneError> = (0..MAX_REPORTED_ERRORS + 7)
            .map(|i| SceneError::new(format!("strokes[{i}]"), "wrong"))
            .collect();
        let errors = SceneErrors::from_vec(many).unwrap();
        assert_eq!(errors.len(), MAX_REPORTED_ERRORS);
        assert_eq!(errors.omitted(), 7);
        let text = errors.to_string();
        assert_eq!(text.lines().count(), MAX_REPORTED_ERRORS + 1);
        assert!(text.ends_with("\nand 7 more errors"), "{text}");
        assert!(SceneErrors::from_vec(Vec::new()).is_none());
        assert!(errors
            .in_file("a.json")
            .ends_with("\na.json: and 7 more errors"));
    }

    #[test]
    fn errors_in_a_file_are_one_a_line_each_with_the_file_name() {
        let errors = SceneErrors::from_vec(vec![
            SceneError::new("strokes[0].degree", "too high"),
            SceneError::new("", "not valid JSON"),
        ])
        .unwrap();
        assert_eq!(
            errors.in_file("a.json"),
            "a.json: strokes[0].degree: too high\na.json: not valid JSON"
        );
    }
}
