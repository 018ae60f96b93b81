//! `srmc assess RULES.srm --ablate`: what each rule contributes. The rules
//! are scored again with each one left out in turn, on the same episodes,
//! and each change of the mean reward is tested against the whole
//! rulebase's (paired t test on scenario means): a rule whose absence costs
//! much carries the behaviour, one whose absence changes nothing is a
//! candidate for `srmc prune`.

use srm_compiler::cond::CheckedRule;
use srm_compiler::lower::lower;
use srm_compiler::vocab::Vocabulary;
use srm_learn::assess::{Summary, Usage, rewards};
use srm_learn::experiment::stats::{Alternative, paired};
use srm_learn::sim_eval::SimEvaluator;

use super::scenario_means;

/// The rewards on the same episodes of `rules` with each left out in turn.
pub fn without_each(
    rules: &[CheckedRule],
    vocab: &Vocabulary,
    eval: &SimEvaluator,
    seeds: &[u64],
    progress: &(dyn Fn() + Sync),
) -> Vec<Vec<f64>> {
    (0..rules.len())
        .map(|r| {
            let rest: Vec<CheckedRule> = rules
                .iter()
                .enumerate()
                .filter(|&(k, _)| k != r)
                .map(|(_, rule)| rule.clone())
                .collect();
            let program = lower(&rest, vocab);
            let n = eval.n_scenarios();
            rewards(eval, n, &program, program.strengths(), seeds, progress).0
        })
        .collect()
}

/// One rule left out: its index, the mean reward without it, the change
/// from the whole rulebase's, and the paired t test's p (`None` when every
/// episode went as with it, or with one scenario: no test).
pub struct Row {
    pub rule: usize,
    pub reward: f64,
    pub change: f64,
    pub same: bool,
    pub p: Option<f64>,
}

/// The rows of the rules left out (`without[r]`) against `whole`'s
/// rewards, most costly absence first; `per` seeds per scenario.
pub fn rows(whole: &[f64], without: &[Vec<f64>], per: usize) -> Vec<Row> {
    let base = scenario_means(whole, per);
    let mean = Summary::of(whole).mean;
    let mut rows: Vec<Row> = (without.iter().enumerate())
        .map(|(rule, rw)| {
            let same = rw == whole;
            Row {
                rule,
                reward: Summary::of(rw).mean,
                change: Summary::of(rw).mean - mean,
                same,
                p: (!same)
                    .then(|| paired(&scenario_means(rw, per), &base, Alternative::TwoSided))
                    .flatten()
                    .map(|t| t.p),
            }
        })
        .collect();
    rows.sort_by(|a, b| a.change.total_cmp(&b.change).then(a.rule.cmp(&b.rule)));
    rows
}

/// The table of `file`'s rules (named `names`), each row the mean reward
/// without that rule (`without[r]`) and its change from `whole`'s, most
/// costly absence first ([`rows`]); `per` seeds per scenario.
pub fn table(
    file: &str,
    names: &[&str],
    whole: &[f64],
    without: &[Vec<f64>],
    usage: &Usage,
    per: usize,
) -> String {
    let mean = Summary::of(whole).mean;
    let fired_all: u64 = usage.fired.iter().sum();
    let width = names
        .iter()
        .map(|n| n.chars().count())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut out = format!(
        "rules of `{file}` left out one at a time, on the same {} episodes (reward {mean:.3} with all):\n{:<width$}  {:>6}  {:>7}  {:>7}  {:>6}\n",
        whole.len(),
        "rule",
        "reward",
        "change",
        "p",
        "fired",
    );
    for row in rows(whole, without, per) {
        let p = match (row.same, row.p) {
            (true, _) => "same".to_string(),
            (false, Some(p)) => format!("{p:.3}"),
            (false, None) => "-".to_string(),
        };
        let fired = usage.fired.get(row.rule).copied().unwrap_or(0);
        let share = if fired_all == 0 {
            0.0
        } else {
            100.0 * fired as f64 / fired_all as f64
        };
        out.push_str(&format!(
            "{:<width$}  {:>6.3}  {:>+7.3}  {p:>7}  {share:>5.1}%\n",
            names[row.rule], row.reward, row.change,
        ));
    }
    out.push_str(
        "(change: the mean reward without the rule, less the whole rulebase's; p: paired t test on scenario means; \"same\": every episode as with it)\n",
    );
    out
}
