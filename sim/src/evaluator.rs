//! The Evaluator (section 4.4): which targets are detected and cleared, and
//! by whom; the team reward of equation (2), and each robot's difference
//! reward (what the team would lose without its part).

/// The operational baseline: 70% of the targets cleared at `t_max` scores
/// `0.7 / 2 = 0.35` by equation (2).
pub const BASELINE: f64 = 0.35;

/// Equation (2) of the paper:
///
/// ```text
/// r = [(n_c + 0.5 n_d) / n_total] / [max(0.5 t_max, t) / (0.5 t_max)]
/// ```
///
/// `cleared` is n_c, `detected_only` is n_d (targets detected but not
/// cleared), `total` is n_total, `t` the steps taken and `t_max` the most
/// allowed. Finishing within half the time earns the full completeness
/// score; later, it is divided by `t / (0.5 t_max)`. With no targets, or
/// `t_max` 0, the reward is 0.
pub fn reward(cleared: usize, detected_only: usize, total: usize, t: usize, t_max: usize) -> f64 {
    if total == 0 || t_max == 0 {
        return 0.0;
    }
    let half = 0.5 * t_max as f64;
    let completeness = (cleared as f64 + 0.5 * detected_only as f64) / total as f64;
    completeness / (half.max(t as f64) / half)
}

/// How an episode went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// Targets cleared.
    pub cleared: usize,
    /// Targets detected, cleared ones included.
    pub detected: usize,
    pub total: usize,
    /// Steps taken: when the last target was cleared, else `t_max`.
    pub steps: usize,
    pub t_max: usize,
    /// Equation (2).
    pub reward: f64,
}

impl Outcome {
    pub fn new(cleared: usize, detected: usize, total: usize, steps: usize, t_max: usize) -> Self {
        let reward = reward(cleared, detected - cleared, total, steps, t_max);
        Outcome {
            cleared,
            detected,
            total,
            steps,
            t_max,
            reward,
        }
    }
}

/// What one robot did in an episode ([`Evaluator::robot_parts`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RobotPart {
    /// Targets it cleared.
    pub cleared: usize,
    /// Targets it detected before any other robot (in a step, robots count
    /// in their order).
    pub first_detected: usize,
    /// Targets no other robot detected.
    pub alone_detected: usize,
    /// Its difference reward: equation (2) less what it would be without
    /// the robot's part.
    pub difference: f64,
}

/// Tracks every target's state during an episode.
#[derive(Clone, Debug, Default)]
pub struct Evaluator {
    pub detected: Vec<bool>,
    pub cleared: Vec<bool>,
    /// Per target, the step in which it was first detected, if it was.
    pub detected_at: Vec<Option<usize>>,
    /// Per target, the step in which it was cleared, if it was.
    pub cleared_at: Vec<Option<usize>>,
    /// Per target, the first two robots that detected it (the second
    /// another than the first), which is all a difference reward needs.
    detectors: Vec<[Option<u32>; 2]>,
    /// Per target, the robot that cleared it.
    cleared_by: Vec<Option<u32>>,
    n_detected: usize,
    n_cleared: usize,
}

impl Evaluator {
    pub fn new(targets: usize) -> Self {
        Evaluator {
            detected: vec![false; targets],
            cleared: vec![false; targets],
            detected_at: vec![None; targets],
            cleared_at: vec![None; targets],
            detectors: vec![[None; 2]; targets],
            cleared_by: vec![None; targets],
            n_detected: 0,
            n_cleared: 0,
        }
    }

    /// Forgets everything, for the next episode.
    pub fn reset(&mut self) {
        self.detected.fill(false);
        self.cleared.fill(false);
        self.detected_at.fill(None);
        self.cleared_at.fill(None);
        self.detectors.fill([None; 2]);
        self.cleared_by.fill(None);
        self.n_detected = 0;
        self.n_cleared = 0;
    }

