//! `srmc prune RULES.srm --setup ID...`: the rules and tests a rulebase does
//! as well without, removed one at a time while its reward on the setups'
//! episodes stays within a tolerance (`srm_learn::prune`); then the pruned
//! and the original rules are compared on episodes that chose nothing. With
//! `-o`, a journal of every removal tried lets `--resume` continue an
//! interrupted pruning (`journal.rs`).

mod journal;

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use indicatif::ProgressBar;
use srm_compiler::ast::{File, Item};
use srm_compiler::check::check_rule;
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::lower::lower;
use srm_compiler::print::print_file_annotated;
use srm_compiler::render;
use srm_compiler::vocab::Vocabulary;
use srm_learn::assess::{Summary, Usage, rewards};
use srm_learn::evaluate::Evaluate;
use srm_learn::experiment::protocol::MAX_SEEDS;
use srm_learn::experiment::stats::{Alternative, paired};
use srm_learn::prune::{self, Options, Progress, Pruned, Scorer, Step};
use srm_learn::sim_eval::SimEvaluator;
use srm_runtime::Program;

use self::journal::{Entry, Journal, Read};
use crate::cmd::assess::ASSESS_SEED;
use crate::cmd::build::checked_rules;
use crate::cmd::check::Color;
use crate::learning::{self, Failure, io};
use crate::program_file::simulated;
use crate::world_files;

/// Remove the rules and tests a rulebase does as well without, and print
/// what is left.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file (`-` reads standard input).
    file: String,
    /// The Table 1 setup scored on: 1, 2, 3 (or 3-15 .. 3-35), 4a, 4b, 4c,
    /// 5a, 5b, 5c, 6; or a setup file (FILE.toml, as `srmc setup` writes).
    /// Given several times, the scenarios of all of them: a rulebase pruned
    /// on one setup may lose what it needs on another.
    #[arg(long, default_value = "1", action = clap::ArgAction::Append)]
    setup: Vec<String>,
    /// Episodes per scenario that score each removal (seeds 1..=N); as many
    /// more (seeds N+1..=2N) compare the result with the original.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=MAX_SEEDS))]
    seeds: u64,
    /// A removal is kept while the mean reward stays at least the
    /// original's minus this (so all removals together lose at most this).
    #[arg(long, default_value_t = 0.01, value_parser = tolerance)]
    tolerance: f64,
    /// At most this many passes over the rules (1 to 20); passes stop
    /// earlier when one removes nothing.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u16).range(1..=20))]
    passes: u16,
    /// Score with the simulator's noise model (the stand-in for hardware).
    #[arg(long)]
    noise: bool,
    /// Also write the pruned rules here, and beside it the journal of every
    /// removal tried (`PRUNED.prune.csv`), which `--resume` continues from.
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Continue the pruning whose journal is beside `--output`.
    #[arg(long, requires = "output")]
    resume: bool,
    /// Start afresh even if `--output` or its journal exist (both are replaced).
    #[arg(long, requires = "output", conflicts_with = "resume")]
    fresh: bool,
    /// Worker threads, 1 to 256 (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = learning::threads_arg())]
    threads: Option<u16>,
    /// No progress bar and no per-pass lines.
    #[arg(long, short)]
    quiet: bool,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

/// `--tolerance`: a number from 0 to 1.
fn tolerance(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if (0.0..=1.0).contains(&t) => Ok(t),
        _ => Err(format!("`{s}` is not a number from 0 to 1")),
    }
}

pub fn run(args: Args) -> ExitCode {
    match prune_file(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => f.exit(),
    }
}

