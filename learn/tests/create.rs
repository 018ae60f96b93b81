// Rule creation: every random rule, cover and chain of mutations checks clean
// against the standard vocabulary, covers match their state, guided mutants
// keep (or reach) their guide, and each operator moves the condition the way
// its name says (checked with the compiler's own `subsumes`).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use srm_compiler::ast::{self, Conjunct, Item, Value};
use srm_compiler::check::{check, check_rule, standard_vocabulary};
use srm_compiler::cond::{CheckedRule, subsumes};
use srm_compiler::print::print_rule;
use srm_compiler::vocab::{FeatureType, Vocabulary};
use srm_learn::create::{
    Operator, OperatorRates, StateSample, cover, mutate, mutate_with, random_rule,
};

/// An owned state, to lend as a [`StateSample`].
#[derive(Clone, Debug)]
struct State {
    sensors: Vec<f64>,
    tracks: Vec<f64>,
}

impl State {
    fn sample(&self) -> StateSample<'_> {
        StateSample {
            sensors: &self.sensors,
            tracks: &self.tracks,
            active: &[],
            fired: None,
        }
    }

    fn rows(&self, vocab: &Vocabulary) -> Vec<&[f64]> {
        self.tracks.chunks_exact(vocab.tracks.len()).collect()
    }
}

/// A value of type `ty`: often a round one or a bound of the domain, as
/// sensors report, otherwise anything in the domain.
fn value<R: Rng>(ty: &FeatureType, rng: &mut R) -> f64 {
    if let Some(n) = ty.cardinality() {
        return rng.random_range(0..n) as f64;
    }
    let (lo, hi) = ty.range().expect("numbers have ranges");
    let v = match rng.random_range(0..4) {
        0 => lo,
        1 => hi,
        2 => (rng.random_range(lo..=hi) * 10.0).round() / 10.0,
        _ => rng.random_range(lo..=hi),
    };
    let v = v.clamp(lo, hi);
    if matches!(ty, FeatureType::Int { .. }) {
        v.round()
    } else {
        v
    }
}

/// A random state: own sensors and zero to five tracks, nearest first.
fn random_state<R: Rng>(vocab: &Vocabulary, rng: &mut R) -> State {
    let sensors = vocab.sensors.iter().map(|f| value(&f.ty, rng)).collect();
    let mut rows: Vec<Vec<f64>> = (0..rng.random_range(0..=5))
        .map(|_| vocab.tracks.iter().map(|f| value(&f.ty, rng)).collect())
        .collect();
    rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
    State {
        sensors,
        tracks: rows.concat(),
    }
}

/// Checks `rule` alone in a file against the standard vocabulary: no
/// diagnostic at all (no error, no warning), and its normal form.
fn check_clean(rule: &ast::Rule) -> CheckedRule {
    let file = ast::File {
        items: vec![Item::Rule(rule.clone())],
    };
    let checked = check(&file, &|_: &str| Err("no files".to_string()));
    assert!(
        checked.diagnostics.is_empty(),
        "{}\n{:#?}",
        print_rule(rule),
        checked
            .diagnostics
            .iter()
            .map(|d| &d.message)
            .collect::<Vec<_>>()
    );
    assert_eq!(checked.rules.len(), 1);
    checked.rules.into_iter().next().expect("one rule")
}

/// The rule printed, parsed back and checked again: the text a user reads
/// means the same rule.
fn reads_back(rule: &ast::Rule, checked: &CheckedRule) {
    let text = print_rule(rule);
    let (file, diags) = srm_compiler::parse(&text);
    assert!(diags.is_empty(), "{text}");
    let Some(Item::Rule(again)) = file.items.first() else {
        panic!("no rule in {text}")
    };
    let again = check_rule(again, &standard_vocabulary()).expect("the printed rule checks");
    assert_eq!(
        again.condition.own.tests.len(),
        checked.condition.own.tests.len(),
        "{text}"
    );
    assert!(
        subsumes(&again.condition, &checked.condition)
            && subsumes(&checked.condition, &again.condition),
        "{text}"
    );
    assert_eq!(
        (again.action, &again.params),
        (checked.action, &checked.params),
        "{text}"
    );
}

/// At most three predicates in each conjunction and at least one overall.
fn small(rule: &ast::Rule) {
    let own = rule
        .condition
        .iter()
        .filter(|c| matches!(c, Conjunct::Pred(_)))
        .count();
    assert!(own <= 3, "{}", print_rule(rule));
    for c in &rule.condition {
        if let Conjunct::Exist(e) = c {
            assert!((1..=3).contains(&e.body.len()), "{}", print_rule(rule));
        }
    }
    assert!(!rule.condition.is_empty(), "{}", print_rule(rule));
}

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

