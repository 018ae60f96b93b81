//! `srmc sim RULES.srm --setup N --scenario K --seed S`: run one episode of
//! a Table 1 scenario (or of a scenario generated on any layout file) with a
//! rulebase, print what the team achieved, and optionally draw it as SVG.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use srm_sim::animation::Labels;
use srm_sim::mixed::{Mixed, spread};
use srm_sim::{RuleController, Scenario, SimConfig, World};

use crate::capture::{Capture, Moment};
use crate::cmd::check::{Color, Format};
use crate::decision_log::DecisionLog;
use crate::fsutil::{AtomicFile, cannot_write, write_atomic};
use crate::mix_args::{Mix, MixArgs};
use crate::noise_args::NoiseArgs;
use crate::program_file::rulebase;
use crate::world_files::{self, Fault};

/// The most robots `--robots` takes (the paper's teams have 5 to 35).
const MAX_ROBOTS: u64 = 1000;
/// The most targets `--targets` takes.
const MAX_TARGETS: u64 = 1000;
/// The most steps `--steps` takes (a day of simulated time is 864000).
const MAX_STEPS: u64 = 1_000_000;
/// With `--svg`, `--decisions` or `--animate`, the most robot poses kept
/// (24 bytes each); with `--record`, the most decisions recorded (some
/// 10 GB of them).
const MAX_TRACED: usize = 10_000_000;

/// Run one simulated episode with a rulebase and report the reward.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file (`-` reads standard input), or a compiled `.srmb` of
    /// the standard vocabulary.
    file: String,
    /// The Table 1 setup: 1, 2, 3 (all robot counts) or 3-15 .. 3-35, 4a, 4b, 4c, 5a, 5b, 5c, 6;
    /// or a setup file (FILE.toml, as `srmc setup` writes).
    #[arg(long, default_value = "1", conflicts_with = "layout")]
    setup: String,
    /// The scenario of the setup, from 0 (as in configurations, `srmc assess`
    /// and the experiment's `scenarios.csv`).
    #[arg(long, default_value_t = 0, conflicts_with = "layout")]
    scenario: usize,
    /// The seed of the episode's random streams (and, with `--layout`, of
    /// the generated scenario).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// A layout file to run on instead of a setup: robots start in its `S`
    /// cells and targets are placed at random, from the seed.
    #[arg(long, value_name = "FILE")]
    layout: Option<PathBuf>,
    /// With `--layout`: how many robots, 1 to 1000.
    #[arg(long, default_value_t = 10, requires = "layout",
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_ROBOTS))]
    robots: usize,
    /// With `--layout`: how many targets, 1 to 1000.
    #[arg(long, default_value_t = 10, requires = "layout",
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_TARGETS))]
    targets: usize,
    /// With `--layout`: the most steps (t_max), 1 to 1000000; with `--svg`, `--decisions`, `--animate` or `--record`,
    /// robots x steps at most 10000000 (every pose is kept).
    #[arg(long, default_value_t = 1000, requires = "layout",
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_STEPS))]
    steps: usize,
    #[command(flatten)]
    noise: NoiseArgs,
    #[command(flatten)]
    mix: MixArgs,
    /// Draw the floor plan, start poses, trajectories and targets to FILE.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// Write every decision to FILE as CSV: per robot and step its pose, how
    /// many rules were active, the rule that fired, its action and witness.
    #[arg(long, value_name = "FILE")]
    decisions: Option<PathBuf>,
    /// Record every decision with the percept it was made on to FILE, a
    /// JSON line each (the format a robot records in, through the C or
    /// Python interface), for `srmc replay OTHER.srm FILE` to run other
    /// rules on.
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
    /// Write the episode as an animated SVG to FILE: the robots move along
    /// their trajectories, each coloured by the rule it fires, and targets
    /// change colour when detected and cleared (plays in a browser).
    #[arg(long, value_name = "FILE")]
    animate: Option<PathBuf>,
    /// With --animate: how many times faster than simulated time it plays
    /// (from 0.01 to 1000; 1000 steps of 0.1 s take 10 s at 10).
    #[arg(long, default_value_t = 10.0, requires = "animate",
          value_parser = crate::number_arg::between(0.01, 1000.0))]
    speed: f64,
    /// Write robot ROBOT's percept at step STEP (both from 0) to FILE, the
    /// state as its rule engine saw it, in the TOML that `srmc explain
    /// --state FILE` reads; may be given several times.
    #[arg(long, num_args = 2, value_names = ["ROBOT:STEP", "FILE"], action = clap::ArgAction::Append)]
    state_at: Vec<String>,
    /// Also show what each robot did: the targets it cleared, detected
    /// first and detected alone, and its difference reward, equation (2)
    /// less what it would be without its part (as `rl.reward =
    /// "difference"` pays it).
    #[arg(long)]
    by_robot: bool,
    /// The outcome as text, or as one JSON object (`scenario`, `seed`,
    /// `noise`, `robots`, `targets`, `cleared`, `detected`, `steps`,
    /// `t_max`, `seconds`, `reward`, `baseline`; with `--by-robot`,
    /// `by_robot`: per robot `cleared`, `first_detected`, `alone_detected`,
    /// `difference`), for scripts.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

