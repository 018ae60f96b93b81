//! How the rules of two rulebases over one vocabulary correspond: which are
//! alike (the same condition and action, perhaps renamed or of another
//! strength), which changed under one name, which were removed or added.
//! `srmc diff` prints it.

use std::cmp::Ordering;
use std::collections::HashMap;

use crate::cond::CheckedRule;

/// The correspondence of an old and a new list of rules, by index.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RuleDiff {
    /// (old, new) rules alike: the same condition and action, in new order.
    pub alike: Vec<(usize, usize)>,
    /// (old, new) rules of one name whose condition or action differ, in
    /// new order.
    pub changed: Vec<(usize, usize)>,
    /// Old rules with no counterpart, in old order.
    pub removed: Vec<usize>,
    /// New rules with no counterpart, in new order.
    pub added: Vec<usize>,
}

impl RuleDiff {
    /// Pairs `new`'s rules with `old`'s: first by name (alike, or else
    /// changed), then the rest by logic (renamed: alike rules of other
    /// names); what is left was removed or added. Rules are alike as
    /// [`CheckedRule::alike`] proves it, so two conditions that hold in the
    /// same states but cannot be proved to count as a change.
    pub fn of(old: &[CheckedRule], new: &[CheckedRule]) -> RuleDiff {
        let mut p = Pairing::new(old.len(), new.len());
        let mut changed: Vec<Option<usize>> = vec![None; new.len()];
        let by_name: HashMap<&str, usize> = old
            .iter()
            .enumerate()
            .rev()
            .map(|(i, r)| (r.name.as_str(), i))
            .collect();
        for (j, b) in new.iter().enumerate() {
            if let Some(&i) = by_name.get(b.name.as_str())
                && !p.taken[i]
            {
                p.taken[i] = true;
                if old[i].alike(b) {
                    p.old_of[j] = Some(i);
                } else {
                    changed[j] = Some(i);
                }
            }
        }
        p.pair_alike(old, new, &changed);
        let mut diff = RuleDiff::default();
        for (j, (&alike, &changed)) in p.old_of.iter().zip(&changed).enumerate() {
            match (alike, changed) {
                (Some(i), _) => diff.alike.push((i, j)),
                (None, Some(i)) => diff.changed.push((i, j)),
                (None, None) => diff.added.push(j),
            }
        }
        diff.removed = (0..old.len()).filter(|&i| !p.taken[i]).collect();
        diff
    }

    /// The alike pairs whose strengths differ.
    pub fn restrengthened<'d>(
        &'d self,
        old: &'d [CheckedRule],
        new: &'d [CheckedRule],
    ) -> impl Iterator<Item = (usize, usize)> + 'd {
        self.alike
            .iter()
            .copied()
            .filter(|&(i, j)| old[i].strength.total_cmp(&new[j].strength) != Ordering::Equal)
    }
}

/// Whether two rulebases choose among the same actions in every state:
/// each rule has an alike counterpart, whatever its name, and the strengths
/// of those pairs are in the same order with the same ties (the engine fires
/// the strongest active rule and draws among equals, so only the order
/// matters). A sufficient test: rules alike but not provably so make it
/// `false`.
pub fn decide_alike(old: &[CheckedRule], new: &[CheckedRule]) -> bool {
    if old.len() != new.len() {
        return false;
    }
    let mut p = Pairing::new(old.len(), new.len());
    p.pair_alike(old, new, &vec![None; new.len()]);
    let pairs: Option<Vec<(usize, usize)>> = p
        .old_of
        .iter()
        .enumerate()
        .map(|(j, i)| i.map(|i| (i, j)))
        .collect();
    let Some(pairs) = pairs else {
        return false;
    };
    let order =
        |rules: &[CheckedRule], x: usize, y: usize| rules[x].strength.total_cmp(&rules[y].strength);
    pairs.iter().enumerate().all(|(k, &(i, j))| {
        pairs[k + 1..]
            .iter()
            .all(|&(i2, j2)| order(old, i, i2) == order(new, j, j2))
    })
}

