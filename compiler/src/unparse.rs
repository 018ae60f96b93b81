//! The normal form back to syntax: a checked rule as the plainest syntax
//! tree that checks to it again, for printing rules that no one wrote (the
//! learner's, and a compiled program's read back, [`crate::decompile`]).
//!
//! A test is said in the fewest predicates: none when it admits the whole
//! declared range, `Stall = false`, `Identity = {Robot, Target}`, `Range <
//! 2.5`, `No_of_tracks > 0` (an int's one-sided test strictly),
//! `Bearing = [-15, 15]`, or two one-sided tests for a half-open interval.

use crate::ast::{self, Conjunct, Ident, Number, Op, Predicate, Value};
use crate::cond::{Condition, Conj, Interval, ValueSet};
use crate::vocab::{Feature, FeatureType, Vocabulary};

/// A rule of `condition` doing `action` with `params` (one per declared
/// parameter), as a syntax tree, every span `0..0`. A strength outside
/// `[0, 1]` is clamped into it (NaN is 0).
pub fn rule(
    vocab: &Vocabulary,
    name: &str,
    strength: f64,
    condition: &Condition,
    action: usize,
    params: &[f64],
) -> ast::Rule {
    let mut conjuncts: Vec<Conjunct> = conjunction(&condition.own, &vocab.sensors)
        .map(Conjunct::Pred)
        .collect();
    conjuncts.extend(condition.groups.iter().map(|g| {
        let mut body: Vec<Conjunct> = conjunction(&g.conj, &vocab.tracks)
            .map(Conjunct::Pred)
            .collect();
        // `EXIST ()` is no group to write: any track is one whose first
        // attribute has any value.
        if body.is_empty()
            && let Some(first) = vocab.tracks.first()
        {
            body.push(Conjunct::Pred(any_value(first)));
        }
        Conjunct::Exist(ast::Exist {
            negated: g.negated,
            body,
            span: 0..0,
        })
    }));
    let action = &vocab.actions[action];
    let args = action
        .params
        .iter()
        .zip(params)
        .map(|(p, &v)| ast::Arg {
            name: ident(&p.name),
            value: number(v),
            span: 0..0,
        })
        .collect();
    let strength = if strength.is_nan() {
        0.0
    } else {
        strength.clamp(0.0, 1.0)
    };
    ast::Rule {
        name: ident(name),
        strength: number(strength),
        condition: conjuncts,
        action: ast::ActionCall {
            name: ident(&action.name),
            args,
            span: 0..0,
        },
        span: 0..0,
    }
}

/// The values a number may take: `[first, last]`, ints rounded inwards.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    pub first: f64,
    pub last: f64,
    pub integral: bool,
}

impl Domain {
    /// The domain of an int or real feature; `None` for bools, enums and
    /// domains with fewer than two values.
    pub fn of(ty: &FeatureType) -> Option<Domain> {
        let (lo, hi, integral) = match *ty {
            FeatureType::Int { lo, hi } => (lo.ceil(), hi.floor(), true),
            FeatureType::Real { lo, hi } => (lo, hi, false),
            FeatureType::Bool | FeatureType::Enum(_) => return None,
        };
        (lo.is_finite() && hi.is_finite() && lo < hi).then_some(Domain {
            first: lo,
            last: hi,
            integral,
        })
    }
}

/// One end of a numeric test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    pub value: f64,
    pub closed: bool,
}

/// A numeric test as its bounds inside the domain; `None` is no bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub lo: Option<Bound>,
    pub hi: Option<Bound>,
}

impl Bounds {
    /// The bounds of a normal-form interval: a bound at or beyond the
    /// domain's end that admits the end is no bound.
    pub fn of(iv: &Interval, d: &Domain) -> Bounds {
        let lo = (iv.lo > d.first || (iv.lo == d.first && !iv.lo_closed)).then_some(Bound {
            value: iv.lo,
            closed: iv.lo_closed,
        });
        let hi = (iv.hi < d.last || (iv.hi == d.last && !iv.hi_closed)).then_some(Bound {
            value: iv.hi,
            closed: iv.hi_closed,
        });
        Bounds { lo, hi }
    }

    /// The test as a normal-form value set of a feature of type `ty`, or
    /// `None` if it admits the whole domain.
    pub fn set(&self, ty: &FeatureType) -> Option<ValueSet> {
        let (lo, lo_closed) = self
            .lo
            .map_or((f64::NEG_INFINITY, false), |b| (b.value, b.closed));
        let (hi, hi_closed) = self
            .hi
            .map_or((f64::INFINITY, false), |b| (b.value, b.closed));
        let raw = ValueSet::Range(Interval {
            lo,
            lo_closed,
            hi,
            hi_closed,
        });
        (self.lo.is_some() || self.hi.is_some()).then(|| ty.normalize(raw))
    }
}

/// The bit set of every value of a bool or enum with `n` values.
pub fn all_members(n: usize) -> u64 {
    if n >= 64 { u64::MAX } else { (1u64 << n) - 1 }
}

/// The predicates that say a conjunction, in feature order.
fn conjunction<'a>(
    conj: &'a Conj,
    features: &'a [Feature],
) -> impl Iterator<Item = Predicate> + 'a {
    conj.tests
        .iter()
        .flat_map(|t| predicates(&features[t.feature], &t.set))
}

