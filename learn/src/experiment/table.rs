//! The report: Table 1 of the paper with the results added, as markdown and
//! CSV, the spread between and within scenarios, and the statistics.

use std::fmt::Write;

use crate::assess::Summary;
use crate::choose::Scored;
use crate::experiment::claims;
use crate::experiment::protocol::{JobResult, Protocol, Rules, SetupInfo, Test};
use crate::experiment::stats::{self, Alternative, TTest};

/// What the report says about the rules in the learned column.
#[derive(Clone, Debug, PartialEq)]
pub struct LearnedSummary {
    /// Learned by the experiment, or given by the protocol.
    pub origin: Origin,
    /// The a priori rules, as the report names them, such as
    /// `` `stdlib/apriori.srm` ``.
    pub apriori: String,
    /// The setups learned on (the paper: `["1"]`; none for given rules).
    pub setups: Vec<String>,
    pub rules: usize,
    /// The robots of every tested team on other rules (the learning
    /// configuration's `[mix]`), as the report names them: `2 robots of
    /// each team running old.srm`.
    pub mix: Option<String>,
}

/// Where the rules of the learned column come from.
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    /// The experiment's learning run.
    Learned {
        /// The learning configuration, as the user named it.
        config: String,
        /// The generation the best rulebase was scored in, of `generations` run.
        generation: usize,
        generations: usize,
        /// Its fitness: the mean reward over the learning scenarios.
        fitness: f64,
        /// How it did in the final choice's episodes, if it was chosen by them.
        scored: Option<Scored>,
    },
    /// The rule file the protocol's `rules` names, as the report names it.
    Given { file: String },
}

impl LearnedSummary {
    /// Where the rules come from, and how they were chosen: the report's
    /// first paragraph.
    fn sentence(&self) -> String {
        let rules = self.rules;
        let (config, generation, generations, fitness, scored) = match &self.origin {
            Origin::Given { file } => {
                return format!(
                    "Nothing was learned: the rules tested as the learned ones are {file}, which \
                     the protocol names (`rules`), {rules} rules."
                );
            }
            Origin::Learned {
                config,
                generation,
                generations,
                fitness,
                scored,
            } => (config, generation, generations, fitness, scored),
        };
        let generations = format!(
            "{generations} generation{}",
            if *generations == 1 { "" } else { "s" }
        );
        let chosen = match scored {
            Some(s) => format!(
                "Of the best rulebases of the {generations} run ({} distinct), scored again on \
                 {} more episodes each, the best is generation {generation}'s: mean reward {:.4} \
                 in them (fitness {fitness:.4} during learning), {rules} rules (`learned.srm`).",
                s.candidates, s.episodes, s.mean
            ),
            None => format!(
                "The best rulebase of the {generations} run is generation {generation} (fitness \
                 {fitness:.4}, the mean reward over the learning scenarios), {rules} rules \
                 (`learned.srm`)."
            ),
        };
        format!("Learning: {config}. {chosen}")
    }
}

/// The rewards of one rulebase on one test: `rewards[scenario][seed]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub rewards: Vec<Vec<f64>>,
}

impl Cell {
    /// Every reward, scenario-major.
    pub fn all(&self) -> Vec<f64> {
        self.rewards.iter().flatten().copied().collect()
    }

    /// Mean ± std over scenarios × seeds: the paper's figure.
    pub fn summary(&self) -> Summary {
        Summary::of(&self.all())
    }

    /// The mean over seeds of each scenario: the unit of the tests.
    pub fn scenario_means(&self) -> Vec<f64> {
        self.rewards
            .iter()
            .map(|row| Summary::of(row).mean)
            .collect()
    }

    /// The standard deviation of the scenario means.
    pub fn between_std(&self) -> f64 {
        Summary::of(&self.scenario_means()).std
    }

    /// The pooled standard deviation over seeds within a scenario (the root
    /// mean of the per-scenario variances).
    pub fn within_std(&self) -> f64 {
        let vars: Vec<f64> = self
            .rewards
            .iter()
            .map(|r| Summary::of(r).std.powi(2))
            .collect();
        Summary::of(&vars).mean.sqrt()
    }

