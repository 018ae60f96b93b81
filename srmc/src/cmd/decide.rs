//! `srmc decide RULES`: the rule engine behind a pipe, for a controller (or
//! a simulator's robot) in any language that can write a line and read
//! one. Each line of standard input is a state as a recording line holds
//! it (`{"state": {...}}`, with `robot` and `step` if the sender likes;
//! a recorded decision is ignored), and each answer, written and flushed at
//! once, is that line as a recording holds it with the rules' decision, so
//! that the answers are a recording of the session for `srmc replay`. A
//! line that is no state gets `{"line": N, "errors": [...]}` instead, its
//! diagnostics on standard error, and the session goes on. Each robot's
//! ties are drawn from a stream of its own, so that its decisions do not
//! depend on how the robots' lines interleave.

use std::collections::BTreeMap;
use std::io::{BufRead, ErrorKind, Read, Write};
use std::process::ExitCode;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::diag::Diagnostic;
use srm_compiler::vocab::Vocabulary;
use srm_runtime::record::write_line;
use srm_runtime::{Program, Scratch, decide};

use crate::cmd::check::Color;
use crate::program_file;
use crate::recording;

/// Decide on each state read from standard input, a JSON line each, as a
/// robot's engine does; answer each with the decision, a recording line.
#[derive(clap::Args)]
#[command(mut_arg("rules", |a| a.help(
    "The rules: a rule file or a compiled `.srmb` (of the standard vocabulary, \
     or of `--vocab`'s); not `-`, as standard input carries the states"
)))]
pub struct Args {
    #[command(flatten)]
    rules: program_file::PerceptRules,
    /// The seed of the draws among rules of equal highest strength: a
    /// stream per robot (the line's `robot`, else 0), in its lines' order.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

/// The longest line read: a state of 32 tracks takes some 3 KB.
const MAX_LINE: usize = 1 << 20;

/// The most robots one session decides for, each with its own tie-break
/// stream.
const MAX_ROBOTS: usize = 4096;

/// The refused lines whose errors are rendered on standard error too: so
/// many, and no more, so that a client that pipes standard error without
/// reading it is not stalled by a stream of bad lines.
const SHOWN: usize = 20;

pub fn run(args: Args) -> ExitCode {
    if args.rules.rules == "-" {
        eprintln!("error: the states come on standard input: give the rules as a file");
        return ExitCode::from(2);
    }
    let (program, vocab) = match args.rules.load(args.color) {
        Ok(loaded) => loaded,
        Err(code) => return code,
    };
    let color = args.color.enabled();
    let mut shown = 0;
    let mut report = |number: usize, text: &str, errors: &[Diagnostic]| {
        shown += 1;
        let mut stderr = std::io::stderr().lock();
        if shown <= SHOWN {
            let name = format!("line {number} of standard input");
            let rendered = srm_compiler::render::to_text(errors, &name, text, color);
            let _ = stderr.write_all(rendered.as_bytes());
        } else if shown == SHOWN + 1 {
            let _ = writeln!(
                stderr,
                "note: further lines refused are answered on standard output only"
            );
        }
    };
    let session = Session::new(&program, &vocab, args.seed);
    match session.serve(
        std::io::stdin().lock(),
        std::io::stdout().lock(),
        &mut report,
    ) {
        Ok(0) => ExitCode::SUCCESS,
        Ok(refused) => {
            eprintln!(
                "error: {} of standard input {} no state",
                crate::words::count(refused, "line"),
                if refused == 1 { "was" } else { "were" }
            );
            ExitCode::from(1)
        }
        // The reader went away: nothing more to answer.
        Err(e) if e.kind() == ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: srmc decide: {e}");
            ExitCode::from(2)
        }
    }
}

/// One engine answering states in turn, for one robot or several.
struct Session<'p> {
    program: &'p Program,
    vocab: &'p Vocabulary,
    scratch: Scratch,
    seed: u64,
    /// Per robot, the stream its ties are drawn from.
    ties: BTreeMap<u64, ChaCha8Rng>,
}

impl<'p> Session<'p> {
    fn new(program: &'p Program, vocab: &'p Vocabulary, seed: u64) -> Self {
        Session {
            program,
            vocab,
            scratch: Scratch::new(program),
            seed,
            ties: BTreeMap::new(),
        }
    }

    /// The tie-break stream of `robot`: ChaCha8 of the seed, stream number
    /// `robot` (robot 0's is the C interface's for the same seed), so that
    /// each robot's decisions are the same however the robots' lines
    /// interleave; `None` beyond [`MAX_ROBOTS`] robots.
    fn ties(&mut self, robot: u64) -> Option<&mut ChaCha8Rng> {
        if !self.ties.contains_key(&robot) && self.ties.len() >= MAX_ROBOTS {
            return None;
        }
        Some(self.ties.entry(robot).or_insert_with(|| {
            let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
            rng.set_stream(robot);
            rng
        }))
    }

