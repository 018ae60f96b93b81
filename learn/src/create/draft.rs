//! A rule under construction, kept in the checker's normal form so that its
//! meaning can be tested (does a state match it, does a group imply an
//! action's `NEEDS`), and written out as a syntax tree.

use srm_compiler::ast;
use srm_compiler::cond::{CheckedRule, Condition, Conj, Group, subsumes};
use srm_compiler::unparse;
use srm_compiler::vocab::Vocabulary;

use super::StateSample;

/// The most tests a created conjunction (own tests, or a group's) has.
pub(crate) const MAX_TESTS: usize = 3;
/// The most `EXIST` groups an operator gives a rule (one more may come with
/// an action's `NEEDS`).
pub(crate) const MAX_GROUPS: usize = 2;

/// A condition, an action and its parameters.
#[derive(Clone, Debug)]
pub(crate) struct Draft {
    pub condition: Condition,
    pub action: usize,
    /// One value per declared parameter, in declaration order.
    pub params: Vec<f64>,
}

impl Draft {
    /// The draft of a checked rule.
    pub fn from_checked(rule: CheckedRule) -> Draft {
        Draft {
            condition: rule.condition,
            action: rule.action,
            params: rule.params,
        }
    }

    /// Whether the draft makes a rule the checker accepts without warnings
    /// about its own condition: something to test, no group empty, a
    /// condition that may hold, and the action's `NEEDS` implied by a
    /// positive group.
    pub fn is_valid(&self, vocab: &Vocabulary) -> bool {
        let c = &self.condition;
        (!c.own.tests.is_empty() || !c.groups.is_empty())
            && c.groups.iter().all(|g| !g.conj.tests.is_empty())
            && !c.never_holds()
            && self.needs_met(vocab)
    }

    /// Whether the draft means another rule than `other`: another action or
    /// parameters, or a condition not provably equivalent to its own.
    pub fn differs(&self, other: &Draft) -> bool {
        let (a, b) = (&self.condition, &other.condition);
        self.action != other.action
            || self.params != other.params
            || !(subsumes(a, b) && subsumes(b, a))
    }

    /// Whether some positive group implies the action's `NEEDS`, if it has one.
    pub fn needs_met(&self, vocab: &Vocabulary) -> bool {
        vocab.actions[self.action]
            .needs
            .as_ref()
            .is_none_or(|needs| {
                self.condition
                    .groups
                    .iter()
                    .any(|g| !g.negated && g.conj.implies(needs))
            })
    }

    /// Whether `state` satisfies the condition.
    pub fn matches(&self, vocab: &Vocabulary, state: &StateSample) -> bool {
        let tracks: Vec<&[f64]> = super::tracks(vocab, state).collect();
        self.condition.matches(state.sensors, &tracks)
    }

    /// The rule as a syntax tree, every span `0..0`
    /// ([`srm_compiler::unparse::rule`]).
    pub fn rule(&self, vocab: &Vocabulary, name: &str, strength: f64) -> ast::Rule {
        unparse::rule(
            vocab,
            name,
            strength,
            &self.condition,
            self.action,
            &self.params,
        )
    }
}

/// A new group of `conj`, positive or `NOT EXIST`.
pub(crate) fn group(negated: bool, conj: Conj) -> Group {
    Group {
        negated,
        conj,
        span: 0..0,
    }
}