#[test]
fn random_rules_check_clean_and_read_back() {
    let vocab = standard_vocabulary();
    for seed in 0..2000 {
        let rule = random_rule(&vocab, "R", 0.5, &mut rng(seed));
        let checked = check_clean(&rule);
        small(&rule);
        reads_back(&rule, &checked);
        assert_eq!(checked.strength, 0.5);
    }
}

#[test]
fn covers_check_clean_and_match_their_state() {
    let vocab = standard_vocabulary();
    let mut r = rng(7);
    for _ in 0..2000 {
        let state = random_state(&vocab, &mut r);
        let rule = cover(&vocab, &state.sample(), "C", 0.3, &mut r);
        let checked = check_clean(&rule);
        small(&rule);
        assert!(
            checked
                .condition
                .matches(&state.sensors, &state.rows(&vocab)),
            "{}\ndoes not match {state:?}",
            print_rule(&rule)
        );
    }
}

#[test]
fn covers_steer_only_where_a_track_allows() {
    let vocab = standard_vocabulary();
    let approach = vocab.action("ApproachTarget").unwrap();
    // One robot track and no target: covering never approaches a target.
    let robot = [1.0, 10.0, 0.0, 0.0];
    let state = State {
        sensors: vec![0.0, 0.0, 1.0],
        tracks: robot.to_vec(),
    };
    let mut r = rng(3);
    for _ in 0..300 {
        let checked = check_clean(&cover(&vocab, &state.sample(), "C", 0.5, &mut r));
        assert_ne!(checked.action, approach);
    }
    // With a target in view, some covers approach it, through a group that the target passes.
    let target = [1.5, -20.0, 0.0, 1.0];
    let state = State {
        sensors: vec![0.0, 0.0, 2.0],
        tracks: [robot, target].concat(),
    };
    let mut approaches = 0;
    for _ in 0..300 {
        let checked = check_clean(&cover(&vocab, &state.sample(), "C", 0.5, &mut r));
        if checked.action == approach {
            approaches += 1;
            let w = checked.witness.expect("an approach has a witness");
            assert!(checked.condition.groups[w].conj.matches(&target));
        }
    }
    assert!(approaches > 10, "{approaches} approaches in 300 covers");
}

#[test]
fn mutation_chains_check_clean_and_keep_strength() {
    let vocab = standard_vocabulary();
    let mut r = rng(11);
    let mut counts = std::collections::BTreeMap::new();
    for chain in 0..150 {
        let mut rule = random_rule(&vocab, "P", 0.25 + chain as f64 / 300.0, &mut r);
        let strength = rule.strength.value;
        for step in 0..12 {
            let state = random_state(&vocab, &mut r);
            let guide = (step % 3 != 0).then(|| state.sample());
            let (child, op) = mutate(&vocab, &rule, guide.as_ref(), "M", &mut r);
            let checked = check_clean(&child);
            small(&child);
            reads_back(&child, &checked);
            assert_eq!(checked.strength, strength);
            *counts.entry(op).or_insert(0) += 1;
            rule = child;
        }
    }
    // Every mutation gets used; falling back to a random rule is rare.
    for op in Operator::MUTATIONS {
        assert!(counts.get(&op).copied().unwrap_or(0) > 60, "{counts:?}");
    }
    assert!(
        counts.get(&Operator::Random).copied().unwrap_or(0) < 20,
        "{counts:?}"
    );
}

/// Only this operator.
fn only(op: Operator) -> OperatorRates {
    let mut rates: OperatorRates = toml::from_str(
        "widen_interval = 0\nnarrow_interval = 0\nadd_predicate = 0\ndrop_predicate = 0\n\
         add_exist = 0\ndrop_exist = 0\nchange_action = 0\nmutate_params = 0",
    )
    .expect("rates parse");
    let r = rates.get_mut(op).expect("a mutation");
    *r = 1.0;
    rates
}

/// Whether condition `a` admits strictly more states than `b`, provably.
fn strictly_wider(a: &CheckedRule, b: &CheckedRule) -> bool {
    subsumes(&a.condition, &b.condition) && !subsumes(&b.condition, &a.condition)
}

