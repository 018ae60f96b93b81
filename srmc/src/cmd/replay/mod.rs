//! `srmc replay RULES.srm RECORDING.jsonl...`: run rules on what robots
//! perceived, as recordings hold it (`crate::recording`), and say what
//! they would have decided: whether as the robots did, where not (which
//! rule each fired, most frequent first, with the first line), and how
//! often each rule fires and matches on them (`report`).
//!
//! A line is decided as recorded when the rules could decide so: some rule
//! of highest strength among those matching has the recorded action and
//! parameters and, for an action that `NEEDS` a track, steers by the
//! recorded one; with no rule matching, when the robot did nothing either.
//! So the rules that made a recording replay it in full agreement, whatever
//! the draws among tied rules; the draw that picks the rule reported as
//! firing is one stream from `--seed`, in line order. With `--expect
//! SPEC.srm`, the recorded decisions are also held to SPEC's expectations
//! (`expected`).

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::cmd::build::checked_rules;
use crate::cmd::check::{Color, Format};
use crate::fsutil::{AtomicFile, cannot_write};
use crate::program_file;
use crate::recording;

pub mod alike;
mod decisions;
mod expected;
mod report;
mod tally;

use decisions::Decisions;
use expected::Expected;
use report::Run;
use tally::Tally;

/// Run rules on a robot's recorded percepts: would they decide as it did?
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    rules: program_file::PerceptRules,
    /// The recordings: a JSON line per decision, as `srmc sim --record`,
    /// the C interface's `srm_record` and the Python module's
    /// `Robot.record` write them (each up to 1 GiB), replayed in turn.
    #[arg(required = true, value_name = "RECORDING")]
    recordings: Vec<PathBuf>,
    /// The seed of the draws among rules of equal highest strength: one
    /// stream, in line order.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Write the state of the first line of each difference listed to DIR
    /// (made if need be; `replay-1.toml`, ..., replacing those an earlier
    /// replay left there), for `srmc explain RULES --state FILE`.
    #[arg(long, value_name = "DIR")]
    states: Option<PathBuf>,
    /// Write every replayed line to FILE as CSV: the recording, line,
    /// robot and step, the recorded decision, the replayed one, and whether
    /// they are alike.
    #[arg(long, value_name = "FILE")]
    decisions: Option<PathBuf>,
    /// Also count, for each expectation (`EXPECT`) of this file, the
    /// recorded decisions it covers and those it does not allow: what the
    /// robot did against the requirements, whatever the rules replayed.
    #[arg(long, value_name = "SPEC.srm")]
    expect: Option<String>,
    /// `json`: the whole report as one JSON object, every difference listed.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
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
    let (program, vocab) = args.rules.load(args.color)?;
    let spec = match &args.expect {
        None => None,
        Some(path) => {
            let (source, checked) = checked_rules(path, args.color)?;
            if checked.vocab.hash() != vocab.hash() {
                eprintln!(
                    "error: the expectations of `{path}` are of vocabulary `{}`, the rules of `{}`",
                    checked.vocab.platform, vocab.platform
                );
                return Err(ExitCode::from(1));
            }
            if checked.expects.is_empty() {
                eprintln!("error: {path} has no EXPECT (--expect)");
                return Err(ExitCode::from(2));
            }
            Some((source.name, checked.expects))
        }
    };
    let mut expected = spec.as_ref().map(|(_, e)| Expected::new(e, &vocab));
    let mut csv = match &args.decisions {
        None => None,
        Some(path) => {
            if args
                .recordings
                .iter()
                .any(|r| crate::fsutil::same_file(r, path))
            {
                eprintln!(
                    "error: `{}` is a recording replayed: give another `--decisions FILE`",
                    path.display()
                );
                return Err(ExitCode::from(2));
            }
            let file = AtomicFile::create(path).map_err(|e| cannot_write(path, &e))?;
            Some(Decisions::new(file))
        }
    };
    let mut tally = Tally::new(&program, &vocab, args.seed);
    let mut run = Run {
        rules: args.rules.name(),
        recordings: Vec::new(),
        beyond: 0,
        first_beyond: None,
        states: args.states.as_deref(),
        expected: None,
    };
    // Every recording is read, so that all their errors are reported.
    let mut failed = None;
    for (k, path) in args.recordings.iter().enumerate() {
        let name = path.display().to_string();
        let read = recording::file::read(path, &vocab, args.color, |line| {
            if let Some(expected) = &mut expected {
                expected.line(k, &line);
            }
            let (decision, alike) = tally.line(k, &line);
            if let Some(csv) = &mut csv {
                csv.row(&name, &line, &tally.judge, decision.as_ref(), alike);
            }
        });
        match read {
            Ok(summary) => {
                run.recordings.push((name, summary.lines));
                run.beyond += summary.beyond;
                if let (None, Some((line, note))) = (&run.first_beyond, summary.first_beyond) {
                    run.first_beyond = Some((k, line, note));
                }
            }
            Err(code) => {
                failed = failed.max(Some(code));
                run.recordings.push((name, 0));
            }
        }
    }
    if let Some(code) = failed {
        return Err(ExitCode::from(code));
    }
    run.expected = spec.as_ref().map(|(name, _)| name.as_str()).zip(expected);
    let out = match args.format {
        Format::Text => report::text(&tally, &run),
        Format::Json => report::json(&tally, &run).to_string() + "\n",
    };
    if let (Some(csv), Some(path)) = (csv, &args.decisions) {
        csv.finish().map_err(|e| cannot_write(path, &e))?;
    }
    let _ = std::io::stdout().lock().write_all(out.as_bytes());
    match &args.states {
        Some(dir) => {
            let files = report::states(&tally, &run);
            crate::state::write_files(dir, &files, report::is_state_name)
        }
        None => Ok(()),
    }
}