/// The scenario generated on the layout file at `path`; a problem in the
/// layout (including one found only when placing the robots and targets the
/// flags ask for) is bad input (1), shown as a coded diagnostic, a file that
/// cannot be read an I/O error (2).
fn generated(args: &Args, path: &Path) -> Result<Scenario, ExitCode> {
    let (layout, places, text) =
        world_files::read_layout(path).map_err(|f| f.report(args.color))?;
    srm_sim::generate::scenario(
        Arc::new(layout),
        args.robots,
        args.targets,
        args.steps,
        args.seed,
    )
    .map_err(|g| {
        let name = path.display().to_string();
        Fault::generating(&g, &name, &text, &places).report(args.color)
    })
}

fn scenario(args: &Args) -> Result<Scenario, ExitCode> {
    if let Some(path) = &args.layout {
        if (traced(args) || args.record.is_some())
            && args.robots.saturating_mul(args.steps) > MAX_TRACED
        {
            eprintln!(
                "error: with --svg, --decisions, --animate or --record, --robots times --steps must \
                 be at most {MAX_TRACED} (every pose or decision is kept), not {} x {}",
                args.robots, args.steps
            );
            return Err(ExitCode::from(2));
        }
        return generated(args, path);
    }
    let setup = world_files::setup(&args.setup, Path::new("")).map_err(|f| f.report(args.color))?;
    let n = setup.scenarios.len();
    match setup.scenarios.get(args.scenario) {
        Some(s) => Ok(s.clone()),
        None => {
            eprintln!(
                "error: setup {} has scenarios 0 to {}, not {}",
                setup.id,
                n.saturating_sub(1),
                args.scenario
            );
            Err(ExitCode::from(2))
        }
    }
}

/// The moments and files of `--state-at`, or why they are not.
fn states(args: &Args) -> Result<Vec<(Moment, PathBuf)>, String> {
    args.state_at
        .chunks(2)
        .map(|pair| match pair {
            [moment, file] => Ok((moment.parse::<Moment>()?, PathBuf::from(file))),
            _ => Err("--state-at takes ROBOT:STEP and FILE".to_string()),
        })
        .collect()
}

pub fn run(args: Args) -> ExitCode {
    match simulate(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(code) => code,
    }
}

/// A usage error: the message on standard error, exit code 2.
fn usage(message: String) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(2)
}

