//! `srmc replay RULES.srm RECORDING.jsonl`: run rules on what a robot
//! perceived, as a recording holds it (`crate::recording`), and say what
//! they would have decided: whether as the robot did, where not (which rule
//! each fired, most frequent first, with the first line), and how often
//! each rule fires and matches on it.
//!
//! A line is decided as recorded when the rules could decide so: some rule
//! of highest strength among those matching has the recorded action and
//! parameters and, for an action that `NEEDS` a track, steers by the
//! recorded one; with no rule matching, when the robot did nothing either.
//! So the rules that made a recording replay it in full agreement, whatever
//! the draws among tied rules; the draw that picks the rule reported as
//! firing is one stream from `--seed`, in line order.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::lower::lower;
use srm_compiler::render;
use srm_compiler::vocab::Vocabulary;
use srm_learn::assess::Usage;
use srm_runtime::{Percept, Program, Scratch, decide};

use crate::cmd::assess::usage_table;
use crate::cmd::build::checked_rules;
use crate::cmd::check::Color;
use crate::fsutil::{MAX_RECORDING, TextError};
use crate::recording::{self, Line};
use crate::words::count;

pub mod alike;

use alike::Judge;

/// The most pairs of rules listed; the rest are summed.
const LISTED: usize = 8;
/// The most errors of a recording shown.
const SHOWN_ERRORS: usize = 20;
/// The names of the state files `--states` writes: `replay-1.toml`, ...
const STATE_PREFIX: &str = "replay-";

/// Whether `name` is one of the state files `--states` writes.
fn is_state_name(name: &str) -> bool {
    crate::state::is_numbered(name, &[STATE_PREFIX])
}

