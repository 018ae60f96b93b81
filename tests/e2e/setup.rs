//! `srmc setup` and setup files: a generated file loads and runs wherever a
//! setup is named (`sim`, `assess`, learning configurations), the same seed
//! gives the same file, faults in it or its layout are coded diagnostics
//! labelled in the file at fault, and a learning run is keyed by the
//! scenarios it learns on.

use std::path::{Path, PathBuf};

use crate::evolve::{TINY, evolve, write_config};
use crate::experiment::assess_reproduces_on;
use crate::util::{code, root, srmc, stderr, stdout, temp_dir};

/// A copy of a built-in layout in `dir/layouts/`.
fn layout(dir: &Path) -> PathBuf {
    let path = dir.join("layouts/home.toml");
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::copy(root().join("examples/layouts/6rooms.toml"), &path).unwrap();
    path
}

/// `srmc setup LAYOUT -o OUT` with `extra` flags.
fn setup(layout: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "setup",
        layout.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    srmc(&args, None)
}

fn text(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn a_generated_setup_runs_wherever_a_setup_is_named() {
    let dir = temp_dir("setup-generated");
    let layout = layout(&dir);
    let out = dir.join("setups/home.toml");
    std::fs::create_dir_all(out.parent().unwrap()).unwrap();
    let flags = [
        "--robots",
        "6",
        "--targets",
        "5",
        "--scenarios",
        "3",
        "--seed",
        "7",
    ];
    let o = setup(&layout, &out, &flags);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        format!(
            "wrote {}: setup `home`, 3 scenarios of 6 robots and 5 targets\n",
            out.display()
        )
    );
    let written = text(&out);
    assert!(written.contains("\nid = \"home\"\n"), "{written}");
    assert!(
        written.contains("\nlayout = \"../layouts/home.toml\"\n"),
        "relative to the setup file: {written}"
    );
    assert_eq!(written.matches("[[scenario]]").count(), 3);

    // The same seed, the same file; another seed, other scenarios.
    let again = dir.join("setups/again.toml");
    assert_eq!(code(&setup(&layout, &again, &flags)), 0);
    let body = |t: &str| {
        t.split_once("\nid = ")
            .unwrap()
            .1
            .replace("\"again\"", "\"home\"")
    };
    assert_eq!(body(&text(&again)), body(&written));
    let other = dir.join("setups/other.toml");
    let reseeded = [
        "--robots",
        "6",
        "--targets",
        "5",
        "--scenarios",
        "3",
        "--seed",
        "8",
    ];
    assert_eq!(code(&setup(&layout, &other, &reseeded)), 0);
    assert_ne!(body(&text(&other)), body(&written));

    let rules = "stdlib/apriori.srm";
    let on_setup = |command: &str, flag: &str, value: &str| {
        let setup = out.to_str().unwrap();
        srmc(&[command, rules, "--setup", setup, flag, value], None)
    };
    let o = on_setup("sim", "--scenario", "2");
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("setup home scenario 2, seed 0: 6 robots, 5 targets\n"),
        "{}",
        stdout(&o)
    );
    let o = on_setup("sim", "--scenario", "3");
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("setup home has scenarios 0 to 2, not 3"),
        "{}",
        stderr(&o)
    );
    let o = on_setup("assess", "--seeds", "2");
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).contains("over 3 scenarios x 2 seeds"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn layouts_and_flags_it_cannot_use_are_refused() {
    let dir = temp_dir("setup-refused");
    let layout = layout(&dir);
    let out = dir.join("s.toml");
    let o = setup(&layout, &out, &["--robots", "500"]);
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).starts_with("[E804] Error: the start zone has room for 50 robots")
            && stderr(&o).contains("(asked for by `--robots 500`)"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists(), "nothing is written");
    let o = setup(&dir.join("missing.toml"), &out, &[]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).starts_with("error: cannot read the layout "),
        "{}",
        stderr(&o)
    );
    let o = setup(&layout, &dir.join("s.txt"), &[]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("ends in .toml"), "{}", stderr(&o));
    let o = setup(&layout, &layout, &[]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("is the layout"), "{}", stderr(&o));
    assert_eq!(
        text(&layout),
        text(&root().join("examples/layouts/6rooms.toml"))
    );
    // Any id and purpose go in as TOML strings.
    let odd = "a \"home\"\t\u{1b}\\é";
    let o = setup(
        &layout,
        &out,
        &["--id", odd, "--purpose", "tests: 'quoted'"],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = srmc(
        &[
            "sim",
            "stdlib/apriori.srm",
            "--setup",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with(&format!("setup {odd} scenario 0,")),
        "{}",
        stdout(&o)
    );
    for bad in [
        ["--scenarios", "0"],
        ["--targets", "1001"],
        ["--steps", "0"],
    ] {
        assert_eq!(code(&setup(&layout, &out, &bad)), 2, "{bad:?}");
    }
}

#[test]
fn faults_in_a_setup_file_or_its_layout_are_labelled_where_they_are() {
    let dir = temp_dir("setup-faults");
    let layout = layout(&dir);
    let good = dir.join("good.toml");
    assert_eq!(code(&setup(&layout, &good, &["--scenarios", "1"])), 0);
    let written = text(&good);
    let run = |name: &str, setup_text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, setup_text).unwrap();
        let o = srmc(
            &[
                "assess",
                "stdlib/apriori.srm",
                "--setup",
                path.to_str().unwrap(),
            ],
            None,
        );
        (code(&o), stderr(&o).replace(dir.to_str().unwrap(), "<dir>"))
    };
    let (c, err) = run("key.toml", &written.replace("max_steps", "max_stepz"));
    assert_eq!(c, 1);
    assert!(
        err.starts_with("[E806] Error: unknown field `max_stepz`"),
        "{err}"
    );
    assert!(err.contains("<dir>/key.toml:"), "{err}");
    let first_robot = written
        .split("robots = [\n  ")
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap();
    let (c, err) = run("robot.toml", &written.replacen(first_robot, "[0.1", 1));
    assert_eq!(c, 1);
    assert!(
        err.starts_with("[E807] Error: this robot does not fit on the floor"),
        "{err}"
    );
    let (c, err) = run(
        "nolayout.toml",
        &written.replace("layouts/home.toml", "layouts/gone.toml"),
    );
    assert_eq!(c, 1);
    assert!(
        err.starts_with("[E807] Error: layout <dir>/layouts/gone.toml: cannot be read: "),
        "{err}"
    );
    // A fault of the layout is shown in the layout.
    let broken = dir.join("layouts/broken.toml");
    std::fs::write(&broken, text(&layout).replacen("#S", "#?", 1)).unwrap();
    let (c, err) = run(
        "broken.toml",
        &written.replace("layouts/home.toml", "layouts/broken.toml"),
    );
    assert_eq!(c, 1);
    assert!(err.starts_with("[E804] Error: "), "{err}");
    assert!(err.contains("<dir>/layouts/broken.toml:"), "{err}");
    let o = srmc(
        &["assess", "stdlib/apriori.srm", "--setup", "missing.toml"],
        None,
    );
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).starts_with("error: cannot read the setup missing.toml: "),
        "{}",
        stderr(&o)
    );
}