#[test]
fn each_operator_moves_the_condition_its_way() {
    let vocab = standard_vocabulary();
    let mut r = rng(5);
    let wider = [
        Operator::WidenInterval,
        Operator::DropPredicate,
        Operator::DropExist,
    ];
    let narrower = [
        Operator::NarrowInterval,
        Operator::AddPredicate,
        Operator::AddExist,
    ];
    for op in Operator::MUTATIONS {
        let rates = only(op);
        let mut applied = 0;
        for _ in 0..300 {
            let parent = random_rule(&vocab, "P", 0.5, &mut r);
            let state = random_state(&vocab, &mut r);
            let guide = r.random_bool(0.5).then(|| state.sample());
            let (child, got) = mutate_with(&vocab, &parent, guide.as_ref(), "M", &rates, &mut r);
            let (p, c) = (check_clean(&parent), check_clean(&child));
            if got == Operator::Random {
                continue;
            }
            assert_eq!(got, op);
            applied += 1;
            let shown = format!("{op}:\n{}=>\n{}", print_rule(&parent), print_rule(&child));
            // Inside a NOT EXIST body the direction flips.
            let negated = p
                .condition
                .groups
                .iter()
                .chain(&c.condition.groups)
                .any(|g| g.negated);
            if wider.contains(&op) {
                assert!(
                    strictly_wider(&c, &p) || (negated && strictly_wider(&p, &c)),
                    "{shown}"
                );
            } else if narrower.contains(&op) {
                assert!(
                    strictly_wider(&p, &c) || (negated && strictly_wider(&c, &p)),
                    "{shown}"
                );
            } else if op == Operator::MutateParams {
                assert_eq!(
                    (&p.condition, p.action),
                    (&c.condition, c.action),
                    "{shown}"
                );
                assert_ne!(p.params, c.params, "{shown}");
            } else {
                assert_ne!(p.action, c.action, "{shown}");
            }
        }
        assert!(
            applied > 60,
            "{op} applied to only {applied} of 300 random parents"
        );
    }
}

#[test]
fn a_matched_guide_stays_matched() {
    let vocab = standard_vocabulary();
    let mut r = rng(13);
    let mut kept = 0;
    while kept < 1500 {
        let state = random_state(&vocab, &mut r);
        // Covers match their state: mutate them with it as the guide.
        let parent = cover(&vocab, &state.sample(), "P", 0.5, &mut r);
        let (child, op) = mutate(&vocab, &parent, Some(&state.sample()), "M", &mut r);
        let c = check_clean(&child);
        if op != Operator::Random {
            assert!(
                c.condition.matches(&state.sensors, &state.rows(&vocab)),
                "{op}:\n{}=>\n{}\nlost {state:?}",
                print_rule(&parent),
                print_rule(&child)
            );
            kept += 1;
        }
    }
}

fn parse_rule(text: &str) -> ast::Rule {
    let (file, diags) = srm_compiler::parse(text);
    assert!(diags.is_empty(), "{diags:?}");
    match file.items.into_iter().next() {
        Some(Item::Rule(r)) => r,
        other => panic!("not a rule: {other:?}"),
    }
}

#[test]
fn widening_reaches_a_missed_guide() {
    let vocab = standard_vocabulary();
    let rates = only(Operator::WidenInterval);
    let parent = parse_rule(
        "RULE P (strength = 0.6) IF No_of_tracks < 3 AND EXIST (Identity = Robot AND Range < 1) \
         THEN Action = TurnLeft (Speed = 0, Turn_rate = 30)",
    );
    // Seven tracks, and the one robot is 2.34 m away: both tests fail.
    let state = State {
        sensors: vec![0.0, 0.0, 7.0],
        tracks: [[0.5, 0.0, 0.0, 2.0], [2.34, 10.0, 0.0, 0.0]].concat(),
    };
    let mut r = rng(17);
    let (mut count_reached, mut range_reached) = (0, 0);
    for _ in 0..200 {
        let (child, op) = mutate_with(&vocab, &parent, Some(&state.sample()), "W", &rates, &mut r);
        assert_eq!(op, Operator::WidenInterval);
        let c = check_clean(&child);
        // Exactly one of the two failing tests now passes.
        let count_ok = c.condition.own.matches(&state.sensors);
        let range_ok = state
            .rows(&vocab)
            .iter()
            .any(|t| c.condition.groups[0].conj.matches(t));
        assert!(count_ok != range_ok, "{}", print_rule(&child));
        count_reached += usize::from(count_ok);
        range_reached += usize::from(range_ok);
        assert_eq!(c.strength, 0.6);
    }
    // The group is reached by widening Range (towards the robot) or Identity
    // (to the near opening, which passes Range < 1).
    assert!(
        count_reached > 30 && range_reached > 30,
        "{count_reached} / {range_reached}"
    );
}

