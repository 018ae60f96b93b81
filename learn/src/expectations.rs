//! What a learned rulebase should do in every state: the expectations
//! (`EXPECT`) of a learning configuration's `expect` file, which each
//! rulebase failing one is given a rule to meet (`Learner::require`) and
//! the final choice and the pick among runs hold the candidates to
//! (`choose.rs`, `runs.rs`), proved as `srmc check` proves them.

use srm_compiler::ast;
use srm_compiler::check::check_expect;
use srm_compiler::cond::{CheckedExpect, CheckedRule};
use srm_compiler::diag::Diagnostic;
use srm_compiler::verify::{self, Verdict};
use srm_compiler::vocab::Vocabulary;

use crate::rulebase::Rulebase;

/// Expectations as written and as checked, in the same order.
#[derive(Clone, Debug, Default)]
pub struct Expectations {
    pub written: Vec<ast::Expect>,
    pub checked: Vec<CheckedExpect>,
}

impl Expectations {
    /// Checks `written` against `vocab`; the errors of the first that does
    /// not check.
    pub fn new(written: Vec<ast::Expect>, vocab: &Vocabulary) -> Result<Self, Vec<Diagnostic>> {
        let checked = written
            .iter()
            .map(|e| check_expect(e, vocab))
            .collect::<Result<_, _>>()?;
        Ok(Expectations { written, checked })
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.checked.is_empty()
    }

    /// The verdict of each expectation on `rules`, in order.
    pub fn verdicts(&self, rules: &[CheckedRule], vocab: &Vocabulary) -> Vec<Verdict> {
        verify::verify_all(rules, &self.checked, vocab, verify::DEFAULT_BUDGET)
    }

    /// Whether `rulebase`, with its live strengths, meets every one.
    pub fn met_by(&self, rulebase: &Rulebase, vocab: &Vocabulary) -> bool {
        let rules = rulebase.deciding();
        self.verdicts(&rules, vocab)
            .iter()
            .all(|v| *v == Verdict::Holds)
    }
}
