//! `srmc explain RULES.srm --state STATE.toml`: what the rule engine makes
//! of one perceived state. Which rules match (the active set A(s)), which
//! fires and why (its strength, and the draw among ties), its witness
//! track, and for each rule that does not match the first of its tests, in
//! source order, that fails, with the value seen.
//!
//! The state file's format and how it is read: `crate::state`. With
//! `--line N`, the state is line N of a recording (`crate::recording`), and
//! the report begins with what the robot did there and whether these rules
//! could have (`replay::alike`).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::check::Checked;
use srm_compiler::codes::Code;
use srm_compiler::cond::{CheckedRule, Group, Test, ValueSet};
use srm_compiler::diag::Diagnostic;
use srm_compiler::lower::lower;
use srm_compiler::render::{self, line_col};
use srm_compiler::verify;
use srm_compiler::vocab::{Feature, Vocabulary};
use srm_runtime::{Percept, Program, Scratch, decide};

use crate::cmd::build::checked_rules;
use crate::cmd::check::Color;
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
    let report = explain(
        &program,
        &checked.rules,
        &checked.vocab,
        &percept,
        &source.text,
        args.seed,
    ) + &expectations_here(&checked, &percept);
    let mut header = format!(
        "rules `{}`, state `{state_name}`: {} sensors, {} tracks\n\n",
        source.name,
        percept.sensors.len(),
        percept.n_tracks()
    );
    if let Some(recorded) = &recorded {
        let judge = Judge {
            program: &program,
            vocab: &checked.vocab,
        };
        header.push_str(&recorded_header(&judge, recorded, &percept, args.seed));
    }
    for note in &notes {
        let _ = writeln!(header, "note: {note}");
    }
    if !notes.is_empty() {
        header.push('\n');
    }
    let _ = std::io::stdout()
        .lock()
        .write_all((header + &report).as_bytes());
    ExitCode::SUCCESS
}

/// Which of the file's expectations cover `percept` (judged, as the rules
/// are, with readings beyond a range at its bound), and whether the rules
/// meet each there whatever the tie draws; nothing without expectations.
fn expectations_here(checked: &Checked, percept: &Percept) -> String {
    if checked.expects.is_empty() {
        return String::new();
    }
    let vocab = &checked.vocab;
    let p = vocab.as_declared(percept);
    let rules = &checked.rules;
    let strongest = verify::strongest(rules, &p);
    let covering: Vec<_> = (checked.expects.iter())
        .filter(|e| e.condition.holds_in(&p, vocab))
        .collect();
    let mut out = format!(
        "\nexpectations covering this state: {} of {}\n",
        covering.len(),
        checked.expects.len()
    );
    for e in covering {
        let breaking: Vec<&str> = (strongest.iter())
            .filter(|&&r| !e.allows_rule(&rules[r]))
            .map(|&r| rules[r].name.as_str())
            .collect();
        let verdict = match (strongest.is_empty(), breaking.as_slice()) {
            (true, _) if e.allows(None) => "met: no rule fires, as it allows".to_string(),
            (true, _) => "broken: no rule fires here".to_string(),
            (false, []) => "met".to_string(),
            (false, names) => format!("broken: {} may fire here", names.join(" or ")),
        };
        let _ = writeln!(out, "  {}: {verdict}", e.name);
    }
    out
}

/// A recorded line: its number, robot, step and decision.
type Recorded = (usize, Option<u64>, Option<u64>, Option<Logged>);

/// What the robot did at a recorded line, and whether `judge`'s rules
/// (ties drawn with `seed`) could have done it on `percept`.
fn recorded_header(judge: &Judge, recorded: &Recorded, percept: &Percept, seed: u64) -> String {
    let (number, robot, step, decision) = recorded;
    let mut at = format!("line {number}");
    if let (Some(robot), Some(step)) = (robot, step) {
        let _ = write!(at, " (robot {robot}, step {step})");
    }
    let what = match decision {
        None => "what the robot did is not recorded".to_string(),
        Some(logged) => {
            let mut scratch = Scratch::new(judge.program);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let d = decide(judge.program, percept, &mut rng, &mut scratch);
            let verdict = if judge.could_decide(&scratch, d.as_ref(), logged, percept) {
                "these rules could decide so"
            } else {
                "these rules decide otherwise"
            };
            match logged {
                Logged::Nothing => format!("no rule of the robot's matched; {verdict}"),
                Logged::Fired(_) => {
                    format!(
                        "the robot fired {}; {verdict}",
                        judge.logged_text(logged, true)
                    )
                }
            }
        }
    };
    format!("recorded at {at}: {what}\n\n")
}

