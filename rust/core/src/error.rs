//! The one error type of the core: a precise, human, one-line message (what, where, why), with
//! the scene-file field it is about kept as data, so that callers (the page, the CLI) can point
//! at the field without parsing the text.

use std::fmt;

/// An error about a field of the scene file (or about no field in particular).
///
/// Displayed as one line, `field: message` — e.g.
/// `surfaces.g: unknown function 'sinn' at column 3` — or just `message` when there is no
/// field (e.g. `frame 12: cannot advance along the curve …`).
/// Invariant: `err.to_string() == format!("{}: {}", err.field().unwrap(), err.message())`
/// when a field is set, and `err.message()` otherwise; neither contains a newline.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    field: Option<String>,
    message: String,
}

fn one_line(s: String) -> String {
    if s.contains('\n') {
        s.replace('\n', " ")
    } else {
        s
    }
}

impl Error {
    /// An error about no particular field.
    pub fn new(message: impl Into<String>) -> Error {
        Error { field: None, message: one_line(message.into()) }
    }

    /// An error about the field at path `field` (`speed.knots[2]`, `arm.lengths`, …).
    pub fn at(field: &str, message: impl fmt::Display) -> Error {
        Error { field: Some(one_line(field.to_string())), message: one_line(message.to_string()) }
    }

    /// The field's path in the scene file, if the error is about one.
    pub fn field(&self) -> Option<&str> {
        self.field.as_deref()
    }

    /// The message without the field.
    pub fn message(&self) -> &str {
        &self.message
    }

    /// The same error with its message prefixed by `context` (`frame 12: …`); the field stays.
    pub fn context(self, context: impl fmt::Display) -> Error {
        Error { field: self.field, message: format!("{context}: {}", self.message) }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.field {
            Some(field) => write!(f, "{field}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for Error {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_is_data_and_display_is_one_line() {
        let e = Error::at("speed.knots[2]", "t must increase\n(got 1 after 2)");
        assert_eq!(e.field(), Some("speed.knots[2]"));
        assert_eq!(e.message(), "t must increase (got 1 after 2)");
        assert_eq!(e.to_string(), "speed.knots[2]: t must increase (got 1 after 2)");
        let e = Error::new("cannot advance").context("frame 3");
        assert_eq!((e.field(), e.to_string().as_str()), (None, "frame 3: cannot advance"));
    }
}
