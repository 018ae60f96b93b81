//! Random type-correct rulebases and percepts for a vocabulary, shared by
//! the engine's differential test (`tests/engine.rs`), the benchmarks, and
//! the C interface's tests and benchmark (`capi/`).
//!
//! Rules look like the paper's: a few own tests, up to two `EXIST` or `NOT
//! EXIST` groups of a few attribute tests, any operator and value form the
//! type allows, and an action whose `NEEDS` is met. Strengths are eighths,
//! so ties are common. Numbers are drawn on a grid of eighths of the
//! declared range (and sometimes anywhere in it), for rules and percepts
//! alike, so that values often fall exactly on tests' end points.

#![allow(dead_code)] // each user takes a part

use rand::Rng;
use rand::seq::IndexedRandom;
use srm_compiler::ast::{ActionCall, Arg, Conjunct, Exist, Ident, Op, Predicate, Rule, Value};
use srm_compiler::check::check_rule;
use srm_compiler::cond::{Conj, ValueSet};
use srm_compiler::lower::lower;
use srm_compiler::unparse::{ident, number};
use srm_compiler::vocab::{Feature, FeatureType, Vocabulary};
use srm_runtime::{Percept, Program};

fn pred(f: &Feature, op: Op, value: Value) -> Conjunct {
    Conjunct::Pred(Predicate {
        feature: ident(&f.name),
        op,
        op_span: 0..0,
        value,
        span: 0..0,
    })
}

/// A value of a number type: on the grid of eighths, or anywhere.
fn grid_value<R: Rng>(rng: &mut R, lo: f64, hi: f64, int: bool) -> f64 {
    let v = if rng.random_bool(0.75) {
        lo + (hi - lo) * f64::from(rng.random_range(0..=8u8)) / 8.0
    } else {
        rng.random_range(lo..=hi)
    };
    if int { v.round().clamp(lo, hi) } else { v }
}

/// A random predicate on `f` that type checks.
fn predicate<R: Rng>(rng: &mut R, f: &Feature) -> Conjunct {
    match &f.ty {
        FeatureType::Bool => pred(
            f,
            Op::Eq,
            Value::Ident(ident(["false", "true"][rng.random_range(0..2)])),
        ),
        FeatureType::Enum(names) => {
            if rng.random_bool(0.6) {
                pred(f, Op::Eq, Value::Ident(ident(names.choose(rng).unwrap())))
            } else {
                let k = rng.random_range(1..=names.len());
                let items = names.choose_multiple(rng, k).map(|n| ident(n)).collect();
                pred(f, Op::Eq, Value::Set { items, span: 0..0 })
            }
        }
        FeatureType::Int { lo, hi } | FeatureType::Real { lo, hi } => {
            let int = matches!(f.ty, FeatureType::Int { .. });
            let (a, b) = (
                grid_value(rng, *lo, *hi, int),
                grid_value(rng, *lo, *hi, int),
            );
            match rng.random_range(0..6) {
                0 => pred(f, Op::Lt, Value::Number(number(a))),
                1 => pred(f, Op::Le, Value::Number(number(a))),
                2 => pred(f, Op::Gt, Value::Number(number(a))),
                3 => pred(f, Op::Ge, Value::Number(number(a))),
                4 => pred(f, Op::Eq, Value::Number(number(a))),
                _ => pred(
                    f,
                    Op::Eq,
                    Value::Interval {
                        lo: number(a.min(b)),
                        hi: number(a.max(b)),
                        span: 0..0,
                    },
                ),
            }
        }
    }
}

/// Predicates on the track attributes that make a group ensure `needs`.
fn needs_predicates(vocab: &Vocabulary, needs: &Conj) -> Vec<Conjunct> {
    let mut out = Vec::new();
    for t in &needs.tests {
        let f = &vocab.tracks[t.feature];
        match t.set {
            ValueSet::Members(m) => {
                let names = f.ty.value_names();
                let items: Vec<Ident> = (0..names.len())
                    .filter(|i| m & (1 << i) != 0)
                    .map(|i| ident(names[i]))
                    .collect();
                out.push(match items.as_slice() {
                    [one] => pred(f, Op::Eq, Value::Ident(one.clone())),
                    _ => pred(f, Op::Eq, Value::Set { items, span: 0..0 }),
                });
            }
            ValueSet::Range(i) => {
                if i.lo.is_finite() {
                    let op = if i.lo_closed { Op::Ge } else { Op::Gt };
                    out.push(pred(f, op, Value::Number(number(i.lo))));
                }
                if i.hi.is_finite() {
                    let op = if i.hi_closed { Op::Le } else { Op::Lt };
                    out.push(pred(f, op, Value::Number(number(i.hi))));
                }
            }
        }
    }
    out
}

