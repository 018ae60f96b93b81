//! `srmc experiment`: its outputs, shards merging into the same bytes as an
//! unsharded run (whatever the thread count), resuming, refusals, and rows
//! that `srmc assess` reproduces.

use std::path::{Path, PathBuf};

use crate::util::{srmc, stderr, stdout, temp_dir};

/// Learning small enough for a debug build: one generation of two rulebases.
const LEARNING: &str = "seed = 5\nscenarios = [0]\n[ga]\npopulation = 2\ngenerations = 1\n\
                        create_per_generation = 1\n[rl]\nmax_episodes = 0\n";

/// A protocol over two setups, one seed, setup 6 also with noise.
const PROTOCOL: &str = "learning = \"learning.toml\"\nseeds = 1\nsetups = [\"1\", \"6\"]\n";

/// The report files every finished run writes.
const REPORT: &[&str] = &[
    "results.md",
    "results.csv",
    "scenarios.csv",
    "learned.srm",
    "fig6_target_positions.svg",
    "fig7_robot_numbers.svg",
    "fig8_layouts.svg",
    "fig9_layouts_and_robots.svg",
    "fig10_transfer.svg",
];

/// A folder with the tiny protocol; returns it and the protocol's path.
fn setup(name: &str) -> (PathBuf, String) {
    let dir = temp_dir(name);
    std::fs::write(dir.join("learning.toml"), LEARNING).unwrap();
    let protocol = dir.join("protocol.toml");
    std::fs::write(&protocol, PROTOCOL).unwrap();
    (dir, protocol.to_str().unwrap().to_string())
}

fn experiment(protocol: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["experiment", protocol, "--out", out.to_str().unwrap(), "-q"];
    args.extend_from_slice(extra);
    srmc(&args, None)
}

fn ok(o: &std::process::Output) {
    assert!(
        o.status.success(),
        "exit {:?}\n{}",
        o.status.code(),
        stderr(o)
    );
}

fn read(dir: &Path, file: &str) -> Vec<u8> {
    std::fs::read(dir.join(file)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(file).display()))
}

