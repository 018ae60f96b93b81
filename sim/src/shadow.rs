//! Two rulebases on the same percepts: one drives the robots, the other is
//! asked each step what it would have done, with the same random draw, and
//! the two decisions are tallied. The episode is exactly the driver's
//! alone: the shadow draws from a copy of the robot's stream.

use rand_chacha::ChaCha8Rng;
use srm_runtime::Percept;

use crate::action::Command;
use crate::control::Controller;
use crate::rules::RuleController;

/// How the decisions of a driving and a shadowing rulebase compare, over
/// robot-steps.
#[derive(Clone, Debug, PartialEq, Eq)]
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
    /// Per (driver's rule, shadow's rule), row-major: robot-steps in which
    /// they asked for different things.
    differ: Vec<u64>,
}

/// A cell of [`Tally::differences`]: the rule each fired (`None`: none) and
/// in how many robot-steps they differed so.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Difference {
    pub driver: Option<usize>,
    pub shadow: Option<usize>,
    pub steps: u64,
}

impl Tally {
    /// An empty tally for rulebases of these sizes.
    pub fn new(driver_rules: usize, shadow_rules: usize) -> Tally {
        Tally {
            driver_rules,
            shadow_rules,
            steps: 0,
            same: 0,
            differ: vec![0; (driver_rules + 1) * (shadow_rules + 1)],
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

    fn cell(&self, driver: Option<usize>, shadow: Option<usize>) -> usize {
        driver.unwrap_or(self.driver_rules) * (self.shadow_rules + 1)
            + shadow.unwrap_or(self.shadow_rules)
    }

    fn count(&mut self, driver: Option<usize>, shadow: Option<usize>, same: bool) {
        self.steps += 1;
        if same {
            self.same += 1;
        } else {
            let k = self.cell(driver, shadow);
            self.differ[k] += 1;
        }
    }

    /// Adds `other`, a tally of the same rulebases, to this one.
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
        self.differ
            .iter_mut()
            .zip(&other.differ)
            .for_each(|(a, b)| *a += b);
    }

    /// The pairs of rules that differed, most robot-steps first (ties by
    /// the driver's rule, then the shadow's, none last).
    pub fn differences(&self) -> Vec<Difference> {
        let rule = |k: usize, n: usize| (k < n).then_some(k);
        let mut out: Vec<Difference> = self
            .differ
            .iter()
            .enumerate()
            .filter(|&(_, &steps)| steps > 0)
            .map(|(k, &steps)| Difference {
                driver: rule(k / (self.shadow_rules + 1), self.driver_rules),
                shadow: rule(k % (self.shadow_rules + 1), self.shadow_rules),
                steps,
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
    pub tally: Tally,
}

impl<'a> Shadow<'a> {
    /// Both controllers must be for the same robots.
    pub fn new(driver: RuleController<'a>, shadow: RuleController<'a>) -> Self {
        let tally = Tally::new(driver.n_rules(), shadow.n_rules());
        Shadow {
            driver,
            shadow,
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
        self.tally
            .count(rule(&self.driver, robot), rule(&self.shadow, robot), same);
        driven
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tallies_add_and_list_differences_most_first() {
        let mut a = Tally::new(2, 1);
        a.count(Some(0), Some(0), true);
        a.count(Some(1), None, false);
        a.count(None, Some(0), false);
        let mut b = Tally::new(2, 1);
        b.count(Some(1), None, false);
        let mut sum = a;
        sum.merge(&b);
        assert_eq!((sum.steps, sum.same), (4, 1));
        assert_eq!(sum.agreement(), 0.25);
        assert_eq!(Tally::new(2, 1).agreement(), 1.0);
        assert_eq!(
            sum.differences(),
            [
                Difference {
                    driver: Some(1),
                    shadow: None,
                    steps: 2
                },
                Difference {
                    driver: None,
                    shadow: Some(0),
                    steps: 1
                },
            ]
        );
    }
}
