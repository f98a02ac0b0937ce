//! Errors found while reading or validating a scene.

use std::fmt;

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

/// Every error found in a scene, in document order; never empty.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneErrors(Vec<SceneError>);

impl SceneErrors {
    /// Wraps a list of errors; `None` when the list is empty, so that a `SceneErrors` always
    /// reports something.
    pub fn from_vec(errors: Vec<SceneError>) -> Option<SceneErrors> {
        if errors.is_empty() {
            None
        } else {
            Some(SceneErrors(errors))
        }
    }

    pub fn single(error: SceneError) -> SceneErrors {
        SceneErrors(vec![error])
    }

    pub fn errors(&self) -> &[SceneError] {
        &self.0
    }

    pub fn into_vec(self) -> Vec<SceneError> {
        self.0
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Every error a line, each as `FILE: path: message`: how a scene file's errors are reported
    /// (`xbsc validate`, the Python package's `Scene.load`). No trailing newline.
    pub fn in_file(&self, file: &str) -> String {
        let lines: Vec<String> = self.0.iter().map(|e| format!("{file}: {e}")).collect();
        lines.join("\n")
    }

    /// Always false: a `SceneErrors` holds at least one error. Present for clippy's sake.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for SceneErrors {
    /// One error a line, without a trailing newline.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, error) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{error}")?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneErrors {}

impl<'a> IntoIterator for &'a SceneErrors {
    type Item = &'a SceneError;
    type IntoIter = std::slice::Iter<'a, SceneError>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
