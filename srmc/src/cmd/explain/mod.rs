//! `srmc explain RULES.srm --state STATE.toml`: what the rule engine makes
//! of one perceived state. Which rules match (the active set A(s)), which
//! fires and why (its strength, and the draw among ties), its witness
//! track, and for each rule that does not match the first of its tests, in
//! source order, that fails, with the value seen.
//!
//! The state file's format and how it is read: `crate::state`. With
//! `--line N`, the state is line N of a recording (`crate::recording`), and
//! the report begins with what the robot did there and whether these rules
//! could have (`replay::alike`). The parts: `matching` (the decision and
//! the expectations covering the state, as data, and as text), `why` (why
//! a rule does not match), `json` (`--format json`).

mod json;
mod matching;
mod why;

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::lower::lower;
use srm_compiler::render;
use srm_runtime::{Percept, Scratch, decide};

use self::matching::{Case, explanation};
use crate::cmd::build::checked_rules;
use crate::cmd::check::{Color, Format};
use crate::cmd::replay::alike::Judge;
use crate::fsutil::TextError;
use crate::recording::Logged;
use crate::state::{self, State};

/// Explain what the rules decide in one state, and why.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file (`-` reads standard input), or a compiled `.srmb` of
    /// the standard vocabulary, as the rules it reads back as.
    file: String,

    /// The perceived state: a `.toml` or `.json` file, or a recording
    /// (`.jsonl`, as `srmc sim --record` and robots write) with `--line`.
    #[arg(long, value_name = "FILE")]
    state: PathBuf,

    /// With a recording as the state: the line to explain (from 1, as
    /// `srmc replay` names them); what the robot did there is shown too.
    #[arg(long, value_name = "N")]
    line: Option<usize>,

    /// The seed of the draw among rules of equal highest strength.
    #[arg(long, default_value_t = 0)]
    seed: u64,

    /// The report as text, or as one JSON object (for scripts and tools:
    /// every rule named, tests quoted as written).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,

    /// Colour in diagnostics: `auto` colours when standard error is a
    /// terminal and `NO_COLOR` is not set.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

pub fn run(args: Args) -> ExitCode {
    let (source, checked) = match checked_rules(&args.file, args.color) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let state_name = args.state.display().to_string();
    let recording = args.state.extension().is_some_and(|e| e == "jsonl");
    let format = state::Format::of(&args.state);
    let input = match (recording, format, args.line) {
        (true, _, Some(n)) => Input::Line(n),
        (false, Some(format), None) => Input::State(format),
        (true, _, None) => {
            eprintln!(
                "error: `{state_name}` is a recording: give the line to explain with `--line N`"
            );
            return ExitCode::from(2);
        }
        (false, Some(_), Some(_)) => {
            eprintln!("error: `--line` is for a recording (`.jsonl`), not `{state_name}`");
            return ExitCode::from(2);
        }
        (false, None, _) => {
            eprintln!(
                "error: `{state_name}`: a state file is `.toml` or `.json`, a recording `.jsonl`"
            );
            return ExitCode::from(2);
        }
    };
    let read_text = if recording {
        crate::fsutil::read_text_up_to(&args.state, crate::fsutil::MAX_RECORDING)
    } else {
        crate::fsutil::read_text(&args.state)
    };
    let text = match read_text {
        Ok(t) => t,
        Err(TextError::Io(e)) => {
            eprintln!("error: cannot read `{state_name}`: {e}");
            return ExitCode::from(2);
        }
        Err(TextError::NotUtf8 { text, at, message }) => {
            let d = Diagnostic::new(Code::StateSyntax, message).primary(at, "not UTF-8");
            let report = render::to_text(&[d], &state_name, &text, args.color.enabled());
            let _ = std::io::stderr().lock().write_all(report.as_bytes());
            return ExitCode::from(1);
        }
    };
    let read = match input {
        Input::State(format) => state::read(&text, format, &checked.vocab).map(|s| (s, None)),
        Input::Line(n) => match crate::recording::read_one(&text, n, &checked.vocab) {
            None => {
                eprintln!("error: `{state_name}` has no decision at line {n}");
                return ExitCode::from(2);
            }
            Some(line) => line.map(|l| {
                let state = State {
                    percept: l.percept,
                    notes: l.notes,
                };
                (state, Some((l.number, l.robot, l.step, l.decision)))
            }),
        },
    };
    let (State { percept, notes }, recorded) = match read {
        Ok(s) => s,
        Err(errors) => {
            let report = render::to_text(&errors, &state_name, &text, args.color.enabled());
            let _ = std::io::stderr().lock().write_all(report.as_bytes());
            eprintln!(
                "error: `{state_name}` has {}",
                crate::words::count(errors.len(), "error")
            );
            return ExitCode::from(1);
        }
    };
    let program = lower(&checked.rules, &checked.vocab);
    let (rules, vocab) = (&checked.rules, &checked.vocab);
    let case = Case {
        program: &program,
        rules,
        vocab,
        percept: &percept,
        src: &source.text,
        seed: args.seed,
    };
    let explained = explanation(&case);
    let judge = Judge {
        program: &program,
        vocab,
    };
    let recorded = (recorded.as_ref()).map(|r| recorded_at(&judge, r, &percept, args.seed));
    let out = match args.format {
        Format::Json => {
            let report = json::Report {
                rules_file: &source.name,
                state: &state_name,
                notes: &notes,
                recorded: recorded.as_ref(),
                explained: &explained,
                covering: &matching::expectations_here(&checked, &percept),
                expectations: checked.expects.len(),
            };
            json::report(&report, &case).to_string() + "\n"
        }
        Format::Text => {
            let mut header = format!(
                "rules `{}`, state `{state_name}`: {} sensors, {} tracks\n\n",
                source.name,
                percept.sensors.len(),
                percept.n_tracks()
            );
            if let Some(recorded) = &recorded {
                header.push_str(&recorded.text());
            }
            for note in &notes {
                let _ = writeln!(header, "note: {note}");
            }
            if !notes.is_empty() {
                header.push('\n');
            }
            header + &explained.text(&case) + &matching::expectations_text(&checked, &percept)
        }
    };
    let _ = std::io::stdout().lock().write_all(out.as_bytes());
    ExitCode::SUCCESS
}

