//! Expectations through `srmc check`: a file's own `EXPECT`s, `--expect`
//! with another file's, `--counterexamples` state files that `srmc
//! explain` reads and that agree with what it says fires, and the errors
//! of a spec of another vocabulary or without expectations.

use crate::util::{code, srmc, stderr, stdout, temp_dir};

/// Two rules: avoid what is close, else approach a target, even one
/// beside a robot.
const RULES: &str = "RULE Avoid (strength = 0.9)
IF    EXIST ( Range < 0.8 AND
              Identity = {Robot, Obstacle} )
THEN  Action = AvoidObstacle (Speed = 0, Turn_rate = 30)

RULE Seek (strength = 0.5)
IF    Target_in_gripper = false AND
EXIST ( Identity = Target )
THEN  Action = ApproachTarget (Speed = 0.6)
";

/// Holds for [`RULES`]: the stronger rule avoids whatever is within 0.5 m.
const HOLDS: &str = "EXPECT ClearAhead
IF    EXIST ( Range < 0.5 AND
              Identity = Obstacle )
THEN  Action = AvoidObstacle
";

/// Fails for [`RULES`]: a robot at 1 m does not stop `Seek`.
const FAILS: &str = "EXPECT KeepAway
IF    EXIST ( Range < 1.5 AND
              Identity = Robot )
THEN  NOT Action = ApproachTarget
";

fn path(p: &std::path::Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_files_own_expectations_are_proved_or_refuted() {
    let dir = temp_dir("expect_own");
    let ok = dir.join("ok.srm");
    std::fs::write(&ok, format!("{RULES}\n{HOLDS}")).unwrap();
    let o = srmc(&["check", path(&ok)], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        "0 errors, 0 warnings in 1 file; 1 expectation proved\n"
    );

    let bad = dir.join("bad.srm");
    std::fs::write(&bad, format!("{RULES}\n{HOLDS}\n{FAILS}")).unwrap();
    let o = srmc(&["check", "--color", "never", path(&bad)], None);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(
        err.contains("[E501] Error: expectation `KeepAway` fails: in a state its condition covers, rule `Seek` may fire"),
        "{err}"
    );
    assert!(
        err.contains("`Seek` does ApproachTarget (Speed = 0.6) there"),
        "{err}"
    );
    assert!(!err.contains("ClearAhead"), "{err}");
    assert!(
        err.ends_with("1 error, 0 warnings in 1 file; 1 expectation proved\n"),
        "{err}"
    );

    let o = srmc(&["check", "--format", "json", path(&bad)], None);
    let line: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(line["code"], "E501");
}

#[test]
fn counterexamples_are_state_files_explain_agrees_with() {
    let dir = temp_dir("expect_states");
    let rules = dir.join("rules.srm");
    let spec = dir.join("spec.srm");
    let states = dir.join("states");
    std::fs::write(&rules, RULES).unwrap();
    std::fs::write(&spec, format!("{HOLDS}\n{FAILS}")).unwrap();
    let args = [
        "check",
        "--color",
        "never",
        "--expect",
        path(&spec),
        path(&rules),
        "--counterexamples",
        path(&states),
    ];
    let o = srmc(&args, None);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("expectation `KeepAway` for `") && err.contains("rule `Seek` may fire"),
        "{err}"
    );
    assert!(
        err.contains("spec.srm:"),
        "the failure points into the spec: {err}"
    );
    let names: Vec<String> = std::fs::read_dir(&states)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["rules.KeepAway.toml"]);

    let state = states.join("rules.KeepAway.toml");
    let o = srmc(&["explain", path(&rules), "--state", path(&state)], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("fires: Seek"), "{out}");
    let text = std::fs::read_to_string(&state).unwrap();
    assert!(text.contains("Identity = \"Robot\""), "{text}");

    // Fixed rules leave no counterexample behind; other files stay.
    std::fs::write(states.join("notes.txt"), "mine").unwrap();
    let fixed = RULES.replace(
        "EXIST ( Identity = Target )",
        "EXIST ( Identity = Target ) AND\nNOT EXIST ( Range < 1.5 AND Identity = Robot )",
    );
    std::fs::write(&rules, fixed).unwrap();
    let o = srmc(&args, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let mut names: Vec<String> = std::fs::read_dir(&states)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["notes.txt"]);
}

#[test]
fn a_spec_must_share_the_vocabulary_and_have_expectations() {
    let dir = temp_dir("expect_bad_spec");
    let rules = dir.join("rules.srm");
    std::fs::write(&rules, RULES).unwrap();
    let other = dir.join("other.srm");
    std::fs::write(
        &other,
        "PLATFORM Other\nSENSOR Stall : bool\nACTION AvoidObstacle\n\n\
         EXPECT Stuck\nIF    Stall = true\nTHEN  Action = AvoidObstacle\n",
    )
    .unwrap();
    let o = srmc(
        &[
            "check",
            "--color",
            "never",
            "--expect",
            path(&other),
            path(&rules),
        ],
        None,
    );
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("[E503]"), "{}", stderr(&o));

    let empty = dir.join("empty.srm");
    std::fs::write(&empty, RULES).unwrap();
    let o = srmc(&["check", "--expect", path(&empty), path(&rules)], None);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("has no EXPECT"), "{}", stderr(&o));
}