    /// Robot `robot`'s fiducial sensed target `k` in step `t`.
    pub fn detect(&mut self, k: usize, robot: usize, t: usize) {
        if !self.detected[k] {
            self.detected[k] = true;
            self.detected_at[k] = Some(t);
            self.n_detected += 1;
        }
        let who = Some(robot as u32);
        match &mut self.detectors[k] {
            [first @ None, _] => *first = who,
            [Some(first), second @ None] if *first != robot as u32 => *second = who,
            _ => {}
        }
    }

    /// Robot `robot` consumed target `k` (and so detected it) in step `t`;
    /// `false` if it was already cleared.
    pub fn clear(&mut self, k: usize, robot: usize, t: usize) -> bool {
        if self.cleared[k] {
            return false;
        }
        self.detect(k, robot, t);
        self.cleared[k] = true;
        self.cleared_at[k] = Some(t);
        self.cleared_by[k] = Some(robot as u32);
        self.n_cleared += 1;
        true
    }

    /// What each of `robots` robots did, after `t` steps of at most
    /// `t_max`: the targets it cleared, first detected and alone detected,
    /// and its difference reward `r - r_without`. `r` is equation (2) for
    /// the episode, `r_without` equation (2) for it without the robot's
    /// part, that is with the targets it cleared not cleared, those only it
    /// detected not detected and, if it cleared any, the team not done
    /// before `t_max` (its time without them is unknown; `t_max` is the
    /// time of a team that does not finish). So a robot is credited with
    /// what the others did not do too; a target several robots saw credits
    /// none of them for its detection. Each difference is in `[0, r]`.
    pub fn robot_parts(&self, robots: usize, t: usize, t_max: usize) -> Vec<RobotPart> {
        let mut parts = vec![RobotPart::default(); robots];
        let robot = |who: Option<u32>| who.map(|i| i as usize).filter(|&i| i < robots);
        for (by, d) in self.cleared_by.iter().zip(&self.detectors) {
            if let Some(i) = robot(*by) {
                parts[i].cleared += 1;
            }
            if let Some(i) = robot(d[0]) {
                parts[i].first_detected += 1;
                parts[i].alone_detected += usize::from(d[1].is_none());
            }
        }
        let total = self.cleared.len();
        let r = reward(
            self.n_cleared,
            self.n_detected - self.n_cleared,
            total,
            t,
            t_max,
        );
        for part in &mut parts {
            let n_c = self.n_cleared - part.cleared;
            let n_d = self.n_detected - part.alone_detected;
            let t = if part.cleared > 0 { t_max.max(t) } else { t };
            part.difference = r - reward(n_c, n_d - n_c, total, t, t_max);
        }
        parts
    }

    pub fn n_detected(&self) -> usize {
        self.n_detected
    }

    pub fn n_cleared(&self) -> usize {
        self.n_cleared
    }

    pub fn all_cleared(&self) -> bool {
        self.n_cleared == self.cleared.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Any detections and clearings of robots 0 to 3 of a team of 5,
        /// at any time: each difference reward is in [0, r], and robot 4,
        /// which did nothing, is credited with nothing.
        #[test]
        fn difference_rewards_lie_between_nothing_and_the_team_s(
            events in proptest::collection::vec((0usize..6, 0usize..4, any::<bool>()), 0..40),
            t in 0usize..200,
        ) {
            let mut e = Evaluator::new(6);
            for (k, robot, clears) in events {
                if clears {
                    e.clear(k, robot, t);
                } else {
                    e.detect(k, robot, t);
                }
            }
            let r = reward(e.n_cleared(), e.n_detected() - e.n_cleared(), 6, t, 100);
            let parts = e.robot_parts(5, t, 100);
            prop_assert!(parts.iter().all(|p| (0.0..=r).contains(&p.difference)), "{parts:?} of {r}");
            prop_assert_eq!(parts[4], RobotPart::default());
            let cleared: usize = parts.iter().map(|p| p.cleared).sum();
            let first: usize = parts.iter().map(|p| p.first_detected).sum();
            prop_assert_eq!((cleared, first), (e.n_cleared(), e.n_detected()));
        }
    }

    #[test]
    fn equation_2_within_half_the_time_is_completeness_alone() {
        assert_eq!(reward(10, 0, 10, 1, 1000), 1.0);
        assert_eq!(reward(10, 0, 10, 500, 1000), 1.0);
        assert_eq!(reward(4, 2, 10, 300, 1000), 0.5);
        assert_eq!(reward(0, 0, 10, 200, 1000), 0.0);
    }

