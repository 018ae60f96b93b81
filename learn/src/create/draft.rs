//! A rule under construction, kept in the checker's normal form so that its
//! meaning can be tested (does a state match it, does a group imply an
//! action's `NEEDS`), and written out as a syntax tree.

use srm_compiler::ast::{self, Conjunct, Ident, Number, Op, Predicate, Value};
use srm_compiler::cond::{CheckedRule, Condition, Conj, Group, ValueSet, subsumes};
use srm_compiler::vocab::{Feature, FeatureType, Vocabulary};

use super::StateSample;
use super::values::{Bounds, Domain, all_members};

/// The most tests a created conjunction (own tests, or a group's) has.
pub(crate) const MAX_TESTS: usize = 3;
/// The most `EXIST` groups an operator gives a rule (one more may come with
/// an action's `NEEDS`).
pub(crate) const MAX_GROUPS: usize = 2;

/// A condition, an action and its parameters.
#[derive(Clone, Debug)]
pub(crate) struct Draft {
    pub condition: Condition,
    pub action: usize,
    /// One value per declared parameter, in declaration order.
    pub params: Vec<f64>,
}

impl Draft {
    /// The draft of a checked rule.
    pub fn from_checked(rule: CheckedRule) -> Draft {
        Draft {
            condition: rule.condition,
            action: rule.action,
            params: rule.params,
        }
    }

    /// Whether the draft makes a rule the checker accepts without warnings
    /// about its own condition: something to test, no group empty, a
    /// condition that may hold, and the action's `NEEDS` implied by a
    /// positive group.
    pub fn is_valid(&self, vocab: &Vocabulary) -> bool {
        let c = &self.condition;
        (!c.own.tests.is_empty() || !c.groups.is_empty())
            && c.groups.iter().all(|g| !g.conj.tests.is_empty())
            && !c.never_holds()
            && self.needs_met(vocab)
    }

    /// Whether the draft means another rule than `other`: another action or
    /// parameters, or a condition not provably equivalent to its own.
    pub fn differs(&self, other: &Draft) -> bool {
        let (a, b) = (&self.condition, &other.condition);
        self.action != other.action
            || self.params != other.params
            || !(subsumes(a, b) && subsumes(b, a))
    }

    /// Whether some positive group implies the action's `NEEDS`, if it has one.
    pub fn needs_met(&self, vocab: &Vocabulary) -> bool {
        vocab.actions[self.action]
            .needs
            .as_ref()
            .is_none_or(|needs| {
                self.condition
                    .groups
                    .iter()
                    .any(|g| !g.negated && g.conj.implies(needs))
            })
    }

    /// Whether `state` satisfies the condition.
    pub fn matches(&self, vocab: &Vocabulary, state: &StateSample) -> bool {
        let tracks: Vec<&[f64]> = super::tracks(vocab, state).collect();
        self.condition.matches(state.sensors, &tracks)
    }

    /// The rule as a syntax tree, every span `0..0`.
    pub fn rule(&self, vocab: &Vocabulary, name: &str, strength: f64) -> ast::Rule {
        let mut condition: Vec<Conjunct> = conjunction(&self.condition.own, &vocab.sensors)
            .map(Conjunct::Pred)
            .collect();
        condition.extend(self.condition.groups.iter().map(|g| {
            Conjunct::Exist(ast::Exist {
                negated: g.negated,
                body: conjunction(&g.conj, &vocab.tracks)
                    .map(Conjunct::Pred)
                    .collect(),
                span: 0..0,
            })
        }));
        let action = &vocab.actions[self.action];
        let args = action
            .params
            .iter()
            .zip(&self.params)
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
            condition,
            action: ast::ActionCall {
                name: ident(&action.name),
                args,
                span: 0..0,
            },
            span: 0..0,
        }
    }
}

/// A new group of `conj`, positive or `NOT EXIST`.
pub(crate) fn group(negated: bool, conj: Conj) -> Group {
    Group {
        negated,
        conj,
        span: 0..0,
    }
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
        (Some(lo), Some(hi)) if lo.closed && hi.closed => vec![predicate(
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

fn ident(name: &str) -> Ident {
    Ident {
        name: name.to_string(),
        span: 0..0,
    }
}

fn number(value: f64) -> Number {
    Number { value, span: 0..0 }
}
