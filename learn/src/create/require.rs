//! Requiring: a rule that makes an expectation hold (not in the paper). Its
//! condition is the expectation's, its action one the expectation allows,
//! and the learner gives it a strength above every rule doing what the
//! expectation forbids, so that wherever the condition holds it fires or
//! a rule of an allowed action does.

use rand::Rng;
use srm_compiler::ast;
use srm_compiler::cond::CheckedExpect;
use srm_compiler::vocab::Vocabulary;

use super::draft::Draft;
use super::random::random_params;
use super::values::random_param_in;

/// A rule called `name` of strength `strength` with `expect`'s condition
/// and an action it allows, drawn among those whose `NEEDS` the condition
/// ensures, with random parameters on the grid (within what the
/// expectation asks of them); `None` when there is none.
pub fn require<R: Rng + ?Sized>(
    vocab: &Vocabulary,
    expect: &CheckedExpect,
    name: &str,
    strength: f64,
    rng: &mut R,
) -> Option<ast::Rule> {
    let draft = |action: usize| Draft {
        condition: expect.condition.clone(),
        action,
        params: Vec::new(),
    };
    let fits: Vec<usize> = (0..vocab.actions.len())
        .filter(|&a| expect.allows_action(a) && draft(a).needs_met(vocab))
        .collect();
    if fits.is_empty() {
        return None;
    }
    let action = fits[rng.random_range(0..fits.len())];
    let def = &vocab.actions[action];
    let mut params = random_params(def, rng);
    for ask in expect.params.iter().filter(|p| p.action == action) {
        params[ask.param] = random_param_in(&def.params[ask.param].ty, &ask.set, rng)?;
    }
    Some(
        Draft {
            params,
            ..draft(action)
        }
        .rule(vocab, name, strength),
    )
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use srm_compiler::check::{check_rule, check_source, standard_vocabulary};

    use super::*;

    fn expect(src: &str) -> CheckedExpect {
        let (_, checked) = check_source(src, &|p| Err(p.to_string()));
        checked.expects.into_iter().next().expect("one expectation")
    }

    #[test]
    fn the_rule_has_the_condition_and_an_allowed_action_that_checks() {
        let vocab = standard_vocabulary();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let stalled = expect(
            "EXPECT E IF Stall = true THEN NOT Action = {MoveStraight, ApproachTarget, ApproachOpening}",
        );
        for _ in 0..20 {
            let rule = require(&vocab, &stalled, "Require_E", 0.9, &mut rng).unwrap();
            let checked = check_rule(&rule, &vocab).expect("it checks");
            assert!(stalled.allows_rule(&checked));
            assert_eq!(checked.condition.own.tests.len(), 1);
            assert_eq!(checked.strength, 0.9);
        }
        // Approaching needs a target the condition does not ensure.
        let approach = expect("EXPECT E IF Stall = true THEN Action = ApproachTarget");
        assert!(require(&vocab, &approach, "R", 0.5, &mut rng).is_none());
        let seen = expect("EXPECT E IF EXIST (Identity = Target) THEN Action = ApproachTarget");
        let rule = require(&vocab, &seen, "R", 0.5, &mut rng).unwrap();
        assert!(check_rule(&rule, &vocab).is_ok());
        // Its parameters within what is asked of them.
        let slow = expect("EXPECT E IF EXIST (Range < 1) THEN Speed <= 0.2 AND Turn_rate > 25");
        for _ in 0..20 {
            let rule = require(&vocab, &slow, "R", 0.5, &mut rng).unwrap();
            let checked = check_rule(&rule, &vocab).expect("it checks");
            assert!(slow.allows_rule(&checked), "{rule:?}");
        }
    }
}
