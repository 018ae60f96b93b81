//! Expectations kept in a file of their own, a *spec* (`--expect SPEC.srm`
//! of `srmc check` and `srmc prune`): whether rules are of its vocabulary,
//! and what its expectations make of them.

use srm_compiler::ast::File;
use srm_compiler::check::{Checked, expect};
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::verify::{self, Verdict};

use crate::load::Source;

/// A checked file whose expectations other files' rules must meet.
pub struct Spec {
    pub source: Source,
    pub checked: Checked,
}

impl Spec {
    /// E503, against the rules' file `file` (checked into `checked`), when
    /// its vocabulary is not the spec's.
    pub fn other_vocabulary(&self, file: &File, checked: &Checked) -> Option<Diagnostic> {
        let (mine, theirs) = (&self.checked.vocab, &checked.vocab);
        if mine.hash() == theirs.hash() {
            return None;
        }
        let at = file.items.first().map_or(0..0, |i| i.span());
        Some(
            Diagnostic::new(
                Code::ExpectVocabulary,
                format!(
                    "the expectations of `{}` are of vocabulary `{}`, these rules of `{}`",
                    self.source.name, mine.platform, theirs.platform
                ),
            )
            .primary(at, "these rules are checked against another vocabulary")
            .help("give the rules and the expectations the same `USE`"),
        )
    }

    /// The verdict of each expectation on the rules of `checked` (of the
    /// file called `name`, of the spec's vocabulary), with its diagnostic
    /// against the spec when it does not hold.
    pub fn judge(&self, checked: &Checked, name: &str) -> Vec<(Verdict, Option<Diagnostic>)> {
        let (vocab, expects) = (&checked.vocab, &self.checked.expects);
        let verdicts = verify::verify_all(&checked.rules, expects, vocab, verify::DEFAULT_BUDGET);
        expects
            .iter()
            .zip(verdicts)
            .map(|(e, verdict)| {
                let d = expect::diagnostic(&checked.rules, e, vocab, &verdict, Some(name));
                (verdict, d)
            })
            .collect()
    }
}
