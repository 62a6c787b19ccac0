//! The error type of the command line: one line of message, an optional hint, and the
//! exit code it maps to (2 for input the user can fix, 1 for an internal failure).

use std::fmt;

/// Exit code for bad input: an unknown key, an unparsable or unacceptable value, a missing
/// or malformed file, a Riccati equation without a stabilising solution.
pub const EXIT_INPUT: i32 = 2;
/// Exit code for an internal failure (a bug or an unexpected numerical breakdown).
pub const EXIT_INTERNAL: i32 = 1;
/// Exit code for an iterative result that did not converge (`fit`): the result is
/// printed, with a warning on standard error.
pub const EXIT_NOT_CONVERGED: i32 = 3;

/// Which kind of failure, and so which exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The user's input cannot be used (exit 2).
    Input,
    /// Something failed that the input does not explain (exit 1).
    Internal,
    /// An iteration ended without converging (exit 3); the result is in `output`.
    NotConverged,
}

/// An error to report on stderr as `error: MESSAGE` and, if any, `hint: HINT`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// Input or internal.
    pub kind: Kind,
    /// One line, without the `error: ` prefix.
    pub message: String,
    /// One line telling how to fix it, without the `hint: ` prefix.
    pub hint: Option<String>,
    /// What to print on standard output anyway (a result that did not converge).
    pub output: Option<String>,
}

/// Collapse any line breaks so that the message stays on one line.
fn one_line(s: &str) -> String {
    s.split(['\n', '\r'])
        .map(str::trim)
        .filter(|part| !part.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

impl CliError {
    /// An input error (exit 2).
    pub fn input(message: impl AsRef<str>) -> Self {
        Self {
            kind: Kind::Input,
            message: one_line(message.as_ref()),
            hint: None,
            output: None,
        }
    }

    /// An internal error (exit 1).
    pub fn internal(message: impl AsRef<str>) -> Self {
        Self {
            kind: Kind::Internal,
            message: one_line(message.as_ref()),
            hint: None,
            output: None,
        }
    }

    /// A result that did not converge (exit 3): `output` is printed on standard output,
    /// the message as a warning on standard error.
    pub fn not_converged(message: impl AsRef<str>, output: String) -> Self {
        Self {
            kind: Kind::NotConverged,
            message: one_line(message.as_ref()),
            hint: None,
            output: Some(output),
        }
    }

    /// Attach a hint.
    pub fn with_hint(mut self, hint: impl AsRef<str>) -> Self {
        self.hint = Some(one_line(hint.as_ref()));
        self
    }

    /// The process exit code of this error.
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            Kind::Input => EXIT_INPUT,
            Kind::Internal => EXIT_INTERNAL,
            Kind::NotConverged => EXIT_NOT_CONVERGED,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let prefix = match self.kind {
            Kind::NotConverged => "warning",
            _ => "error",
        };
        write!(f, "{prefix}: {}", self.message)?;
        if let Some(hint) = &self.hint {
            write!(f, "\nhint: {hint}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_stay_on_one_line() {
        let e = CliError::input("first\nsecond\r\n  third").with_hint("a\nb");
        assert_eq!(e.message, "first; second; third");
        assert_eq!(e.hint.as_deref(), Some("a; b"));
        assert_eq!(e.exit_code(), 2);
        assert_eq!(e.to_string(), "error: first; second; third\nhint: a; b");
        assert_eq!(CliError::internal("x").exit_code(), 1);
    }
}