/// A recorded line: its number, robot, step and decision.
type Recorded = (usize, Option<u64>, Option<u64>, Option<Logged>);

/// What the robot did at a recorded line, and whether these rules could
/// have done it.
pub struct RecordedAt {
    pub number: usize,
    pub robot: Option<u64>,
    pub step: Option<u64>,
    /// What it did; `None` when the line does not record it.
    pub did: Option<Did>,
}

/// A recorded decision, and whether the rules explained could make it.
pub struct Did {
    /// The rule it fired and its call ("GoToTarget: ApproachTarget (Speed
    /// = 0.5) to track 0"); `None`: no rule of its matched.
    pub fired: Option<String>,
    pub could: bool,
}

/// [`RecordedAt`] of `recorded`, judged on `percept`, ties drawn with `seed`.
fn recorded_at(judge: &Judge, recorded: &Recorded, percept: &Percept, seed: u64) -> RecordedAt {
    let (number, robot, step, decision) = recorded;
    let did = decision.as_ref().map(|logged| {
        let mut scratch = Scratch::new(judge.program);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let d = decide(judge.program, percept, &mut rng, &mut scratch);
        Did {
            fired: (*logged != Logged::Nothing).then(|| judge.logged_text(logged, true)),
            could: judge.could_decide(&scratch, d.as_ref(), logged, percept),
        }
    });
    RecordedAt {
        number: *number,
        robot: *robot,
        step: *step,
        did,
    }
}

impl RecordedAt {
    /// "recorded at line 3 (robot 0, step 2): the robot fired ...; these
    /// rules could decide so", and a blank line.
    fn text(&self) -> String {
        let mut at = format!("line {}", self.number);
        if let (Some(robot), Some(step)) = (self.robot, self.step) {
            let _ = write!(at, " (robot {robot}, step {step})");
        }
        let what = match &self.did {
            None => "what the robot did is not recorded".to_string(),
            Some(did) => {
                let verdict = if did.could {
                    "these rules could decide so"
                } else {
                    "these rules decide otherwise"
                };
                match &did.fired {
                    None => format!("no rule of the robot's matched; {verdict}"),
                    Some(fired) => format!("the robot fired {fired}; {verdict}"),
                }
            }
        };
        format!("recorded at {at}: {what}\n\n")
    }
}

/// What `--state` names: a state file, or a line of a recording.
enum Input {
    State(state::Format),
    Line(usize),
}
