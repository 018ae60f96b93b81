//! Which tracks to perceive: a set of track kinds that makes some groups
//! hold and others not, and keeps a list of rules inactive.
//!
//! A state's tracks matter only through the groups they satisfy: a group
//! holds when some track satisfies it. So the question is one of cover:
//! choose kinds that avoid every forbidden group and together satisfy every
//! required one, within the number of tracks the state may have. A rule to
//! keep inactive adds a choice: forbid one of its `EXIST` groups, or require
//! one of its `NOT EXIST` groups; the search tries each in turn, and gives up
//! on a branch as soon as its cover fails.

use std::collections::HashMap;

use srm_runtime::bitset;

use super::space::TrackKind;
use super::{Budget, OutOfBudget};

/// How many tracks a state may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Count {
    Exactly(usize),
    AtLeast(usize),
}

impl Count {
    /// Whether a state needs at least one track.
    fn needs_one(self) -> bool {
        match self {
            Count::Exactly(n) | Count::AtLeast(n) => n > 0,
        }
    }

    /// The most distinct kinds a state may hold.
    fn most(self) -> usize {
        match self {
            Count::Exactly(n) => n,
            Count::AtLeast(_) => usize::MAX,
        }
    }
}

/// A condition's groups, by id: `EXIST` ones and `NOT EXIST` ones.
#[derive(Clone, Debug, Default)]
pub(super) struct Groups {
    pub exist: Vec<usize>,
    pub not: Vec<usize>,
}

impl Groups {
    /// Whether requiring `req` and forbidding `forb` already keeps a
    /// condition with these groups from holding.
    fn fails_under(&self, req: &[usize], forb: &[usize]) -> bool {
        self.exist.iter().any(|g| forb.contains(g)) || self.not.iter().any(|g| req.contains(g))
    }

    /// The ways left to make it fail, as (group, whether to forbid it):
    /// forbid an `EXIST` group that is not required, or require a `NOT
    /// EXIST` group that is not forbidden.
    fn ways(&self, req: &[usize], forb: &[usize]) -> Vec<(usize, bool)> {
        let forbid = self.exist.iter().filter(|g| !req.contains(g));
        let require = self.not.iter().filter(|g| !forb.contains(g));
        forbid
            .map(|&g| (g, true))
            .chain(require.map(|&g| (g, false)))
            .collect()
    }
}

/// The search over one set of track kinds.
pub(super) struct Search<'a> {
    pub kinds: &'a [TrackKind],
    pub budget: &'a mut Budget,
}

impl Search<'_> {
    /// Kinds of tracks (indices, without repeats) under which every group
    /// of `req` holds, none of `forb`, and none of the conditions `inactive`
    /// holds; `None` when there are none within `count`.
    pub fn tracks(
        &mut self,
        req: &mut Vec<usize>,
        forb: &mut Vec<usize>,
        inactive: &[&Groups],
        count: Count,
    ) -> Result<Option<Vec<usize>>, OutOfBudget> {
        self.budget.spend(1)?;
        let Some(cover) = self.cover(req, forb, count)? else {
            return Ok(None);
        };
        // The rule with the fewest ways to fail first: the narrowest branch.
        let next = inactive
            .iter()
            .filter(|g| !g.fails_under(req, forb))
            .min_by_key(|g| g.ways(req, forb).len());
        let Some(rule) = next else {
            return Ok(Some(cover));
        };
        for (g, forbid) in rule.ways(req, forb) {
            if forbid {
                forb.push(g)
            } else {
                req.push(g)
            }
            let found = self.tracks(req, forb, inactive, count);
            if forbid {
                forb.pop()
            } else {
                req.pop()
            };
            if let Some(kinds) = found? {
                return Ok(Some(kinds));
            }
        }
        Ok(None)
    }

    /// The fewest kinds that avoid `forb` and satisfy `req` together (one
    /// at least when `count` needs a track), if that many fit in `count`:
    /// a breadth-first search over the unions of the kinds' shares of `req`.
    fn cover(
        &mut self,
        req: &[usize],
        forb: &[usize],
        count: Count,
    ) -> Result<Option<Vec<usize>>, OutOfBudget> {
        let allowed = |k: &TrackKind| !forb.iter().any(|&g| bitset::contains(&k.sat, g));
        if req.is_empty() {
            return Ok(match count.needs_one() {
                false => Some(Vec::new()),
                true => self.kinds.iter().position(allowed).map(|k| vec![k]),
            });
        }
        if req.len() > 64 {
            return Err(OutOfBudget);
        }
        let full = u64::MAX >> (64 - req.len());
        // Each allowed kind's share of `req`, leaving out shares within
        // another's: a cover never needs them.
        let mut shares: Vec<(u64, usize)> = Vec::new();
        for (k, kind) in self.kinds.iter().enumerate() {
            self.budget.spend(1)?;
            if !allowed(kind) {
                continue;
            }
            let share = req
                .iter()
                .enumerate()
                .filter(|&(_, &g)| bitset::contains(&kind.sat, g))
                .fold(0u64, |m, (b, _)| m | 1 << b);
            if share == 0 || shares.iter().any(|&(s, _)| s | share == s) {
                continue;
            }
            shares.retain(|&(s, _)| s | share != share);
            shares.push((share, k));
        }
        // union -> (the union it grew from, the kind added)
        let mut from: HashMap<u64, (u64, usize)> = HashMap::new();
        let mut frontier = vec![0u64];
        for _ in 0..count.most().min(req.len()) {
            let mut next = Vec::new();
            for &union in &frontier {
                for &(share, k) in &shares {
                    self.budget.spend(1)?;
                    let grown = union | share;
                    if grown == union || from.contains_key(&grown) {
                        continue;
                    }
                    from.insert(grown, (union, k));
                    if grown == full {
                        let mut kinds = Vec::new();
                        let mut at = full;
                        while at != 0 {
                            let (prev, k) = from[&at];
                            kinds.push(k);
                            at = prev;
                        }
                        kinds.reverse();
                        return Ok(Some(kinds));
                    }
                    next.push(grown);
                }
            }
            frontier = next;
        }
        Ok(None)
    }
}
