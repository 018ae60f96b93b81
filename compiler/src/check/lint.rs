//! Warnings across the rules of a file: exact duplicates, and rules that a
//! stronger rule always overrides (shadowed). Both rest on the one
//! [`subsumes`] that the learner also uses to delete rules.

use std::collections::HashMap;

use crate::codes::Code;
use crate::cond::{CheckedRule, subsumes};
use crate::diag::Diagnostic;
use crate::vocab::Vocabulary;

use super::describe;

/// Facts about a condition that are necessary for `subsumes(a, b)`, cheap to
/// compare, so that most pairs of rules are never handed to it.
struct Shape {
    /// The own sensors tested, folded into 64 bits.
    own: u64,
    exist: bool,
    not_exist: bool,
    never: bool,
}

impl Shape {
    fn of(r: &CheckedRule) -> Shape {
        let c = &r.condition;
        Shape {
            own: c
                .own
                .tests
                .iter()
                .fold(0, |m, t| m | 1u64 << (t.feature % 64)),
            exist: c.groups.iter().any(|g| !g.negated),
            not_exist: c.groups.iter().any(|g| g.negated),
            never: c.never_holds(),
        }
    }

    /// `false` when `subsumes(a, b)` cannot hold: `a` tests a sensor `b`
    /// leaves free, or has a kind of group `b` lacks.
    fn may_subsume(&self, b: &Shape) -> bool {
        self.own & !b.own == 0 && (!self.exist || b.exist) && (!self.not_exist || b.not_exist)
    }
}

/// Warnings about `rules` as a whole, in rule order: W403 for a rule that
/// repeats an earlier one, W404 for a rule that never fires because a rule
/// of strictly higher strength holds whenever it holds (the strongest such
/// rule is named). A rule whose condition never holds is left to W402.
///
/// The shadow search is quadratic in the number of rules in the worst case;
/// a cheap pre-test of each pair keeps it fast on rulebases of thousands.
pub fn lint(rules: &[CheckedRule], vocab: &Vocabulary) -> Vec<Diagnostic> {
    let shapes: Vec<Shape> = rules.iter().map(Shape::of).collect();
    // Rules by strength, strongest first (ties in source order): the first
    // shadowing rule found is the strongest, the one to outrank.
    let mut by_strength: Vec<usize> = (0..rules.len()).collect();
    by_strength.sort_by(|&i, &j| rules[j].strength.total_cmp(&rules[i].strength));
    let mut calls: HashMap<(usize, Vec<u64>), Vec<usize>> = HashMap::new();
    let mut out = Vec::new();
    for (j, b) in rules.iter().enumerate() {
        if shapes[j].never {
            continue;
        }
        let earlier = calls.entry(b.call_key()).or_default();
        let duplicate = earlier.iter().map(|&i| &rules[i]).find(|a| a.alike(b));
        earlier.push(j);
        if let Some(a) = duplicate {
            out.push(
                Diagnostic::new(
                    Code::DuplicateRuleBody,
                    format!("rule `{}` repeats rule `{}`", b.name, a.name),
                )
                .primary(b.name_span.clone(), "this rule")
                .secondary(
                    a.name_span.clone(),
                    format!(
                        "has the same condition and action, {}",
                        describe::call(a, vocab)
                    ),
                )
                .help("delete one of the two"),
            );
            continue;
        }
        let shadow = by_strength
            .iter()
            .take_while(|&&i| rules[i].strength > b.strength)
            .find(|&&i| {
                !shapes[i].never
                    && shapes[i].may_subsume(&shapes[j])
                    && subsumes(&rules[i].condition, &b.condition)
            })
            .map(|&i| &rules[i]);
        if let Some(a) = shadow {
            let (sa, sb) = (describe::num(a.strength), describe::num(b.strength));
            out.push(
                Diagnostic::new(
                    Code::Shadowed,
                    format!(
                        "rule `{}` can never fire: `{}` always wins over it",
                        b.name, a.name
                    ),
                )
                .primary(b.name_span.clone(), format!("strength {sb}: never fires"))
                .secondary(
                    a.name_span.clone(),
                    format!("strength {sa}, and holds whenever `{}` holds", b.name),
                )
                .help(format!(
                    "raise `{}`'s strength above {sa}, narrow `{}`, or delete `{}`",
                    b.name, a.name, b.name
                )),
            );
        }
    }
    super::tidy(&mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::super::{check_source, standard_vocabulary};
    use super::*;

    fn no_use(_: &str) -> Result<String, String> {
        Err("no files here".into())
    }

    fn warnings(src: &str) -> Vec<(Code, String)> {
        let (_, checked) = check_source(src, &no_use);
        assert!(
            checked.diagnostics.iter().all(|d| !d.is_error()),
            "{:?}",
            checked.diagnostics
        );
        lint(&checked.rules, &standard_vocabulary())
            .into_iter()
            .map(|d| (d.code, d.message))
            .collect()
    }

    #[test]
    fn duplicates_are_found_whatever_the_names_and_layout() {
        let src = "RULE A (strength = 0.5) IF Stall = false AND EXIST (Range < 2) THEN Action = ConsumeTarget\n\
                   RULE B (strength = 0.4) IF EXIST (Range < 2 AND Range < 3) AND Stall = false THEN Action = ConsumeTarget\n\
                   RULE C (strength = 0.5) IF Stall = false AND EXIST (Range < 2) THEN Action = MoveStraight (Speed = 0.2)\n";
        assert_eq!(
            warnings(src),
            [(Code::DuplicateRuleBody, "rule `B` repeats rule `A`".into())]
        );
    }

    #[test]
    fn a_stronger_wider_rule_shadows_a_narrower_one() {
        let src = "RULE Wide (strength = 0.9) IF EXIST (Range < 2) THEN Action = ConsumeTarget\n\
                   RULE Narrow (strength = 0.5) IF Stall = false AND EXIST (Range < 1 AND Identity = Robot) THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)\n\
                   RULE Equal (strength = 0.9) IF EXIST (Range < 1) THEN Action = TurnRight (Speed = 0, Turn_rate = 30)\n\
                   RULE Stronger (strength = 0.95) IF EXIST (Range < 0.5) THEN Action = TurnRight (Speed = 0, Turn_rate = 10)\n";
        let w = warnings(src);
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!(w[0].0, Code::Shadowed);
        assert!(w[0].1.starts_with("rule `Narrow`"), "{}", w[0].1);
    }

    #[test]
    fn the_strongest_shadowing_rule_is_named() {
        let src = "RULE W1 (strength = 0.8) IF EXIST (Range < 2) THEN Action = ConsumeTarget\n\
                   RULE W2 (strength = 0.95) IF EXIST (Range < 3) THEN Action = ConsumeTarget\n\
                   RULE N (strength = 0.5) IF EXIST (Range < 1) THEN Action = MoveStraight (Speed = 0.1)\n";
        let w = warnings(src);
        assert_eq!(w.len(), 2, "{w:?}");
        assert_eq!(w[0].1, "rule `W1` can never fire: `W2` always wins over it");
        assert_eq!(w[1].1, "rule `N` can never fire: `W2` always wins over it");
    }

    #[test]
    fn rules_that_never_hold_are_left_to_their_own_warning() {
        let src = "RULE Wide (strength = 0.9) THEN Action = ConsumeTarget\n\
                   RULE Never (strength = 0.5) IF EXIST (Range < 1 AND Range > 2) THEN Action = ConsumeTarget\n";
        assert_eq!(warnings(src), []);
    }
}
