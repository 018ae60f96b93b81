//! DistributeReward (LearnRules line 9): equation (1) of the paper,
//! `S ← S + η (r − S)`, for every rule in the episode's active sets (or,
//! with `rl.payoff = "fired"`, every rule that fired), `r` the team reward
//! of equation (2) or, with `rl.reward = "difference"`, the rule's robots'
//! own.

use crate::config::{Payoff, Reward};
use crate::evaluate::Evaluation;
use crate::rulebase::Rulebase;

/// Strengths are kept to six decimals, so that the printed rulebase is
/// both readable and exactly the one that was evaluated.
pub fn quantize(s: f64) -> f64 {
    (s * 1e6).round() / 1e6
}

/// What episode `e` pays each rule (by rule index), `None` for a rule it
/// does not pay: one never active (`Payoff::Active`) or never fired
/// (`Payoff::Fired`).
///
/// With the team reward every rule paid gets equation (2), `r`, as in the
/// paper. With difference rewards the team's `n r` is shared among its `n`
/// robots in proportion to their difference rewards `D_i`
/// ([`crate::evaluate::RobotShare::difference`]): robot `i` earns
/// `min(1, n r D_i / ΣD)`, or `r` if no robot has a part of its own
/// (`ΣD = 0`), and a rule gets the mean of its robots' payoffs weighted by
/// the steps it was paid for in each. An evaluation without robots pays no
/// rule.
pub fn payoffs(e: &Evaluation, payoff: Payoff, reward: Reward) -> Vec<Option<f64>> {
    let paid = payoff.steps(&e.active, &e.fired);
    match reward {
        Reward::Team => paid.iter().map(|&n| (n > 0).then_some(e.reward)).collect(),
        Reward::Difference => {
            let pot = e.robots.len() as f64 * e.reward;
            let parts: f64 = e.robots.iter().map(|r| r.difference).sum();
            let (mut sum, mut steps) = (vec![0.0; paid.len()], vec![0u64; paid.len()]);
            for robot in &e.robots {
                let earned = if parts > 0.0 {
                    (pot * robot.difference / parts).min(1.0)
                } else {
                    e.reward
                };
                let mine = payoff.steps(&robot.active, &robot.fired);
                for ((s, n), &k) in sum.iter_mut().zip(&mut steps).zip(mine) {
                    *s += k as f64 * earned;
                    *n += k;
                }
            }
            (sum.iter().zip(&steps))
                .map(|(&s, &n)| (n > 0).then(|| s / n as f64))
                .collect()
        }
    }
}

/// Moves the strength of every rule paid (per `payoffs`, by rule index, as
/// [`payoffs`] gives them) towards its payoff by equation (1).
///
/// With the team reward every rule paid receives the same payoff, so the
/// update keeps the order of rules that were active in the same episodes;
/// order changes come from rules active in different episodes.
pub fn distribute_reward(rb: &mut Rulebase, payoffs: &[Option<f64>], eta: f64) {
    for (rule, &payoff) in rb.rules.iter_mut().zip(payoffs) {
        if let Some(r) = payoff {
            let s = rule.strength + eta * (r - rule.strength);
            rule.strength = quantize(s.clamp(0.0, 1.0));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluate::RobotShare;

    /// Two rules of two robots: robot 0 did a third of the team's work
    /// (`D = 0.1` of `r = 0.3`), robot 1 nothing of its own.
    fn episode() -> Evaluation {
        Evaluation {
            reward: 0.3,
            active: vec![4, 6],
            fired: vec![0, 5],
            robots: vec![
                RobotShare {
                    difference: 0.1,
                    active: vec![4, 2],
                    fired: vec![0, 1],
                },
                RobotShare {
                    difference: 0.0,
                    active: vec![0, 4],
                    fired: vec![0, 4],
                },
            ],
            ..Evaluation::default()
        }
    }

    #[test]
    fn the_team_reward_pays_every_rule_paid_alike() {
        let e = episode();
        assert_eq!(
            payoffs(&e, Payoff::Active, Reward::Team),
            [Some(0.3), Some(0.3)]
        );
        assert_eq!(payoffs(&e, Payoff::Fired, Reward::Team), [None, Some(0.3)]);
    }

    #[test]
    fn difference_rewards_pay_a_rule_its_robots_share_by_its_steps() {
        let e = episode();
        // Robot 0 has all the parts, so all of 2 * 0.3; robot 1 nothing.
        let paid = payoffs(&e, Payoff::Active, Reward::Difference);
        assert_eq!(paid[0], Some(0.6));
        let second = paid[1].unwrap();
        assert!((second - 0.6 * 2.0 / 6.0).abs() < 1e-15, "{second}");
        let fired = payoffs(&e, Payoff::Fired, Reward::Difference);
        assert_eq!(fired[0], None);
        assert!((fired[1].unwrap() - 0.6 / 5.0).abs() < 1e-15);
    }

    #[test]
    fn robots_of_equal_parts_earn_the_team_s_reward() {
        let mut e = episode();
        e.robots[1].difference = 0.1;
        let paid = payoffs(&e, Payoff::Active, Reward::Difference);
        assert_eq!(paid, [Some(0.3), Some(0.3)]);
        e.robots.iter_mut().for_each(|r| r.difference = 0.0);
        let paid = payoffs(&e, Payoff::Active, Reward::Difference);
        assert_eq!(
            paid,
            [Some(0.3), Some(0.3)],
            "no part of its own: all alike"
        );
    }

    #[test]
    fn a_robot_s_payoff_is_at_most_one() {
        let mut e = episode();
        e.reward = 0.9;
        assert_eq!(
            payoffs(&e, Payoff::Active, Reward::Difference)[0],
            Some(1.0)
        );
    }

    #[test]
    fn without_robots_difference_rewards_pay_nothing() {
        let e = Evaluation {
            robots: Vec::new(),
            ..episode()
        };
        assert_eq!(
            payoffs(&e, Payoff::Active, Reward::Difference),
            [None, None]
        );
    }
}