fn prune_file(args: &Args) -> Result<(), Failure> {
    if args.file.ends_with(".srmb") {
        return Err(Failure::Input(format!(
            "`{}` is a compiled program, which keeps no syntax tree to prune: prune the rules it was built from",
            args.file
        )));
    }
    let (source, checked) = checked_rules(&args.file, args.color).map_err(Failure::Reported)?;
    simulated(&source, &checked, args.color).map_err(Failure::Reported)?;
    let (file, _) = source.check();
    let vocab = checked.vocab.clone();
    let setups = args
        .setup
        .iter()
        .map(|id| world_files::setup(id, Path::new("")))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|f| Failure::Reported(f.report(args.color)))?;
    learning::start_threads(args.threads)?;
    let eval = SimEvaluator::from_setups(&setups, None, args.noise, ASSESS_SEED, &vocab)
        .map_err(Failure::Io)?;
    let episodes = Episodes {
        eval: &eval,
        vocab: &vocab,
        seeds: (1..=args.seeds).collect(),
    };
    let key = inputs_key(args, &source.text, &eval);
    let journal_path = args.output.as_ref().map(|o| o.with_extension("prune.csv"));
    let recorded = match &journal_path {
        Some(path) => earlier(args, path, key)?,
        None => None,
    };
    if let (Some(path), None) = (&journal_path, &recorded) {
        learning::write(path, Journal::new(key).text().as_bytes())?;
    }
    let (original, usage) = episodes.rewards(&file);
    let baseline = Summary::of(&original).mean;
    let options = Options {
        tolerance: args.tolerance,
        max_passes: args.passes as usize,
    };
    let mut scorer = Scoring {
        episodes: &episodes,
        bar: learning::episode_bar(0, "removals", args.quiet),
        journal: Journal::new(key),
        replay: recorded.map(|(read, text)| Replay {
            entries: read.journal.entries,
            spans: read.spans,
            text,
        }),
        path: journal_path.as_deref(),
        color: args.color,
    };
    let pruned = prune::prune(
        file.clone(),
        &vocab,
        baseline,
        &usage.fired,
        options,
        &mut scorer,
    )?;
    scorer.bar.finish_and_clear();
    if !args.quiet {
        for line in pass_lines(&pruned, baseline) {
            eprintln!("{line}");
        }
    }
    let held_out = Episodes {
        seeds: (args.seeds + 1..=2 * args.seeds).collect(),
        ..episodes
    };
    let (after, usage) = episodes.rewards(&pruned.file);
    let check = [held_out.rewards(&file).0, held_out.rewards(&pruned.file).0];
    let report = Report {
        args,
        source: &source.name,
        file: &file,
        pruned: &pruned,
        before: Summary::of(&original),
        after: Summary::of(&after),
        usage: &usage,
        check: &check,
        per: held_out.seeds.len(),
    };
    let text = report.text();
    if let (Some(out), Some(journal)) = (&args.output, &journal_path) {
        learning::write(out, text.as_bytes())?;
        scorer.journal.done = true;
        learning::write(journal, scorer.journal.text().as_bytes())?;
    }
    print!("{text}");
    Ok(())
}

/// The key of what a pruning's scores depend on: the rules as written, the
/// scenarios, the noise, the seeds, the tolerance and the passes.
fn inputs_key(args: &Args, rules: &str, eval: &SimEvaluator) -> u64 {
    let inputs = format!(
        "srmc prune 1\n{rules}\n{:016x}\n{}\n{}\n{}\n{}",
        eval.fingerprint(),
        args.noise,
        args.seeds,
        args.tolerance,
        args.passes
    );
    srm_runtime::hash(inputs.as_bytes())
}

