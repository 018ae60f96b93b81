//! Checked rules in normal form: every condition is a set of values per
//! feature. `Range < 2.5` becomes `Range ∈ [-∞, 2.5)`, `Identity = {Robot,
//! Target}` the bit set `0b0011`, `Stall = false` the bit set `0b01`.
//! Several tests of one feature are intersected into one.
//!
//! This form is what the checker reasons about (empty or shadowed
//! conditions, [`subsumes`]), what lowering compiles, and what the learner
//! uses to delete subsumed rules.

use serde::{Deserialize, Serialize};

use srm_runtime::Percept;

use crate::ast::Span;
use crate::vocab::Vocabulary;

/// An interval of the real line; either end may be open or infinite.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    pub lo: f64,
    pub lo_closed: bool,
    pub hi: f64,
    pub hi_closed: bool,
}

impl Interval {
    /// All reals.
    pub const ALL: Interval = Interval {
        lo: f64::NEG_INFINITY,
        lo_closed: false,
        hi: f64::INFINITY,
        hi_closed: false,
    };

    /// `[lo, hi]`.
    pub fn closed(lo: f64, hi: f64) -> Self {
        Interval {
            lo,
            lo_closed: true,
            hi,
            hi_closed: true,
        }
    }

    /// Whether `v` lies in the interval.
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.lo_closed {
            v >= self.lo
        } else {
            v > self.lo
        };
        let below = if self.hi_closed {
            v <= self.hi
        } else {
            v < self.hi
        };
        above && below
    }

    /// Whether no value lies in the interval.
    pub fn is_empty(&self) -> bool {
        self.lo > self.hi || (self.lo == self.hi && !(self.lo_closed && self.hi_closed))
    }

    /// The values in both.
    pub fn intersect(&self, other: &Interval) -> Interval {
        let (lo, lo_closed) = if self.lo > other.lo || (self.lo == other.lo && !self.lo_closed) {
            (self.lo, self.lo_closed)
        } else {
            (other.lo, other.lo_closed)
        };
        let (hi, hi_closed) = if self.hi < other.hi || (self.hi == other.hi && !self.hi_closed) {
            (self.hi, self.hi_closed)
        } else {
            (other.hi, other.hi_closed)
        };
        Interval {
            lo,
            lo_closed,
            hi,
            hi_closed,
        }
    }

    /// The integers of the interval, as a closed interval with integer bounds:
    /// `(0, 3.5]` gives `[1, 3]`. An interval without integers gives an
    /// empty one.
    pub fn integers(&self) -> Interval {
        let lo = if self.lo_closed {
            self.lo.ceil()
        } else {
            self.lo.floor() + 1.0
        };
        let hi = if self.hi_closed {
            self.hi.floor()
        } else {
            self.hi.ceil() - 1.0
        };
        Interval::closed(lo, hi)
    }

    /// Whether every value of `self` lies in `other`. An empty interval is a
    /// subset of everything.
    pub fn is_subset(&self, other: &Interval) -> bool {
        if self.is_empty() {
            return true;
        }
        let lo_ok =
            self.lo > other.lo || (self.lo == other.lo && (other.lo_closed || !self.lo_closed));
        let hi_ok =
            self.hi < other.hi || (self.hi == other.hi && (other.hi_closed || !self.hi_closed));
        lo_ok && hi_ok
    }
}

/// The values a test admits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum ValueSet {
    /// For ints and reals.
    Range(Interval),
    /// For bools and enums: bit `i` set admits value `i`.
    Members(u64),
}

impl ValueSet {
    /// Whether the run-time value `v` is admitted. A bool or enum value is its
    /// index; anything else is not a member.
    pub fn contains(&self, v: f64) -> bool {
        match self {
            ValueSet::Range(i) => i.contains(v),
            ValueSet::Members(m) => {
                (0.0..64.0).contains(&v) && v.fract() == 0.0 && m & (1u64 << v as u32) != 0
            }
        }
    }