    /// The one-sided test that the mean of scenario means exceeds `baseline`.
    pub fn versus_baseline(&self, baseline: f64) -> Option<TTest> {
        stats::one_sample(&self.scenario_means(), baseline, Alternative::Greater)
    }
}

/// One test's row: the setup and each rulebase's rewards.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub test: Test,
    pub info: SetupInfo,
    /// In [`Protocol::rules`] order.
    pub cells: Vec<(Rules, Cell)>,
}

impl Row {
    /// The rewards of `rules`, if tested.
    pub fn cell(&self, rules: Rules) -> Option<&Cell> {
        self.cells.iter().find(|(r, _)| *r == rules).map(|(_, c)| c)
    }

    /// The paired two-sided test of learned − a priori over the same
    /// scenarios (and seeds), on scenario means.
    pub fn learned_vs_apriori(&self) -> Option<TTest> {
        let (l, a) = (self.cell(Rules::Learned)?, self.cell(Rules::Apriori)?);
        stats::paired(
            &l.scenario_means(),
            &a.scenario_means(),
            Alternative::TwoSided,
        )
    }

    /// `6`, `6 (noise model)`.
    pub fn name(&self) -> String {
        if self.test.noise {
            format!("{} (noise model)", self.test.setup)
        } else {
            self.test.setup.clone()
        }
    }
}

/// Everything the report shows, built from the job results alone.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    pub protocol: Protocol,
    pub learned: LearnedSummary,
    pub rows: Vec<Row>,
    /// The paper's baseline, 0.35.
    pub baseline: f64,
}

impl Report {
    /// Gathers `results` (in any order) into rows; every job of `protocol`
    /// must have its result. `infos` describes the setup of each of the
    /// protocol's tests, in order.
    pub fn new(
        protocol: &Protocol,
        learned: LearnedSummary,
        results: &[JobResult],
        infos: &[SetupInfo],
    ) -> Result<Report, String> {
        let mut rows = Vec::new();
        for (test, info) in protocol.tests.iter().zip(infos) {
            let info = info.clone();
            let mut cells = Vec::new();
            for rules in protocol.rules() {
                let r = results
                    .iter()
                    .find(|r| r.rules == rules && &r.test == test)
                    .ok_or_else(|| format!("no result for {}-{}", rules.name(), test.id()))?;
                cells.push((
                    rules,
                    Cell {
                        rewards: r.rewards.clone(),
                    },
                ));
            }
            rows.push(Row {
                test: test.clone(),
                info,
                cells,
            });
        }
        Ok(Report {
            protocol: protocol.clone(),
            learned,
            rows,
            baseline: srm_sim::BASELINE,
        })
    }

    /// The purpose of a row's test: the setup's (marked when the setup was
    /// learned on without being the paper's learning set), and for a setup
    /// tested with and without noise, which of the two the row is.
    pub fn purpose(&self, row: &Row) -> String {
        let mut base = row.info.purpose.replace(" (noise model on)", "");
        let learned_on =
            |s: &String| *s == row.test.setup || (s == "3" && row.test.setup.starts_with("3-"));
        if row.test.setup != "1" && self.learned.setups.iter().any(learned_on) {
            base = format!("{base} (learned on)");
        }
        if row.test.noise {
            format!("{base}: noise model (hardware stand-in)")
        } else if self.row(&row.test.setup, true).is_some() {
            format!("{base}: noiseless simulation")
        } else {
            base
        }
    }

    /// The row of test `setup` (noise on or off), if tested.
    pub fn row(&self, setup: &str, noise: bool) -> Option<&Row> {
        self.rows
            .iter()
            .find(|r| r.test.setup == setup && r.test.noise == noise)
    }

