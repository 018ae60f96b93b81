//! The interpreter: one decision per robot per time step (section 4.2 of
//! the paper).
//!
//! 1. **Match.** The active set A(s) starts as every rule and is ANDed with
//!    the cell of each own-sensor column. For the track groups of the rules
//!    still active, each track ANDs the cells of its attribute values into a
//!    set of the groups it satisfies, and the sets of all tracks are ORed;
//!    the scan stops once every group that matters is satisfied. A rule then holds when each of its
//!    `EXIST` groups is satisfied and none of its `NOT EXIST` groups is.
//! 2. **Fire.** The active rule of highest strength fires. When several
//!    share the highest strength, one of them is drawn uniformly with the
//!    caller's RNG: the RNG is used only then (one `random_range` call), so a
//!    rulebase without ties never advances it. A NaN strength counts as -∞.
//! 3. **Witness.** The fired rule's witness is the first track, in percept
//!    order, that satisfies its witness group. Percepts list tracks nearest
//!    first, so the witness is the nearest such track.
//!
//! Everything works in a [`Scratch`] made once per program and robot:
//! a decision allocates nothing.

use rand::Rng;

use crate::Percept;
use crate::bitset;
use crate::program::Program;
use crate::ranking::{Ranking, key};

/// One robot's working memory for one program.
#[derive(Clone, Debug)]
pub struct Scratch {
    active: Vec<u64>,
    /// Groups satisfied by some track, per layer.
    satisfied: Vec<u64>,
    /// Groups that matter (those of rules still active).
    pending: Vec<u64>,
    /// The rules by the strengths of the last decision.
    ranking: Ranking,
}

/// What fired.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decision {
    /// The rule that fired.
    pub rule: usize,
    /// Its action's id in the vocabulary.
    pub action: usize,
    /// The index in the percept of the first track satisfying the rule's
    /// witness group; `None` if the rule has none.
    pub witness: Option<usize>,
}

impl Scratch {
    /// Working memory sized for `program`.
    pub fn new(program: &Program) -> Scratch {
        let groups = program.group_words;
        Scratch {
            active: vec![0; program.rule_words],
            satisfied: vec![0; groups],
            pending: vec![0; groups],
            ranking: Ranking::new(program.n_rules()),
        }
    }

    /// The active set A(s) of the last decision: bit `r` is rule `r`.
    pub fn active(&self) -> &[u64] {
        &self.active
    }

    /// The rules of the active set, ascending.
    pub fn active_rules(&self) -> impl Iterator<Item = usize> + '_ {
        bitset::ones(&self.active)
    }

    /// Whether rule `rule` was in the active set.
    pub fn is_active(&self, rule: usize) -> bool {
        bitset::contains(&self.active, rule)
    }

    fn fits(&self, program: &Program) -> bool {
        self.active.len() == program.rule_words && self.satisfied.len() == program.group_words
    }
}

/// Computes the active set A(s) into `scratch` and returns it.
///
/// # Panics
/// If the percept does not have the program's numbers of sensors and track
/// attributes, or `scratch` was made for another program.
pub fn match_rules<'s>(
    program: &Program,
    percept: &Percept,
    scratch: &'s mut Scratch,
) -> &'s [u64] {
    assert!(
        percept.sensors.len() == program.n_sensors() && percept.stride() == program.n_track_attrs(),
        "the percept has {} sensors and {} track attributes, the program {} and {}",
        percept.sensors.len(),
        percept.stride(),
        program.n_sensors(),
        program.n_track_attrs()
    );
    assert!(
        scratch.fits(program),
        "the scratch was made for another program"
    );
    let table = &program.table;
    let active = &mut scratch.active;
    active.copy_from_slice(&program.valid);
    for c in &table.own {
        bitset::and_assign(active, c.bits_for(percept.sensors[c.feature as usize]));
    }
    if program.layers == 0 || bitset::is_empty(active) {
        return active;
    }

    let w = program.rule_words;
    for (j, (p, h)) in scratch
        .pending
        .iter_mut()
        .zip(&program.has_group)
        .enumerate()
    {
        *p = active[j % w] & h;
    }
    match program.group_words {
        1 => scan::<1>(
            program,
            percept,
            &mut scratch.pending,
            &mut scratch.satisfied,
            (1, 0),
        ),
        2 => scan::<2>(
            program,
            percept,
            &mut scratch.pending,
            &mut scratch.satisfied,
            (2, 0),
        ),
        4 => scan::<4>(
            program,
            percept,
            &mut scratch.pending,
            &mut scratch.satisfied,
            (4, 0),
        ),
        g => {
            for at in (0..g).step_by(8) {
                scan::<8>(
                    program,
                    percept,
                    &mut scratch.pending,
                    &mut scratch.satisfied,
                    (g, at),
                );
            }
        }
    }

    for k in 0..program.layers {
        let layer = k * w..(k + 1) * w;
        let parts = scratch.satisfied[layer.clone()]
            .iter()
            .zip(&program.has_group[layer.clone()])
            .zip(&program.negated[layer]);
        for (a, ((s, h), n)) in active.iter_mut().zip(parts) {
            // Rules without a group in this layer pass; others need their
            // group satisfied, or unsatisfied if negated.
            *a &= !h | (s ^ n);
        }
    }
    active
}