/// The journal an earlier pruning left at `path` for inputs `key` (and its
/// text), if this one continues it; or the reason this pruning may not
/// start there.
fn earlier(args: &Args, path: &Path, key: u64) -> Result<Option<(Read, String)>, Failure> {
    let output = args
        .output
        .as_deref()
        .expect("a journal is beside an output");
    if args.fresh {
        return Ok(None);
    }
    let text = match crate::fsutil::read_text(path) {
        Ok(text) => text,
        Err(crate::fsutil::TextError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => {
            if args.resume {
                return Err(Failure::Input(format!(
                    "nothing to resume: there is no journal {}",
                    path.display()
                )));
            }
            if output.exists() {
                return Err(Failure::Input(format!(
                    "{} exists and no journal accounts for it: give another --output, or --fresh to replace it",
                    output.display()
                )));
            }
            return Ok(None);
        }
        Err(crate::fsutil::TextError::Io(e)) => return Err(io("read", path, e)),
        Err(crate::fsutil::TextError::NotUtf8 { text, .. }) => text,
    };
    let read = Journal::parse(&text, key).map_err(|d| {
        Failure::Report(render::to_text(
            &[d.help("`--fresh` starts the pruning over")],
            &path.display().to_string(),
            &text,
            args.color.enabled(),
        ))
    })?;
    if !read.journal.done && !args.resume {
        return Err(Failure::Input(format!(
            "{} records an unfinished pruning of these rules: --resume continues it, --fresh starts over",
            path.display()
        )));
    }
    Ok(Some((read, text)))
}

/// The episodes rulebases are scored on.
struct Episodes<'a> {
    eval: &'a SimEvaluator,
    vocab: &'a Vocabulary,
    seeds: Vec<u64>,
}

impl Episodes<'_> {
    /// The rewards of the rules of `file` (scenario-major) and their usage.
    fn rewards(&self, file: &File) -> (Vec<f64>, Usage) {
        let program = compile(file, self.vocab);
        let n = self.eval.n_scenarios();
        rewards(
            self.eval,
            n,
            &program,
            program.strengths(),
            &self.seeds,
            &|| {},
        )
    }
}

/// The program of the rules of `file`, every one of which checks.
fn compile(file: &File, vocab: &Vocabulary) -> Program {
    let checked: Vec<_> = prune::rules(file)
        .map(|r| check_rule(r, vocab).expect("pruning keeps rules that check"))
        .collect();
    lower(&checked, vocab)
}

/// Scores removals on the episodes, or replays them from a journal, and
/// records each in the journal.
struct Scoring<'a> {
    episodes: &'a Episodes<'a>,
    bar: ProgressBar,
    /// What this pruning has done, written after every step when it has a path.
    journal: Journal,
    /// The earlier journal this pruning replays.
    replay: Option<Replay>,
    path: Option<&'a Path>,
    color: Color,
}

/// An earlier pruning's journal: its entries, where each is in its text.
struct Replay {
    entries: Vec<Entry>,
    spans: Vec<Range<usize>>,
    text: String,
}

impl Scorer for Scoring<'_> {
    type Error = Failure;

    fn score(&mut self, candidate: &File, step: &Step) -> Result<f64, Failure> {
        let k = self.journal.entries.len();
        if let Some(replay) = &self.replay
            && let Some(e) = replay.entries.get(k)
        {
            if e.pass != step.pass || e.removal != step.describe() {
                return Err(self.diverged(replay.spans[k].clone(), e, step));
            }
            return Ok(e.score);
        }
        Ok(Summary::of(&self.episodes.rewards(candidate).0).mean)
    }

    fn stepped(&mut self, step: &Step) -> Result<(), Failure> {
        self.journal.entries.push(Entry::of(step));
        let replayed = self
            .replay
            .as_ref()
            .is_some_and(|r| r.entries.len() >= self.journal.entries.len());
        self.bar.set_message(format!(
            "pass {}, {} rules, {} tests",
            step.pass, step.rules, step.tests
        ));
        match self.path {
            Some(path) if !replayed => learning::write(path, self.journal.text().as_bytes()),
            _ => Ok(()),
        }
    }

    fn progress(&mut self, at: Progress) {
        self.bar.set_length(at.of as u64);
        self.bar.set_position(at.done as u64);
    }
}

impl Scoring<'_> {
    /// `E711`: the journal's entry `e` (at `span`) is not `step`.
    fn diverged(&self, span: Range<usize>, e: &Entry, step: &Step) -> Failure {
        let (Some(path), Some(replay)) = (self.path, &self.replay) else {
            unreachable!("only a journal read from a file is replayed")
        };
        let d = Diagnostic::new(
            Code::JournalDamaged,
            "the journal does not follow this pruning",
        )
        .primary(
            span,
            format!(
                "records {} in pass {}; this pruning tries {} in pass {}",
                e.removal,
                e.pass,
                step.describe(),
                step.pass
            ),
        )
        .help("`--fresh` starts the pruning over");
        Failure::Report(render::to_text(
            &[d],
            &path.display().to_string(),
            &replay.text,
            self.color.enabled(),
        ))
    }
}

