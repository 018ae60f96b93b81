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
//! best fitness ever scored. With expectations (`expect` in the
//! configuration), only the candidates that meet them all are chosen
//! from, if any does; else all are.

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
        let scores = self.score(candidates, Purpose::Final, progress);
        let eligible = self.eligible(candidates);
        best_of(candidates, &scores, &eligible, self.final_episodes()).map(|(_, choice)| choice)
    }

    /// Which of `candidates` may be chosen: those that meet every
    /// expectation, or all of them if none does.
    pub(crate) fn eligible(&self, candidates: &[(Rulebase, usize)]) -> Vec<bool> {
        let meets: Vec<bool> = candidates
            .iter()
            .map(|(rb, _)| self.expects.met_by(rb, &self.vocab))
            .collect();
        match meets.contains(&true) {
            true => meets,
            false => vec![true; candidates.len()],
        }
    }

    /// Each candidate's rewards on the `purpose` episodes (the final choice's
    /// count per scenario, keyed by the master seed), with its rules'
    /// counts over them, in the order of `candidates`.
    pub(crate) fn score(
        &self,
        candidates: &[(Rulebase, usize)],
        purpose: Purpose,
        progress: &(dyn Fn(Progress) + Sync),
    ) -> Vec<Scoring> {
        let c = self.config;
        let per = self.final_episodes();
        if per == 0 {
            return Vec::new();
        }
        let episode = |j: usize| {
            let (scenario, k) = (j / c.ga.final_episodes, j % c.ga.final_episodes);
            Episode {
                scenario,
                key: derive(c.seed, purpose, &[scenario as u64, k as u64]),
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
        results
            .chunks(per)
            .zip(candidates)
            .map(|(runs, (rb, _))| {
                let rewards: Vec<f64> = runs.iter().map(|r| r.0).collect();
                let mut stats = vec![RuleStats::default(); rb.rules.len()];
                for (_, active, fired) in runs {
                    for (st, (a, f)) in stats.iter_mut().zip(active.iter().zip(fired)) {
                        st.active += a;
                        st.fired += f;
                    }
                }
                Scoring {
                    summary: Summary::of(&rewards),
                    stats,
                }
            })
            .collect()
    }
}

/// How one candidate did on a choice's episodes.
pub(crate) struct Scoring {
    pub summary: Summary,
    /// Each rule's counts over those episodes.
    pub stats: Vec<RuleStats>,
}

/// The `eligible` candidate of highest mean in `scores` (the earliest on
/// a tie), and which it is, with its rules' counts from those episodes
/// (`episodes` per candidate).
pub(crate) fn best_of(
    candidates: &[(Rulebase, usize)],
    scores: &[Scoring],
    eligible: &[bool],
    episodes: usize,
) -> Option<(usize, Choice)> {
    let mut best: Option<usize> = None;
    for (i, s) in scores.iter().enumerate().filter(|&(i, _)| eligible[i]) {
        if best.is_none_or(|b| s.summary.mean > scores[b].summary.mean) {
            best = Some(i);
        }
    }
    let i = best?;
    let (rulebase, generation) = &candidates[i];
    let mut rulebase = rulebase.clone();
    for (rule, st) in rulebase.rules.iter_mut().zip(&scores[i].stats) {
        rule.stats = *st;
    }
    let choice = Choice {
        rulebase,
        generation: *generation,
        scored: Scored {
            mean: scores[i].summary.mean,
            std: scores[i].summary.std,
            candidates: candidates.len(),
            episodes,
        },
    };
    Some((i, choice))
}
