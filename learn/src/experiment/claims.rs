//! The claims of section 6 of the paper, each checked against the learned
//! rules' results with a stated test and criterion. Tests use scenario means
//! as the unit (see [`crate::experiment::stats`]); a claim whose setups were
//! not tested is reported as such.

use std::fmt::Write;

use crate::experiment::protocol::Rules;
use crate::experiment::stats::{self, Alternative, TTest, p_clause};
use crate::experiment::table::{Cell, Report};

/// How the results stand to a claim.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    Agrees,
    Partly,
    Differs,
    /// The setups it needs were not in the protocol.
    Untested,
}

impl Verdict {
    pub fn name(&self) -> &'static str {
        match self {
            Verdict::Agrees => "agrees",
            Verdict::Partly => "partly",
            Verdict::Differs => "differs",
            Verdict::Untested => "not tested",
        }
    }
}

/// One claim, the figures that bear on it, and the verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// The paper's section.
    pub section: &'static str,
    pub claim: &'static str,
    /// The test and the criterion used.
    pub test: &'static str,
    /// The figures obtained.
    pub evidence: String,
    pub verdict: Verdict,
}

/// Every claim of section 6, in the paper's order.
pub fn claims(r: &Report) -> Vec<Claim> {
    vec![
        learning_set(r),
        test_sets(r),
        target_positions(r),
        robot_numbers(r),
        layouts(r),
        scaled_down(r),
        transfer(r),
    ]
}

/// The claims as a markdown table, followed by how to read it.
pub fn markdown(r: &Report) -> String {
    let mut md = String::from("| § | Claim | Test and criterion | Ours | Verdict |\n");
    md.push_str("| --- | --- | --- | --- | --- |\n");
    for c in claims(r) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            c.section,
            c.claim,
            c.test,
            c.evidence,
            c.verdict.name()
        );
    }
    let _ = writeln!(
        md,
        "\nAll tests are on the learned rules' scenario means at α = {}. A difference that is \
         not significant is no proof of equality: with 2 to 6 scenarios per setup only large \
         differences can be detected, so read the confidence intervals.",
        r.protocol.alpha
    );
    md
}

fn learned<'a>(r: &'a Report, setup: &str, noise: bool) -> Option<&'a Cell> {
    r.row(setup, noise)?.cell(Rules::Learned)
}

fn untested(section: &'static str, claim: &'static str, test: &'static str, what: &str) -> Claim {
    Claim {
        section,
        claim,
        test,
        evidence: format!("{what} not in the protocol"),
        verdict: Verdict::Untested,
    }
}

/// `0.612 ± 0.154`.
fn mean_std(c: &Cell) -> String {
    let s = c.summary();
    format!("{:.3} ± {:.3}", s.mean, s.std)
}

/// `+0.052 (95% CI ± 0.110, p = 0.31)`.
fn diff(t: &TTest) -> String {
    format!(
        "{:+.3} (95% CI ± {:.3}, {})",
        t.estimate,
        t.ci95,
        p_clause(t.p)
    )
}