    /// Answers each line of `input` on `output` until the input ends,
    /// handing a refused line's errors to `report` (its number, text and
    /// diagnostics); returns how many lines were refused. Blank lines are
    /// skipped and answered by nothing.
    fn serve(
        mut self,
        mut input: impl BufRead,
        mut output: impl Write,
        report: &mut impl FnMut(usize, &str, &[Diagnostic]),
    ) -> std::io::Result<usize> {
        let (mut bytes, mut answer) = (Vec::new(), String::new());
        let (mut number, mut decided, mut refused) = (0, 0u64, 0);
        while let Some(whole) = next_line(&mut input, &mut bytes)? {
            number += 1;
            answer.clear();
            let text = String::from_utf8_lossy(&bytes);
            if whole && text.trim().is_empty() {
                continue;
            }
            let read = match (whole, std::str::from_utf8(&bytes)) {
                (false, _) => Err(vec![too_long(number)]),
                (true, Err(e)) => Err(vec![not_utf8(number, e.valid_up_to()..text.len())]),
                (true, Ok(text)) => recording::read_received(text.trim_end(), number, self.vocab),
            };
            let read = read.and_then(|line| match line.robot.unwrap_or(0) {
                robot if self.ties(robot).is_none() => Err(vec![too_many_robots(number)]),
                _ => Ok(line),
            });
            match read {
                Ok(line) => {
                    let (robot, step) = (line.robot.unwrap_or(0), line.step.unwrap_or(decided));
                    let (p, percept) = (self.program, &line.percept);
                    let ties = self.ties.get_mut(&robot).expect("made above");
                    let d = decide(p, percept, ties, &mut self.scratch);
                    write_line(&mut answer, p, robot, step, percept, d.as_ref())
                        .expect("a String takes any text");
                    decided += 1;
                }
                Err(errors) => {
                    refused += 1;
                    // A line cut at the limit is not shown: a megabyte of it.
                    report(number, if whole { &text } else { "" }, &errors);
                    answer = error_line(number, &errors);
                }
            }
            answer.push('\n');
            output.write_all(answer.as_bytes())?;
            output.flush()?;
        }
        Ok(refused)
    }
}

/// Reads the next line of `input` into `bytes`, without its line ending:
/// `None` at the end of the input, else whether the line was whole (a line
/// longer than [`MAX_LINE`] is cut there, the rest of it skipped).
fn next_line(input: &mut impl BufRead, bytes: &mut Vec<u8>) -> std::io::Result<Option<bool>> {
    bytes.clear();
    let n = input
        .by_ref()
        .take(MAX_LINE as u64 + 1)
        .read_until(b'\n', bytes)?;
    if n == 0 {
        return Ok(None);
    }
    if bytes.last() == Some(&b'\n') || bytes.len() <= MAX_LINE {
        while matches!(bytes.last(), Some(b'\n' | b'\r')) {
            bytes.pop();
        }
        return Ok(Some(true));
    }
    bytes.truncate(MAX_LINE);
    input.skip_until(b'\n')?;
    Ok(Some(false))
}

fn too_many_robots(number: usize) -> Diagnostic {
    Diagnostic::new(
        srm_compiler::codes::Code::RecordingLine,
        format!("line {number} names a robot beyond the first {MAX_ROBOTS} of the session"),
    )
    .primary(0..0, "one robot too many")
    .help("start another `srmc decide` for more robots")
}

fn too_long(number: usize) -> Diagnostic {
    Diagnostic::new(
        srm_compiler::codes::Code::RecordingLine,
        format!("line {number} is longer than {} MiB", MAX_LINE >> 20),
    )
    .primary(0..0, "a line this long is no state")
    .help("each line is one state, `{\"state\": {...}}`, as a recording holds it")
}

fn not_utf8(number: usize, at: std::ops::Range<usize>) -> Diagnostic {
    Diagnostic::new(
        srm_compiler::codes::Code::StateSyntax,
        format!("line {number} is not UTF-8"),
    )
    .primary(at.start..at.start, "not UTF-8 from here")
}

