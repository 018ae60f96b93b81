//! Scoring a pruning's candidates on simulated episodes, or replaying the
//! scores an earlier pruning recorded in its journal, and recording each
//! removal tried.

use std::ops::Range;
use std::path::Path;

use indicatif::ProgressBar;
use srm_compiler::ast::File;
use srm_compiler::check::check_rule;
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::lower::lower;
use srm_compiler::render;
use srm_compiler::vocab::Vocabulary;
use srm_learn::assess::{Usage, mean_until, rewards};
use srm_learn::compare::{Rules, agreement_until};
use srm_learn::prune::{self, Progress, Scorer, Step};
use srm_learn::sim_eval::SimEvaluator;
use srm_runtime::Program;

use super::journal::{Entry, Journal};
use super::report::pass_line;
use crate::cmd::check::Color;
use crate::learning::{self, Failure};

/// The episodes rulebases are scored on.
pub struct Episodes<'a> {
    pub eval: &'a SimEvaluator,
    pub vocab: &'a Vocabulary,
    pub seeds: Vec<u64>,
}

impl Episodes<'_> {
    /// The rewards of the rules of `file` (scenario-major) and their usage.
    pub fn rewards(&self, file: &File) -> (Vec<f64>, Usage) {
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

impl Episodes<'_> {
    /// The mean reward of the rules of `file`, or any number below
    /// `enough` once they cannot reach it (`mean_until`: the episodes left
    /// are skipped).
    pub fn mean_until(&self, file: &File, enough: f64) -> f64 {
        let program = compile(file, self.vocab);
        let n = self.eval.n_scenarios();
        mean_until(
            self.eval,
            n,
            &program,
            program.strengths(),
            &self.seeds,
            enough,
        )
    }

    /// The share of robot-steps in which the rules of `file` would do what
    /// `original` does, with `original` driving.
    pub fn agreement(&self, original: &Program, file: &File) -> f64 {
        self.agreement_until(original, file, 0.0)
    }

    /// [`Episodes::agreement`], or any number below `enough` once it cannot
    /// reach it (`compare::agreement_until`: the episodes left are skipped).
    pub fn agreement_until(&self, original: &Program, file: &File, enough: f64) -> f64 {
        let program = compile(file, self.vocab);
        agreement_until(
            self.eval,
            Rules::of(original),
            Rules::of(&program),
            &self.seeds,
            enough,
        )
    }
}

/// The program of the rules of `file`, every one of which checks.
pub fn compile(file: &File, vocab: &Vocabulary) -> Program {
    let checked: Vec<_> = prune::rules(file)
        .map(|r| check_rule(r, vocab).expect("pruning keeps rules that check"))
        .collect();
    lower(&checked, vocab)
}

/// Scores removals on the episodes, or replays them from a journal, and
/// records each in the journal.
pub struct Scoring<'a> {
    pub episodes: &'a Episodes<'a>,
    /// The original rules, which candidates' agreement is measured against.
    pub original: &'a Program,
    pub bar: ProgressBar,
    /// What this pruning has done, written after every step when it has a path.
    pub journal: Journal,
    /// The earlier journal this pruning replays.
    pub replay: Option<Replay>,
    pub path: Option<&'a Path>,
    pub color: Color,
    /// Whether to say how each pass ended, and what to say it against:
    /// the original's reward and its rules and tests.
    pub passes: Option<(f64, (usize, usize))>,
    /// The pass under way.
    pub pass: usize,
    /// The score the removal being tried needs, and the agreement.
    pub enough: f64,
    pub agreeing: Option<f64>,
}

/// An earlier pruning's journal: its entries, where each is in its text.
pub struct Replay {
    pub entries: Vec<Entry>,
    pub spans: Vec<Range<usize>>,
    pub text: String,
}

impl Scorer for Scoring<'_> {
    type Error = Failure;

    fn score(&mut self, candidate: &File, step: &Step, enough: f64) -> Result<f64, Failure> {
        self.enough = enough;
        let k = self.journal.entries.len();
        if let Some(replay) = &self.replay
            && let Some(e) = replay.entries.get(k)
        {
            if e.pass != step.pass || e.removal != step.describe() {
                return Err(self.diverged(replay.spans[k].clone(), e, step));
            }
            // Below what was needed, by how much unknown: any number below.
            return Ok(e.score.answer());
        }
        Ok(self.episodes.mean_until(candidate, enough))
    }

    fn agreement(&mut self, candidate: &File, _: &Step, enough: f64) -> Result<f64, Failure> {
        self.agreeing = Some(enough);
        let k = self.journal.entries.len();
        if let Some(replay) = &self.replay
            && let Some(e) = replay.entries.get(k)
        {
            return e.agreement.map(|a| a.answer()).ok_or_else(|| {
                let why = format!(
                    "records no agreement for {}, which scored enough to need one",
                    e.removal
                );
                self.damaged(replay.spans[k].clone(), why)
            });
        }
        Ok(self
            .episodes
            .agreement_until(self.original, candidate, enough))
    }

    fn stepped(&mut self, step: &Step) -> Result<(), Failure> {
        let entry = Entry::of(step, self.enough, self.agreeing);
        self.journal.entries.push(entry);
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
        if at.pass != self.pass {
            self.pass_ended();
            self.pass = at.pass;
        }
        self.bar.set_length(at.of as u64);
        self.bar.set_position(at.done as u64);
    }
}

impl Scoring<'_> {
    /// Says, above the bar, how the pass under way ended (if there is one,
    /// and unless quiet).
    pub fn pass_ended(&self) {
        if let (Some((baseline, start)), 1..) = (self.passes, self.pass) {
            let line = pass_line(&self.journal.entries, self.pass, baseline, start);
            self.bar.suspend(|| eprintln!("{line}"));
        }
    }

    /// `E711`: the journal's entry `e` (at `span`) is not `step`.
    fn diverged(&self, span: Range<usize>, e: &Entry, step: &Step) -> Failure {
        let why = format!(
            "records {} in pass {}; this pruning tries {} in pass {}",
            e.removal,
            e.pass,
            step.describe(),
            step.pass
        );
        self.damaged(span, why)
    }

    /// `E711`: the journal's entry at `span` is not what this pruning did,
    /// for the reason `why`.
    fn damaged(&self, span: Range<usize>, why: String) -> Failure {
        let (Some(path), Some(replay)) = (self.path, &self.replay) else {
            unreachable!("only a journal read from a file is replayed")
        };
        let d = Diagnostic::new(
            Code::JournalDamaged,
            "the journal does not follow this pruning",
        )
        .primary(span, why)
        .help("`--fresh` starts the pruning over");
        Failure::Report(render::to_text(
            &[d],
            &path.display().to_string(),
            &replay.text,
            self.color.enabled(),
        ))
    }
}