fn simulate(args: &Args) -> Result<(), ExitCode> {
    let states = states(args).map_err(usage)?;
    check_outputs(args, &states)?;
    let (program, vocab) = rulebase(&args.file, args.color)?;
    let scenario = scenario(args)?;
    for (m, _) in &states {
        if m.robot >= scenario.robots.len() || m.step >= scenario.max_steps {
            return Err(usage(format!(
                "--state-at {}:{}: {} has robots 0 to {} and steps 0 to {}",
                m.robot,
                m.step,
                scenario.name,
                scenario.robots.len() - 1,
                scenario.max_steps.saturating_sub(1)
            )));
        }
    }
    let strengths = program.strengths().to_vec();
    let mut controller =
        RuleController::new(&program, &strengths, scenario.robots.len()).map_err(|e| {
            let name = if args.file == "-" {
                "<stdin>"
            } else {
                &args.file
            };
            eprintln!("error: `{name}` cannot drive the simulated robots: {e}");
            ExitCode::from(1)
        })?;
    let robots = scenario.robots.len();
    let mixed_in = match &args.mix.mix {
        None => None,
        Some(mix) => Some(mixed_in(mix, robots, args.color)?),
    };
    let is_other = spread(robots, args.mix.mix.as_ref().map_or(0, |m| m.robots));
    let mut others = (mixed_in.as_ref()).map(|(program, strengths)| {
        RuleController::new(program, strengths, robots)
            .expect("the mixed-in rules were checked against the simulator")
    });
    let config = SimConfig {
        noise: args.noise.config(),
        trace: traced(args),
        ..SimConfig::default()
    };
    let mut world = World::new(&scenario, &config);
    world.reset(args.seed, 0);
    // Room for a whole episode of the paper's size; a longer one grows.
    let decisions = (scenario.max_steps * scenario.robots.len()).min(1 << 16);
    let rows = (args.decisions.is_some() || args.animate.is_some()).then_some(decisions);
    let recording = match &args.record {
        Some(path) => Some(AtomicFile::create(path).map_err(|e| cannot_write(path, &e))?),
        None => None,
    };
    let log = (rows.is_some() || recording.is_some()).then(|| {
        let mut log = DecisionLog::new(&mut controller, rows);
        if let Some(other) = others.as_mut() {
            log = log.mixed(other, &is_other);
        }
        match recording {
            Some(file) => log.recording(file),
            None => log,
        }
    });
    let moments: Vec<Moment> = states.iter().map(|(m, _)| *m).collect();
    let (out, log, seen) = match log {
        Some(mut log) => {
            let (out, seen) = capturing(&mut world, &mut log, &moments);
            if let Some(path) = &args.record {
                log.finish_recording().map_err(|e| cannot_write(path, &e))?;
                eprintln!("recorded the decisions to `{}`", path.display());
            }
            (out, Some(log), seen)
        }
        None => {
            let (out, seen) = match others.as_mut() {
                None => capturing(&mut world, &mut controller, &moments),
                Some(other) => {
                    let mut mixed = Mixed::new(&mut controller, other, &is_other);
                    capturing(&mut world, &mut mixed, &moments)
                }
            };
            (out, None, seen)
        }
    };
    let noise = (args.noise.name()).map_or(String::new(), |n| format!(", {n} on"));
    let parts = args.by_robot.then(|| world.robot_parts());
    let mixed: Vec<usize> = (is_other.iter().enumerate())
        .filter_map(|(i, &o)| o.then_some(i))
        .collect();
    match args.format {
        Format::Text => {
            print_outcome(
                &scenario,
                &out,
                config.dt,
                &format!("seed {}{noise}", args.seed),
            );
            if let Some(mix) = &args.mix.mix {
                let list: Vec<String> = mixed.iter().map(usize::to_string).collect();
                println!("mixed in: robots {} run {}", list.join(", "), mix.file);
            }
            if let Some(parts) = &parts {
                print_parts(parts, args.mix.mix.as_ref().map(|_| &is_other[..]));
            }
        }
        Format::Json => {
            let mut json = serde_json::json!({
                "scenario": scenario.name,
                "seed": args.seed,
                "noise": args.noise.name(),
                "robots": scenario.robots.len(),
                "targets": out.total,
                "cleared": out.cleared,
                "detected": out.detected,
                "steps": out.steps,
                "t_max": out.t_max,
                "seconds": out.steps as f64 * config.dt,
                "reward": out.reward,
                "baseline": srm_sim::BASELINE,
            });
            if let Some(mix) = &args.mix.mix {
                json["mix"] = serde_json::json!({"file": mix.file, "robots": mixed});
            }
            if let Some(parts) = &parts {
                let rows = parts.iter().map(|p| {
                    serde_json::json!({
                        "cleared": p.cleared,
                        "first_detected": p.first_detected,
                        "alone_detected": p.alone_detected,
                        "difference": p.difference,
                    })
                });
                json["by_robot"] = rows.collect();
            }
            println!("{json}");
        }
    }
    if let Some(path) = &args.svg {
        write(path, &srm_sim::svg::render(&world), "drew")?;
    }
    if let (Some(path), Some(log)) = (&args.animate, &log) {
        let names = log.rule_names();
        let fired = log.fired(robots);
        let witness = log.witnesses(robots);
        let labels = Labels {
            names: &names,
            fired: &fired,
            witness: &witness,
        };
        let svg = srm_sim::animation::animate(&world, Some(&labels), args.speed);
        write(path, &svg, "animated")?;
    }
    if let (Some(path), Some(log)) = (&args.decisions, log) {
        write(path, &log.csv(&world), "wrote the decisions to")?;
    }
    for ((m, path), percept) in states.iter().zip(&seen) {
        let percept = percept.as_ref().ok_or_else(|| {
            usage(format!(
                "robot {} decided nothing at step {}: the episode ended after {} steps",
                m.robot, m.step, out.steps
            ))
        })?;
        let rules = match &args.mix.mix {
            Some(mix) if is_other[m.robot] => &mix.file,
            _ => &args.file,
        };
        let comments = [
            format!(
                "Robot {}'s percept at step {} of {}, seed {}{noise}, as its rule engine saw it (srmc sim).",
                m.robot, m.step, scenario.name, args.seed
            ),
            format!(
                "`srmc explain {rules} --state {}` shows what the rules make of it.",
                path.display()
            ),
        ];
        let text = crate::state::to_toml(percept, &vocab, &comments);
        let done = format!("wrote robot {}'s state at step {} to", m.robot, m.step);
        write(path, &text, &done)?;
    }
    Ok(())
}

