//! `srmc assess`: counts beyond their bounds and unknown setups are refused
//! as usage errors, before any work; several rulebases are compared on the
//! same episodes.

use crate::util::{code, root, srmc, stderr, stdout, temp_dir};

#[test]
fn assess_refuses_seed_counts_beyond_its_bound() {
    // Beyond u32, beyond usize's capacity, zero: clap's usage error, no
    // panic or abort.
    for seeds in ["18446744073709551615", "4294967296", "10001", "0"] {
        let o = srmc(&["assess", "stdlib/apriori.srm", "--seeds", seeds], None);
        let err = stderr(&o);
        assert_eq!(code(&o), 2, "--seeds {seeds}: {err}");
        assert!(
            err.contains("--seeds") && err.contains("1..=10000"),
            "--seeds {seeds}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn assess_lists_the_setups_in_order() {
    let o = srmc(&["assess", "stdlib/apriori.srm", "--setup", "7"], None);
    assert_eq!(code(&o), 2);
    assert_eq!(
        stderr(&o),
        "error: no setup `7`; choose one of \
         1, 2, 3, 3-15, 3-20, 3-25, 3-30, 3-35, 4a, 4b, 4c, 5a, 5b, 5c, 6, \
         or a setup file (a name ending in .toml)\n"
    );
}

#[test]
fn several_rulebases_are_compared_on_the_same_episodes() {
    let dir = temp_dir("assess-compare");
    let wander = dir.join("wander.srm");
    std::fs::write(
        &wander,
        "RULE Go (strength = 0.5) THEN Action = MoveStraight (Speed = 0.5)\n",
    )
    .unwrap();
    let setup = ["--setup", "6", "--seeds", "1"];
    let alone = |file: &str| {
        let o = srmc(&[&["assess", file][..], &setup].concat(), None);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        let last = stdout(&o).lines().last().unwrap().to_string();
        // "setup 6: reward 0.138 ± 0.084 (n = 5) over ...": the summary.
        let at = last.find("reward ").unwrap() + "reward ".len();
        last[at..last.find(" over").unwrap()].to_string()
    };
    let w = wander.to_str().unwrap();
    let o = srmc(
        &[&["assess", "stdlib/apriori.srm", w][..], &setup].concat(),
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[0].starts_with("rules ") && lines[0].contains("scenario 4"),
        "{out}"
    );
    // Each rulebase scores as it does alone.
    assert!(
        lines[1].starts_with("stdlib/apriori.srm")
            && lines[1].contains(&alone("stdlib/apriori.srm")),
        "{out}"
    );
    assert!(
        lines[2].starts_with(w) && lines[2].contains(&alone(w)),
        "{out}"
    );
    assert!(
        lines[3].starts_with(&format!("{w} - stdlib/apriori.srm: "))
            && lines[3].contains("paired t test on the 5 scenario means: t(4) = "),
        "{out}"
    );
    assert_eq!(
        lines[4],
        "setup 6, every rulebase on the same episodes, over 5 scenarios x 1 seed"
    );

    // `--plot`: a circle per scenario mean of each, a mean per rulebase.
    let plot = dir.join("plot.svg");
    let with_plot = [
        "assess",
        "stdlib/apriori.srm",
        w,
        "--plot",
        plot.to_str().unwrap(),
    ];
    let o = srmc(&[&with_plot[..], &setup].concat(), None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(stdout(&o), out, "the report is the same");
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert_eq!(svg.matches("r=\"3\"").count(), 2 * 5 + 1, "{svg}");
    assert_eq!(svg.matches("r=\"5\"").count(), 2, "{svg}");
    assert!(
        svg.contains("scenario means") && svg.contains("setup 6"),
        "{svg}"
    );
    let o = srmc(
        &[
            "assess",
            w,
            "--setup",
            "6",
            "--seeds",
            "1",
            "--plot",
            "/no/such/dir/p.svg",
        ],
        None,
    );
    assert_eq!(code(&o), 2, "{}", stderr(&o));

    // A bad file among them is reported, and nothing is run.
    let o = srmc(&["assess", "stdlib/apriori.srm", "no/such.srm"], None);
    assert_eq!(code(&o), 2);
    assert_eq!(stdout(&o), "");
    let o = srmc(&["assess", "-", "-"], Some(""));
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("only once"), "{}", stderr(&o));
}

/// `--format json` holds what the text says, and every episode's reward:
/// the means, the test against the first, usage and the ablation table.
#[test]
fn the_json_report_holds_every_reward_and_the_texts_figures() {
    let setup = ["--setup", "6", "--seeds", "2"];
    let files = ["stdlib/apriori.srm", "examples/avoid.srm"];
    let run = |extra: &[&str]| {
        let o = srmc(&[&["assess"][..], &files, &setup, extra].concat(), None);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        stdout(&o)
    };
    let text = run(&[]);
    let json: serde_json::Value =
        serde_json::from_str(&run(&["--format", "json", "--usage"])).unwrap();
    assert_eq!(json["setup"], "6");
    assert_eq!(json["noise"], serde_json::Value::Null);
    assert_eq!(
        (
            json["scenarios"].as_u64(),
            json["seeds"].as_array().unwrap().len()
        ),
        (Some(5), 2)
    );
    let bases = json["rulebases"].as_array().unwrap();
    assert_eq!(bases.len(), 2);
    for (base, file) in bases.iter().zip(files) {
        assert_eq!(base["file"], file);
        let rewards = base["rewards"].as_array().unwrap();
        assert_eq!(rewards.len(), 5);
        let all: Vec<f64> = rewards
            .iter()
            .flat_map(|s| s.as_array().unwrap().iter().map(|r| r.as_f64().unwrap()))
            .collect();
        assert_eq!(all.len(), 10);
        let mean = all.iter().sum::<f64>() / 10.0;
        assert!((base["mean"].as_f64().unwrap() - mean).abs() < 1e-12);
        // The text's row of this file shows the same mean.
        let row = text.lines().find(|l| l.starts_with(file)).unwrap();
        assert!(row.contains(&format!("{mean:.3} ± ")), "{row}\n{base}");
        let usage = base["usage"].as_array().unwrap();
        assert_eq!(usage.len(), base["rules"].as_u64().unwrap() as usize);
        assert!(
            usage
                .iter()
                .all(|u| u["fired"].as_u64() <= u["matched"].as_u64())
        );
    }
    assert!(bases[0].get("against_first").is_none());
    let p = bases[1]["against_first"]["p"].as_f64().unwrap();
    assert!(text.contains(&format!("p = {p:.3}")), "{text}");

    // The ablation: the text table's rows, in its order.
    let ablate = |extra: &[&str]| {
        let args = [&["assess", files[0], "--ablate"][..], &setup, extra].concat();
        let o = srmc(&args, None);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        stdout(&o)
    };
    let text = ablate(&[]);
    let json: serde_json::Value = serde_json::from_str(&ablate(&["--format", "json"])).unwrap();
    let rows = json["ablation"].as_array().unwrap();
    let table: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("rules of "))
        .skip(2)
        .take_while(|l| !l.starts_with('('))
        .collect();
    assert_eq!(rows.len(), table.len(), "{text}");
    for (row, line) in rows.iter().zip(&table) {
        let cells: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(row["rule"], cells[0], "{line}");
        assert_eq!(
            format!("{:.3}", row["reward"].as_f64().unwrap()),
            cells[1],
            "{line}"
        );
        match row["p"].as_f64() {
            Some(p) => assert_eq!(format!("{p:.3}"), cells[3], "{line}"),
            None => assert!(["same", "-"].contains(&cells[3]), "{line}"),
        }
        assert_eq!(row["same"].as_bool().unwrap(), cells[3] == "same", "{line}");
    }
}

/// What leaving shadowed rules out of a learned rulebase relies on: a rule
/// that `srmc check` says can never fire (W404) changes no reward.
#[test]
fn a_rule_that_can_never_fire_changes_no_reward() {
    let dir = temp_dir("assess-shadowed");
    let apriori = std::fs::read_to_string(root().join("stdlib/apriori.srm")).unwrap();
    let shadowed = format!(
        "{apriori}\nRULE Never (strength = 0.05)\nIF    Stall = true\nTHEN  Action = ConsumeTarget\n"
    );
    let with = dir.join("with.srm");
    std::fs::write(&with, shadowed).unwrap();
    let o = srmc(&["check", with.to_str().unwrap()], None);
    assert!(
        stderr(&o).contains("[W404] Warning: rule `Never` can never fire"),
        "{}",
        stderr(&o)
    );
    let args = [
        "assess",
        "stdlib/apriori.srm",
        with.to_str().unwrap(),
        "--setup",
        "6",
        "--seeds",
        "2",
    ];
    let o = srmc(&args, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    let rows: Vec<&str> = out.lines().skip(1).take(2).collect();
    assert_eq!(
        rows[0].trim_start_matches("stdlib/apriori.srm").trim(),
        rows[1].trim_start_matches(with.to_str().unwrap()).trim(),
        "{out}"
    );
    assert!(out.contains(": +0.000 ("), "{out}");
}

#[test]
fn usage_counts_each_rules_firings_and_matches() {
    let dir = temp_dir("assess-usage");
    // `Twin` matches exactly when `Wander` does but is weaker: it never
    // fires; `Never` tests a reading no robot has with no track.
    let rules = dir.join("rules.srm");
    std::fs::write(
        &rules,
        "RULE Wander (strength = 0.5)\nTHEN Action = MoveStraight (Speed = 0.7)\n\n\
         RULE Twin (strength = 0.4)\nTHEN Action = TurnLeft (Speed = 0.2, Turn_rate = 30)\n\n\
         RULE Never (strength = 0.9)\nIF No_of_tracks = 0 AND EXIST ( Range < 4 )\n\
         THEN Action = ConsumeTarget\n",
    )
    .unwrap();
    let file = rules.to_str().unwrap();
    let run = |threads: &str| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_srmc"))
            .args(["assess", file, "--usage", "--seeds", "1"])
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        stdout(&o)
    };
    let out = run("2");
    assert_eq!(out, run("1"), "the same whatever the thread count");
    let table: Vec<&str> = out
        .lines()
        .skip_while(|l| !l.starts_with("rules of"))
        .collect();
    assert_eq!(
        table[1].split_whitespace().collect::<Vec<_>>(),
        ["strength", "fired", "share", "matched", "rule"]
    );
    let row = |name: &str| -> Vec<String> {
        let line = table
            .iter()
            .find(|l| l.split_whitespace().nth(4) == Some(name))
            .unwrap();
        line.split_whitespace().map(str::to_string).collect()
    };
    let wander = row("Wander");
    assert_eq!(wander[2], "100.0%", "{out}");
    assert_eq!(
        wander[1], wander[3],
        "Wander fires whenever it matches: {out}"
    );
    let twin = row("Twin");
    assert_eq!(
        (twin[1].as_str(), twin[3].as_str()),
        ("0", wander[3].as_str()),
        "{out}"
    );
    assert!(
        table
            .iter()
            .any(|l| l.contains("Twin  (never fired: a stronger rule always won)"))
    );
    assert_eq!(&row("Never")[1..4], ["0", "0.0%", "0"]);
    assert!(table.iter().any(|l| l.contains("Never  (never matched)")));
    assert_eq!(
        *table.last().unwrap(),
        "2 of 3 rules never fired, 1 never matched"
    );
}

#[test]
fn ablation_scores_the_rules_without_each_on_the_same_episodes() {
    let dir = temp_dir("assess-ablate");
    let apriori = std::fs::read_to_string(root().join("stdlib/apriori.srm")).unwrap();
    let dead = "\nRULE Dead (strength = 0.9)\nIF    Stall = true AND No_of_tracks > 24\nTHEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)\n";
    let rules = dir.join("rules.srm");
    std::fs::write(&rules, format!("{apriori}{dead}")).unwrap();
    let rules = rules.to_str().unwrap();
    let setup = ["--setup", "6", "--seeds", "2"];
    let o = srmc(&[&["assess", rules, "--ablate"][..], &setup].concat(), None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    let table: Vec<&str> = out
        .lines()
        .skip_while(|l| !l.starts_with("rules of "))
        .skip(2)
        .take_while(|l| !l.starts_with('('))
        .collect();
    assert_eq!(table.len(), 9, "a row per rule:\n{out}");
    // Most costly absence first.
    let change = |row: &str| {
        row.split_whitespace()
            .nth(2)
            .unwrap()
            .parse::<f64>()
            .unwrap()
    };
    assert!(
        table.windows(2).all(|w| change(w[0]) <= change(w[1])),
        "{out}"
    );
    // A rule that never matches changes no episode.
    let dead_row = table.iter().find(|r| r.starts_with("Dead ")).unwrap();
    assert!(
        dead_row.contains(" +0.000 ") && dead_row.contains(" same "),
        "{dead_row}"
    );
    // Leaving Wander out scores as the file without it does.
    let wanderless = dir.join("wanderless.srm");
    let cut = apriori.find("RULE Wander").unwrap();
    std::fs::write(&wanderless, format!("{}{dead}", &apriori[..cut])).unwrap();
    let alone = srmc(
        &[&["assess", wanderless.to_str().unwrap()][..], &setup].concat(),
        None,
    );
    let reward = |text: &str| {
        let last = text
            .lines()
            .find(|l| l.starts_with("setup 6: reward "))
            .unwrap()
            .to_string();
        last["setup 6: reward ".len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .to_string()
    };
    let wander_row = table.iter().find(|r| r.starts_with("Wander ")).unwrap();
    assert_eq!(
        wander_row.split_whitespace().nth(1).unwrap(),
        reward(&stdout(&alone)),
        "{out}"
    );
    // A compiled program is ablated as the rules it reads back as.
    let program = crate::util::build(&dir, "built", &format!("{apriori}{dead}"));
    let o = srmc(
        &[&["assess", &program, "--ablate"][..], &setup].concat(),
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let rows = |text: &str| -> Vec<String> {
        let from = text.find("rules of ").unwrap();
        text[from..].lines().skip(1).map(String::from).collect()
    };
    assert_eq!(rows(&stdout(&o)), rows(&out));
    // One rule file.
    let o = srmc(&["assess", rules, rules, "--ablate"], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("--ablate takes one rule file"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn noise_scaled_by_0_is_no_noise_and_by_1_is_the_noise_model() {
    let run = |flags: &[&str]| {
        let o = srmc(
            &[
                &[
                    "assess",
                    "stdlib/apriori.srm",
                    "--setup",
                    "6",
                    "--seeds",
                    "2",
                ][..],
                flags,
            ]
            .concat(),
            None,
        );
        assert_eq!(code(&o), 0, "{flags:?}: {}", stderr(&o));
        stdout(&o)
    };
    let scenarios = |text: &str| -> Vec<String> {
        text.lines()
            .filter(|l| l.starts_with("scenario "))
            .map(String::from)
            .collect()
    };
    let (quiet, noisy) = (run(&[]), run(&["--noise"]));
    assert_ne!(
        scenarios(&quiet),
        scenarios(&noisy),
        "the noise changes episodes"
    );
    let zero = run(&["--noise-scale", "0"]);
    assert_eq!(scenarios(&zero), scenarios(&quiet));
    assert!(zero.contains("setup 6 with noise x0: reward "), "{zero}");
    assert_eq!(scenarios(&run(&["--noise-scale", "1"])), scenarios(&noisy));
    for bad in ["-1", "11", "x"] {
        let o = srmc(
            &["assess", "stdlib/apriori.srm", "--noise-scale", bad],
            None,
        );
        assert_eq!(code(&o), 2, "{bad}");
        assert!(stderr(&o).contains("from 0 to 10"), "{}", stderr(&o));
    }
}

/// `--mix FILE:COUNT`: robots on the same rules change nothing; on other
/// rules, the team's reward; the mix is named in the report and the JSON;
/// a mix leaving no robot, or not FILE:COUNT, is refused before any work.
#[test]
fn a_mixed_team_is_assessed_beside_its_other_robots() {
    let json = |args: &[&str]| -> serde_json::Value {
        let o = srmc(
            &[&["assess", "--seeds", "1", "--format", "json"], args].concat(),
            None,
        );
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        serde_json::from_str(&stdout(&o)).unwrap()
    };
    let mean = |v: &serde_json::Value| v["rulebases"][0]["mean"].as_f64().unwrap();
    let alone = json(&["stdlib/apriori.srm"]);
    assert!(alone["mix"].is_null());
    let same = json(&["stdlib/apriori.srm", "--mix", "stdlib/apriori.srm:4"]);
    assert_eq!(
        same["rulebases"][0]["rewards"],
        alone["rulebases"][0]["rewards"]
    );
    assert_eq!(same["mix"]["robots"], 4);
    let other = json(&[
        "stdlib/apriori.srm",
        "--mix",
        "examples/random_rulebase.srm:5",
    ]);
    assert_eq!(other["mix"]["file"], "examples/random_rulebase.srm");
    assert!(
        mean(&other) < mean(&alone),
        "{} against {}",
        mean(&other),
        mean(&alone)
    );

    let text = srmc(
        &[
            "assess",
            "stdlib/apriori.srm",
            "--seeds",
            "1",
            "--mix",
            "stdlib/apriori.srm:4",
        ],
        None,
    );
    assert!(
        stdout(&text).contains("setup 1, 4 robots of each team running stdlib/apriori.srm: reward"),
        "{}",
        stdout(&text)
    );
    for (mix, says) in [
        (
            "stdlib/apriori.srm:10",
            "has 10 robots: 10 running other rules leave none",
        ),
        ("stdlib/apriori.srm", "as FILE:COUNT"),
        ("missing.srm:2", "cannot read `missing.srm`"),
    ] {
        let o = srmc(&["assess", "stdlib/apriori.srm", "--mix", mix], None);
        assert_eq!(code(&o), 2, "{mix}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{mix}: {}", stderr(&o));
    }
}

/// Learning small enough for a debug build: one generation of two rulebases.
const ONE_GENERATION: &str = "seed = 5\nscenarios = [0]\n[ga]\npopulation = 2\ngenerations = 1\n\
                              create_per_generation = 1\n[rl]\nmax_episodes = 0\n";

/// `srmc evolve CONFIG --runs RUNS --out DIR/NAME` of `config` written to
/// DIR/NAME.toml; the folder's path.
fn runs(dir: &std::path::Path, name: &str, config: &str, runs: &str) -> String {
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, config).unwrap();
    let out = dir.join(name).to_str().unwrap().to_string();
    let args = [
        "evolve",
        file.to_str().unwrap(),
        "--runs",
        runs,
        "--out",
        &out,
        "-q",
    ];
    let o = srmc(&args, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    out
}

/// The JSON report of `srmc assess ARGS --seeds 1 --format json`.
fn assessed(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["assess"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--seeds", "1", "--format", "json"]);
    let o = srmc(&all, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

/// Folders of `srmc evolve --runs` compare learning configurations: each
/// run's result scored as `srmc assess` scores its file, each folder over its
/// runs, and against the first paired by the seeds both ran.
#[test]
fn folders_of_runs_are_compared_run_by_run() {
    let dir = temp_dir("assess-runs");
    let a = runs(&dir, "a", ONE_GENERATION, "2");
    let b = runs(
        &dir,
        "b",
        &format!("{ONE_GENERATION}[operators]\nadd_exist = 0\n"),
        "3",
    );
    let report = assessed(&[&a, &b]);
    let folders = report["folders"].as_array().unwrap();
    let seeds = |f: &serde_json::Value| -> Vec<u64> {
        let runs = f["runs"].as_array().unwrap();
        runs.iter().map(|r| r["seed"].as_u64().unwrap()).collect()
    };
    assert_eq!(
        (seeds(&folders[0]), seeds(&folders[1])),
        (vec![5, 6], vec![5, 6, 7])
    );
    for (folder, seed) in [(&a, 6), (&b, 7)] {
        let file = format!("{folder}/seed-{seed}/best.srm");
        let alone = assessed(&[&file])["rulebases"][0]["mean"].as_f64().unwrap();
        let f = folders
            .iter()
            .find(|f| f["folder"] == folder.as_str())
            .unwrap();
        let run = f["runs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["seed"] == seed)
            .unwrap();
        assert_eq!(run["mean"].as_f64().unwrap(), alone, "{file}");
    }
    let means: Vec<f64> = (folders[1]["runs"].as_array().unwrap().iter())
        .map(|r| r["mean"].as_f64().unwrap())
        .collect();
    let mean = folders[1]["mean"].as_f64().unwrap();
    assert!(
        (mean - means.iter().sum::<f64>() / 3.0).abs() < 1e-12,
        "{mean} {means:?}"
    );
    let against = &folders[1]["against_first"];
    assert_eq!(against["test"], "paired", "{against}");
    assert_eq!(against["common_seeds"], serde_json::json!([5, 6]));
    assert_eq!(against["df"].as_f64(), Some(1.0), "{against}");

    // The text, with `--plot` (a circle per run, a mean per folder) and
    // `--curves` (each folder's learning curve, from its runs' checkpoints).
    let (plot, curves) = (dir.join("runs.svg"), dir.join("curves.svg"));
    let args = [
        "assess",
        &a,
        &b,
        "--seeds",
        "1",
        "--plot",
        plot.to_str().unwrap(),
        "--curves",
        curves.to_str().unwrap(),
    ];
    let o = srmc(&args, None);
    let text = stdout(&o);
    assert!(
        text.lines()
            .any(|l| l.starts_with('7') && l.contains(" - ")),
        "{text}"
    );
    assert!(
        text.contains(&format!("{b} - {a}: ")) && text.contains("paired by seed over 2 runs"),
        "{text}"
    );
    let svg = std::fs::read_to_string(&plot).unwrap();
    // A circle per run (2 + 3) and the legend's; a mean per folder.
    assert_eq!(svg.matches("r=\"3\"").count(), 5 + 1, "{svg}");
    assert_eq!(svg.matches("r=\"5\"").count(), 2, "{svg}");
    assert!(svg.contains("runs (a run&apos;s mean reward)"), "{svg}");
    let svg = std::fs::read_to_string(&curves).unwrap();
    for label in [
        format!("{a}: best, mean of 2"),
        format!("{b}: best, mean of 3"),
    ] {
        assert!(svg.contains(&label), "{label}\n{svg}");
    }
    let o = srmc(&["assess", "stdlib/apriori.srm", "--curves", "c.svg"], None);
    assert_eq!(code(&o), 2, "rule files have no learning curves");
    let checkpoint = std::path::Path::new(&b).join("seed-7/checkpoint.srmck");
    let mut bytes = std::fs::read(&checkpoint).unwrap();
    *bytes.last_mut().unwrap() ^= 1;
    std::fs::write(&checkpoint, bytes).unwrap();
    let o = srmc(&args, None);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).starts_with("[E707] Error: "), "{}", stderr(&o));

    // Folders and files do not mix; a folder is no rule file to ablate.
    for extra in [vec!["stdlib/apriori.srm"], vec!["--ablate"]] {
        let mut args = vec!["assess", a.as_str()];
        args.extend(extra);
        assert_eq!(code(&srmc(&args, None)), 2);
    }
    // A folder without runs, and a damaged table, are errors that say so.
    let o = srmc(&["assess", dir.to_str().unwrap()], None);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("is not a finished `srmc evolve --runs` folder"),
        "{}",
        stderr(&o)
    );
    let table = std::path::Path::new(&a).join("runs.csv");
    let csv = std::fs::read_to_string(&table).unwrap();
    std::fs::write(&table, csv.replacen("\n2,6,", "\n2,six,", 1)).unwrap();
    let o = srmc(&["assess", &a], None);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).starts_with("[E714] Error: "), "{}", stderr(&o));
    assert!(stderr(&o).contains("`six` is none"), "{}", stderr(&o));
}
