//! Proving expectations: whether, in every state where an `EXPECT`'s
//! condition holds, the rule that fires does what it asks, whatever the
//! tie draws. The answer is exact, over every state of declared values:
//! either the expectation holds, or a state where it fails (a
//! counterexample; the tests confirm each with [`crate::reference`]), or,
//! when the search outgrows its budget, no answer.
//!
//! The state space is finite once cut into classes every test treats alike
//! (`space`): a few values per own sensor, and a few kinds of track, each
//! kind the set of groups its tracks satisfy. The prover walks every own
//! reading (product of the sensors' classes) where the expectation's own
//! tests hold; there, for each active-by-own-tests rule whose action breaks
//! the expectation, strongest first, it asks for tracks that make that rule
//! active, the expectation's groups hold, and every strictly stronger rule
//! inactive (`search`); then, if standing still breaks it, for tracks that
//! leave every rule inactive.
//!
//! A sensor called [`TRACK_COUNT`] (an int) counts the tracks, as the
//! simulator's does: a reading `n` below its upper bound means exactly `n`
//! tracks, the upper bound means that many or more. Without one, a state
//! may have any number of tracks. Readings beyond a declared range are
//! judged as its nearest bound (so they need no classes of their own); NaN
//! is not a state.

mod search;
mod space;

use srm_runtime::Percept;

use crate::cond::{CheckedExpect, CheckedRule, Condition, Conj};
use crate::vocab::{FeatureType, TRACK_COUNT, Vocabulary};

use search::{Count, Groups, Search};

/// Steps an expectation's search may take by default before the prover
/// gives up (a step: a partial track tried while making the kinds of
/// track, a kind looked at or a union grown in a cover, a branch of the
/// search, an own reading).
pub const DEFAULT_BUDGET: u64 = 20_000_000;

/// The most values a [`TRACK_COUNT`] sensor may have for the prover to
/// count tracks with it; a wider one is a sensor like any other.
const MAX_COUNTS: f64 = 1024.0;

/// What the prover found.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// The expectation holds in every state.
    Holds,
    /// A state where it fails.
    Fails(Counterexample),
    /// The search took more steps than its budget allowed.
    Undecided,
}

/// A state where an expectation fails.
#[derive(Clone, Debug, PartialEq)]
pub struct Counterexample {
    /// The state: own sensors and tracks, as the engine takes them.
    pub percept: Percept,
    /// A rule that may fire there and does what the expectation forbids
    /// (one of the strongest active rules); `None`: no rule is active, so
    /// the robot stands still, which the expectation forbids.
    pub rule: Option<usize>,
}

/// The search ran out of its budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct OutOfBudget;

/// Steps of search left.
pub(crate) struct Budget(u64);

impl Budget {
    fn spend(&mut self, steps: u64) -> Result<(), OutOfBudget> {
        self.0 = self.0.checked_sub(steps).ok_or(OutOfBudget)?;
        Ok(())
    }
}

/// Whether `expect` holds for `rules` (checked against `vocab`) in every
/// state, within `budget` steps of search.
pub fn verify(
    rules: &[CheckedRule],
    expect: &CheckedExpect,
    vocab: &Vocabulary,
    budget: u64,
) -> Verdict {
    verify_all(rules, std::slice::from_ref(expect), vocab, budget).remove(0)
}

/// The verdict of each of `expects` on `rules`, as [`verify`] gives it,
/// with the classes of the state space made once for all: building them
/// and each expectation's search get `budget` steps each.
pub fn verify_all(
    rules: &[CheckedRule],
    expects: &[CheckedExpect],
    vocab: &Vocabulary,
    budget: u64,
) -> Vec<Verdict> {
    let Ok(prover) = Prover::new(rules, expects, vocab, &mut Budget(budget)) else {
        return vec![Verdict::Undecided; expects.len()];
    };
    (0..expects.len())
        .map(|e| match prover.run(e, &mut Budget(budget)) {
            Ok(Some(cx)) => Verdict::Fails(cx),
            Ok(None) => Verdict::Holds,
            Err(OutOfBudget) => Verdict::Undecided,
        })
        .collect()
}

