//! The GA's deletion, selection and crossover, and the RL update, on small
//! hand-written rulebases.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::ast::Item;
use srm_compiler::check::standard_vocabulary;
use srm_learn::create::Operator;
use srm_learn::delete::{DeletePolicy, delete_rules, drop_shadowed};
use srm_learn::rl::distribute_reward;
use srm_learn::rulebase::{LearnedRule, Lineage, Rulebase};
use srm_learn::select::{crossover, roulette, select};

/// A rulebase from `.srm` text (rules only, standard vocabulary).
fn rulebase(src: &str) -> Rulebase {
    let (file, diags) = srm_compiler::parse(src);
    assert!(diags.is_empty(), "{diags:?}");
    let vocab = standard_vocabulary();
    let rules = file
        .items
        .into_iter()
        .map(|item| {
            let Item::Rule(rule) = item else {
                panic!("rules only")
            };
            let lineage = Lineage {
                operator: Operator::Apriori,
                parent: None,
                born: 0,
            };
            LearnedRule::new(rule, &vocab, lineage).expect("the test rules check")
        })
        .collect();
    Rulebase {
        rules,
        fitness: None,
    }
}

fn names(rb: &Rulebase) -> Vec<&str> {
    rb.rules.iter().map(|r| r.name()).collect()
}

const POLICY: DeletePolicy = DeletePolicy {
    below: 0.05,
    subsumed_within: 0.05,
    max_rules: 10,
};

#[test]
fn shadowed_rules_are_left_out_of_the_result_and_nothing_else() {
    // C is shadowed by A (and by B, itself shadowed by A); D is narrower
    // than A but stronger, so it can fire; E has a condition A lacks.
    let rb = rulebase(
        "RULE A (strength = 0.6) THEN Action = MoveStraight (Speed = 0.5)
         RULE B (strength = 0.5) IF Stall = false THEN Action = ConsumeTarget
         RULE C (strength = 0.4) IF Stall = false AND Target_in_gripper = true THEN Action = ConsumeTarget
         RULE D (strength = 0.9) IF Stall = true THEN Action = ConsumeTarget
         RULE E (strength = 0.6) IF Stall = true THEN Action = ConsumeTarget",
    );
    let (kept, dropped) = drop_shadowed(&rb);
    assert_eq!(names(&kept), ["A", "D"]);
    assert_eq!(dropped, ["B", "C", "E"]);
    // Equal strengths tie, and a tie can fire either rule: nothing goes.
    let ties = rulebase(
        "RULE A (strength = 0.6) THEN Action = MoveStraight (Speed = 0.5)
         RULE B (strength = 0.6) IF Stall = false THEN Action = ConsumeTarget",
    );
    assert_eq!(drop_shadowed(&ties).0, ties);
}

#[test]
fn weak_rules_are_deleted_but_never_the_last_one() {
    let mut rb = rulebase(
        "RULE A (strength = 0.5) THEN Action = ConsumeTarget
         RULE B (strength = 0.01) IF Stall = true THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)",
    );
    assert_eq!(delete_rules(&mut rb, &[], POLICY), 1);
    assert_eq!(names(&rb), ["A"]);
    let mut lone = rulebase("RULE W (strength = 0.01) THEN Action = ConsumeTarget");
    assert_eq!(delete_rules(&mut lone, &[], POLICY), 0);
}

#[test]
fn a_subsumed_rule_of_similar_strength_and_same_action_is_deleted() {
    let src = "RULE Wide (strength = 0.5) IF EXIST (Range < 2 AND Identity = Robot)
                 THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)
               RULE Narrow (strength = 0.52) IF Stall = false AND EXIST (Range < 1 AND Identity = Robot)
                 THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)
               RULE Other (strength = 0.5) IF Stall = false AND EXIST (Range < 1 AND Identity = Robot)
                 THEN Action = TurnRight (Speed = 0, Turn_rate = 30)";
    let mut rb = rulebase(src);
    assert_eq!(delete_rules(&mut rb, &[], POLICY), 1);
    assert_eq!(
        names(&rb),
        ["Wide", "Other"],
        "a different action is not redundant"
    );

    let mut far = rulebase(&src.replace("0.52", "0.9"));
    assert_eq!(
        delete_rules(&mut far, &[], POLICY),
        1,
        "a much stronger specific rule stays"
    );
    assert_eq!(
        names(&far),
        ["Wide", "Narrow"],
        "and shadows `Other`, which goes"
    );
}

#[test]
fn a_shadowed_rule_is_deleted_whatever_its_action() {
    let mut rb = rulebase(
        "RULE Strong (strength = 0.9) IF EXIST (Range < 2 AND Identity = Robot)
           THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)
         RULE Hidden (strength = 0.4) IF Stall = false AND EXIST (Range < 1 AND Identity = Robot)
           THEN Action = MoveStraight (Speed = 0.5)
         RULE Seen (strength = 0.95) IF Stall = false AND EXIST (Range < 1 AND Identity = Robot)
           THEN Action = MoveStraight (Speed = 0.5)",
    );
    assert_eq!(delete_rules(&mut rb, &[], POLICY), 1);
    assert_eq!(names(&rb), ["Strong", "Seen"]);
}