    /// `results.md`.
    pub fn markdown(&self) -> String {
        let mut md = String::new();
        let p = &self.protocol;
        let l = &self.learned;
        let rules = p.rules();
        let _ = writeln!(md, "# Results of `srmc experiment`\n");
        let _ = writeln!(md, "{}\n", l.sentence());
        if !l.setups.is_empty() && l.setups != ["1"] {
            let s = if l.setups.len() == 1 { "" } else { "s" };
            let _ = writeln!(
                md,
                "Learning used setup{s} {}: the purposes and the claims below are the paper's, \
                 whose learning set is setup 1 alone, so a row marked \"learned on\" \
                 measures learning, not generalization.\n",
                l.setups.join(", ")
            );
        }
        let _ = writeln!(
            md,
            "Testing: each scenario of each setup is run with seeds 1 to {} (master seed \
             {:#x}){}. Rewards are equation (2) of the paper; the baseline is {}.\n",
            p.seeds,
            p.seed,
            if p.apriori {
                format!(
                    ", by the learned rules and by the a priori rules of {}",
                    l.apriori
                )
            } else {
                String::new()
            },
            self.baseline
        );
        if let Some(mix) = &l.mix {
            let _ = writeln!(
                md,
                "Mixed teams: every test has {mix} instead (the learning configuration's \
                 `[mix]`), spread over the team as `srmc assess --mix` puts them, so each \
                 column is its rules beside those robots; the claims below are the paper's, \
                 made for whole teams.\n"
            );
        }

        let _ = writeln!(md, "## Table 1 with the results\n");
        let mut head = String::from(
            "| Setup | Purpose | Layout (area) | Robots | Targets | Max steps | Scenarios |",
        );
        let mut rule = String::from("| --- | --- | --- | ---: | ---: | ---: | ---: |");
        for r in &rules {
            let _ = write!(head, " {} |", capitalized(r.label()));
            rule.push_str(" ---: |");
        }
        if p.apriori {
            head.push_str(" Learned − a priori |");
            rule.push_str(" ---: |");
        }
        let _ = writeln!(md, "{head}\n{rule}");
        for row in &self.rows {
            let i = &row.info;
            let _ = write!(
                md,
                "| {} | {} | {} ({:.0} m²) | {} | {} | {} | {} |",
                row.name(),
                self.purpose(row),
                i.layout,
                i.area,
                i.robots,
                i.targets,
                i.max_steps,
                i.scenarios
            );
            for (_, c) in &row.cells {
                let s = c.summary();
                let _ = write!(md, " {:.3} ± {:.3} |", s.mean, s.std);
            }
            if p.apriori {
                let _ = write!(md, " {} |", diff_text(row.learned_vs_apriori()));
            }
            md.push('\n');
        }
        let _ = writeln!(
            md,
            "\nMean ± standard deviation over scenarios × seeds ({} per scenario), as in the paper's \
             figures. The last column is the mean over scenarios of the paired difference \
             (same scenarios, same seeds) with the p value of a two-sided paired t test on \
             scenario means.\n",
            p.seeds
        );

        let _ = writeln!(md, "## Spread between and within scenarios\n");
        let _ = writeln!(
            md,
            "The noiseless simulator is deterministic except for tie breaks between equally \
             strong rules, so seeds of one scenario are not independent samples: most of the \
             spread above is between scenarios. The tests therefore use the mean of each \
             scenario as the unit (n = scenarios).\n"
        );
        let mut head = String::from("| Setup |");
        let mut rule = String::from("| --- |");
        for r in &rules {
            let _ = write!(
                head,
                " {0}: between scenarios | {0}: within a scenario |",
                r.label()
            );
            rule.push_str(" ---: | ---: |");
        }
        let _ = writeln!(md, "{head}\n{rule}");
        for row in &self.rows {
            let _ = write!(md, "| {} |", row.name());
            for (_, c) in &row.cells {
                let _ = write!(md, " {:.3} | {:.3} |", c.between_std(), c.within_std());
            }
            md.push('\n');
        }
        let _ = writeln!(
            md,
            "\nBetween: standard deviation of the scenario means. Within: pooled standard \
             deviation over seeds inside a scenario.\n"
        );

        let _ = writeln!(md, "## Against the baseline\n");
        let mut head = String::from("| Setup |");
        let mut rule = String::from("| --- |");
        for r in &rules {
            let _ = write!(head, " {} > {} |", capitalized(r.label()), self.baseline);
            rule.push_str(" --- |");
        }
        let _ = writeln!(md, "{head}\n{rule}");
        for row in &self.rows {
            let _ = write!(md, "| {} |", row.name());
            for (_, c) in &row.cells {
                let cell = match c.versus_baseline(self.baseline) {
                    Some(t) => format!(
                        "{:.3}, {}{}",
                        t.estimate,
                        t.describe(),
                        if t.p < p.alpha { " ✓" } else { "" }
                    ),
                    None => "n < 2".to_string(),
                };
                let _ = write!(md, " {cell} |");
            }
            md.push('\n');
        }
        let _ = writeln!(
            md,
            "\nOne-sided one-sample t test of the scenario means against {} (H1: mean > {}); \
             ✓ marks p < {}.\n",
            self.baseline, self.baseline, p.alpha
        );

        let _ = writeln!(md, "## The claims of section 6\n");
        md.push_str(&claims::markdown(self));

        let _ = writeln!(md, "\n## Scenario means\n");
        let _ = writeln!(
            md,
            "Each scenario's mean reward over its seeds (`scenarios.csv` has them with their \
             spread).\n"
        );
        let _ = writeln!(
            md,
            "| Setup | Rules | Scenario means |\n| --- | --- | --- |"
        );
        for row in &self.rows {
            for (r, c) in &row.cells {
                let means: Vec<String> = c
                    .scenario_means()
                    .iter()
                    .map(|m| format!("{m:.3}"))
                    .collect();
                let _ = writeln!(
                    md,
                    "| {} | {} | {} |",
                    row.name(),
                    r.label(),
                    means.join(" ")
                );
            }
        }
        md
    }

