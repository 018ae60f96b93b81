//! A tree-walking evaluator of rules, straight from the syntax tree: each
//! predicate's feature is looked up by name in the vocabulary and compared
//! as written. It knows nothing of the normal form or the decision table,
//! so the engine is tested (and benchmarked) against it. Not for robots.
//!
//! It follows the engine's rules for what fires: the highest strength, ties
//! drawn with one `random_range(0..ties)` call only when there is a tie, in
//! rule order; the witness is the first track satisfying the witness group.
//! The witness group is the first `EXIST` group that ensures the action's
//! `NEEDS` (checked here by evaluating the group's predicates on every
//! value that matters, not by the checker's subset test), else the first
//! `EXIST` group.
//!
//! A number beyond its declared range is judged as the nearest bound
//! ([`FeatureType::as_declared`]), as the engine's table does. Both agree on
//! percepts whose bools are 0 or 1, enums value indices and ints integers,
//! with no NaN: the checker's normal form drops a test that every declared
//! value passes, which would hold for those too.

use rand::Rng;
use srm_runtime::Percept;

use crate::ast::{Conjunct, Op, Predicate, Rule, Value};
use crate::cond::Conj;
use crate::vocab::{Feature, FeatureType, Vocabulary};

/// What the rules make of one percept.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Outcome {
    /// The active set A(s), ascending rule indices.
    pub active: Vec<usize>,
    /// The rule that fires.
    pub fired: Option<usize>,
    /// The fired rule's witness track.
    pub witness: Option<usize>,
}

/// Evaluates `rules` (type-correct against `vocab`) on `percept`.
pub fn evaluate<R: Rng + ?Sized>(
    rules: &[Rule],
    vocab: &Vocabulary,
    percept: &Percept,
    rng: &mut R,
) -> Outcome {
    let active: Vec<usize> = (0..rules.len())
        .filter(|&r| holds(&rules[r], vocab, percept))
        .collect();
    let best = active
        .iter()
        .map(|&r| rules[r].strength.value)
        .fold(f64::NEG_INFINITY, f64::max);
    let tied: Vec<usize> = active
        .iter()
        .copied()
        .filter(|&r| rules[r].strength.value == best)
        .collect();
    let fired = match tied.len() {
        0 => None,
        1 => Some(tied[0]),
        n => Some(tied[rng.random_range(0..n)]),
    };
    let witness = fired.and_then(|r| witness(&rules[r], vocab, percept));
    Outcome {
        active,
        fired,
        witness,
    }
}

/// Whether `rule`'s condition holds in `percept`.
pub fn holds(rule: &Rule, vocab: &Vocabulary, percept: &Percept) -> bool {
    rule.condition.iter().all(|c| match c {
        Conjunct::Pred(p) => {
            let f = vocab.sensor(&p.feature.name).expect("a sensor");
            let ty = &vocab.sensors[f].ty;
            pred_holds(p, ty, ty.as_declared(percept.sensors[f]))
        }
        Conjunct::Exist(e) => {
            let found =
                (0..percept.n_tracks()).any(|t| body_holds(&e.body, vocab, percept.track(t)));
            found != e.negated
        }
    })
}

/// The first track satisfying `rule`'s witness group, if it has one.
pub fn witness(rule: &Rule, vocab: &Vocabulary, percept: &Percept) -> Option<usize> {
    let needs = vocab.actions[vocab.action(&rule.action.name.name)?]
        .needs
        .as_ref();
    let exists = || {
        rule.condition.iter().filter_map(|c| match c {
            Conjunct::Exist(e) if !e.negated => Some(&e.body),
            _ => None,
        })
    };
    let group = match needs {
        Some(needs) => exists().find(|body| ensures(body, vocab, needs))?,
        None => exists().next()?,
    };
    (0..percept.n_tracks()).find(|&t| body_holds(group, vocab, percept.track(t)))
}

fn body_holds(body: &[Conjunct], vocab: &Vocabulary, track: &[f64]) -> bool {
    body.iter().all(|c| match c {
        Conjunct::Pred(p) => {
            let a = vocab.track(&p.feature.name).expect("a track attribute");
            let ty = &vocab.tracks[a].ty;
            pred_holds(p, ty, ty.as_declared(track[a]))
        }
        Conjunct::Exist(_) => unreachable!("type-correct rules do not nest EXIST"),
    })
}

/// `v op value`, for the value as written.
fn pred_holds(p: &Predicate, ty: &FeatureType, v: f64) -> bool {
    let index = |name: &str| ty.value_index(name).expect("a value of the type") as f64;
    match (&p.value, p.op) {
        (Value::Number(n), Op::Eq) => v == n.value,
        (Value::Number(n), Op::Lt) => v < n.value,
        (Value::Number(n), Op::Le) => v <= n.value,
        (Value::Number(n), Op::Gt) => v > n.value,
        (Value::Number(n), Op::Ge) => v >= n.value,
        (Value::Interval { lo, hi, .. }, _) => lo.value <= v && v <= hi.value,
        (Value::Ident(id), _) => v == index(&id.name),
        (Value::Set { items, .. }, _) => items.iter().any(|id| v == index(&id.name)),
    }
}

