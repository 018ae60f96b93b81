//! Compiled programs back to rules: on random type-correct rulebases, of
//! the standard vocabulary and of a declared one, the rules read back from
//! the program file are the checked rules (the same names, strengths,
//! witnesses, and provably the same conditions and actions), print as text
//! that checks to them again, and that text compiles to the same bytes.

#[path = "../benches/support/rulegen.rs"]
mod rulegen;

use std::sync::Arc;

use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::ast::{Ident, Item, UseDecl, UseTarget};
use srm_compiler::check::{check_rule, check_source, standard_vocabulary};
use srm_compiler::cond::{CheckedRule, Condition};
use srm_compiler::decompile::{confirm, decompile, to_file};
use srm_compiler::lower::lower;
use srm_compiler::print::print_file;
use srm_compiler::vocab::Vocabulary;
use srm_runtime::Program;

/// A vocabulary of every kind of feature, with parameters and a `NEEDS`.
const DECLARED: &str = "PLATFORM Rover
SENSOR Stall : bool
SENSOR Battery : real [0, 100] %
SENSOR Mode : enum { Explore, Return, Charge }
SENSOR No_of_tracks : int [0, 8]
TRACK Range : real [0, 10] m
TRACK Bearing : real [-180, 180] deg
TRACK Kind : enum { Rover, Rock, Beacon }
TRACK Seen : int [0, 20]
ACTION Drive (Speed : real [0, 2] m/s)
ACTION Seek (Speed : real [0, 2] m/s) NEEDS EXIST (Kind = Beacon)
ACTION Halt
";

fn declared() -> Arc<Vocabulary> {
    let (_, checked) = check_source(DECLARED, &|_| Err("no files".into()));
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    checked.vocab
}

/// Random rules of `vocab` compiled, written to a file and read back from
/// it, printed under `header` and checked with `resolve`, as they are and
/// without the rules that can never hold; returns the number of tests the
/// rules make, to show the cases are not trivial.
fn round_trip(
    vocab: &Vocabulary,
    seed: u64,
    n_rules: usize,
    header: Option<Item>,
    resolve: srm_compiler::check::Resolver,
) -> Result<usize, TestCaseError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let checked: Vec<CheckedRule> = rulegen::rules(&mut rng, vocab, n_rules)
        .iter()
        .map(|r| check_rule(r, vocab).map_err(|e| TestCaseError::fail(format!("{e:?}"))))
        .collect::<Result<_, _>>()?;
    let tests = read_back(vocab, &checked, header.clone(), resolve)?;
    let satisfiable: Vec<CheckedRule> = (checked.into_iter())
        .filter(|r| !never(&r.condition))
        .collect();
    read_back(vocab, &satisfiable, header, resolve)?;
    Ok(tests)
}

/// [`round_trip`] of checked rules.
fn read_back(
    vocab: &Vocabulary,
    checked: &[CheckedRule],
    header: Option<Item>,
    resolve: srm_compiler::check::Resolver,
) -> Result<usize, TestCaseError> {
    let bytes = lower(checked, vocab).to_bytes();
    let program = Program::from_bytes(&bytes, Some(vocab.hash()))
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let rules = decompile(&program, vocab).map_err(TestCaseError::fail)?;
    prop_assert_eq!(rules.len(), checked.len());
    let mut tests = 0;
    for (a, b) in rules.iter().zip(checked) {
        prop_assert!(a.alike(b), "rule {} read back as another: {:?}", b.name, a);
        prop_assert_eq!(&a.name, &b.name);
        prop_assert_eq!(a.strength.to_bits(), b.strength.to_bits());
        prop_assert_eq!(a.witness, b.witness);
        tests += a.condition.own.tests.len();
        tests += (a.condition.groups.iter())
            .map(|g| g.conj.tests.len())
            .sum::<usize>();
    }
    let text = print_file(&to_file(&rules, vocab, header));
    let (_, again) = check_source(&text, resolve);
    confirm(&rules, &again).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
    let rebuilt = lower(&again.rules, &again.vocab);
    prop_assert_eq!(rebuilt.disasm(), program.disasm(), "{}", text);
    // A test that admits nothing reads back without the end points it was
    // written with; every other program compiles to the same bytes.
    if !rules.iter().any(|r| never(&r.condition)) {
        prop_assert_eq!(rebuilt.to_bytes(), bytes, "{}", text);
    }
    Ok(tests)
}

/// Whether some test of `c` admits nothing.
fn never(c: &Condition) -> bool {
    c.own.is_unsatisfiable() || c.groups.iter().any(|g| g.conj.is_unsatisfiable())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn standard_programs_read_back_as_their_rules(
        seed in any::<u64>(),
        n_rules in prop_oneof![0usize..24, 60usize..140],
    ) {
        round_trip(&standard_vocabulary(), seed, n_rules, None, &|_| Err("no files".into()))?;
    }

    #[test]
    fn declared_programs_read_back_as_their_rules(seed in any::<u64>(), n_rules in 0usize..40) {
        let header = Item::Use(UseDecl {
            target: UseTarget::Path { path: "rover.srm".into(), span: 0..0 },
            span: 0..0,
        });
        let resolve = |path: &str| match path {
            "rover.srm" => Ok(DECLARED.to_string()),
            _ => Err(format!("no file `{path}`")),
        };
        round_trip(&declared(), seed, n_rules, Some(header), &resolve)?;
    }
}

/// The random cases do test: the rules read back make tests of every kind.
#[test]
fn fixed_seeds_read_back_many_tests() {
    let vocab = standard_vocabulary();
    let tests: usize = (0..8)
        .map(|seed| round_trip(&vocab, seed, 20, None, &|_| Err("no files".into())).unwrap())
        .sum();
    assert!(tests > 8 * 20, "{tests} tests in 160 rules");
    let builtin = Item::Use(UseDecl {
        target: UseTarget::Builtin(Ident {
            name: "Pioneer3AT".into(),
            span: 0..0,
        }),
        span: 0..0,
    });
    round_trip(&vocab, 9, 20, Some(builtin), &|_| Err("no files".into())).unwrap();
}
