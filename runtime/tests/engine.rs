//! The engine on hand-made programs, and against a naive evaluation of the
//! same rule specs on random rulebases and percepts.

mod common;

use common::*;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_runtime::{Percept, Program, RuleSpec, Scratch, Set, decide, match_rules};

const STALL: usize = 0;
const TRACKS: usize = 2;
const RANGE: usize = 0;
const BEARING: usize = 1;
const IDENTITY: usize = 3;
const ROBOT: u64 = 0b0001;
const TARGET: u64 = 0b0010;

fn program(rules: &[RuleSpec]) -> Program {
    Program::build(42, signature(), rules).expect("valid rules")
}

fn percept(sensors: [f64; 3], tracks: &[[f64; 4]]) -> Percept {
    let mut p = Percept::new(3, 4, tracks.len());
    p.sensors.copy_from_slice(&sensors);
    for t in tracks {
        p.push_track(t);
    }
    p
}

/// The paper's AvdFrontRobot.
fn avd_front_robot() -> RuleSpec {
    rule(
        "AvdFrontRobot",
        0.85,
        vec![test(STALL, Set::Members(0b01)), test(TRACKS, gt(0.0))],
        vec![exist(vec![
            test(RANGE, lt(2.5)),
            test(BEARING, closed(-15.0, 15.0)),
            test(IDENTITY, Set::Members(ROBOT)),
        ])],
    )
}

fn active(p: &Program, percept: &Percept) -> Vec<usize> {
    let mut s = Scratch::new(p);
    match_rules(p, percept, &mut s);
    s.active_rules().collect()
}

#[test]
fn the_paper_rule_matches_a_robot_close_in_front() {
    let p = program(&[avd_front_robot()]);
    let robot_ahead = [1.0, 15.0, 0.0, 0.0];
    assert_eq!(
        active(&p, &percept([0.0, 0.0, 1.0], &[robot_ahead])),
        vec![0]
    );
    // Each test failing alone makes the rule fail: stalled, no tracks,
    // too far (2.5 is not < 2.5), off to the side, a target.
    assert!(active(&p, &percept([1.0, 0.0, 1.0], &[robot_ahead])).is_empty());
    assert!(active(&p, &percept([0.0, 0.0, 0.0], &[robot_ahead])).is_empty());
    assert!(active(&p, &percept([0.0, 0.0, 1.0], &[[2.5, 0.0, 0.0, 0.0]])).is_empty());
    assert!(active(&p, &percept([0.0, 0.0, 1.0], &[[1.0, 15.0001, 0.0, 0.0]])).is_empty());
    assert!(active(&p, &percept([0.0, 0.0, 1.0], &[[1.0, 0.0, 0.0, 1.0]])).is_empty());
    // One good track among bad ones is enough.
    let tracks = [
        [0.5, 40.0, 0.0, 0.0],
        [1.0, -15.0, 0.0, 0.0],
        [1.5, 0.0, 0.0, 1.0],
    ];
    assert_eq!(active(&p, &percept([0.0, 0.0, 3.0], &tracks)), vec![0]);
}