/// Run rules on a robot's recorded percepts: would they decide as it did?
#[derive(clap::Args)]
pub struct Args {
    /// The rules: a rule file (`-` reads standard input) or a compiled
    /// `.srmb` of the standard vocabulary.
    rules: String,
    /// The recording: a JSON line per decision, as `srmc sim --record`, the
    /// C interface's `srm_record` and the Python module's `Robot.record`
    /// write it (up to 1 GiB).
    recording: PathBuf,
    /// The seed of the draws among rules of equal highest strength: one
    /// stream, in line order.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Write the state of the first line of each difference listed to DIR
    /// (made if need be; `replay-1.toml`, ..., replacing those an earlier
    /// replay left there), for `srmc explain RULES --state FILE`.
    #[arg(long, value_name = "DIR")]
    states: Option<PathBuf>,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

pub fn run(args: Args) -> ExitCode {
    match replay(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(code) => code,
    }
}

fn replay(args: &Args) -> Result<(), ExitCode> {
    let (program, vocab) = rules(&args.rules, args.color)?;
    let name = args.recording.display().to_string();
    let text = read(&args.recording, args.color)?;
    let mut replay = Replay::new(&program, &vocab, args.seed);
    let summary = recording::read(&text, &vocab, |line| replay.line(line)).map_err(|errors| {
        let shown = &errors[..errors.len().min(SHOWN_ERRORS)];
        let report = render::to_text(shown, &name, &text, args.color.enabled());
        let _ = std::io::stderr().lock().write_all(report.as_bytes());
        let more = if errors.len() > SHOWN_ERRORS {
            format!(" (the first {SHOWN_ERRORS} shown)")
        } else {
            String::new()
        };
        eprintln!("error: `{name}` has {}{more}", count(errors.len(), "error"));
        ExitCode::from(1)
    })?;
    let rules_name = if args.rules == "-" {
        "<stdin>"
    } else {
        &args.rules
    };
    let mut out = format!(
        "rules `{rules_name}` ({}), recording `{name}`: {}{}\n",
        count(program.n_rules(), "rule"),
        count(summary.lines, "decision"),
        replay.who()
    );
    if let Some((line, note)) = &summary.first_beyond {
        let _ = writeln!(
            out,
            "note: {} beyond {} declared range, judged as its nearest bound; the first, line {line}: {note}",
            count(summary.beyond, "reading"),
            if summary.beyond == 1 { "its" } else { "their" }
        );
    }
    let states = replay.differences(&mut out, rules_name, args.states.as_deref());
    let over = format!("the recording's {}", count(summary.lines, "decision"));
    out.push('\n');
    out.push_str(&usage_table(rules_name, &program, &replay.usage, &over));
    let _ = std::io::stdout().lock().write_all(out.as_bytes());
    match &args.states {
        Some(dir) => crate::state::write_files(dir, &states, is_state_name),
        None => Ok(()),
    }
}

/// The rules to replay, of any vocabulary from a rule file, of the standard
/// one from a `.srmb`.
fn rules(file: &str, color: Color) -> Result<(Program, Arc<Vocabulary>), ExitCode> {
    if file.ends_with(".srmb") {
        return crate::program_file::compiled(file, color);
    }
    let (_, checked) = checked_rules(file, color)?;
    Ok((lower(&checked.rules, &checked.vocab), checked.vocab))
}

/// The recording's text, or the error reported.
fn read(path: &Path, color: Color) -> Result<String, ExitCode> {
    let name = path.display().to_string();
    match crate::fsutil::read_text_up_to(path, MAX_RECORDING) {
        Ok(text) => Ok(text),
        Err(TextError::Io(e)) => {
            eprintln!("error: cannot read `{name}`: {e}");
            Err(ExitCode::from(2))
        }
        Err(TextError::NotUtf8 { text, at, message }) => {
            let d = Diagnostic::new(Code::StateSyntax, message).primary(at, "not UTF-8");
            let report = render::to_text(&[d], &name, &text, color.enabled());
            let _ = std::io::stderr().lock().write_all(report.as_bytes());
            Err(ExitCode::from(1))
        }
    }
}

/// The rules' decisions on a recording, line after line.
struct Replay<'p> {
    judge: Judge<'p>,
    scratch: Scratch,
    rng: ChaCha8Rng,
    usage: Usage,
    /// Lines that say what the robot did, and of those the ones decided so.
    recorded: u64,
    same: u64,
    /// Per (recorded, replayed) pair of decisions that differ: how often,
    /// and the first line.
    differ: BTreeMap<(String, String), Difference>,
    robots: BTreeMap<u64, (u64, u64)>,
}

/// Decisions that differ: on how many lines, and the first of them.
struct Difference {
    lines: u64,
    first: usize,
    robot: Option<u64>,
    step: Option<u64>,
    percept: Percept,
}

impl<'p> Replay<'p> {
    fn new(program: &'p Program, vocab: &'p Vocabulary, seed: u64) -> Self {
        Replay {
            judge: Judge { program, vocab },
            scratch: Scratch::new(program),
            rng: ChaCha8Rng::seed_from_u64(seed),
            usage: Usage {
                fired: vec![0; program.n_rules()],
                active: vec![0; program.n_rules()],
            },
            recorded: 0,
            same: 0,
            differ: BTreeMap::new(),
            robots: BTreeMap::new(),
        }
    }

    /// Decides `line`'s state and counts the decision.
    fn line(&mut self, line: Line) {
        let (program, percept) = (self.judge.program, &line.percept);
        let decision = decide(program, percept, &mut self.rng, &mut self.scratch);
        for r in self.scratch.active_rules() {
            self.usage.active[r] += 1;
        }
        if let Some(d) = &decision {
            self.usage.fired[d.rule] += 1;
        }
        if let (Some(robot), Some(step)) = (line.robot, line.step) {
            let (lo, hi) = self.robots.entry(robot).or_insert((step, step));
            (*lo, *hi) = ((*lo).min(step), (*hi).max(step));
        }
        let Some(logged) = &line.decision else {
            return;
        };
        self.recorded += 1;
        if self
            .judge
            .could_decide(&self.scratch, decision.as_ref(), logged, percept)
        {
            self.same += 1;
            return;
        }
        let mut would = self.judge.decision_text(decision.as_ref(), false);
        if self.judge.same_call(logged, decision.as_ref()) {
            would.push_str(", by another track");
        }
        let key = (self.judge.logged_text(logged, false), would);
        self.differ
            .entry(key)
            .or_insert_with(|| Difference {
                lines: 0,
                first: line.number,
                robot: line.robot,
                step: line.step,
                percept: line.percept.clone(),
            })
            .lines += 1;
    }

