//! `srmc sim`: one episode, its numbers consistent with equation (2),
//! repeatable, drawn as SVG; bad layouts, setups and rules refused.

use crate::util::{build, code, root, srmc, stderr, stdout, temp_dir};

/// The first number after `label` in the report.
fn number(report: &str, label: &str) -> f64 {
    let line = report
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_else(|| panic!("no {label} in {report}"));
    line[label.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn an_episode_reports_cleared_detected_time_and_the_reward_of_equation_2() {
    let args = [
        "sim",
        "stdlib/apriori.srm",
        "--setup",
        "1",
        "--scenario",
        "5",
        "--seed",
        "2",
    ];
    let o = srmc(&args, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let report = stdout(&o);
    assert!(
        report.starts_with("setup 1 scenario 5, seed 2: 10 robots, 10 targets\n"),
        "{report}"
    );
    let cleared = number(&report, "cleared:") as usize;
    let detected = number(&report, "detected:") as usize;
    let steps = number(&report, "time:") as usize;
    let reward = number(&report, "reward:");
    assert!(cleared <= detected && detected <= 10 && steps <= 1000);
    let expected = srm_sim::reward(cleared, detected - cleared, 10, steps, 1000);
    assert!((reward - expected).abs() < 5e-4, "{reward} vs {expected}");
    // The same seed gives the same episode.
    assert_eq!(stdout(&srmc(&args, None)), report);

    // As JSON, the same episode, its reward exact.
    let o = srmc(&[&args[..], &["--format", "json"]].concat(), None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(json["scenario"], "setup 1 scenario 5");
    assert_eq!(
        (json["seed"].as_u64(), json["robots"].as_u64()),
        (Some(2), Some(10))
    );
    let count = |key: &str| json[key].as_u64().unwrap() as usize;
    assert_eq!(
        (count("cleared"), count("detected"), count("steps")),
        (cleared, detected, steps)
    );
    assert_eq!(json["reward"].as_f64().unwrap(), expected);
    assert_eq!(json["noise"], serde_json::Value::Null);
}

/// `--by-robot`: a row per robot, in text and in JSON, that adds up to
/// the team's counts, each difference reward between 0 and the team's.
#[test]
fn each_robot_s_part_adds_up_to_the_team_s() {
    let args = ["sim", "stdlib/apriori.srm", "--scenario", "4", "--by-robot"];
    let text = srmc(&args, None);
    assert_eq!(code(&text), 0, "{}", stderr(&text));
    let report = stdout(&text);
    let header = "robot  cleared  detected first  detected alone  difference reward";
    let rows: Vec<Vec<f64>> = (report.lines())
        .skip_while(|l| *l != header)
        .skip(1)
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 10, "{report}");
    let o = srmc(&[&args[..], &["--format", "json"]].concat(), None);
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let parts = json["by_robot"].as_array().unwrap();
    let sum = |key: &str| parts.iter().map(|p| p[key].as_u64().unwrap()).sum::<u64>();
    assert_eq!(sum("cleared"), json["cleared"].as_u64().unwrap());
    assert_eq!(sum("first_detected"), json["detected"].as_u64().unwrap());
    let reward = json["reward"].as_f64().unwrap();
    for (row, part) in rows.iter().zip(parts) {
        let d = part["difference"].as_f64().unwrap();
        assert!((0.0..=reward).contains(&d), "{part}");
        assert_eq!(row[1], part["cleared"].as_f64().unwrap());
        assert_eq!(row[3], part["alone_detected"].as_f64().unwrap());
        assert!((row[4] - d).abs() <= 5e-4, "{row:?} against {part}");
    }
    assert!(
        parts
            .iter()
            .any(|p| p["difference"].as_f64().unwrap() > 0.0)
    );
    let plain = srmc(&["sim", "stdlib/apriori.srm", "--format", "json"], None);
    assert!(!stdout(&plain).contains("by_robot"));
}

/// `--mix FILE:COUNT`: the robots mixed in are named, marked by robot and
/// in the JSON, and a state, decision, animation label or recording line
/// of theirs is of their rules.
#[test]
fn a_mixed_team_names_its_robots_on_other_rules() {
    let dir = temp_dir("sim-mix");
    let state = dir.join("s.toml");
    let mix = ["--mix", "examples/random_rulebase.srm:3"];
    let o = srmc(
        &[
            &[
                "sim",
                "stdlib/apriori.srm",
                "--by-robot",
                "--state-at",
                "6:10",
            ][..],
            &[state.to_str().unwrap()],
            &mix,
        ]
        .concat(),
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let report = stdout(&o);
    assert!(
        report.contains("mixed in: robots 3, 6, 9 run examples/random_rulebase.srm"),
        "{report}"
    );
    let marked: Vec<&str> = (report.lines())
        .filter(|l| l.ends_with("  yes"))
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    assert_eq!(marked, ["3", "6", "9"], "{report}");
    let text = std::fs::read_to_string(&state).unwrap();
    assert!(
        text.contains("`srmc explain examples/random_rulebase.srm --state"),
        "{text}"
    );
    let json = srmc(
        &[&["sim", "stdlib/apriori.srm", "--format", "json"][..], &mix].concat(),
        None,
    );
    let v: serde_json::Value = serde_json::from_str(&stdout(&json)).unwrap();
    assert_eq!(v["mix"]["robots"], serde_json::json!([3, 6, 9]));
    // The outputs that name rules name each robot's own: a recording of
    // the mixed team replays under the mixed-in rules exactly for their
    // robots' decisions, and under the team's for the rest.
    let (csv, svg, run) = (dir.join("d.csv"), dir.join("a.svg"), dir.join("r.jsonl"));
    let outputs = [
        "--decisions",
        csv.to_str().unwrap(),
        "--animate",
        svg.to_str().unwrap(),
        "--record",
        run.to_str().unwrap(),
    ];
    let o = srmc(
        &[&["sim", "stdlib/apriori.srm"][..], &mix, &outputs].concat(),
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let csv = std::fs::read_to_string(&csv).unwrap();
    for row in csv
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(1) == Some("3"))
    {
        let rule = row.split(',').nth(6).unwrap();
        assert!(rule.is_empty() || rule.starts_with("Random"), "{row}");
    }
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(
        svg.contains("(mixed in)"),
        "the legend marks the mixed-in rules"
    );
    let same = |rules: &str| -> u64 {
        let o = srmc(
            &["replay", rules, run.to_str().unwrap(), "--format", "json"],
            None,
        );
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        v["same"].as_u64().unwrap()
    };
    assert_eq!(same("examples/random_rulebase.srm"), 3 * 1000);
    assert_eq!(same("stdlib/apriori.srm"), 7 * 1000);
    let old = dir.join("old.srm");
    std::fs::copy(root().join("stdlib/apriori.srm"), &old).unwrap();
    let mix_old = format!("{}:2", old.display());
    let svg = ["--svg", old.to_str().unwrap()];
    let o = srmc(
        &[&["sim", "stdlib/apriori.srm", "--mix", &mix_old][..], &svg].concat(),
        None,
    );
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("is an input of this run"),
        "{}",
        stderr(&o)
    );
    let apriori = std::fs::read(root().join("stdlib/apriori.srm")).unwrap();
    assert_eq!(std::fs::read(&old).unwrap(), apriori, "not written over");
    let all = srmc(
        &[
            "sim",
            "stdlib/apriori.srm",
            "--mix",
            "stdlib/apriori.srm:10",
        ],
        None,
    );
    assert_eq!(code(&all), 2);
    assert!(
        stderr(&all).contains("the team has 10 robots"),
        "{}",
        stderr(&all)
    );
}

#[test]
fn the_svg_draws_every_robot_and_target() {
    let dir = temp_dir("sim_svg");
    let svg = dir.join("episode.svg");
    let o = srmc(
        &[
            "sim",
            "stdlib/apriori.srm",
            "--setup",
            "6",
            "--scenario",
            "2",
            "--noise",
            "--svg",
            svg.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).starts_with("setup 6 scenario 2, seed 0, noise on: 5 robots, 4 targets"));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"));
    assert_eq!(text.matches("<polyline").count(), 5);
    assert_eq!(text.matches("<circle").count(), 2 * 5 + 4);
}

#[test]
fn a_generated_scenario_runs_on_any_layout_file() {
    let o = srmc(
        &[
            "sim",
            "stdlib/apriori.srm",
            "--layout",
            "examples/layouts/6rooms.toml",
            "--robots",
            "4",
            "--targets",
            "3",
            "--steps",
            "50",
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let report = stdout(&o);
    assert!(
        report.starts_with("6 rooms (generated), seed 0: 4 robots, 3 targets"),
        "{report}"
    );
    assert!(report.contains("of 50 steps"), "{report}");
}

#[test]
fn bad_layouts_setups_and_rules_are_refused() {
    let dir = temp_dir("sim_bad");
    let layout = dir.join("bad.toml");
    std::fs::write(
        &layout,
        "name = \"bad\"\ncell = 0.5\nplan = '''\n#####\n#S.?#\n#####\n'''\n",
    )
    .unwrap();
    let o = on_layout(&layout);
    assert_eq!(code(&o), 1);
    insta::assert_snapshot!(stderr(&o).replace(dir.to_str().unwrap(), "<dir>"));
    let o = srmc(&["sim", "stdlib/apriori.srm", "--setup", "9"], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("no setup `9`; choose one of 1, 2, 3, 3-15"),
        "{}",
        stderr(&o)
    );
    let o = srmc(
        &[
            "sim",
            "stdlib/apriori.srm",
            "--setup",
            "6",
            "--scenario",
            "6",
        ],
        None,
    );
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("setup 6 has scenarios 0 to 4, not 6"),
        "{}",
        stderr(&o)
    );
    let o = srmc(
        &["sim", "-"],
        Some("RULE R (strength = 0.5) THEN Action = Fly\n"),
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
}

/// The compiled file a robot runs simulates and assesses exactly as its
/// rules do; a damaged one is refused with its program-file code.
#[test]
fn a_compiled_program_runs_as_its_rules_do() {
    let dir = temp_dir("sim_srmb");
    let program = build(&dir, "apriori", include_str!("../../stdlib/apriori.srm"));
    let program = program.as_str();
    for args in [
        vec!["sim", "--setup", "2", "--scenario", "3", "--seed", "4"],
        vec!["assess", "--setup", "4a", "--seeds", "2"],
    ] {
        let run = |file: &str| {
            let mut a = args.clone();
            a.insert(1, file);
            let o = srmc(&a, None);
            assert_eq!(code(&o), 0, "{a:?}: {}", stderr(&o));
            stdout(&o)
        };
        let from_rules = run("stdlib/apriori.srm");
        assert!(from_rules.contains("reward"), "{from_rules}");
        assert_eq!(run(program), from_rules, "{args:?}");
    }
    let mut bytes = std::fs::read(program).unwrap();
    bytes.truncate(40);
    let cut = dir.join("cut.srmb");
    std::fs::write(&cut, bytes).unwrap();
    let o = srmc(&["sim", cut.to_str().unwrap()], None);
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).starts_with("[E704] Error: the program is truncated"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn the_drawing_may_not_overwrite_an_input() {
    let dir = temp_dir("sim_svg_over_input");
    let rules = dir.join("r.srm");
    let text = std::fs::read_to_string(root().join("stdlib/apriori.srm")).unwrap();
    std::fs::write(&rules, &text).unwrap();
    let path = rules.to_str().unwrap();
    let o = srmc(&["sim", path, "--svg", path], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("is an input of this run"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&rules).unwrap(), text);
    let nowhere = dir.join("no/such/folder/run.csv");
    let o = srmc(
        &["sim", path, "--decisions", nowhere.to_str().unwrap()],
        None,
    );
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains(": no folder `"), "{}", stderr(&o));
    assert_eq!(stdout(&o), "", "refused before the episode");
}

#[test]
fn rules_of_another_vocabulary_are_e805_on_it() {
    let arm = "PLATFORM Arm\nSENSOR Holding : bool\nACTION Grab\n\
               RULE G (strength = 0.5) IF Holding = false THEN Action = Grab\n";
    for command in ["sim", "assess"] {
        let o = srmc(&[command, "-"], Some(arm));
        assert_eq!(code(&o), 1, "{command}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.starts_with("[E805] Error: these rules are not for the simulated robots: ")
                && err.contains("the rules' vocabulary"),
            "{command}: {err}"
        );
    }
}

#[test]
fn the_decisions_file_has_a_row_per_robot_and_step_naming_the_rule_that_fired() {
    let dir = temp_dir("sim_decisions");
    let log = dir.join("d.csv");
    let args = [
        "sim",
        "stdlib/apriori.srm",
        "--setup",
        "6",
        "--decisions",
        log.to_str().unwrap(),
    ];
    let o = srmc(&args, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let steps = number(&stdout(&o), "time:") as usize;
    let text = std::fs::read_to_string(&log).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "step,robot,x,y,heading,active,rule,action,params,witness,witness_range,witness_bearing"
        )
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 5 * steps, "5 robots in setup 6");
    let apriori = std::fs::read_to_string(root().join("stdlib/apriori.srm")).unwrap();
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 12, "{row:?}");
        assert_eq!(row[0].parse::<usize>().unwrap(), k / 5, "steps in order");
        assert_eq!(row[1].parse::<usize>().unwrap(), k % 5, "robots in order");
        let active: usize = row[5].parse().unwrap();
        // A rule fires exactly when one is active, and it is a rule of the file.
        assert_eq!(active > 0, !row[6].is_empty(), "{row:?}");
        if !row[6].is_empty() {
            assert!(apriori.contains(&format!("RULE {} ", row[6])), "{row:?}");
        }
        if !row[9].is_empty() {
            let range: f64 = row[10].parse().unwrap();
            assert!((0.0..=4.0).contains(&range), "{row:?}");
        }
    }
    assert!(
        rows.iter().any(|r| !r[9].is_empty()),
        "some rule steers by a track"
    );
    // The same run writes the same bytes, and logging does not change it.
    assert_eq!(code(&srmc(&args, None)), 0);
    assert_eq!(std::fs::read_to_string(&log).unwrap(), text);
    let unlogged = srmc(&args[..4], None);
    assert_eq!(stdout(&unlogged), stdout(&o));
}

#[test]
fn a_layout_that_is_not_utf8_is_e803_at_the_bad_byte() {
    let dir = temp_dir("sim_layout_not_utf8");
    let layout = dir.join("l.toml");
    std::fs::write(&layout, b"name = \"caf\xe9\"\n").unwrap();
    let o = on_layout(&layout);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.starts_with("[E803] Error: the file is not UTF-8 (byte 0xe9 at offset 11)")
            && err.contains("l.toml:1:12"),
        "{err}"
    );
}

/// `srmc sim` of the a priori rules on the layout file `layout`.
fn on_layout(layout: &std::path::Path) -> std::process::Output {
    srmc(
        &[
            "sim",
            "stdlib/apriori.srm",
            "--layout",
            layout.to_str().unwrap(),
        ],
        None,
    )
}

#[test]
fn a_state_taken_from_an_episode_is_explained_as_the_robot_decided() {
    let dir = temp_dir("sim_state_at");
    let log = dir.join("d.csv");
    let run = |extra: &[&str]| {
        let args = ["sim", "stdlib/apriori.srm", "--setup", "6", "--decisions"];
        srmc(&[&args[..], &[log.to_str().unwrap()], extra].concat(), None)
    };
    let o = run(&[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let steps = number(&stdout(&o), "time:") as usize;
    let text = std::fs::read_to_string(&log).unwrap();
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    // The first decision, one that steers by a track, the most crowded one,
    // and the last.
    let picked = [
        &rows[0],
        rows.iter().find(|r| !r[9].is_empty()).unwrap(),
        rows.iter()
            .max_by_key(|r| r[5].parse::<usize>().unwrap())
            .unwrap(),
        rows.last().unwrap(),
    ];
    let mut extra = Vec::new();
    for (k, row) in picked.iter().enumerate() {
        extra.push("--state-at".to_string());
        extra.push(format!("{}:{}", row[1], row[0]));
        extra.push(dir.join(format!("s{k}.toml")).to_str().unwrap().to_string());
    }
    let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
    let o = run(&extra);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&log).unwrap(),
        text,
        "the same episode"
    );
    for (k, row) in picked.iter().enumerate() {
        let state = dir.join(format!("s{k}.toml"));
        let e = srmc(
            &[
                "explain",
                "stdlib/apriori.srm",
                "--state",
                state.to_str().unwrap(),
            ],
            None,
        );
        assert_eq!(code(&e), 0, "{}", stderr(&e));
        let report = stdout(&e);
        assert!(
            report.contains(&format!("(the active set A(s)): {} of 8", row[5])),
            "{row:?}\n{report}"
        );
        if !row[6].is_empty() {
            assert!(
                report.contains(&format!("fires: {} (", row[6])),
                "{row:?}\n{report}"
            );
        }
        if !row[9].is_empty() {
            assert!(
                report.contains(&format!("  witness: track {} (", row[9])),
                "{row:?}\n{report}"
            );
        }
    }

    // Moments outside the episode, malformed ones, and clashing files.
    let s = dir.join("s.toml");
    let s = s.to_str().unwrap();
    let beyond_robot = ["--state-at", "5:0", s];
    let beyond_step = format!("0:{}", 1000.max(steps));
    for (bad, says) in [
        (&beyond_robot[..], "robots 0 to 4"),
        (&["--state-at", &beyond_step, s][..], "steps 0 to"),
        (&["--state-at", "0-3", s][..], "not ROBOT:STEP"),
        (
            &["--state-at", "0:3", log.to_str().unwrap()][..],
            "name the same file",
        ),
    ] {
        let o = run(bad);
        assert_eq!(code(&o), 2, "{bad:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{bad:?}: {}", stderr(&o));
    }
}

#[test]
fn a_state_after_the_episode_ended_is_refused_and_the_rest_written() {
    let dir = temp_dir("sim_state_after_end");
    let (early, late) = (dir.join("early.toml"), dir.join("late.toml"));
    // Scenario 4 of setup 1 is cleared in 569 of its 1000 steps.
    let o = srmc(
        &[
            "sim",
            "stdlib/apriori.srm",
            "--setup",
            "1",
            "--scenario",
            "4",
            "--state-at",
            "1:568",
            early.to_str().unwrap(),
            "--state-at",
            "1:569",
            late.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(number(&stdout(&o), "time:"), 569.0, "{}", stdout(&o));
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o)
            .contains("robot 1 decided nothing at step 569: the episode ended after 569 steps"),
        "{}",
        stderr(&o)
    );
    let state = std::fs::read_to_string(&early).unwrap();
    assert!(
        state.starts_with("# Robot 1's percept at step 568 of setup 1 scenario 4, seed 0"),
        "{state}"
    );
    assert!(!late.exists());
}

#[test]
fn the_animation_moves_every_robot_and_names_the_rules_that_fired() {
    let dir = temp_dir("sim_animate");
    let (svg, log) = (dir.join("a.svg"), dir.join("d.csv"));
    let o = srmc(
        &[
            "sim",
            "stdlib/apriori.srm",
            "--setup",
            "6",
            "--animate",
            svg.to_str().unwrap(),
            "--speed",
            "20",
            "--decisions",
            log.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.ends_with("</svg>\n"));
    // 5 robots, 1000 steps of 0.1 s at 20x: 5 s.
    assert_eq!(text.matches(r#"type="translate""#).count(), 5);
    let durations: Vec<&str> = text.split("dur=\"").skip(1).collect();
    assert!(durations.len() > 10);
    assert!(durations.iter().all(|d| d.starts_with("5.000s\"")));
    // Every rule the decisions name is in the legend.
    let decisions = std::fs::read_to_string(&log).unwrap();
    let fired: std::collections::BTreeSet<&str> = decisions
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').nth(6))
        .filter(|r| !r.is_empty())
        .collect();
    assert!(!fired.is_empty());
    for rule in fired {
        assert!(
            text.contains(&format!(r#"font-size="12">{rule}</text>"#)),
            "{rule} missing from the legend"
        );
    }
    for bad in [&["--speed", "0"][..], &["--speed", "nan"]] {
        let args = [
            &["sim", "stdlib/apriori.srm", "--animate", "x.svg"][..],
            bad,
        ]
        .concat();
        let o = srmc(&args, None);
        assert_eq!(code(&o), 2, "{bad:?}");
        assert!(stderr(&o).contains("from 0.01 to 1000"), "{}", stderr(&o));
    }
    let o = srmc(&["sim", "stdlib/apriori.srm", "--speed", "5"], None);
    assert_eq!(code(&o), 2, "--speed needs --animate");
}

#[test]
fn the_animation_in_docs_is_what_srmc_sim_makes() {
    let dir = temp_dir("sim_docs_animation");
    let made = dir.join("episode.svg");
    let o = srmc(
        &[
            "sim",
            "stdlib/apriori.srm",
            "--setup",
            "1",
            "--scenario",
            "1",
            "--animate",
            made.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let committed =
        std::fs::read_to_string(root().join("docs/figures/episode_apriori_setup1.svg")).unwrap();
    assert!(
        std::fs::read_to_string(&made).unwrap() == committed,
        "docs/figures/episode_apriori_setup1.svg is stale: run the command in README.md again"
    );
}
