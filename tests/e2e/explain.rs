//! `srmc explain`: the active set, the fired rule and why, the witness, and
//! the first failing test of every other rule; states in TOML or JSON,
//! checked against the vocabulary.

use crate::util::{code, root, srmc, stderr, stdout, temp_dir};

const TEAM: &str = "tests/e2e/programs/team.srm";

/// Each state of `states/` against `programs/team.srm`.
#[test]
fn states_are_explained_rule_by_rule() {
    insta::glob!("states/*.toml", |path| {
        let state = path.strip_prefix(root()).unwrap().to_str().unwrap();
        let o = srmc(&["explain", TEAM, "--state", state], None);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        insta::assert_snapshot!(stdout(&o));
    });
}

/// `--format json` says what the text says: the same active set in the
/// same order, the same rule firing with its action, the same reasons; and
/// the expectations covering the state.
#[test]
fn the_json_report_says_what_the_text_says() {
    insta::glob!("states/*.toml", |path| {
        let state = path.strip_prefix(root()).unwrap().to_str().unwrap();
        let text = stdout(&srmc(&["explain", TEAM, "--state", state], None));
        let o = srmc(
            &["explain", TEAM, "--state", state, "--format", "json"],
            None,
        );
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert_eq!(json["rules"], TEAM);
        let names = |key: &str| -> Vec<String> {
            (json[key].as_array().unwrap().iter())
                .map(|r| r["rule"].as_str().unwrap().to_string())
                .collect()
        };
        let active: Vec<String> = text
            .lines()
            .skip_while(|l| !l.starts_with("matching rules"))
            .skip(1)
            .take_while(|l| !l.is_empty())
            .map(|l| l.split_whitespace().next().unwrap().to_string())
            .collect();
        assert_eq!(names("active"), active, "{text}");
        match json["fires"].as_object() {
            None => assert!(text.contains("fires: nothing"), "{text}"),
            Some(f) => {
                let rule = f["rule"].as_str().unwrap();
                let line = f["line"].as_u64().unwrap();
                assert!(
                    text.contains(&format!("fires: {rule} (line {line}), ")),
                    "{text}"
                );
                assert!(text.contains(&format!("  Action = {}", f["action"].as_str().unwrap())));
            }
        }
        for r in json["not_matching"].as_array().unwrap() {
            let (rule, line) = (r["rule"].as_str().unwrap(), r["line"].as_u64().unwrap());
            let reason = r["reason"].as_str().unwrap();
            assert!(
                text.contains(&format!("  {rule} (line {line}): {reason}")),
                "{text}"
            );
            for t in r["tracks"].as_array().unwrap() {
                let (track, why) = (t["track"].as_u64().unwrap(), t["reason"].as_str().unwrap());
                assert!(text.contains(&format!("track {track}: {why}")), "{text}");
            }
        }
        assert_eq!(json["expectations"]["total"], 0);
    });

    // The expectations covering a state, met or broken there.
    let dir = temp_dir("explain_json_expect");
    let (rules, state) = (dir.join("r.srm"), dir.join("s.toml"));
    std::fs::write(
        &rules,
        "RULE Go (strength = 0.5) THEN Action = MoveStraight (Speed = 0.5)
         EXPECT Slow IF Stall = false THEN Speed <= 0.2
         EXPECT Moves THEN Action = MoveStraight
         EXPECT StallsStill IF Stall = true THEN NOT Action = MoveStraight
",
    )
    .unwrap();
    std::fs::write(
        &state,
        "Stall = false
Target_in_gripper = false
No_of_tracks = 0
",
    )
    .unwrap();
    let (rules, state) = (rules.to_str().unwrap(), state.to_str().unwrap());
    let o = srmc(
        &["explain", rules, "--state", state, "--format", "json"],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(json["expectations"]["total"], 3);
    let covering: Vec<(String, bool)> = (json["expectations"]["covering"].as_array().unwrap())
        .iter()
        .map(|c| {
            (
                c["name"].as_str().unwrap().to_string(),
                c["met"].as_bool().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        covering,
        [("Slow".to_string(), false), ("Moves".to_string(), true)]
    );
}

#[test]
fn json_states_mean_the_same_as_toml() {
    let dir = temp_dir("explain_json");
    let state = dir.join("team.json");
    let toml: toml::Table = toml::from_str(
        &std::fs::read_to_string(root().join("tests/e2e/states/team.toml")).unwrap(),
    )
    .unwrap();
    std::fs::write(&state, serde_json::to_string(&toml).unwrap()).unwrap();
    let from_json = srmc(&["explain", TEAM, "--state", state.to_str().unwrap()], None);
    let from_toml = srmc(
        &["explain", TEAM, "--state", "tests/e2e/states/team.toml"],
        None,
    );
    assert_eq!(code(&from_json), 0, "{}", stderr(&from_json));
    let body = |o: &std::process::Output| stdout(o).split_once("\n\n").unwrap().1.to_string();
    assert_eq!(body(&from_json), body(&from_toml));
}

#[test]
fn ties_are_drawn_with_the_seed() {
    let dir = temp_dir("explain_ties");
    let (rules, state) = (dir.join("tie.srm"), dir.join("s.toml"));
    std::fs::write(
        &rules,
        "RULE Left (strength = 0.5) THEN Action = TurnLeft (Speed = 0, Turn_rate = 10)\n\
         RULE Right (strength = 0.5) THEN Action = TurnRight (Speed = 0, Turn_rate = 10)\n",
    )
    .unwrap();
    std::fs::write(
        &state,
        "Stall = false\nTarget_in_gripper = false\nNo_of_tracks = 0\n",
    )
    .unwrap();
    let mut fired = std::collections::BTreeSet::new();
    for seed in 0..16 {
        let o = srmc(
            &[
                "explain",
                rules.to_str().unwrap(),
                "--state",
                state.to_str().unwrap(),
                "--seed",
                &seed.to_string(),
            ],
            None,
        );
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        let out = stdout(&o);
        assert!(
            out.contains(&format!(
                "drawn (seed {seed}) among the 2 rules of highest strength 0.5: Left, Right"
            )),
            "{out}"
        );
        let line = out.lines().find(|l| l.starts_with("fires: ")).unwrap();
        fired.insert(
            line["fires: ".len()..]
                .split(' ')
                .next()
                .unwrap()
                .to_string(),
        );
    }
    assert_eq!(fired.len(), 2, "both rules fire for some seed: {fired:?}");
}

/// Each broken state of `bad_states/`: every error at once, each with its
/// code and a label in the state file; and among them every `E6xx` code.
#[test]
fn bad_states_list_every_error_located() {
    let mut seen = std::collections::BTreeSet::new();
    insta::glob!("bad_states/*.{toml,json}", |path| {
        let state = path.strip_prefix(root()).unwrap().to_str().unwrap();
        let o = srmc(
            &["explain", "--color", "never", TEAM, "--state", state],
            None,
        );
        assert_eq!(code(&o), 1, "{}", stderr(&o));
        assert_eq!(stdout(&o), "");
        let err = stderr(&o);
        seen.extend(
            err.match_indices("[E6")
                .map(|(i, _)| err[i + 1..i + 5].to_string()),
        );
        insta::assert_snapshot!(err);
    });
    let codes: Vec<String> = (1..=5).map(|n| format!("E60{n}")).collect();
    assert_eq!(seen.into_iter().collect::<Vec<_>>(), codes);
}

#[test]
fn unreadable_or_unknown_state_files_are_usage_errors_and_bad_rules_refused() {
    let o = srmc(&["explain", TEAM, "--state", "no/such.toml"], None);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("cannot read"), "{}", stderr(&o));
    let o = srmc(
        &["explain", TEAM, "--state", "tests/e2e/programs/team.srm"],
        None,
    );
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("a state file is `.toml` or `.json`"),
        "{}",
        stderr(&o)
    );
    let dir = temp_dir("explain_bad_rules");
    let rules = dir.join("bad.srm");
    std::fs::write(
        &rules,
        "RULE A (strength = 0.5) IF Stal = false THEN Action = ConsumeTarget\n",
    )
    .unwrap();
    let o = srmc(
        &[
            "explain",
            "--color",
            "never",
            rules.to_str().unwrap(),
            "--state",
            "tests/e2e/states/team.toml",
        ],
        None,
    );
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("[E201]"), "{}", stderr(&o));
}

#[test]
fn a_state_that_is_not_utf8_is_e601_at_the_bad_byte() {
    let dir = temp_dir("explain_not_utf8");
    let state = dir.join("s.toml");
    std::fs::write(&state, b"Stall = false # caf\xe9\n").unwrap();
    let o = srmc(&["explain", TEAM, "--state", state.to_str().unwrap()], None);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.starts_with("[E601] Error: the file is not UTF-8 (byte 0xe9 at offset 19)")
            && err.contains("s.toml:1:20"),
        "{err}"
    );
}
