//! Scoring a fixed rulebase: rewards over every scenario of a setup and
//! several seeds, as the paper's "average team payoff over all trials", with
//! mean and standard deviation.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use srm_runtime::Program;

use crate::evaluate::{Episode, Evaluate, Evaluation};

/// The mean and sample standard deviation of some rewards.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    pub mean: f64,
    /// The sample standard deviation (n − 1 in the denominator); 0 for n < 2.
    pub std: f64,
    pub n: usize,
}

impl Summary {
    /// Summarizes `xs`.
    pub fn of(xs: &[f64]) -> Summary {
        let n = xs.len();
        if n == 0 {
            return Summary {
                mean: 0.0,
                std: 0.0,
                n,
            };
        }
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = if n < 2 {
            0.0
        } else {
            xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        };
        Summary {
            mean,
            std: var.sqrt(),
            n,
        }
    }
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{:.3} ± {:.3} (n = {})", self.mean, self.std, self.n)
    }
}

/// How often each rule fired and matched, summed over episodes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Usage {
    /// Per rule: robot-steps in which it fired.
    pub fired: Vec<u64>,
    /// Per rule: robot-steps in which it was active (matched).
    pub active: Vec<u64>,
}

impl Usage {
    fn of(e: Evaluation) -> Usage {
        Usage {
            fired: e.fired,
            active: e.active,
        }
    }

    fn add(mut self, other: Usage) -> Usage {
        let sum = |into: &mut Vec<u64>, from: Vec<u64>| {
            into.resize(into.len().max(from.len()), 0);
            into.iter_mut().zip(from).for_each(|(a, b)| *a += b);
        };
        sum(&mut self.fired, other.fired);
        sum(&mut self.active, other.active);
        self
    }
}

/// The reward of each (scenario, seed) pair, scenario-major, simulated in
/// parallel, calling `progress` after each episode; and each rule's usage
/// summed over the episodes. Neither depends on the number of threads (the
/// usage is integer sums).
pub fn rewards(
    evaluator: &(dyn Evaluate + Sync),
    n_scenarios: usize,
    program: &Program,
    strengths: &[f64],
    seeds: &[u64],
    progress: &(dyn Fn() + Sync),
) -> (Vec<f64>, Usage) {
    let episodes = Episode::all(n_scenarios, seeds);
    let (rewards, usages): (Vec<f64>, Vec<Usage>) = episodes
        .par_iter()
        .map(|&e| {
            let evaluation = evaluator.evaluate(program, strengths, e);
            progress();
            (evaluation.reward, Usage::of(evaluation))
        })
        .unzip();
    let usage = usages.into_iter().fold(Usage::default(), Usage::add);
    (rewards, usage)
}

/// How far below `enough` a bound must fall before [`mean_until`] stops:
/// more than the rounding of summing in another order, so that a stop is
/// never wrong.
const STOP_MARGIN: f64 = 1e-9;