/// A random rule called `name` that type checks against `vocab`.
pub fn rule<R: Rng>(rng: &mut R, vocab: &Vocabulary, name: String) -> Rule {
    let mut condition = Vec::new();
    for f in &vocab.sensors {
        if rng.random_bool(0.3) {
            condition.push(predicate(rng, f));
        }
    }
    for _ in 0..rng.random_range(0..=2) {
        let mut body = Vec::new();
        for f in &vocab.tracks {
            if rng.random_bool(if f.ty.cardinality().is_some() {
                0.7
            } else {
                0.4
            }) {
                body.push(predicate(rng, f));
            }
        }
        if let (true, Some(f)) = (body.is_empty(), vocab.tracks.choose(rng)) {
            body.push(predicate(rng, f));
        }
        let negated = rng.random_bool(0.25);
        condition.push(Conjunct::Exist(Exist {
            negated,
            body,
            span: 0..0,
        }));
    }
    let action = vocab
        .actions
        .choose(rng)
        .expect("a vocabulary with actions");
    if let Some(needs) = &action.needs {
        let positive: Vec<usize> = (0..condition.len())
            .filter(|&i| matches!(&condition[i], Conjunct::Exist(e) if !e.negated))
            .collect();
        let extra = needs_predicates(vocab, needs);
        match positive.choose(rng) {
            Some(&i) if rng.random_bool(0.5) => {
                if let Conjunct::Exist(e) = &mut condition[i] {
                    e.body.extend(extra);
                }
            }
            _ => {
                let at = rng.random_range(0..=condition.len());
                condition.insert(
                    at,
                    Conjunct::Exist(Exist {
                        negated: false,
                        body: extra,
                        span: 0..0,
                    }),
                );
            }
        }
    }
    let args = action
        .params
        .iter()
        .map(|p| {
            let (lo, hi) = p.ty.range().expect("number parameters");
            let int = matches!(p.ty, FeatureType::Int { .. });
            Arg {
                name: ident(&p.name),
                value: number(grid_value(rng, lo, hi, int)),
                span: 0..0,
            }
        })
        .collect();
    Rule {
        name: ident(&name),
        strength: number(f64::from(rng.random_range(1..=8u8)) / 8.0),
        condition,
        action: ActionCall {
            name: ident(&action.name),
            args,
            span: 0..0,
        },
        span: 0..0,
    }
}

/// `n` random rules, `R0` to `R{n-1}`.
pub fn rules<R: Rng>(rng: &mut R, vocab: &Vocabulary, n: usize) -> Vec<Rule> {
    (0..n).map(|i| rule(rng, vocab, format!("R{i}"))).collect()
}

/// `n` random rules, checked and compiled.
pub fn program<R: Rng>(rng: &mut R, vocab: &Vocabulary, n: usize) -> Program {
    let checked: Vec<_> = rules(rng, vocab, n)
        .iter()
        .map(|r| check_rule(r, vocab).expect("random rules are type-correct"))
        .collect();
    lower(&checked, vocab)
}

/// A declared value of `f`: often a range end or on the grid.
fn feature_value<R: Rng>(rng: &mut R, f: &Feature) -> f64 {
    match &f.ty {
        FeatureType::Bool | FeatureType::Enum(_) => {
            rng.random_range(0..f.ty.cardinality().unwrap()) as f64
        }
        FeatureType::Int { lo, hi } | FeatureType::Real { lo, hi } => {
            let int = matches!(f.ty, FeatureType::Int { .. });
            match rng.random_range(0..8) {
                0 => *lo,
                1 => *hi,
                _ => grid_value(rng, *lo, *hi, int),
            }
        }
    }
}

/// A random percept with `n_tracks` tracks of declared values, sorted by
/// `Range` (nearest first) when the vocabulary has one.
pub fn percept<R: Rng>(rng: &mut R, vocab: &Vocabulary, n_tracks: usize) -> Percept {
    percept_of(rng, vocab, n_tracks, feature_value)
}

/// [`percept`] with readings as a robot's driver may pass them: now and
/// then a number beyond its declared range, or an infinity.
pub fn robot_percept<R: Rng>(rng: &mut R, vocab: &Vocabulary, n_tracks: usize) -> Percept {
    percept_of(rng, vocab, n_tracks, reading)
}

fn percept_of<R: Rng>(
    rng: &mut R,
    vocab: &Vocabulary,
    n_tracks: usize,
    value: fn(&mut R, &Feature) -> f64,
) -> Percept {
    let mut p = Percept::new(vocab.sensors.len(), vocab.tracks.len(), n_tracks);
    for (s, f) in p.sensors.iter_mut().zip(&vocab.sensors) {
        *s = value(rng, f);
    }
    for _ in 0..n_tracks {
        let row: Vec<f64> = vocab.tracks.iter().map(|f| value(rng, f)).collect();
        p.push_track(&row);
    }
    if let Some(range) = vocab.track("Range") {
        p.sort_tracks_by(range);
    }
    p
}

/// A value of `f` that may lie outside its declared range (one in four for
/// a number: one or a half beyond either end, or an infinity).
fn reading<R: Rng>(rng: &mut R, f: &Feature) -> f64 {
    match f.ty.range() {
        Some((lo, hi)) if rng.random_bool(0.25) => match rng.random_range(0..6) {
            0 => lo - 1.0,
            1 => lo - 0.5,
            2 => hi + 0.5,
            3 => hi + 1.0,
            4 => f64::NEG_INFINITY,
            _ => f64::INFINITY,
        },
        _ => feature_value(rng, f),
    }
}
