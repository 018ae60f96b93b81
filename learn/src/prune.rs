//! Pruning a rulebase: removing, one at a time, the rules and tests it does
//! as well without (reduced-error pruning), so that what goes to a robot is
//! no bigger than its behaviour needs.
//!
//! A pass tries each rule, least fired first: first the whole rule, then, if
//! it stays, each of its conjuncts from last to first (a sensor test or a
//! whole `[NOT] EXIST` group) and each test inside a group that stays. A
//! removal is kept when the rulebase without it scores at least the
//! original's score less the tolerance, so the loss over all kept removals
//! is bounded by the tolerance on the scoring episodes; and, if asked, when
//! it still decides as the original does in a given share of the states
//! the original leads the robots into (its agreement), so that all kept
//! removals together change at most that share of the decisions. A removal whose rule
//! no longer checks (an `ApproachTarget` rule losing the group that finds
//! its target) is not tried, nor is one after which an expectation given
//! no longer holds (proved over every state, `srm_compiler::verify`): the
//! pruning keeps what they ask for. Passes repeat until one keeps nothing.
//!
//! Scoring is the caller's (simulated episodes, in `srmc prune`), as is
//! keeping a record of the scores to resume from.

use srm_compiler::ast::{Conjunct, File, Item, Rule};
use srm_compiler::check::check_rule;
use srm_compiler::cond::CheckedExpect;
use srm_compiler::print::print_condition;
use srm_compiler::verify::{self, Verdict};
use srm_compiler::vocab::Vocabulary;

/// How much a pruning may lose, and how long it goes on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// A removal is kept if the score stays at least the original's minus this.
    pub tolerance: f64,
    /// At most this many passes.
    pub max_passes: usize,
    /// If set, a removal is also kept only if the rulebase without it
    /// decides as the original does in at least this share of robot-steps
    /// ([`Scorer::agreement`]).
    pub agreement: Option<f64>,
}

/// What one removal takes away from a rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Removal {
    /// The whole rule.
    Rule,
    /// Top-level conjunct `i`: a sensor test or a whole group.
    Conjunct(usize),
    /// Test `test` of the group that is top-level conjunct `group`.
    InGroup { group: usize, test: usize },
}

/// One removal tried, its score, and whether it was kept.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// 1-based pass number.
    pub pass: usize,
    /// The rule it was tried on.
    pub rule: String,
    /// The test or group taken away, as written and quoted (`` `Stall =
    /// false` ``, `` `Range < 1` in `EXIST (...)` ``); `None` for the whole
    /// rule.
    pub removed: Option<String>,
    /// The score without it.
    pub score: f64,
    /// Its agreement with the original, when it was asked for: only with
    /// [`Options::agreement`], and only if the score was enough.
    pub agreement: Option<f64>,
    pub kept: bool,
    /// Rules and tests the rulebase has after this step.
    pub rules: usize,
    pub tests: usize,
}

impl Step {
    /// "rule X", "`Stall = false` of X", "`Range < 1` in `EXIST (...)` of X".
    pub fn describe(&self) -> String {
        describe(&self.rule, &self.removed)
    }
}

/// Where a pruning is: `done` of the `of` removals its current pass tries
/// at most (skipped ones count as done).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    pub pass: usize,
    pub done: usize,
    pub of: usize,
}

/// A removal not tried because an expectation would no longer hold.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refusal {
    /// The removal, as [`Step::describe`] puts it.
    pub removal: String,
    /// The first expectation it would break (fail, or leave unproved).
    pub expectation: String,
}

/// The result of a pruning.
#[derive(Clone, Debug, PartialEq)]
pub struct Pruned {
    /// The file with the removals kept; its other items are untouched.
    pub file: File,
    /// Every removal tried, in order.
    pub steps: Vec<Step>,
    /// The removals the expectations kept out, each once, in order.
    pub refused: Vec<Refusal>,
    /// Passes made.
    pub passes: usize,
}

