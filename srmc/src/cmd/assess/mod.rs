//! `srmc assess RULES.srm... --setup ID`: the paper's performance metric for
//! fixed rulebases: the reward of equation (2) over every scenario of a setup
//! and several seeds, as mean ± standard deviation. Several rulebases are
//! run on the same episodes and compared with the first by a paired t test
//! on scenario means (the unit of EXPERIMENTS.md: in the noiseless
//! simulator, seeds only redraw tie breaks). Folders of `srmc evolve --runs`
//! compare learning configurations instead, a learning run the unit
//! (`runs.rs`).

mod ablate;
mod json;
mod runs;

use std::path::Path;
use std::process::ExitCode;

use srm_compiler::vocab::Vocabulary;
use srm_learn::assess::{Summary, Usage, rewards};
use srm_learn::experiment::protocol::MAX_SEEDS;
use srm_learn::experiment::stats::{Alternative, paired};
use srm_learn::report::{GenerationRecord, configurations_curve_svg};
use srm_learn::sim_eval::SimEvaluator;
use srm_learn::strip_plot::{Column, strip_plot_svg};
use srm_runtime::Program;

use crate::cmd::check::{Color, Format};
use srm_compiler::check::Checked;

use crate::cmd::build::checked_rules;
use crate::learning::Failure;
use crate::mix_args::MixArgs;
use crate::noise_args::NoiseArgs;
use crate::program_file::{rulebase, simulated};
use crate::words;
use crate::world_files;