/// The predicates (none, one or two) that say `feature ∈ set` in the
/// plainest way: `Stall = false`, `Identity = {Robot, Target}`,
/// `Range < 2.5`, `No_of_tracks > 0`, `Bearing = [-15, 15]`.
fn predicates(feature: &Feature, set: &ValueSet) -> Vec<Predicate> {
    let name = feature.name.as_str();
    match (set, &feature.ty) {
        (ValueSet::Members(mask), ty) => {
            let names = ty.value_names();
            let mask = mask & all_members(names.len());
            let members: Vec<Ident> = names
                .iter()
                .enumerate()
                .filter(|(i, _)| mask >> i & 1 == 1)
                .map(|(_, n)| ident(n))
                .collect();
            if mask == all_members(names.len()) {
                Vec::new()
            } else if let ([], [first, second, ..]) = (members.as_slice(), names.as_slice()) {
                // No value: `{}` is no set to write, two values at once are.
                [first, second]
                    .map(|v| predicate(name, Op::Eq, Value::Ident(ident(v))))
                    .to_vec()
            } else if let [one] = members.as_slice() {
                vec![predicate(name, Op::Eq, Value::Ident(one.clone()))]
            } else {
                vec![predicate(
                    name,
                    Op::Eq,
                    Value::Set {
                        items: members,
                        span: 0..0,
                    },
                )]
            }
        }
        (ValueSet::Range(iv), ty) => {
            let Some(d) = Domain::of(ty) else {
                return Vec::new();
            };
            numeric(
                name,
                Bounds::of(iv, &d),
                matches!(ty, FeatureType::Int { .. }),
            )
        }
    }
}

/// A test of `feature` that every declared value passes (which the
/// checker warns about and drops): `Range >= 0`, `Identity = {Robot, ...}`.
fn any_value(feature: &Feature) -> Predicate {
    let name = feature.name.as_str();
    match (&feature.ty, Domain::of(&feature.ty)) {
        (_, Some(d)) => predicate(name, Op::Ge, Value::Number(number(d.first))),
        (FeatureType::Int { lo, .. } | FeatureType::Real { lo, .. }, None) => {
            predicate(name, Op::Ge, Value::Number(number(*lo)))
        }
        (ty, None) => predicate(
            name,
            Op::Eq,
            Value::Set {
                items: ty.value_names().into_iter().map(ident).collect(),
                span: 0..0,
            },
        ),
    }
}

/// The predicates of numeric bounds; an int's one-sided test is written
/// strictly (`No_of_tracks > 0` rather than `>= 1`).
fn numeric(name: &str, b: Bounds, int: bool) -> Vec<Predicate> {
    let num = |v: f64| Value::Number(number(v));
    match (b.lo, b.hi) {
        (None, None) => Vec::new(),
        (Some(lo), None) if int && lo.closed => vec![predicate(name, Op::Gt, num(lo.value - 1.0))],
        (None, Some(hi)) if int && hi.closed => vec![predicate(name, Op::Lt, num(hi.value + 1.0))],
        (Some(lo), None) => vec![predicate(
            name,
            if lo.closed { Op::Ge } else { Op::Gt },
            num(lo.value),
        )],
        (None, Some(hi)) => vec![predicate(
            name,
            if hi.closed { Op::Le } else { Op::Lt },
            num(hi.value),
        )],
        (Some(lo), Some(hi)) if lo.closed && hi.closed && lo.value == hi.value => {
            vec![predicate(name, Op::Eq, num(lo.value))]
        }
        // An empty interval is said as two one-sided tests: `[3, 2]` is no
        // interval to write.
        (Some(lo), Some(hi)) if lo.closed && hi.closed && lo.value < hi.value => vec![predicate(
            name,
            Op::Eq,
            Value::Interval {
                lo: number(lo.value),
                hi: number(hi.value),
                span: 0..0,
            },
        )],
        (Some(lo), Some(hi)) => {
            let mut both = numeric(
                name,
                Bounds {
                    lo: Some(lo),
                    hi: None,
                },
                int,
            );
            both.extend(numeric(
                name,
                Bounds {
                    lo: None,
                    hi: Some(hi),
                },
                int,
            ));
            both
        }
    }
}

fn predicate(name: &str, op: Op, value: Value) -> Predicate {
    Predicate {
        feature: ident(name),
        op,
        op_span: 0..0,
        value,
        span: 0..0,
    }
}

/// A name no one wrote (its span `0..0`).
pub fn ident(name: &str) -> Ident {
    Ident {
        name: name.to_string(),
        span: 0..0,
    }
}

/// A number no one wrote (its span `0..0`).
pub fn number(value: f64) -> Number {
    Number { value, span: 0..0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RANGE: FeatureType = FeatureType::Real { lo: 0.0, hi: 4.0 };
    const COUNT: FeatureType = FeatureType::Int { lo: 0.0, hi: 32.0 };

    #[test]
    fn bounds_follow_the_normal_form() {
        let d = Domain::of(&COUNT).unwrap();
        // `> 0` on an int is `[1, 32]`; read back it has a lower bound only.
        let b = Bounds {
            lo: Some(Bound {
                value: 0.0,
                closed: false,
            }),
            hi: None,
        };
        let Some(ValueSet::Range(iv)) = b.set(&COUNT) else {
            panic!("a range")
        };
        assert_eq!(iv, Interval::closed(1.0, 32.0));
        let back = Bounds::of(&iv, &d);
        assert_eq!(
            (back.lo, back.hi),
            (
                Some(Bound {
                    value: 1.0,
                    closed: true
                }),
                None
            )
        );
        assert_eq!(Bounds { lo: None, hi: None }.set(&COUNT), None);
        // `Range < 2.5` is `[0, 2.5)`, with no lower bound.
        let Some(ValueSet::Range(iv)) = Bounds {
            lo: None,
            hi: Some(Bound {
                value: 2.5,
                closed: false,
            }),
        }
        .set(&RANGE) else {
            panic!("a range")
        };
        assert_eq!(Bounds::of(&iv, &Domain::of(&RANGE).unwrap()).lo, None);
    }
}