impl Pruned {
    /// The removals kept.
    pub fn kept(&self) -> impl Iterator<Item = &Step> {
        self.steps.iter().filter(|s| s.kept)
    }
}

/// What a pruning asks of its caller.
pub trait Scorer {
    /// What stops the pruning.
    type Error;
    /// The score of `candidate`, the file as it would be without what
    /// `step` describes (its `score` is not yet set). `enough` is the least
    /// score it is kept with: once the candidate cannot reach it, a scorer
    /// may stop and return any number below it, which prunes alike.
    fn score(&mut self, candidate: &File, step: &Step, enough: f64) -> Result<f64, Self::Error>;
    /// The share of decisions in which `candidate` does what the original
    /// does, in the states the original leads the robots into; asked only
    /// with [`Options::agreement`], after [`Scorer::score`] was enough.
    /// `enough` is that option: as for the score, once the candidate cannot
    /// reach it a scorer may stop and return any number below it.
    fn agreement(&mut self, candidate: &File, step: &Step, enough: f64)
    -> Result<f64, Self::Error>;
    /// `step` is done: scored, and kept or not.
    fn stepped(&mut self, _step: &Step) -> Result<(), Self::Error> {
        Ok(())
    }
    /// The pruning is at `at`: at the start of each pass, and after every
    /// removal tried or skipped.
    fn progress(&mut self, _at: Progress) {}
}

/// Prunes the rules of `file` (checked against `vocab`), whose score is
/// `baseline` and whose rules fired `fired[i]` times (rule items in file
/// order) when it was scored, keeping every expectation of `expects` (which
/// the file's rules meet) holding; `scorer` scores the candidates, and its
/// error stops the pruning.
pub fn prune<S: Scorer + ?Sized>(
    file: File,
    vocab: &Vocabulary,
    baseline: f64,
    fired: &[u64],
    expects: &[CheckedExpect],
    options: Options,
    scorer: &mut S,
) -> Result<Pruned, S::Error> {
    let mut order: Vec<(u64, usize, String)> = rules(&file)
        .enumerate()
        .map(|(i, r)| (fired.get(i).copied().unwrap_or(0), i, r.name.name.clone()))
        .collect();
    order.sort();
    let mut pruner = Pruner {
        vocab,
        expects,
        refused: Vec::new(),
        threshold: baseline - options.tolerance,
        min_agreement: options.agreement,
        scorer,
        at: Progress {
            pass: 0,
            done: 0,
            of: 0,
        },
        file,
        steps: Vec::new(),
    };
    while pruner.at.pass < options.max_passes {
        pruner.at = Progress {
            pass: pruner.at.pass + 1,
            done: 0,
            of: removals(&pruner.file),
        };
        pruner.scorer.progress(pruner.at);
        let before = pruner.steps.len();
        for (_, _, name) in &order {
            pruner.pass_over(name)?;
        }
        if !pruner.steps[before..].iter().any(|s| s.kept) {
            break;
        }
    }
    Ok(Pruned {
        passes: pruner.at.pass,
        file: pruner.file,
        steps: pruner.steps,
        refused: pruner.refused,
    })
}

/// A pruning under way.
struct Pruner<'a, S: ?Sized> {
    vocab: &'a Vocabulary,
    /// What every kept removal must leave holding.
    expects: &'a [CheckedExpect],
    refused: Vec<Refusal>,
    /// The least score a kept removal has.
    threshold: f64,
    /// The least agreement a kept removal has, if any.
    min_agreement: Option<f64>,
    scorer: &'a mut S,
    at: Progress,
    /// The file with the removals kept so far.
    file: File,
    steps: Vec<Step>,
}

