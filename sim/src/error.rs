//! Errors of the layout and setup loaders: plain data naming the file, the
//! line and column, and the bytes at fault; `srmc` renders them.

use std::fmt;
use std::ops::Range;

/// A bad layout or setup file, or one that cannot be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct SimError {
    /// The file the error is in, as given to the loader.
    pub file: String,
    /// 1-based line and column of the offending text, when known.
    pub location: Option<(usize, usize)>,
    /// The offending text's bytes in the file, when known.
    pub span: Option<Range<usize>>,
    /// Other places in the file with the same fault, in file order.
    pub also: Box<[Range<usize>]>,
    /// Whether the file is not TOML of the expected shape (an unknown key,
    /// a value of the wrong type), rather than a wrong value.
    pub syntax: bool,
    pub message: String,
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Some((line, column)) => write!(f, "{}:{line}:{column}: {}", self.file, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl SimError {
    /// An error about file `file` as a whole, or that it cannot be read.
    pub(crate) fn new(file: &str, message: impl Into<String>) -> Self {
        SimError {
            file: file.to_string(),
            location: None,
            span: None,
            also: Box::default(),
            syntax: false,
            message: message.into(),
        }
    }

    /// An error at bytes `span` of `source`.
    pub(crate) fn at(
        file: &str,
        source: &str,
        span: Range<usize>,
        message: impl Into<String>,
    ) -> Self {
        SimError {
            location: Some(line_column(source, span.start)),
            span: Some(span),
            ..SimError::new(file, message)
        }
    }

    /// An error at the character at byte `at` of `source`.
    pub(crate) fn at_char(file: &str, source: &str, at: usize, message: impl Into<String>) -> Self {
        SimError::at(file, source, char_span(source, at), message)
    }

    /// A TOML syntax or shape error, located by the span `toml` reports.
    pub(crate) fn toml(file: &str, source: &str, e: &toml::de::Error) -> Self {
        let message = e.message().trim_end();
        SimError {
            syntax: true,
            ..match e.span() {
                Some(span) => SimError::at(file, source, span, message),
                None => SimError::new(file, message),
            }
        }
    }
}

/// The bytes of the character at byte `at` of `source` (empty at the end).
pub(crate) fn char_span(source: &str, at: usize) -> Range<usize> {
    let mut at = at.min(source.len());
    while !source.is_char_boundary(at) {
        at -= 1;
    }
    at..at + source[at..].chars().next().map_or(0, char::len_utf8)
}

/// The 1-based line and column (in characters) of byte offset `at`.
pub(crate) fn line_column(source: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(source.len());
    while !source.is_char_boundary(at) {
        at -= 1;
    }
    let before = &source[..at];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_count_lines_and_characters() {
        let s = "ab\ncd°e\n";
        assert_eq!(line_column(s, 0), (1, 1));
        assert_eq!(line_column(s, 3), (2, 1));
        assert_eq!(line_column(s, 7), (2, 4));
        let e = SimError::at_char("f.toml", s, 4, "bad");
        assert_eq!(e.span, Some(4..5));
        assert_eq!(e.to_string(), "f.toml:2:2: bad");
    }
}