/// The strongest rules active in `percept`, ascending (several when tied):
/// those of which the engine fires one.
pub fn strongest(rules: &[CheckedRule], percept: &Percept) -> Vec<usize> {
    let tracks: Vec<&[f64]> = (0..percept.n_tracks()).map(|t| percept.track(t)).collect();
    let active: Vec<usize> = (0..rules.len())
        .filter(|&r| rules[r].condition.matches(&percept.sensors, &tracks))
        .collect();
    let best = active
        .iter()
        .map(|&r| rules[r].strength)
        .fold(f64::NEG_INFINITY, f64::max);
    active
        .into_iter()
        .filter(|&r| rules[r].strength == best)
        .collect()
}

/// The groups of every condition by id, identical conjunctions sharing one.
#[derive(Default)]
struct GroupIds<'c> {
    conjs: Vec<&'c Conj>,
}

impl<'c> GroupIds<'c> {
    fn of(&mut self, c: &'c Condition) -> Groups {
        let mut groups = Groups::default();
        for g in &c.groups {
            let id = match self.conjs.iter().position(|k| same_tests(k, &g.conj)) {
                Some(id) => id,
                None => {
                    self.conjs.push(&g.conj);
                    self.conjs.len() - 1
                }
            };
            match g.negated {
                true => groups.not.push(id),
                false => groups.exist.push(id),
            }
        }
        groups
    }
}

/// Whether two conjunctions make the same tests (whatever their spans).
fn same_tests(a: &Conj, b: &Conj) -> bool {
    a.tests.len() == b.tests.len()
        && a.tests
            .iter()
            .zip(&b.tests)
            .all(|(s, t)| s.feature == t.feature && s.set == t.set)
}

struct Prover<'a> {
    rules: &'a [CheckedRule],
    expects: &'a [CheckedExpect],
    vocab: &'a Vocabulary,
    /// The groups of each rule, and of each expectation.
    rule_groups: Vec<Groups>,
    expect_groups: Vec<Groups>,
    kinds: Vec<space::TrackKind>,
    /// Per own sensor, the values to try.
    own_values: Vec<Vec<f64>>,
    /// The sensor counting tracks, and its upper bound.
    count: Option<(usize, f64)>,
}

impl<'a> Prover<'a> {
    fn new(
        rules: &'a [CheckedRule],
        expects: &'a [CheckedExpect],
        vocab: &'a Vocabulary,
        budget: &mut Budget,
    ) -> Result<Self, OutOfBudget> {
        let mut ids = GroupIds::default();
        let rule_groups = rules.iter().map(|r| ids.of(&r.condition)).collect();
        let expect_groups = expects.iter().map(|e| ids.of(&e.condition)).collect();
        let kinds = space::track_kinds(&vocab.tracks, &ids.conjs, budget)?;
        let count = vocab
            .sensor(TRACK_COUNT)
            .and_then(|c| match vocab.sensors[c].ty {
                FeatureType::Int { lo, hi } if hi - lo < MAX_COUNTS && lo >= 0.0 => Some((c, hi)),
                _ => None,
            });
        let owns = || {
            (rules.iter().map(|r| &r.condition.own)).chain(expects.iter().map(|e| &e.condition.own))
        };
        let own_values = vocab
            .sensors
            .iter()
            .enumerate()
            .map(|(s, f)| match (count, &f.ty) {
                (Some((c, _)), FeatureType::Int { lo, hi }) if c == s => {
                    (*lo as i64..=*hi as i64).map(|v| v as f64).collect()
                }
                _ => space::representatives(&f.ty, &space::sets_of(owns(), s)),
            })
            .collect();
        Ok(Prover {
            rules,
            expects,
            vocab,
            rule_groups,
            expect_groups,
            kinds,
            own_values,
            count,
        })
    }