/// Score rulebases on a Table 1 setup: mean ± std of equation (2), and
/// each against the first on the same episodes.
#[derive(clap::Args)]
pub struct Args {
    /// The rule files (`-` reads standard input), or compiled `.srmb`s of the
    /// standard vocabulary; several are compared with the first. Or folders
    /// of `srmc evolve --runs N`, to compare learning configurations: every
    /// run's result on the same episodes, each folder over its runs, and
    /// each against the first, paired by seed.
    #[arg(required = true)]
    files: Vec<String>,
    /// The Table 1 setup: 1, 2, 3 (or 3-15 .. 3-35), 4a, 4b, 4c, 5a, 5b, 5c, 6;
    /// or a setup file (FILE.toml, as `srmc setup` writes).
    #[arg(long, default_value = "1")]
    setup: String,
    /// Episodes per scenario, each with its own random streams (seeds 1..=N),
    /// at most 10000 (as in an experiment protocol).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=MAX_SEEDS))]
    seeds: u64,
    #[command(flatten)]
    noise: NoiseArgs,
    #[command(flatten)]
    mix: MixArgs,
    /// Also print, per rule of each file, in how many robot-steps it fired
    /// and matched in these episodes (with `--mix`, of the robots running
    /// it): which rules carry the behaviour, and which never fire.
    #[arg(long)]
    usage: bool,
    /// Also score the rules with each one left out in turn, on the same
    /// episodes: what each rule contributes (one rule file, as written).
    #[arg(long)]
    ablate: bool,
    /// Also draw FILE.svg: a column per rulebase (or folder of runs), each
    /// of its scenario means (or runs' means) a circle, and its mean with
    /// the 95% confidence interval.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<std::path::PathBuf>,
    /// With folders of runs, also draw FILE.svg: each folder's learning
    /// curve, the mean best fitness per generation over its runs.
    #[arg(long, value_name = "FILE.svg")]
    curves: Option<std::path::PathBuf>,
    /// The report as text, or as one JSON object (every episode's reward,
    /// the statistics, and with `--usage` and `--ablate` their tables).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

/// The seed all assessments key their episodes under, apart from the
/// learner's streams.
pub const ASSESS_SEED: u64 = 0xA55E55;

pub fn run(args: Args) -> ExitCode {
    if args.files.iter().filter(|f| *f == "-").count() > 1 {
        eprintln!("error: standard input (`-`) can be read only once");
        return ExitCode::from(2);
    }
    if args.ablate && args.files.len() != 1 {
        eprintln!("error: --ablate takes one rule file, whose rules it leaves out in turn");
        return ExitCode::from(2);
    }
    let folders = args.files.iter().filter(|f| Path::new(f).is_dir()).count();
    if folders > 0 {
        return assess_runs(&args, folders);
    }
    if args.curves.is_some() {
        eprintln!(
            "error: --curves takes folders of `srmc evolve --runs`, whose runs' logs it draws"
        );
        return ExitCode::from(2);
    }
    let mut programs: Vec<Program> = Vec::with_capacity(args.files.len());
    let mut vocab = None;
    let mut ablated = None;
    if args.ablate {
        match ablatable(&args.files[0], args.color) {
            Ok((program, checked)) => {
                programs.push(program);
                vocab = Some(checked.vocab.clone());
                ablated = Some(checked.rules);
            }
            Err(code) => return code,
        }
    }
    for file in args.files.iter().skip(programs.len()) {
        match rulebase(file, args.color) {
            Ok((program, v)) => {
                programs.push(program);
                vocab.get_or_insert(v);
            }
            Err(code) => return code,
        }
    }
    let Some(vocab) = vocab else {
        return ExitCode::from(2);
    };
    let eval = match evaluator(&args, &vocab) {
        Ok(e) => e,
        Err(code) => return code,
    };
    let seeds: Vec<u64> = (1..=args.seeds).collect();
    let n = eval.n_scenarios();
    let runs = programs.len() + ablated.as_ref().map_or(0, Vec::len);
    let total = (runs * n * seeds.len()) as u64;
    let bar = crate::learning::episode_bar(total, "episodes", false);
    let (all, usages): (Vec<Vec<f64>>, Vec<Usage>) = programs
        .iter()
        .map(|p| rewards(&eval, n, p, p.strengths(), &seeds, &|| bar.inc(1)))
        .unzip();
    let without = ablated
        .as_ref()
        .map(|rules| ablate::without_each(rules, &vocab, &eval, &seeds, &|| bar.inc(1)));
    bar.finish_and_clear();
    let columns = (args.files.iter().zip(&all))
        .map(|(file, rewards)| (file, scenario_means(rewards, seeds.len())));
    if let Err(code) = plot(&args, columns, "scenario means") {
        return code;
    }
    if args.format == Format::Json {
        let report = json::report(&json::Assessed {
            setup: &args.setup,
            noise: args.noise.name(),
            scenarios: n,
            seeds: &seeds,
            files: &args.files,
            programs: &programs,
            rewards: &all,
            usages: &usages,
            usage: args.usage,
            without: without.as_deref(),
            mix: args.mix.mix.as_ref(),
        });
        println!("{report}");
        return ExitCode::SUCCESS;
    }
    let (setup, over) = (setup_name(&args), over(n, seeds.len()));
    if let [one] = &all[..] {
        for (k, chunk) in one.chunks(seeds.len()).enumerate() {
            println!("scenario {k}: {}", Summary::of(chunk));
        }
        println!("{setup}: reward {} {over}", Summary::of(one));
    } else {
        print!("{}", comparison(&args.files, &all, seeds.len()));
        println!("{setup}, every rulebase on the same episodes, {over}");
    }
    if args.usage {
        for ((file, program), usage) in args.files.iter().zip(&programs).zip(&usages) {
            let over = words::count(n * seeds.len(), "episode");
            print!("\n{}", usage_table(file, program, usage, &over));
        }
    }
    if let Some(without) = &without {
        let names: Vec<&str> = (0..programs[0].n_rules())
            .map(|r| programs[0].rule_name(r))
            .collect();
        let table = ablate::table(
            &args.files[0],
            &names,
            &all[0],
            without,
            &usages[0],
            seeds.len(),
        );
        print!("\n{table}");
    }
    ExitCode::SUCCESS
}

/// `srmc assess RUNS/...`: every run's result of each folder on the same
/// episodes, summarised per folder over its runs and compared with the
/// first (`runs.rs`).
fn assess_runs(args: &Args, folders: usize) -> ExitCode {
    if folders < args.files.len() {
        eprintln!("error: give rule files or folders of `srmc evolve --runs`, not both");
        return ExitCode::from(2);
    }
    if args.usage || args.ablate {
        eprintln!("error: --usage and --ablate take rule files, not folders of runs");
        return ExitCode::from(2);
    }
    let mut read = Vec::with_capacity(folders);
    for f in &args.files {
        match runs::read(f, args.color) {
            Ok(folder) => read.push(folder),
            Err(code) => return code,
        }
    }
    if let Err(code) = curves(args, &read) {
        return code;
    }
    let eval = match evaluator(args, &srm_compiler::check::standard_vocabulary()) {
        Ok(e) => e,
        Err(code) => return code,
    };
    let seeds: Vec<u64> = (1..=args.seeds).collect();
    let n = eval.n_scenarios();
    let total: usize = read.iter().map(|f| f.runs.len() * n * seeds.len()).sum();
    let bar = crate::learning::episode_bar(total as u64, "episodes", false);
    let rewards: Vec<Vec<Vec<f64>>> = (read.iter())
        .map(|f| {
            (f.runs.iter())
                .map(|(_, p)| rewards(&eval, n, p, p.strengths(), &seeds, &|| bar.inc(1)).0)
                .collect()
        })
        .collect();
    bar.finish_and_clear();
    let means: Vec<Vec<f64>> = (rewards.iter())
        .map(|f| f.iter().map(|r| Summary::of(r).mean).collect())
        .collect();
    let columns = args.files.iter().zip(means.iter().cloned());
    if let Err(code) = plot(args, columns, "runs (a run's mean reward)") {
        return code;
    }
    if args.format == Format::Json {
        let report = json::runs_report(args, &read, &rewards, &means, n, &seeds);
        println!("{report}");
        return ExitCode::SUCCESS;
    }
    print!("{}", runs::table(&read, &means));
    println!(
        "{}, every run's result on the same episodes, its mean reward {}",
        setup_name(args),
        over(n, seeds.len())
    );
    ExitCode::SUCCESS
}

/// With `--plot`, draws `columns` (a label and its values, each one
/// `what`) to its file; a file that cannot be written is the exit code.
fn plot<'a>(
    args: &Args,
    columns: impl Iterator<Item = (&'a String, Vec<f64>)>,
    what: &str,
) -> Result<(), ExitCode> {
    let Some(path) = &args.plot else {
        return Ok(());
    };
    let columns: Vec<Column> = columns
        .map(|(label, values)| Column {
            label: label.clone(),
            values,
        })
        .collect();
    let title = format!("{}, on the same episodes", setup_name(args));
    let svg = strip_plot_svg(&columns, srm_sim::BASELINE, &title, what);
    crate::learning::write(path, svg.as_bytes()).map_err(Failure::exit)
}

/// With `--curves`, draws each folder's learning curve over its runs to
/// its file; a checkpoint that cannot be read or a file that cannot be
/// written is the exit code.
fn curves(args: &Args, folders: &[runs::Folder]) -> Result<(), ExitCode> {
    let Some(path) = &args.curves else {
        return Ok(());
    };
    let logs: Vec<Vec<Vec<GenerationRecord>>> =
        folders.iter().map(runs::logs).collect::<Result<_, _>>()?;
    let configurations: Vec<(String, Vec<&[GenerationRecord]>)> = (folders.iter().zip(&logs))
        .map(|(f, l)| (f.name.clone(), l.iter().map(Vec::as_slice).collect()))
        .collect();
    let title = "learning curves: the mean best fitness of each folder's runs";
    let svg = configurations_curve_svg(&configurations, srm_sim::BASELINE, title);
    crate::learning::write(path, svg.as_bytes()).map_err(Failure::exit)
}

/// The evaluator of `args`' setup, noise and mix; errors reported, the
/// error is the exit code.
fn evaluator(args: &Args, vocab: &Vocabulary) -> Result<SimEvaluator, ExitCode> {
    let setup = match world_files::setup(&args.setup, Path::new("")) {
        Ok(s) => s,
        Err(f) => return Err(f.report(args.color)),
    };
    let eval = SimEvaluator::from_setups(&[setup], None, args.noise.config(), ASSESS_SEED, vocab)
        .map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })?;
    args.mix.apply(eval, args.color)
}

