//! Scoring a fixed rulebase: rewards over every scenario of a setup and
//! several seeds, as the paper's "average team payoff over all trials", with
//! mean and standard deviation.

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

#[cfg(test)]
mod tests {
    use super::*;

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
