//! Random rules, and the random pieces the other operators build from:
//! conjunctions, groups drawn from a track, the group an action `NEEDS`, and
//! parameter values.

use rand::Rng;
use srm_compiler::ast;
use srm_compiler::cond::{Condition, Conj, Group, Test};
use srm_compiler::vocab::{ActionDef, Feature, Vocabulary};

use super::draft::{Draft, MAX_TESTS, group};
use super::values::{random_param, random_set, set_admitting, testable};

/// A random rule: a random action with random parameters, one to three own
/// tests and/or an `EXIST` group (the one its action `NEEDS`, if any).
///
/// Panics if the vocabulary declares no action.
pub fn random_rule<R: Rng + ?Sized>(
    vocab: &Vocabulary,
    name: &str,
    strength: f64,
    rng: &mut R,
) -> ast::Rule {
    assert!(
        !vocab.actions.is_empty(),
        "a vocabulary with no action has no rules"
    );
    let action = rng.random_range(0..vocab.actions.len());
    let def = &vocab.actions[action];
    let mut condition = Condition::default();
    if let Some(needs) = &def.needs {
        condition.groups.push(needs_group(vocab, needs, None, rng));
    } else if vocab.tracks.iter().any(|f| testable(&f.ty)) && rng.random_bool(0.6) {
        let negated = rng.random_bool(0.15);
        let conj = random_conj(&vocab.tracks, &Conj::default(), test_count(rng), rng);
        condition.groups.push(group(negated, conj));
    }
    let own = if condition.groups.is_empty() {
        test_count(rng)
    } else {
        rng.random_range(0..MAX_TESTS)
    };
    condition.own = random_conj(&vocab.sensors, &Conj::default(), own, rng);
    let params = random_params(def, rng);
    Draft {
        condition,
        action,
        params,
    }
    .rule(vocab, name, strength)
}

/// How many tests a new conjunction gets: 1 or 2, sometimes 3.
pub(crate) fn test_count<R: Rng + ?Sized>(rng: &mut R) -> usize {
    [1, 1, 2, 2, 3][rng.random_range(0..5)]
}

/// Up to `n` random tests of distinct testable features not tested in
/// `besides`, added to a copy of `besides`.
pub(crate) fn random_conj<R: Rng + ?Sized>(
    features: &[Feature],
    besides: &Conj,
    n: usize,
    rng: &mut R,
) -> Conj {
    let mut conj = besides.clone();
    for f in pick_features(features, besides, n, rng) {
        if let Some(set) = random_set(&features[f].ty, rng) {
            conj.add(Test {
                feature: f,
                set,
                span: 0..0,
            });
        }
    }
    conj
}

/// Up to `n` tests that `values` (one per feature) pass, of distinct
/// testable features not tested in `besides`, added to a copy of `besides`.
pub(crate) fn conj_admitting<R: Rng + ?Sized>(
    features: &[Feature],
    values: &[f64],
    besides: &Conj,
    n: usize,
    rng: &mut R,
) -> Conj {
    let mut conj = besides.clone();
    for f in pick_features(features, besides, n, rng) {
        if let Some(set) = set_admitting(&features[f].ty, values[f], rng) {
            conj.add(Test {
                feature: f,
                set,
                span: 0..0,
            });
        }
    }
    conj
}

/// Up to `n` distinct testable features not tested in `besides`, at random;
/// a bool or enum (such as a track's `Identity`) is likelier to come first,
/// since it says most about a track in the fewest words.
fn pick_features<R: Rng + ?Sized>(
    features: &[Feature],
    besides: &Conj,
    n: usize,
    rng: &mut R,
) -> Vec<usize> {
    let mut free: Vec<usize> = (0..features.len())
        .filter(|&f| testable(&features[f].ty) && besides.test(f).is_none())
        .collect();
    let mut picked = Vec::with_capacity(n);
    while picked.len() < n && !free.is_empty() {
        let categorical: Vec<usize> = (0..free.len())
            .filter(|&i| features[free[i]].ty.cardinality().is_some())
            .collect();
        let i = if !categorical.is_empty() && rng.random_bool(0.5) {
            categorical[rng.random_range(0..categorical.len())]
        } else {
            rng.random_range(0..free.len())
        };
        picked.push(free.remove(i));
    }
    picked
}

/// The group an action `NEEDS`: its tests, plus up to two more that the
/// track `source` passes (random ones without a source).
pub(crate) fn needs_group<R: Rng + ?Sized>(
    vocab: &Vocabulary,
    needs: &Conj,
    source: Option<&[f64]>,
    rng: &mut R,
) -> Group {
    let mut base = needs.clone();
    base.tests.iter_mut().for_each(|t| t.span = 0..0);
    let extra = rng.random_range(0..MAX_TESTS);
    let conj = match source {
        Some(track) => conj_admitting(&vocab.tracks, track, &base, extra, rng),
        None => random_conj(&vocab.tracks, &base, extra, rng),
    };
    group(false, conj)
}

/// One value per parameter of `action`, at random.
pub(crate) fn random_params<R: Rng + ?Sized>(action: &ActionDef, rng: &mut R) -> Vec<f64> {
    action
        .params
        .iter()
        .map(|p| random_param(&p.ty, rng))
        .collect()
}