/// `setup 1 with noise, 3 robots of each team running old.srm`.
fn setup_name(args: &Args) -> String {
    format!(
        "setup {}{}{}",
        args.setup,
        (args.noise.name()).map_or(String::new(), |n| format!(" with {n}")),
        args.mix.suffix()
    )
}

/// `over 6 scenarios x 5 seeds`.
fn over(scenarios: usize, seeds: usize) -> String {
    format!(
        "over {} x {}",
        words::count(scenarios, "scenario"),
        words::count(seeds, "seed")
    )
}

/// The program of rule file `file` for the simulated robots, and its
/// checked rules to leave out in turn; diagnostics reported, the error is
/// the exit code.
fn ablatable(file: &str, color: Color) -> Result<(Program, Checked), ExitCode> {
    let (source, checked) = checked_rules(file, color)?;
    let program = simulated(&source, &checked, color)?;
    Ok((program, checked))
}

/// The mean reward per scenario of `rewards` (scenario-major, `per` seeds
/// per scenario).
fn scenario_means(rewards: &[f64], per: usize) -> Vec<f64> {
    rewards.chunks(per).map(|c| Summary::of(c).mean).collect()
}

/// Per rule, in file order: its strength, the robot-steps (in `over`: "3
/// episodes") in which it fired (and its share of all firings) and in which
/// it matched; then how many never fired or matched.
pub fn usage_table(file: &str, program: &Program, usage: &Usage, over: &str) -> String {
    let count = |v: &[u64], r: usize| v.get(r).copied().unwrap_or(0);
    let all_fired: u64 = usage.fired.iter().sum();
    let mut out = format!(
        "rules of `{file}`, robot-steps in {over}:\n{:>8}  {:>9}  {:>6}  {:>9}  rule\n",
        "strength", "fired", "share", "matched"
    );
    let (mut never_fired, mut never_matched) = (0, 0);
    for r in 0..program.n_rules() {
        let (fired, matched) = (count(&usage.fired, r), count(&usage.active, r));
        never_fired += (fired == 0) as usize;
        never_matched += (matched == 0) as usize;
        let share = if all_fired == 0 {
            0.0
        } else {
            100.0 * fired as f64 / all_fired as f64
        };
        let note = match (fired, matched) {
            (_, 0) => "  (never matched)",
            (0, _) => "  (never fired: a stronger rule always won)",
            _ => "",
        };
        out.push_str(&format!(
            "{:>8}  {fired:>9}  {share:>5.1}%  {matched:>9}  {}{note}\n",
            format!("{:.3}", program.strengths()[r]),
            program.rule_name(r)
        ));
    }
    out.push_str(&format!(
        "{never_fired} of {} rules never fired, {never_matched} never matched\n",
        program.n_rules()
    ));
    out
}

