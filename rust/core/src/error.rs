//! The one error type of the core: a precise, human, one-line message (what, where, why).

use std::fmt;

/// An error with a one-line message that names the field or the frame it is about, e.g.
/// `surfaces.g: unknown function 'sinn' at column 3` or `frame 12: …`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    message: String,
}

impl Error {
    pub fn new(message: impl Into<String>) -> Error {
        let mut message: String = message.into();
        if message.contains('\n') {
            message = message.replace('\n', " ");
        }
        Error { message }
    }

    /// Prefix the message with a field path: `speed.knots: …`.
    pub fn at(field: &str, message: impl fmt::Display) -> Error {
        Error::new(format!("{field}: {message}"))
    }

    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}