/// A line per pass: removals tried and kept, and where the rules stand.
fn pass_lines(pruned: &Pruned, baseline: f64) -> Vec<String> {
    let mut score = baseline;
    let (mut rules, mut tests) = (0, 0);
    (1..=pruned.passes)
        .map(|pass| {
            let steps: Vec<&Step> = pruned.steps.iter().filter(|s| s.pass == pass).collect();
            let kept = steps.iter().filter(|s| s.kept).count();
            if let Some(last) = steps.last() {
                (rules, tests) = (last.rules, last.tests);
            }
            if let Some(last_kept) = steps.iter().rev().find(|s| s.kept) {
                score = last_kept.score;
            }
            format!(
                "pass {pass}: {kept} of {} removals kept; {rules} rules, {tests} tests, reward {score:.4} (original {baseline:.4})",
                steps.len(),
            )
        })
        .collect()
}

/// What `srmc prune` prints: the pruned rules, with a header of figures and
/// a comment per rule.
struct Report<'a> {
    args: &'a Args,
    source: &'a str,
    file: &'a File,
    pruned: &'a Pruned,
    /// Rewards on the scoring episodes, before and after.
    before: Summary,
    after: Summary,
    /// The pruned rules' usage on the scoring episodes.
    usage: &'a Usage,
    /// Rewards of the original and the pruned rules on the held-out episodes.
    check: &'a [Vec<f64>; 2],
    /// Seeds per scenario there.
    per: usize,
}

impl Report<'_> {
    fn text(&self) -> String {
        let a = self.args;
        let count = |f: &File| (prune::rules(f).count(), prune::tests(f));
        let ((r0, t0), (r1, t1)) = (count(self.file), count(&self.pruned.file));
        let n = self.before.n;
        let scenarios = n / a.seeds as usize;
        let tried = self.pruned.steps.len();
        let kept = self.pruned.kept().count();
        let mut header = vec![
            format!(
                "Pruned by srmc prune from {}: {} {}{}, {}, tolerance {}.",
                self.source,
                if a.setup.len() == 1 {
                    "setup"
                } else {
                    "setups"
                },
                a.setup.join(", "),
                if a.noise { " with noise" } else { "" },
                plural(scenarios, "scenario") + " x " + &plural(a.seeds as usize, "seed"),
                a.tolerance
            ),
            format!(
                "{r0} -> {r1} rules, {t0} -> {t1} tests: {kept} of {tried} removals kept in {}.",
                plural(self.pruned.passes, "pass")
            ),
            format!(
                "Mean reward in those {}: {:.4} -> {:.4}.",
                plural(n, "episode"),
                self.before.mean,
                self.after.mean
            ),
            self.held_out(),
        ];
        let gone: Vec<&str> = self
            .pruned
            .kept()
            .filter(|s| s.removed.is_none())
            .map(|s| s.rule.as_str())
            .collect();
        if !gone.is_empty() {
            header.push(format!("Rules removed: {}.", gone.join(", ")));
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
                "paired t test on the {} scenario means: p = {:.3}",
                after.len(),
                t.p
            ),
            None => "one scenario: no test".to_string(),
        };
        let seeds = match self.args.seeds {
            1 => "seed 2".to_string(),
            s => format!("seeds {} to {}", s + 1, 2 * s),
        };
        format!(
            "In {} that chose nothing ({seeds}): {:.4} -> {:.4}, {:+.4} ({test}).",
            plural(b.n, "episode"),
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
            plural(fired as usize, "time"),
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

/// "1 seed", "3 seeds", "2 passes".
fn plural(n: usize, what: &str) -> String {
    match (n, what.ends_with('s')) {
        (1, _) => format!("1 {what}"),
        (_, true) => format!("{n} {what}es"),
        _ => format!("{n} {what}s"),
    }
}
