//! A rulebase as the learner holds it: each rule's syntax tree, its checked
//! normal form, its strength (tuned by RL apart from the tree) and its
//! lineage, so a user can see where an evolved rule came from.

use serde::{Deserialize, Serialize};
use srm_compiler::ast;
use srm_compiler::check::check_rule;
use srm_compiler::cond::{CheckedRule, Condition, Conj};
use srm_compiler::vocab::Vocabulary;

use crate::create::Operator;

/// Where a rule came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lineage {
    /// The operator that made it.
    pub operator: Operator,
    /// The rule it was derived from, if any; for a rule made to meet an
    /// expectation (`Operator::Require`), that expectation.
    pub parent: Option<String>,
    /// The generation it was created in (0: the initial population).
    pub born: usize,
}

/// How a rule took part in an evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RuleStats {
    /// Robot-steps in which the rule was in the active set.
    pub active: u64,
    /// Robot-steps in which it fired.
    pub fired: u64,
}

/// One rule of a learned rulebase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnedRule {
    /// The rule as written; its `strength` literal is only refreshed when the
    /// rulebase is printed, [`LearnedRule::strength`] is the live value.
    pub rule: ast::Rule,
    /// The rule checked against the vocabulary.
    pub checked: CheckedRule,
    /// The strength S of equation (1).
    pub strength: f64,
    pub lineage: Lineage,
    /// From the rulebase's latest fitness evaluation.
    pub stats: RuleStats,
}

impl LearnedRule {
    /// Checks `rule` and wraps it; `None` (with the reason) if it does not
    /// type-check, which the creation operators promise never happens.
    pub fn new(rule: ast::Rule, vocab: &Vocabulary, lineage: Lineage) -> Result<Self, String> {
        let checked = check_rule(&rule, vocab).map_err(|diags| {
            diags
                .iter()
                .map(|d| format!("{}: {}", d.code.as_str(), d.message))
                .collect::<Vec<_>>()
                .join("; ")
        })?;
        Ok(LearnedRule {
            strength: rule.strength.value,
            rule,
            checked,
            lineage,
            stats: RuleStats::default(),
        })
    }

    /// The rule's name.
    pub fn name(&self) -> &str {
        &self.rule.name.name
    }

    /// Whether two rules have the same condition and action, whatever their
    /// names and strengths.
    pub fn same_logic(&self, other: &LearnedRule) -> bool {
        same_condition(&self.checked.condition, &other.checked.condition)
            && self.checked.action == other.checked.action
            && self.checked.params == other.checked.params
    }
}

/// Whether two conditions test the same sets, spans aside.
fn same_condition(a: &Condition, b: &Condition) -> bool {
    let same_conj = |x: &Conj, y: &Conj| {
        x.tests.len() == y.tests.len()
            && x.tests
                .iter()
                .zip(&y.tests)
                .all(|(s, t)| s.feature == t.feature && s.set == t.set)
    };
    same_conj(&a.own, &b.own)
        && a.groups.len() == b.groups.len()
        && a.groups
            .iter()
            .zip(&b.groups)
            .all(|(g, h)| g.negated == h.negated && same_conj(&g.conj, &h.conj))
}

/// A candidate solution: a set of rules and its fitness.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Rulebase {
    pub rules: Vec<LearnedRule>,
    /// The mean reward of its last fitness evaluation (LearnRules line 11).
    pub fitness: Option<f64>,
}

impl Rulebase {
    /// The checked rules, in order, for lowering.
    pub fn checked(&self) -> Vec<CheckedRule> {
        self.rules.iter().map(|r| r.checked.clone()).collect()
    }

    /// The checked rules with their current strengths, in order: what the
    /// engine decides with, for proving expectations.
    pub fn deciding(&self) -> Vec<CheckedRule> {
        self.rules
            .iter()
            .map(|r| CheckedRule {
                strength: r.strength,
                ..r.checked.clone()
            })
            .collect()
    }

    /// The current strengths, in rule order.
    pub fn strengths(&self) -> Vec<f64> {
        self.rules.iter().map(|r| r.strength).collect()
    }

    /// Whether both hold the same rules (by name, as rules are never
    /// renamed) with the same strengths, in the same order; records and
    /// fitness aside.
    pub fn same_rules(&self, other: &Rulebase) -> bool {
        self.rules.len() == other.rules.len()
            && self
                .rules
                .iter()
                .zip(&other.rules)
                .all(|(a, b)| a.name() == b.name() && a.strength.to_bits() == b.strength.to_bits())
    }

    /// Whether a rule of this name is present.
    pub fn has(&self, name: &str) -> bool {
        self.rules.iter().any(|r| r.name() == name)
    }

    /// The rulebase as a syntax tree: rules sorted by strength, strongest
    /// first (ties by name), each with its live strength written in exactly,
    /// so that the printed file behaves as the learned one did.
    pub fn to_file(&self) -> (ast::File, Vec<&LearnedRule>) {
        let mut order: Vec<&LearnedRule> = self.rules.iter().collect();
        order.sort_by(|a, b| {
            b.strength
                .total_cmp(&a.strength)
                .then_with(|| a.name().cmp(b.name()))
        });
        let items = order
            .iter()
            .map(|r| {
                let mut rule = r.rule.clone();
                rule.strength.value = r.strength;
                ast::Item::Rule(rule)
            })
            .collect();
        (ast::File { items }, order)
    }

    /// The rulebase as readable `.srm` text through the one printer, each
    /// rule preceded by a comment with its record and lineage.
    pub fn to_srm(&self, header: &[String]) -> String {
        let (file, order) = self.to_file();
        let annotate = |i: usize| {
            let r = order[i];
            let mut lines = if i == 0 { header.to_vec() } else { Vec::new() };
            lines.push(describe(r));
            lines
        };
        srm_compiler::print::print_file_annotated(&file, &annotate)
    }
}

/// "fired 312 times, active in 840 robot-steps; Cover in generation 4 (from X)".
fn describe(r: &LearnedRule) -> String {
    let origin = match &r.lineage.parent {
        Some(p) => format!(
            "{} of {} in generation {}",
            r.lineage.operator.name(),
            p,
            r.lineage.born
        ),
        None => format!(
            "{} in generation {}",
            r.lineage.operator.name(),
            r.lineage.born
        ),
    };
    let times = |n: u64| {
        if n == 1 {
            "1 time".to_string()
        } else {
            format!("{n} times")
        }
    };
    format!(
        "fired {}, active in {} robot-steps; made by {origin}",
        times(r.stats.fired),
        r.stats.active
    )
}