#[test]
fn failing_expectations_stop_a_build_but_not_an_explanation() {
    let dir = temp_dir("expect_build");
    let rules = dir.join("rules.srm");
    std::fs::write(&rules, format!("{RULES}\n{FAILS}")).unwrap();
    let states = dir.join("states");
    let o = srmc(
        &["check", path(&rules), "--counterexamples", path(&states)],
        None,
    );
    assert_eq!(code(&o), 1);
    let state = states.join("rules.KeepAway.toml");
    let o = srmc(&["explain", path(&rules), "--state", path(&state)], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("fires: Seek"), "{out}");
    assert!(
        out.ends_with(
            "expectations covering this state: 1 of 1\n  KeepAway: broken: Seek may fire here\n"
        ),
        "{out}"
    );
    assert!(
        stderr(&o).contains("note: `") && stderr(&o).contains("fails 1 expectation of its own"),
        "{}",
        stderr(&o)
    );
    let o = srmc(
        &["build", path(&rules), "-o", path(&dir.join("rules.srmb"))],
        None,
    );
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).contains("not built for a robot"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("rules.srmb").exists());
}

#[test]
fn a_file_failing_its_own_expectations_is_still_held_to_the_specs() {
    let dir = temp_dir("expect_both");
    let rules = dir.join("rules.srm");
    std::fs::write(&rules, format!("{RULES}\n{FAILS}")).unwrap();
    let spec = dir.join("spec.srm");
    std::fs::write(&spec, FAILS.replace("KeepAway", "KeepWellAway")).unwrap();
    let o = srmc(
        &[
            "check",
            "--color",
            "never",
            "--expect",
            path(&spec),
            path(&rules),
        ],
        None,
    );
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(err.contains("expectation `KeepAway` fails"), "{err}");
    assert!(err.contains("expectation `KeepWellAway` for `"), "{err}");
    assert!(err.ends_with("2 errors, 0 warnings in 2 files\n"), "{err}");
}

#[test]
fn recordings_are_held_to_the_expectations_the_rules_were_proved_to_meet() {
    let dir = temp_dir("expect_replay");
    let spec = crate::util::root().join("examples/requirements.srm");
    let record = |rules: &str, name: &str| {
        let run = dir.join(name);
        let o = srmc(
            &[
                "sim",
                rules,
                "--setup",
                "1",
                "--scenario",
                "1",
                "--steps",
                "300",
                "--record",
                path(&run),
            ],
            None,
        );
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        run
    };
    // The a priori rules meet the requirements in every state, so no
    // decision of their robots breaks them.
    let apriori = crate::util::root().join("stdlib/apriori.srm");
    let o = srmc(&["check", "--expect", path(&spec), path(&apriori)], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let run = record(path(&apriori), "apriori.jsonl");
    let args = [
        "replay",
        path(&apriori),
        path(&run),
        "--expect",
        path(&spec),
        "--format",
        "json",
    ];
    let o = srmc(&args, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let each = report["expectations"]["each"].as_array().unwrap();
    assert_eq!(each.len(), 3);
    assert!(
        each.iter()
            .all(|e| e["broken"] == 0 && e["first"].is_null()),
        "{each:?}"
    );
    let covered: u64 = each.iter().map(|e| e["covered"].as_u64().unwrap()).sum();
    assert!(covered > 0, "the run meets what the expectations cover");

    // Rules that fail them: their robots' decisions break them, and the
    // first such line is named.
    let avoid = crate::util::root().join("examples/avoid.srm");
    let run = record(path(&avoid), "avoid.jsonl");
    let o = srmc(
        &["replay", path(&avoid), path(&run), "--expect", path(&spec)],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("NoPushingWhenStalled"))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(line.contains("broken, the first at line "), "{line}");
}

#[test]
fn diff_says_which_expectations_each_side_meets() {
    let spec = crate::util::root().join("examples/requirements.srm");
    let apriori = crate::util::root().join("stdlib/apriori.srm");
    let avoid = crate::util::root().join("examples/avoid.srm");
    let args = [
        "diff",
        path(&apriori),
        path(&avoid),
        "--expect",
        path(&spec),
    ];
    let o = srmc(&args, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    let line = |name: &str| {
        out.lines()
            .find(|l| l.trim_start().starts_with(name))
            .unwrap_or_else(|| panic!("no {name} in\n{out}"))
            .to_string()
    };
    assert!(
        line("ConsumeWhatIsHeld").ends_with("old: holds; new: fails, `Wander` may fire  (lost)"),
        "{out}"
    );
    assert!(
        line("NoPushingWhenStalled").contains("new: fails, `Wander` may fire  (lost)"),
        "{out}"
    );
    assert!(
        line("GiveWayToRobots").ends_with("old: holds; new: holds"),
        "{out}"
    );
    let o = srmc(&[&args[..], &["--format", "json"]].concat(), None);
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let each = &report["expectations"]["each"];
    assert_eq!(each[0]["old"], "holds");
    assert_eq!(each[0]["new"], "fails");
}
