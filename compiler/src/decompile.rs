//! A compiled program back to rules: what a robot's `.srmb` decides, as
//! rules that can be read, checked, proved and compared (`srmc disasm
//! --rules`, and every `srmc` command that reads rules takes a `.srmb`).
//!
//! The runtime reads each rule's tests back from the decision table
//! ([`Program::rule_specs`]); here they are narrowed from the readings the
//! table admits to the declared range (the inverse of
//! [`FeatureType::widen_to_readings`](crate::vocab::FeatureType::widen_to_readings)), tests that then admit the whole
//! range dropped, as the checker's normal form has them. A program that
//! `srmc build` made reads back to rules that compile to the same bytes.
//! [`confirm`] holds the printed rules, checked again, to the program's, so
//! that text which would mean anything else is never handed out.

use srm_runtime::{Program, RuleSpec, Set, TestSpec};

use crate::ast::{self, Item};
use crate::check::Checked;
use crate::cond::{CheckedRule, Condition, Conj, Group, Interval, Test, ValueSet};
use crate::unparse;
use crate::vocab::{Feature, Vocabulary};

/// The rules of `program`, in program order, as the checker would have
/// them, or why they cannot be: another vocabulary, a table no test can
/// say, a strength outside `[0, 1]`, an action or parameter the vocabulary
/// lacks.
pub fn decompile(program: &Program, vocab: &Vocabulary) -> Result<Vec<CheckedRule>, String> {
    if program.vocab_hash() != vocab.hash() {
        return Err(format!(
            "the program was compiled against vocabulary {:016x}, not `{}` ({:016x})",
            program.vocab_hash(),
            vocab.platform,
            vocab.hash()
        ));
    }
    let specs = program.rule_specs()?;
    specs.iter().map(|s| rule(s, vocab)).collect()
}

/// The rules as a file: `header` (a `USE`, say) first, then a rule each.
pub fn to_file(rules: &[CheckedRule], vocab: &Vocabulary, header: Option<Item>) -> ast::File {
    let items = header.into_iter().chain(rules.iter().map(|r| {
        Item::Rule(unparse::rule(
            vocab,
            &r.name,
            r.strength,
            &r.condition,
            r.action,
            &r.params,
        ))
    }));
    ast::File {
        items: items.collect(),
    }
}

/// Whether `checked`, the printed rules checked again, are `rules`: without
/// errors, the same rules in the same order, of the same names, strengths,
/// actions, conditions (provably) and witness groups. The error names the
/// first that is not.
pub fn confirm(rules: &[CheckedRule], checked: &Checked) -> Result<(), String> {
    if let Some(e) = checked.diagnostics.iter().find(|d| d.is_error()) {
        return Err(format!(
            "the rules read back do not check: {} {}",
            e.code.as_str(),
            e.message
        ));
    }
    if checked.rules.len() != rules.len() {
        return Err(format!(
            "{} rules read back, {} checked",
            rules.len(),
            checked.rules.len()
        ));
    }
    for (a, b) in rules.iter().zip(&checked.rules) {
        let same = a.name == b.name
            && a.strength.to_bits() == b.strength.to_bits()
            && a.witness == b.witness
            && a.alike(b);
        if !same {
            return Err(format!(
                "rule `{}` cannot be written as rules say it: printed, it checks to another rule",
                a.name
            ));
        }
    }
    Ok(())
}

/// The checked rule of a spec read back.
fn rule(spec: &RuleSpec, vocab: &Vocabulary) -> Result<CheckedRule, String> {
    let fail = |why: String| format!("rule `{}`: {why}", spec.name);
    if !(0.0..=1.0).contains(&spec.strength) {
        return Err(fail(format!(
            "strength {} is outside [0, 1]",
            spec.strength
        )));
    }
    let action = vocab
        .actions
        .get(spec.action)
        .ok_or_else(|| fail(format!("action {} is not in the vocabulary", spec.action)))?;
    if spec.params.len() != action.params.len() {
        return Err(fail(format!(
            "`{}` takes {} parameters, the program gives {}",
            action.name,
            action.params.len(),
            spec.params.len()
        )));
    }
    let groups = spec
        .groups
        .iter()
        .map(|g| Group {
            negated: g.negated,
            conj: conj(&g.tests, &vocab.tracks),
            span: 0..0,
        })
        .collect();
    Ok(CheckedRule {
        name: spec.name.clone(),
        strength: spec.strength,
        condition: Condition {
            own: conj(&spec.own, &vocab.sensors),
            groups,
        },
        action: spec.action,
        params: spec.params.clone(),
        name_span: 0..0,
        witness: spec.witness,
    })
}