impl<S: Scorer + ?Sized> Pruner<'_, S> {
    /// Tries the removals of one pass on rule `name`: the rule, then (if it
    /// stays) its conjuncts from last to first, each group that stays
    /// followed by its tests from last to first. Going backwards keeps the
    /// positions of those not yet tried.
    fn pass_over(&mut self, name: &str) -> Result<(), S::Error> {
        if find(&self.file, name).is_none() || self.attempt(name, Removal::Rule)? {
            return Ok(());
        }
        let n = find(&self.file, name).map_or(0, |r| r.condition.len());
        for conjunct in (0..n).rev() {
            if self.attempt(name, Removal::Conjunct(conjunct))? {
                continue;
            }
            let m = match find(&self.file, name).map(|r| &r.condition[conjunct]) {
                Some(Conjunct::Exist(e)) => e.body.len(),
                _ => 0,
            };
            for test in (0..m).rev() {
                let group = conjunct;
                self.attempt(name, Removal::InGroup { group, test })?;
            }
        }
        Ok(())
    }

    /// Scores the file without `removal` of rule `name`, keeping the
    /// removal if it scores well enough; whether it did.
    fn attempt(&mut self, name: &str, removal: Removal) -> Result<bool, S::Error> {
        self.at.done += 1;
        self.scorer.progress(self.at);
        let Some((candidate, removed)) = remove(&self.file, name, removal, self.vocab) else {
            return Ok(false);
        };
        if let Some(e) = self.broken(&candidate) {
            let removal = Refusal {
                removal: describe(name, &removed),
                expectation: e.name.clone(),
            };
            if !self.refused.contains(&removal) {
                self.refused.push(removal);
            }
            return Ok(false);
        }
        let mut step = Step {
            pass: self.at.pass,
            rule: name.to_string(),
            removed,
            score: f64::NAN,
            agreement: None,
            kept: false,
            rules: rules(&candidate).count(),
            tests: tests(&candidate),
        };
        step.score = self.scorer.score(&candidate, &step, self.threshold)?;
        let enough = step.score >= self.threshold;
        if let (true, Some(min)) = (enough, self.min_agreement) {
            let agreement = self.scorer.agreement(&candidate, &step, min)?;
            step.agreement = Some(agreement);
            step.kept = agreement >= min;
        } else {
            step.kept = enough;
        }
        if step.kept {
            self.file = candidate;
        } else {
            step.rules = rules(&self.file).count();
            step.tests = tests(&self.file);
        }
        let kept = step.kept;
        self.scorer.stepped(&step)?;
        self.steps.push(step);
        Ok(kept)
    }
}

impl<S: ?Sized> Pruner<'_, S> {
    /// The first expectation that does not hold (or is not proved) for the
    /// rules of `candidate`, whose rules all check.
    fn broken(&self, candidate: &File) -> Option<&CheckedExpect> {
        if self.expects.is_empty() {
            return None;
        }
        let rules: Vec<_> = rules(candidate)
            .filter_map(|r| check_rule(r, self.vocab).ok())
            .collect();
        let verdicts = verify::verify_all(&rules, self.expects, self.vocab, verify::DEFAULT_BUDGET);
        let broken = verdicts.iter().position(|v| *v != Verdict::Holds)?;
        Some(&self.expects[broken])
    }
}

/// "rule X", or "`what` of X": a removal of rule `rule` in words.
fn describe(rule: &str, removed: &Option<String>) -> String {
    match removed {
        None => format!("rule {rule}"),
        Some(what) => format!("{what} of {rule}"),
    }
}

/// Gives the rules of `file` strengths of the fewest decimals (two at
/// least) that keep their order and their ties, which changes no decision:
/// the engine fires the strongest active rule and draws among equals, so
/// only the order of strengths matters. Each distinct strength moves to
/// the shortest decimal nearer to it than to its neighbours (0.560289 to
/// 0.56; 0.494916 beside 0.495294 to 0.495).
pub fn round_strengths(file: &mut File) {
    let mut distinct: Vec<f64> = rules(file).map(|r| r.strength.value).collect();
    distinct.sort_by(|a, b| b.total_cmp(a));
    distinct.dedup();
    let rounded = readable(&distinct);
    for item in &mut file.items {
        if let Item::Rule(r) = item
            && let Some(i) = distinct.iter().position(|&s| s == r.strength.value)
        {
            r.strength.value = rounded[i];
        }
    }
}