/// The rules `mix` puts robots on, with their strengths, if they can drive
/// the simulated robots and leave the team of `robots` one of its own.
fn mixed_in(
    mix: &Mix,
    robots: usize,
    color: Color,
) -> Result<(srm_runtime::Program, Vec<f64>), ExitCode> {
    let program = mix.program(color)?;
    if mix.robots >= robots {
        return Err(usage(format!(
            "--mix {}:{}: the team has {robots} robots, and the rules run need one",
            mix.file, mix.robots
        )));
    }
    let strengths = program.strengths().to_vec();
    Ok((program, strengths))
}

/// Refuses, before the episode, outputs that are inputs of the run, that
/// are in no folder, or that two flags name.
fn check_outputs(args: &Args, states: &[(Moment, PathBuf)]) -> Result<(), ExitCode> {
    let mut outputs: Vec<(&str, &Path)> = [
        ("--svg", &args.svg),
        ("--decisions", &args.decisions),
        ("--animate", &args.animate),
        ("--record", &args.record),
    ]
    .into_iter()
    .filter_map(|(flag, output)| Some((flag, output.as_deref()?)))
    .collect();
    outputs.extend(
        states
            .iter()
            .map(|(_, file)| ("--state-at", file.as_path())),
    );
    for (i, &(flag, output)) in outputs.iter().enumerate() {
        let mix = args.mix.mix.as_ref().map(|m| Path::new(&m.file));
        let mut inputs = (std::iter::once(Path::new(&args.file)))
            .chain(args.layout.as_deref())
            .chain(mix);
        if inputs.any(|input| crate::fsutil::same_file(input, output)) {
            return Err(usage(format!(
                "`{}` is an input of this run: give another `{flag} FILE`",
                output.display()
            )));
        }
        if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty())
            && !dir.is_dir()
        {
            return Err(usage(format!(
                "`{flag} {}`: no folder `{}`",
                output.display(),
                dir.display()
            )));
        }
        if let Some((other, _)) = outputs[..i].iter().find(|(_, o)| *o == output) {
            return Err(usage(format!(
                "{other} and {flag} name the same file `{}`",
                output.display()
            )));
        }
    }
    Ok(())
}

