//! Covering: a new rule whose condition a given state satisfies, for the
//! states of the experience pool that no rule matched.

use rand::Rng;
use srm_compiler::ast;
use srm_compiler::cond::{Condition, Conj};
use srm_compiler::vocab::Vocabulary;

use super::draft::{Draft, group};
use super::random::{conj_admitting, needs_group, random_conj, random_params, test_count};
use super::values::testable;
use super::{StateSample, tracks};

/// How often a cover without a `NEEDS` gets a group from one of the tracks.
const TRACK_GROUP_RATE: f64 = 0.6;
/// How often a cover gets a `NOT EXIST` group that no track of the state passes.
const NOT_EXIST_RATE: f64 = 0.15;
/// How many random bodies are tried for such a group.
const NOT_EXIST_TRIES: usize = 4;

/// A rule whose condition `state` satisfies (the paper's covering of states
/// no rule matched), with a random action that makes sense there: one whose
/// `NEEDS`, if any, some track of the state meets, steering to that track.
///
/// The condition has up to three own tests that the state's sensor values
/// pass and/or an `EXIST` group drawn from one of its tracks (its identity,
/// range, bearing, ...), sometimes a `NOT EXIST` group that none of its
/// tracks passes. Panics if the vocabulary declares no action.
pub fn cover<R: Rng + ?Sized>(
    vocab: &Vocabulary,
    state: &StateSample,
    name: &str,
    strength: f64,
    rng: &mut R,
) -> ast::Rule {
    assert!(
        !vocab.actions.is_empty(),
        "a vocabulary with no action has no rules"
    );
    let rows: Vec<&[f64]> = tracks(vocab, state).collect();
    let meets = |a: usize| {
        vocab.actions[a]
            .needs
            .as_ref()
            .is_none_or(|n| rows.iter().any(|t| n.matches(t)))
    };
    let feasible: Vec<usize> = (0..vocab.actions.len()).filter(|&a| meets(a)).collect();
    let action = if feasible.is_empty() {
        rng.random_range(0..vocab.actions.len())
    } else {
        feasible[rng.random_range(0..feasible.len())]
    };
    let def = &vocab.actions[action];

    let mut condition = Condition::default();
    if let Some(needs) = &def.needs {
        let fits: Vec<&[f64]> = rows.iter().copied().filter(|t| needs.matches(t)).collect();
        let source = (!fits.is_empty()).then(|| fits[rng.random_range(0..fits.len())]);
        condition
            .groups
            .push(needs_group(vocab, needs, source, rng));
    } else if !rows.is_empty() && rng.random_bool(TRACK_GROUP_RATE) {
        let track = rows[rng.random_range(0..rows.len())];
        let conj = conj_admitting(&vocab.tracks, track, &Conj::default(), test_count(rng), rng);
        if !conj.tests.is_empty() {
            condition.groups.push(group(false, conj));
        }
    }
    let own = if condition.groups.is_empty() {
        test_count(rng)
    } else {
        rng.random_range(0..3)
    };
    condition.own = conj_admitting(&vocab.sensors, state.sensors, &Conj::default(), own, rng);

    let empty = condition.own.tests.is_empty() && condition.groups.is_empty();
    if (empty || rng.random_bool(NOT_EXIST_RATE)) && vocab.tracks.iter().any(|f| testable(&f.ty)) {
        let absent = (0..NOT_EXIST_TRIES)
            .map(|_| random_conj(&vocab.tracks, &Conj::default(), rng.random_range(1..3), rng))
            .find(|c| !c.tests.is_empty() && !rows.iter().any(|t| c.matches(t)));
        if let Some(conj) = absent {
            condition.groups.push(group(true, conj));
        }
    }
    let params = random_params(def, rng);
    Draft {
        condition,
        action,
        params,
    }
    .rule(vocab, name, strength)
}