    #[test]
    fn equation_2_after_half_the_time_divides_by_the_overrun() {
        assert_eq!(reward(10, 0, 10, 1000, 1000), 0.5);
        assert_eq!(reward(10, 0, 10, 750, 1000), 1.0 / 1.5);
        assert_eq!(reward(6, 4, 10, 1000, 1000), 0.4);
        assert_eq!(reward(0, 10, 10, 1000, 1000), 0.25);
    }

    #[test]
    fn the_baseline_is_70_percent_cleared_at_t_max() {
        assert!((reward(7, 0, 10, 1000, 1000) - BASELINE).abs() < 1e-15);
        assert!((reward(21, 0, 30, 1000, 1000) - BASELINE).abs() < 1e-15);
    }

    #[test]
    fn degenerate_inputs_give_zero() {
        assert_eq!(reward(0, 0, 0, 10, 1000), 0.0);
        assert_eq!(reward(1, 0, 1, 0, 0), 0.0);
    }

    #[test]
    fn the_evaluator_counts_detections_and_clearances_once() {
        let mut e = Evaluator::new(3);
        e.detect(0, 0, 4);
        e.detect(0, 1, 9);
        assert!(e.clear(1, 0, 7));
        assert!(!e.clear(1, 1, 8));
        assert_eq!((e.n_detected(), e.n_cleared()), (2, 1));
        // The first step of each counts.
        assert_eq!(e.detected_at, [Some(4), Some(7), None]);
        assert_eq!(e.cleared_at, [None, Some(7), None]);
        let o = Outcome::new(e.n_cleared(), e.n_detected(), 3, 1000, 1000);
        assert_eq!(o.reward, reward(1, 1, 3, 1000, 1000));
        e.reset();
        assert_eq!(
            (e.n_detected(), e.n_cleared(), e.all_cleared()),
            (0, 0, false)
        );
        assert_eq!(e.detected_at, [None; 3]);
        assert_eq!(e.robot_parts(2, 1000, 1000), [RobotPart::default(); 2]);
    }

    #[test]
    fn a_robot_is_credited_with_what_only_it_did() {
        let mut e = Evaluator::new(4);
        assert!(e.clear(0, 0, 10));
        e.detect(1, 1, 20);
        e.detect(2, 0, 30);
        e.detect(2, 1, 31);
        e.detect(2, 0, 32);
        // r = (1 + 0.5 * 2) / 4 / 2 = 0.25. Without robot 0, target 0 is
        // neither cleared nor detected: (0 + 0.5 * 2) / 4 / 2 = 0.125.
        // Without robot 1, target 1 is not detected: (1 + 0.5) / 4 / 2.
        // Target 2 both saw: neither is credited with it.
        let parts = e.robot_parts(3, 100, 100);
        let differences: Vec<f64> = parts.iter().map(|p| p.difference).collect();
        assert_eq!(differences, [0.125, 0.0625, 0.0]);
        let counts = |p: &RobotPart| (p.cleared, p.first_detected, p.alone_detected);
        assert_eq!(counts(&parts[0]), (1, 2, 1));
        assert_eq!(counts(&parts[1]), (0, 1, 1));
        assert_eq!(counts(&parts[2]), (0, 0, 0));
    }

    #[test]
    fn clearing_a_target_of_a_team_that_finished_early_is_credited_with_its_time() {
        let mut e = Evaluator::new(2);
        e.detect(0, 1, 5);
        assert!(e.clear(0, 0, 10));
        assert!(e.clear(1, 0, 30));
        // r = 1 at step 30 of 100. Without robot 0 nothing is cleared and
        // the team runs to t_max: target 0 robot 1 saw, 0.5 / 2 / 2.
        let parts = e.robot_parts(2, 30, 100);
        assert_eq!((parts[0].difference, parts[1].difference), (0.875, 0.0));
        assert_eq!((parts[0].cleared, parts[1].first_detected), (2, 1));
    }
}
