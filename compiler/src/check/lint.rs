//! Warnings across the rules of a file: exact duplicates, and rules that a
//! stronger rule always overrides (shadowed). Both rest on the one
//! [`subsumes`] that the learner also uses to delete rules.

use crate::codes::Code;
use crate::cond::{CheckedRule, subsumes};
use crate::diag::Diagnostic;
use crate::vocab::Vocabulary;

use super::describe;

/// Whether two rules hold in the same states (each condition subsumes the
/// other) and do the same thing, whatever their names and strengths.
fn same(a: &CheckedRule, b: &CheckedRule) -> bool {
    a.action == b.action
        && a.params == b.params
        && subsumes(&a.condition, &b.condition)
        && subsumes(&b.condition, &a.condition)
}

/// `TurnLeft (Speed = 0, Turn_rate = 30)`.
fn call(r: &CheckedRule, vocab: &Vocabulary) -> String {
    let Some(a) = vocab.actions.get(r.action) else {
        return format!("action #{}", r.action);
    };
    if a.params.is_empty() {
        return a.name.clone();
    }
    let args: Vec<String> = a
        .params
        .iter()
        .zip(&r.params)
        .map(|(p, v)| format!("{} = {}", p.name, describe::num(*v)))
        .collect();
    format!("{} ({})", a.name, args.join(", "))
}

/// Warnings about `rules` as a whole, in rule order: W403 for a rule that
/// repeats an earlier one, W404 for a rule that never fires because a rule
/// of strictly higher strength holds whenever it holds. A rule whose
/// condition never holds is left to W402.
pub fn lint(rules: &[CheckedRule], vocab: &Vocabulary) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (j, b) in rules.iter().enumerate() {
        if b.condition.never_holds() {
            continue;
        }
        if let Some(a) = rules[..j].iter().find(|a| same(a, b)) {
            out.push(
                Diagnostic::new(
                    Code::DuplicateRuleBody,
                    format!("rule `{}` repeats rule `{}`", b.name, a.name),
                )
                .primary(b.name_span.clone(), "this rule")
                .secondary(
                    a.name_span.clone(),
                    format!("has the same condition and action, {}", call(a, vocab)),
                )
                .help("delete one of the two"),
            );
            continue;
        }
        let shadow = rules.iter().find(|a| {
            a.strength > b.strength
                && !a.condition.never_holds()
                && subsumes(&a.condition, &b.condition)
        });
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
    fn rules_that_never_hold_are_left_to_their_own_warning() {
        let src = "RULE Wide (strength = 0.9) THEN Action = ConsumeTarget\n\
                   RULE Never (strength = 0.5) IF EXIST (Range < 1 AND Range > 2) THEN Action = ConsumeTarget\n";
        assert_eq!(warnings(src), []);
    }
}