#[test]
fn the_strongest_fires_and_the_witness_is_the_first_matching_track() {
    let approach = RuleSpec {
        action: 1,
        params: vec![0.5],
        ..rule(
            "Approach",
            0.9,
            vec![],
            vec![exist(vec![test(IDENTITY, Set::Members(TARGET))])],
        )
    };
    let p = program(&[
        avd_front_robot(),
        approach,
        rule("Wander", 0.1, vec![], vec![]),
    ]);
    let tracks = [
        [0.5, 60.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
        [1.2, 5.0, 0.0, 1.0],
        [3.0, 5.0, 0.0, 1.0],
    ];
    let view = percept([0.0, 0.0, 4.0], &tracks);
    let mut s = Scratch::new(&p);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let d = decide(&p, &view, &mut rng, &mut s).unwrap();
    assert_eq!((d.rule, d.action, d.witness), (1, 1, Some(2)));
    assert_eq!(s.active_rules().collect::<Vec<_>>(), vec![0, 1, 2]);
    assert_eq!(p.params(d.rule), &[0.5]);

    // Strengths live apart from the table: the learner's copy decides.
    s.set_strengths(&[0.95, 0.9, 0.1]);
    let d = decide(&p, &view, &mut rng, &mut s).unwrap();
    assert_eq!((d.rule, d.witness), (0, Some(1)));
    s.set_strengths(&[0.0, 0.0, 0.1]);
    let d = decide(&p, &view, &mut rng, &mut s).unwrap();
    assert_eq!((d.rule, d.action, d.witness), (2, 2, None));
    assert_eq!(s.strengths(), &[0.0, 0.0, 0.1]);
    assert_eq!(Scratch::new(&p).strengths(), p.strengths());
}

#[test]
fn no_match_gives_none_and_an_empty_active_set() {
    let p = program(&[avd_front_robot()]);
    let mut s = Scratch::new(&p);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    assert_eq!(
        decide(&p, &percept([1.0, 0.0, 0.0], &[]), &mut rng, &mut s),
        None
    );
    assert_eq!(s.active(), &[0]);
}

#[test]
fn ties_are_drawn_uniformly_and_only_ties_use_the_rng() {
    let rules: Vec<RuleSpec> = (0..4)
        .map(|i| rule(&format!("R{i}"), 0.5, vec![], vec![]))
        .collect();
    let p = program(&rules);
    let view = percept([0.0; 3], &[]);
    let mut s = Scratch::new(&p);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut counts = [0; 4];
    for _ in 0..4000 {
        counts[decide(&p, &view, &mut rng, &mut s).unwrap().rule] += 1;
    }
    assert!(
        counts.iter().all(|&c| (850..1150).contains(&c)),
        "{counts:?}"
    );

    // A unique best does not touch the RNG.
    let before = rng.clone();
    s.set_strengths(&[0.5, 0.7, 0.5, 0.5]);
    let d = decide(&p, &view, &mut rng, &mut s).unwrap();
    assert_eq!(d.rule, 1);
    assert_eq!(rng, before);
    // NaN counts as -inf.
    s.set_strengths(&[f64::NAN, 0.2, f64::NAN, f64::NAN]);
    let d = decide(&p, &view, &mut rng, &mut s).unwrap();
    assert_eq!(d.rule, 1);
}

#[test]
fn not_exist_and_several_groups_combine() {
    // Approach a target, unless a robot is within 1 m.
    let r = rule(
        "Polite",
        0.5,
        vec![],
        vec![
            not_exist(vec![
                test(RANGE, lt(1.0)),
                test(IDENTITY, Set::Members(ROBOT)),
            ]),
            exist(vec![test(IDENTITY, Set::Members(TARGET))]),
        ],
    );
    assert_eq!(r.witness, Some(1));
    let p = program(&[r]);
    let target = [2.0, 0.0, 0.0, 1.0];
    let far_robot = [1.5, 0.0, 0.0, 0.0];
    let near_robot = [0.5, 0.0, 0.0, 0.0];
    assert_eq!(
        active(&p, &percept([0.0; 3], &[target, far_robot])),
        vec![0]
    );
    assert!(active(&p, &percept([0.0; 3], &[near_robot, target])).is_empty());
    assert!(active(&p, &percept([0.0; 3], &[far_robot])).is_empty());
    let mut s = Scratch::new(&p);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let d = decide(
        &p,
        &percept([0.0; 3], &[far_robot, target]),
        &mut rng,
        &mut s,
    );
    assert_eq!(d.unwrap().witness, Some(1));
}

#[test]
fn an_empty_group_needs_any_track_and_nan_matches_no_test() {
    let any = rule("Any", 0.5, vec![], vec![exist(vec![])]);
    let near = rule("Near", 0.5, vec![test(TRACKS, lt(5.0))], vec![]);
    let p = program(&[any, near]);
    assert_eq!(
        active(&p, &percept([0.0, 0.0, 1.0], &[[9.0, 0.0, 0.0, 2.0]])),
        vec![0, 1]
    );
    assert_eq!(active(&p, &percept([0.0, 0.0, 1.0], &[])), vec![1]);
    assert!(active(&p, &percept([0.0, 0.0, f64::NAN], &[])).is_empty());
}

#[test]
fn a_program_without_rules_decides_nothing() {
    let p = program(&[]);
    let mut s = Scratch::new(&p);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let view = percept([0.0; 3], &[[1.0, 0.0, 0.0, 0.0]]);
    assert_eq!(decide(&p, &view, &mut rng, &mut s), None);
}

#[test]
#[should_panic(expected = "one strength per rule")]
fn strengths_of_another_rule_count_are_refused() {
    let p = program(&[avd_front_robot(), rule("Wander", 0.1, vec![], vec![])]);
    Scratch::new(&p).set_strengths(&[0.5]);
}

#[test]
fn build_refuses_specs_that_do_not_fit_the_signature() {
    let bad = |r: RuleSpec| {
        Program::build(1, signature(), &[r])
            .unwrap_err()
            .to_string()
    };
    let base = || rule("R", 0.5, vec![], vec![]);
    let msg = bad(RuleSpec {
        own: vec![test(7, lt(1.0))],
        ..base()
    });
    assert!(
        msg.contains("rule `R`") && msg.contains("sensor 7 does not exist"),
        "{msg}"
    );
    assert!(
        bad(RuleSpec {
            own: vec![test(0, lt(1.0))],
            ..base()
        })
        .contains("does not fit its type")
    );
    assert!(
        bad(RuleSpec {
            own: vec![test(0, Set::Members(0b100))],
            ..base()
        })
        .contains("value index")
    );
    assert!(
        bad(RuleSpec {
            own: vec![test(2, lt(f64::NAN))],
            ..base()
        })
        .contains("NaN")
    );
    assert!(
        bad(RuleSpec {
            action: 9,
            ..base()
        })
        .contains("action 9 does not exist")
    );
    assert!(
        bad(RuleSpec {
            params: vec![1.0],
            ..base()
        })
        .contains("1 parameters for `TurnLeft`")
    );
    assert!(
        bad(RuleSpec {
            strength: f64::INFINITY,
            ..base()
        })
        .contains("strength")
    );
    assert!(
        bad(RuleSpec {
            witness: Some(0),
            ..base()
        })
        .contains("witness group 0 does not exist")
    );
}

fn random_rules(seed: u64, n: usize) -> Vec<RuleSpec> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|i| random_rule(&mut rng, format!("R{i}")))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The engine agrees with the rules' plain meaning: same active set,
    /// the fired rule is a strongest active one, the witness the first
    /// matching track. Up to 150 rules, so sets span several words.
    #[test]
    fn engine_agrees_with_the_naive_meaning(seed in any::<u64>(), n in 0usize..150) {
        let rules = random_rules(seed, n);
        let p = program(&rules);
        let mut s = Scratch::new(&p);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..20 {
            let tracks = rng.random_range(0..20);
            let view = random_percept(&mut rng, tracks);
            let d = decide(&p, &view, &mut rng, &mut s);
            let expected: Vec<usize> = (0..n).filter(|&r| naive_holds(&rules[r], &view)).collect();
            prop_assert_eq!(s.active_rules().collect::<Vec<_>>(), expected.clone());
            match d {
                None => prop_assert!(expected.is_empty()),
                Some(d) => {
                    let best = expected.iter().map(|&r| rules[r].strength).fold(f64::MIN, f64::max);
                    prop_assert_eq!(rules[d.rule].strength, best);
                    prop_assert_eq!(d.witness, naive_witness(&rules[d.rule], &view));
                }
            }
        }
    }
}

use rand::Rng as _;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A program's rules read back from its table mean what they were
    /// built from: in random states each holds exactly when the original
    /// does, and built again they disassemble alike.
    #[test]
    fn rules_read_back_from_the_table_mean_what_was_built(seed in any::<u64>(), n in 0usize..150) {
        let rules = random_rules(seed, n);
        let p = program(&rules);
        let back = p.rule_specs().map_err(TestCaseError::fail)?;
        prop_assert_eq!(back.len(), n);
        for (b, r) in back.iter().zip(&rules) {
            prop_assert_eq!((&b.name, b.strength, b.action), (&r.name, r.strength, r.action));
            prop_assert_eq!((&b.params, b.witness), (&r.params, r.witness));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..20 {
            let tracks = rng.random_range(0..20);
            let view = random_percept(&mut rng, tracks);
            for (b, r) in back.iter().zip(&rules) {
                prop_assert_eq!(naive_holds(b, &view), naive_holds(r, &view), "{}", r.name);
            }
        }
        prop_assert_eq!(program(&back).disasm(), p.disasm());
    }
}
