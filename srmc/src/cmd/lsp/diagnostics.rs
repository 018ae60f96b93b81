//! The checker's diagnostics as the editor shows them: the primary label's
//! range, the code, the message with the label and help, and the secondary
//! labels as related places in the same file.

use lsp_types as lsp;
use srm_compiler::diag::{Diagnostic, Severity};

use super::text::LineIndex;

/// One diagnostic of the file at `uri`, whose text `index` indexes.
pub fn to_lsp(d: &Diagnostic, uri: &lsp::Uri, index: &LineIndex) -> lsp::Diagnostic {
    let primary = d.labels.iter().find(|l| l.primary).or(d.labels.first());
    let range = primary.map_or_else(|| index.range(&(0..0)), |l| index.range(&l.span));
    let mut message = d.message.clone();
    if let Some(label) = primary.filter(|l| !l.message.is_empty() && l.message != d.message) {
        message.push_str(&format!("\n{}", label.message));
    }
    if let Some(help) = &d.help {
        message.push_str(&format!("\nhelp: {help}"));
    }
    let related: Vec<_> = d
        .labels
        .iter()
        .filter(|l| !l.primary && Some(*l) != primary)
        .map(|l| lsp::DiagnosticRelatedInformation {
            location: lsp::Location::new(uri.clone(), index.range(&l.span)),
            message: l.message.clone(),
        })
        .collect();
    lsp::Diagnostic {
        range,
        severity: Some(match d.severity {
            Severity::Error => lsp::DiagnosticSeverity::ERROR,
            Severity::Warning => lsp::DiagnosticSeverity::WARNING,
        }),
        code: Some(lsp::NumberOrString::String(d.code.as_str().to_string())),
        source: Some("srmc".to_string()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..lsp::Diagnostic::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cmd::lsp::text::Encoding;
    use srm_compiler::check::check_source;

    #[test]
    fn a_duplicate_rule_points_at_both() {
        let text = "RULE A (strength = 0.5)\nTHEN Action = ConsumeTarget\n\
                    RULE A (strength = 0.5)\nTHEN Action = ConsumeTarget\n";
        let (_, checked) = check_source(text, &|p| Err(format!("no file {p}")));
        let uri = "file:///rules.srm".parse::<lsp::Uri>().unwrap();
        let index = LineIndex::new(text, Encoding::Utf16);
        let all: Vec<_> = checked
            .diagnostics
            .iter()
            .map(|d| to_lsp(d, &uri, &index))
            .collect();
        let names = all.iter().find(|d| d.message.contains("name")).unwrap();
        assert_eq!(names.severity, Some(lsp::DiagnosticSeverity::ERROR));
        assert_eq!(names.range.start.line, 2);
        let related = names.related_information.as_ref().unwrap();
        assert_eq!(related[0].location.range.start.line, 0);
        assert!(matches!(&names.code, Some(lsp::NumberOrString::String(c)) if c.starts_with('E')));
    }
}