#[test]
fn narrowing_keeps_the_guide_and_rounds_bounds() {
    let vocab = standard_vocabulary();
    let rates = only(Operator::NarrowInterval);
    let parent = parse_rule(
        "RULE P (strength = 0.4) IF EXIST (Range < 2.5 AND Bearing = [-45, 45]) \
         THEN Action = MoveStraight (Speed = 0.5)",
    );
    let state = State {
        sensors: vec![0.0, 0.0, 1.0],
        tracks: vec![1.234, 12.3, 0.0, 3.0],
    };
    let mut r = rng(19);
    for _ in 0..200 {
        let (child, op) = mutate_with(&vocab, &parent, Some(&state.sample()), "N", &rates, &mut r);
        assert_eq!(op, Operator::NarrowInterval);
        let c = check_clean(&child);
        assert!(
            c.condition.matches(&state.sensors, &state.rows(&vocab)),
            "{}",
            print_rule(&child)
        );
        for n in numbers(&child) {
            let (feature, v) = n;
            let step = if feature == "Range" { 0.1 } else { 5.0 };
            assert!(
                ((v / step).round() * step - v).abs() < 1e-9,
                "{feature} = {v} in {}",
                print_rule(&child)
            );
        }
    }
}

/// Every number in a rule's condition, with the feature it tests.
fn numbers(rule: &ast::Rule) -> Vec<(String, f64)> {
    fn walk(conjuncts: &[Conjunct], out: &mut Vec<(String, f64)>) {
        for c in conjuncts {
            match c {
                Conjunct::Pred(p) => match &p.value {
                    Value::Number(n) => out.push((p.feature.name.clone(), n.value)),
                    Value::Interval { lo, hi, .. } => {
                        out.push((p.feature.name.clone(), lo.value));
                        out.push((p.feature.name.clone(), hi.value));
                    }
                    Value::Ident(_) | Value::Set { .. } => {}
                },
                Conjunct::Exist(e) => walk(&e.body, out),
            }
        }
    }
    let mut out = Vec::new();
    walk(&rule.condition, &mut out);
    out
}

#[test]
fn created_numbers_are_round() {
    let vocab = standard_vocabulary();
    // The grid step of each feature and parameter of the standard vocabulary.
    let step = |name: &str| match name {
        "Range" => 0.1,
        "Bearing" => 5.0,
        "Orientation" => 10.0,
        "No_of_tracks" => 1.0,
        "Speed" => 0.05,
        "Turn_rate" => 2.0,
        other => panic!("no step for {other}"),
    };
    let round = |name: &str, v: f64| {
        let s = step(name);
        ((v / s).round() * s - v).abs() < 1e-9 && v.to_string().len() <= 5
    };
    let mut r = rng(23);
    for _ in 0..500 {
        let state = random_state(&vocab, &mut r);
        let random = random_rule(&vocab, "R", 0.5, &mut r);
        let covered = cover(&vocab, &state.sample(), "C", 0.5, &mut r);
        for rule in [random, covered] {
            for (feature, v) in numbers(&rule) {
                assert!(
                    round(&feature, v),
                    "{feature} = {v} in {}",
                    print_rule(&rule)
                );
            }
            for arg in &rule.action.args {
                assert!(
                    round(&arg.name.name, arg.value.value),
                    "{}",
                    print_rule(&rule)
                );
            }
        }
    }
}

#[test]
fn a_needed_group_is_kept_or_added() {
    let vocab = standard_vocabulary();
    let approach = vocab.action("ApproachTarget").unwrap();
    let parent = parse_rule(
        "RULE P (strength = 0.7) IF Target_in_gripper = false AND EXIST (Identity = Target AND Range < 1.5) \
         THEN Action = ApproachTarget (Speed = 0.3)",
    );
    let mut r = rng(29);
    for _ in 0..400 {
        let state = random_state(&vocab, &mut r);
        let (child, op) = mutate(&vocab, &parent, Some(&state.sample()), "A", &mut r);
        let c = check_clean(&child);
        if c.action == approach {
            // check_clean already refuses a missing NEEDS; the witness is a target group.
            let w = c.witness.expect("a witness");
            assert!(
                !c.condition.groups[w].negated,
                "{op}: {}",
                print_rule(&child)
            );
        }
    }
    // Changing to an approach adds the group it needs.
    let plain = parse_rule(
        "RULE Q (strength = 0.5) IF Stall = true THEN Action = MoveStraight (Speed = 0.2)",
    );
    let rates = only(Operator::ChangeAction);
    let mut approaches = 0;
    for _ in 0..200 {
        let (child, _) = mutate_with(&vocab, &plain, None, "B", &rates, &mut r);
        let c = check_clean(&child);
        if c.action == approach {
            approaches += 1;
            assert_eq!(c.condition.groups.len(), 1, "{}", print_rule(&child));
        }
    }
    assert!(approaches > 10);
}

