//! Two rulebases on the same percepts: one drives the robots, the other is
//! asked each step what it would have done, with the same random draw, and
//! the two decisions are tallied, with the first moment each pair of rules
//! differed. The episode is exactly the driver's alone: the shadow draws
//! from a copy of the robot's stream.

use std::collections::BTreeMap;

use rand_chacha::ChaCha8Rng;
use srm_runtime::Percept;

use crate::action::Command;
use crate::control::Controller;
use crate::rules::RuleController;

/// How the decisions of a driving and a shadowing rulebase compare, over
/// robot-steps.
#[derive(Clone, Debug, PartialEq)]
pub struct Tally {
    /// Rules of the driver and of the shadow; index `n` stands for "no rule
    /// fired".
    driver_rules: usize,
    shadow_rules: usize,
    /// Robot-steps decided.
    pub steps: u64,
    /// Robot-steps in which both asked for the same thing
    /// ([`Command::does_as`]), standing still included.
    pub same: u64,
    /// Per (driver's rule, shadow's rule) that asked for different things:
    /// in how many robot-steps, and the first. Only pairs seen are kept, so
    /// the memory grows with the pairs, not with the rulebases' sizes.
    differ: BTreeMap<(usize, usize), Cell>,
}

/// A pair of rules that differed: how often, and first where.
#[derive(Clone, Debug, PartialEq)]
struct Cell {
    steps: u64,
    first: Moment,
}

/// A robot-step: the episode (the caller's number for it), the robot, the
/// step, and what the robot perceived.
#[derive(Clone, Debug, PartialEq)]
pub struct Moment {
    pub episode: usize,
    pub robot: usize,
    pub step: usize,
    pub percept: Percept,
}

/// An entry of [`Tally::differences`]: the rule each fired (`None`: none),
/// in how many robot-steps they differed so, and the first of those.
#[derive(Clone, Debug, PartialEq)]
pub struct Difference<'t> {
    pub driver: Option<usize>,
    pub shadow: Option<usize>,
    pub steps: u64,
    pub first: &'t Moment,
}

impl Tally {
    /// An empty tally for rulebases of these sizes.
    pub fn new(driver_rules: usize, shadow_rules: usize) -> Tally {
        Tally {
            driver_rules,
            shadow_rules,
            steps: 0,
            same: 0,
            differ: BTreeMap::new(),
        }
    }

    /// The share of robot-steps in which both asked for the same thing (1
    /// when none were decided).
    pub fn agreement(&self) -> f64 {
        if self.steps == 0 {
            1.0
        } else {
            self.same as f64 / self.steps as f64
        }
    }

    /// Counts a robot-step; `at` gives the moment, asked for (and its
    /// percept copied) only the first time a pair of rules differs.
    fn count(
        &mut self,
        driver: Option<usize>,
        shadow: Option<usize>,
        same: bool,
        at: impl FnOnce() -> Moment,
    ) {
        self.steps += 1;
        if same {
            self.same += 1;
            return;
        }
        let key = (
            driver.unwrap_or(self.driver_rules),
            shadow.unwrap_or(self.shadow_rules),
        );
        self.differ
            .entry(key)
            .or_insert_with(|| Cell {
                steps: 0,
                first: at(),
            })
            .steps += 1;
    }

    /// Adds `other`, a tally of the same rulebases, to this one; of two
    /// first moments, this one's is kept (merge in episode order).
    ///
    /// # Panics
    /// If it is of rulebases of other sizes.
    pub fn merge(&mut self, other: &Tally) {
        assert_eq!(
            (self.driver_rules, self.shadow_rules),
            (other.driver_rules, other.shadow_rules),
            "tallies of other rulebases"
        );
        self.steps += other.steps;
        self.same += other.same;
        for (key, cell) in &other.differ {
            self.differ
                .entry(*key)
                .or_insert_with(|| Cell {
                    steps: 0,
                    first: cell.first.clone(),
                })
                .steps += cell.steps;
        }
    }