/// The normal-form conjunction of tests read back on `features`.
fn conj(tests: &[TestSpec], features: &[Feature]) -> Conj {
    let mut conj = Conj::default();
    for t in tests {
        let ty = &features[t.feature].ty;
        let set = ty.normalize(match t.set {
            Set::Range {
                lo,
                lo_closed,
                hi,
                hi_closed,
            } => ValueSet::Range(Interval {
                lo,
                lo_closed,
                hi,
                hi_closed,
            }),
            Set::Members(m) => ValueSet::Members(m),
        });
        if !ty.admits_all(&set) {
            conj.add(Test {
                feature: t.feature,
                set,
                span: 0..0,
            });
        }
    }
    conj
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::{check_source, standard_vocabulary};
    use crate::lower::lower;
    use crate::print::print_file;

    fn checked(src: &str) -> Checked {
        let (_, checked) = check_source(src, &|_| Err("no files".into()));
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        checked
    }

    /// The a priori rules compile, read back and print as rules that check
    /// to the same rules and compile to the same bytes.
    #[test]
    fn the_a_priori_rules_read_back_as_themselves() {
        let original = checked(include_str!("../../stdlib/apriori.srm"));
        let vocab = standard_vocabulary();
        let program = lower(&original.rules, &vocab);
        let rules = decompile(&program, &vocab).unwrap();
        assert_eq!(rules.len(), original.rules.len());
        for (a, b) in rules.iter().zip(&original.rules) {
            assert!(a.alike(b) && a.name == b.name, "{}", b.name);
            assert_eq!((a.strength, a.witness), (b.strength, b.witness));
        }
        let text = print_file(&to_file(&rules, &vocab, None));
        let again = checked(&text);
        confirm(&rules, &again).unwrap();
        assert_eq!(lower(&again.rules, &vocab).to_bytes(), program.to_bytes());
    }

    #[test]
    fn ranges_come_back_within_the_declared_range() {
        let vocab = standard_vocabulary();
        let original = checked(
            "RULE Near (strength = 0.5) IF EXIST (Range < 2.5 AND Identity = Robot) \
             THEN Action = TurnLeft (Speed = 0.2, Turn_rate = 30)\n",
        );
        let rules = decompile(&lower(&original.rules, &vocab), &vocab).unwrap();
        let text = print_file(&to_file(&rules, &vocab, None));
        assert_eq!(
            text,
            "RULE Near (strength = 0.5)\n\
             IF    EXIST ( Range < 2.5 AND\n\
             \x20             Identity = Robot )\n\
             THEN  Action = TurnLeft (Speed = 0.2, Turn_rate = 30)\n"
        );
    }

    #[test]
    fn another_vocabulary_is_refused() {
        let original = checked(include_str!("../../stdlib/apriori.srm"));
        let program = lower(&original.rules, &standard_vocabulary());
        let other = Vocabulary::empty("Other");
        let e = decompile(&program, &other).unwrap_err();
        assert!(e.contains("not `Other`"), "{e}");
    }

    #[test]
    fn a_strength_no_rule_can_have_is_named() {
        let vocab = standard_vocabulary();
        let mut original = checked(include_str!("../../examples/paper_rule.srm"));
        original.rules[0].strength = 1.5;
        let e = decompile(&lower(&original.rules, &vocab), &vocab).unwrap_err();
        assert_eq!(e, "rule `AvdFrontRobot`: strength 1.5 is outside [0, 1]");
    }
}
