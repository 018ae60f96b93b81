//! Rule creation on the syntax tree: random rules, covering rules for states
//! no rule matched, and mutants of parent rules (section 4.3 of the paper);
//! and rules that meet an expectation a rulebase fails.
//!
//! Every rule made here type-checks against the vocabulary by construction:
//! names exist, each predicate fits its feature's type, literals lie inside
//! the declared ranges on a grid of round numbers, intervals are non-empty,
//! every action parameter is given once and in range, and an action that
//! `NEEDS EXIST (...)` gets a positive group implying it. Conditions stay
//! small (at most three tests per conjunction) and never hold always.
//!
//! The operators work on the checker's normal form of a rule (its
//! [`Condition`](srm_compiler::cond::Condition)), where "admits the state"
//! and "implies the `NEEDS`" can be decided, and then write the rule out
//! plainly: `Range < 2.5`, `Bearing = [-15, 15]`, `Identity = Robot`.
//! Created nodes have `0..0` spans.
//!
//! The same random state gives the same rule.

mod cover;
mod draft;
mod mutate;
mod random;
mod require;
mod values;

use serde::{Deserialize, Serialize};
use srm_compiler::vocab::Vocabulary;

pub use cover::cover;
pub use mutate::{mutate, mutate_with};
pub use random::random_rule;
pub use require::require;

/// One recorded robot-step, as the experience pool stores it.
#[derive(Clone, Copy, Debug)]
pub struct StateSample<'a> {
    /// Own sensor values, by sensor id: one per sensor of the vocabulary.
    pub sensors: &'a [f64],
    /// Rows of `vocab.tracks.len()` values, nearest first.
    pub tracks: &'a [f64],
    /// Bit set of the rules (by index in the parent rulebase) active in this state.
    pub active: &'a [u64],
    /// The rule that fired, if any.
    pub fired: Option<usize>,
}

/// The tracks of a state, one row of attribute values each.
pub(crate) fn tracks<'a>(
    vocab: &Vocabulary,
    state: &StateSample<'a>,
) -> impl Iterator<Item = &'a [f64]> {
    let n = vocab.tracks.len();
    (n > 0)
        .then(|| state.tracks.chunks_exact(n))
        .into_iter()
        .flatten()
}

/// Which operator made a rule: kept as the rule's lineage and printed in
/// evolved rulebases.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Operator {
    /// A hand-written a priori rule.
    Apriori,
    /// A random rule of the initial population.
    Random,
    /// A rule made to match a state no rule matched.
    Cover,
    /// An interval or set of a test made wider.
    WidenInterval,
    /// An interval or set of a test made narrower.
    NarrowInterval,
    /// A test added to the own tests or to a group.
    AddPredicate,
    /// A test removed.
    DropPredicate,
    /// An `EXIST` or `NOT EXIST` group added.
    AddExist,
    /// A group removed.
    DropExist,
    /// Another action, with its parameters.
    ChangeAction,
    /// The action's parameters moved within their ranges.
    MutateParams,
    /// A rule made to meet an expectation the rulebase failed
    /// (`require.rs`; not in the paper).
    Require,
}

impl Operator {
    /// Every operator.
    pub const ALL: [Operator; 12] = [
        Operator::Apriori,
        Operator::Random,
        Operator::Cover,
        Operator::WidenInterval,
        Operator::NarrowInterval,
        Operator::AddPredicate,
        Operator::DropPredicate,
        Operator::AddExist,
        Operator::DropExist,
        Operator::ChangeAction,
        Operator::MutateParams,
        Operator::Require,
    ];

    /// The operators [`mutate`] chooses from.
    pub const MUTATIONS: [Operator; 8] = [
        Operator::WidenInterval,
        Operator::NarrowInterval,
        Operator::AddPredicate,
        Operator::DropPredicate,
        Operator::AddExist,
        Operator::DropExist,
        Operator::ChangeAction,
        Operator::MutateParams,
    ];

