//! Two rulebases compared on the same episodes: each drives the robots in
//! turn while the other is asked, every robot-step, what it would have done
//! ([`srm_sim::shadow`]). Besides the rewards, how often they decide alike
//! in the states each one leads the robots into, and where they do not.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use rayon::prelude::*;
use srm_runtime::Program;
use srm_sim::RuleController;
use srm_sim::shadow::{Shadow, Tally};

use crate::evaluate::Episode;
use crate::sim_eval::SimEvaluator;

/// A rulebase with the strengths it fires by.
#[derive(Clone, Copy)]
pub struct Rules<'a> {
    pub program: &'a Program,
    pub strengths: &'a [f64],
}

impl<'a> Rules<'a> {
    /// A program firing by the strengths it was compiled with.
    pub fn of(program: &'a Program) -> Rules<'a> {
        Rules {
            program,
            strengths: program.strengths(),
        }
    }
}

/// The episodes one rulebase drove, with the other in its shadow.
#[derive(Clone, Debug, PartialEq)]
pub struct Driven {
    /// The reward of each (scenario, seed) episode, scenario-major: the
    /// same as the driver's alone.
    pub rewards: Vec<f64>,
    /// Its decisions against the shadow's, summed over the episodes.
    pub tally: Tally,
}

/// The comparison of rulebases `a` and `b`.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// `a` drove, `b` was asked.
    pub a_drives: Driven,
    /// `b` drove, `a` was asked.
    pub b_drives: Driven,
}

/// Runs every (scenario, seed) episode of `eval` twice, once with each
/// rulebase driving, in parallel, calling `progress` after each run. The
/// result does not depend on the number of threads.
///
/// # Panics
/// As [`drive`].
pub fn compare<'a>(
    eval: &SimEvaluator,
    a: Rules<'a>,
    b: Rules<'a>,
    seeds: &[u64],
    progress: &(dyn Fn() + Sync),
) -> Comparison {
    Comparison {
        a_drives: drive(eval, a, b, seeds, progress),
        b_drives: drive(eval, b, a, seeds, progress),
    }
}

/// Runs every (scenario, seed) episode of `eval` with `driver` driving and
/// `shadow` asked, in parallel, calling `progress` after each episode. The
/// tally's moments number the episodes scenario-major from 0, as the
/// rewards are. The result does not depend on the number of threads.
///
/// # Panics
/// If a program was not compiled against the simulator's vocabulary (which
/// [`SimEvaluator`] checks its vocabulary against) or its strengths do not
/// fit it.
pub fn drive<'a>(
    eval: &SimEvaluator,
    driver: Rules<'a>,
    shadow: Rules<'a>,
    seeds: &[u64],
    progress: &(dyn Fn() + Sync),
) -> Driven {
    let episodes = Episode::all(eval.n_scenarios(), seeds);
    let runs: Vec<(f64, Tally)> = episodes
        .par_iter()
        .enumerate()
        .map(|(k, &e)| {
            let run = shadowed(eval, driver, shadow, k, e);
            progress();
            run
        })
        .collect();
    let empty = Tally::new(driver.program.n_rules(), shadow.program.n_rules());
    Driven {
        rewards: runs.iter().map(|r| r.0).collect(),
        tally: runs.iter().fold(empty, |mut sum, r| {
            sum.merge(&r.1);
            sum
        }),
    }
}

/// Episode `e` (the `k`-th) with `driver` driving and `shadow` beside it:
/// the reward and the tally.
///
/// # Panics
/// As [`drive`].
fn shadowed<'a>(
    eval: &SimEvaluator,
    driver: Rules<'a>,
    shadow: Rules<'a>,
    k: usize,
    e: Episode,
) -> (f64, Tally) {
    let mut world = eval.world(e);
    let robots = world.robots().len();
    let controller = |r: Rules<'a>| {
        RuleController::new(r.program, r.strengths, robots)
            .expect("a program of the simulator's vocabulary")
    };
    let mut shadowed = Shadow::new(controller(driver), controller(shadow), k);
    let reward = eval.run(&mut world, e.scenario, &mut shadowed).reward;
    (reward, shadowed.tally)
}