/// New rules paired with old ones, as far as it has gone.
struct Pairing {
    /// Per new rule, its alike old counterpart.
    old_of: Vec<Option<usize>>,
    /// Per old rule, whether it is paired (or changed into a new one).
    taken: Vec<bool>,
}

impl Pairing {
    fn new(old: usize, new: usize) -> Pairing {
        Pairing {
            old_of: vec![None; new],
            taken: vec![false; old],
        }
    }

    /// Pairs the new rules still free (and not in `changed`) with free old
    /// rules alike to them, strongest first on both sides: of rules alike
    /// among themselves, the k-th strongest new one gets the k-th strongest
    /// old one, so that a map of the strengths keeping their order is seen
    /// as one.
    fn pair_alike(&mut self, old: &[CheckedRule], new: &[CheckedRule], changed: &[Option<usize>]) {
        let mut by_call: HashMap<(usize, Vec<u64>), Vec<usize>> = HashMap::new();
        for i in strongest_first(old) {
            if !self.taken[i] {
                by_call.entry(old[i].call_key()).or_default().push(i);
            }
        }
        for j in strongest_first(new) {
            if self.old_of[j].is_some() || changed[j].is_some() {
                continue;
            }
            let b = &new[j];
            let candidates = by_call.get(&b.call_key()).map_or(&[][..], Vec::as_slice);
            if let Some(&i) = candidates
                .iter()
                .find(|&&i| !self.taken[i] && old[i].alike(b))
            {
                self.old_of[j] = Some(i);
                self.taken[i] = true;
            }
        }
    }
}

/// The indices of `rules`, strongest first (ties in order).
fn strongest_first(rules: &[CheckedRule]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..rules.len()).collect();
    order.sort_by(|&x, &y| rules[y].strength.total_cmp(&rules[x].strength));
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::check_source;

    fn rules(src: &str) -> Vec<CheckedRule> {
        let (_, checked) = check_source(src, &|p| Err(format!("no file {p}")));
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        checked.rules
    }

    const OLD: &str = "
RULE Keep (strength = 0.9) IF Target_in_gripper = true THEN Action = ConsumeTarget
RULE Renamed (strength = 0.5) IF EXIST (Identity = Target AND Range < 1) THEN Action = ApproachTarget (Speed = 0.4)
RULE Narrowed (strength = 0.4) IF EXIST (Identity = Robot AND Range < 0.9) THEN Action = AvoidObstacle (Speed = 0.1, Turn_rate = 30)
RULE Gone (strength = 0.1) IF Target_in_gripper = false THEN Action = MoveStraight (Speed = 0.3)
";

    const NEW: &str = "
