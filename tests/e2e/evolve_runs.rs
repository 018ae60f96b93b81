//! `srmc evolve --runs N`: each run is the single run of its seed, finished
//! runs are reused (a larger count adds runs), the pick is the same in any
//! thread count, and folders it must not write into are refused.

use std::path::Path;

use crate::evolve::{TINY, evolve, kill_once_written, log_without_times, write_config};
use crate::util::{srmc, stderr, stdout, temp_dir};

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn each_run_is_the_single_run_of_its_seed_and_the_best_is_picked() {
    let dir = temp_dir("runs-pick");
    let config = write_config(&dir, TINY);
    let out = dir.join("out");
    let o = evolve(&config, &out, &["--runs", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = std::fs::read_to_string(out.join("best.srm")).unwrap();
    assert_eq!(stdout(&o), best, "the picked rulebase is printed");
    assert!(
        best.starts_with("// Evolved by srmc evolve --runs 3 from ")
            && best.contains(": setup 1, seeds 5 to 7 (a folder each).\n"),
        "{best}"
    );
    let check = srmc(&["check", out.join("best.srm").to_str().unwrap()], None);
    assert_eq!(check.status.code(), Some(0), "{}", stderr(&check));

    // Run k is `--seed 5+k`, byte for byte.
    for seed in ["5", "6", "7"] {
        let single = dir.join(format!("single-{seed}"));
        assert!(evolve(&config, &single, &["--seed", seed]).status.success());
        let run = out.join(format!("seed-{seed}"));
        // (The checkpoints differ in the wall times they log.)
        for file in ["best.srm", "curve.svg"] {
            assert_eq!(read(&run.join(file)), read(&single.join(file)), "{file}");
        }
        assert_eq!(log_without_times(&run), log_without_times(&single));
    }

    // The learning curves: each run's and their means, over seeds 5 to 7.
    let curves = String::from_utf8(read(&out.join("curves.svg"))).unwrap();
    assert!(curves.starts_with("<svg"), "{curves}");
    assert!(curves.contains("setup 1, seeds 5 to 7"), "{curves}");
    assert!(curves.contains("best, mean of 3 runs"), "{curves}");
    assert_eq!(
        curves.matches("opacity=\"0.3\"").count(),
        3 + 1,
        "a line a run"
    );

    // The table: a row per run, the picked one named in the header.
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 3, "{csv}");
    let picked: Vec<&Vec<&str>> = rows.iter().filter(|r| r[8] == "true").collect();
    assert_eq!(picked.len(), 1, "{csv}");
    let means: Vec<f64> = rows.iter().map(|r| r[6].parse().unwrap()).collect();
    let top = means.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(picked[0][6].parse::<f64>().unwrap(), top, "{csv}");
    let line = format!(
        "// seed {} (generation {}), mean reward ",
        picked[0][1], picked[0][3]
    );
    assert!(best.contains(&line), "{line}\n{best}");
    assert!(best.contains("// The other runs: seed "), "{best}");
    // The winner once more, on episodes that chose nothing.
    let held_out = format!(
        "held out from every choice: {:.4} ± {:.4}.",
        picked[0][9].parse::<f64>().unwrap(),
        picked[0][10].parse::<f64>().unwrap()
    );
    assert!(best.contains(&held_out), "{held_out}\n{best}");
    assert!(
        rows.iter()
            .filter(|r| r[8] == "false")
            .all(|r| r[9].is_empty()),
        "{csv}"
    );
}

#[test]
fn finished_runs_are_reused_and_more_runs_add_to_them() {
    let dir = temp_dir("runs-reuse");
    let config = write_config(&dir, TINY);
    let out = dir.join("out");
    // A run made apart is taken as the run of its seed.
    assert!(
        evolve(&config, &out.join("seed-6"), &["--seed", "6"])
            .status
            .success()
    );
    let six = read(&out.join("seed-6/checkpoint.srmck"));
    let two = evolve(&config, &out, &["--runs", "2"]);
    assert!(two.status.success(), "{}", stderr(&two));
    assert_eq!(read(&out.join("seed-6/checkpoint.srmck")), six);
    let again = evolve(&config, &out, &["--runs", "2"]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(stdout(&again), stdout(&two), "the same pick");

    let five = read(&out.join("seed-5/checkpoint.srmck"));
    let three = evolve(&config, &out, &["--runs", "3"]);
    assert!(three.status.success(), "{}", stderr(&three));
    assert_eq!(read(&out.join("seed-5/checkpoint.srmck")), five);
    assert!(out.join("seed-7/checkpoint.srmck").exists());
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3, "{csv}");
}

#[test]
fn the_pick_does_not_depend_on_the_thread_count() {
    let dir = temp_dir("runs-threads");
    let config = write_config(&dir, TINY);
    let (one, two) = (dir.join("one"), dir.join("two"));
    assert!(
        evolve(&config, &one, &["--runs", "2", "--threads", "1"])
            .status
            .success()
    );
    assert!(
        evolve(&config, &two, &["--runs", "2", "--threads", "2"])
            .status
            .success()
    );
    for file in ["best.srm", "runs.csv"] {
        assert_eq!(read(&one.join(file)), read(&two.join(file)), "{file}");
    }
}

#[test]
fn runs_side_by_side_give_the_same_results() {
    let dir = temp_dir("runs-jobs");
    let config = write_config(&dir, TINY);
    let (apart, side) = (dir.join("apart"), dir.join("side"));
    let one = evolve(&config, &apart, &["--runs", "3"]);
    assert!(one.status.success(), "{}", stderr(&one));
    let three = evolve(&config, &side, &["--runs", "3", "--jobs", "3"]);
    assert!(three.status.success(), "{}", stderr(&three));
    assert_eq!(stdout(&one), stdout(&three));
    for file in [
        "best.srm",
        "runs.csv",
        "seed-5/best.srm",
        "seed-6/best.srm",
        "seed-7/best.srm",
    ] {
        assert_eq!(read(&apart.join(file)), read(&side.join(file)), "{file}");
    }
    // A run that fails stops the runs after its batch: here run 2 (seed 6)
    // finds another configuration's checkpoint, and seed 7 is never started.
    let failing = dir.join("failing");
    std::fs::create_dir_all(dir.join("other")).unwrap();
    let other = write_config(
        &dir.join("other"),
        &TINY.replace("max_episodes = 1", "max_episodes = 2"),
    );
    assert!(
        evolve(&other, &failing.join("seed-6"), &["--seed", "6"])
            .status
            .success()
    );
    let o = evolve(&config, &failing, &["--runs", "3"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("E708"), "{}", stderr(&o));
    assert!(failing.join("seed-5/best.srm").exists());
    assert!(
        !failing.join("seed-7").exists(),
        "no run after the failed one"
    );

    // `--jobs` means nothing without `--runs`.
    let o = evolve(&config, &dir.join("alone"), &["--jobs", "2"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn folders_and_counts_it_cannot_use_are_refused() {
    let dir = temp_dir("runs-refuse");
    let config = write_config(&dir, TINY);
    let single = dir.join("single");
    assert!(evolve(&config, &single, &[]).status.success());
    let o = evolve(&config, &single, &["--runs", "2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("holds a single run (checkpoint.srmck)"),
        "{}",
        stderr(&o)
    );
    assert!(!single.join("seed-5").exists(), "nothing was run");

    let mine = dir.join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("best.srm"), "// my rules\n").unwrap();
    let o = evolve(&config, &mine, &["--runs", "2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--fresh"), "{}", stderr(&o));
    assert_eq!(read(&mine.join("best.srm")), b"// my rules\n");
    let plot = dir.join("plot");
    std::fs::create_dir_all(&plot).unwrap();
    std::fs::write(plot.join("curves.svg"), "<svg/>").unwrap();
    let o = evolve(&config, &plot, &["--runs", "2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("holds curves.svg but no runs.csv"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&plot.join("curves.svg")), b"<svg/>");

    let off = write_config(&dir, &TINY.replace("[ga]\n", "[ga]\nfinal_episodes = 0\n"));
    let o = evolve(&off, &dir.join("off"), &["--runs", "2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("`ga.final_episodes` of at least 1"),
        "{}",
        stderr(&o)
    );

    for bad in ["0", "65"] {
        let o = evolve(&config, &dir.join("bad"), &["--runs", bad]);
        assert_eq!(o.status.code(), Some(2), "--runs {bad}");
        assert!(stderr(&o).contains("1..=64"), "{}", stderr(&o));
    }
}

#[test]
fn killed_runs_resume_to_the_uninterrupted_result() {
    let dir = temp_dir("runs-resume");
    let long = TINY.replace("generations = 3", "generations = 12");
    let config = write_config(&dir, &long);
    let whole = dir.join("whole");
    assert!(evolve(&config, &whole, &["--runs", "2"]).status.success());

    let cut = dir.join("cut");
    // Killed in the first run, once it has a checkpoint.
    kill_once_written(&config, &cut, &["--runs", "2"], "seed-5/best.srm");
    let again = evolve(&config, &cut, &["--runs", "2"]);
    assert_eq!(again.status.code(), Some(1), "{}", stderr(&again));
    assert!(
        stderr(&again).contains("pass --resume"),
        "{}",
        stderr(&again)
    );

    let resumed = evolve(&config, &cut, &["--runs", "2", "--resume"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    for file in ["best.srm", "runs.csv", "seed-5/best.srm", "seed-6/best.srm"] {
        assert_eq!(read(&cut.join(file)), read(&whole.join(file)), "{file}");
    }
}