    /// ", 10 robots, steps 0 to 750" when the lines say.
    fn who(&self) -> String {
        if self.robots.is_empty() {
            return String::new();
        }
        let lo = self.robots.values().map(|r| r.0).min().unwrap_or(0);
        let hi = self.robots.values().map(|r| r.1).max().unwrap_or(0);
        format!(
            " of {}, steps {lo} to {hi}",
            count(self.robots.len(), "robot")
        )
    }

    /// The agreement and the table of differences, added to `out`; the
    /// state files to write into `states`.
    fn differences(
        &self,
        out: &mut String,
        rules: &str,
        states: Option<&Path>,
    ) -> Vec<(PathBuf, String)> {
        if self.recorded == 0 {
            out.push_str(
                "\nthe recording does not say what the robot decided: nothing to compare\n",
            );
            return Vec::new();
        }
        let share = |n: u64| 100.0 * n as f64 / self.recorded as f64;
        let _ = write!(
            out,
            "\nthe rules decide as recorded in {} of {} decisions ({:.1}%)",
            self.same,
            self.recorded,
            share(self.same)
        );
        let mut rows: Vec<(&(String, String), &Difference)> = self.differ.iter().collect();
        rows.sort_by_key(|(_, d)| (std::cmp::Reverse(d.lines), d.first));
        if rows.is_empty() {
            out.push_str(".\n");
            return Vec::new();
        }
        out.push_str(":\n");
        let mut files = Vec::new();
        let mut table: Vec<[String; 4]> = vec![[
            "decisions".into(),
            "recorded".into(),
            "the rules would fire".into(),
            "first at".into(),
        ]];
        for (k, ((was, would), d)) in rows.iter().take(LISTED).enumerate() {
            let mut at = format!("line {}", d.first);
            if let (Some(robot), Some(step)) = (d.robot, d.step) {
                let _ = write!(at, " (robot {robot}, step {step})");
            }
            if let Some(dir) = states {
                let path = dir.join(format!("{STATE_PREFIX}{}.toml", k + 1));
                let comments = [
                    format!("The state of {at} of the recording (srmc replay)."),
                    format!("Recorded: {was}; the rules of `{rules}` would fire {would}."),
                    format!(
                        "`srmc explain {rules} --state {}` shows why.",
                        path.display()
                    ),
                ];
                files.push((
                    path.clone(),
                    crate::state::to_toml(&d.percept, self.judge.vocab, &comments),
                ));
                let _ = write!(at, ", {}", path.display());
            }
            table.push([
                format!("{} ({:.1}%)", d.lines, share(d.lines)),
                was.clone(),
                would.clone(),
                at,
            ]);
        }
        if rows.len() > LISTED {
            let rest: u64 = rows[LISTED..].iter().map(|(_, d)| d.lines).sum();
            let pairs = format!("({} more pairs)", rows.len() - LISTED);
            table.push([
                format!("{rest} ({:.1}%)", share(rest)),
                pairs,
                String::new(),
                String::new(),
            ]);
        }
        let width = |k: usize| {
            table
                .iter()
                .map(|r| r[k].chars().count())
                .max()
                .unwrap_or(0)
        };
        let (w0, w1, w2) = (width(0), width(1), width(2));
        for [n, a, b, at] in &table {
            let line = format!("  {n:>w0$}  {a:<w1$}  {b:<w2$}  {at}");
            out.push_str(line.trim_end());
            out.push('\n');
        }
        files
    }
}