/// What the team achieved in the episode of `scenario` (`run`: its seed
/// and noise), on standard output.
fn print_outcome(scenario: &Scenario, out: &srm_sim::Outcome, dt: f64, run: &str) {
    println!(
        "{}, {run}: {} robots, {} targets",
        scenario.name,
        scenario.robots.len(),
        out.total
    );
    println!("cleared:  {} of {}", out.cleared, out.total);
    println!(
        "detected: {} of {} (cleared ones included)",
        out.detected, out.total
    );
    println!(
        "time:     {} of {} steps ({:.1} s simulated)",
        out.steps,
        out.t_max,
        out.steps as f64 * dt
    );
    println!(
        "reward:   {:.3} (baseline {:.2}: {})",
        out.reward,
        srm_sim::BASELINE,
        if out.reward > srm_sim::BASELINE {
            "above"
        } else {
            "not above"
        }
    );
}

/// What each robot did, a row each, on standard output; with `mixed`, the
/// robots mixed in marked.
fn print_parts(parts: &[srm_sim::RobotPart], mixed: Option<&[bool]>) {
    let marks = if mixed.is_some() { "  mixed in" } else { "" };
    println!("\nrobot  cleared  detected first  detected alone  difference reward{marks}");
    for (i, p) in parts.iter().enumerate() {
        let mark = match mixed {
            Some(m) if m[i] => "  yes",
            _ => "",
        };
        println!(
            "{i:>5}  {:>7}  {:>14}  {:>14}  {:>17.3}{mark}",
            p.cleared, p.first_detected, p.alone_detected, p.difference
        );
    }
}

/// Writes `text` to `path` atomically and says so ("drew `run.svg`"), or
/// the I/O error (exit code 2).
fn write(path: &Path, text: &str, done: &str) -> Result<(), ExitCode> {
    write_atomic(path, text.as_bytes()).map_err(|e| cannot_write(path, &e))?;
    eprintln!("{done} `{}`", path.display());
    Ok(())
}

/// Runs `world`'s episode with `inner` deciding, keeping the percepts of
/// `moments`.
fn capturing(
    world: &mut World,
    inner: &mut dyn srm_sim::Controller,
    moments: &[Moment],
) -> (srm_sim::Outcome, Vec<Option<srm_runtime::Percept>>) {
    let mut capture = Capture::new(inner, moments);
    let out = world.run_episode(&mut capture);
    (out, capture.seen)
}

/// Whether the run keeps every pose (for a drawing or the decisions).
fn traced(args: &Args) -> bool {
    args.svg.is_some() || args.decisions.is_some() || args.animate.is_some()
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: Args,
    }

    fn parse(flags: &[&str]) -> Result<Args, clap::Error> {
        let mut argv = vec!["srmc", "rules.srm", "--layout", "l.toml"];
        argv.extend(flags);
        Cli::try_parse_from(argv).map(|c| c.args)
    }

    #[test]
    fn counts_beyond_their_range_are_usage_errors_of_clap() {
        for flags in [
            ["--robots", "0"],
            ["--robots", "100000"],
            ["--targets", "0"],
            ["--targets", "1001"],
            ["--steps", "0"],
            ["--steps", "4294967295"],
            ["--steps", "1000001"],
        ] {
            let e = parse(&flags).err().expect("refused");
            assert_eq!(
                e.kind(),
                clap::error::ErrorKind::ValueValidation,
                "{flags:?}"
            );
            assert_eq!(e.exit_code(), 2, "{flags:?}");
            assert!(e.to_string().contains(flags[0]), "{e}");
        }
        let a = parse(&[
            "--robots",
            "1000",
            "--targets",
            "1000",
            "--steps",
            "1000000",
        ])
        .unwrap();
        assert_eq!((a.robots, a.targets, a.steps), (1000, 1000, 1_000_000));
    }

    #[test]
    fn a_drawing_or_recording_of_too_many_steps_is_refused_before_the_run() {
        for output in ["--svg", "--record"] {
            let a = parse(&["--robots", "1000", "--steps", "1000000", output, "x"]).unwrap();
            assert_eq!(scenario(&a).err(), Some(ExitCode::from(2)), "{output}");
        }
    }
}