/// How far below `enough` a bound must fall before [`agreement_until`]
/// stops: more than any rounding.
const STOP_MARGIN: f64 = 1e-9;

/// The share of robot-steps in which `shadow` would do as `driver`, with
/// `driver` driving, exactly as [`drive`]'s tally gives it; or, once it can
/// no longer reach `enough`, a number below `enough`, the episodes not
/// begun skipped. No episode decides more robot-steps than its robots
/// times its `t_max` (`most` in all), so after `d` differing robot-steps
/// the share is at most `1 - d / most`. Which episodes are skipped depends
/// on the threads' timing; which side of `enough` the answer is on does
/// not, nor does the share when it is reached.
///
/// # Panics
/// As [`drive`].
pub fn agreement_until<'a>(
    eval: &SimEvaluator,
    driver: Rules<'a>,
    shadow: Rules<'a>,
    seeds: &[u64],
    enough: f64,
) -> f64 {
    let episodes = Episode::all(eval.n_scenarios(), seeds);
    let most: u64 = episodes
        .iter()
        .map(|e| eval.most_robot_steps(e.scenario))
        .sum();
    let bound = |differ: u64| 1.0 - differ as f64 / most.max(1) as f64;
    let differ = AtomicU64::new(0);
    let stopped = AtomicBool::new(false);
    let tallies: Vec<Option<Tally>> = episodes
        .par_iter()
        .enumerate()
        .map(|(k, &e)| {
            if stopped.load(Ordering::Relaxed) {
                return None;
            }
            let (_, tally) = shadowed(eval, driver, shadow, k, e);
            let d = differ.fetch_add(tally.steps - tally.same, Ordering::Relaxed);
            if bound(d + tally.steps - tally.same) < enough - STOP_MARGIN {
                stopped.store(true, Ordering::Relaxed);
            }
            Some(tally)
        })
        .collect();
    if stopped.into_inner() {
        return bound(differ.into_inner());
    }
    let empty = Tally::new(driver.program.n_rules(), shadow.program.n_rules());
    tallies
        .iter()
        .flatten()
        .fold(empty, |mut sum, t| {
            sum.merge(t);
            sum
        })
        .agreement()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assess::rewards;
    use srm_compiler::check::{check_source, standard_vocabulary};
    use srm_compiler::lower::lower;

    fn program(src: &str) -> Program {
        let (_, checked) = check_source(src, &|p| Err(format!("no file {p}")));
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        lower(&checked.rules, &checked.vocab)
    }

    const APPROACH: &str = "
RULE Consume (strength = 0.9) IF Target_in_gripper = true THEN Action = ConsumeTarget
RULE Approach (strength = 0.5) IF EXIST (Identity = Target) THEN Action = ApproachTarget (Speed = 0.4)
RULE Avoid (strength = 0.3) IF EXIST (Range < 0.8) THEN Action = AvoidObstacle (Speed = 0.1, Turn_rate = 30)
RULE Wander (strength = 0.1) THEN Action = MoveStraight (Speed = 0.5)
";

    /// `APPROACH` without approaching, renamed and reordered.
    const NO_APPROACH: &str = "
RULE Roam (strength = 0.1) THEN Action = MoveStraight (Speed = 0.5)
RULE Dodge (strength = 0.3) IF EXIST (Range < 0.8) THEN Action = AvoidObstacle (Speed = 0.1, Turn_rate = 30)
RULE Consume (strength = 0.9) IF Target_in_gripper = true THEN Action = ConsumeTarget
";

    fn evaluator() -> SimEvaluator {
        let vocab = standard_vocabulary();
        SimEvaluator::for_setup("1", Some(&[0, 3]), None, 7, &vocab).unwrap()
    }

    /// The agreement is the tally's when it is enough, below `enough`
    /// otherwise, with one thread or two.
    #[test]
    fn the_agreement_is_exact_when_enough_and_below_otherwise() {
        let eval = evaluator();
        let (p, q) = (program(APPROACH), program(NO_APPROACH));
        let seeds = [1, 2, 3];
        let exact = drive(&eval, Rules::of(&p), Rules::of(&q), &seeds, &|| {})
            .tally
            .agreement();
        assert!(exact > 0.2 && exact < 0.99, "{exact}");
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for enough in [0.0, exact - 0.1, exact, exact + 1e-6, 0.99, 1.0] {
                let got = pool.install(|| {
                    agreement_until(&eval, Rules::of(&p), Rules::of(&q), &seeds, enough)
                });
                if exact >= enough {
                    assert_eq!(
                        got.to_bits(),
                        exact.to_bits(),
                        "{enough}, {threads} threads"
                    );
                } else {
                    assert!(
                        got < enough,
                        "{got} for {exact} at {enough}, {threads} threads"
                    );
                }
            }
        }
        let same = agreement_until(&eval, Rules::of(&p), Rules::of(&p), &seeds, 1.0);
        assert_eq!(same, 1.0);
    }

    #[test]
    fn a_rulebase_decides_like_itself_and_rewards_are_the_drivers() {
        let eval = evaluator();
        let p = program(APPROACH);
        let c = compare(&eval, Rules::of(&p), Rules::of(&p), &[1, 2], &|| {});
        let (alone, _) = rewards(&eval, 2, &p, p.strengths(), &[1, 2], &|| {});
        assert_eq!(c.a_drives.rewards, alone);
        assert_eq!(c.a_drives, c.b_drives);
        let t = &c.a_drives.tally;
        assert_eq!(t.same, t.steps);
        assert!(t.steps >= 2 * 2 * 10, "{} robot-steps", t.steps);
        assert!(t.differences().is_empty());
    }

    #[test]
    fn differences_name_the_rules_and_rewards_each_drivers() {
        let eval = evaluator();
        let (p, q) = (program(APPROACH), program(NO_APPROACH));
        let c = compare(&eval, Rules::of(&p), Rules::of(&q), &[1], &|| {});
        assert_eq!(
            c.a_drives.rewards,
            rewards(&eval, 2, &p, p.strengths(), &[1], &|| {}).0
        );
        assert_eq!(
            c.b_drives.rewards,
            rewards(&eval, 2, &q, q.strengths(), &[1], &|| {}).0
        );
        let t = &c.a_drives.tally;
        assert!(t.same > 0 && t.same < t.steps, "{} of {}", t.same, t.steps);
        let differences = t.differences();
        assert_eq!(
            differences.iter().map(|d| d.steps).sum::<u64>(),
            t.steps - t.same
        );
        // Only approaching differs: where `APPROACH` approaches, the other
        // dodges or roams (its rules 1 and 0).
        // The first moment of each is one where they decide so (the
        // strengths have no ties: no draw decides), in one of the episodes.
        let fires = |p: &Program, percept| {
            let mut scratch = srm_runtime::Scratch::new(p);
            let mut rng = rand::SeedableRng::seed_from_u64(0);
            let rng: &mut rand_chacha::ChaCha8Rng = &mut rng;
            srm_runtime::decide(p, percept, rng, &mut scratch).map(|d| d.rule)
        };
        for d in &differences {
            assert_eq!(d.driver, Some(1), "{d:?}");
            assert!(matches!(d.shadow, Some(0 | 1)), "{d:?}");
            assert!(d.first.episode < 2 && d.first.robot < 10, "{:?}", d.first);
            assert_eq!(fires(&p, &d.first.percept), d.driver);
            assert_eq!(fires(&q, &d.first.percept), d.shadow);
        }
        // Where the other drives, `APPROACH` would approach instead.
        for d in c.b_drives.tally.differences() {
            assert!(matches!(d.driver, Some(0 | 1)), "{d:?}");
            assert_eq!(d.shadow, Some(1), "{d:?}");
        }
    }

    #[test]
    fn the_comparison_does_not_depend_on_the_threads() {
        let eval = evaluator();
        let (p, q) = (program(APPROACH), program(NO_APPROACH));
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| compare(&eval, Rules::of(&p), Rules::of(&q), &[1, 2], &|| {}))
        };
        assert_eq!(run(1), run(3));
    }
}