#[test]
fn learning_on_a_setup_file_is_keyed_by_its_scenarios() {
    let dir = temp_dir("setup-learning");
    let layout = layout(&dir);
    let setup_file = dir.join("home.toml");
    let flags = ["--robots", "4", "--targets", "3", "--scenarios", "2"];
    assert_eq!(code(&setup(&layout, &setup_file, &flags)), 0);
    // Relative to the configuration's folder.
    let tiny = TINY.replace(
        "scenarios = [0]\n",
        "setup = \"home.toml\"\nscenarios = [1]\n",
    );
    let config = write_config(&dir, &tiny);
    let out = dir.join("out");
    let o = evolve(&config, &out, &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("// Evolved by srmc evolve from ")
            && stdout(&o).contains(": setup home.toml, seed 5.\n"),
        "{}",
        stdout(&o)
    );
    assert_eq!(stdout(&evolve(&config, &out, &[])), stdout(&o), "reused");

    // Other scenarios under the same name are another run.
    let moved = text(&setup_file).replace("max_steps = 1000", "max_steps = 900");
    std::fs::write(&setup_file, moved).unwrap();
    let o = evolve(&config, &out, &[]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).starts_with("[E708] Error: "), "{}", stderr(&o));

    let bad = write_config(&dir, &tiny.replace("home.toml", "away.toml"));
    let o = evolve(&bad, &dir.join("bad"), &[]);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(
        err.starts_with(
            "[E802] Error: `setup`: cannot use this setup file: cannot read the setup "
        ) && err.contains("away.toml"),
        "{err}"
    );
    let o = evolve(
        &write_config(&dir, &tiny.replace("[1]", "[2]")),
        &dir.join("two"),
        &[],
    );
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).contains("setup home.toml has scenarios 0 to 1 (got 2)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn an_experiment_tests_setup_files_beside_the_papers() {
    let dir = temp_dir("setup-experiment");
    let layout = layout(&dir);
    std::fs::create_dir_all(dir.join("setups")).unwrap();
    let home = dir.join("setups/home.toml");
    let flags = ["--robots", "4", "--targets", "3", "--scenarios", "2"];
    assert_eq!(code(&setup(&layout, &home, &flags)), 0);
    let rules = root().join("stdlib/apriori.srm");
    let protocol = dir.join("protocol.toml");
    let text_of_protocol = format!(
        "rules = {:?}\nseeds = 1\nsetups = [\"6\", \"setups/home.toml\"]\n\
         noisy = [\"setups/home.toml\"]\n",
        rules.to_str().unwrap()
    );
    std::fs::write(&protocol, text_of_protocol).unwrap();
    let out = dir.join("out");
    let run = |extra: &[&str]| {
        let (p, o) = (protocol.to_str().unwrap(), out.to_str().unwrap());
        srmc(
            &[&["experiment", p, "--out", o, "-q"][..], extra].concat(),
            None,
        )
    };
    let o = run(&[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let md = text(&out.join("results.md"));
    let row = "| setups/home.toml (noise model) | learning: noise model (hardware stand-in) \
               | 6 rooms (209 m²) | 4 | 3 | 1000 | 2 |";
    assert!(md.contains(row), "{md}");
    let jobs = std::fs::read_dir(out.join("jobs")).unwrap().count();
    assert_eq!(jobs, 6, "one file a job, in the jobs folder");

    // The row is what `srmc assess` gives on the same setup file.
    assess_reproduces_on(&out, "learned_mean", &rules, "setups/home.toml", &dir, &[]);

    // Other scenarios under the same name: their jobs are refused, not reused.
    let edited = text(&home).replace("max_steps = 1000", "max_steps = 800");
    std::fs::write(&home, edited).unwrap();
    let o = run(&["--resume"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).starts_with("[E710] Error: "), "{}", stderr(&o));
}
