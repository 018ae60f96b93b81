//! Formatting a source text: parse, print in canonical layout with the
//! comments and blank lines put back, and verify the result before handing it
//! out. The formatted text of a file that does not parse, or one that would
//! not mean the same or not carry the same comments, is never produced.

use crate::ast::VisitSpans;
use crate::codes::Code;
use crate::diag::Diagnostic;
use crate::{comments, lex, parse, print};

/// Why a text was not formatted.
#[derive(Clone, Debug, PartialEq)]
pub enum FormatError {
    /// The text has syntax errors (all of them).
    Syntax(Vec<Diagnostic>),
    /// The formatted text would not parse back to the same tree or would not
    /// carry the same comments: a bug of the printer, reported rather than
    /// written out.
    Unsafe(Vec<Diagnostic>),
}

impl FormatError {
    /// The diagnostics that explain the refusal, labelled in the input text.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            FormatError::Syntax(d) | FormatError::Unsafe(d) => d,
        }
    }
}

impl std::fmt::Display for FormatError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = match self {
            FormatError::Syntax(_) => "the text has syntax errors",
            FormatError::Unsafe(_) => "formatting would change the text's meaning or comments",
        };
        write!(f, "{what}")?;
        for d in self.diagnostics() {
            write!(f, "; {}: {}", d.code.as_str(), d.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for FormatError {}

/// Formats `src` canonically (see [`crate::print`]), keeping its comments and
/// the blank lines between its items. CRLF input is accepted; the output uses
/// `\n`. Formatting the output again changes nothing.
pub fn format_source(src: &str) -> Result<String, FormatError> {
    let (file, diags) = parse(src);
    if !diags.is_empty() {
        return Err(FormatError::Syntax(diags));
    }
    let tokens = lex::tokens(src);
    let lines = print::layout(&file);
    let extras = comments::place(src, &tokens, &lines);
    let out = print::render(&file, &lines, &extras);
    verify(src, &tokens, file, &out)?;
    Ok(out)
}

/// Checks that `out` parses to the same tree as `src` (spans aside) and holds
/// the same comments in the same order.
fn verify(
    src: &str,
    tokens: &[lex::Token],
    mut file: crate::ast::File,
    out: &str,
) -> Result<(), FormatError> {
    let unsafe_at = |span, message: &str, label: &str| {
        FormatError::Unsafe(vec![
            Diagnostic::new(Code::FormatUnsafe, message)
                .primary(span, label)
                .help("this is a bug in `srmc fmt`; the file was left as it is"),
        ])
    };
    let (mut again, diags) = parse(out);
    if let Some(d) = diags.first() {
        let item = file.items.first().map_or(0..0, |i| i.span());
        return Err(unsafe_at(
            item,
            "the formatted text would not parse",
            &d.message,
        ));
    }
    file.clear_spans();
    again.clear_spans();
    if let Some(i) = (0..file.items.len().max(again.items.len()))
        .find(|&i| file.items.get(i) != again.items.get(i))
    {
        let (reparsed, _) = parse(src);
        let span = reparsed
            .items
            .get(i)
            .map_or(src.len()..src.len(), |item| item.span());
        return Err(unsafe_at(
            span,
            "formatting would change the meaning",
            "this item",
        ));
    }
    let before = comments::texts_of(src, tokens);
    let after = comments::texts(out);
    if before != after {
        let differs = before
            .iter()
            .zip(&after)
            .take_while(|(a, b)| a == b)
            .count();
        let span = tokens
            .iter()
            .filter(|t| t.tok == lex::Tok::Comment)
            .nth(differs)
            .map_or(src.len()..src.len(), |t| t.span.clone());
        return Err(unsafe_at(
            span,
            "formatting would lose or move a comment",
            "this comment",
        ));
    }
    Ok(())
}
