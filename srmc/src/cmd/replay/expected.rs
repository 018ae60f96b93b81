//! The recorded decisions against expectations (`--expect SPEC.srm`): of
//! the lines each expectation covers, in how many the robot did what it
//! does not allow, and the first. A recording of a real robot is so
//! checked against the requirements its rules were proved to meet.

use srm_compiler::cond::CheckedExpect;
use srm_compiler::vocab::Vocabulary;

use crate::recording::{Line, Logged};

/// One expectation's lines so far.
#[derive(Clone, Debug, Default)]
pub struct Count {
    /// Lines with a recorded decision that its condition covers.
    pub covered: u64,
    /// Of those, the lines whose decision it does not allow.
    pub broken: u64,
    /// The first of those: the recording (by index), line, robot and step.
    pub first: Option<(usize, usize, Option<u64>, Option<u64>)>,
}

/// Every expectation's lines so far.
pub struct Expected<'a> {
    pub expects: &'a [CheckedExpect],
    vocab: &'a Vocabulary,
    pub counts: Vec<Count>,
}

impl<'a> Expected<'a> {
    pub fn new(expects: &'a [CheckedExpect], vocab: &'a Vocabulary) -> Self {
        Expected {
            expects,
            vocab,
            counts: vec![Count::default(); expects.len()],
        }
    }

    /// Counts `line` of recording `file`, if it says what the robot did.
    pub fn line(&mut self, file: usize, line: &Line) {
        let call = match &line.decision {
            None => return,
            Some(Logged::Nothing) => None,
            Some(Logged::Fired(f)) => Some((f.action, f.params.as_slice())),
        };
        let percept = self.vocab.as_declared(&line.percept);
        for (e, c) in self.expects.iter().zip(&mut self.counts) {
            if !e.condition.holds_in(&percept, self.vocab) {
                continue;
            }
            c.covered += 1;
            if !e.allows(call) {
                c.broken += 1;
                c.first
                    .get_or_insert((file, line.number, line.robot, line.step));
            }
        }
    }
}
