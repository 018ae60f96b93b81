//! The prover of expectations against the tree-walking reference evaluator,
//! which knows nothing of its classes and kinds: on random rulebases and
//! expectations, a counterexample is one (the expectation's condition holds
//! in its state and one of the strongest active rules does what it
//! forbids), and where the prover says an expectation holds, no state
//! breaks it: every state, on a vocabulary small enough to try them all;
//! many drawn states, on the standard vocabulary.

#[path = "../benches/support/rulegen.rs"]
mod rulegen;

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use srm_compiler::ast::{
    ActionCall, Expect, File, Ident, Item, Number, Op, Predicate, Rule, Value,
};
use srm_compiler::check::{self, Checked, check_source, standard_vocabulary};
use srm_compiler::codes::Code;
use srm_compiler::print::print_file;
use srm_compiler::reference;
use srm_compiler::verify::{self, Verdict};
use srm_compiler::vocab::{TRACK_COUNT, Vocabulary};
use srm_runtime::Percept;

/// A vocabulary of few states: 2 x 4 own readings, 9 kinds of track.
const TINY: &str = "PLATFORM Tiny
SENSOR Stall : bool
SENSOR No_of_tracks : int [0, 3]
TRACK Kind : enum { A, B, C }
TRACK Near : int [0, 2]
ACTION Go (Speed : int [0, 3])
ACTION Stop
ACTION Turn (Speed : int [0, 3])
";

fn ident(name: &str) -> Ident {
    Ident {
        name: name.to_string(),
        span: 0..0,
    }
}

/// Random rules and one random expectation over `vocab` (whose declarations
/// are `decls`, empty for the standard one), printed and checked as a file.
fn random_case(
    rng: &mut ChaCha8Rng,
    decls: &str,
    vocab: &Vocabulary,
    n: usize,
) -> (Vec<Rule>, Expect, Checked) {
    let rules = rulegen::rules(rng, vocab, n);
    let k = rng.random_range(1..=2);
    let actions = rand::seq::index::sample(rng, vocab.actions.len(), k)
        .into_iter()
        .map(|a| ident(&vocab.actions[a].name))
        .collect();
    // Now and then a test of `Speed`, which both vocabularies' moving
    // actions have: `Speed <= x` or `Speed > x`, x on a grid of the range.
    let params = match rng.random_bool(0.4) {
        false => Vec::new(),
        true => {
            let x = f64::from(rng.random_range(0..=3u8)) / 3.0 * speed_top(vocab);
            let op = if rng.random_bool(0.5) { Op::Le } else { Op::Gt };
            vec![Predicate {
                feature: ident("Speed"),
                op,
                op_span: 0..0,
                value: Value::Number(Number {
                    value: x,
                    span: 0..0,
                }),
                span: 0..0,
            }]
        }
    };
    let expect = Expect {
        name: ident("E"),
        condition: rulegen::rule(rng, vocab, "E".into()).condition,
        negated: rng.random_bool(0.5),
        actions,
        params,
        then_span: 0..0,
        span: 0..0,
    };
    let items = rules
        .iter()
        .cloned()
        .map(Item::Rule)
        .chain([Item::Expect(expect.clone())])
        .collect();
    let src = format!("{decls}\n{}", print_file(&File { items }));
    let none = |p: &str| Err(format!("no file {p}"));
    let (_, checked) = check_source(&src, &none);
    (rules, expect, checked)
}

/// The top of `Speed`'s range, rounded down to a tenth.
fn speed_top(vocab: &Vocabulary) -> f64 {
    let speed = vocab
        .actions
        .iter()
        .flat_map(|a| &a.params)
        .find(|p| p.name == "Speed");
    let (_, hi) = speed.and_then(|p| p.ty.range()).expect("a Speed parameter");
    (hi * 10.0).floor() / 10.0
}