/// Whether every track meeting `body` meets `needs`, over the declared
/// values: true when `body` admits no track at all, else when, for each
/// feature `needs` tests, every value `body`'s predicates on it admit is
/// admitted by `needs`. Checked on [`samples`], which cover every value
/// that can make a difference.
fn ensures(body: &[Conjunct], vocab: &Vocabulary, needs: &Conj) -> bool {
    let preds: Vec<&Predicate> = body
        .iter()
        .filter_map(|c| {
            if let Conjunct::Pred(p) = c {
                Some(p)
            } else {
                None
            }
        })
        .collect();
    let on = |a: usize| -> Vec<&Predicate> {
        preds
            .iter()
            .copied()
            .filter(|p| vocab.track(&p.feature.name) == Some(a))
            .collect()
    };
    let admitted = |a: usize, extra: &[f64]| -> Vec<f64> {
        let mine = on(a);
        let f = &vocab.tracks[a];
        samples(f, &mine, extra)
            .into_iter()
            .filter(|&v| mine.iter().all(|p| pred_holds(p, &f.ty, v)))
            .collect()
    };
    let empty = (0..vocab.tracks.len()).any(|a| !on(a).is_empty() && admitted(a, &[]).is_empty());
    empty
        || needs.tests.iter().all(|t| {
            let ends = match t.set {
                crate::cond::ValueSet::Range(i) => vec![i.lo, i.hi],
                crate::cond::ValueSet::Members(_) => vec![],
            };
            admitted(t.feature, &ends)
                .iter()
                .all(|&v| t.set.contains(v))
        })
}

/// Declared values of `f` that stand for all others with respect to the
/// predicates and the `extra` end points: every value index of a bool or
/// enum; for a number, the range ends and every literal (and, for an int,
/// its neighbours; for a real, the midpoints between them), inside the
/// range.
fn samples(f: &Feature, preds: &[&Predicate], extra: &[f64]) -> Vec<f64> {
    let Some((lo, hi)) = f.ty.range() else {
        return (0..f.ty.cardinality().unwrap_or(0))
            .map(|i| i as f64)
            .collect();
    };
    let mut points = vec![lo, hi];
    for p in preds {
        match &p.value {
            Value::Number(n) => points.push(n.value),
            Value::Interval { lo, hi, .. } => points.extend([lo.value, hi.value]),
            Value::Ident(_) | Value::Set { .. } => {}
        }
    }
    points.extend(extra.iter().copied().filter(|v| v.is_finite()));
    if matches!(f.ty, FeatureType::Int { .. }) {
        points = points
            .iter()
            .flat_map(|&v| [v.floor() - 1.0, v.floor(), v.ceil(), v.ceil() + 1.0])
            .collect();
    }
    points.retain(|&v| lo <= v && v <= hi);
    points.sort_by(f64::total_cmp);
    points.dedup();
    if matches!(f.ty, FeatureType::Real { .. }) {
        let mids: Vec<f64> = points
            .windows(2)
            .map(|w| w[0] + (w[1] - w[0]) / 2.0)
            .collect();
        points.extend(mids);
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ast::Item;
    use crate::check::standard_vocabulary;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn rules(src: &str) -> Vec<Rule> {
        let (file, diags) = crate::parse(src);
        assert!(diags.is_empty(), "{diags:?}");
        file.items
            .into_iter()
            .filter_map(|i| if let Item::Rule(r) = i { Some(r) } else { None })
            .collect()
    }

    fn percept(sensors: [f64; 3], tracks: &[[f64; 4]]) -> Percept {
        let mut p = Percept::new(3, 4, tracks.len());
        p.sensors.copy_from_slice(&sensors);
        tracks.iter().for_each(|t| p.push_track(t));
        p
    }

    #[test]
    fn the_paper_rule_reads_as_written() {
        let vocab = standard_vocabulary();
        let rs = rules(include_str!("../../examples/paper_rule.srm"));
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let out = evaluate(
            &rs,
            &vocab,
            &percept(
                [0.0, 0.0, 2.0],
                &[[3.0, 0.0, 0.0, 0.0], [2.0, 15.0, 0.0, 0.0]],
            ),
            &mut rng,
        );
        assert_eq!(
            out,
            Outcome {
                active: vec![0],
                fired: Some(0),
                witness: Some(1)
            }
        );
        let out = evaluate(
            &rs,
            &vocab,
            &percept([0.0, 0.0, 2.0], &[[2.5, 0.0, 0.0, 0.0]]),
            &mut rng,
        );
        assert_eq!(
            out,
            Outcome {
                active: vec![],
                fired: None,
                witness: None
            }
        );
    }

    #[test]
    fn the_witness_group_is_the_first_to_ensure_needs() {
        let vocab = standard_vocabulary();
        let rs = rules(
            "RULE A (strength = 0.5) IF EXIST (Range < 1) AND EXIST (Identity = {Target, Robot} AND Identity = Target) \
             THEN Action = ApproachTarget (Speed = 0.5)\n\
             RULE B (strength = 0.4) IF EXIST (Range < 1) AND EXIST (Range < 3) THEN Action = MoveStraight (Speed = 0.5)",
        );
        let view = percept([0.0; 3], &[[0.5, 0.0, 0.0, 0.0], [2.0, 0.0, 0.0, 1.0]]);
        assert_eq!(witness(&rs[0], &vocab, &view), Some(1));
        assert_eq!(witness(&rs[1], &vocab, &view), Some(0));
    }
}
