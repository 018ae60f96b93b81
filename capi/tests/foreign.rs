//! The C interface from C, from C++ (`include/srm.hpp`) and from Python
//! (`python/srm_robot.py`): the three example controllers print what the a
//! priori rules decide, the header declares what the library exports, and
//! random control steps replayed through each give the Rust engine's
//! decisions, tie breaks included. Needs a C compiler (`CC`, or
//! `cc`) and `python3`, as every machine CI runs on has.

#[path = "../../compiler/benches/support/rulegen.rs"]
mod rulegen;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use srm_compiler::c_header::{array_name, c_header};
use srm_compiler::check::{check_source, standard_vocabulary};
use srm_compiler::lower::lower;
use srm_runtime::record::write_line;
use srm_runtime::{Percept, Program, Scratch, decide};

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The library this test was built with: cargo writes the crate's static
/// and dynamic libraries beside the test binary's dependencies.
fn library(file: &str) -> PathBuf {
    let deps = std::env::current_exe()
        .unwrap()
        .parent()
        .unwrap()
        .to_owned();
    let lib = deps.join(file);
    assert!(lib.exists(), "cargo did not build {}", lib.display());
    lib
}

fn run(command: &mut Command) -> Output {
    let out = command
        .output()
        .unwrap_or_else(|e| panic!("cannot run {command:?}: {e}"));
    assert!(
        out.status.success(),
        "{command:?} failed ({}):\n{}{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Compiles and links a C (`.c`, C99) or C++ (`.cpp`, C++17) program
/// against `include/` and `libsrm.a`, warnings as errors, with `flags`.
fn compile_c(source: &Path, dir: &Path, flags: &[String]) -> PathBuf {
    let exe = dir.join(source.file_stem().unwrap());
    let (compiler, std) = match source.extension().and_then(|e| e.to_str()) {
        Some("cpp") => (
            std::env::var("CXX").unwrap_or_else(|_| "c++".into()),
            "-std=c++17",
        ),
        _ => (
            std::env::var("CC").unwrap_or_else(|_| "cc".into()),
            "-std=c99",
        ),
    };
    run(Command::new(compiler)
        .args([std, "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(workspace().join("capi/include"))
        .args(flags)
        .arg(source)
        .arg(library("libsrm.a"))
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&exe));
    exe
}

/// Writes `program` to `dir/rules.srmb`.
fn write_program(program: &Program, dir: &Path) -> PathBuf {
    let path = dir.join("rules.srmb");
    std::fs::write(&path, program.to_bytes()).unwrap();
    path
}

fn apriori() -> Program {
    let text = std::fs::read_to_string(workspace().join("stdlib/apriori.srm")).unwrap();
    let (_, checked) = check_source(&text, &|p| Err(format!("no file {p}")));
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    lower(&checked.rules, &checked.vocab)
}

/// What both example controllers print for the a priori rules.
const EXAMPLE_OUTPUT: &str = "8 rules\n\
    ApproachSeenTarget: ApproachTarget (Speed = 0.5), by the track 2 m away at -20 deg\n\
    AvoidNearRobot: AvoidObstacle (Speed = 0.1, Turn_rate = 30), by the track 0.9 m away at 25 deg\n\
    ConsumeInGripper: ConsumeTarget\n";

/// The recording the example controllers write of their three steps: the
/// runtime's lines for the same percepts (sensors `Stall`,
/// `Target_in_gripper`, `No_of_tracks`; tracks of `Range`, `Bearing`,
/// `Orientation`, `Identity`, sorted by range).
fn example_recording(program: &Program) -> String {
    let (obstacle, robot, target) = (2.0, 0.0, 1.0);
    let steps: [(f64, &[[f64; 4]]); 3] = [
        (
            0.0,
            &[[3.5, 10.0, 0.0, obstacle], [2.0, -20.0, 0.0, target]],
        ),
        (0.0, &[[0.9, 25.0, 0.0, robot], [0.5, -5.0, 0.0, target]]),
        (1.0, &[]),
    ];
    let mut percept = Percept::new(3, 4, 2);
    let mut scratch = Scratch::new(program);
    let mut ties = ChaCha8Rng::seed_from_u64(1);
    let mut out = String::new();
    for (k, (holding, tracks)) in steps.into_iter().enumerate() {
        percept.sensors = vec![0.0, holding, tracks.len() as f64];
        percept.clear_tracks();
        tracks.iter().for_each(|t| percept.push_track(t));
        percept.sort_tracks_by(0);
        let d = decide(program, &percept, &mut ties, &mut scratch);
        write_line(&mut out, program, 0, k as u64, &percept, d.as_ref()).unwrap();
        out.push('\n');
    }
    out
}

/// Runs an example controller, `example` followed by the program's path
/// (and for Python the library's), and checks what it prints: the a priori
/// rules' decisions; given a recording's path too, the runtime's recording
/// of them; for a file missing or no program, the loader's reason and exit
/// code 1.
fn example_prints_the_decisions(name: &str, example: impl Fn(&Path) -> Command) {
    let dir = temp_dir(name);
    let rules = write_program(&apriori(), &dir);
    let out = run(&mut example(&rules));
    assert_eq!(String::from_utf8(out.stdout).unwrap(), EXAMPLE_OUTPUT);
    let recording = dir.join("run.jsonl");
    let out = run(example(&rules).arg(&recording));
    assert_eq!(String::from_utf8(out.stdout).unwrap(), EXAMPLE_OUTPUT);
    let recorded = std::fs::read_to_string(&recording).unwrap();
    assert_eq!(recorded, example_recording(&apriori()), "{name}");
    let not_program = dir.join("rules.txt");
    std::fs::write(&not_program, "RULE Go (strength = 1)\n").unwrap();
    for (file, reason) in [
        (dir.join("missing.srmb"), "error: cannot read `"),
        (
            not_program,
            "error: not an srm program: the file does not start with `SRMB`\n",
        ),
    ] {
        let out = example(&file).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {stderr}");
        assert!(stderr.starts_with(reason), "{name}: {stderr}");
    }
}

/// Built with the rules compiled in, from the C header `srmc build -o
/// rules.h` writes, the C example loads them from memory and decides and
/// records as from the file.
#[test]
fn the_c_example_with_the_rules_compiled_in_decides_as_from_the_file() {
    let dir = temp_dir("build-embedded");
    let bytes = apriori().to_bytes();
    let header = c_header(&array_name("rules"), "The a priori rules.", &bytes);
    std::fs::write(dir.join("rules.h"), header).unwrap();
    let source = workspace().join("capi/examples/robot.c");
    let flags = ["-DSRM_EMBEDDED".to_string(), format!("-I{}", dir.display())];
    let exe = compile_c(&source, &dir, &flags);
    let out = run(&mut Command::new(&exe));
    assert_eq!(String::from_utf8(out.stdout).unwrap(), EXAMPLE_OUTPUT);
    let recording = dir.join("run.jsonl");
    run(Command::new(&exe).arg(&recording));
    let recorded = std::fs::read_to_string(&recording).unwrap();
    assert_eq!(recorded, example_recording(&apriori()));
    let out = Command::new(&exe).args(["a", "b"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains(" [RECORDING.jsonl]\n"));
}

#[test]
fn the_c_and_cpp_example_controllers_drive_by_the_apriori_rules() {
    for example in ["robot.c", "robot.cpp"] {
        let source = workspace().join("capi/examples").join(example);
        let exe = compile_c(&source, &temp_dir(&format!("build-{example}")), &[]);
        example_prints_the_decisions(&format!("example-{example}"), |rules| {
            let mut c = Command::new(&exe);
            c.arg(rules);
            c
        });
    }
}

#[test]
fn the_python_example_controller_prints_as_the_c_one() {
    example_prints_the_decisions("example-python", |rules| {
        let mut python = Command::new("python3");
        python
            .env("PYTHONPATH", workspace().join("capi/python"))
            .arg(workspace().join("capi/examples/robot.py"))
            .arg(rules)
            .arg("--library")
            .arg(library("libsrm.so"));
        python
    });
}

/// A script of `steps` control steps for the replay programs, and the lines
/// the Rust engine prints for it with ties broken by `seed` (now and then
/// with a decision's recording line, as `srm_runtime::record` writes it). Strengths are
/// now and then replaced by few distinct values, so that ties are common;
/// tracks are sometimes left unsorted, and a few calls have a bad id or
/// length, which must be refused.
fn script(rng: &mut ChaCha8Rng, program: &Program, seed: u64, steps: usize) -> (String, String) {
    let vocab = standard_vocabulary();
    let (n_sensors, n_attrs) = (program.n_sensors(), program.n_track_attrs());
    let mut percept = Percept::new(n_sensors, n_attrs, 32);
    let mut scratch = Scratch::new(program);
    let mut ties = ChaCha8Rng::seed_from_u64(seed);
    let (mut script, mut want) = (String::new(), String::new());
    let numbers = |values: &[f64]| values.iter().map(|v| format!(" {v:?}")).collect::<String>();
    for _ in 0..steps {
        if rng.random_bool(0.1) {
            let strengths: Vec<f64> = (0..program.n_rules())
                .map(|_| [0.2, 0.5, 0.9][rng.random_range(0..3)])
                .collect();
            writeln!(script, "w{}", numbers(&strengths)).unwrap();
            scratch.set_strengths(&strengths);
        }
        let n_tracks = rng.random_range(0..=12);
        let view = rulegen::robot_percept(rng, &vocab, n_tracks);
        for (s, v) in view.sensors.iter().enumerate() {
            writeln!(script, "s {s} {v:?}").unwrap();
        }
        percept.sensors.copy_from_slice(&view.sensors);
        writeln!(script, "c").unwrap();
        percept.clear_tracks();
        for t in 0..view.n_tracks() {
            writeln!(script, "t{}", numbers(view.track(t))).unwrap();
            percept.push_track(view.track(t));
        }
        if rng.random_bool(0.8) {
            let attr = rng.random_range(0..n_attrs);
            writeln!(script, "o {attr}").unwrap();
            percept.sort_tracks_by(attr);
        }
        if rng.random_bool(0.05) {
            // Refused, changing nothing: a sensor, attribute or length out of range.
            let strengths = vec![0.5; program.n_rules() + 1];
            writeln!(
                script,
                "s {n_sensors} 1\no {n_attrs}\nt 1\nw{}",
                numbers(&strengths)
            )
            .unwrap();
            want.push_str("refused\nrefused\nrefused\nrefused\n");
        }
        writeln!(script, "d").unwrap();
        let decision = decide(program, &percept, &mut ties, &mut scratch);
        match decision {
            Some(d) => {
                let witness = d.witness.map_or(-1, |w| w as i64);
                write!(want, "{} {} {witness}", d.rule, d.action).unwrap();
                for p in program.params(d.rule) {
                    write!(want, " {p}").unwrap();
                }
            }
            None => want.push_str("none"),
        }
        want.push_str(" |");
        for r in scratch.active_rules() {
            write!(want, " {r}").unwrap();
        }
        want.push('\n');
        if rng.random_bool(0.3) {
            let (robot, step) = (rng.random_range(0..10u64), rng.random_range(0..1u64 << 40));
            writeln!(script, "r {robot} {step}").unwrap();
            write_line(&mut want, program, robot, step, &percept, decision.as_ref()).unwrap();
            want.push('\n');
        }
    }
    (script, want)
}

/// Runs a replay program on `script`.
fn replay(command: &mut Command, script: &str) -> String {
    use std::io::Write;
    let mut child = command
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {command:?}: {e}"));
    let mut stdin = child.stdin.take().unwrap();
    let text = script.to_owned();
    let writer = std::thread::spawn(move || stdin.write_all(text.as_bytes()));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    assert!(
        out.status.success(),
        "{command:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Compares a replay's lines with the Rust engine's, numbers as numbers
/// (the C replay prints parameters with `%.17g`), naming the first that
/// differs.
fn assert_same_decisions(got: &str, want: &str, what: &str) {
    let words = |line: &str| -> Vec<String> {
        let number = |w: &str| w.parse::<f64>().map(|v| format!("{v:?}"));
        line.split(' ')
            .map(|w| number(w).unwrap_or_else(|_| w.to_owned()))
            .collect()
    };
    let (got, want): (Vec<_>, Vec<_>) = (got.lines().collect(), want.lines().collect());
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(words(g), words(w), "{what}: line {} differs", i + 1);
    }
    assert_eq!(got.len(), want.len(), "{what}: line counts");
}

/// Replays random scripts through `replayer`, run with the rules' path and
/// the seed as its last two arguments, on random rulebases of 1 to 100
/// rules, and compares with the Rust engine.
fn decides_as_the_rust_engine(dir: &Path, replayer: impl Fn() -> Command) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut fired, mut recorded) = (0, 0);
    for (i, n_rules) in [1, 8, 64, 100].into_iter().enumerate() {
        let program = rulegen::program(&mut rng, &standard_vocabulary(), n_rules);
        let rules = write_program(&program, dir);
        let seed = 100 + i as u64;
        let (script, want) = script(&mut rng, &program, seed, 400);
        let got = replay(replayer().arg(&rules).arg(seed.to_string()), &script);
        assert_same_decisions(&got, &want, &format!("{n_rules} rules"));
        fired += want
            .lines()
            .filter(|l| l.starts_with(char::is_numeric))
            .count();
        recorded += want.lines().filter(|l| l.starts_with('{')).count();
    }
    assert!(fired > 400, "only {fired} decisions fired a rule");
    assert!(recorded > 300, "only {recorded} decisions recorded");
}

#[test]
fn c_decides_as_the_rust_engine() {
    let dir = temp_dir("replay-c");
    let exe = compile_c(&workspace().join("capi/tests/replay.c"), &dir, &[]);
    decides_as_the_rust_engine(&dir, || Command::new(&exe));
}

#[test]
fn cpp_decides_as_the_rust_engine() {
    let dir = temp_dir("replay-cpp");
    let exe = compile_c(&workspace().join("capi/tests/replay.cpp"), &dir, &[]);
    decides_as_the_rust_engine(&dir, || Command::new(&exe));
}

/// A copy of the Python module in the new folder `dir`, which it returns.
fn module_in(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let module = workspace().join("capi/python/srm_robot.py");
    std::fs::copy(module, dir.join("srm_robot.py")).unwrap();
    dir.to_path_buf()
}

/// Without `library=` or `SRM_LIBRARY`, the module takes the release build
/// of the source tree it sits in.
#[test]
fn the_python_module_finds_the_release_build_beside_it() {
    let dir = temp_dir("python-finds");
    let python = module_in(&dir.join("capi/python"));
    let release = dir.join("target/release");
    std::fs::create_dir_all(&release).unwrap();
    std::fs::copy(library("libsrm.so"), release.join("libsrm.so")).unwrap();
    let rules = write_program(&apriori(), &dir);
    let script = "import sys\nfrom srm_robot import Robot\nprint(Robot(sys.argv[1]).n_rules)\n";
    let out = run(Command::new("python3")
        .env("PYTHONPATH", &python)
        .env_remove("SRM_LIBRARY")
        .env_remove("LD_LIBRARY_PATH")
        .current_dir(&dir)
        .args(["-c", script])
        .arg(&rules));
    assert_eq!(String::from_utf8(out.stdout).unwrap(), "8\n");
}

/// Installed (`pip install capi/python`), the module sits in
/// site-packages with the library beside it under its extension-module
/// name, and uses that one: here that layout is made by hand, away from
/// any source tree, and the example controller drives by it.
#[test]
fn the_python_module_uses_the_library_installed_beside_it() {
    let dir = temp_dir("python-installed");
    let site = module_in(&dir.join("site-packages"));
    let suffix = run(Command::new("python3").args([
        "-c",
        "import importlib.machinery as m; print(m.EXTENSION_SUFFIXES[0])",
    ]))
    .stdout;
    let suffix = String::from_utf8(suffix).unwrap();
    let bundled = site.join(format!("_srm_robot_libsrm{}", suffix.trim()));
    std::fs::copy(library("libsrm.so"), &bundled).unwrap();
    example_prints_the_decisions("example-python-installed", |rules| {
        let mut python = Command::new("python3");
        python
            .env("PYTHONPATH", &site)
            .env_remove("SRM_LIBRARY")
            // cargo puts its build folders on the loader's path.
            .env_remove("LD_LIBRARY_PATH")
            .current_dir(&dir)
            .arg(workspace().join("capi/examples/robot.py"))
            .arg(rules);
        python
    });
}

#[test]
fn python_decides_as_the_rust_engine() {
    let dir = temp_dir("replay-python");
    decides_as_the_rust_engine(&dir, || {
        let mut python = Command::new("python3");
        python
            .arg(workspace().join("capi/tests/replay.py"))
            .arg(library("libsrm.so"));
        python
    });
}

/// The names of the `srm_` functions in `text`, each followed by `(`:
/// definitions in Rust (`extern "C" fn srm_x(`), declarations in C.
fn functions(text: &str, after: &str) -> std::collections::BTreeSet<String> {
    text.match_indices(after)
        .map(|(i, _)| &text[i + after.len()..])
        .filter_map(|rest| {
            let name = rest.split('(').next()?;
            let ok =
                name.starts_with("srm_") && name.chars().all(|c| c.is_alphanumeric() || c == '_');
            ok.then(|| name.to_owned())
        })
        .collect()
}

#[test]
fn the_header_declares_every_exported_function() {
    let rust: String = std::fs::read_dir(workspace().join("capi/src/ffi"))
        .unwrap()
        .map(|entry| std::fs::read_to_string(entry.unwrap().path()).unwrap())
        .collect();
    let header = std::fs::read_to_string(workspace().join("capi/include/srm.h")).unwrap();
    let defined = functions(&rust, "extern \"C\" fn ");
    // Declarations only, not the usage in comments.
    let code: String = header
        .split("/*")
        .map(|part| part.split_once("*/").map_or(part, |(_, after)| after))
        .collect();
    let declared = functions(&code.replace('*', " "), " ");
    assert!(defined.len() >= 25, "{defined:?}");
    assert_eq!(defined, declared);
}