    /// A counterexample to expectation `e`, or `None` when there is none.
    fn run(&self, e: usize, budget: &mut Budget) -> Result<Option<Counterexample>, OutOfBudget> {
        if self.own_values.iter().any(Vec::is_empty) {
            return Ok(None);
        }
        let mut at = vec![0; self.own_values.len()];
        let mut sensors: Vec<f64> = self.own_values.iter().map(|v| v[0]).collect();
        loop {
            budget.spend(1)?;
            if let Some(cx) = self.at_reading(e, &sensors, budget)? {
                return Ok(Some(cx));
            }
            // The next own reading, the last sensor turning fastest.
            let Some(s) = (0..at.len())
                .rev()
                .find(|&s| at[s] + 1 < self.own_values[s].len())
            else {
                return Ok(None);
            };
            at[s] += 1;
            sensors[s] = self.own_values[s][at[s]];
            for later in s + 1..at.len() {
                at[later] = 0;
                sensors[later] = self.own_values[later][0];
            }
        }
    }

    /// A counterexample to expectation `e` with these own sensor values.
    fn at_reading(
        &self,
        e: usize,
        sensors: &[f64],
        budget: &mut Budget,
    ) -> Result<Option<Counterexample>, OutOfBudget> {
        let expect = &self.expects[e];
        if !expect.condition.own.matches(sensors) {
            return Ok(None);
        }
        let count = match self.count {
            Some((c, hi)) if sensors[c] >= hi => Count::AtLeast(hi as usize),
            Some((c, _)) => Count::Exactly(sensors[c] as usize),
            None => Count::AtLeast(0),
        };
        let mut own: Vec<usize> = (0..self.rules.len())
            .filter(|&r| self.rules[r].condition.own.matches(sensors))
            .collect();
        own.sort_by(|&a, &b| self.rules[b].strength.total_cmp(&self.rules[a].strength));
        let mut search = Search {
            kinds: &self.kinds,
            budget,
        };
        let e = &self.expect_groups[e];
        for &r in &own {
            if expect.allows_rule(&self.rules[r]) {
                continue;
            }
            let s = self.rules[r].strength;
            let stronger: Vec<&Groups> = own
                .iter()
                .take_while(|&&q| self.rules[q].strength > s)
                .map(|&q| &self.rule_groups[q])
                .collect();
            let g = &self.rule_groups[r];
            let mut req = union(&e.exist, &g.exist);
            let mut forb = union(&e.not, &g.not);
            if let Some(kinds) = search.tracks(&mut req, &mut forb, &stronger, count)? {
                return Ok(Some(self.counterexample(sensors, &kinds, count, Some(r))));
            }
        }
        if !expect.allows(None) {
            let all: Vec<&Groups> = own.iter().map(|&q| &self.rule_groups[q]).collect();
            let (mut req, mut forb) = (e.exist.clone(), e.not.clone());
            if let Some(kinds) = search.tracks(&mut req, &mut forb, &all, count)? {
                return Ok(Some(self.counterexample(sensors, &kinds, count, None)));
            }
        }
        Ok(None)
    }

    /// The state of these own values and one track of each kind, repeated
    /// to the number the state must have, the count sensor counting them.
    fn counterexample(
        &self,
        sensors: &[f64],
        kinds: &[usize],
        count: Count,
        rule: Option<usize>,
    ) -> Counterexample {
        let n = match count {
            Count::Exactly(n) | Count::AtLeast(n) => n.max(kinds.len()),
        };
        let mut percept = Percept::new(sensors.len(), self.vocab.tracks.len(), n);
        percept.sensors.copy_from_slice(sensors);
        for i in 0..n {
            percept.push_track(&self.kinds[kinds[i.min(kinds.len() - 1)]].values);
        }
        if let Some((c, _)) = self.count {
            percept.sensors[c] = n as f64;
        }
        Counterexample { percept, rule }
    }
}

/// `a` and the elements of `b` not in it.
fn union(a: &[usize], b: &[usize]) -> Vec<usize> {
    let mut out = a.to_vec();
    out.extend(b.iter().filter(|g| !a.contains(g)));
    out
}