#[test]
fn the_same_random_state_gives_the_same_rule() {
    let vocab = standard_vocabulary();
    let state = random_state(&vocab, &mut rng(31));
    let make = |seed: u64| {
        let mut r = rng(seed);
        let a = random_rule(&vocab, "R", 0.5, &mut r);
        let b = cover(&vocab, &state.sample(), "C", 0.5, &mut r);
        let c = mutate(&vocab, &a, Some(&state.sample()), "M", &mut r);
        (a, b, c)
    };
    for seed in 0..50 {
        assert_eq!(make(seed), make(seed));
    }
    assert_ne!(make(1), make(2));
}

#[test]
fn a_parent_that_does_not_check_gives_a_random_rule() {
    let vocab = standard_vocabulary();
    let broken =
        parse_rule("RULE P (strength = 0.5) IF Rnage < 2 THEN Action = MoveStraight (Speed = 0.2)");
    let (child, op) = mutate(&vocab, &broken, None, "M", &mut rng(37));
    assert_eq!(op, Operator::Random);
    let c = check_clean(&child);
    assert_eq!(c.strength, 0.5);
}

#[test]
fn operator_names_are_their_config_keys() {
    for op in Operator::MUTATIONS {
        let rates: OperatorRates =
            toml::from_str(&format!("{} = 0.25", op.name())).expect("a known key");
        assert_eq!(rates.rate(op), 0.25);
    }
    assert!(toml::from_str::<OperatorRates>("widen = 1").is_err());
    assert_eq!(OperatorRates::default().rate(Operator::Cover), 0.0);
}

/// A vocabulary with the awkward cases: bounds that are not round, a
/// one-value enum and a one-value int (neither can be tested), ints below
/// zero, a bool track attribute, a `NEEDS` with a numeric test, and a
/// parameter with a single value.
const ODD: &str = "PLATFORM Odd
SENSOR Battery : real [0.05, 0.97] %
SENSOR Mode : enum { Idle }
SENSOR Hits : int [-3, 7]
SENSOR Fixed : int [2, 2]
TRACK Dist : real [0, 12.5] m
TRACK Kind : enum { Door, Wall, Box }
TRACK Lit : bool
ACTION Wait
ACTION Push (Force : int [1, 5], Angle : real [-0.5, 0.5] rad) NEEDS EXIST (Kind = Box AND Dist < 1)
ACTION Go (Gear : int [0, 0], Speed : real [-1, 1] m/s)
";

#[test]
fn any_vocabulary_gets_rules_that_check_clean() {
    let (decls, diags) = srm_compiler::parse(ODD);
    assert!(diags.is_empty(), "{diags:?}");
    let (vocab, diags) = srm_compiler::check::vocabulary(&decls);
    assert!(diags.is_empty(), "{diags:?}");
    let push = vocab.action("Push").unwrap();
    let clean = |rule: &ast::Rule| -> CheckedRule {
        let mut file = decls.clone();
        file.items.push(Item::Rule(rule.clone()));
        let checked = check(&file, &|_: &str| Err("no files".to_string()));
        let messages: Vec<_> = checked.diagnostics.iter().map(|d| &d.message).collect();
        assert!(messages.is_empty(), "{}\n{messages:#?}", print_rule(rule));
        small(rule);
        checked.rules.into_iter().next().expect("one rule")
    };
    let mut r = rng(41);
    let mut pushes = 0;
    for _ in 0..600 {
        let state = random_state(&vocab, &mut r);
        let mut rule = random_rule(&vocab, "R", 0.5, &mut r);
        clean(&rule);
        let covered = cover(&vocab, &state.sample(), "C", 0.5, &mut r);
        let c = clean(&covered);
        assert!(
            c.condition.matches(&state.sensors, &state.rows(&vocab)),
            "{}",
            print_rule(&covered)
        );
        pushes += usize::from(c.action == push);
        for _ in 0..4 {
            let guide = random_state(&vocab, &mut r);
            rule = mutate(&vocab, &rule, Some(&guide.sample()), "M", &mut r).0;
            clean(&rule);
        }
    }
    assert!(pushes > 0, "no cover pushed a box");
}