    /// The operator's name, as in configurations and lineage comments.
    pub fn name(self) -> &'static str {
        match self {
            Operator::Apriori => "apriori",
            Operator::Random => "random",
            Operator::Cover => "cover",
            Operator::WidenInterval => "widen_interval",
            Operator::NarrowInterval => "narrow_interval",
            Operator::AddPredicate => "add_predicate",
            Operator::DropPredicate => "drop_predicate",
            Operator::AddExist => "add_exist",
            Operator::DropExist => "drop_exist",
            Operator::ChangeAction => "change_action",
            Operator::MutateParams => "mutate_params",
            Operator::Require => "require",
        }
    }
}

impl std::fmt::Display for Operator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One value per mutation operator, named as in `[operators]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    default,
    deny_unknown_fields,
    bound(deserialize = "T: Deserialize<'de>, PerMutation<T>: Default")
)]
pub struct PerMutation<T> {
    pub widen_interval: T,
    pub narrow_interval: T,
    pub add_predicate: T,
    pub drop_predicate: T,
    pub add_exist: T,
    pub drop_exist: T,
    pub change_action: T,
    pub mutate_params: T,
}

impl<T> PerMutation<T> {
    /// The value of `op`; `None` for the operators that are not mutations.
    pub fn get(&self, op: Operator) -> Option<&T> {
        match op {
            Operator::Apriori | Operator::Random | Operator::Cover | Operator::Require => None,
            Operator::WidenInterval => Some(&self.widen_interval),
            Operator::NarrowInterval => Some(&self.narrow_interval),
            Operator::AddPredicate => Some(&self.add_predicate),
            Operator::DropPredicate => Some(&self.drop_predicate),
            Operator::AddExist => Some(&self.add_exist),
            Operator::DropExist => Some(&self.drop_exist),
            Operator::ChangeAction => Some(&self.change_action),
            Operator::MutateParams => Some(&self.mutate_params),
        }
    }

    /// The value of `op`, to change; `None` for the operators that are not
    /// mutations.
    pub fn get_mut(&mut self, op: Operator) -> Option<&mut T> {
        match op {
            Operator::Apriori | Operator::Random | Operator::Cover | Operator::Require => None,
            Operator::WidenInterval => Some(&mut self.widen_interval),
            Operator::NarrowInterval => Some(&mut self.narrow_interval),
            Operator::AddPredicate => Some(&mut self.add_predicate),
            Operator::DropPredicate => Some(&mut self.drop_predicate),
            Operator::AddExist => Some(&mut self.add_exist),
            Operator::DropExist => Some(&mut self.drop_exist),
            Operator::ChangeAction => Some(&mut self.change_action),
            Operator::MutateParams => Some(&mut self.mutate_params),
        }
    }
}

impl<T> Default for PerMutation<Option<T>> {
    /// Nothing given.
    fn default() -> Self {
        PerMutation {
            widen_interval: None,
            narrow_interval: None,
            add_predicate: None,
            drop_predicate: None,
            add_exist: None,
            drop_exist: None,
            change_action: None,
            mutate_params: None,
        }
    }
}

/// The relative rates at which [`mutate_with`] picks each operator; an
/// operator that cannot change a given parent is skipped. A rate of 0 turns
/// an operator off.
pub type OperatorRates = PerMutation<f64>;

impl Default for OperatorRates {
    /// Every mutation equally likely.
    fn default() -> Self {
        PerMutation {
            widen_interval: 1.0,
            narrow_interval: 1.0,
            add_predicate: 1.0,
            drop_predicate: 1.0,
            add_exist: 1.0,
            drop_exist: 1.0,
            change_action: 1.0,
            mutate_params: 1.0,
        }
    }
}

impl OperatorRates {
    /// The rate of `op` as written: 0 for the operators that are not
    /// mutations.
    pub fn written(&self, op: Operator) -> f64 {
        self.get(op).copied().unwrap_or(0.0)
    }

    /// The rate of `op`: 0 for the operators that are not mutations, and for
    /// a negative or non-finite rate.
    pub fn rate(&self, op: Operator) -> f64 {
        let r = self.written(op);
        if r.is_finite() && r > 0.0 { r } else { 0.0 }
    }
}
