//! The Evaluator (section 4.4): which targets are detected and cleared, and
//! the team reward of equation (2).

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

/// Tracks every target's state during an episode.
#[derive(Clone, Debug, Default)]
pub struct Evaluator {
    pub detected: Vec<bool>,
    pub cleared: Vec<bool>,
    /// Per target, the step in which it was first detected, if it was.
    pub detected_at: Vec<Option<usize>>,
    /// Per target, the step in which it was cleared, if it was.
    pub cleared_at: Vec<Option<usize>>,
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
        self.n_detected = 0;
        self.n_cleared = 0;
    }

    /// A fiducial sensed target `k` in step `t`.
    pub fn detect(&mut self, k: usize, t: usize) {
        if !self.detected[k] {
            self.detected[k] = true;
            self.detected_at[k] = Some(t);
            self.n_detected += 1;
        }
    }

    /// Target `k` was consumed (and so detected) in step `t`; `false` if it
    /// already was.
    pub fn clear(&mut self, k: usize, t: usize) -> bool {
        if self.cleared[k] {
            return false;
        }
        self.detect(k, t);
        self.cleared[k] = true;
        self.cleared_at[k] = Some(t);
        self.n_cleared += 1;
        true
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
        e.detect(0, 4);
        e.detect(0, 9);
        assert!(e.clear(1, 7));
        assert!(!e.clear(1, 8));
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
    }
}
