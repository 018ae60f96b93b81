//! `srmc sim RULES.srm --setup N --scenario K --seed S`: run one episode of
//! a Table 1 scenario (or of a scenario generated on any layout file) with a
//! rulebase, print what the team achieved, and optionally draw it as SVG.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::render;
use srm_sim::{Layout, NoiseConfig, RuleController, Scenario, SimConfig, SimError, World};

use crate::cmd::check::Color;
use crate::fsutil::write_atomic;
use crate::program_file::rulebase;

/// Run one simulated episode with a rulebase and report the reward.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file (`-` reads standard input), or a compiled `.srmb` of
    /// the standard vocabulary.
    file: String,
    /// The Table 1 setup: 1, 2, 3-15 .. 3-35, 4a, 4b, 4c, 5a, 5b, 5c, 6.
    #[arg(long, default_value = "1", conflicts_with = "layout")]
    setup: String,
    /// The scenario of the setup, from 1.
    #[arg(long, default_value_t = 1, conflicts_with = "layout")]
    scenario: usize,
    /// The seed of the episode's random streams (and, with `--layout`, of
    /// the generated scenario).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// A layout file to run on instead of a setup: robots start in its `S`
    /// cells and targets are placed at random, from the seed.
    #[arg(long, value_name = "FILE")]
    layout: Option<PathBuf>,
    /// With `--layout`: how many robots.
    #[arg(long, default_value_t = 10, requires = "layout")]
    robots: usize,
    /// With `--layout`: how many targets.
    #[arg(long, default_value_t = 10, requires = "layout")]
    targets: usize,
    /// With `--layout`: the most steps (t_max).
    #[arg(long, default_value_t = 1000, requires = "layout")]
    steps: usize,
    /// Turn on the noise model (the stand-in for real hardware).
    #[arg(long)]
    noise: bool,
    /// Draw the floor plan, start poses, trajectories and targets to FILE.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

/// An unknown setup is a usage error (2).
fn sim_error(e: &SimError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(2)
}

/// The layout file at `path`; a problem in it is bad input (1), shown as a
/// coded diagnostic, one that cannot be read an I/O error (2).
fn layout(path: &Path, color: Color) -> Result<Layout, ExitCode> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        eprintln!("error: cannot read the layout {name}: {e}");
        ExitCode::from(2)
    })?;
    srm_sim::parse_layout(&name, &text).map_err(|e| {
        let code = if e.syntax {
            Code::LayoutSyntax
        } else {
            Code::LayoutInvalid
        };
        let clamp = |s: &std::ops::Range<usize>| s.start.min(text.len())..s.end.min(text.len());
        let span = clamp(&e.span.clone().unwrap_or(0..0));
        let diagnostic = e.also.iter().fold(
            Diagnostic::new(code, e.message).primary(span, "here"),
            |d, also| d.secondary(clamp(also), "and here"),
        );
        let report = render::to_text(&[diagnostic], &name, &text, color.enabled());
        let _ = std::io::stderr().lock().write_all(report.as_bytes());
        ExitCode::from(1)
    })
}

fn scenario(args: &Args) -> Result<Scenario, ExitCode> {
    if let Some(path) = &args.layout {
        let layout = layout(path, args.color)?;
        if args.robots == 0 || args.targets == 0 || args.steps == 0 {
            eprintln!("error: --robots, --targets and --steps must be at least 1");
            return Err(ExitCode::from(2));
        }
        return srm_sim::generate::scenario(
            Arc::new(layout),
            args.robots,
            args.targets,
            args.steps,
            args.seed,
        )
        .map_err(|e| {
            eprintln!("error: {}: {e}", path.display());
            ExitCode::from(1)
        });
    }
    let setup = srm_sim::builtin_setup(&args.setup).map_err(|e| sim_error(&e))?;
    let n = setup.scenarios.len();
    match args
        .scenario
        .checked_sub(1)
        .and_then(|k| setup.scenarios.get(k))
    {
        Some(s) => Ok(s.clone()),
        None => {
            eprintln!(
                "error: setup {} has scenarios 1 to {n}, not {}",
                setup.id, args.scenario
            );
            Err(ExitCode::from(2))
        }
    }
}

pub fn run(args: Args) -> ExitCode {
    let (program, _) = match rulebase(&args.file, args.color) {
        Ok(r) => r,
        Err(code) => return code,
    };
    let scenario = match scenario(&args) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let strengths = program.strengths().to_vec();
    let mut controller = match RuleController::new(&program, &strengths, scenario.robots.len()) {
        Ok(c) => c,
        Err(e) => {
            let name = if args.file == "-" {
                "<stdin>"
            } else {
                &args.file
            };
            eprintln!("error: `{name}` cannot drive the simulated robots: {e}");
            return ExitCode::from(1);
        }
    };
    let config = SimConfig {
        noise: args.noise.then(NoiseConfig::default),
        trace: args.svg.is_some(),
        ..SimConfig::default()
    };
    let mut world = World::new(&scenario, &config);
    world.reset(args.seed, 0);
    let out = world.run_episode(&mut controller);
    println!(
        "{}, seed {}{}: {} robots, {} targets",
        scenario.name,
        args.seed,
        if args.noise { ", noise on" } else { "" },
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
        out.steps as f64 * config.dt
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
    if let Some(path) = &args.svg {
        if let Err(e) = write_atomic(path, srm_sim::svg::render(&world).as_bytes()) {
            eprintln!("error: cannot write `{}`: {e}", path.display());
            return ExitCode::from(2);
        }
        eprintln!("drew `{}`", path.display());
    }
    ExitCode::SUCCESS
}
