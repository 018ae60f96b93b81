//! The delete half of CreateAndDeleteRules (LearnRules line 6): keeps a
//! rulebase small by removing weak rules; subsumed rules, which either can
//! never fire (a stronger rule holds wherever they do: the checker's W404)
//! or have the same action as a subsumer of about the same strength; and,
//! beyond the cap, the rules that did not fire, then the weakest.

use srm_compiler::cond::subsumes;

use crate::rulebase::{LearnedRule, Rulebase};

/// Limits on what deletion keeps.
#[derive(Clone, Copy, Debug)]
pub struct DeletePolicy {
    /// Rules weaker than this are removed.
    pub below: f64,
    /// A rule subsumed by another with the same action and parameters whose
    /// strength is within this distance is removed.
    pub subsumed_within: f64,
    /// At most this many rules remain.
    pub max_rules: usize,
}

/// Deletes rules by `policy`; `fired` holds how often each rule fired in the
/// evaluation that drove this round (rules past its end are new and count as
/// firing). Over the cap, rules that did not fire go first, weakest first;
/// then the weakest. Returns how many were deleted. Never empties a
/// rulebase: the strongest rule survives the strength threshold, and a
/// subsumed rule goes only while its subsumer stays.
pub fn delete_rules(rb: &mut Rulebase, fired: &[u64], policy: DeletePolicy) -> usize {
    let before = rb.rules.len();
    let strongest = rb
        .rules
        .iter()
        .enumerate()
        .max_by(|(i, a), (j, b)| a.strength.total_cmp(&b.strength).then(j.cmp(i)))
        .map(|(i, _)| i);
    let mut keep: Vec<bool> = rb
        .rules
        .iter()
        .enumerate()
        .map(|(i, r)| r.strength >= policy.below || Some(i) == strongest)
        .collect();

    // Subsumption: the more specific of two same-action rules of similar
    // strength adds nothing; on a tie of conditions the later one goes.
    for b in 0..rb.rules.len() {
        if !keep[b] {
            continue;
        }
        let rb_b = &rb.rules[b];
        let redundant = rb.rules.iter().enumerate().any(|(a, ra)| {
            if a == b || !keep[a] || !subsumes(&ra.checked.condition, &rb_b.checked.condition) {
                return false;
            }
            // Shadowed (see `shadows`): b never fires.
            let shadowed = ra.strength > rb_b.strength;
            let same_action = ra.checked.action == rb_b.checked.action
                && ra.checked.params == rb_b.checked.params;
            let similar = (ra.strength - rb_b.strength).abs() <= policy.subsumed_within;
            let tie_goes_to_later =
                !subsumes(&rb_b.checked.condition, &ra.checked.condition) || a < b;
            shadowed || (same_action && similar && tie_goes_to_later)
        });
        if redundant {
            keep[b] = false;
        }
    }

    let mut fired: Vec<bool> = (0..rb.rules.len())
        .map(|i| fired.get(i).is_none_or(|&f| f > 0))
        .collect();
    retain_marked(&mut fired, &keep);
    retain_marked(&mut rb.rules, &keep);

    if rb.rules.len() > policy.max_rules {
        // Firing rules first, then by strength; among equals the older
        // (earlier) rule stays.
        let mut order: Vec<usize> = (0..rb.rules.len()).collect();
        order.sort_by(|&x, &y| {
            fired[y]
                .cmp(&fired[x])
                .then(rb.rules[y].strength.total_cmp(&rb.rules[x].strength))
                .then(x.cmp(&y))
        });
        let mut keep = vec![false; rb.rules.len()];
        for &x in &order[..policy.max_rules] {
            keep[x] = true;
        }
        retain_marked(&mut rb.rules, &keep);
    }
    before - rb.rules.len()
}

/// Whether `a` shadows `b`: it is stronger and holds wherever `b` does, so
/// `b` never fires (the checker's W404).
fn shadows(a: &LearnedRule, b: &LearnedRule) -> bool {
    a.strength > b.strength && subsumes(&a.checked.condition, &b.checked.condition)
}

/// `rb` without the rules that can never fire because another rule shadows
/// them, and their names. RL can leave such rules behind (a strength that
/// rose after the round's deletion); dropping them changes no decision:
/// they never fire, so they never take part in a tie either, and the other
/// rules keep their order.
pub fn drop_shadowed(rb: &Rulebase) -> (Rulebase, Vec<String>) {
    let mut out = rb.clone();
    let shadowed: Vec<bool> = rb
        .rules
        .iter()
        .map(|b| rb.rules.iter().any(|a| shadows(a, b)))
        .collect();
    let names = rb
        .rules
        .iter()
        .zip(&shadowed)
        .filter(|(_, s)| **s)
        .map(|(r, _)| r.name().to_string())
        .collect();
    let keep: Vec<bool> = shadowed.iter().map(|s| !s).collect();
    retain_marked(&mut out.rules, &keep);
    (out, names)
}

/// Keeps the elements whose flag is set.
fn retain_marked<T>(v: &mut Vec<T>, keep: &[bool]) {
    let mut flags = keep.iter();
    v.retain(|_| *flags.next().expect("one flag per element"));
}
