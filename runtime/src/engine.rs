//! The interpreter: one decision per robot per time step (section 4.2 of
//! the paper).
//!
//! 1. **Match.** The active set A(s) starts as every rule and is ANDed with
//!    the cell of each own-sensor column. For the track groups of the rules
//!    still active, each track ANDs the cells of its attribute values into a
//!    set of the groups it satisfies, and the sets of all tracks are ORed
//!    (the track scan, `scan/`; skipped when there is no track). A rule then
//!    holds when each of its `EXIST` groups is satisfied and none of its
//!    `NOT EXIST` groups is.
//! 2. **Fire.** The active rule of highest strength fires. When several
//!    share the highest strength, one of them is drawn uniformly with the
//!    caller's RNG: the RNG is used only then (one `random_range` call), so a
//!    rulebase without ties never advances it. A NaN strength counts as -∞.
//!    [`decide`] fires by the strengths the [`Scratch`] holds, ranked when
//!    they are set ([`Scratch::set_strengths`]; the program's own at first),
//!    so that a decision does not look at every strength; [`fire`] is the
//!    same choice in one pass over the active set.
//! 3. **Witness.** The fired rule's witness is the first track, in percept
//!    order, that satisfies its witness group. Percepts list tracks nearest
//!    first, so the witness is the nearest such track. The scan records
//!    which groups each track was the first to satisfy, so [`decide`] reads
//!    the witness off it (looking up tracks beyond the first 32 if needed).
//!
//! Everything works in a [`Scratch`] made once per program and robot:
//! a decision allocates nothing. Cell look-ups do not branch on the values
//! (`column.rs`), so unpredictable percepts cost no mispredictions there.

use alloc::{vec, vec::Vec};
use rand::Rng;

use crate::Percept;
use crate::bitset;
use crate::program::Program;
use crate::ranking::{Ranking, key};
use crate::scan;

/// One robot's working memory for one program.
#[derive(Clone, Debug)]
pub struct Scratch {
    active: Vec<u64>,
    /// Groups satisfied by some track.
    satisfied: Vec<u64>,
    /// Groups that matter (those of rules still active).
    pending: Vec<u64>,
    /// The track scan's own memory.
    scan: scan::Memory,
    /// The rules by the strengths decisions fire by.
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
    /// Working memory sized for `program`, firing by its own strengths.
    pub fn new(program: &Program) -> Scratch {
        let groups = program.groups.words;
        let mut ranking = Ranking::new(program.n_rules());
        ranking.refresh(program.strengths());
        Scratch {
            active: vec![0; program.rule_words],
            satisfied: vec![0; groups],
            pending: vec![0; groups],
            scan: scan::Memory::new(program),
            ranking,
        }
    }

    /// Makes decisions fire by `strengths` (one per rule, copied), e.g.
    /// after reinforcement learning changed them: the program stays as it
    /// is. Ranks them again only if they differ from the ones held; allocates
    /// nothing.
    ///
    /// # Panics
    /// If `strengths` does not have one entry per rule of the program the
    /// scratch was made for.
    pub fn set_strengths(&mut self, strengths: &[f64]) {
        assert_eq!(
            strengths.len(),
            self.ranking.capacity(),
            "one strength per rule"
        );
        self.ranking.refresh(strengths);
    }

    /// The strengths decisions fire by, one per rule.
    pub fn strengths(&self) -> &[f64] {
        self.ranking.strengths()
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
        self.active.len() == program.rule_words
            && self.ranking.capacity() == program.n_rules()
            && self.satisfied.len() == program.groups.words
            && self.scan.fits(program)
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
    let active = &mut scratch.active;
    own_sensors(program, &percept.sensors, active);
    scratch.scan.clear();
    let layout = program.groups;
    if layout.layers == 0 || bitset::is_empty(active) {
        return active;
    }

    let w = program.rule_words;
    if percept.n_tracks() == 0 {
        // No track satisfies any group.
        keep_holding(program, active, |_, _| 0);
        return active;
    }
    scratch.pending.fill(0);
    for k in 0..layout.layers {
        for (i, (a, h)) in active.iter().zip(&program.has_group[k * w..]).enumerate() {
            bitset::or_word_at(&mut scratch.pending, layout.bit(64 * i, k), a & h);
        }
    }
    scan::tracks(
        program,
        percept,
        &scratch.pending,
        &mut scratch.satisfied,
        &mut scratch.scan,
    );
    let satisfied = &scratch.satisfied;
    keep_holding(program, active, |k, i| {
        bitset::word_at(satisfied, layout.bit(64 * i, k))
    });
    active
}

/// Keeps in `active` the rules whose track groups hold, given word `i` (rules
/// `64 i..`) of the groups of layer `k` that some track satisfies as
/// `satisfied(k, i)`: each `EXIST` group satisfied, no `NOT EXIST` one.
#[inline(always)]
fn keep_holding(program: &Program, active: &mut [u64], satisfied: impl Fn(usize, usize) -> u64) {
    let w = program.rule_words;
    if let [a] = active {
        // Up to 64 rules: one word, in a register.
        for k in 0..program.groups.layers {
            *a &= !program.has_group[k] | (satisfied(k, 0) ^ program.negated[k]);
        }
        return;
    }
    for k in 0..program.groups.layers {
        let layer = k * w..(k + 1) * w;
        let parts = program.has_group[layer.clone()]
            .iter()
            .zip(&program.negated[layer]);
        for (i, (a, (h, n))) in active.iter_mut().zip(parts).enumerate() {
            // Rules without a group in this layer pass; others need their
            // group satisfied, or unsatisfied if negated.
            *a &= !h | (satisfied(k, i) ^ n);
        }
    }
}

/// `active` = the rules whose own-sensor tests hold.
#[inline(always)]
fn own_sensors(program: &Program, sensors: &[f64], active: &mut [u64]) {
    let columns = &program.table.own;
    if let [word] = active {
        // Up to 64 rules: one word, in a register.
        let mut a = program.valid[0];
        for c in columns {
            a &= c.cells[c.locate(sensors[c.feature as usize])];
        }
        *word = a;
    } else {
        active.copy_from_slice(&program.valid);
        for c in columns {
            bitset::and_assign(active, c.bits_for(sensors[c.feature as usize]));
        }
    }
}

/// The rule to fire among `active`: the highest strength, ties drawn with
/// `rng` (only when there is a tie). `None` when `active` is empty.
/// [`decide`] fires the same rule, drawing the same number, from the
/// ranking of the strengths its [`Scratch`] holds.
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
    witness_from(program, rule, percept, 0)
}