fn learning_set(r: &Report) -> Claim {
    let (section, claim) = (
        "6.1",
        "The learned rules beat the baseline on the learning set (setup 1).",
    );
    let test = "one-sided one-sample t test, mean > 0.35";
    let Some(c) = learned(r, "1", false) else {
        return untested(section, claim, test, "setup 1");
    };
    match c.versus_baseline(r.baseline) {
        Some(t) => Claim {
            section,
            claim,
            test,
            evidence: format!("{}; {}", mean_std(c), t.describe()),
            verdict: if t.p < r.protocol.alpha {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
        },
        None => untested(section, claim, test, "two scenarios of setup 1"),
    }
}

fn test_sets(r: &Report) -> Claim {
    let (section, claim) = (
        "5",
        "Good generalization or transfer, the paper's criterion: better than 0.35 on a test set (setups 2 to 6).",
    );
    let test = "one-sided one-sample t test on each test setup";
    let mut above = Vec::new();
    let mut not = Vec::new();
    for row in r.rows.iter().filter(|row| row.test.setup != "1") {
        let Some(c) = row.cell(Rules::Learned) else {
            continue;
        };
        match c.versus_baseline(r.baseline) {
            Some(t) if t.p < r.protocol.alpha => above.push(row.name()),
            Some(t) => not.push(format!(
                "{} ({:.3}, {})",
                row.name(),
                t.estimate,
                p_clause(t.p)
            )),
            None => not.push(format!("{} (n < 2)", row.name())),
        }
    }
    if above.is_empty() && not.is_empty() {
        return untested(section, claim, test, "test setups");
    }
    let verdict = match (above.is_empty(), not.is_empty()) {
        (_, true) => Verdict::Agrees,
        (true, false) => Verdict::Differs,
        (false, false) => Verdict::Partly,
    };
    let mut evidence = format!(
        "above the baseline on {} of {}",
        above.len(),
        above.len() + not.len()
    );
    if !not.is_empty() {
        let _ = write!(evidence, "; not on {}", not.join(", "));
    }
    Claim {
        section,
        claim,
        test,
        evidence,
        verdict,
    }
}

fn target_positions(r: &Report) -> Claim {
    let (section, claim) = (
        "6.1",
        "They are robust to new target positions (setup 2 against setup 1).",
    );
    let test =
        "setup 2 > 0.35 (one-sample), and no significant change from setup 1 (Welch, two-sided)";
    let (Some(one), Some(two)) = (learned(r, "1", false), learned(r, "2", false)) else {
        return untested(section, claim, test, "setup 1 or 2");
    };
    let (Some(base), Some(change)) = (
        two.versus_baseline(r.baseline),
        stats::welch(
            &two.scenario_means(),
            &one.scenario_means(),
            Alternative::TwoSided,
        ),
    ) else {
        return untested(section, claim, test, "two scenarios of setups 1 and 2");
    };
    let above = base.p < r.protocol.alpha;
    let same = change.p >= r.protocol.alpha;
    Claim {
        section,
        claim,
        test,
        evidence: format!(
            "setup 2: {} ({}); change from setup 1: {}",
            mean_std(two),
            base.describe(),
            diff(&change)
        ),
        verdict: match (above, same) {
            (true, true) => Verdict::Agrees,
            (false, false) => Verdict::Differs,
            _ => Verdict::Partly,
        },
    }
}

fn robot_numbers(r: &Report) -> Claim {
    let (section, claim) = (
        "6.2",
        "Performance rises with the number of robots (15 to 25), then saturates (30 and above).",
    );
    let test = "paired t tests over the shared target positions: 25 > 15 (one-sided), 35 vs 30 not different (two-sided)";
    let cells: Vec<Option<&Cell>> = ["3-15", "3-25", "3-30", "3-35"]
        .iter()
        .map(|s| learned(r, s, false))
        .collect();
    let [Some(c15), Some(c25), Some(c30), Some(c35)] = cells[..] else {
        return untested(section, claim, test, "setups 3-15, 3-25, 3-30 and 3-35");
    };
    let rise = stats::paired(
        &c25.scenario_means(),
        &c15.scenario_means(),
        Alternative::Greater,
    );
    let flat = stats::paired(
        &c35.scenario_means(),
        &c30.scenario_means(),
        Alternative::TwoSided,
    );
    let (Some(rise), Some(flat)) = (rise, flat) else {
        return untested(section, claim, test, "two scenarios of setup 3");
    };
    let means: Vec<String> = ["3-15", "3-20", "3-25", "3-30", "3-35"]
        .iter()
        .filter_map(|s| learned(r, s, false).map(|c| format!("{:.3}", c.summary().mean)))
        .collect();
    let rises = rise.p < r.protocol.alpha;
    let saturates = flat.p >= r.protocol.alpha;
    Claim {
        section,
        claim,
        test,
        evidence: format!(
            "means {}; 15 → 25: {}; 30 → 35: {}",
            means.join(", "),
            diff(&rise),
            diff(&flat)
        ),
        verdict: match (rises, saturates) {
            (true, true) => Verdict::Agrees,
            (false, false) => Verdict::Differs,
            _ => Verdict::Partly,
        },
    }
}

fn layouts(r: &Report) -> Claim {
    let (section, claim) = (
        "6.3",
        "Generalization falls with layout complexity: good on 6 rooms and 8 rooms with narrow doors, worst on 10 rooms.",
    );
    let test = "4a, 4b > 0.35 (one-sample); 4c the lowest of 1, 4a, 4b, 4c and below setup 1 (Welch, one-sided)";
    let cells: Vec<Option<&Cell>> = ["1", "4a", "4b", "4c"]
        .iter()
        .map(|s| learned(r, s, false))
        .collect();
    let [Some(c1), Some(c4a), Some(c4b), Some(c4c)] = cells[..] else {
        return untested(section, claim, test, "setups 1, 4a, 4b and 4c");
    };
    let alpha = r.protocol.alpha;
    let good = [c4a, c4b]
        .iter()
        .all(|c| c.versus_baseline(r.baseline).is_some_and(|t| t.p < alpha));
    let mean = |c: &Cell| c.summary().mean;
    let worst = [c1, c4a, c4b].iter().all(|c| mean(c4c) < mean(c));
    let Some(below) = stats::welch(
        &c4c.scenario_means(),
        &c1.scenario_means(),
        Alternative::Less,
    ) else {
        return untested(section, claim, test, "two scenarios of setups 1 and 4c");
    };
    let checks = [good, worst, below.p < alpha];
    Claim {
        section,
        claim,
        test,
        evidence: format!(
            "[8, 10] {:.3}, [6, 10] {:.3}, [8, 10] narrow {:.3}, [10, 10] {:.3}; 10 rooms − 8 rooms: {}",
            mean(c1),
            mean(c4a),
            mean(c4b),
            mean(c4c),
            diff(&below)
        ),
        verdict: verdict_of(&checks),
    }
}

fn scaled_down(r: &Report) -> Claim {
    let (section, claim) = (
        "6.4",
        "The scaled-down problem predicts the larger one (12 ≈ 2 × 6 rooms, 16 ≈ 2 × 8, 30 ≈ 3 × 10).",
    );
    let test = "each pair not significantly different (Welch, two-sided), and the same order within the small and within the large layouts";
    let pairs = [("4a", "5a"), ("1", "5b"), ("4c", "5c")];
    let mut found = Vec::new();
    for (small, large) in pairs {
        let (Some(s), Some(l)) = (learned(r, small, false), learned(r, large, false)) else {
            return untested(section, claim, test, "setups 4a, 5a, 1, 5b, 4c and 5c");
        };
        let Some(t) = stats::welch(
            &l.scenario_means(),
            &s.scenario_means(),
            Alternative::TwoSided,
        ) else {
            return untested(section, claim, test, "two scenarios per setup");
        };
        found.push((
            r.row(small, false).expect("tested").info.label(),
            s,
            r.row(large, false).expect("tested").info.label(),
            l,
            t,
        ));
    }
    let alpha = r.protocol.alpha;
    let alike = found.iter().all(|(.., t)| t.p >= alpha);
    let rank = |xs: Vec<f64>| {
        let mut idx: Vec<usize> = (0..xs.len()).collect();
        idx.sort_by(|&a, &b| xs[a].total_cmp(&xs[b]));
        idx
    };
    let same_order = rank(found.iter().map(|(_, s, ..)| s.summary().mean).collect())
        == rank(
            found
                .iter()
                .map(|(_, _, _, l, _)| l.summary().mean)
                .collect(),
        );
    let evidence = found
        .iter()
        .map(|(sl, s, ll, l, t)| {
            format!(
                "{sl} {:.3} → {ll} {:.3}: {}",
                s.summary().mean,
                l.summary().mean,
                diff(t)
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    Claim {
        section,
        claim,
        test,
        evidence,
        verdict: verdict_of(&[alike, same_order]),
    }
}

fn transfer(r: &Report) -> Claim {
    let (section, claim) = (
        "6.5",
        "Transfer is good: with noise (the hardware stand-in) performance is comparable to simulation (setup 6).",
    );
    let test = "noisy > 0.35 (one-sample), and noisy vs noiseless not different (paired over scenarios, two-sided)";
    let (Some(sim), Some(noisy)) = (learned(r, "6", false), learned(r, "6", true)) else {
        return untested(section, claim, test, "setup 6 with and without noise");
    };
    let (Some(base), Some(change)) = (
        noisy.versus_baseline(r.baseline),
        stats::paired(
            &noisy.scenario_means(),
            &sim.scenario_means(),
            Alternative::TwoSided,
        ),
    ) else {
        return untested(section, claim, test, "two scenarios of setup 6");
    };
    let alpha = r.protocol.alpha;
    Claim {
        section,
        claim,
        test,
        evidence: format!(
            "simulation {}, noise model {} ({}); change: {}",
            mean_std(sim),
            mean_std(noisy),
            base.describe(),
            diff(&change)
        ),
        verdict: verdict_of(&[base.p < alpha, change.p >= alpha]),
    }
}

/// All checks hold: agrees; none: differs; else partly.
fn verdict_of(checks: &[bool]) -> Verdict {
    match checks.iter().filter(|&&c| c).count() {
        n if n == checks.len() => Verdict::Agrees,
        0 => Verdict::Differs,
        _ => Verdict::Partly,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::table::tests::report;

    #[test]
    fn made_up_results_that_follow_the_paper_agree_with_every_claim() {
        let r = report("", |setup, noise| match (setup, noise) {
            ("4c", _) | ("5c", _) => 0.45,
            ("3-15", _) => 0.45,
            ("3-20", _) => 0.55,
            _ => 0.6,
        });
        for c in claims(&r) {
            assert_eq!(c.verdict, Verdict::Agrees, "{c:?}");
        }
    }

    #[test]
    fn results_below_the_baseline_differ() {
        let r = report("setups = [\"1\", \"2\"]\nnoisy = []", |_, _| 0.1);
        let all = claims(&r);
        assert_eq!(all[0].verdict, Verdict::Differs, "{:?}", all[0]);
        assert_eq!(all[1].verdict, Verdict::Differs, "{:?}", all[1]);
        assert_eq!(all[3].verdict, Verdict::Untested);
        assert!(markdown(&r).contains("| 6.2 |"));
    }
}
