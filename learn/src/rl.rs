//! DistributeReward (LearnRules line 9): equation (1) of the paper,
//! `S ← S + η (r − S)`, for every rule in the episode's active sets (or,
//! with `rl.payoff = "fired"`, every rule that fired).

use crate::rulebase::Rulebase;

/// Strengths are kept to six decimals, so that the printed rulebase is
/// both readable and exactly the one that was evaluated.
pub fn quantize(s: f64) -> f64 {
    (s * 1e6).round() / 1e6
}

/// Moves the strength of every rule paid in the episode (per `paid_steps`,
/// by rule index: the steps it was active in, or fired in) towards the team
/// reward `reward`.
///
/// Every active rule receives the same payoff, as in the paper, so the
/// update keeps the order of rules that were active in the same episodes;
/// order changes come from rules active in different episodes.
pub fn distribute_reward(rb: &mut Rulebase, paid_steps: &[u64], reward: f64, eta: f64) {
    for (rule, &paid) in rb.rules.iter_mut().zip(paid_steps) {
        if paid > 0 {
            let s = rule.strength + eta * (reward - rule.strength);
            rule.strength = quantize(s.clamp(0.0, 1.0));
        }
    }
}