    /// `results.csv`: one line per test, Table 1's columns and then, per
    /// rulebase, mean, std, n, the spreads and the test against the baseline.
    pub fn csv(&self) -> String {
        let rules = self.protocol.rules();
        let mut out = String::from(
            "setup,noise,purpose,layout,area_m2,robots,targets,max_steps,scenarios,seeds",
        );
        for r in &rules {
            let n = r.name();
            let _ = write!(
                out,
                ",{n}_mean,{n}_std,{n}_n,{n}_between_std,{n}_within_std,{n}_t_vs_baseline,{n}_p_vs_baseline"
            );
        }
        if self.protocol.apriori {
            out.push_str(",diff_learned_apriori,t_learned_apriori,p_learned_apriori");
        }
        out.push('\n');
        for row in &self.rows {
            let i = &row.info;
            let _ = write!(
                out,
                "{},{},{},{},{:.1},{},{},{},{},{}",
                row.test.setup,
                row.test.noise,
                csv_text(&self.purpose(row)),
                csv_text(&i.layout),
                i.area,
                i.robots,
                i.targets,
                i.max_steps,
                i.scenarios,
                self.protocol.seeds
            );
            for (_, c) in &row.cells {
                let s = c.summary();
                let t = c.versus_baseline(self.baseline);
                let _ = write!(
                    out,
                    ",{:.6},{:.6},{},{:.6},{:.6},{},{}",
                    s.mean,
                    s.std,
                    s.n,
                    c.between_std(),
                    c.within_std(),
                    t.map_or(String::new(), |t| format!("{:.4}", t.t)),
                    t.map_or(String::new(), |t| format!("{:.6}", t.p))
                );
            }
            if self.protocol.apriori {
                let t = row.learned_vs_apriori();
                let _ = write!(
                    out,
                    ",{},{},{}",
                    t.map_or(String::new(), |t| format!("{:.6}", t.estimate)),
                    t.map_or(String::new(), |t| format!("{:.4}", t.t)),
                    t.map_or(String::new(), |t| format!("{:.6}", t.p))
                );
            }
            out.push('\n');
        }
        out
    }