    /// The values in both; the two must be of the same kind.
    pub fn intersect(&self, other: &ValueSet) -> ValueSet {
        match (self, other) {
            (ValueSet::Range(a), ValueSet::Range(b)) => ValueSet::Range(a.intersect(b)),
            (ValueSet::Members(a), ValueSet::Members(b)) => ValueSet::Members(a & b),
            _ => panic!("intersecting value sets of different kinds"),
        }
    }

    /// Whether no value is admitted.
    pub fn is_empty(&self) -> bool {
        match self {
            ValueSet::Range(i) => i.is_empty(),
            ValueSet::Members(m) => *m == 0,
        }
    }

    /// Whether every value admitted by `self` is admitted by `other`.
    pub fn is_subset(&self, other: &ValueSet) -> bool {
        match (self, other) {
            (ValueSet::Range(a), ValueSet::Range(b)) => a.is_subset(b),
            (ValueSet::Members(a), ValueSet::Members(b)) => a & !b == 0,
            _ => false,
        }
    }
}

/// One feature's test: its value must lie in `set`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Test {
    /// The feature's id: a sensor id at top level, a track attribute id in a group.
    pub feature: usize,
    pub set: ValueSet,
    /// The first predicate that made this test, for diagnostics.
    pub span: Span,
}

/// A conjunction of tests, at most one per feature, sorted by feature id.
/// The empty conjunction always holds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Conj {
    pub tests: Vec<Test>,
}

impl Conj {
    /// Adds a test, intersecting it with an existing test of the same feature.
    pub fn add(&mut self, test: Test) {
        match self
            .tests
            .binary_search_by_key(&test.feature, |t| t.feature)
        {
            Ok(i) => self.tests[i].set = self.tests[i].set.intersect(&test.set),
            Err(i) => self.tests.insert(i, test),
        }
    }

    /// The test of `feature`, if any.
    pub fn test(&self, feature: usize) -> Option<&Test> {
        self.tests
            .binary_search_by_key(&feature, |t| t.feature)
            .ok()
            .map(|i| &self.tests[i])
    }

    /// Whether the values (indexed by feature id) satisfy every test.
    pub fn matches(&self, values: &[f64]) -> bool {
        self.tests.iter().all(|t| t.set.contains(values[t.feature]))
    }

    /// Whether some test admits no value, so the conjunction never holds.
    pub fn is_unsatisfiable(&self) -> bool {
        self.tests.iter().any(|t| t.set.is_empty())
    }

    /// Whether every assignment satisfying `self` satisfies `other`: for each
    /// test of `other`, `self` tests the same feature within it. Sound, and
    /// complete for satisfiable conjunctions over unbounded domains; a test of
    /// `other` that admits a feature's whole declared range should be
    /// dropped by the checker before asking.
    pub fn implies(&self, other: &Conj) -> bool {
        self.is_unsatisfiable()
            || other.tests.iter().all(|o| {
                self.test(o.feature)
                    .is_some_and(|s| s.set.is_subset(&o.set))
            })
    }
}

/// `EXIST (conj)` or `NOT EXIST (conj)` over the tracks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Group {
    pub negated: bool,
    pub conj: Conj,
    /// The `EXIST` in the source, for diagnostics.
    pub span: Span,
}

/// A rule's whole condition: tests of own sensors, and track groups in
/// source order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Condition {
    pub own: Conj,
    pub groups: Vec<Group>,
}

impl Condition {
    /// Whether the state (own sensor values; tracks as rows of attribute
    /// values) satisfies the condition.
    pub fn matches(&self, sensors: &[f64], tracks: &[&[f64]]) -> bool {
        self.own.matches(sensors)
            && self
                .groups
                .iter()
                .all(|g| tracks.iter().any(|t| g.conj.matches(t)) != g.negated)
    }

