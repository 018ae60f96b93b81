//! Independent runs: a result depends much on the seed (EXPERIMENTS.md,
//! "Learning itself"), so `srmc evolve --runs N` runs LearnRules N times and
//! keeps the best result.
//!
//! Run `k` (from 0) of a configuration of seed `S` is that configuration with
//! seed `S + k`, exactly the run `srmc evolve --seed S+k` makes. Each run
//! ends with its own final choice (`choose.rs`); the pick then scores every
//! run's result again on episodes of its own (`ga.final_episodes` per
//! scenario, keyed by `S`, the same for every run and unlike any run's own
//! episodes, which chose it), and the highest mean wins (the earliest run on
//! a tie). That mean is the best of N and flatters the winner, so the winner
//! is scored once more on as many episodes again, held out from every
//! choice: an unbiased estimate of what it does. With expectations, only
//! the results that meet them all are picked from, if any does.

use crate::assess::Summary;
use crate::choose::{Choice, best_of};
use crate::config::Config;
use crate::learn_rules::{Learner, Progress, Purpose};
use crate::rulebase::Rulebase;

/// The most runs `--runs` takes.
pub const MAX_RUNS: usize = 64;

/// The configuration of run `k` of `config`: its seed `k` further on
/// (wrapping past `u64::MAX`).
pub fn run_config(config: &Config, k: usize) -> Config {
    let mut run = config.clone();
    run.seed = config.seed.wrapping_add(k as u64);
    run
}

/// The outcome of the pick among runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Pick {
    /// Which run's result won (from 0).
    pub run: usize,
    /// The winner, scored on the pick's episodes (its rules' counts are from
    /// them).
    pub choice: Choice,
    /// Every run's mean ± std on those episodes, in run order.
    pub scores: Vec<Summary>,
    /// The winner's mean ± std on further episodes, which chose nothing.
    pub held_out: Summary,
}

impl Learner<'_> {
    /// Picks the best of `results`, the result of each run (rulebase and
    /// generation), in run order; `self` holds the configuration of run 0.
    /// `None` if there are none or `ga.final_episodes` is 0 (nothing to
    /// compare them on). Runs `(results + 1) × final_episodes()` episodes.
    /// The same in any thread count.
    pub fn pick(
        &self,
        results: &[(Rulebase, usize)],
        progress: &(dyn Fn(Progress) + Sync),
    ) -> Option<Pick> {
        let scored = self.score(results, Purpose::Pick, progress);
        let eligible = self.eligible(results);
        let (run, choice) = best_of(results, &scored, &eligible, self.final_episodes())?;
        let winner = [(choice.rulebase.clone(), choice.generation)];
        let held_out = self.score(&winner, Purpose::HeldOut, progress)[0].summary;
        Some(Pick {
            run,
            choice,
            scores: scored.iter().map(|s| s.summary).collect(),
            held_out,
        })
    }
}