/// The answer to a line refused: its number and each error's code and
/// message, as a JSON line.
fn error_line(number: usize, errors: &[Diagnostic]) -> String {
    let errors: Vec<serde_json::Value> = (errors.iter())
        .map(|d| serde_json::json!({"code": d.code.as_str(), "message": d.message}))
        .collect();
    format!(
        "{{\"line\":{number},\"errors\":{}}}",
        serde_json::Value::from(errors)
    )
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// The lines `next_line` reads from `input`: text, and whether whole.
    fn lines(input: &[u8]) -> Vec<(String, bool)> {
        let (mut input, mut bytes, mut out) = (input, Vec::new(), Vec::new());
        while let Some(whole) = next_line(&mut input, &mut bytes).unwrap() {
            out.push((String::from_utf8_lossy(&bytes).into_owned(), whole));
        }
        out
    }

    #[test]
    fn lines_end_at_a_newline_and_no_further_than_the_limit() {
        let line = |s: &str, whole| (s.to_string(), whole);
        assert_eq!(
            lines(b"a\r\nb\n\nc"),
            [
                line("a", true),
                line("b", true),
                line("", true),
                line("c", true)
            ]
        );
        let mut long = vec![b'x'; MAX_LINE + 10];
        long.extend(b"\nnext\n");
        let read = lines(&long);
        assert_eq!((read[0].0.len(), read[0].1), (MAX_LINE, false));
        assert_eq!(read[1..], [line("next", true)]);
        // Exactly at the limit, a line is whole.
        let mut exact = vec![b'y'; MAX_LINE];
        exact.push(b'\n');
        assert!(lines(&exact)[0].1);
        assert!(lines(b"").is_empty());
    }

    /// The a priori rules, compiled.
    fn apriori() -> Program {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../stdlib/apriori.srm"
        ))
        .unwrap();
        let (_, checked) = srm_compiler::check::check_source(&text, &|_| Err("no".into()));
        srm_compiler::lower::lower(&checked.rules, &checked.vocab)
    }

    proptest! {
        /// Whatever the input (states, states cut or with a byte changed,
        /// any bytes), no line makes the session fail or end early: each
        /// line that is not blank gets one answer, a decision or errors,
        /// and the errors are counted.
        #[test]
        fn any_input_gets_an_answer_per_line(
            lines in prop::collection::vec(
                prop_oneof![
                    Just(SEES.as_bytes().to_vec()),
                    (0..SEES.len()).prop_map(|n| SEES.as_bytes()[..n].to_vec()),
                    (0..SEES.len(), any::<u8>()).prop_map(|(i, b)| {
                        let mut line = SEES.as_bytes().to_vec();
                        line[i] = b;
                        line
                    }),
                    prop::collection::vec(any::<u8>(), 0..40),
                ],
                0..12,
            )
        ) {
            let (program, vocab) = (apriori(), srm_compiler::check::standard_vocabulary());
            let input: Vec<u8> = lines.iter().flat_map(|l| l.iter().chain(b"\n")).copied().collect();
            let mut output = Vec::new();
            let mut reported = 0;
            let refused = Session::new(&program, &vocab, 0)
                .serve(&input[..], &mut output, &mut |_, _: &str, e: &[Diagnostic]| {
                    assert!(!e.is_empty());
                    reported += 1;
                })
                .unwrap();
            let expected = input
                .split(|&b| b == b'\n')
                .filter(|l| !String::from_utf8_lossy(l).trim().is_empty())
                .count();
            let output = String::from_utf8(output).unwrap();
            prop_assert_eq!(output.lines().count(), expected);
            let errors = output.lines().filter(|l| l.starts_with("{\"line\":")).count();
            prop_assert_eq!((refused, reported), (errors, errors));
            for answer in output.lines() {
                let v: serde_json::Value = serde_json::from_str(answer).unwrap();
                prop_assert!(v.get("decision").is_some() != v.get("errors").is_some());
            }
        }
    }

    /// Two robots' decisions are the same whether their lines come in turn
    /// or one robot's after the other's: each has its own tie-break stream,
    /// robot 0's that of the C interface (and of the runtime given
    /// `ChaCha8Rng::seed_from_u64(seed)`).
    #[test]
    fn each_robot_draws_its_ties_from_its_own_stream() {
        let text = "RULE A (strength = 0.5) IF Stall = false THEN Action = MoveStraight (Speed = 0.3)\n\
                    RULE B (strength = 0.5) IF Stall = false THEN Action = TurnLeft (Speed = 0, Turn_rate = 10)\n";
        let (_, checked) = srm_compiler::check::check_source(text, &|_| Err("no".into()));
        let program = srm_compiler::lower::lower(&checked.rules, &checked.vocab);
        let vocab = srm_compiler::check::standard_vocabulary();
        let line = |robot: u64| {
            format!(
                r#"{{"robot":{robot},"state":{{"Stall":false,"Target_in_gripper":false,"No_of_tracks":0,"tracks":[]}}}}"#
            )
        };
        let rules_of = |robots: &[u64]| -> Vec<(u64, String)> {
            let input: String = robots.iter().map(|&r| line(r) + "\n").collect();
            let mut output = Vec::new();
            Session::new(&program, &vocab, 9)
                .serve(
                    input.as_bytes(),
                    &mut output,
                    &mut |_, _: &str, _: &[Diagnostic]| {},
                )
                .unwrap();
            let mut rules: Vec<(u64, String)> = (String::from_utf8(output).unwrap().lines())
                .map(|l| {
                    let v: serde_json::Value = serde_json::from_str(l).unwrap();
                    let rule = v["decision"]["rule"].as_str().unwrap().to_string();
                    (v["robot"].as_u64().unwrap(), rule)
                })
                .collect();
            rules.sort_by_key(|(robot, _)| *robot);
            rules
        };
        let in_turn = rules_of(&[0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1]);
        let one_after = rules_of(&[1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0]);
        assert_eq!(in_turn, one_after);
        let robot0: Vec<&str> = (in_turn.iter())
            .filter(|(r, _)| *r == 0)
            .map(|(_, n)| n.as_str())
            .collect();
        assert!(
            robot0.contains(&"A") && robot0.contains(&"B"),
            "ties are drawn: {robot0:?}"
        );
        // Robot 0 draws as the engine does from the seed's stream.
        let mut ties = ChaCha8Rng::seed_from_u64(9);
        let mut scratch = Scratch::new(&program);
        let percept = srm_runtime::Percept::new(3, 4, 0);
        let engine: Vec<&str> = (0..6)
            .map(|_| decide(&program, &percept, &mut ties, &mut scratch).unwrap())
            .map(|d| program.rule_name(d.rule))
            .collect();
        assert_eq!(robot0, engine);
    }

    #[test]
    fn a_session_decides_for_so_many_robots_and_refuses_more() {
        let (program, vocab) = (apriori(), srm_compiler::check::standard_vocabulary());
        let input: String = (0..=MAX_ROBOTS as u64 + 1)
            .map(|robot| {
                format!(
                    "{{\"robot\":{},{}\n",
                    robot % (MAX_ROBOTS as u64 + 1),
                    &SEES[1..]
                )
            })
            .collect();
        let mut output = Vec::new();
        let mut refused_lines = Vec::new();
        let refused = Session::new(&program, &vocab, 0)
            .serve(
                input.as_bytes(),
                &mut output,
                &mut |n, _: &str, e: &[Diagnostic]| {
                    refused_lines.push((n, e[0].message.clone()));
                },
            )
            .unwrap();
        // Robot 4096 is one too many; robot 0 again is one of the first.
        assert_eq!(refused, 1);
        assert_eq!(refused_lines[0].0, MAX_ROBOTS + 1);
        assert!(
            refused_lines[0].1.contains("beyond the first 4096"),
            "{refused_lines:?}"
        );
        assert_eq!(
            String::from_utf8(output).unwrap().lines().count(),
            MAX_ROBOTS + 2
        );
    }

    const SEES: &str = r#"{"state":{"Stall":false,"Target_in_gripper":false,"No_of_tracks":1,"tracks":[{"Range":2,"Bearing":-20,"Orientation":0,"Identity":"Target"}]}}"#;

    #[test]
    fn each_line_is_answered_and_a_bad_one_does_not_end_the_session() {
        let vocab = srm_compiler::check::standard_vocabulary();
        let program = apriori();
        let state =
            r#"{"state":{"Stall":false,"Target_in_gripper":true,"No_of_tracks":0,"tracks":[]}}"#;
        let placed = format!(r#"{{"robot":2,"step":7,{}"#, &state[1..]);
        let mut input = Vec::new();
        for line in [state.as_bytes(), b"", b"[1]", b"\xff{", placed.as_bytes()] {
            input.extend(line);
            input.push(b'\n');
        }
        let mut output = Vec::new();
        let mut reported = Vec::new();
        let refused = Session::new(&program, &vocab, 0)
            .serve(
                &input[..],
                &mut output,
                &mut |n, _: &str, e: &[Diagnostic]| reported.push((n, e[0].code.as_str())),
            )
            .unwrap();
        let output = String::from_utf8(output).unwrap();
        let answers: Vec<&str> = output.lines().collect();
        assert_eq!(refused, 2);
        assert_eq!(reported, [(3, "E606"), (4, "E601")]);
        assert_eq!(answers.len(), 4, "{output}");
        let consume =
            r#""decision":{"rule":"ConsumeInGripper","action":"ConsumeTarget","params":{}}"#;
        assert!(
            answers[0].starts_with(&format!("{{\"robot\":0,\"step\":0,{consume}")),
            "{}",
            answers[0]
        );
        assert!(
            answers[1].starts_with(r#"{"line":3,"errors":[{"code":"E606","#),
            "{}",
            answers[1]
        );
        assert!(
            answers[2].starts_with(r#"{"line":4,"errors":[{"code":"E601","#),
            "{}",
            answers[2]
        );
        assert!(
            answers[3].starts_with(&format!("{{\"robot\":2,\"step\":7,{consume}")),
            "{}",
            answers[3]
        );
    }
}