/// Whether the number `v` passes the test `p`, as written.
fn passes(p: &Predicate, v: f64) -> bool {
    match (&p.op, &p.value) {
        (Op::Lt, Value::Number(n)) => v < n.value,
        (Op::Le, Value::Number(n)) => v <= n.value,
        (Op::Gt, Value::Number(n)) => v > n.value,
        (Op::Ge, Value::Number(n)) => v >= n.value,
        (Op::Eq, Value::Number(n)) => v == n.value,
        (Op::Eq, Value::Interval { lo, hi, .. }) => lo.value <= v && v <= hi.value,
        _ => panic!("not a test of a number: {p:?}"),
    }
}

/// Whether `percept` breaks the expectation, by the reference evaluator:
/// its condition holds, and one of the strongest active rules does what it
/// forbids, or none is active and it forbids standing still.
fn breaks(rules: &[Rule], expect: &Expect, vocab: &Vocabulary, percept: &Percept) -> bool {
    let premise = Rule {
        name: ident("premise"),
        strength: Number {
            value: 1.0,
            span: 0..0,
        },
        condition: expect.condition.clone(),
        action: ActionCall {
            name: ident(&vocab.actions[0].name),
            args: Vec::new(),
            span: 0..0,
        },
        span: 0..0,
    };
    if !reference::holds(&premise, vocab, percept) {
        return false;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let active = reference::evaluate(rules, vocab, percept, &mut rng).active;
    let best = active
        .iter()
        .map(|&r| rules[r].strength.value)
        .fold(f64::NEG_INFINITY, f64::max);
    let allowed = |call: Option<&ActionCall>| {
        let action = match (expect.actions.is_empty(), call) {
            (true, _) => true,
            (false, c) => {
                c.is_some_and(|c| expect.actions.iter().any(|x| x.name == c.name.name))
                    != expect.negated
            }
        };
        let params = call.is_none_or(|c| {
            expect.params.iter().all(|p| {
                (c.args.iter().find(|a| a.name.name == p.feature.name))
                    .is_none_or(|a| passes(p, a.value.value))
            })
        });
        action && params
    };
    match active.is_empty() {
        true => !allowed(None),
        false => active
            .iter()
            .filter(|&&r| rules[r].strength.value == best)
            .any(|&r| !allowed(Some(&rules[r].action))),
    }
}

/// The prover's verdict on a case, with the counterexample confirmed.
fn verdict(rules: &[Rule], expect: &Expect, checked: &Checked) -> Result<Verdict, TestCaseError> {
    let errors: Vec<_> = checked
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .collect();
    prop_assert!(
        errors.iter().all(|d| d.code == Code::ExpectFails),
        "{:?}",
        errors
    );
    prop_assert_eq!(checked.rules.len(), rules.len());
    let v = verify::verify(
        &checked.rules,
        &checked.expects[0],
        &checked.vocab,
        verify::DEFAULT_BUDGET,
    );
    let fails = checked
        .diagnostics
        .iter()
        .any(|d| d.code == Code::ExpectFails);
    // A file without rules (one of expectations only) is not judged.
    let judged = !rules.is_empty() && matches!(v, Verdict::Fails(_));
    prop_assert_eq!(fails, judged, "check reports what the prover finds");
    if let Verdict::Fails(cx) = &v {
        prop_assert!(
            breaks(rules, expect, &checked.vocab, &cx.percept),
            "not a counterexample: {:?}",
            cx
        );
    }
    Ok(v)
}

/// Every state of the tiny vocabulary: each own reading, with each set of
/// kinds of track the count allows (repeated up to the count; at the top
/// count, any number).
fn every_tiny_state() -> Vec<Percept> {
    let cells: Vec<[f64; 2]> = (0..3)
        .flat_map(|k| (0..3).map(move |n| [k as f64, n as f64]))
        .collect();
    let mut out = Vec::new();
    for stall in [0.0, 1.0] {
        for count in 0..=3usize {
            for subset in 0u32..1 << cells.len() {
                let chosen: Vec<&[f64; 2]> = (0..cells.len())
                    .filter(|&c| subset & 1 << c != 0)
                    .map(|c| &cells[c])
                    .collect();
                let fits = match count {
                    0 => chosen.is_empty(),
                    3 => !chosen.is_empty(),
                    c => !chosen.is_empty() && chosen.len() <= c,
                };
                if !fits {
                    continue;
                }
                let n = count.max(chosen.len());
                let mut p = Percept::new(2, 2, n);
                p.sensors = vec![stall, n as f64];
                for i in 0..n {
                    p.push_track(chosen[i.min(chosen.len() - 1)]);
                }
                out.push(p);
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn on_a_tiny_vocabulary_the_prover_agrees_with_every_state(seed in any::<u64>(), n in 0usize..10) {
        let (_, checked) = check_source(TINY, &|p: &str| Err(p.to_string()));
        let vocab = checked.vocab;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (rules, expect, checked) = random_case(&mut rng, TINY, &vocab, n);
        if checked.expects.is_empty() {
            return Ok(()); // an expectation that did not check (a condition that never holds)
        }
        let v = verdict(&rules, &expect, &checked)?;
        prop_assert_ne!(&v, &Verdict::Undecided);
        let broken = every_tiny_state().into_iter().find(|p| breaks(&rules, &expect, &vocab, p));
        prop_assert_eq!(matches!(v, Verdict::Holds), broken.is_none(), "some state breaks it: {:?}", broken);
    }

    #[test]
    fn on_the_standard_vocabulary_no_drawn_state_breaks_a_proved_expectation(seed in any::<u64>(), n in 0usize..24) {
        let vocab = standard_vocabulary();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (rules, expect, checked) = random_case(&mut rng, "", &vocab, n);
        if checked.expects.is_empty() {
            return Ok(());
        }
        if verdict(&rules, &expect, &checked)? == Verdict::Holds {
            let count = vocab.sensor(TRACK_COUNT).unwrap();
            for _ in 0..300 {
                let n_tracks = rng.random_range(0..=6);
                let mut p = rulegen::robot_percept(&mut rng, &vocab, n_tracks);
                p.sensors[count] = n_tracks as f64;
                prop_assert!(!breaks(&rules, &expect, &vocab, &p), "proved, yet broken by {:?}", p);
            }
        }
    }
}

/// The property tests are not vacuous: of fixed cases, some expectations
/// hold and some fail.
#[test]
fn random_expectations_both_hold_and_fail() {
    let vocab = standard_vocabulary();
    let (mut holds, mut fails) = (0, 0);
    for seed in 0..60 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (rules, expect, checked) = random_case(&mut rng, "", &vocab, 12);
        if checked.expects.is_empty() {
            continue;
        }
        match verdict(&rules, &expect, &checked).unwrap() {
            Verdict::Holds => holds += 1,
            Verdict::Fails(_) => fails += 1,
            Verdict::Undecided => panic!("undecided at seed {seed}"),
        }
    }
    assert!(holds >= 5 && fails >= 5, "{holds} held, {fails} failed");
}

/// A search beyond its budget is no answer, and `srmc check` warns of it.
#[test]
fn a_spent_budget_is_undecided() {
    let src = include_str!("check/ok_expect.srm");
    let (_, checked) = check_source(src, &|p: &str| Err(p.to_string()));
    let e = &checked.expects[0];
    let v = verify::verify(&checked.rules, e, &checked.vocab, 3);
    assert_eq!(v, Verdict::Undecided);
    let d = check::expect::diagnostic(&checked.rules, e, &checked.vocab, &v, None).unwrap();
    assert_eq!(d.code, Code::ExpectUndecided);
    assert_eq!(
        verify::verify(&checked.rules, e, &checked.vocab, verify::DEFAULT_BUDGET),
        Verdict::Holds
    );
}
