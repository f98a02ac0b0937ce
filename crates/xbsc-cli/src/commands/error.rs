use std::fmt;

/// What a subcommand reports when it fails: printed as is, then the program exits with 1; or a
/// closed pipe on stdout, which ends the program quietly.
#[derive(Debug)]
pub struct CliError {
    message: String,
    broken_pipe: bool,
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl CliError {
    pub fn new(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            broken_pipe: false,
        }
    }

    /// The reader of stdout has gone (`xbsc validate big.json | head -1`): not a failure of
    /// xbsc, so nothing is printed.
    pub fn broken_pipe() -> Self {
        CliError {
            message: String::new(),
            broken_pipe: true,
        }
    }

    pub fn is_broken_pipe(&self) -> bool {
        self.broken_pipe
    }

    /// The same error with `prefix` (such as `xbsc render: `) in front, unless it is there
    /// already (an error made by a helper that names the subcommand itself).
    pub fn prefixed(self, prefix: &str) -> Self {
        if self.broken_pipe || self.message.starts_with(prefix) {
            self
        } else {
            CliError::new(format!("{prefix}{}", self.message))
        }
    }
}