    /// Whether the condition holds in `percept`, its readings judged as the
    /// rules judge them ([`Vocabulary::as_declared`]).
    pub fn holds_in(&self, percept: &Percept, vocab: &Vocabulary) -> bool {
        let p = vocab.as_declared(percept);
        let tracks: Vec<&[f64]> = (0..p.n_tracks()).map(|t| p.track(t)).collect();
        self.matches(&p.sensors, &tracks)
    }

    /// Whether the condition provably never holds: an own test or an `EXIST`
    /// group admits nothing, or an `EXIST (g)` stands with a `NOT EXIST (h)`
    /// where `g` implies `h`.
    pub fn never_holds(&self) -> bool {
        self.own.is_unsatisfiable()
            || self.groups.iter().any(|g| {
                !g.negated
                    && (g.conj.is_unsatisfiable()
                        || self
                            .groups
                            .iter()
                            .any(|h| h.negated && g.conj.implies(&h.conj)))
            })
    }
}

/// Whether every state in which `b` holds also makes `a` hold, provably:
/// `a`'s own tests are implied by `b`'s; each `EXIST` group of `a` is implied
/// by some `EXIST` group of `b`; each `NOT EXIST` group of `a` implies some
/// `NOT EXIST` group of `b`. Used for shadowed-rule warnings and for the
/// learner's deletion of subsumed rules.
pub fn subsumes(a: &Condition, b: &Condition) -> bool {
    if !b.own.implies(&a.own) {
        return false;
    }
    a.groups.iter().all(|ga| {
        b.groups.iter().any(|gb| {
            gb.negated == ga.negated
                && if ga.negated {
                    ga.conj.implies(&gb.conj)
                } else {
                    gb.conj.implies(&ga.conj)
                }
        })
    })
}

/// A rule after checking: resolved ids and a normal-form condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckedRule {
    pub name: String,
    pub strength: f64,
    pub condition: Condition,
    /// The action's id in the vocabulary.
    pub action: usize,
    /// One value per declared parameter, in declaration order.
    pub params: Vec<f64>,
    /// The rule's name in the source, for diagnostics (`0..0` for a rule
    /// made by the learner).
    pub name_span: Span,
    /// The index in `condition.groups` of the `EXIST` group whose matching
    /// track the action steers to: the first group implying the action's
    /// `NEEDS`, or else the first `EXIST` group; `None` without one.
    pub witness: Option<usize>,
}

/// An expectation after checking: wherever `condition` holds, the rule that
/// fires does one of `actions` (with `negated`, none of them; any, when
/// there are none), with parameters `params` admit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckedExpect {
    pub name: String,
    pub condition: Condition,
    pub negated: bool,
    /// Action ids, without repeats, in source order; empty when only
    /// parameters are asked about.
    pub actions: Vec<usize>,
    /// A test of a parameter for each action that has it.
    pub params: Vec<ParamAsk>,
    pub name_span: Span,
    /// The `THEN` part in the source.
    pub then_span: Span,
}

/// A test an expectation makes of one action's parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamAsk {
    /// The action's id, and the parameter's index among its parameters.
    pub action: usize,
    pub param: usize,
    pub set: ValueSet,
}

impl CheckedExpect {
    /// Whether firing `action` with `params` (`None`: no rule fires, the
    /// robot stands still) meets the expectation.
    pub fn allows(&self, call: Option<(usize, &[f64])>) -> bool {
        let action = match call {
            None => self.actions.is_empty() || self.negated,
            Some((a, _)) => self.allows_action(a),
        };
        action
            && call.is_none_or(|(a, values)| {
                (self.params.iter().filter(|p| p.action == a))
                    .all(|p| values.get(p.param).is_some_and(|&v| p.set.contains(v)))
            })
    }

    /// Whether `rule` firing meets the expectation.
    pub fn allows_rule(&self, rule: &CheckedRule) -> bool {
        self.allows(Some((rule.action, &rule.params)))
    }

