//! Errors of the layout and setup loaders: plain data naming the file, line
//! and column; `srmc` renders them.

use std::fmt;

/// A bad layout or setup file, or one that cannot be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct SimError {
    /// The file the error is in, as given to the loader.
    pub file: String,
    /// 1-based line and column of the offending text, when known.
    pub location: Option<(usize, usize)>,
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
    /// An error at byte offset `at` of `source`, or with no location.
    pub(crate) fn at(
        file: &str,
        source: &str,
        at: Option<usize>,
        message: impl Into<String>,
    ) -> Self {
        SimError {
            file: file.to_string(),
            location: at.map(|a| line_column(source, a)),
            message: message.into(),
        }
    }

    /// A TOML syntax or shape error, located by the span `toml` reports.
    pub(crate) fn toml(file: &str, source: &str, e: &toml::de::Error) -> Self {
        SimError::at(
            file,
            source,
            e.span().map(|s| s.start),
            e.message().trim_end(),
        )
    }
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
        let e = SimError::at("f.toml", s, Some(4), "bad");
        assert_eq!(e.to_string(), "f.toml:2:2: bad");
    }
}
