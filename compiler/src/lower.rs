//! Checked rules to the runtime's decision-table program.
//!
//! The normal form maps one to one onto the runtime's rule specs: each
//! rule's own tests, its track groups in order, and its witness group. The
//! runtime builds the table (per feature, the cells between the end points
//! of all tests, and a bit set per cell) and validates it; the vocabulary's
//! names go into the program for disassembly and traces.

use srm_runtime::{
    ActionInfo, FeatureInfo, GroupSpec, Program, RuleSpec, Set, Signature, TestSpec,
};

use crate::cond::{CheckedRule, Conj, ValueSet};
use crate::vocab::{Feature, Vocabulary};

/// Compiles checked rules (in order: rule `i` of the program is `rules[i]`).
///
/// # Panics
/// If a rule was not checked against `vocab` (an id out of range, or a test
/// of the wrong kind): the checker never produces such a rule.
pub fn lower(rules: &[CheckedRule], vocab: &Vocabulary) -> Program {
    let specs: Vec<RuleSpec> = rules.iter().map(spec).collect();
    Program::build(vocab.hash(), signature(vocab), &specs)
        .unwrap_or_else(|e| panic!("checked rules always lower: {e}"))
}

/// The names of `vocab` that a program keeps.
pub fn signature(vocab: &Vocabulary) -> Signature {
    let feature = |f: &Feature| FeatureInfo {
        name: f.name.clone(),
        values: f.ty.value_names().into_iter().map(String::from).collect(),
    };
    Signature {
        sensors: vocab.sensors.iter().map(feature).collect(),
        track_attrs: vocab.tracks.iter().map(feature).collect(),
        actions: vocab
            .actions
            .iter()
            .map(|a| ActionInfo {
                name: a.name.clone(),
                params: a.params.iter().map(|p| p.name.clone()).collect(),
            })
            .collect(),
    }
}

fn spec(rule: &CheckedRule) -> RuleSpec {
    RuleSpec {
        name: rule.name.clone(),
        strength: rule.strength,
        action: rule.action,
        params: rule.params.clone(),
        own: tests(&rule.condition.own),
        groups: rule
            .condition
            .groups
            .iter()
            .map(|g| GroupSpec {
                negated: g.negated,
                tests: tests(&g.conj),
            })
            .collect(),
        witness: rule.witness,
    }
}

fn tests(conj: &Conj) -> Vec<TestSpec> {
    conj.tests
        .iter()
        .map(|t| TestSpec {
            feature: t.feature,
            set: match t.set {
                ValueSet::Range(i) => Set::Range {
                    lo: i.lo,
                    lo_closed: i.lo_closed,
                    hi: i.hi,
                    hi_closed: i.hi_closed,
                },
                ValueSet::Members(m) => Set::Members(m),
            },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::{check_source, standard_vocabulary};

    #[test]
    fn the_paper_rule_lowers_and_reads_back() {
        let src = include_str!("../../examples/paper_rule.srm");
        let (_, checked) = check_source(src, &|_| Err("no files".into()));
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        let vocab = standard_vocabulary();
        let p = lower(&checked.rules, &vocab);
        assert_eq!(p.n_rules(), 1);
        assert_eq!(p.rule_name(0), "AvdFrontRobot");
        assert_eq!(p.action(0), vocab.action("TurnLeft").unwrap());
        assert_eq!(p.params(0), &[0.0, 30.0]);
        assert_eq!(p.strengths(), &[0.85]);
        assert_eq!(p.vocab_hash(), vocab.hash());
        assert_eq!((p.n_sensors(), p.n_track_attrs()), (3, 4));
        assert_eq!(p.witness_group(0), Some(0));
        let back = Program::from_bytes(&p.to_bytes(), Some(vocab.hash())).unwrap();
        assert_eq!(back, p);
    }
}