    /// Whether the expectation allows `action`, its parameters aside.
    pub fn allows_action(&self, action: usize) -> bool {
        self.actions.is_empty() || self.actions.contains(&action) != self.negated
    }
}

impl CheckedRule {
    /// Whether the two rules hold in the same states (provably: each
    /// condition subsumes the other) and do the same thing, whatever their
    /// names and strengths.
    pub fn alike(&self, other: &CheckedRule) -> bool {
        self.action == other.action
            && self.params == other.params
            && subsumes(&self.condition, &other.condition)
            && subsumes(&other.condition, &self.condition)
    }

    /// The action and its parameters as a hashable key (`-0` is `0`): rules
    /// [`alike`](CheckedRule::alike) have the same key.
    pub fn call_key(&self) -> (usize, Vec<u64>) {
        let bits = self
            .params
            .iter()
            .map(|v| if *v == 0.0 { 0 } else { v.to_bits() })
            .collect();
        (self.action, bits)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A range of these ends, for tests.
    pub(crate) fn range(lo: f64, lo_closed: bool, hi: f64, hi_closed: bool) -> ValueSet {
        ValueSet::Range(Interval {
            lo,
            lo_closed,
            hi,
            hi_closed,
        })
    }

    fn conj(tests: &[(usize, ValueSet)]) -> Conj {
        let mut c = Conj::default();
        for (f, s) in tests {
            c.add(Test {
                feature: *f,
                set: *s,
                span: 0..0,
            });
        }
        c
    }

    #[test]
    fn range_below_one_and_above_two_is_empty() {
        let c = conj(&[
            (0, range(f64::NEG_INFINITY, false, 1.0, false)),
            (0, range(2.0, false, f64::INFINITY, false)),
        ]);
        assert!(c.is_unsatisfiable());
    }

    #[test]
    fn open_and_closed_ends_meet_correctly() {
        assert!(
            Interval {
                lo: 1.0,
                lo_closed: true,
                hi: 1.0,
                hi_closed: true
            }
            .contains(1.0)
        );
        assert!(
            Interval {
                lo: 1.0,
                lo_closed: false,
                hi: 1.0,
                hi_closed: true
            }
            .is_empty()
        );
        let lt = Interval {
            lo: f64::NEG_INFINITY,
            lo_closed: false,
            hi: 2.0,
            hi_closed: false,
        };
        let le = Interval {
            hi_closed: true,
            ..lt
        };
        assert!(lt.is_subset(&le));
        assert!(!le.is_subset(&lt));
    }

    #[test]
    fn a_wider_rule_subsumes_a_narrower_one() {
        let wide = Condition {
            own: conj(&[(0, ValueSet::Members(0b01))]),
            groups: vec![Group {
                negated: false,
                conj: conj(&[(0, range(f64::NEG_INFINITY, false, 2.5, false))]),
                span: 0..0,
            }],
        };
        let narrow = Condition {
            own: conj(&[
                (0, ValueSet::Members(0b01)),
                (2, range(0.0, false, 32.0, true)),
            ]),
            groups: vec![Group {
                negated: false,
                conj: conj(&[
                    (0, range(f64::NEG_INFINITY, false, 1.0, false)),
                    (3, ValueSet::Members(0b1)),
                ]),
                span: 0..0,
            }],
        };
        assert!(subsumes(&wide, &narrow));
        assert!(!subsumes(&narrow, &wide));
    }

    #[test]
    fn not_exist_subsumption_runs_the_other_way() {
        let no_near = |r: f64| Condition {
            own: Conj::default(),
            groups: vec![Group {
                negated: true,
                conj: conj(&[(0, range(f64::NEG_INFINITY, false, r, false))]),
                span: 0..0,
            }],
        };
        // "nothing within 2 m" implies "nothing within 1 m".
        assert!(subsumes(&no_near(1.0), &no_near(2.0)));
        assert!(!subsumes(&no_near(2.0), &no_near(1.0)));
    }
}