fn assert_same_report(a: &Path, b: &Path) {
    for file in REPORT {
        assert!(
            read(a, file) == read(b, file),
            "{file} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn a_run_writes_the_table_the_statistics_the_figures_and_checked_rules() {
    let (dir, protocol) = setup("experiment-outputs");
    let out = dir.join("out");
    let o = experiment(&protocol, &out, &[]);
    ok(&o);
    for file in REPORT {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    let md = String::from_utf8(read(&out, "results.md")).unwrap();
    for part in [
        "## Table 1 with the results",
        "| 6 (noise model) |",
        "## The claims of section 6",
        "not tested",
    ] {
        assert!(md.contains(part), "{part} missing from results.md:\n{md}");
    }
    let csv = String::from_utf8(read(&out, "results.csv")).unwrap();
    let rows: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(rows, ["1", "6", "6"], "{csv}");
    for svg in REPORT.iter().filter(|f| f.ends_with(".svg")) {
        let text = String::from_utf8(read(&out, svg)).unwrap();
        assert!(
            text.starts_with("<svg") && text.contains("baseline 0.35"),
            "{svg}"
        );
    }
    assert_eq!(
        std::fs::read_dir(out.join("jobs")).unwrap().count(),
        6,
        "two rulebases × three tests"
    );
    let check = srmc(&["check", out.join("learned.srm").to_str().unwrap()], None);
    assert_eq!(check.status.code(), Some(0), "{}", stderr(&check));
    assert!(
        stdout(&o).contains("setup 6 (noise model): learned "),
        "{}",
        stdout(&o)
    );
}

#[test]
fn shards_merge_into_the_bytes_of_an_unsharded_run_whatever_the_threads() {
    let (dir, protocol) = setup("experiment-shards");
    let whole = dir.join("whole");
    ok(&experiment(&protocol, &whole, &["--threads", "1"]));

    // A cluster's order: learn, then the shards, the last of which merges.
    let sharded = dir.join("sharded");
    ok(&experiment(&protocol, &sharded, &["--learn-only"]));
    assert!(sharded.join("learned.srm").is_file());
    assert!(!sharded.join("results.md").exists());
    let first = experiment(&protocol, &sharded, &["--shard", "1/3", "--threads", "2"]);
    ok(&first);
    assert!(
        stderr(&first).contains("still to run"),
        "{}",
        stderr(&first)
    );
    assert!(
        !sharded.join("results.md").exists(),
        "not every shard is done"
    );
    let early = experiment(&protocol, &sharded, &["--merge"]);
    assert_eq!(
        early.status.code(),
        Some(1),
        "merging before every shard is done fails"
    );
    assert!(stderr(&early).contains("not done"), "{}", stderr(&early));
    ok(&experiment(
        &protocol,
        &sharded,
        &["--shard", "3/3", "--threads", "2"],
    ));
    ok(&experiment(
        &protocol,
        &sharded,
        &["--shard", "2/3", "--threads", "2"],
    ));
    assert_same_report(&whole, &sharded);

    // An explicit merge rewrites the same bytes.
    std::fs::remove_file(sharded.join("results.md")).unwrap();
    ok(&experiment(&protocol, &sharded, &["--merge"]));
    assert_same_report(&whole, &sharded);
}

#[test]
fn an_interrupted_run_resumes_and_foreign_state_is_refused() {
    let (dir, protocol) = setup("experiment-resume");
    let out = dir.join("out");
    ok(&experiment(&protocol, &out, &[]));
    let before = read(&out, "results.md");

    // As if killed after a few jobs: one job result and the report missing.
    std::fs::remove_file(out.join("jobs/apriori-6.json")).unwrap();
    std::fs::remove_file(out.join("results.md")).unwrap();
    let refused = experiment(&protocol, &out, &[]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(
        stderr(&refused).contains("--resume"),
        "{}",
        stderr(&refused)
    );
    ok(&experiment(&protocol, &out, &["--resume"]));
    assert_eq!(read(&out, "results.md"), before);

    // An edited reward is refused.
    let job = out.join("jobs/learned-1.json");
    let original = std::fs::read(&job).unwrap();
    let mut v: serde_json::Value = serde_json::from_slice(&original).unwrap();
    v["rewards"][0][0] = serde_json::json!(0.987);
    std::fs::write(&job, v.to_string()).unwrap();
    let edited = experiment(&protocol, &out, &["--resume"]);
    assert_eq!(edited.status.code(), Some(1));
    assert!(
        stderr(&edited).contains("E709")
            && stderr(&edited).contains("learned-1.json")
            && stderr(&edited).contains("checksum mismatch")
            && stderr(&edited).contains("this field"),
        "{}",
        stderr(&edited)
    );
    std::fs::write(&job, original).unwrap();

    // A job file from another protocol (two seeds) is refused, not reused.
    let other = PROTOCOL.replace("seeds = 1", "seeds = 2");
    let other_path = dir.join("other.toml");
    std::fs::write(&other_path, other).unwrap();
    let foreign = experiment(other_path.to_str().unwrap(), &out, &["--resume"]);
    assert_eq!(foreign.status.code(), Some(1));
    assert!(
        stderr(&foreign).contains("E710") && stderr(&foreign).contains("not the key of this job"),
        "{}",
        stderr(&foreign)
    );

    // Another learning configuration: its checkpoint is refused too.
    std::fs::write(
        dir.join("learning.toml"),
        LEARNING.replace("seed = 5", "seed = 6"),
    )
    .unwrap();
    let relearn = experiment(&protocol, &out, &["--resume"]);
    assert_eq!(relearn.status.code(), Some(1));
    assert!(
        stderr(&relearn).contains("E708") && stderr(&relearn).contains("another configuration"),
        "{}",
        stderr(&relearn)
    );
    // A report without any state is not written over either.
    let report_only = dir.join("report-only");
    std::fs::create_dir_all(&report_only).unwrap();
    std::fs::write(report_only.join("results.md"), "mine").unwrap();
    let refused = experiment(&protocol, &report_only, &[]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(
        stderr(&refused).contains("holds an earlier experiment"),
        "{}",
        stderr(&refused)
    );
    assert_eq!(read(&report_only, "results.md"), b"mine");

    // --fresh removes the experiment's files, and only those.
    let mine = [out.join("learning/notes.txt"), out.join("fig1_mine.svg")];
    for p in &mine {
        std::fs::write(p, "mine").unwrap();
    }
    ok(&experiment(&protocol, &out, &["--fresh"]));
    for p in &mine {
        assert_eq!(
            std::fs::read_to_string(p).unwrap(),
            "mine",
            "{}",
            p.display()
        );
    }
}

#[test]
fn srmc_assess_reproduces_a_row() {
    let (dir, protocol) = setup("experiment-assess");
    let out = dir.join("out");
    ok(&experiment(&protocol, &out, &[]));
    assess_reproduces(&out, "learned_mean", &out.join("learned.srm"));
}

/// `srmc assess RULES --setup SETUP --seeds 1 --noise EXTRA` prints the mean of
/// `column` in the noisy `setup` row (as the report names it) of the
/// report's `results.csv`; `setup` is relative to `from` for `assess`.
pub fn assess_reproduces_on(
    out: &Path,
    column: &str,
    rules: &Path,
    setup: &str,
    from: &Path,
    extra: &[&str],
) {
    let csv = String::from_utf8(read(out, "results.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == column).unwrap();
    let row: Vec<&str> = csv
        .lines()
        .find(|l| l.starts_with(&format!("{setup},true,")))
        .unwrap()
        .split(',')
        .collect();
    let mean: f64 = row[at].parse().unwrap();
    let named = from.join(setup);
    let mut args = vec![
        "assess",
        rules.to_str().unwrap(),
        "--setup",
        named.to_str().unwrap(),
        "--seeds",
        "1",
        "--noise",
    ];
    args.extend_from_slice(extra);
    let o = srmc(&args, None);
    ok(&o);
    let expected = format!("reward {mean:.3} ± ");
    assert!(
        stdout(&o).contains(&expected),
        "{expected} not in\n{}",
        stdout(&o)
    );
}

/// [`assess_reproduces_on`] the noisy setup 6 row.
fn assess_reproduces(out: &Path, column: &str, rules: &Path) {
    assess_reproduces_on(out, column, rules, "6", Path::new(""), &[]);
}

/// A learning configuration's `[mix]` holds in every test: the learned and
/// the a priori rules are each tested beside its robots, as `srmc assess
/// --mix` reproduces; a mix that leaves a tested setup's team no robot of
/// its own is refused before anything runs.
#[test]
fn a_mix_is_learned_beside_and_tested_beside() {
    let (dir, protocol) = setup("experiment-mix");
    let old = dir.join("old.srm");
    std::fs::write(
        &old,
        "RULE Wander (strength = 0.3)\nTHEN Action = MoveStraight (Speed = 0.5)\n",
    )
    .unwrap();
    let mixed = format!("{LEARNING}[mix]\nrules = \"old.srm\"\nrobots = 2\n");
    std::fs::write(dir.join("learning.toml"), mixed).unwrap();
    let out = dir.join("out");
    ok(&experiment(&protocol, &out, &[]));
    let md = String::from_utf8(read(&out, "results.md")).unwrap();
    assert!(
        md.contains("Mixed teams: every test has 2 robots of each team running old.srm instead"),
        "{md}"
    );
    assert!(
        md.contains("setup 1, 2 robots of each team running old.srm, seed 5"),
        "the learning names it too:\n{md}"
    );
    let mix = format!("{}:2", old.display());
    for (column, rules) in [
        ("learned_mean", out.join("learned.srm")),
        ("apriori_mean", PathBuf::from("stdlib/apriori.srm")),
    ] {
        assess_reproduces_on(&out, column, &rules, "6", Path::new(""), &["--mix", &mix]);
    }

    let five = format!("{LEARNING}[mix]\nrules = \"old.srm\"\nrobots = 5\n");
    std::fs::write(dir.join("learning.toml"), five).unwrap();
    let o = experiment(&protocol, &dir.join("five"), &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.starts_with("[E802] Error: `mix.robots`: setup 6, which the protocol tests, has a scenario of 5 robots"), "{e}");
    assert!(
        e.contains("robots = 5"),
        "labelled in the configuration:\n{e}"
    );
    assert!(!dir.join("five").join("learning").exists());
}

#[test]
fn the_a_priori_column_is_the_rules_learning_started_from() {
    let (dir, protocol) = setup("experiment-apriori");
    std::fs::create_dir_all(dir.join("rules")).unwrap();
    let mine = dir.join("rules/mine.srm");
    std::fs::write(
        &mine,
        "RULE MyWander (strength = 0.2)\nTHEN Action = MoveStraight (Speed = 0.5)\n",
    )
    .unwrap();
    let learning = format!("apriori = \"rules/mine.srm\"\n{LEARNING}");
    std::fs::write(dir.join("learning.toml"), learning).unwrap();
    let out = dir.join("out");
    ok(&experiment(&protocol, &out, &[]));
    let md = String::from_utf8(read(&out, "results.md")).unwrap();
    assert!(
        md.contains("by the learned rules and by the a priori rules of `rules/mine.srm`"),
        "{md}"
    );
    assess_reproduces(&out, "apriori_mean", &mine);
}

#[test]
fn a_protocol_may_name_the_rules_to_test_instead_of_learning() {
    let (dir, _) = setup("experiment-given");
    let mine = dir.join("mine.srm");
    std::fs::write(
        &mine,
        "RULE Go (strength = 0.4)\nTHEN Action = MoveStraight (Speed = 0.6)\n\n\
         RULE Take (strength = 0.9)\nIF Target_in_gripper = true\nTHEN Action = ConsumeTarget\n",
    )
    .unwrap();
    let protocol = dir.join("given.toml");
    std::fs::write(&protocol, format!("rules = \"mine.srm\"\n{PROTOCOL}")).unwrap();
    let protocol = protocol.to_str().unwrap();
    let out = dir.join("out");
    ok(&experiment(protocol, &out, &[]));
    let md = String::from_utf8(read(&out, "results.md")).unwrap();
    assert!(
        md.starts_with(
            "# Results of `srmc experiment`\n\nNothing was learned: the rules tested as the \
             learned ones are `mine.srm`, which the protocol names (`rules`), 2 rules.\n"
        ),
        "{md}"
    );
    assert!(!out.join("learning").exists() && !out.join("learned.srm").exists());
    assess_reproduces(&out, "learned_mean", &mine);

    let o = experiment(protocol, &dir.join("only"), &["--learn-only"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("there is nothing to learn"),
        "{}",
        stderr(&o)
    );
    std::fs::write(dir.join("given.toml"), "rules = \"gone.srm\"\n").unwrap();
    let o = experiment(protocol, &dir.join("gone"), &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).starts_with("[E802] Error: `rules`: cannot read the rule file "),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_bad_protocol_names_the_key_and_the_line() {
    let (dir, _) = setup("experiment-bad");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "seeds = 2\nsetups = [\"1\", \"9\"]\n").unwrap();
    let o = experiment(bad.to_str().unwrap(), &dir.join("out"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("bad.toml:2:") && err.contains("`setups`") && err.contains("no setup `9`"),
        "{err}"
    );
    assert!(
        !dir.join("out").exists(),
        "nothing is written before the protocol checks"
    );

    // A learning file that does not exist is a wrong value of `learning`.
    std::fs::write(&bad, "learning = \"missing.toml\"\n").unwrap();
    let o = experiment(bad.to_str().unwrap(), &dir.join("out"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.starts_with("[E802] Error: `learning`: cannot read ") && err.contains("bad.toml:1:12"),
        "{err}"
    );

    // One that is not UTF-8 is E801 at the bad byte, in that file.
    std::fs::write(&bad, PROTOCOL).unwrap();
    std::fs::write(dir.join("learning.toml"), b"seed = 5 # caf\xe9\n").unwrap();
    let o = experiment(bad.to_str().unwrap(), &dir.join("out"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.starts_with("[E801] Error: the file is not UTF-8 (byte 0xe9 at offset 14)")
            && err.contains("learning.toml:1:15"),
        "{err}"
    );
}