/// What `--state` names: a state file, or a line of a recording.
enum Input {
    State(state::Format),
    Line(usize),
}

/// A value as the rules write it: a bool or enum by name.
fn shown(f: &Feature, v: f64) -> String {
    match f.ty.value_names().get(v as usize) {
        Some(name) if f.ty.cardinality().is_some() => name.to_string(),
        _ => format!("{v}"),
    }
}

/// The values a test admits: `[0, 2.5)`, `{Robot, Target}`.
fn set_text(f: &Feature, set: &ValueSet) -> String {
    match set {
        ValueSet::Range(i) => format!(
            "{}{}, {}{}",
            if i.lo_closed { "[" } else { "(" },
            i.lo,
            i.hi,
            if i.hi_closed { "]" } else { ")" }
        ),
        ValueSet::Members(m) => {
            let names = f.ty.value_names();
            let admitted: Vec<&str> = (0..names.len())
                .filter(|&i| m & (1 << i) != 0)
                .map(|i| names[i])
                .collect();
            format!("{{{}}}", admitted.join(", "))
        }
    }
}

/// Why `t` fails on `values`, if it does (on the value as judged: a
/// number beyond its range as the nearest bound).
fn test_failure(t: &Test, features: &[Feature], values: &[f64], src: &str) -> Option<String> {
    let (f, v) = (&features[t.feature], values[t.feature]);
    (!t.set.contains(f.ty.as_declared(v))).then(|| {
        format!(
            "`{}` fails: {} is {}, not in {}",
            &src[t.span.clone()],
            f.name,
            shown(f, v),
            set_text(f, &t.set)
        )
    })
}

