//! `srmc prune`: a rule that never matches goes, the result checks and
//! scores as reported; an interrupted pruning resumes to the same bytes
//! whatever the threads; journals of other inputs, damaged or not following
//! the pruning are coded diagnostics; nothing is written over unasked.

use std::path::Path;

use crate::util::{code, root, srmc, stderr, stdout, temp_dir};

/// The a priori rules and one that never matches on setup 6.
fn rules_with_a_dead_one(dir: &Path) -> String {
    let apriori = std::fs::read_to_string(root().join("stdlib/apriori.srm")).unwrap();
    let dead = "\nRULE Dead (strength = 0.9)\nIF    Stall = true AND No_of_tracks > 24\nTHEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)\n";
    let path = dir.join("rules.srm");
    std::fs::write(&path, format!("{apriori}{dead}")).unwrap();
    path.to_str().unwrap().to_string()
}

/// One rule with one test, in `dir/go.srm`: quick to prune.
fn go_rules(dir: &Path) -> String {
    let path = dir.join("go.srm");
    std::fs::write(
        &path,
        "RULE Go (strength = 0.5)\nIF    Stall = false\nTHEN  Action = MoveStraight (Speed = 0.5)\n",
    )
    .unwrap();
    path.to_str().unwrap().to_string()
}

const SETUP: [&str; 6] = ["--setup", "6", "--seeds", "1", "--passes", "1"];

fn prune(rules: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    let out = out.to_str().unwrap();
    srmc(
        &[&["prune", rules, "-o", out, "-q"][..], &SETUP, extra].concat(),
        None,
    )
}

/// The number after `label` in `text`.
fn figure_after(text: &str, label: &str) -> f64 {
    let at = text
        .find(label)
        .unwrap_or_else(|| panic!("no {label} in {text}"))
        + label.len();
    let digits: String = text[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    digits.trim_end_matches('.').parse().unwrap()
}

#[test]
fn prune_keeps_what_matters_and_resumes_exactly() {
    let dir = temp_dir("prune-resume");
    let rules = rules_with_a_dead_one(&dir);
    let out = dir.join("pruned.srm");
    let o = prune(&rules, &out, &["--threads", "2"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let printed = stdout(&o);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), printed);
    let journal = std::fs::read_to_string(dir.join("pruned.prune.csv")).unwrap();

    // The dead rule fires least, is tried first, and goes: it never
    // matched, so nothing changes without it.
    let lines: Vec<&str> = journal.lines().collect();
    assert_eq!(lines[1], "pass,score,agreement,kept,rules,tests,removal");
    assert!(lines[2].ends_with(",true,8,15,\"rule Dead\""), "{journal}");
    assert_eq!(lines.last(), Some(&"# done"));
    // A removal that did not score enough is below the need, not a mean.
    assert!(journal.contains(",<0."), "{journal}");
    assert!(!printed.contains("RULE Dead"), "{printed}");
    assert!(printed.contains("// Rules removed: Dead"), "{printed}");

    // The result checks, keeps within the tolerance, and scores as said.
    let check = srmc(&["check", out.to_str().unwrap()], None);
    assert_eq!(code(&check), 0, "{}", stderr(&check));
    let label = "Mean reward in those 5 episodes: ";
    let before = figure_after(&printed, label);
    let after = figure_after(&printed, &format!("{label}{before:.4} -> "));
    assert!(after >= before - 0.01, "{printed}");
    // Its strengths may be rounded, and it scores as the last removal kept.
    let last_kept: f64 = lines
        .iter()
        .rfind(|l| l.contains(",true,"))
        .map_or(before, |l| l.split(',').nth(1).unwrap().parse().unwrap());
    assert_eq!(
        format!("{after:.4}"),
        format!("{last_kept:.4}"),
        "{printed}"
    );
    let assess = srmc(
        &[
            "assess",
            out.to_str().unwrap(),
            "--setup",
            "6",
            "--seeds",
            "1",
        ],
        None,
    );
    assert!(
        stdout(&assess).contains(&format!("reward {after:.3} ± ")),
        "{}",
        stdout(&assess)
    );

    // Run again: the finished pruning is reprinted.
    let again = prune(&rules, &out, &[]);
    assert_eq!((code(&again), stdout(&again)), (0, printed.clone()));

    // Cut short after three removals, as by an interruption: refused
    // without --resume, and resumed on one thread to the same bytes.
    let cut: String = lines[..5].iter().map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join("pruned.prune.csv"), &cut).unwrap();
    let refused = prune(&rules, &out, &[]);
    assert_eq!(code(&refused), 1);
    assert!(
        stderr(&refused).contains("unfinished pruning") && stderr(&refused).contains("--resume"),
        "{}",
        stderr(&refused)
    );
    let resumed = prune(&rules, &out, &["--resume", "--threads", "1"]);
    assert_eq!(code(&resumed), 0, "{}", stderr(&resumed));
    assert_eq!(stdout(&resumed), printed);
    assert_eq!(
        std::fs::read_to_string(dir.join("pruned.prune.csv")).unwrap(),
        journal
    );
}

