//! The one place diagnostics become text: ariadne reports for people, JSON
//! for editors and CI. Both take byte spans (pest's and logos' offsets), so a
//! `°` or any other non-ASCII character never shifts a label.

use ariadne::{CharSet, Config, IndexType, Label, Report, ReportKind, Source};
use serde::Serialize;

use crate::diag::{Diagnostic, Severity};

/// Renders diagnostics of the file `name` with text `src` as ariadne reports,
/// one after another, in the order given.
pub fn to_text(diags: &[Diagnostic], name: &str, src: &str, color: bool) -> String {
    let config = Config::new()
        .with_index_type(IndexType::Byte)
        .with_color(color)
        .with_char_set(if color {
            CharSet::Unicode
        } else {
            CharSet::Ascii
        });
    let source = Source::from(src);
    let mut out = Vec::new();
    for d in diags {
        let kind = match d.severity {
            Severity::Error => ReportKind::Error,
            Severity::Warning => ReportKind::Warning,
        };
        let at = clamp(
            d.labels
                .iter()
                .find(|l| l.primary)
                .map_or(0..0, |l| l.span.clone()),
            src,
        );
        let mut report = Report::build(kind, (name, at))
            .with_config(config)
            .with_code(d.code.as_str())
            .with_message(&d.message);
        // ariadne starts a new section whenever a label stands above the
        // previous one, so labels go in source order.
        let mut labels: Vec<_> = d.labels.iter().collect();
        labels.sort_by_key(|l| (l.span.start, l.span.end));
        for (i, l) in labels.into_iter().enumerate() {
            let label = Label::new((name, clamp(l.span.clone(), src)))
                .with_message(&l.message)
                .with_order(i as i32);
            report = report.with_label(label);
        }
        if let Some(h) = &d.help {
            report = report.with_help(h);
        }
        report
            .finish()
            .write((name, &source), &mut out)
            .expect("writing to a Vec cannot fail");
    }
    String::from_utf8(out).expect("ariadne writes UTF-8")
}

/// Keeps a span inside the text and on character boundaries.
fn clamp(span: std::ops::Range<usize>, src: &str) -> std::ops::Range<usize> {
    let fix = |mut i: usize| {
        i = i.min(src.len());
        while !src.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    fix(span.start)..fix(span.end.max(span.start))
}

/// A position as editors count it: 1-based line, 1-based column in characters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct LineCol {
    pub line: usize,
    pub column: usize,
}

/// The line and column of byte offset `at` in `src`. A `\r\n` ends a line
/// like a `\n`.
pub fn line_col(src: &str, at: usize) -> LineCol {
    LineIndex::new(src).line_col(src, at)
}

/// The start of every line of a text, for looking up many positions.
struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(src: &str) -> Self {
        let starts = std::iter::once(0)
            .chain(src.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        LineIndex { starts }
    }

    fn line_col(&self, src: &str, at: usize) -> LineCol {
        let at = clamp(at..at, src).start;
        let line = self.starts.partition_point(|&s| s <= at);
        let start = self.starts[line - 1];
        LineCol {
            line,
            column: src[start..at].chars().count() + 1,
        }
    }
}

#[derive(Serialize)]
struct JsonLabel<'a> {
    start: usize,
    end: usize,
    from: LineCol,
    to: LineCol,
    message: &'a str,
    primary: bool,
}

#[derive(Serialize)]
struct JsonDiagnostic<'a> {
    file: &'a str,
    code: &'a str,
    severity: Severity,
    message: &'a str,
    labels: Vec<JsonLabel<'a>>,
    help: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    fix: Option<JsonFix<'a>>,
}

/// The edit that fixes a diagnostic, as JSON.
#[derive(Serialize)]
struct JsonFix<'a> {
    start: usize,
    end: usize,
    replacement: &'a str,
}

/// Renders diagnostics as JSON lines, one object per diagnostic: `file`,
/// `code`, `severity`, `message`, `labels` (byte `start`/`end`, `from`/`to`
/// line and column, `message`, `primary`), `help` and, when there is one,
/// `fix` (byte `start`/`end` and the `replacement` to put there).
pub fn to_json_lines(diags: &[Diagnostic], name: &str, src: &str) -> String {
    let index = LineIndex::new(src);
    let mut out = String::new();
    for d in diags {
        let json = JsonDiagnostic {
            file: name,
            code: d.code.as_str(),
            severity: d.severity,
            message: &d.message,
            labels: d
                .labels
                .iter()
                .map(|l| JsonLabel {
                    start: l.span.start,
                    end: l.span.end,
                    from: index.line_col(src, l.span.start),
                    to: index.line_col(src, l.span.end),
                    message: &l.message,
                    primary: l.primary,
                })
                .collect(),
            help: d.help.as_deref(),
            fix: d.fix.as_ref().map(|f| JsonFix {
                start: f.span.start,
                end: f.span.end,
                replacement: &f.replacement,
            }),
        };
        out.push_str(&serde_json::to_string(&json).expect("diagnostics serialize"));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codes::Code;

    #[test]
    fn labels_after_non_ascii_text_point_at_the_right_bytes() {
        let src = "RULE Tür_30° (strength = 2) THEN Action = ConsumeTarget\r\n";
        let at = src.find('2').unwrap();
        let d = Diagnostic::new(Code::Syntax, "test").primary(at..at + 1, "this one");
        let text = to_text(&[d], "a.srm", src, false);
        let mut lines = text.lines().skip_while(|l| !l.contains("RULE"));
        let line: Vec<char> = lines.next().unwrap().chars().collect();
        let marker: Vec<char> = lines.next().unwrap().chars().collect();
        let col = line.iter().position(|&c| c == '2').unwrap();
        assert_eq!(marker.get(col), Some(&'|'), "\n{text}");
        assert!(text.contains("a.srm:1:"), "\n{text}");
    }

    #[test]
    fn line_and_column_count_crlf_and_characters() {
        let src = "a°\r\nbc";
        assert_eq!(
            line_col(src, src.find('c').unwrap()),
            LineCol { line: 2, column: 2 }
        );
        assert_eq!(line_col(src, 3), LineCol { line: 1, column: 3 });
    }
}