/// For distinct strengths in [0, 1], strongest first: the shortest decimal
/// (two decimals at least) inside each one's cell, the values nearer to it
/// than to its neighbours (up to 1 above the first, down to 0 below the
/// last).
fn readable(distinct: &[f64]) -> Vec<f64> {
    let n = distinct.len();
    (0..n)
        .map(|i| {
            let v = distinct[i];
            let hi = if i == 0 {
                1.0
            } else {
                (distinct[i - 1] + v) / 2.0
            };
            let lo = if i + 1 == n {
                0.0
            } else {
                (v + distinct[i + 1]) / 2.0
            };
            let inside =
                |c: f64| (c < hi || (i == 0 && c <= hi)) && (c > lo || (i + 1 == n && c >= lo));
            (2..=15)
                .map(|d| {
                    let scale = 10f64.powi(d);
                    (v * scale).round() / scale
                })
                .find(|&c| inside(c))
                .unwrap_or(v)
        })
        .collect()
}

/// The rules of `file`, in order.
pub fn rules(file: &File) -> impl Iterator<Item = &Rule> {
    file.items.iter().filter_map(|i| match i {
        Item::Rule(r) => Some(r),
        _ => None,
    })
}

/// The tests (sensor and track attribute predicates) of all rules of `file`.
pub fn tests(file: &File) -> usize {
    fn count(conjuncts: &[Conjunct]) -> usize {
        conjuncts
            .iter()
            .map(|c| match c {
                Conjunct::Pred(_) => 1,
                Conjunct::Exist(e) => count(&e.body),
            })
            .sum()
    }
    rules(file).map(|r| count(&r.condition)).sum()
}

/// How many removals a pass over `file` tries at most: each rule, each
/// conjunct and each test inside a group.
fn removals(file: &File) -> usize {
    rules(file)
        .map(|r| {
            1 + r
                .condition
                .iter()
                .map(|c| match c {
                    Conjunct::Exist(e) => 1 + e.body.len(),
                    Conjunct::Pred(_) => 1,
                })
                .sum::<usize>()
        })
        .sum()
}

/// The rule called `name` in `file`.
fn find<'f>(file: &'f File, name: &str) -> Option<&'f Rule> {
    rules(file).find(|r| r.name.name == name)
}

/// `file` without `removal` of rule `name`, and the text of what went
/// (`None` for the whole rule); `None` if there is no such part, if it is
/// the only test of a group (a group needs one), or if the rule would no
/// longer check.
fn remove(
    file: &File,
    name: &str,
    removal: Removal,
    vocab: &Vocabulary,
) -> Option<(File, Option<String>)> {
    let at = file
        .items
        .iter()
        .position(|i| matches!(i, Item::Rule(r) if r.name.name == name))?;
    let mut out = file.clone();
    if removal == Removal::Rule {
        out.items.remove(at);
        return Some((out, None));
    }
    let Item::Rule(rule) = &mut out.items[at] else {
        return None;
    };
    let removed = match removal {
        Removal::Conjunct(i) if i < rule.condition.len() => {
            format!("`{}`", print_condition(&[rule.condition.remove(i)]))
        }
        Removal::InGroup { group, test } => {
            let whole = print_condition(rule.condition.get(group..=group)?);
            let Some(Conjunct::Exist(e)) = rule.condition.get_mut(group) else {
                return None;
            };
            if test >= e.body.len() || e.body.len() < 2 {
                return None;
            }
            format!("`{}` in `{whole}`", print_condition(&[e.body.remove(test)]))
        }
        _ => return None,
    };
    check_rule(rule, vocab).ok()?;
    Some((out, Some(removed)))
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use srm_compiler::check::{check_source, standard_vocabulary};
    use srm_compiler::print::print_file;

    use super::*;
    use crate::create::random_rule;

    const RULES: &str = "
RULE Keep (strength = 0.9)
IF    Stall = false AND No_of_tracks > 0 AND
EXIST ( Range < 2 AND Identity = Robot )
THEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)