/// Finds the groups in words `at..at + W` of the group sets that some track
/// satisfies, among those `pending`, into `satisfied`; stops early once all
/// are. The sets live in registers: `W` is the width of the track columns'
/// cells (or a chunk of it), `width` the cells' stride (a constant once
/// inlined).
#[inline(always)]
fn scan<const W: usize>(
    program: &Program,
    percept: &Percept,
    pending: &mut [u64],
    satisfied: &mut [u64],
    (width, at): (usize, usize),
) {
    let columns = &program.table.track;
    let cell = |c: &crate::column::Column, i: usize| -> [u64; W] {
        let o = i * width + at;
        c.cells[o..o + W].try_into().expect("W words")
    };
    let mut todo: [u64; W] = pending[at..at + W].try_into().expect("W words");
    let mut found = [0u64; W];
    for t in 0..percept.n_tracks() {
        if todo == [0; W] {
            break;
        }
        let row = percept.track(t);
        let mut here = todo;
        for &i in &program.value_columns {
            let c = &columns[i];
            let bits = cell(c, c.locate_value(row[c.feature as usize]));
            for (h, b) in here.iter_mut().zip(bits) {
                *h &= b;
            }
        }
        for &i in &program.number_columns {
            let c = &columns[i];
            let bits = cell(c, c.locate_number(row[c.feature as usize]));
            for (h, b) in here.iter_mut().zip(bits) {
                *h &= b;
            }
        }
        for ((f, t), h) in found.iter_mut().zip(todo.iter_mut()).zip(here) {
            *f |= h;
            *t &= !h;
        }
    }
    satisfied[at..at + W].copy_from_slice(&found);
}

/// The rule to fire among `active`: the highest strength, ties drawn with
/// `rng` (only when there is a tie). `None` when `active` is empty.
/// [`decide`] fires the same rule, drawing the same number, from a ranking
/// of the strengths kept in its [`Scratch`].
pub fn fire<R: Rng + ?Sized>(strengths: &[f64], active: &[u64], rng: &mut R) -> Option<usize> {
    let key = |r: usize| key(strengths[r]);
    // Branch-free passes: the highest strength, then how many have it.
    let mut best = f64::NEG_INFINITY;
    for_each_one(active, |r| best = if key(r) > best { key(r) } else { best });
    let mut ties = 0;
    for_each_one(active, |r| ties += usize::from(key(r) == best));
    let pick = match ties {
        0 => return None,
        1 => 0,
        n => rng.random_range(0..n),
    };
    bitset::ones(active).filter(|&r| key(r) == best).nth(pick)
}

/// Calls `f` on each bit set, ascending.
#[inline]
fn for_each_one(set: &[u64], mut f: impl FnMut(usize)) {
    for (i, &word) in set.iter().enumerate() {
        let mut w = word;
        while w != 0 {
            f(i * 64 + w.trailing_zeros() as usize);
            w &= w - 1;
        }
    }
}

/// The first track of `percept` that satisfies rule `rule`'s witness group;
/// `None` if the rule has no witness group or no track satisfies it.
pub fn witness(program: &Program, rule: usize, percept: &Percept) -> Option<usize> {
    let bit = program.witness_group(rule)? * 64 * program.rule_words + rule;
    let at = program.witness_at[rule] as usize..program.witness_at[rule + 1] as usize;
    let columns = &program.witness_columns[at];
    (0..percept.n_tracks()).find(|&t| {
        let row = percept.track(t);
        columns.iter().all(|&i| {
            let c = &program.table.track[i as usize];
            bitset::contains(c.bits_for(row[c.feature as usize]), bit)
        })
    })
}

/// One decision: matches the rules, fires one, finds its witness. `None`
/// when no rule matches. `strengths` has one entry per rule (the program's
/// own, or the learner's copy). The active set is left in `scratch`.
///
/// # Panics
/// As [`match_rules`]; also if `strengths` does not have one entry per rule.
pub fn decide<R: Rng + ?Sized>(
    program: &Program,
    strengths: &[f64],
    percept: &Percept,
    rng: &mut R,
    scratch: &mut Scratch,
) -> Option<Decision> {
    assert_eq!(strengths.len(), program.n_rules(), "one strength per rule");
    match_rules(program, percept, scratch);
    scratch.ranking.refresh(strengths);
    let rule = scratch.ranking.fire(&scratch.active, rng)?;
    Some(Decision {
        rule,
        action: program.action(rule),
        witness: witness(program, rule, percept),
    })
}
