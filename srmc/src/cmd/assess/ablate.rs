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

/// The table of `file`'s rules (named `names`), each row the mean reward
/// without that rule (`without[r]`) and its change from `whole`'s, most
/// costly absence first; `per` seeds per scenario.
pub fn table(
    file: &str,
    names: &[&str],
    whole: &[f64],
    without: &[Vec<f64>],
    usage: &Usage,
    per: usize,
) -> String {
    let base = scenario_means(whole, per);
    let mean = Summary::of(whole).mean;
    let fired_all: u64 = usage.fired.iter().sum();
    let mut rows: Vec<(f64, usize)> = without
        .iter()
        .enumerate()
        .map(|(r, rw)| (Summary::of(rw).mean - mean, r))
        .collect();
    rows.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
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
    for (change, r) in rows {
        let rw = &without[r];
        let p = if rw == whole {
            "same".to_string()
        } else {
            paired(&scenario_means(rw, per), &base, Alternative::TwoSided)
                .map_or("-".to_string(), |t| format!("{:.3}", t.p))
        };
        let fired = usage.fired.get(r).copied().unwrap_or(0);
        let share = if fired_all == 0 {
            0.0
        } else {
            100.0 * fired as f64 / fired_all as f64
        };
        out.push_str(&format!(
            "{:<width$}  {:>6.3}  {change:>+7.3}  {p:>7}  {share:>5.1}%\n",
            names[r],
            Summary::of(rw).mean,
        ));
    }
    out.push_str(
        "(change: the mean reward without the rule, less the whole rulebase's; p: paired t test on scenario means; \"same\": every episode as with it)\n",
    );
    out
}