RULE Go (strength = 0.8)
IF    Target_in_gripper = false AND
EXIST ( Range < 3 AND Bearing = [-30, 30] AND Identity = Target )
THEN  Action = ApproachTarget (Speed = 0.5)

RULE Wander (strength = 0.1)
THEN  Action = MoveStraight (Speed = 0.7)
";

    fn parsed(src: &str) -> File {
        let (file, checked) = check_source(src, &|p| Err(format!("no {p}")));
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        file
    }

    fn run(
        src: &str,
        fired: &[u64],
        options: Options,
        score: &dyn Fn(&File) -> f64,
    ) -> (Pruned, Vec<Progress>) {
        run_agreeing(src, fired, options, score, &|_| 1.0)
    }

    fn run_agreeing(
        src: &str,
        fired: &[u64],
        options: Options,
        score: &dyn Fn(&File) -> f64,
        agreement: &dyn Fn(&File) -> f64,
    ) -> (Pruned, Vec<Progress>) {
        let file = parsed(src);
        let (_, checked) = check_source(src, &|p| Err(format!("no {p}")));
        let baseline = score(&file);
        let mut by = By {
            early: false,
            score,
            agreement,
            seen: Vec::new(),
            stepped: Vec::new(),
        };
        let pruned = prune(
            file,
            &standard_vocabulary(),
            baseline,
            fired,
            &checked.expects,
            options,
            &mut by,
        )
        .unwrap();
        assert_eq!(by.stepped, pruned.steps, "every step is reported once done");
        (pruned, by.seen)
    }

    /// Scores by a function of the file, recording what it hears; `early`,
    /// any score below what is enough as a number far below it.
    struct By<'a> {
        early: bool,
        score: &'a dyn Fn(&File) -> f64,
        agreement: &'a dyn Fn(&File) -> f64,
        seen: Vec<Progress>,
        stepped: Vec<Step>,
    }

    impl Scorer for By<'_> {
        type Error = ();
        fn score(&mut self, candidate: &File, step: &Step, enough: f64) -> Result<f64, ()> {
            assert!(step.score.is_nan() && !step.kept);
            let score = (self.score)(candidate);
            // As a scorer that stops early would: any number below.
            Ok(if self.early && score < enough {
                enough - 1.0
            } else {
                score
            })
        }
        fn agreement(&mut self, candidate: &File, step: &Step, enough: f64) -> Result<f64, ()> {
            assert!(step.score.is_finite() && step.agreement.is_none() && !step.kept);
            let agreement = (self.agreement)(candidate);
            Ok(if self.early && agreement < enough {
                enough - 1.0
            } else {
                agreement
            })
        }
        fn stepped(&mut self, step: &Step) -> Result<(), ()> {
            self.stepped.push(step.clone());
            Ok(())
        }
        fn progress(&mut self, at: Progress) {
            self.seen.push(at);
        }
    }

    const EXACT: Options = Options {
        tolerance: 0.0,
        max_passes: 5,
        agreement: None,
    };

    /// 1 while rule `name` is there and its condition has `test`, else 0.
    fn needs(name: &'static str, test: &'static str) -> impl Fn(&File) -> f64 {
        move |f| {
            let holds = find(f, name).is_some_and(|r| print_condition(&r.condition).contains(test));
            holds as u8 as f64
        }
    }

    #[test]
    fn what_an_expectation_asks_for_stays() {
        let expect = "
EXPECT GoForTargets
IF    Target_in_gripper = false AND Stall = true AND
EXIST ( Range < 3 AND Bearing = [-30, 30] AND Identity = Target )
THEN  Action = ApproachTarget
";
        let src = format!("{RULES}{expect}");
        let (pruned, _) = run(&src, &[], EXACT, &needs("Keep", "Stall = false"));
        // Asked before the score: Keep without `Stall = false` would turn
        // where Go is expected.
        let refused = ["`Stall = false` of Keep", "rule Go"].map(|removal| Refusal {
            removal: removal.into(),
            expectation: "GoForTargets".into(),
        });
        assert_eq!(pruned.refused, refused);
        let text = print_file(&pruned.file);
        assert!(
            text.contains("RULE Go (strength = 0.8)\nIF    EXIST ( Identity = Target )\nTHEN  Action = ApproachTarget"),
            "{text}"
        );
        assert!(
            text.contains("EXPECT GoForTargets"),
            "the file keeps it: {text}"
        );
        assert!(!text.contains("Wander"), "{text}");
    }

    #[test]
    fn what_the_score_does_not_need_goes() {
        let (pruned, _) = run(RULES, &[], EXACT, &needs("Keep", "Stall = false"));
        assert_eq!(
            print_file(&pruned.file),
            "RULE Keep (strength = 0.9)\nIF    Stall = false\nTHEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)\n"
        );
        let kept: Vec<String> = pruned.kept().map(Step::describe).collect();
        assert_eq!(
            kept,
            [
                "`EXIST (Range < 2 AND Identity = Robot)` of Keep",
                "`No_of_tracks > 0` of Keep",
                "rule Go",
                "rule Wander",
            ]
        );
        // The second pass tries what is left, keeps nothing and ends it.
        assert_eq!(pruned.passes, 2);
        let last: Vec<String> = pruned.steps[6..].iter().map(Step::describe).collect();
        assert_eq!(last, ["rule Keep", "`Stall = false` of Keep"]);
        assert!(pruned.steps[6..].iter().all(|s| s.pass == 2 && !s.kept));
    }

    #[test]
    fn a_removal_that_breaks_the_rule_is_not_tried() {
        let (pruned, _) = run(RULES, &[], EXACT, &needs("Go", ""));
        // ApproachTarget needs a group finding a target: that test and its
        // group stay, though the score would do without them.
        assert_eq!(
            print_file(&pruned.file),
            "RULE Go (strength = 0.8)\nIF    EXIST ( Identity = Target )\nTHEN  Action = ApproachTarget (Speed = 0.5)\n"
        );
        let tried: Vec<(String, bool)> = pruned
            .steps
            .iter()
            .map(|s| (s.describe(), s.kept))
            .collect();
        let group = "`EXIST (Range < 3 AND Bearing = [-30, 30] AND Identity = Target)`";
        assert_eq!(
            tried,
            [
                ("rule Keep".to_string(), true),
                ("rule Go".to_string(), false),
                (format!("`Bearing = [-30, 30]` in {group} of Go"), true),
                (
                    "`Range < 3` in `EXIST (Range < 3 AND Identity = Target)` of Go".to_string(),
                    true
                ),
                ("`Target_in_gripper = false` of Go".to_string(), true),
                ("rule Wander".to_string(), true),
                ("rule Go".to_string(), false),
            ]
        );
        let last = &pruned.steps[5];
        assert_eq!((last.rules, last.tests), (1, 1));
    }

    #[test]
    fn the_loss_of_all_kept_removals_stays_within_the_tolerance() {
        let src: String = (0..5)
            .map(|i| {
                format!("RULE R{i} (strength = 0.5)\nTHEN  Action = MoveStraight (Speed = 0.{i})\n")
            })
            .collect();
        // Each rule gone costs 0.004; the least fired go first.
        let score = |f: &File| 1.0 - 0.004 * (5 - rules(f).count()) as f64;
        let options = Options {
            tolerance: 0.01,
            max_passes: 5,
            agreement: None,
        };
        let (pruned, _) = run(&src, &[5, 4, 3, 2, 1], options, &score);
        let left: Vec<&str> = rules(&pruned.file).map(|r| r.name.name.as_str()).collect();
        assert_eq!(left, ["R0", "R1", "R2"]);
        let kept: Vec<String> = pruned.kept().map(Step::describe).collect();
        assert_eq!(kept, ["rule R4", "rule R3"]);
        assert_eq!((pruned.passes, pruned.steps.len()), (2, 8));
        assert!(pruned.steps.iter().all(|s| s.kept == (s.score >= 0.99)));
    }

    #[test]
    fn an_agreement_bound_keeps_only_removals_that_decide_alike_enough() {
        // The score needs nothing; each rule gone changes 3% of decisions,
        // `Keep`'s group 20%.
        let agreement = |f: &File| {
            let gone = 3 - rules(f).count();
            let group =
                find(f, "Keep").is_some_and(|r| !print_condition(&r.condition).contains("EXIST"));
            1.0 - 0.03 * gone as f64 - if group { 0.2 } else { 0.0 }
        };
        let options = Options {
            agreement: Some(0.95),
            ..EXACT
        };
        let (pruned, _) = run_agreeing(RULES, &[], options, &|_| 1.0, &agreement);
        let kept: Vec<String> = pruned.kept().map(Step::describe).collect();
        assert_eq!(
            kept[..2],
            [
                "rule Keep",
                "`Bearing = [-30, 30]` in `EXIST (Range < 3 AND Bearing = [-30, 30] AND Identity = Target)` of Go"
            ]
        );
        assert_eq!(
            rules(&pruned.file).count(),
            2,
            "one rule gone: 97%; two: 94%"
        );
        for s in &pruned.steps {
            let a = s
                .agreement
                .expect("asked of every candidate that scored enough");
            assert_eq!(s.kept, a >= 0.95, "{s:?}");
        }
        // A score that is not enough is not asked for its agreement.
        let (pruned, _) = run_agreeing(RULES, &[], options, &needs("Keep", "Stall"), &agreement);
        assert!(
            pruned
                .steps
                .iter()
                .all(|s| s.agreement.is_some() == (s.score >= 1.0))
        );
    }

    #[test]
    fn passes_stop_at_the_limit_and_progress_stays_within_its_pass() {
        let options = Options {
            tolerance: 0.0,
            max_passes: 1,
            agreement: None,
        };
        let (pruned, seen) = run(RULES, &[], options, &needs("Keep", "Stall = false"));
        assert_eq!(pruned.passes, 1);
        assert_eq!(seen[0].done, 0, "the pass's start is reported");
        assert!(seen.iter().all(|p| p.pass == 1 && p.done <= p.of));
        assert!(seen.windows(2).all(|w| w[0].done < w[1].done));
    }

    #[test]
    fn strengths_get_the_fewest_digits_that_keep_their_order() {
        let src: String = [
            0.887226, 0.560289, 0.495294, 0.494916, 0.485541, 0.472518, 0.472518, 0.1,
        ]
        .iter()
        .enumerate()
        .map(|(i, s)| {
            format!("RULE R{i} (strength = {s})\nTHEN  Action = MoveStraight (Speed = 0.5)\n")
        })
        .collect();
        let mut file = parsed(&src);
        round_strengths(&mut file);
        let strengths: Vec<f64> = rules(&file).map(|r| r.strength.value).collect();
        assert_eq!(strengths, [0.89, 0.56, 0.5, 0.495, 0.49, 0.47, 0.47, 0.1]);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Rounded strengths stay in [0, 1], keep every order and every tie,
        /// and each stays nearer its own value than any other's.
        #[test]
        fn rounding_keeps_the_order_of_strengths(mut raw in proptest::collection::vec(0.0f64..=1.0, 1..12), ties in proptest::collection::vec(any::<proptest::sample::Index>(), 0..4)) {
            for t in &ties {
                let (a, b) = (t.index(raw.len()), t.index(raw.len()).saturating_sub(1));
                raw[a] = raw[b];
            }
            let mut distinct = raw.clone();
            distinct.sort_by(|a, b| b.total_cmp(a));
            distinct.dedup();
            let rounded = readable(&distinct);
            prop_assert!(rounded.iter().all(|r| (0.0..=1.0).contains(r)));
            prop_assert!(rounded.windows(2).all(|w| w[0] > w[1]), "{distinct:?} -> {rounded:?}");
            for (i, (&r, &v)) in rounded.iter().zip(&distinct).enumerate() {
                for (j, &w) in distinct.iter().enumerate() {
                    if i != j {
                        prop_assert!((r - v).abs() < (r - w).abs(), "{v} -> {r}, nearer {w}");
                    }
                }
            }
        }

        /// Whatever the scores, the pruned file checks, its rules are the
        /// original's in their order, every kept step scored enough, and a
        /// scorer that stops early prunes alike.
        #[test]
        fn any_pruning_leaves_rules_that_check(seed in any::<u64>(), n in 1usize..8, tolerance in 0.0f64..0.3, agreeing in proptest::option::of(0.0f64..1.0)) {
            let vocab = standard_vocabulary();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let file = File {
                items: (0..n)
                    .map(|i| Item::Rule(random_rule(&vocab, &format!("R{i}"), 0.5, &mut rng)))
                    .collect(),
            };
            // A score that is any function of the rules' text.
            let score = |f: &File| {
                let h = srm_runtime::hash(print_file(f).as_bytes()) ^ seed;
                (h % 1000) as f64 / 1000.0
            };
            // And an agreement that is another.
            let agreement = |f: &File| {
                let h = srm_runtime::hash(print_file(f).as_bytes()) ^ seed.rotate_left(7);
                (h % 1000) as f64 / 1000.0
            };
            let baseline = score(&file);
            let options = Options { tolerance, max_passes: 3, agreement: agreeing };
            let mut by = By { early: false, score: &score, agreement: &agreement, seen: Vec::new(), stepped: Vec::new() };
            let pruned = prune(file.clone(), &vocab, baseline, &[], &[], options, &mut by).unwrap();
            // A scorer that stops early prunes alike.
            let mut early = By { early: true, score: &score, agreement: &agreement, seen: Vec::new(), stepped: Vec::new() };
            let alike = prune(file.clone(), &vocab, baseline, &[], &[], options, &mut early).unwrap();
            prop_assert_eq!(print_file(&alike.file), print_file(&pruned.file));
            prop_assert_eq!(alike.steps.len(), pruned.steps.len());
            let text = print_file(&pruned.file);
            let (_, checked) = check_source(&text, &|p| Err(format!("no {p}")));
            prop_assert!(!checked.has_errors(), "{text}\n{:?}", checked.diagnostics);
            let names = |f: &File| rules(f).map(|r| r.name.name.clone()).collect::<Vec<_>>();
            let before = names(&file);
            let after = names(&pruned.file);
            prop_assert!(after.iter().all(|n| before.contains(n)));
            prop_assert!(after.windows(2).all(|w| before.iter().position(|n| *n == w[0]) < before.iter().position(|n| *n == w[1])));
            for s in &pruned.steps {
                let agrees = s.agreement.zip(agreeing).is_none_or(|(a, min)| a >= min);
                prop_assert_eq!(s.kept, s.score >= baseline - tolerance && agrees);
            }
            prop_assert!(tests(&pruned.file) <= tests(&file));
            prop_assert!(pruned.passes <= 3);
        }
    }
}