#[test]
fn an_agreement_bound_keeps_the_decisions_and_resumes_exactly() {
    let dir = temp_dir("prune-agreement");
    let rules = rules_with_a_dead_one(&dir);
    let out = dir.join("pruned.srm");
    let o = prune(&rules, &out, &["--agreement", "1"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let printed = stdout(&o);
    assert!(
        printed.contains(", tolerance 0.01, agreement at least 1.\n"),
        "{printed}"
    );
    // No decision changed where the original drove: the dead rule goes.
    assert!(
        printed.contains("; the pruned rules decide as the original in 100.00% of the robot-steps it drives.\n// In 5 episodes"),
        "{printed}"
    );
    assert!(printed.contains("// Rules removed: Dead"), "{printed}");
    let journal = std::fs::read_to_string(dir.join("pruned.prune.csv")).unwrap();
    let rows: Vec<Vec<&str>> = journal
        .lines()
        .skip(2)
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.splitn(7, ',').collect())
        .collect();
    // Every removal that scored enough was measured; only those that
    // changed no decision were kept.
    assert!(rows.len() > 3, "{journal}");
    for r in &rows {
        let kept = r[3] == "true";
        if kept {
            assert_eq!(r[2], "1", "{journal}");
        } else if !r[2].is_empty() {
            // Below the bound asked for, so written as below it.
            assert_eq!(r[2], "<1", "{journal}");
        }
    }
    assert!(
        rows.iter().any(|r| r[3] == "false" && !r[2].is_empty()),
        "some removal scored enough but changed decisions: {journal}"
    );

    // Without the bound the same rules keep the removal that changed
    // decisions: they lose as many tests or more, and decide otherwise.
    let free = prune(&rules, &dir.join("free.srm"), &[]);
    assert_eq!(code(&free), 0, "{}", stderr(&free));
    let unbounded = stdout(&free);
    let tests = |t: &str| figure_after(t, " rules, 17 -> ");
    assert!(
        tests(&unbounded) <= tests(&printed),
        "{unbounded}\n{printed}"
    );
    let alike = |t: &str| figure_after(t, "; the pruned rules decide as the original in ");
    assert!(alike(&unbounded) < 100.0, "{unbounded}");

    // Cut short and resumed on one thread: the same bytes, agreements
    // replayed from the journal.
    let lines: Vec<&str> = journal.lines().collect();
    let cut: String = lines[..5].iter().map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join("pruned.prune.csv"), &cut).unwrap();
    let resumed = prune(
        &rules,
        &out,
        &["--agreement", "1", "--resume", "--threads", "1"],
    );
    assert_eq!(code(&resumed), 0, "{}", stderr(&resumed));
    assert_eq!(stdout(&resumed), printed);
    assert_eq!(
        std::fs::read_to_string(dir.join("pruned.prune.csv")).unwrap(),
        journal
    );
    // The journal is of other inputs for a pruning without the bound, and
    // one that lost a measured agreement does not follow this pruning.
    let o = prune(&rules, &out, &["--resume"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("[E712]"), "{}", stderr(&o));
    let measured = 2 + lines[2..]
        .iter()
        .position(|l| l.split(',').nth(2).is_some_and(|a| !a.is_empty()))
        .unwrap();
    let mut damaged: Vec<String> = lines[..=measured].iter().map(|l| l.to_string()).collect();
    let mut fields: Vec<&str> = lines[measured].splitn(7, ',').collect();
    fields[2] = "";
    damaged[measured] = fields.join(",");
    std::fs::write(dir.join("pruned.prune.csv"), damaged.join("\n") + "\n").unwrap();
    let o = prune(&rules, &out, &["--agreement", "1", "--resume"]);
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).contains("[E711]") && stderr(&o).contains("records no agreement"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn prune_refuses_what_it_cannot_use() {
    let dir = temp_dir("prune-refusals");
    let rules = go_rules(&dir);
    let rules = rules.as_str();
    let out = dir.join("go-pruned.srm");
    let journal = dir.join("go-pruned.prune.csv");

    // Nothing to resume, and an output no journal accounts for.
    let o = prune(rules, &out, &["--resume"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("nothing to resume"), "{}", stderr(&o));
    std::fs::write(&out, "mine").unwrap();
    let o = prune(rules, &out, &[]);
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).contains("no journal accounts for it"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "mine");
    let o = prune(rules, &out, &["--fresh"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let written = std::fs::read_to_string(&journal).unwrap();

    // Another tolerance is another pruning: its journal is foreign.
    let o = prune(rules, &out, &["--tolerance", "0.2"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).starts_with("[E712] Error: "), "{}", stderr(&o));

    // A damaged line, and one that is not what this pruning tries.
    let unfinished = written.replace("# done\n", "");
    for (bad, says) in [
        (
            unfinished.replacen(",true,", ",maybe,", 1),
            "neither `true` nor `false`",
        ),
        (
            unfinished.replace("rule Go", "rule Went"),
            "does not follow this pruning",
        ),
    ] {
        std::fs::write(&journal, &bad).unwrap();
        let o = prune(rules, &out, &["--resume"]);
        assert_eq!(code(&o), 1, "{bad}");
        assert!(stderr(&o).starts_with("[E711] Error: "), "{}", stderr(&o));
        assert!(stderr(&o).contains(says), "{}", stderr(&o));
    }

    // Flags are checked before any work.
    for flags in [
        &["--tolerance", "2"][..],
        &["--passes", "0"],
        &["--resume"],
        &["--seeds", "0"],
    ] {
        let o = srmc(&[&["prune", rules][..], flags].concat(), None);
        assert_eq!(code(&o), 2, "{flags:?}: {}", stderr(&o));
    }
}

#[test]
fn several_setups_are_scored_together() {
    let dir = temp_dir("prune-setups");
    let rules = go_rules(&dir);
    let rules = rules.as_str();
    let o = srmc(
        &[
            "prune", rules, "--setup", "6", "--setup", "4c", "--seeds", "1",
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // Each pass ends with a line on standard error.
    let passes: Vec<String> = stderr(&o)
        .lines()
        .filter(|l| l.starts_with("pass "))
        .map(String::from)
        .collect();
    assert!(
        passes[0].starts_with("pass 1: 1 of 1 removals kept; 0 rules, 0 tests, reward "),
        "{passes:?}"
    );
    let printed = stdout(&o);
    assert!(
        printed.starts_with(&format!(
            "// Pruned by srmc prune from {rules}: setups 6, 4c, 11 scenarios x 1 seed,"
        )),
        "{printed}"
    );
    // The original's mean is over both setups' episodes, as assess has them.
    let mean = |setup: &str| {
        let a = srmc(&["assess", rules, "--setup", setup, "--seeds", "1"], None);
        figure_after(&stdout(&a), "reward ")
    };
    let both = (5.0 * mean("6") + 6.0 * mean("4c")) / 11.0;
    let before = figure_after(&printed, "Mean reward in those 11 episodes: ");
    assert!(
        (before - both).abs() < 0.001,
        "{before} vs {both}\n{printed}"
    );
}

#[test]
fn the_pruned_rules_find_their_vocabulary_from_where_they_are_written() {
    let dir = temp_dir("prune-use");
    std::fs::create_dir_all(dir.join("rules/vocab")).unwrap();
    std::fs::create_dir_all(dir.join("out")).unwrap();
    std::fs::copy(
        root().join("stdlib/pioneer3at.srm"),
        dir.join("rules/vocab/robot.srm"),
    )
    .unwrap();
    let rules = dir.join("rules/go.srm");
    std::fs::write(
        &rules,
        "USE \"vocab/robot.srm\"\n\nRULE Go (strength = 0.5)\nIF    Stall = false\nTHEN  Action = MoveStraight (Speed = 0.5)\n",
    )
    .unwrap();
    let out = dir.join("out/go.srm");
    let o = prune(rules.to_str().unwrap(), &out, &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let printed = std::fs::read_to_string(&out).unwrap();
    assert!(
        printed.contains("USE \"../rules/vocab/robot.srm\"\n"),
        "{printed}"
    );
    let check = srmc(&["check", out.to_str().unwrap()], None);
    assert_eq!(code(&check), 0, "{}", stderr(&check));
}

#[test]
fn a_learning_configuration_names_what_to_prune_on() {
    let dir = temp_dir("prune-config");
    let rules = go_rules(&dir);
    let config = dir.join("learn.toml");
    std::fs::write(&config, "setup = \"6\"\nscenarios = [0, 2]\nnoise = true\n").unwrap();
    let config = config.to_str().unwrap();
    let o = srmc(
        &["prune", &rules, "--config", config, "--seeds", "1", "-q"],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with(&format!(
            "// Pruned by srmc prune from {rules}: setup 6 of {config} with noise, 2 scenarios x 1 seed,"
        )),
        "{}",
        stdout(&o)
    );
    let o = srmc(&["prune", &rules, "--config", config, "--setup", "1"], None);
    assert_eq!(code(&o), 2, "--config or --setup");
    std::fs::write(dir.join("learn.toml"), "setup = \"77\"\n").unwrap();
    let o = srmc(&["prune", &rules, "--config", config], None);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("E802"), "{}", stderr(&o));
}

#[test]
fn expectations_keep_what_they_ask_for() {
    let dir = temp_dir("prune_expect");
    let apriori = root().join("stdlib/apriori.srm");
    let spec = root().join("examples/requirements.srm");
    let (apriori, spec) = (apriori.to_str().unwrap(), spec.to_str().unwrap());
    // Any removal scores well enough: only the expectations keep rules.
    let loose = ["--tolerance", "1"];
    let free = dir.join("free.srm");
    let o = prune(apriori, &free, &loose);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = srmc(&["check", "--expect", spec, free.to_str().unwrap()], None);
    assert_eq!(
        code(&o),
        1,
        "pruned freely, the rules lose what is expected"
    );

    let kept = dir.join("kept.srm");
    let o = prune(apriori, &kept, &[&loose[..], &["--expect", spec]].concat());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).contains("// Proved to hold still: 3 expectations; not tried, for them: rule ConsumeInGripper (ConsumeWhatIsHeld)"),
        "{}",
        stdout(&o)
    );
    let o = srmc(&["check", "--expect", spec, kept.to_str().unwrap()], None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));

    // Rules that do not meet them to begin with are not pruned.
    let go = go_rules(&dir);
    let o = prune(&go, &dir.join("go_pruned.srm"), &["--expect", spec]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("[E501]"), "{}", stderr(&o));
    assert!(stderr(&o).contains("must meet the expectations before they are pruned"));
}

/// A compiled program prunes as the rules it reads back as: the same
/// pruned rules as from the file it was built from.
#[test]
fn a_program_prunes_as_its_rules() {
    let dir = temp_dir("prune-program");
    let rules = rules_with_a_dead_one(&dir);
    let program = crate::util::build(&dir, "built", &std::fs::read_to_string(&rules).unwrap());
    let (from_rules, from_program) = (dir.join("from_rules.srm"), dir.join("from_program.srm"));
    for (input, out) in [(&rules, &from_rules), (&program, &from_program)] {
        let o = prune(input, out, &[]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    }
    let body = |path: &Path| {
        let text = std::fs::read_to_string(path).unwrap();
        text.split_once('\n').unwrap().1.to_string()
    };
    let pruned = body(&from_program);
    assert!(!pruned.contains("RULE Dead"), "{pruned}");
    // The same, but for the a priori file's `USE` of the standard vocabulary.
    assert_eq!(pruned, body(&from_rules).replace("USE Pioneer3AT\n\n", ""));
}

/// `--mix FILE:COUNT`, or a learning configuration's `[mix]` with
/// `--config`: the rules are pruned beside robots on other rules, as they
/// were learned, and the header says so; the two together are refused.
#[test]
fn rules_are_pruned_beside_the_robots_they_were_learned_with() {
    let dir = temp_dir("prune-mix");
    let go = go_rules(&dir);
    let beside = "2 robots of each team running stdlib/apriori.srm";
    let o = prune(&go, &dir.join("a.srm"), &["--mix", "stdlib/apriori.srm:2"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).contains(&format!("setup 6, {beside}, ")),
        "{}",
        stdout(&o)
    );
    let alone = prune(&go, &dir.join("b.srm"), &[]);
    let mean =
        |o: &std::process::Output| figure_after(&stdout(o), "Mean reward in those 5 episodes: ");
    assert_ne!(
        mean(&o),
        mean(&alone),
        "beside other robots the team scores otherwise"
    );

    std::fs::copy(root().join("stdlib/apriori.srm"), dir.join("old.srm")).unwrap();
    let config = dir.join("learn.toml");
    std::fs::write(
        &config,
        "setup = \"6\"\n[mix]\nrules = \"old.srm\"\nrobots = 2\n",
    )
    .unwrap();
    let config = config.to_str().unwrap();
    let args = [
        "prune", &go, "--config", config, "--seeds", "1", "--passes", "1", "-q",
    ];
    let o = srmc(&args, None);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).contains("2 robots of each team running old.srm"),
        "{}",
        stdout(&o)
    );
    let both = srmc(
        &[&args[..], &["--mix", "stdlib/apriori.srm:1"]].concat(),
        None,
    );
    assert_eq!(code(&both), 2);
    assert!(
        stderr(&both).contains("cannot be used with"),
        "{}",
        stderr(&both)
    );
}
