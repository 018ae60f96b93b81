//! `srmc evolve`: outputs, determinism across thread counts, checkpoints and
//! `--resume` after a kill, and refusals of bad configs and checkpoints.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::util::{root, srmc, stderr, stdout, temp_dir};

/// A learning run small enough for a debug build.
pub const TINY: &str = "seed = 5\nscenarios = [0]\n[ga]\npopulation = 2\ngenerations = 3\n\
                    create_per_generation = 2\n[rl]\nmax_episodes = 1\n";

pub fn write_config(dir: &Path, text: &str) -> String {
    let path = dir.join("config.toml");
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

pub fn evolve(config: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["evolve", config, "--out", out.to_str().unwrap(), "-q"];
    args.extend_from_slice(extra);
    srmc(&args, None)
}

/// Starts `srmc evolve CONFIG --out OUT EXTRA -q` and kills it as soon as
/// `OUT/file` exists (within a minute).
pub fn kill_once_written(config: &str, out: &Path, extra: &[&str], file: &str) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_srmc"))
        .args(["evolve", config, "--out", out.to_str().unwrap(), "-q"])
        .args(extra)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while !out.join(file).exists() {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no {file} appeared"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
}

/// log.csv without its last column, the wall time.
pub fn log_without_times(out: &Path) -> String {
    let log = std::fs::read_to_string(out.join("log.csv")).unwrap();
    log.lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_run_writes_a_checked_rulebase_a_log_and_a_plot() {
    let dir = temp_dir("evolve-outputs");
    let config = write_config(&dir, TINY);
    let out = dir.join("out");
    let o = evolve(&config, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = std::fs::read_to_string(out.join("best.srm")).unwrap();
    assert_eq!(stdout(&o), best, "the best rulebase is printed");
    assert!(best.starts_with("// Evolved by srmc evolve"), "{best}");
    assert!(best.contains("RULE "), "{best}");
    // The header counts the rules that never fired, if any.
    let idle = best.matches("// fired 0 times").count();
    let rules = best.matches("\nRULE ").count();
    let note = format!("// {idle} of {rules} rules never fired in it: check them");
    assert_eq!(best.contains(&note), idle > 0, "{note}\n{best}");
    let check = srmc(&["check", out.join("best.srm").to_str().unwrap()], None);
    assert_eq!(check.status.code(), Some(0), "{}", stderr(&check));
    let log = std::fs::read_to_string(out.join("log.csv")).unwrap();
    assert_eq!(log.lines().count(), 1 + 3, "{log}");
    let svg = std::fs::read_to_string(out.join("curve.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
}

#[test]
fn the_result_is_chosen_on_more_episodes_unless_turned_off() {
    let dir = temp_dir("evolve-choice");
    let chosen = dir.join("chosen");
    let o = evolve(&write_config(&dir, TINY), &chosen, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = stdout(&o);
    let lines: Vec<&str> = best.lines().collect();
    assert!(
        lines[1].starts_with("// Chosen among the best rulebases of 3 generations (")
            && lines[1].ends_with("each scored again on 5 fresh episodes (5 per scenario):"),
        "{best}"
    );
    assert!(
        lines[2].starts_with("// generation ") && lines[2].contains("its fitness during learning"),
        "{best}"
    );
    assert!(
        best.contains("// Rules by strength; counts are from those 5 episodes."),
        "{best}"
    );

    let off = dir.join("off");
    let config = write_config(&dir, &TINY.replace("[ga]\n", "[ga]\nfinal_episodes = 0\n"));
    let o = evolve(&config, &off, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = stdout(&o);
    assert!(
        best.lines()
            .nth(1)
            .unwrap()
            .starts_with("// Best of 3 generations: generation "),
        "{best}"
    );
    // The same learning either way: the log is the same.
    assert_eq!(log_without_times(&off), log_without_times(&chosen));
}

#[test]
fn a_finished_run_is_reused_and_a_different_one_refused() {
    let dir = temp_dir("evolve-rerun");
    let config = write_config(&dir, TINY);
    let out = dir.join("out");
    let first = evolve(&config, &out, &[]);
    assert!(first.status.success(), "{}", stderr(&first));
    let again = evolve(&config, &out, &[]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(stdout(&again), stdout(&first));
    let other = write_config(&dir, &TINY.replace("seed = 5", "seed = 7"));
    let o = evolve(&other, &out, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).starts_with("[E708] Error: cannot reuse or resume from ")
            && stderr(&o).contains("--fresh"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_learning_set_may_span_setups() {
    let dir = temp_dir("evolve-setups");
    // Scenario 0 of setup 1, then scenario 0 of setup 6 (after setup 1's six).
    let both = TINY.replace(
        "scenarios = [0]",
        "setups = [\"1\", \"6\"]\nscenarios = [0, 6]",
    );
    let out = dir.join("out");
    let o = evolve(&write_config(&dir, &both), &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = stdout(&o);
    assert!(
        best.lines()
            .next()
            .unwrap()
            .ends_with(": setups 1 + 6, seed 5."),
        "{best}"
    );
    assert!(
        best.contains("(5 per scenario)") && best.contains("10 fresh episodes"),
        "{best}"
    );
    // Other scenarios, another run.
    let one = both.replace("scenarios = [0, 6]", "scenarios = [0, 7]");
    let o = evolve(&write_config(&dir, &one), &out, &[]);
    assert!(stderr(&o).contains("[E708]"), "{}", stderr(&o));
    let wrong = both.replace("scenarios = [0, 6]", "scenarios = [11]");
    let o = evolve(&write_config(&dir, &wrong), &dir.join("wrong"), &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("setups 1, 6 have, in all, scenarios 0 to 10 (got 11)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn the_seed_flag_is_the_configs_seed() {
    let dir = temp_dir("evolve-seed");
    let (flag, written) = (dir.join("flag"), dir.join("written"));
    let o = evolve(&write_config(&dir, TINY), &flag, &["--seed", "7"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let seven = write_config(&dir, &TINY.replace("seed = 5", "seed = 7"));
    assert!(evolve(&seven, &written, &[]).status.success());
    let best = |d: &Path| std::fs::read_to_string(d.join("best.srm")).unwrap();
    // The same run, but for the configuration's name in the header.
    let body = |text: String| text.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert!(
        best(&flag)
            .lines()
            .next()
            .unwrap()
            .ends_with("setup 1, seed 7.")
    );
    assert_eq!(body(best(&flag)), body(best(&written)));
    assert_eq!(log_without_times(&flag), log_without_times(&written));
    // Another seed is another run: its checkpoint is not reused.
    let o = evolve(&seven, &flag, &["--seed", "8"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("[E708]"), "{}", stderr(&o));
}

/// A finished run continues for more generations (`--generations` with
/// `--resume`, as after a learning curve that was still rising) to exactly
/// the run of that many from the start; it is never shortened, and without
/// `--resume` it is not continued.
#[test]
fn a_finished_run_continues_for_more_generations_as_a_longer_run() {
    let dir = temp_dir("evolve-more");
    let config = write_config(&dir, TINY);
    let (more, straight) = (dir.join("more"), dir.join("straight"));
    assert!(
        evolve(&config, &more, &["--generations", "2"])
            .status
            .success()
    );
    let o = evolve(&config, &more, &["--generations", "4"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("finished run of fewer generations: pass --resume to continue it to 4"),
        "{}",
        stderr(&o)
    );
    let o = evolve(&config, &more, &["--generations", "4", "--resume"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        evolve(&config, &straight, &["--generations", "4"])
            .status
            .success()
    );
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(stdout(&o).as_bytes(), read(&more, "best.srm"));
    for file in ["best.srm", "curve.svg"] {
        assert_eq!(read(&more, file), read(&straight, file), "{file}");
    }
    assert_eq!(log_without_times(&more), log_without_times(&straight));
    assert_eq!(log_without_times(&more).lines().count(), 1 + 4);
    let o = evolve(&config, &more, &["--generations", "3", "--resume"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("[E708]"),
        "never shortened: {}",
        stderr(&o)
    );
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let dir = temp_dir("evolve-threads");
    let config = write_config(&dir, TINY);
    let (one, two) = (dir.join("one"), dir.join("two"));
    assert!(evolve(&config, &one, &["--threads", "1"]).status.success());
    assert!(evolve(&config, &two, &["--threads", "2"]).status.success());
    let read = |d: &Path| std::fs::read(d.join("best.srm")).unwrap();
    assert_eq!(read(&one), read(&two));
    assert_eq!(log_without_times(&one), log_without_times(&two));
    for bad in ["0", "100000"] {
        let o = evolve(&config, &dir.join("bad"), &["--threads", bad]);
        assert_eq!(o.status.code(), Some(2), "--threads {bad}");
        assert!(stderr(&o).contains("1..=256"), "{}", stderr(&o));
    }
}

/// `rl.reward = "difference"` pays the rules otherwise than the team's
/// reward, so the learned strengths differ; the run is as deterministic.
#[test]
fn difference_rewards_learn_their_own_strengths_on_any_thread_count() {
    let dir = temp_dir("evolve-difference");
    let team = dir.join("team");
    assert!(
        evolve(&write_config(&dir, TINY), &team, &[])
            .status
            .success()
    );
    let config = write_config(&dir, &format!("{TINY}reward = \"difference\"\n"));
    let (one, two) = (dir.join("one"), dir.join("two"));
    assert!(evolve(&config, &one, &["--threads", "1"]).status.success());
    assert!(evolve(&config, &two, &["--threads", "2"]).status.success());
    let read = |d: &Path| std::fs::read_to_string(d.join("best.srm")).unwrap();
    assert_eq!(read(&one), read(&two));
    let strengths = |d: &Path| -> Vec<String> {
        (read(d).lines())
            .filter_map(|l| l.split_once("(strength = ").map(|(_, s)| s.to_string()))
            .collect()
    };
    assert_ne!(strengths(&one), strengths(&team), "{}", read(&one));
}

/// `[mix]`: some robots of every team run fixed rules while the rest
/// learn; the header says so, the run is as deterministic, and a mix that
/// leaves a team no robot to learn with is an error on its value.
#[test]
fn rules_are_learned_beside_robots_on_other_rules() {
    let dir = temp_dir("evolve-mix");
    std::fs::copy(root().join("stdlib/apriori.srm"), dir.join("old.srm")).unwrap();
    let config = write_config(
        &dir,
        &format!("{TINY}[mix]\nrules = \"old.srm\"\nrobots = 4\n"),
    );
    let (one, two) = (dir.join("one"), dir.join("two"));
    assert!(evolve(&config, &one, &["--threads", "1"]).status.success());
    assert!(evolve(&config, &two, &["--threads", "2"]).status.success());
    let read = |d: &Path| std::fs::read_to_string(d.join("best.srm")).unwrap();
    assert_eq!(read(&one), read(&two));
    assert!(
        read(&one).starts_with(&format!(
            "// Evolved by srmc evolve from {config}: setup 1, 4 robots of each team running old.srm, seed 5."
        )),
        "{}",
        read(&one)
    );
    let alone = dir.join("alone");
    assert!(
        evolve(&write_config(&dir, TINY), &alone, &[])
            .status
            .success()
    );
    assert_ne!(read(&one), read(&alone));

    let all = write_config(
        &dir,
        &format!("{TINY}[mix]\nrules = \"old.srm\"\nrobots = 10\n"),
    );
    let o = evolve(&all, &dir.join("all"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("[E802]") && err.contains("`mix.robots`"),
        "{err}"
    );
    assert!(err.contains("has 10 robots"), "{err}");
}

#[test]
fn a_killed_run_resumes_to_the_uninterrupted_result() {
    let dir = temp_dir("evolve-resume");
    let long = TINY.replace("generations = 3", "generations = 40");
    let config = write_config(&dir, &long);
    let whole = dir.join("whole");
    assert!(evolve(&config, &whole, &[]).status.success());

    let cut = dir.join("cut");
    // The outputs follow each checkpoint: the best so far, marked unfinished.
    kill_once_written(&config, &cut, &[], "best.srm");
    let best = std::fs::read_to_string(cut.join("best.srm")).unwrap();
    assert!(best.contains("(the run is not finished)"), "{best}");
    assert!(cut.join("checkpoint.srmck").exists());

    let again = evolve(&config, &cut, &[]);
    assert_eq!(
        again.status.code(),
        Some(1),
        "a checkpoint is not silently overwritten"
    );
    assert!(
        stderr(&again).contains("unfinished run: pass --resume"),
        "{}",
        stderr(&again)
    );

    let resumed = evolve(&config, &cut, &["--resume"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let read = |d: &Path| std::fs::read(d.join("best.srm")).unwrap();
    assert_eq!(read(&cut), read(&whole));
    assert_eq!(log_without_times(&cut), log_without_times(&whole));
}

#[test]
fn foreign_and_corrupted_checkpoints_are_refused() {
    let dir = temp_dir("evolve-refuse");
    let config = write_config(&dir, TINY);
    let out = dir.join("out");
    assert!(evolve(&config, &out, &[]).status.success());

    let other = write_config(&dir, &TINY.replace("seed = 5", "seed = 6"));
    let o = evolve(&other, &out, &["--resume"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).starts_with("[E708] Error: cannot resume from ")
            && stderr(&o).contains("another configuration")
            && stderr(&o).contains("fingerprint "),
        "{}",
        stderr(&o)
    );

    let config = write_config(&dir, TINY);
    let ckpt = out.join("checkpoint.srmck");
    let mut bytes = std::fs::read(&ckpt).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0xff;
    std::fs::write(&ckpt, &bytes).unwrap();
    let o = evolve(&config, &out, &["--resume"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.starts_with("[E707] Error: ") && err.contains("corrupted"),
        "{err}"
    );
    assert!(
        err.contains("checksum ") && err.contains("does not match the payload"),
        "{err}"
    );
}

#[test]
fn a_bad_config_names_the_key_and_line_before_any_work() {
    let dir = temp_dir("evolve-bad-config");
    let config = write_config(&dir, "seed = 1\n[ga]\npopulation = 0\n");
    let out = dir.join("out");
    let o = evolve(&config, &out, &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("config.toml:3:14") && err.contains("ga.population"),
        "{err}"
    );
    assert!(!out.exists(), "nothing was written");

    let config = write_config(&dir, "setup = \"9\"\n");
    let err = stderr(&evolve(&config, &out, &[]));
    assert!(err.contains("no setup `9`"), "{err}");

    // Every wrong value at once, coded and labelled, in the file's order.
    let config = write_config(
        &dir,
        "[rl]\nlearning_rate = 2\n[ga]\npopulation = 0\ncover_fraction = 1.5\n",
    );
    let o = evolve(&config, &out, &[]);
    assert_eq!(o.status.code(), Some(1));
    insta::assert_snapshot!(stderr(&o).replace(dir.to_str().unwrap(), "<dir>"));
    let config = write_config(&dir, "[ga]\npopulaton = 4\n");
    let err = stderr(&evolve(&config, &out, &[]));
    assert!(
        err.starts_with("[E801] Error: unknown field `populaton`"),
        "{err}"
    );
    assert!(!out.exists(), "nothing was written");
}

#[test]
fn huge_counts_are_e802_errors_not_crashes() {
    let dir = temp_dir("evolve-huge-counts");
    let config = write_config(
        &dir,
        "[ga]\npopulation = 100000000000\ninitial_random_rules = 100000000000\n\
         max_rules = 100000000000\n[operators]\nwiden_interval = -1.0\n",
    );
    let out = dir.join("out");
    let o = evolve(&config, &out, &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert_eq!(err.matches("[E802] Error: ").count(), 4, "{err}");
    for (at, message) in [
        (
            "config.toml:2:14",
            "`ga.population`: must be at most 10000 (got 100000000000)",
        ),
        (
            "config.toml:3:24",
            "`ga.initial_random_rules`: must be at most 1000",
        ),
        ("config.toml:4:13", "`ga.max_rules`: must be at most 1000"),
        (
            "config.toml:6:18",
            "`operators.widen_interval`: must be a number from 0 to 1000000 (got -1)",
        ),
    ] {
        assert!(
            err.contains(at) && err.contains(message),
            "{at} {message}: {err}"
        );
    }
    assert!(!out.exists(), "nothing was written");
}

#[test]
fn outputs_no_checkpoint_accounts_for_are_not_written_over() {
    let dir = temp_dir("evolve-foreign-outputs");
    let config = write_config(&dir, TINY);
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("best.srm"), "// mine\n").unwrap();
    let o = evolve(&config, &out, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("holds best.srm but no checkpoint: pass --fresh"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(out.join("best.srm")).unwrap(),
        "// mine\n"
    );
    assert!(evolve(&config, &out, &["--fresh"]).status.success());
    assert!(
        evolve(&config, &out, &[]).status.success(),
        "a finished run is reused"
    );
}

/// Two rules of one's own, to start learning from.
const MINE: &str = "RULE MyConsume (strength = 0.9)\nIF Target_in_gripper = true\n\
                    THEN Action = ConsumeTarget\n\n\
                    RULE MyWander (strength = 0.2)\nTHEN Action = MoveStraight (Speed = 0.5)\n";

#[test]
fn learning_starts_from_the_a_priori_rules_the_config_names() {
    let dir = temp_dir("evolve-apriori");
    std::fs::create_dir_all(dir.join("rules")).unwrap();
    std::fs::write(dir.join("rules/mine.srm"), MINE).unwrap();
    // The path is relative to the configuration's folder.
    let config = write_config(&dir, &format!("apriori = \"rules/mine.srm\"\n{TINY}"));
    let out = dir.join("out");
    let o = evolve(&config, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = stdout(&o);
    assert!(
        best.contains("MyConsume") || best.contains("MyWander"),
        "{best}"
    );
    for stdlib in [
        "ConsumeInGripper",
        "UnstallTurn",
        "AvoidNearWall",
        " Wander ",
    ] {
        assert!(!best.contains(stdlib), "{stdlib} in {best}");
    }

    // Reformatted, the rules are the same: the finished run is reused.
    let spaced = format!("// my rules\n\n{}", MINE.replace("\n\n", "\n\n\n"));
    std::fs::write(dir.join("rules/mine.srm"), spaced).unwrap();
    let again = evolve(&config, &out, &[]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(stdout(&again), best);
    // Other rules are another run, never resumed.
    let weaker = MINE.replace("strength = 0.9", "strength = 0.8");
    std::fs::write(dir.join("rules/mine.srm"), weaker).unwrap();
    let o = evolve(&config, &out, &["--resume"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("[E708]") && stderr(&o).contains("another configuration"),
        "{}",
        stderr(&o)
    );
}

/// The rules on a robot, its compiled `.srmb`, are a starting point too:
/// read back as rules, they learn as the file they were built from does.
#[test]
fn learning_starts_from_a_compiled_program_as_from_its_rules() {
    let dir = temp_dir("evolve-apriori-program");
    let program = crate::util::build(&dir, "mine", MINE);
    let from = |apriori: &str, out: &str| {
        let config = write_config(&dir, &format!("apriori = \"{apriori}\"\n{TINY}"));
        let o = evolve(&config, &dir.join(out), &[]);
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
    };
    assert!(program.ends_with("mine.srmb"));
    let best = from("mine.srmb", "from_program");
    assert!(
        best.contains("MyConsume") || best.contains("MyWander"),
        "{best}"
    );
    assert_eq!(best, from("mine.srm", "from_rules"));
}

#[test]
fn a_priori_rules_that_cannot_be_learned_from_are_reported() {
    let dir = temp_dir("evolve-apriori-bad");
    let out = dir.join("out");
    let run = |rules: Option<&str>| {
        if let Some(text) = rules {
            std::fs::write(dir.join("mine.srm"), text).unwrap();
        }
        let config = write_config(&dir, &format!("apriori = \"mine.srm\"\n{TINY}"));
        let o = evolve(&config, &out, &[]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(!out.join("best.srm").exists());
        stderr(&o)
    };
    // A file that does not exist is the configuration's error, on its value.
    let err = run(None);
    assert!(
        err.contains("[E802]")
            && err.contains("`apriori`: cannot read the rule file ")
            && err.contains("config.toml:1:11"),
        "{err}"
    );
    // Errors in the rules, all of them, in the rules' file.
    let err = run(Some(
        "RULE A (strength = 2) THEN Action = ConsumeTarget\nRULE B (strength = 0.5) IF Stal = true THEN Action = ConsumeTarget\n",
    ));
    assert!(
        err.contains("[E306]") && err.contains("[E201]") && err.contains("has 2 errors"),
        "{err}"
    );
    // Rules of a vocabulary the simulator does not fill.
    let err = run(Some(
        "SENSOR Sonar : real [0, 5] m\nRULE A (strength = 0.5) IF Sonar < 1 THEN Action = Stop\nACTION Stop\n",
    ));
    assert!(err.contains("[E805]"), "{err}");
    // An empty name.
    let config = write_config(&dir, &format!("apriori = \" \"\n{TINY}"));
    let err = stderr(&evolve(&config, &out, &[]));
    assert!(err.contains("`apriori`: must name a rule file"), "{err}");
}

#[test]
fn the_result_is_held_to_the_expectations_the_config_names() {
    let dir = temp_dir("evolve_expect");
    let spec = crate::util::root().join("examples/requirements.srm");
    std::fs::write(dir.join("requirements.srm"), std::fs::read(&spec).unwrap()).unwrap();
    let config = write_config(&dir, &format!("expect = \"requirements.srm\"\n{TINY}"));
    let out = dir.join("out");
    let o = evolve(&config, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = stdout(&o);
    let line = best
        .lines()
        .find(|l| l.contains("expectations of `requirements.srm`"))
        .unwrap_or_else(|| panic!("no line of the expectations in\n{best}"));
    // Rules made to meet them (`require`) make the result meet them, as
    // `srmc check --expect` finds too.
    assert!(line.starts_with("// Meets the 3"), "{line}");
    assert!(best.contains("made by require of "), "{best}");
    let check = srmc(
        &[
            "check",
            "--expect",
            dir.join("requirements.srm").to_str().unwrap(),
            out.join("best.srm").to_str().unwrap(),
        ],
        None,
    );
    assert!(check.status.success(), "{}", stderr(&check));
    let one = evolve(&config, &dir.join("one_thread"), &["--threads", "1"]);
    assert_eq!(stdout(&one), best, "the same whatever the threads");

    // Another file of expectations is another run.
    std::fs::write(
        dir.join("requirements.srm"),
        "EXPECT Eat\nIF    Target_in_gripper = true\nTHEN  Action = ConsumeTarget\n",
    )
    .unwrap();
    let o = evolve(&config, &out, &[]);
    assert!(
        !o.status.success(),
        "a finished run of other expectations is not reused"
    );

    // A file without expectations is the config's error.
    std::fs::write(
        dir.join("requirements.srm"),
        "RULE A (strength = 0.5) THEN Action = ConsumeTarget\n",
    )
    .unwrap();
    let o = evolve(&config, &dir.join("out2"), &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("has no EXPECT"), "{}", stderr(&o));
}
