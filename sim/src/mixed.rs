//! Mixed teams: some robots run other rules than the rest, as a fleet part
//! way through an update does, or a team of two roles.

use rand_chacha::ChaCha8Rng;
use srm_runtime::Percept;

use crate::action::Command;
use crate::control::Controller;

/// Which of `robots` robots are the `k` others (`k` at most `robots`),
/// spread evenly over the indices: robot `i` is one when
/// `⌊(i + 1) k / robots⌋ > ⌊i k / robots⌋`, so 3 of 10 are robots 3, 6, 9.
pub fn spread(robots: usize, k: usize) -> Vec<bool> {
    let k = k.min(robots);
    (0..robots)
        .map(|i| (i + 1) * k / robots > i * k / robots)
        .collect()
}

/// A [`Controller`] that asks `others` for the robots `is_other` marks and
/// `team` for the rest; each sees the robot's own index, step and stream.
pub struct Mixed<'c> {
    team: &'c mut dyn Controller,
    others: &'c mut dyn Controller,
    is_other: &'c [bool],
}

impl<'c> Mixed<'c> {
    /// The team of `team`'s robots and `others`' (by `is_other`; robots
    /// beyond it are `team`'s).
    pub fn new(
        team: &'c mut dyn Controller,
        others: &'c mut dyn Controller,
        is_other: &'c [bool],
    ) -> Self {
        Mixed {
            team,
            others,
            is_other,
        }
    }
}

impl Controller for Mixed<'_> {
    fn decide(
        &mut self,
        robot: usize,
        t: usize,
        percept: &Percept,
        rng: &mut ChaCha8Rng,
    ) -> Option<Command> {
        if self.is_other.get(robot).copied().unwrap_or(false) {
            self.others.decide(robot, t, percept, rng)
        } else {
            self.team.decide(robot, t, percept, rng)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::ActionKind;
    use crate::control::Constant;

    #[test]
    fn the_others_are_spread_over_the_team() {
        let marked = |n, k| -> Vec<usize> {
            (spread(n, k).iter().enumerate())
                .filter_map(|(i, &o)| o.then_some(i))
                .collect()
        };
        assert_eq!(marked(10, 3), [3, 6, 9]);
        assert_eq!(marked(10, 5), [1, 3, 5, 7, 9]);
        assert_eq!(marked(4, 1), [3]);
        assert_eq!(marked(5, 0), [0usize; 0]);
        assert_eq!(marked(3, 7), [0, 1, 2], "at most every robot");
        for n in 1..40 {
            for k in 0..=n {
                assert_eq!(marked(n, k).len(), k, "{k} of {n}");
            }
        }
    }

    #[test]
    fn each_robot_is_asked_of_its_own_controller() {
        let mut stop = Constant(None);
        let mut go = Constant(Some(ActionKind::ConsumeTarget));
        let is_other = [false, true];
        let mut mixed = Mixed::new(&mut stop, &mut go, &is_other);
        let percept = Percept::new(3, 4, 4);
        let mut rng = <ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0);
        let asked: Vec<bool> = (0..3)
            .map(|robot| mixed.decide(robot, 0, &percept, &mut rng).is_some())
            .collect();
        assert_eq!(asked, [false, true, false], "robot 2 is beyond: the team's");
    }
}