RULE Fresh (strength = 0.2) IF Target_in_gripper = false THEN Action = TurnLeft (Speed = 0.1, Turn_rate = 10)
RULE Narrowed (strength = 0.4) IF EXIST (Identity = Robot) THEN Action = AvoidObstacle (Speed = 0.1, Turn_rate = 30)
RULE Other_name (strength = 0.6) IF EXIST (Range < 1 AND Identity = Target) THEN Action = ApproachTarget (Speed = 0.4)
RULE Keep (strength = 0.95) IF Target_in_gripper = true THEN Action = ConsumeTarget
";

    #[test]
    fn rules_pair_by_name_then_by_logic() {
        let (old, new) = (rules(OLD), rules(NEW));
        let d = RuleDiff::of(&old, &new);
        assert_eq!(d.alike, [(1, 2), (0, 3)], "the test order does not matter");
        assert_eq!(d.changed, [(2, 1)]);
        assert_eq!(d.removed, [3]);
        assert_eq!(d.added, [0]);
        assert_eq!(
            d.restrengthened(&old, &new).collect::<Vec<_>>(),
            [(1, 2), (0, 3)]
        );
        assert!(!decide_alike(&old, &new));
    }

    #[test]
    fn an_alike_rule_of_the_same_name_wins_over_a_rename() {
        let old = rules(
            "RULE A (strength = 0.5) IF Target_in_gripper = true THEN Action = ConsumeTarget
             RULE B (strength = 0.5) IF Target_in_gripper = true THEN Action = ConsumeTarget",
        );
        let new = rules(
            "RULE B (strength = 0.5) IF Target_in_gripper = true THEN Action = ConsumeTarget",
        );
        let d = RuleDiff::of(&old, &new);
        assert_eq!(d.alike, [(1, 0)]);
        assert_eq!(d.removed, [0]);
    }

    #[test]
    fn a_name_pairs_before_logic_but_the_verdict_is_blind_to_names() {
        let old = rules(
            "RULE A (strength = 0.5) IF Target_in_gripper = true THEN Action = ConsumeTarget
             RULE B (strength = 0.4) IF EXIST (Identity = Target) THEN Action = ApproachTarget (Speed = 0.4)",
        );
        // `B` pruned down to what `A` was: `B` changed, `A` removed.
        let pruned = rules(
            "RULE B (strength = 0.4) IF Target_in_gripper = true THEN Action = ConsumeTarget",
        );
        let d = RuleDiff::of(&old, &pruned);
        assert_eq!(
            (d.alike.len(), &d.changed[..], &d.removed[..]),
            (0, &[(1, 0)][..], &[0][..])
        );
        // Names swapped: both changed under their names, yet they decide alike.
        let swapped = rules(
            "RULE B (strength = 0.5) IF Target_in_gripper = true THEN Action = ConsumeTarget
             RULE A (strength = 0.4) IF EXIST (Identity = Target) THEN Action = ApproachTarget (Speed = 0.4)",
        );
        assert_eq!(RuleDiff::of(&old, &swapped).changed, [(1, 0), (0, 1)]);
        assert!(decide_alike(&old, &swapped));
    }

    #[test]
    fn a_test_written_another_way_is_alike() {
        let old = rules(
            "RULE A (strength = 0.5) IF EXIST (Bearing = [-20, 20] AND Identity = Robot) THEN Action = MoveStraight (Speed = 0.1)",
        );
        let new = rules(
            "RULE A (strength = 0.5) IF EXIST (Identity = Robot AND Bearing >= -20 AND Bearing <= 20) THEN Action = MoveStraight (Speed = 0.1)",
        );
        assert_eq!(RuleDiff::of(&old, &new).alike, [(0, 0)]);
        let wider = rules(
            "RULE A (strength = 0.5) IF EXIST (Identity = Robot AND Bearing >= -20) THEN Action = MoveStraight (Speed = 0.1)",
        );
        assert_eq!(RuleDiff::of(&old, &wider).changed, [(0, 0)]);
    }

    #[test]
    fn only_the_order_of_strengths_decides() {
        let old = rules(
            "RULE A (strength = 0.5) IF Target_in_gripper = true THEN Action = ConsumeTarget
             RULE B (strength = 0.3) IF EXIST (Identity = Target) THEN Action = ApproachTarget (Speed = 0.4)
             RULE C (strength = 0.3) IF EXIST (Identity = Robot) THEN Action = MoveStraight (Speed = 0.2)",
        );
        let same_order = rules(
            "RULE C2 (strength = 0.25) IF EXIST (Identity = Robot) THEN Action = MoveStraight (Speed = 0.2)
             RULE A (strength = 0.9) IF Target_in_gripper = true THEN Action = ConsumeTarget
             RULE B (strength = 0.25) IF EXIST (Identity = Target) THEN Action = ApproachTarget (Speed = 0.4)",
        );
        assert!(decide_alike(&old, &same_order));
        let with = |name: &str, strength: f64| -> Vec<CheckedRule> {
            let mut rules = same_order.clone();
            rules
                .iter_mut()
                .filter(|r| r.name == name)
                .for_each(|r| r.strength = strength);
            rules
        };
        assert!(!decide_alike(&old, &with("B", 0.26)), "a tie broken");
        assert!(!decide_alike(&old, &with("A", 0.1)), "an order swapped");
    }

    #[test]
    fn a_rulebase_decides_like_itself() {
        let old = rules(OLD);
        let d = RuleDiff::of(&old, &old);
        assert_eq!(d.alike, [(0, 0), (1, 1), (2, 2), (3, 3)]);
        assert!(decide_alike(&old, &old));
        assert_eq!(d.restrengthened(&old, &old).count(), 0);
    }
}
