//! `RuleDiff` on random type-correct rulebases and edits of them (shuffled,
//! renamed, names passed round, rules dropped and added, strengths mapped):
//! every rule lands in exactly one class, the classes count the edits made,
//! an edit keeping every rule and the strengths' order decides alike, and
//! when `decide_alike` says two rulebases decide alike the engine offers the same
//! choices (actions, parameters and witness tracks of the strongest active
//! rules) in random percepts.

#[path = "../benches/support/rulegen.rs"]
mod rulegen;

use std::collections::BTreeSet;

use proptest::prelude::*;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use srm_compiler::ast::Rule;
use srm_compiler::check::{check_rule, standard_vocabulary};
use srm_compiler::cond::CheckedRule;
use srm_compiler::diff::{RuleDiff, decide_alike};
use srm_compiler::lower::lower;
use srm_compiler::vocab::Vocabulary;
use srm_runtime::{Percept, Program, Scratch, match_rules, witness};

/// What an edit of a rulebase did.
#[derive(Debug, Default)]
struct Edit {
    dropped: usize,
    added: usize,
    /// The strengths went through a map that keeps their order and ties.
    order_kept: bool,
    /// The names were passed round among the rules.
    names_rotated: bool,
}

fn checked(rules: &[Rule], vocab: &Vocabulary) -> Vec<CheckedRule> {
    rules
        .iter()
        .map(|r| check_rule(r, vocab).unwrap())
        .collect()
}

/// `old` shuffled, some rules renamed, some dropped, some random ones
/// added, and the strengths mapped keeping their order (or one changed).
fn edit(rng: &mut ChaCha8Rng, vocab: &Vocabulary, old: &[Rule]) -> (Vec<Rule>, Edit) {
    let mut new: Vec<Rule> = old.to_vec();
    new.shuffle(rng);
    let mut e = Edit {
        order_kept: true,
        ..Edit::default()
    };
    if rng.random_bool(0.5) {
        e.dropped = rng.random_range(0..=new.len() / 3);
        new.truncate(new.len() - e.dropped);
    }
    for r in &mut new {
        if rng.random_bool(0.3) {
            r.name.name.push_str("_renamed");
        }
        r.strength.value = 0.25 + r.strength.value / 2.0;
    }
    if new.len() > 1 && rng.random_bool(0.2) {
        let first = new[0].name.clone();
        for k in 1..new.len() {
            new[k - 1].name = new[k].name.clone();
        }
        new.last_mut().unwrap().name = first;
        e.names_rotated = true;
    }
    if rng.random_bool(0.5) {
        e.added = rng.random_range(1..=4);
        for k in 0..e.added {
            new.push(rulegen::rule(rng, vocab, format!("Added_{k}")));
        }
    }
    if !new.is_empty() && rng.random_bool(0.3) {
        let k = rng.random_range(0..new.len());
        new[k].strength.value = rng.random_range(0.0..1.0);
        e.order_kept = false;
    }
    (new, e)
}

/// The actions, parameters and witnesses of the strongest active rules.
fn choices(
    program: &Program,
    strengths: &[f64],
    percept: &Percept,
    scratch: &mut Scratch,
) -> BTreeSet<(usize, Vec<u64>, Option<usize>)> {
    match_rules(program, percept, scratch);
    let active: Vec<usize> = scratch.active_rules().collect();
    let top = active
        .iter()
        .map(|&r| strengths[r])
        .fold(f64::NEG_INFINITY, f64::max);
    active
        .into_iter()
        .filter(|&r| strengths[r] == top)
        .map(|r| {
            let params = program.params(r).iter().map(|v| v.to_bits()).collect();
            (program.action(r), params, witness(program, r, percept))
        })
        .collect()
}

fn sorted(mut xs: Vec<usize>) -> Vec<usize> {
    xs.sort_unstable();
    xs
}

/// Checks one random rulebase and edit; returns whether they decide alike.
fn run(seed: u64, n_rules: usize) -> Result<bool, TestCaseError> {
    let vocab = standard_vocabulary();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let old_rules = rulegen::rules(&mut rng, &vocab, n_rules);
    let (new_rules, e) = edit(&mut rng, &vocab, &old_rules);
    let (old, new) = (checked(&old_rules, &vocab), checked(&new_rules, &vocab));
    let d = RuleDiff::of(&old, &new);

    let olds = d.alike.iter().chain(&d.changed).map(|p| p.0);
    let news = d.alike.iter().chain(&d.changed).map(|p| p.1);
    prop_assert_eq!(
        sorted(olds.chain(d.removed.iter().copied()).collect()),
        (0..old.len()).collect::<Vec<_>>()
    );
    prop_assert_eq!(
        sorted(news.chain(d.added.iter().copied()).collect()),
        (0..new.len()).collect::<Vec<_>>()
    );
    if !e.names_rotated {
        prop_assert!(d.changed.is_empty(), "no rule was changed under its name");
        // An added random rule may be alike to a dropped one; never to more.
        prop_assert!(d.alike.len() >= old.len() - e.dropped);
        prop_assert!(d.alike.len() <= old.len() - e.dropped + e.added);
        prop_assert_eq!(d.removed.len() + d.alike.len(), old.len());
    }
    if e.dropped == 0 && e.added == 0 && e.order_kept {
        prop_assert!(decide_alike(&old, &new), "{:?}", d);
    }

    let alike = decide_alike(&old, &new);
    if alike {
        let (p, q) = (lower(&old, &vocab), lower(&new, &vocab));
        let (mut sp, mut sq) = (Scratch::new(&p), Scratch::new(&q));
        for _ in 0..40 {
            let n_tracks = rng.random_range(0..=12);
            let view = rulegen::robot_percept(&mut rng, &vocab, n_tracks);
            prop_assert_eq!(
                choices(&p, p.strengths(), &view, &mut sp),
                choices(&q, q.strengths(), &view, &mut sq),
                "percept {:?}",
                view
            );
        }
    }
    Ok(alike)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn the_diff_accounts_for_every_rule_and_decides_soundly(seed in any::<u64>(), n_rules in 0usize..40) {
        run(seed, n_rules)?;
    }
}

#[test]
fn fixed_seeds_give_both_verdicts() {
    let alike = (0..64).filter(|&seed| run(seed, 20).unwrap()).count();
    assert!((8..48).contains(&alike), "{alike} of 64 edits decide alike");
}