/// [`witness`] among the tracks from `from` on.
fn witness_from(program: &Program, rule: usize, percept: &Percept, from: usize) -> Option<usize> {
    let bit = program.groups.bit(rule, program.witness_group(rule)?);
    let at = program.witness_at[rule] as usize..program.witness_at[rule + 1] as usize;
    let columns = &program.witness_columns[at];
    (from..percept.n_tracks()).find(|&t| {
        let row = percept.track(t);
        columns.iter().all(|&i| {
            let c = &program.table.track[i as usize];
            bitset::contains(c.bits_for(row[c.feature as usize]), bit)
        })
    })
}

/// The witness of `rule`, which the last match found active, read off the
/// scan: the first kept track that satisfied its witness group (the rule
/// was active before the scan, so its groups were pending), else the first
/// later one.
fn scanned_witness(
    program: &Program,
    scratch: &Scratch,
    rule: usize,
    percept: &Percept,
) -> Option<usize> {
    let bit = program.groups.bit(rule, program.witness_group(rule)?);
    let kept = scratch.scan.kept();
    (0..kept)
        .find(|&t| scratch.scan.satisfies(t, bit))
        .or_else(|| witness_from(program, rule, percept, kept))
}

/// One decision: matches the rules, fires one by the strengths `scratch`
/// holds ([`Scratch::set_strengths`]), finds its witness. `None` when no
/// rule matches. The active set is left in `scratch`.
///
/// # Panics
/// As [`match_rules`].
pub fn decide<R: Rng + ?Sized>(
    program: &Program,
    percept: &Percept,
    rng: &mut R,
    scratch: &mut Scratch,
) -> Option<Decision> {
    match_rules(program, percept, scratch);
    let rule = scratch.ranking.fire(&scratch.active, rng)?;
    Some(Decision {
        rule,
        action: program.action(rule),
        witness: scanned_witness(program, scratch, rule, percept),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::{GroupSpec, RuleSpec, Set, TestSpec};
    use crate::program::{ActionInfo, FeatureInfo, Signature};

    /// One sensor-free signature: tracks of `Range` (a number) and `Kind`.
    fn signature() -> Signature {
        Signature {
            sensors: vec![],
            track_attrs: vec![
                FeatureInfo {
                    name: "Range".into(),
                    values: vec![],
                },
                FeatureInfo {
                    name: "Kind".into(),
                    values: vec!["A".into(), "B".into()],
                },
            ],
            actions: vec![ActionInfo {
                name: "Go".into(),
                params: vec![],
            }],
        }
    }

    /// A group no track satisfies, or `NOT EXIST` of it, then the witness
    /// group `EXIST (Range = [r, r + 0.5], Kind = kind)`; strength `r`.
    fn rule(r: usize, kind: u64, first_negated: bool) -> RuleSpec {
        let range = |lo: f64| TestSpec {
            feature: 0,
            set: Set::Range {
                lo,
                lo_closed: true,
                hi: lo + 0.5,
                hi_closed: true,
            },
        };
        let kind = TestSpec {
            feature: 1,
            set: Set::Members(kind),
        };
        RuleSpec {
            name: format!("R{r}"),
            strength: r as f64,
            action: 0,
            params: vec![],
            own: vec![],
            groups: vec![
                GroupSpec {
                    negated: first_negated,
                    tests: vec![range(-10.0)],
                },
                GroupSpec {
                    negated: false,
                    tests: vec![range(r as f64), kind],
                },
            ],
            witness: Some(1),
        }
    }

    /// Beyond the tracks whose scan is kept, and with group sets scanned in
    /// chunks of 8 words (300 rules of 2 groups: layers of 5 words; the
    /// witness groups of rules 192 on are in the second chunk), the
    /// witness is still the first track satisfying the witness group.
    #[test]
    fn witnesses_beyond_the_kept_tracks_and_across_chunks() {
        let rules: Vec<RuleSpec> = (0..300).map(|r| rule(r, 0b01, r % 2 == 0)).collect();
        let p = Program::build(1, signature(), &rules).unwrap();
        assert_eq!(p.groups.words, 10);
        let mut s = Scratch::new(&p);
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
        for (strongest, at) in [(298, 3), (298, 35), (150, 40), (2, 0)] {
            // Tracks 0..50 at ranges of rules that cannot fire (odd ones
            // need a group no track satisfies) or at `Kind = B`; the
            // strongest rule that can fire matches at track `at` and later.
            let mut view = Percept::new(0, 2, 50);
            for t in 0..50 {
                let kind = if t < at { 1.0 } else { 0.0 };
                view.push_track(&[strongest as f64 + 0.25, kind]);
            }
            let d = decide(&p, &view, &mut rng, &mut s).unwrap();
            assert_eq!((d.rule, d.witness), (strongest, Some(at)));
            assert_eq!(witness(&p, d.rule, &view), Some(at));
        }
    }
}
