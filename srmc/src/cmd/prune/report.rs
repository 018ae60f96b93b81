//! What `srmc prune` tells: a line per pass, and the pruned rules with a
//! header of figures and a comment per rule.

use srm_compiler::ast::{File, Item};
use srm_compiler::print::print_file_annotated;
use srm_learn::assess::{Summary, Usage};
use srm_learn::experiment::stats::{Alternative, p_clause, paired};
use srm_learn::prune::{self, Pruned};

use super::journal::Entry;
use crate::words;

use super::Args;

/// The line of pass `pass` (from 1), from the `entries` of the journal so
/// far: removals tried and kept in it, and where the rules stand after it
/// (`start`: the original's rules and tests; `baseline` its reward).
pub fn pass_line(entries: &[Entry], pass: usize, baseline: f64, start: (usize, usize)) -> String {
    let upto: Vec<&Entry> = entries.iter().filter(|e| e.pass <= pass).collect();
    let (rules, tests) = upto.last().map_or(start, |e| (e.rules, e.tests));
    let score = upto
        .iter()
        .rev()
        .find(|e| e.kept)
        .map_or(baseline, |e| e.score.value);
    let this: Vec<&&Entry> = upto.iter().filter(|e| e.pass == pass).collect();
    let kept = this.iter().filter(|e| e.kept).count();
    // Removals that scored enough but would change too many decisions.
    let unlike = this
        .iter()
        .filter(|e| !e.kept && e.agreement.is_some())
        .count();
    let unlike = if unlike == 0 {
        String::new()
    } else {
        format!(" ({unlike} more scored enough but changed too many decisions)")
    };
    format!(
        "pass {pass}: {kept} of {} removals kept{unlike}; {rules} rules, {tests} tests, reward {score:.4} (original {baseline:.4})",
        this.len()
    )
}

/// What `srmc prune` prints: the pruned rules, with a header of figures and
/// a comment per rule.
pub struct Report<'a> {
    pub args: &'a Args,
    /// What it was scored on: "setup 1 with noise".
    pub scored_on: &'a str,
    pub source: &'a str,
    pub file: &'a File,
    pub pruned: &'a Pruned,
    /// Rewards on the scoring episodes, before and after.
    pub before: Summary,
    pub after: Summary,
    /// The pruned rules' usage on the scoring episodes.
    pub usage: &'a Usage,
    /// Rewards of the original and the pruned rules on the held-out episodes.
    pub check: &'a [Vec<f64>; 2],
    /// The pruned rules' agreement with the original (driving) on the
    /// scoring and on the held-out episodes.
    pub agreement: [f64; 2],
    /// Seeds per scenario there.
    pub per: usize,
    /// How many expectations the pruning kept holding.
    pub expects: usize,
}

