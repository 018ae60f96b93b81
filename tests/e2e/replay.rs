//! `srmc sim --record` and `srmc replay`: a simulated recording holds each
//! decision the episode made, the rules that made it replay it in full
//! agreement (ties included), other rules differ exactly where they would
//! decide otherwise, and a bad recording is refused, every error at once.

use crate::util::{build, code, record, root, srmc, stderr, stdout, temp_dir};

fn replay(args: &[&str]) -> String {
    let mut all = vec!["replay"];
    all.extend(args);
    let o = srmc(&all, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    stdout(&o)
}

/// The number of robot-steps in which the usage table says `rule` fired.
fn fired(report: &str, rule: &str) -> u64 {
    let row = report
        .lines()
        .find(|l| l.split_whitespace().nth(4) == Some(rule))
        .unwrap_or_else(|| panic!("no row of {rule}:\n{report}"));
    row.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn a_recording_holds_every_decision_and_its_rules_replay_it_in_full() {
    let dir = temp_dir("replay_full");
    let decisions = dir.join("d.csv");
    let path = dir.join("run.jsonl").to_str().unwrap().to_string();
    let args = [
        "sim",
        "stdlib/apriori.srm",
        "--setup",
        "6",
        "--record",
        &path,
        "--decisions",
        decisions.to_str().unwrap(),
    ];
    let o = srmc(&args, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // A line per row of the decisions file, the same robot, step and rule.
    let csv = std::fs::read_to_string(&decisions).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(lines.len(), rows.len());
    assert!(lines.len() > 500, "{} decisions", lines.len());
    for (line, row) in lines.iter().zip(&rows) {
        assert_eq!(line["step"].to_string(), row[0]);
        assert_eq!(line["robot"].to_string(), row[1]);
        let rule = line["decision"]["rule"].as_str().unwrap_or("");
        assert_eq!(rule, row[6], "{line}");
        let tracks = line["state"]["tracks"].as_array().unwrap();
        assert_eq!(line["state"]["No_of_tracks"], tracks.len(), "{line}");
    }

    let report = replay(&["stdlib/apriori.srm", &path]);
    let n = lines.len();
    assert!(
        report.contains(&format!(
            "recording `{path}`: {n} decisions of 5 robots, steps 0 to "
        )),
        "{report}"
    );
    assert!(
        report.contains(&format!(
            "the rules decide as recorded in {n} of {n} decisions (100.0%).\n"
        )),
        "{report}"
    );
    // The usage table counts the firings the decisions file lists.
    let wander = rows.iter().filter(|r| r[6] == "Wander").count() as u64;
    assert_eq!(fired(&report, "Wander"), wander, "{report}");
    // The compiled rules replay it alike.
    let program = dir.join("apriori.srmb");
    let o = srmc(
        &[
            "build",
            "stdlib/apriori.srm",
            "-o",
            program.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let compiled = replay(&[program.to_str().unwrap(), &path]);
    let program_name = program.to_str().unwrap();
    assert_eq!(compiled.replace(program_name, "stdlib/apriori.srm"), report);
}

#[test]
fn rules_without_one_differ_exactly_where_it_fired() {
    let dir = temp_dir("replay_less");
    let path = record(&dir, "stdlib/apriori.srm", "run.jsonl", "3");
    let full = replay(&["stdlib/apriori.srm", &path]);
    let turned = fired(&full, "TurnBeforeWall");
    assert!(turned > 0, "{full}");

    let apriori = std::fs::read_to_string(root().join("stdlib/apriori.srm")).unwrap();
    let start = apriori.find("RULE TurnBeforeWall").unwrap();
    let end = start + apriori[start..].find("\n\n").unwrap();
    let less = dir.join("less.srm");
    std::fs::write(&less, format!("{}{}", &apriori[..start], &apriori[end..])).unwrap();
    // The folder is made; state files of an earlier replay are replaced.
    let states = dir.join("states");
    let less = less.to_str().unwrap();
    let report = replay(&[less, &path, "--states", states.to_str().unwrap()]);
    std::fs::write(states.join("replay-9.toml"), "old").unwrap();
    std::fs::write(states.join("notes.txt"), "mine").unwrap();
    assert_eq!(
        replay(&[less, &path, "--states", states.to_str().unwrap()]),
        report
    );
    assert!(!states.join("replay-9.toml").exists());
    assert!(states.join("notes.txt").exists());
    let n: u64 = std::fs::read_to_string(&path).unwrap().lines().count() as u64;
    assert!(
        report.contains(&format!(
            "the rules decide as recorded in {} of {n} decisions",
            n - turned
        )),
        "{report}"
    );
    // One pair only: where TurnBeforeWall turned, the rules without it do
    // something else, and its state file says why.
    let table: Vec<&str> = report
        .lines()
        .skip_while(|l| !l.contains("the rules would fire"))
        .skip(1)
        .take_while(|l| !l.is_empty())
        .collect();
    assert_eq!(table.len(), 1, "{report}");
    assert!(
        table[0].trim_start().starts_with(&format!("{turned} (")),
        "{report}"
    );
    assert!(table[0].contains("TurnBeforeWall: TurnRight (Speed = 0.2, Turn_rate = 30)"));
    let state = states.join("replay-1.toml");
    assert!(table[0].ends_with(state.to_str().unwrap()), "{report}");
    let o = srmc(&["explain", less, "--state", state.to_str().unwrap()], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let would = table[0]
        .split("  ")
        .filter(|c| !c.is_empty())
        .nth(2)
        .unwrap();
    let rule = would.trim().split(':').next().unwrap();
    assert!(
        stdout(&o).contains(&format!("fires: {rule} (line")),
        "{}",
        stdout(&o)
    );

    // The recording's line itself explained: what the robot did there, and
    // whether these rules could.
    let line = table[0]
        .split("line ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap();
    let explain = |rules: &str| {
        let o = srmc(&["explain", rules, "--state", &path, "--line", line], None);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        stdout(&o)
    };
    let here = explain(less);
    assert!(
        here.contains(&format!("recorded at line {line} (robot ")),
        "{here}"
    );
    assert!(
        here.contains("the robot fired TurnBeforeWall: TurnRight (Speed = 0.2, Turn_rate = 30); these rules decide otherwise\n"),
        "{here}"
    );
    assert!(here.contains(&format!("fires: {rule} (line")), "{here}");
    assert!(explain("stdlib/apriori.srm").contains("; these rules could decide so\n"));
    let args = [
        "explain", less, "--state", &path, "--line", line, "--format", "json",
    ];
    let json: serde_json::Value = serde_json::from_str(&stdout(&srmc(&args, None))).unwrap();
    let recorded = &json["recorded"];
    assert_eq!(recorded["line"].as_u64(), line.parse().ok());
    assert_eq!(
        recorded["fired"],
        "TurnBeforeWall: TurnRight (Speed = 0.2, Turn_rate = 30)"
    );
    assert_eq!(recorded["could_decide"], false);
    assert_eq!(json["fires"]["rule"], rule);
    for (args, why) in [
        (
            vec!["--state", &path],
            "give the line to explain with `--line N`",
        ),
        (
            vec!["--state", &path, "--line", "99999"],
            "has no decision at line 99999",
        ),
        (
            vec!["--state", "tests/e2e/states/team.toml", "--line", "1"],
            "`--line` is for a recording",
        ),
    ] {
        let mut all = vec!["explain", less];
        all.extend(args);
        let o = srmc(&all, None);
        assert_eq!(code(&o), 2, "{}", stderr(&o));
        assert!(stderr(&o).contains(why), "{}", stderr(&o));
    }
}

#[test]
fn a_draw_among_tied_rules_is_no_difference() {
    let dir = temp_dir("replay_ties");
    // Two rules of equal strength that always match: each step draws one.
    let rules = dir.join("tied.srm");
    std::fs::write(
        &rules,
        "RULE Left (strength = 0.5) THEN Action = TurnLeft (Speed = 0.3, Turn_rate = 20)\n\
         RULE Right (strength = 0.5) THEN Action = TurnRight (Speed = 0.3, Turn_rate = 20)\n",
    )
    .unwrap();
    let rules = rules.to_str().unwrap();
    let path = record(&dir, rules, "run.jsonl", "1");
    for seed in ["0", "9"] {
        let report = replay(&[rules, &path, "--seed", seed]);
        let n = std::fs::read_to_string(&path).unwrap().lines().count();
        assert!(
            report.contains(&format!("in {n} of {n} decisions (100.0%).")),
            "{report}"
        );
        // Both rules fire in the replay, by the draw.
        assert!(
            fired(&report, "Left") > 0 && fired(&report, "Right") > 0,
            "{report}"
        );
    }
    // A rule of other parameters is a difference.
    let other = build(
        &dir,
        "other",
        "RULE Left (strength = 0.5) THEN Action = TurnLeft (Speed = 0.3, Turn_rate = 25)\n",
    );
    let report = replay(&[&other, &path]);
    assert!(
        report.contains("Left: TurnLeft (Speed = 0.3, Turn_rate = 25)"),
        "{report}"
    );
    assert!(!report.contains("(100.0%)"), "{report}");
}

#[test]
fn states_alone_are_replayed_without_a_comparison() {
    let dir = temp_dir("replay_states");
    let path = dir.join("seen.jsonl");
    let state = r#"{"Stall": true, "Target_in_gripper": false, "No_of_tracks": 0, "tracks": []}"#;
    std::fs::write(
        &path,
        format!("{{\"state\": {state}}}\n{{\"state\": {state}}}\n"),
    )
    .unwrap();
    let report = replay(&["stdlib/apriori.srm", path.to_str().unwrap()]);
    assert!(report.contains(": 2 decisions\n"), "{report}");
    assert!(
        report.contains("does not say what the robot decided"),
        "{report}"
    );
    assert_eq!(fired(&report, "UnstallTurn"), 2, "{report}");
}

#[test]
fn a_bad_recording_is_refused_with_every_error_labelled() {
    let dir = temp_dir("replay_bad");
    let path = dir.join("bad.jsonl");
    let state = r#"{"Stall": false, "Target_in_gripper": false, "No_of_tracks": 0, "tracks": []}"#;
    let lines = [
        format!(r#"{{"step": 1, "state": {state}}}"#),
        format!(r#"{{"step": 1.5, "state": {state}}}"#),
        format!(r#"{{"decision": {{"rule": "R", "action": "Jump"}}, "state": {state}}}"#),
        r#"{"state": {"Stall": 2, "Target_in_gripper": false, "No_of_tracks": 0, "tracks": []}}"#
            .to_string(),
        format!(r#"{{"stat": {state}}}"#),
    ];
    std::fs::write(&path, lines.join("\n")).unwrap();
    let o = srmc(
        &[
            "replay",
            "stdlib/apriori.srm",
            path.to_str().unwrap(),
            "--color",
            "never",
        ],
        None,
    );
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    for (code, line) in [("E606", 2), ("E607", 3), ("E604", 4), ("E606", 5)] {
        assert!(err.contains(&format!("[{code}]")), "{code}: {err}");
        assert!(
            err.contains(&format!("bad.jsonl:{line}:")),
            "line {line}: {err}"
        );
    }
    assert!(err.contains("did you mean `state`?"), "{err}");
    assert!(err.ends_with("has 5 errors\n"), "{err}");
    assert_eq!(stdout(&o), "");

    // Many bad lines: the first 20 are shown.
    std::fs::write(&path, "[]\n".repeat(30)).unwrap();
    let o = srmc(
        &["replay", "stdlib/apriori.srm", path.to_str().unwrap()],
        None,
    );
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).ends_with("has 30 errors (the first 20 shown)\n"),
        "{}",
        stderr(&o)
    );
    assert_eq!(stderr(&o).matches("[E606]").count(), 20, "{}", stderr(&o));

    let o = srmc(&["replay", "stdlib/apriori.srm", "no/such.jsonl"], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("cannot read `no/such.jsonl`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn several_recordings_are_one_tally_and_json_gives_every_difference() {
    let dir = temp_dir("replay_several");
    let a = record(&dir, "stdlib/apriori.srm", "a.jsonl", "1");
    let b = record(&dir, "stdlib/apriori.srm", "b.jsonl", "2");
    let weaker = dir.join("weaker.srm");
    let apriori = std::fs::read_to_string(root().join("stdlib/apriori.srm")).unwrap();
    // Turning before a wall, and the approach of a seen target, are weaker
    // than wandering now: wherever either fired, another rule fires.
    let edited = apriori
        .replace(
            "RULE TurnBeforeWall (strength = 0.5)",
            "RULE TurnBeforeWall (strength = 0.05)",
        )
        .replace(
            "RULE ApproachSeenTarget (strength = 0.75)",
            "RULE ApproachSeenTarget (strength = 0.05)",
        );
    std::fs::write(&weaker, edited).unwrap();
    let weaker = weaker.to_str().unwrap();
    let json = |files: &[&str]| -> serde_json::Value {
        let mut args = vec![weaker];
        args.extend(files);
        args.extend(["--format", "json"]);
        serde_json::from_str(&replay(&args)).unwrap()
    };
    let (one, two, both) = (json(&[&a]), json(&[&b]), json(&[&a, &b]));
    for key in ["decisions", "recorded", "same"] {
        let sum = one[key].as_u64().unwrap() + two[key].as_u64().unwrap();
        assert_eq!(both[key].as_u64().unwrap(), sum, "{key}");
    }
    let differences = both["differences"].as_array().unwrap();
    let differing: u64 = differences
        .iter()
        .map(|d| d["decisions"].as_u64().unwrap())
        .sum();
    assert_eq!(
        differing,
        both["recorded"].as_u64().unwrap() - both["same"].as_u64().unwrap()
    );
    for d in differences {
        let rule = d["recorded"]["rule"].as_str().unwrap();
        assert!(
            ["TurnBeforeWall", "ApproachSeenTarget"].contains(&rule),
            "{d}"
        );
        assert_ne!(d["replayed"]["rule"].as_str(), Some(rule), "{d}");
        assert!(d["replayed"]["params"]["Speed"].is_number(), "{d}");
        let first = d["first"]["file"].as_str().unwrap();
        assert!(first == a || first == b, "{d}");
    }
    assert_eq!(both["recordings"][1]["file"], b.as_str());
    assert_eq!(both["recordings"][1]["robots"], 5);
    // Every line in the decisions file, those that differ as counted.
    let csv = dir.join("d.csv");
    let csv_arg = csv.to_str().unwrap();
    replay(&[weaker, &a, &b, "--decisions", csv_arg]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len() as u64, both["decisions"].as_u64().unwrap());
    let differ: Vec<&Vec<&str>> = rows.iter().filter(|r| r[12] == "false").collect();
    assert_eq!(differ.len() as u64, differing);
    for r in &differ {
        assert!(
            ["TurnBeforeWall", "ApproachSeenTarget"].contains(&r[4]),
            "{r:?}"
        );
        assert_ne!(r[4], r[8], "{r:?}");
    }
    assert!(
        rows.iter()
            .all(|r| r.len() == 13 && (r[0] == a || r[0] == b))
    );
    let o = srmc(&["replay", weaker, &a, "--decisions", &a], None);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("is a recording replayed"),
        "{}",
        stderr(&o)
    );
    // As text, the first lines name their recording.
    let text = replay(&[weaker, &a, &b]);
    assert!(text.contains("2 recordings, "), "{text}");
    assert!(
        text.contains(&format!("{a}:")) || text.contains(&format!("{b}:")),
        "{text}"
    );

    // The errors of every recording are given, then exit code 1.
    let bad = dir.join("bad.jsonl");
    std::fs::write(&bad, "[]\n").unwrap();
    let worse = dir.join("worse.jsonl");
    std::fs::write(&worse, "{}\n").unwrap();
    let (bad, worse) = (bad.to_str().unwrap(), worse.to_str().unwrap());
    let o = srmc(&["replay", weaker, bad, &a, worse], None);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(
        err.contains(&format!("error: `{bad}` has 1 error\n")),
        "{err}"
    );
    assert!(
        err.contains(&format!("error: `{worse}` has 1 error\n")),
        "{err}"
    );
    assert_eq!(stdout(&o), "");
}

#[test]
fn the_report_reads_as_reviewed() {
    let dir = temp_dir("replay_snapshot");
    let path = record(&dir, "stdlib/apriori.srm", "run.jsonl", "3");
    let apriori = std::fs::read_to_string(root().join("stdlib/apriori.srm")).unwrap();
    let edited = dir.join("edited.srm");
    let slower = apriori.replace(
        "Action = ApproachOpening (Speed = 0.6)",
        "Action = ApproachOpening (Speed = 0.4)",
    );
    std::fs::write(&edited, slower).unwrap();
    let report = replay(&[edited.to_str().unwrap(), &path]);
    insta::assert_snapshot!(report.replace(dir.to_str().unwrap(), "[dir]"));
}

#[test]
fn rules_of_another_vocabulary_replay_from_source_or_with_vocab() {
    let dir = temp_dir("replay_vocab");
    let vocab = dir.join("rover.srm");
    std::fs::write(
        &vocab,
        "PLATFORM Rover\nSENSOR Battery : real [0, 100] percent\nTRACK Dist : real [0, 10] m\n\
         ACTION Dock\nACTION Roam (Speed : real [0, 1] m/s)\n",
    )
    .unwrap();
    let rules = dir.join("rules.srm");
    std::fs::write(
        &rules,
        "USE \"rover.srm\"\n\
         RULE Low (strength = 0.9) IF Battery < 20 THEN Action = Dock\n\
         RULE Go (strength = 0.1) THEN Action = Roam (Speed = 0.5)\n",
    )
    .unwrap();
    let program = dir.join("rules.srmb");
    let o = srmc(
        &[
            "build",
            rules.to_str().unwrap(),
            "-o",
            program.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let run = dir.join("run.jsonl");
    let line = |battery: u32, decision: &str| {
        format!(
            "{{\"decision\":{decision},\"state\":{{\"Battery\":{battery},\"tracks\":[{{\"Dist\":2}}]}}}}\n"
        )
    };
    let dock = r#"{"rule":"Low","action":"Dock"}"#;
    let roam = r#"{"rule":"Go","action":"Roam","params":{"Speed":0.5}}"#;
    std::fs::write(&run, line(10, dock) + &line(50, roam) + &line(15, roam)).unwrap();
    let (rules, program, run, vocab) = (
        rules.to_str().unwrap(),
        program.to_str().unwrap(),
        run.to_str().unwrap(),
        vocab.to_str().unwrap(),
    );
    let from_source = replay(&[rules, run]);
    assert!(
        from_source.contains("decide as recorded in 2 of 3 decisions"),
        "{from_source}"
    );
    assert!(
        from_source.contains("Go: Roam (Speed = 0.5)  Low: Dock"),
        "{from_source}"
    );
    let compiled = replay(&[program, run, "--vocab", vocab]);
    assert_eq!(compiled.replace(program, rules), from_source);
    // Without `--vocab` the program is not of the standard vocabulary.
    let o = srmc(&["replay", program, run, "--color", "never"], None);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("[E703]"), "{}", stderr(&o));
    let o = srmc(&["replay", rules, run, "--vocab", vocab], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("`--vocab` is for a compiled `.srmb`"),
        "{}",
        stderr(&o)
    );
}