/// The rewards of several rulebases (`all[i]`, scenario-major, `per`
/// seeds per scenario) side by side: per scenario, then in all, then each
/// against the first.
pub fn comparison(files: &[String], all: &[Vec<f64>], per: usize) -> String {
    let means: Vec<Vec<f64>> = all.iter().map(|r| scenario_means(r, per)).collect();
    let summaries: Vec<String> = all.iter().map(|r| Summary::of(r).to_string()).collect();
    let width = files
        .iter()
        .map(|f| f.chars().count())
        .max()
        .unwrap_or(0)
        .max(5);
    let reward = summaries
        .iter()
        .map(|s| s.chars().count())
        .max()
        .unwrap_or(0);
    let mut out = format!("{:<width$}  {:<reward$}", "rules", "reward");
    for k in 0..means[0].len() {
        out.push_str(&format!("  {:>10}", format!("scenario {k}")));
    }
    out.push('\n');
    for ((file, summary), m) in files.iter().zip(&summaries).zip(&means) {
        out.push_str(&format!("{file:<width$}  {summary:<reward$}"));
        for x in m {
            out.push_str(&format!("  {x:>10.3}"));
        }
        out.push('\n');
    }
    for (file, m) in files.iter().zip(&means).skip(1) {
        let diff = Summary::of(m).mean - Summary::of(&means[0]).mean;
        out.push_str(&format!("{file} - {}: {diff:+.3}", files[0]));
        match paired(m, &means[0], Alternative::TwoSided) {
            Some(t) => out.push_str(&format!(
                " (paired t test on the {} scenario means: {}, 95% CI ±{:.3})\n",
                m.len(),
                t.describe(),
                t.ci95
            )),
            None => out.push_str(" (one scenario: no test)\n"),
        }
    }
    out
}