impl Report<'_> {
    pub fn text(&self) -> String {
        let a = self.args;
        let count = |f: &File| (prune::rules(f).count(), prune::tests(f));
        let ((r0, t0), (r1, t1)) = (count(self.file), count(&self.pruned.file));
        let n = self.before.n;
        let scenarios = n / a.seeds as usize;
        let tried = self.pruned.steps.len();
        let kept = self.pruned.kept().count();
        let mut header = vec![
            format!(
                "Pruned by srmc prune from {}: {}, {}, tolerance {}{}.",
                self.source,
                self.scored_on,
                words::count(scenarios, "scenario")
                    + " x "
                    + &words::count(a.seeds as usize, "seed"),
                a.tolerance,
                a.agreement
                    .map_or(String::new(), |x| format!(", agreement at least {x}"))
            ),
            format!(
                "{r0} -> {}, {t0} -> {}: {kept} of {tried} removals kept in {}.",
                words::count(r1, "rule"),
                words::count(t1, "test"),
                words::count(self.pruned.passes, "pass")
            ),
            format!(
                "Mean reward in those {}: {:.4} -> {:.4}; {}.",
                words::count(n, "episode"),
                self.before.mean,
                self.after.mean,
                decided_alike(self.agreement[0])
            ),
            format!("{} {}.", self.held_out(), decided_alike(self.agreement[1])),
        ];
        let gone: Vec<&str> = self
            .pruned
            .kept()
            .filter(|s| s.removed.is_none())
            .map(|s| s.rule.as_str())
            .collect();
        header.push(
            "Strengths have the fewest digits that keep their order and ties, which changes no decision."
                .to_string(),
        );
        if !gone.is_empty() {
            header.push(format!("Rules removed: {}.", gone.join(", ")));
        }
        if self.expects > 0 {
            let refused: Vec<String> = self
                .pruned
                .refused
                .iter()
                .map(|r| format!("{} ({})", r.removal, r.expectation))
                .collect();
            let refused = match refused.is_empty() {
                true => String::new(),
                false => format!("; not tried, for them: {}", refused.join(", ")),
            };
            header.push(format!(
                "Proved to hold still: {}{refused}.",
                words::count(self.expects, "expectation")
            ));
        }
        // The ordinal of each item that is a rule.
        let ordinals: Vec<Option<usize>> = self
            .pruned
            .file
            .items
            .iter()
            .scan(0, |next, item| {
                Some(matches!(item, Item::Rule(_)).then(|| {
                    *next += 1;
                    *next - 1
                }))
            })
            .collect();
        let annotate = |i: usize| {
            let mut lines = if i == 0 { header.clone() } else { Vec::new() };
            if let (Some(r), Item::Rule(rule)) = (ordinals[i], &self.pruned.file.items[i]) {
                lines.push(self.rule_comment(r, &rule.name.name));
            }
            lines
        };
        if self.pruned.file.items.is_empty() {
            return header.iter().map(|l| format!("// {l}\n")).collect();
        }
        print_file_annotated(&self.pruned.file, &annotate)
    }

    /// The comparison on the held-out episodes.
    fn held_out(&self) -> String {
        let means = |r: &Vec<f64>| -> Vec<f64> {
            r.chunks(self.per).map(|c| Summary::of(c).mean).collect()
        };
        let [before, after] = [means(&self.check[0]), means(&self.check[1])];
        let (b, p) = (Summary::of(&self.check[0]), Summary::of(&self.check[1]));
        let test = match paired(&after, &before, Alternative::TwoSided) {
            Some(t) => format!(
                "paired t test on the {} scenario means: {}",
                after.len(),
                p_clause(t.p)
            ),
            None => "one scenario: no test".to_string(),
        };
        let seeds = match self.args.seeds {
            1 => "seed 2".to_string(),
            s => format!("seeds {} to {}", s + 1, 2 * s),
        };
        format!(
            "In {} that chose nothing ({seeds}): {:.4} -> {:.4}, {:+.4} ({test});",
            words::count(b.n, "episode"),
            b.mean,
            p.mean,
            p.mean - b.mean
        )
    }

    /// "fired 264 times, active in 279 robot-steps; pruned: `Stall = false`".
    fn rule_comment(&self, r: usize, name: &str) -> String {
        let at = |v: &[u64]| v.get(r).copied().unwrap_or(0);
        let fired = at(&self.usage.fired);
        let mut line = format!(
            "fired {}, active in {} robot-steps",
            words::count(fired as usize, "time"),
            at(&self.usage.active)
        );
        let removed: Vec<&str> = self
            .pruned
            .kept()
            .filter(|s| s.rule == name)
            .filter_map(|s| s.removed.as_deref())
            .collect();
        if !removed.is_empty() {
            line.push_str(&format!("; pruned: {}", removed.join(", ")));
        }
        line
    }
}

/// "the pruned rules decide as the original in 97.31% of its robot-steps".
fn decided_alike(agreement: f64) -> String {
    format!(
        "the pruned rules decide as the original in {:.2}% of the robot-steps it drives",
        100.0 * agreement
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cmd::prune::journal::Measure;

    fn entry(pass: usize, score: f64, agreement: Option<f64>, kept: bool) -> Entry {
        Entry {
            pass,
            score: Measure::exact(score),
            agreement: agreement.map(Measure::exact),
            kept,
            rules: 3,
            tests: 4,
            removal: "rule X".to_string(),
        }
    }

    #[test]
    fn a_pass_line_counts_removals_kept_and_those_that_changed_too_much() {
        let entries = [
            entry(1, 0.5, Some(1.0), true),
            entry(1, 0.5, Some(0.9), false),
            entry(1, 0.1, None, false),
            entry(2, 0.6, None, false),
        ];
        assert_eq!(
            pass_line(&entries, 1, 0.5, (5, 6)),
            "pass 1: 1 of 3 removals kept (1 more scored enough but changed too many decisions); 3 rules, 4 tests, reward 0.5000 (original 0.5000)"
        );
        assert_eq!(
            pass_line(&entries, 2, 0.5, (5, 6)),
            "pass 2: 0 of 1 removals kept; 3 rules, 4 tests, reward 0.5000 (original 0.5000)"
        );
    }
}