/// Why `rule` does not match: its first failing test or group, in source
/// order, with the values seen.
fn why_not(rule: &CheckedRule, vocab: &Vocabulary, percept: &Percept, src: &str) -> String {
    enum Part<'a> {
        Own(&'a Test),
        Group(&'a Group),
    }
    let c = &rule.condition;
    let mut parts: Vec<(usize, Part)> = c
        .own
        .tests
        .iter()
        .map(|t| (t.span.start, Part::Own(t)))
        .collect();
    parts.extend(c.groups.iter().map(|g| (g.span.start, Part::Group(g))));
    parts.sort_by_key(|(at, _)| *at);
    let tracks = || (0..percept.n_tracks()).map(|t| (t, percept.track(t)));
    for (_, part) in parts {
        match part {
            Part::Own(t) => {
                if let Some(why) = test_failure(t, &vocab.sensors, &percept.sensors, src) {
                    return why;
                }
            }
            Part::Group(g) => {
                let text = &src[g.span.clone()];
                let judged = |row: &[f64]| -> Vec<f64> {
                    let judge = |(v, f): (&f64, &Feature)| f.ty.as_declared(*v);
                    row.iter().zip(&vocab.tracks).map(judge).collect()
                };
                let meets = tracks()
                    .find(|(_, row)| g.conj.matches(&judged(row)))
                    .map(|(t, _)| t);
                match (g.negated, meets) {
                    (true, Some(t)) => return format!("`{text}` fails: track {t} meets it"),
                    (false, None) if percept.n_tracks() == 0 => {
                        return format!("`{text}` fails: there are no tracks");
                    }
                    (false, None) => {
                        let mut out = format!("`{text}` fails: no track meets it");
                        for (t, row) in tracks() {
                            let mut tests: Vec<&Test> = g.conj.tests.iter().collect();
                            tests.sort_by_key(|t| t.span.start);
                            let why = tests
                                .iter()
                                .find_map(|x| test_failure(x, &vocab.tracks, row, src));
                            let _ = write!(out, "\n      track {t}: {}", why.unwrap_or_default());
                        }
                        return out;
                    }
                    _ => {}
                }
            }
        }
    }
    NO_REASON.to_string()
}

/// What [`why_not`] says of a rule whose every test holds.
const NO_REASON: &str = "every test holds, yet the engine found no match (please report this)";

/// The explanation, as text.
fn explain(
    program: &Program,
    rules: &[CheckedRule],
    vocab: &Vocabulary,
    percept: &Percept,
    src: &str,
    seed: u64,
) -> String {
    let mut scratch = Scratch::new(program);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let decision = decide(program, percept, &mut rng, &mut scratch);
    let line = |r: usize| line_col(src, rules[r].name_span.start).line;
    let mut out = String::new();

    let mut active: Vec<usize> = scratch.active_rules().collect();
    active.sort_by(|&a, &b| program.strengths()[b].total_cmp(&program.strengths()[a]));
    let width = rules.iter().map(|r| r.name.len()).max().unwrap_or(0);
    let _ = writeln!(
        out,
        "matching rules (the active set A(s)): {} of {}",
        active.len(),
        rules.len()
    );
    for &r in &active {
        let witness = match srm_runtime::witness(program, r, percept) {
            Some(t) => format!("  witness: track {t}"),
            None => String::new(),
        };
        let _ = writeln!(
            out,
            "  {:width$}  strength {}{witness}",
            rules[r].name, rules[r].strength
        );
    }

    out.push('\n');
    match decision {
        None => out.push_str("fires: nothing, no rule matches\n"),
        Some(d) => {
            let s = program.strengths()[d.rule];
            let tied: Vec<&str> = active
                .iter()
                .filter(|&&r| program.strengths()[r] == s)
                .map(|&r| rules[r].name.as_str())
                .collect();
            let why = if tied.len() == 1 {
                format!("the highest strength, {s}")
            } else {
                format!(
                    "drawn (seed {seed}) among the {} rules of highest strength {s}: {}",
                    tied.len(),
                    tied.join(", ")
                )
            };
            let _ = writeln!(
                out,
                "fires: {} (line {}), {why}",
                rules[d.rule].name,
                line(d.rule)
            );
            let action = &vocab.actions[d.action];
            let args: Vec<String> = action
                .params
                .iter()
                .zip(program.params(d.rule))
                .map(|(p, v)| format!("{} = {v}", p.name))
                .collect();
            let call = if args.is_empty() {
                action.name.clone()
            } else {
                format!("{} ({})", action.name, args.join(", "))
            };
            let _ = writeln!(out, "  Action = {call}");
            if let Some(t) = d.witness {
                let row = percept.track(t);
                let attrs: Vec<String> = vocab
                    .tracks
                    .iter()
                    .zip(row)
                    .map(|(f, &v)| format!("{} = {}", f.name, shown(f, v)))
                    .collect();
                let _ = writeln!(
                    out,
                    "  witness: track {t} ({}), the first track meeting its EXIST",
                    attrs.join(", ")
                );
            }
        }
    }

    let failing: Vec<usize> = (0..rules.len())
        .filter(|&r| !scratch.is_active(r))
        .collect();
    if !failing.is_empty() {
        out.push_str("\nrules that do not match:\n");
        for r in failing {
            let _ = writeln!(
                out,
                "  {} (line {}): {}",
                rules[r].name,
                line(r),
                why_not(&rules[r], vocab, percept, src)
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rulegen;
    use rand::Rng;
    use srm_compiler::check::{check_source, standard_vocabulary};
    use srm_compiler::print::print_rule;

    /// On random rulebases and percepts, readings beyond the declared
    /// ranges included, explain reads the tests as the engine does: a rule
    /// it finds a failing test in is exactly one the engine found inactive.
    #[test]
    fn a_reason_is_found_exactly_for_the_rules_that_do_not_match() {
        let vocab = standard_vocabulary();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut reasons = 0;
        for _ in 0..30 {
            let rules = rulegen::rules(&mut rng, &vocab, 30);
            let src: String = rules.iter().map(|r| print_rule(r) + "\n").collect();
            let (_, checked) = check_source(&src, &|_| Err("no files".into()));
            assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
            let program = lower(&checked.rules, &checked.vocab);
            let mut scratch = Scratch::new(&program);
            for _ in 0..20 {
                let n_tracks = rng.random_range(0..8);
                let view = rulegen::robot_percept(&mut rng, &vocab, n_tracks);
                srm_runtime::match_rules(&program, &view, &mut scratch);
                for (r, rule) in checked.rules.iter().enumerate() {
                    let why = why_not(rule, &checked.vocab, &view, &src);
                    assert_eq!(
                        why == NO_REASON,
                        scratch.is_active(r),
                        "rule {r}: {why}\n{src}\n{view:?}"
                    );
                    reasons += usize::from(why != NO_REASON);
                }
            }
        }
        assert!(reasons > 1000, "only {reasons} rules failed a test");
    }
}
