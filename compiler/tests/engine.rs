//! The decision-table engine against the tree-walking reference evaluator:
//! random type-correct rulebases (checked by the checker, then lowered) and
//! random percepts give the same active set, the same fired rule with the
//! same RNG seed, and the same witness. Percepts hold declared values and,
//! now and then, numbers beyond their declared ranges, which both judge as
//! the nearest bound.

#[path = "../benches/support/rulegen.rs"]
mod rulegen;

use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::check::{check_rule, standard_vocabulary};
use srm_compiler::lower::lower;
use srm_compiler::reference;
use srm_runtime::{Scratch, decide};

/// Runs both on `percepts` random percepts of `seed`; returns how many
/// decisions fired a rule with a witness, to show the cases are not trivial.
fn agree(seed: u64, n_rules: usize, percepts: usize) -> Result<usize, TestCaseError> {
    let vocab = standard_vocabulary();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let rules = rulegen::rules(&mut rng, &vocab, n_rules);
    let checked: Vec<_> = rules
        .iter()
        .map(|r| check_rule(r, &vocab).map_err(|e| TestCaseError::fail(format!("{e:?}"))))
        .collect::<Result<_, _>>()?;
    let program = lower(&checked, &vocab);
    let mut scratch = Scratch::new(&program);
    let mut witnessed = 0;
    for i in 0..percepts {
        let n_tracks = rand::Rng::random_range(&mut rng, 0..=20);
        let view = rulegen::robot_percept(&mut rng, &vocab, n_tracks);
        let (mut r1, mut r2) = (
            ChaCha8Rng::seed_from_u64(i as u64),
            ChaCha8Rng::seed_from_u64(i as u64),
        );
        let got = decide(&program, &view, &mut r1, &mut scratch);
        let want = reference::evaluate(&rules, &vocab, &view, &mut r2);
        prop_assert_eq!(
            scratch.active_rules().collect::<Vec<_>>(),
            want.active,
            "active set, percept {:?}",
            view
        );
        prop_assert_eq!(got.map(|d| d.rule), want.fired, "fired rule");
        prop_assert_eq!(got.and_then(|d| d.witness), want.witness, "witness");
        prop_assert_eq!(r1, r2, "both drew the same from the RNG");
        if let Some(d) = got {
            prop_assert_eq!(
                d.action,
                vocab.action(&rules[d.rule].action.name.name).unwrap()
            );
            witnessed += d.witness.is_some() as usize;
        }
    }
    Ok(witnessed)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn engine_and_reference_agree(seed in any::<u64>(), n_rules in prop_oneof![0usize..24, 60usize..140]) {
        agree(seed, n_rules, 12)?;
    }
}

#[test]
fn fixed_seeds_fire_rules_with_witnesses() {
    let witnessed: usize = (0..8).map(|seed| agree(seed, 40, 25).unwrap()).sum();
    assert!(witnessed > 20, "only {witnessed} decisions had a witness");
}
