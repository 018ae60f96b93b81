//! The final choice: which rulebase a finished run returns.
//!
//! The paper selects "the best performing learned rulebase in these 15
//! generations". Each generation's fitness is a mean over one episode per
//! scenario, so the highest fitness ever scored is partly luck: the rulebase
//! that had it usually scores less on fresh episodes. With
//! `ga.final_episodes = k > 0`, the best rulebase of each generation (each
//! distinct one once, at most [`crate::learn_rules::MAX_CANDIDATES`], the
//! fittest) is scored again on `k` fresh episodes per scenario,
//! the same episodes for every candidate, and the one with the highest mean
//! is the result (the earliest on a tie); with `k = 0` the result is the
//! best fitness ever scored.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::assess::Summary;
use crate::evaluate::Episode;
use crate::learn_rules::{Learner, Progress, Purpose, derive};
use crate::rulebase::{RuleStats, Rulebase};

/// The result of the final choice.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Choice {
    /// The chosen rulebase: its fitness is the best it was scored during
    /// learning, its rules' counts are from the final episodes.
    pub rulebase: Rulebase,
    /// The generation it was the best of.
    pub generation: usize,
    pub scored: Scored,
}

/// How the chosen rulebase did in the final episodes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scored {
    /// Mean ± std of its rewards over the final episodes.
    pub mean: f64,
    pub std: f64,
    /// The distinct rulebases scored.
    pub candidates: usize,
    /// Episodes per candidate.
    pub episodes: usize,
}

impl Learner<'_> {
    /// The episodes the final choice runs per candidate.
    pub fn final_episodes(&self) -> usize {
        self.config.ga.final_episodes * self.config.scenarios.len()
    }

    /// Scores each of `candidates` on the final episodes and returns the
    /// best; `None` if there is nothing to choose from or the choice is off.
    /// The same in any thread count: each episode's result is computed
    /// alone and summed in a fixed order.
    pub fn choose(
        &self,
        candidates: &[(Rulebase, usize)],
        progress: &(dyn Fn(Progress) + Sync),
    ) -> Option<Choice> {
        let c = self.config;
        let per = self.final_episodes();
        if per == 0 || candidates.is_empty() {
            return None;
        }
        let episode = |j: usize| {
            let (scenario, k) = (j / c.ga.final_episodes, j % c.ga.final_episodes);
            Episode {
                scenario,
                key: derive(c.seed, Purpose::Final, &[scenario as u64, k as u64]),
            }
        };
        let results: Vec<(f64, Vec<u64>, Vec<u64>)> = (0..candidates.len() * per)
            .into_par_iter()
            .map(|at| {
                let e = self.evaluate(&candidates[at / per].0, episode(at % per));
                progress(Progress::Episode);
                (e.reward, e.active, e.fired)
            })
            .collect();
        let mut best: Option<(usize, Summary)> = None;
        for (i, runs) in results.chunks(per).enumerate() {
            let rewards: Vec<f64> = runs.iter().map(|r| r.0).collect();
            let summary = Summary::of(&rewards);
            if best.as_ref().is_none_or(|(_, b)| summary.mean > b.mean) {
                best = Some((i, summary));
            }
        }
        let (i, summary) = best?;
        let (rulebase, generation) = &candidates[i];
        let mut rulebase = rulebase.clone();
        let mut stats = vec![RuleStats::default(); rulebase.rules.len()];
        for (_, active, fired) in &results[i * per..(i + 1) * per] {
            for (st, (a, f)) in stats.iter_mut().zip(active.iter().zip(fired)) {
                st.active += a;
                st.fired += f;
            }
        }
        for (rule, st) in rulebase.rules.iter_mut().zip(stats) {
            rule.stats = st;
        }
        Some(Choice {
            rulebase,
            generation: *generation,
            scored: Scored {
                mean: summary.mean,
                std: summary.std,
                candidates: candidates.len(),
                episodes: per,
            },
        })
    }
}
