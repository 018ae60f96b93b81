//! `srmc decide`: the rule engine behind a pipe. Each state is answered
//! before the next is sent; a recording piped through it comes out as a
//! recording whose decisions its own rules replay in full; a line that is
//! no state is answered with its errors and the session goes on.

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};
use std::sync::mpsc::channel;
use std::time::Duration;

use serde_json::Value;

use crate::util::{code, record, root, srmc, stderr, stdout, temp_dir};

const IN_GRIPPER: &str =
    r#"{"state":{"Stall":false,"Target_in_gripper":true,"No_of_tracks":0,"tracks":[]}}"#;
const SEES_TARGET: &str = r#"{"state":{"Stall":false,"Target_in_gripper":false,"No_of_tracks":1,"tracks":[{"Range":2,"Bearing":-20,"Orientation":0,"Identity":"Target"}]}}"#;

/// A controller's session: each answer read before the next state is
/// written, as a control loop does (an answer held back would hang it:
/// the test gives up after 30 s).
#[test]
fn each_state_is_answered_before_the_next_is_sent() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_srmc"))
        .args(["decide", "stdlib/apriori.srm"])
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut to = child.stdin.take().unwrap();
    let from = BufReader::new(child.stdout.take().unwrap());
    let (answers, answered) = channel();
    std::thread::spawn(move || {
        for line in from.lines() {
            let _ = answers.send(line.unwrap());
        }
    });
    let mut rules = Vec::new();
    for state in [SEES_TARGET, IN_GRIPPER, "{}", SEES_TARGET] {
        writeln!(to, "{state}").unwrap();
        to.flush().unwrap();
        let answer = answered
            .recv_timeout(Duration::from_secs(30))
            .expect("an answer to each line");
        let answer: Value = serde_json::from_str(&answer).unwrap();
        rules.push(match &answer["decision"]["rule"] {
            Value::String(rule) => rule.clone(),
            _ => answer["errors"][0]["code"].as_str().unwrap().to_string(),
        });
    }
    drop(to);
    let status = child.wait().unwrap();
    assert_eq!(
        rules,
        [
            "ApproachSeenTarget",
            "ConsumeInGripper",
            "E606",
            "ApproachSeenTarget"
        ]
    );
    // One line was no state: the exit code says so.
    assert_eq!(status.code(), Some(1));
}

/// Piped through the rules that made it, a simulated recording comes out
/// as a recording (robots and steps kept) that those rules replay in full
/// agreement, as they replay the original.
#[test]
fn a_recording_piped_through_comes_out_as_one_the_rules_replay() {
    let dir = temp_dir("decide_recording");
    let recorded = record(&dir, "stdlib/apriori.srm", "run.jsonl", "0");
    let input = std::fs::read_to_string(&recorded).unwrap();
    // From the file: the answers fill a pipe long before it is all written.
    let o = Command::new(env!("CARGO_BIN_EXE_srmc"))
        .args(["decide", "stdlib/apriori.srm", "--seed", "3"])
        .current_dir(root())
        .stdin(std::fs::File::open(&recorded).unwrap())
        .output()
        .unwrap();
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let answers = stdout(&o);
    assert_eq!(answers.lines().count(), input.lines().count());
    let place = |line: &str| {
        let v: Value = serde_json::from_str(line).unwrap();
        (v["robot"].clone(), v["step"].clone(), v["state"].clone())
    };
    assert!(
        (input.lines().zip(answers.lines())).all(|(a, b)| place(a) == place(b)),
        "the robots, steps and states are the recording's"
    );
    let piped = dir.join("piped.jsonl");
    std::fs::write(&piped, &answers).unwrap();
    let o = srmc(
        &[
            "replay",
            "stdlib/apriori.srm",
            piped.to_str().unwrap(),
            "--format",
            "json",
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let report: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(report["same"], report["decisions"], "{report}");
    assert_eq!(report["decisions"], input.lines().count());
}

/// Refused before any state is read (so none is sent: the pipe would be
/// closed under the writer).
#[test]
fn rules_from_standard_input_are_refused() {
    let o = srmc(&["decide", "-"], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("the states come on standard input"),
        "{}",
        stderr(&o)
    );
    let help = srmc(&["decide", "--help"], None);
    assert!(
        stdout(&help).contains("not `-`, as standard input carries the states")
            && !stdout(&help).contains("reads standard input"),
        "{}",
        stdout(&help)
    );
}

/// A refused line: its errors answered on standard output as a JSON line,
/// rendered on standard error, labelled in the line.
#[test]
fn a_line_that_is_no_state_is_answered_with_its_errors() {
    let o = srmc(
        &["decide", "stdlib/apriori.srm"],
        Some(&format!("{IN_GRIPPER}\n{{\"state\":{{\"Stall\":2}}}}\n")),
    );
    assert_eq!(code(&o), 1);
    let answers: Vec<Value> = (stdout(&o).lines())
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(answers[0]["decision"]["rule"], "ConsumeInGripper");
    assert_eq!(answers[1]["line"], 2);
    let codes: Vec<&str> = (answers[1]["errors"].as_array().unwrap().iter())
        .map(|e| e["code"].as_str().unwrap())
        .collect();
    assert_eq!(codes, ["E604", "E603", "E603"], "{}", answers[1]);
    let err = stderr(&o);
    assert!(err.contains("[E604] Error: "), "{err}");
    assert!(err.contains("line 2 of standard input"), "{err}");
    assert!(
        err.ends_with("error: 1 line of standard input was no state\n"),
        "{err}"
    );
}

/// `examples/pipe/controller.py` drives the engine through the pipe and
/// prints what the C example controller prints for the same percepts.
#[test]
fn the_python_controller_on_the_pipe_decides_as_the_c_one() {
    let o = Command::new("python3")
        .arg("examples/pipe/controller.py")
        .args(["stdlib/apriori.srm", "--srmc", env!("CARGO_BIN_EXE_srmc")])
        .current_dir(root())
        .output()
        .expect("python3 runs");
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        stdout(&o),
        "ApproachSeenTarget: ApproachTarget (Speed = 0.5), by the track 2 m away at -20 deg\n\
         AvoidNearRobot: AvoidObstacle (Speed = 0.1, Turn_rate = 30), by the track 0.9 m away at 25 deg\n\
         ConsumeInGripper: ConsumeTarget\n"
    );
}

/// Only the first 20 refused lines are rendered on standard error, so
/// that a client piping it unread is not stalled; every line is answered.
#[test]
fn a_stream_of_bad_lines_is_answered_and_shown_in_part() {
    let o = srmc(&["decide", "stdlib/apriori.srm"], Some(&"x\n".repeat(25)));
    assert_eq!(code(&o), 1);
    assert_eq!(stdout(&o).lines().count(), 25);
    let err = stderr(&o);
    assert_eq!(err.matches("[E601] Error").count(), 20, "{err}");
    assert_eq!(err.matches("further lines refused").count(), 1, "{err}");
    assert!(
        err.ends_with("error: 25 lines of standard input were no state\n"),
        "{err}"
    );
}
