//! Reading the JSON documents that come from outside (skeleton, body, gait and character
//! files): one parse function for all of them, so that they accept the same text.

use serde::de::DeserializeOwned;

/// Parses a JSON document, ignoring a leading byte-order mark (U+FEFF), which some Windows
/// editors write at the start of a UTF-8 file and which JSON itself does not allow.
///
/// # Errors
/// serde_json's error (its message names the line and column) for malformed JSON or a
/// document that does not fit `T`.
pub fn parse<T: DeserializeOwned>(text: &str) -> serde_json::Result<T> {
    serde_json::from_str(text.strip_prefix('\u{feff}').unwrap_or(text))
}

/// A JSON document that could not be read: the parser's message and where it stopped.
///
/// A plain value (cloneable, comparable) so that the error enums that hold it stay so.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct JsonError {
    /// serde_json's message, ending with "at line L column C" when the position is known.
    pub message: String,
    /// 1-based line where parsing stopped (0 when unknown).
    pub line: usize,
    /// 1-based column where parsing stopped (0 when unknown).
    pub column: usize,
}

impl From<serde_json::Error> for JsonError {
    fn from(e: serde_json::Error) -> Self {
        JsonError { message: e.to_string(), line: e.line(), column: e.column() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_leading_byte_order_mark_is_ignored() {
        let v: Vec<u32> = parse("\u{feff}[1, 2]").unwrap();
        assert_eq!(v, [1, 2]);
    }

    #[test]
    fn a_byte_order_mark_elsewhere_is_still_an_error() {
        let e = parse::<Vec<u32>>("[1, \u{feff}2]").unwrap_err();
        let e = JsonError::from(e);
        assert_eq!((e.line, e.column), (1, 5), "{e}");
        assert!(e.message.contains("line 1 column 5"), "{e}");
    }
}