#[test]
fn the_cap_keeps_the_strongest_rules() {
    let mut rb = rulebase(
        "RULE A (strength = 0.3) IF Stall = true THEN Action = ConsumeTarget
         RULE B (strength = 0.9) IF Stall = false THEN Action = ConsumeTarget
         RULE C (strength = 0.6) IF Target_in_gripper = true THEN Action = ConsumeTarget",
    );
    let deleted = delete_rules(
        &mut rb,
        &[],
        DeletePolicy {
            max_rules: 2,
            ..POLICY
        },
    );
    assert_eq!(deleted, 1);
    assert_eq!(names(&rb), ["B", "C"]);
}

#[test]
fn over_the_cap_rules_that_never_fired_go_first() {
    let src = "RULE A (strength = 0.9) IF Stall = true THEN Action = ConsumeTarget
               RULE B (strength = 0.2) IF Stall = false THEN Action = ConsumeTarget
               RULE C (strength = 0.6) IF Target_in_gripper = true THEN Action = ConsumeTarget
               RULE New (strength = 0.1) IF Target_in_gripper = false THEN Action = ConsumeTarget";
    let mut rb = rulebase(src);
    // A never fired; New has no record yet and counts as firing.
    let deleted = delete_rules(
        &mut rb,
        &[0, 5, 7],
        DeletePolicy {
            max_rules: 3,
            ..POLICY
        },
    );
    assert_eq!(deleted, 1);
    assert_eq!(names(&rb), ["B", "C", "New"]);
}

#[test]
fn equation_one_moves_only_active_rules_towards_the_reward() {
    let mut rb = rulebase(
        "RULE A (strength = 0.5) IF Stall = true THEN Action = ConsumeTarget
         RULE B (strength = 0.5) IF Stall = false THEN Action = ConsumeTarget",
    );
    distribute_reward(&mut rb, &[Some(0.9), None], 0.25);
    assert!((rb.rules[0].strength - 0.6).abs() < 1e-12);
    assert_eq!(rb.rules[1].strength, 0.5);
}

#[test]
fn selection_keeps_the_elite_and_favours_the_fit() {
    let mut pop: Vec<Rulebase> = (0..4)
        .map(|i| {
            let mut rb = rulebase(&format!(
                "RULE R{i} (strength = 0.5) THEN Action = ConsumeTarget"
            ));
            rb.fitness = Some([0.1, 0.0, 0.8, 0.1][i]);
            rb
        })
        .collect();
    pop[1].fitness = Some(0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut picks = [0usize; 4];
    for _ in 0..200 {
        let next = select(&pop, 1, &mut rng);
        assert_eq!(next.len(), 4);
        assert_eq!(names(&next[0]), ["R2"], "the elite comes first");
        for rb in &next[1..] {
            picks[rb.rules[0].name()[1..].parse::<usize>().unwrap()] += 1;
        }
    }
    assert_eq!(
        picks[1], 0,
        "fitness 0 is never drawn when others are positive"
    );
    assert!(picks[2] > 3 * picks[0], "{picks:?}");
}

#[test]
fn roulette_is_uniform_on_zero_weights_and_none_on_empty() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    assert_eq!(roulette(&[], &mut rng), None);
    let mut seen = [false; 3];
    for _ in 0..100 {
        seen[roulette(&[0.0, 0.0, 0.0], &mut rng).unwrap()] = true;
    }
    assert_eq!(seen, [true; 3]);
}

#[test]
fn crossover_exchanges_unique_strongest_rules_only() {
    let shared = "RULE S (strength = 0.9) THEN Action = ConsumeTarget\n";
    let a = rulebase(&format!(
        "{shared}RULE A1 (strength = 0.8) IF Stall = true THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)
         RULE A2 (strength = 0.2) IF Stall = false THEN Action = MoveStraight (Speed = 0.5)"
    ));
    let b = rulebase(&format!(
        "{shared}RULE B1 (strength = 0.7) IF Target_in_gripper = true THEN Action = ConsumeTarget
         RULE Same (strength = 0.95) IF Stall = true THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)"
    ));
    let mut pop = vec![a, b];
    let n = crossover(&mut pop, 0, 1);
    assert_eq!(n, 2);
    // A's strongest unique rule is A1, but B has the same logic as `Same`,
    // so A gives A2; B gives B1 (its `Same` has A1's logic).
    assert_eq!(names(&pop[0]), ["S", "A1", "A2", "B1"]);
    assert_eq!(names(&pop[1]), ["S", "B1", "Same", "A2"]);
}