/// The mean reward of `program` on the (scenario, seed) pairs, exactly as
/// [`Summary::of`] the [`rewards`]; or, once it can no longer reach
/// `enough`, a number below `enough`, the episodes not begun skipped. Every
/// reward of equation (2) is at most 1, so after episodes whose rewards
/// fall `lost` short of 1 in all, the mean is at most `1 - lost / n`.
/// Which episodes are skipped depends on the threads' timing; which side
/// of `enough` the answer is on does not, nor does the mean when it is
/// reached.
pub fn mean_until(
    evaluator: &(dyn Evaluate + Sync),
    n_scenarios: usize,
    program: &Program,
    strengths: &[f64],
    seeds: &[u64],
    enough: f64,
) -> f64 {
    let episodes = Episode::all(n_scenarios, seeds);
    let n = episodes.len() as f64;
    let lost = Mutex::new(0.0f64);
    let stopped = AtomicBool::new(false);
    let rewards: Vec<Option<f64>> = episodes
        .par_iter()
        .map(|&e| {
            if stopped.load(Ordering::Relaxed) {
                return None;
            }
            let reward = evaluator.evaluate(program, strengths, e).reward;
            let mut lost = lost.lock().unwrap_or_else(|p| p.into_inner());
            *lost += 1.0 - reward;
            if 1.0 - *lost / n < enough - STOP_MARGIN {
                stopped.store(true, Ordering::Relaxed);
            }
            Some(reward)
        })
        .collect();
    if stopped.into_inner() {
        let lost = lost.into_inner().unwrap_or_else(|p| p.into_inner());
        return 1.0 - lost / n;
    }
    let rewards: Vec<f64> = rewards.into_iter().flatten().collect();
    Summary::of(&rewards).mean
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use srm_compiler::check::check_source;
    use srm_compiler::lower::lower;

    /// Rewards from a table, by scenario and seed (the episode key's place
    /// among the seeds), and how many episodes it ran.
    struct Table {
        rewards: Vec<Vec<f64>>,
        seeds: Vec<u64>,
        ran: std::sync::atomic::AtomicUsize,
    }

    impl Evaluate for Table {
        fn evaluate(&self, _: &Program, _: &[f64], e: Episode) -> Evaluation {
            self.ran.fetch_add(1, Ordering::Relaxed);
            let keys = Episode::all(self.rewards.len(), &self.seeds);
            let k = keys
                .iter()
                .position(|x| *x == e)
                .expect("an episode of the table");
            let per = self.seeds.len();
            Evaluation {
                reward: self.rewards[k / per][k % per],
                active: Vec::new(),
                fired: Vec::new(),
                states: Vec::new(),
                robots: Vec::new(),
            }
        }
    }

    fn program() -> Program {
        let src = "RULE Go (strength = 0.5) THEN Action = MoveStraight (Speed = 0.5)";
        let (_, checked) = check_source(src, &|_| Err("no files".into()));
        lower(&checked.rules, &checked.vocab)
    }

    proptest! {
        /// On any rewards in [0, 1] and any `enough`, with one thread or
        /// two: the exact mean of `rewards` when it reaches `enough`, else
        /// a number below `enough`; and a mean well below `enough` stops
        /// before every episode is run.
        #[test]
        fn the_mean_is_exact_when_enough_and_below_otherwise(
            table in proptest::collection::vec(proptest::collection::vec(0.0f64..=1.0, 4), 1..6),
            enough in 0.0f64..=1.0,
            threads in 1usize..=2,
        ) {
            let seeds: Vec<u64> = (1..=4).collect();
            let table = Table { rewards: table, seeds: seeds.clone(), ran: Default::default() };
            let n = table.rewards.len();
            let program = program();
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let got = pool.install(|| mean_until(&table, n, &program, &[0.5], &seeds, enough));
            let ran = table.ran.swap(0, Ordering::Relaxed);
            let (all, _) = rewards(&table, n, &program, &[0.5], &seeds, &|| {});
            let mean = Summary::of(&all).mean;
            if mean >= enough {
                prop_assert_eq!(got.to_bits(), mean.to_bits());
            } else {
                prop_assert!(got < enough, "{} for a mean of {}", got, mean);
            }
            // One thread runs them in order: once the bound is below, it stops.
            if threads == 1 && mean + 1.0 / (4 * n) as f64 + 1e-6 < enough {
                prop_assert!(ran < 4 * n, "ran all {} episodes", ran);
            }
        }
    }

    #[test]
    fn summaries_use_the_sample_deviation() {
        let s = Summary::of(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(s.mean, 2.5);
        assert!((s.std - (5.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(Summary::of(&[0.7]).std, 0.0);
        assert_eq!(Summary::of(&[]).n, 0);
        assert_eq!(
            format!("{}", Summary::of(&[0.25, 0.75])),
            "0.500 ± 0.354 (n = 2)"
        );
    }
}