    /// The pairs of rules that differed, most robot-steps first (ties by
    /// the driver's rule, then the shadow's, none last).
    pub fn differences(&self) -> Vec<Difference<'_>> {
        let rule = |k: usize, n: usize| (k < n).then_some(k);
        let mut out: Vec<Difference> = self
            .differ
            .iter()
            .map(|(&(d, s), cell)| Difference {
                driver: rule(d, self.driver_rules),
                shadow: rule(s, self.shadow_rules),
                steps: cell.steps,
                first: &cell.first,
            })
            .collect();
        out.sort_by_key(|d| std::cmp::Reverse(d.steps));
        out
    }
}

/// A [`Controller`] that lets `driver` decide and asks `shadow` too.
pub struct Shadow<'a> {
    driver: RuleController<'a>,
    shadow: RuleController<'a>,
    /// The caller's number for the episode, kept in the moments.
    episode: usize,
    pub tally: Tally,
}

impl<'a> Shadow<'a> {
    /// Both controllers must be for the same robots; `episode` is the
    /// caller's number for the episode, kept in the tally's moments.
    pub fn new(driver: RuleController<'a>, shadow: RuleController<'a>, episode: usize) -> Self {
        let tally = Tally::new(driver.n_rules(), shadow.n_rules());
        Shadow {
            driver,
            shadow,
            episode,
            tally,
        }
    }
}

impl Controller for Shadow<'_> {
    fn decide(
        &mut self,
        robot: usize,
        t: usize,
        percept: &Percept,
        rng: &mut ChaCha8Rng,
    ) -> Option<Command> {
        let mut twin = rng.clone();
        let driven = self.driver.decide(robot, t, percept, rng);
        let asked = self.shadow.decide(robot, t, percept, &mut twin);
        let same = match (&driven, &asked) {
            (Some(a), Some(b)) => a.does_as(b, percept),
            (None, None) => true,
            _ => false,
        };
        let rule = |c: &RuleController, robot| c.last_decision(robot).map(|d| d.rule);
        let episode = self.episode;
        self.tally.count(
            rule(&self.driver, robot),
            rule(&self.shadow, robot),
            same,
            || Moment {
                episode,
                robot,
                step: t,
                percept: percept.clone(),
            },
        );
        driven
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tallies_add_and_list_differences_most_first() {
        let at = |episode: usize, step: usize| {
            move || Moment {
                episode,
                robot: 0,
                step,
                percept: Percept::new(1, 1, 1),
            }
        };
        let mut a = Tally::new(2, 1);
        a.count(Some(0), Some(0), true, at(0, 0));
        a.count(Some(1), None, false, at(0, 1));
        a.count(None, Some(0), false, at(0, 2));
        let mut b = Tally::new(2, 1);
        b.count(Some(1), None, false, at(1, 0));
        b.count(Some(0), None, false, at(1, 1));
        let mut sum = a;
        sum.merge(&b);
        assert_eq!((sum.steps, sum.same), (5, 1));
        assert_eq!(sum.agreement(), 0.2);
        assert_eq!(Tally::new(2, 1).agreement(), 1.0);
        let d = sum.differences();
        let brief: Vec<_> = d
            .iter()
            .map(|d| (d.driver, d.shadow, d.steps, d.first.episode, d.first.step))
            .collect();
        assert_eq!(
            brief,
            [
                (Some(1), None, 2, 0, 1),
                (Some(0), None, 1, 1, 1),
                (None, Some(0), 1, 0, 2),
            ],
            "most first, ties by rule; the first moment of the earlier episode"
        );
    }

    #[test]
    fn a_tally_holds_only_the_pairs_seen() {
        // A matrix of every pair of a million rules each would be 10^12 cells.
        let mut t = Tally::new(1 << 20, 1 << 20);
        let at = || Moment {
            episode: 0,
            robot: 0,
            step: 0,
            percept: Percept::new(1, 1, 1),
        };
        t.count(Some(1 << 19), None, false, at);
        t.count(Some(1 << 19), None, false, at);
        t.count(None, Some(7), false, at);
        let d = t.differences();
        assert_eq!(d.len(), 2);
        assert_eq!(
            (d[0].driver, d[0].shadow, d[0].steps),
            (Some(1 << 19), None, 2)
        );
    }
}
