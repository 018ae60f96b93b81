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