    /// `scenarios.csv`: one line per test, rulebase and scenario.
    pub fn scenarios_csv(&self) -> String {
        let mut out = String::from("setup,noise,rules,scenario,mean,std,min,max,n\n");
        for row in &self.rows {
            for (r, c) in &row.cells {
                for (k, xs) in c.rewards.iter().enumerate() {
                    let s = Summary::of(xs);
                    let min = xs.iter().copied().fold(f64::INFINITY, f64::min);
                    let max = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    let _ = writeln!(
                        out,
                        "{},{},{},{k},{:.6},{:.6},{:.6},{:.6},{}",
                        row.test.setup,
                        row.test.noise,
                        r.name(),
                        s.mean,
                        s.std,
                        min,
                        max,
                        s.n
                    );
                }
            }
        }
        out
    }
}

/// `+0.138 (p = 0.041)`.
fn diff_text(t: Option<TTest>) -> String {
    match t {
        Some(t) => format!("{:+.3} ({})", t.estimate, stats::p_clause(t.p)),
        None => "n < 2".to_string(),
    }
}

fn capitalized(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// A CSV field, quoted when it holds a comma or a quote.
fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::experiment::protocol::{JobResult, Protocol};

    /// A report over `setups` with made-up rewards: learned `base + 0.1 k`
    /// in scenario k, a priori 0.1 lower, seeds alike.
    pub(crate) fn report(setups: &str, base: impl Fn(&str, bool) -> f64) -> Report {
        let k: Vec<(String, usize)> = crate::sim_eval::setup_catalogue();
        let k: Vec<(&str, usize)> = k.iter().map(|(i, n)| (i.as_str(), *n)).collect();
        let p = Protocol::parse(&format!("seeds = 2\n{setups}"), &k[..]).unwrap();
        let results: Vec<JobResult> = p
            .jobs()
            .iter()
            .map(|job| {
                let info = SetupInfo::of(&job.test.setup).unwrap();
                let b = base(&job.test.setup, job.test.noise)
                    - if job.rules == Rules::Apriori {
                        0.1
                    } else {
                        0.0
                    };
                JobResult {
                    format: "srm-experiment-job/2".to_string(),
                    key: 0,
                    rules: job.rules,
                    test: job.test.clone(),
                    seed: p.seed,
                    seeds: vec![1, 2],
                    rewards: (0..info.scenarios)
                        .map(|s| vec![b + 0.02 * s as f64, b + 0.02 * s as f64 + 0.01])
                        .collect(),
                    checksum: 0,
                    seconds: 0.0,
                }
            })
            .collect();
        let infos: Vec<SetupInfo> = p
            .tests
            .iter()
            .map(|t| SetupInfo::of(&t.setup).unwrap())
            .collect();
        Report::new(&p, learned(), &results, &infos).unwrap()
    }

    /// Generation 3 of 5, not chosen by the final episodes.
    fn learned() -> LearnedSummary {
        LearnedSummary {
            origin: Origin::Learned {
                config: "test".to_string(),
                generation: 3,
                generations: 5,
                fitness: 0.6,
                scored: None,
            },
            apriori: "`stdlib/apriori.srm`".into(),
            setups: vec!["1".into()],
            rules: 12,
            mix: None,
        }
    }

    #[test]
    fn a_mix_is_named_with_what_it_means_for_the_claims() {
        let mut r = report("", |_, _| 0.5);
        assert!(!r.markdown().contains("Mixed teams"));
        r.learned.mix = Some("2 robots of each team running old.srm".into());
        let md = r.markdown();
        assert!(
            md.contains(
                "Mixed teams: every test has 2 robots of each team running old.srm instead (the \
                 learning configuration's `[mix]`), spread over the team"
            ),
            "{md}"
        );
    }

    #[test]
    fn a_learning_set_beyond_setup_1_is_noted() {
        let mut r = report("setups = [\"1\", \"4b\"]", |_, _| 0.5);
        r.learned.setups = vec!["1".into(), "4b".into()];
        let md = r.markdown();
        assert!(
            md.contains("Learning used setups 1, 4b: the purposes and the claims below"),
            "{md}"
        );
        assert!(
            md.contains("| 4b | generalization: 8 rooms, narrower doors (learned on) |"),
            "{md}"
        );
        assert!(md.contains("| 1 | learning |"), "{md}");
        let mut r = report("setups = [\"3-20\"]", |_, _| 0.5);
        r.learned.setups = vec!["1".into(), "3".into()];
        assert!(r.markdown().contains("(learned on) |"), "{}", r.markdown());
    }

    #[test]
    fn the_learning_sentence_says_how_the_rulebase_was_chosen() {
        let mut l = learned();
        assert_eq!(
            l.sentence(),
            "Learning: test. The best rulebase of the 5 generations run is generation 3 \
             (fitness 0.6000, the mean reward over the learning scenarios), 12 rules \
             (`learned.srm`)."
        );
        if let Origin::Learned { scored, .. } = &mut l.origin {
            *scored = Some(Scored {
                mean: 0.55,
                std: 0.1,
                candidates: 4,
                episodes: 30,
            });
        }
        assert_eq!(
            l.sentence(),
            "Learning: test. Of the best rulebases of the 5 generations run (4 distinct), scored \
             again on 30 more episodes each, the best is generation 3's: mean reward 0.5500 in \
             them (fitness 0.6000 during learning), 12 rules (`learned.srm`)."
        );
        let given = LearnedSummary {
            origin: Origin::Given {
                file: "`best.srm`".into(),
            },
            setups: Vec::new(),
            ..learned()
        };
        assert_eq!(
            given.sentence(),
            "Nothing was learned: the rules tested as the learned ones are `best.srm`, which the \
             protocol names (`rules`), 12 rules."
        );
        let mut r = report("setups = [\"4b\"]", |_, _| 0.5);
        r.learned = given;
        let md = r.markdown();
        assert!(
            !md.contains("Learning used") && !md.contains("(learned on)"),
            "{md}"
        );
    }

    #[test]
    fn cells_separate_the_spread_between_and_within_scenarios() {
        let c = Cell {
            rewards: vec![vec![0.2, 0.4], vec![0.6, 0.8]],
        };
        assert_eq!(c.scenario_means(), vec![0.30000000000000004, 0.7]);
        assert!((c.within_std() - 0.02f64.sqrt()).abs() < 1e-12);
        assert!((c.between_std() - 0.08f64.sqrt()).abs() < 1e-12);
        assert_eq!(c.summary().n, 4);
    }

    #[test]
    fn the_table_has_a_row_per_test_and_the_csv_a_line_per_test() {
        let r = report(
            "setups = [\"1\", \"6\"]",
            |_, noise| if noise { 0.5 } else { 0.6 },
        );
        let md = r.markdown();
        assert!(
            md.contains("| 1 | learning | 8 rooms (252 m²) | 10 | 10 | 1000 | 6 |"),
            "{md}"
        );
        assert!(md.contains("| 6 (noise model) |"), "{md}");
        assert!(md.contains("+0.100 (p < 0.001)"), "{md}");
        assert!(!md.contains("Learning used setups"), "{md}");
        let csv = r.csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + 3);
        let fields = lines[0].split(',').count();
        assert!(
            lines.iter().all(|l| l.split(',').count() == fields),
            "{csv}"
        );
        assert!(
            lines[1].starts_with("1,false,learning,8 rooms,252.0,10,10,1000,6,2,0.655000,"),
            "{csv}"
        );
        assert_eq!(r.scenarios_csv().lines().count(), 1 + 2 * (6 + 5 + 5));
    }

    #[test]
    fn a_missing_result_is_an_error() {
        let r = report("setups = [\"2\"]\nnoisy = []", |_, _| 0.5);
        let infos: Vec<SetupInfo> = r.rows.iter().map(|row| row.info.clone()).collect();
        let err = Report::new(&r.protocol, r.learned.clone(), &[], &infos).unwrap_err();
        assert_eq!(err, "no result for learned-2");
    }
}
