//! `srmc evolve [CONFIG]`: Algorithm LearnRules on a setup, with a progress
//! bar, a checkpoint after every generation, `--resume`, and the outputs: the
//! best rulebase as formatted `.srm`, a per-generation CSV log and a
//! learning-curve SVG.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};
use srm_learn::checkpoint::Checkpoint;
use srm_learn::config::{Config, DEFAULT_TOML};
use srm_learn::learn_rules::{Learner, Progress};
use srm_learn::report;

use crate::fsutil::write_atomic;

/// Evolve a rulebase (the paper's GA + RL) and print the best one.
#[derive(clap::Args)]
pub struct Args {
    /// The learning configuration (TOML); the paper's setup 1 defaults when omitted.
    config: Option<PathBuf>,
    /// Where the checkpoint, best.srm, log.csv and curve.svg go.
    #[arg(long, default_value = "srm-out")]
    out: PathBuf,
    /// Continue the run whose checkpoint is in the output folder.
    #[arg(long)]
    resume: bool,
    /// Start afresh even if the output folder holds a checkpoint (it is replaced).
    #[arg(long, conflicts_with = "resume")]
    fresh: bool,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar and no per-generation lines.
    #[arg(long, short)]
    quiet: bool,
}

const CHECKPOINT: &str = "checkpoint.srmck";

pub fn run(args: Args) -> ExitCode {
    match evolve(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
        Err(Failure::Io(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}

enum Failure {
    /// The configuration or a checkpoint is wrong.
    Input(String),
    /// Reading or writing failed.
    Io(String),
}

fn evolve(args: &Args) -> Result<(), Failure> {
    let (name, src) = match &args.config {
        Some(p) => (
            p.display().to_string(),
            std::fs::read_to_string(p)
                .map_err(|e| Failure::Io(format!("cannot read {}: {e}", p.display())))?,
        ),
        None => (
            "<default setup 1 config>".to_string(),
            DEFAULT_TOML.to_string(),
        ),
    };
    let setups = srm_learn::sim_eval::setup_catalogue();
    let known: Vec<(&str, usize)> = setups.iter().map(|(id, n)| (id.as_str(), *n)).collect();
    let config = Config::parse(&src, &known).map_err(|e| Failure::Input(e.display(&name, &src)))?;
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build_global()
            .map_err(|e| Failure::Io(format!("cannot start {n} threads: {e}")))?;
    }

    let vocab = srm_compiler::check::standard_vocabulary();
    let apriori = srm_learn::apriori_rules().map_err(Failure::Input)?;
    let evaluator =
        srm_learn::sim_eval::SimEvaluator::new(&config, &vocab).map_err(Failure::Input)?;
    let learner = Learner {
        config: &config,
        vocab: vocab.clone(),
        apriori: &apriori,
        evaluator: &evaluator,
    };

    std::fs::create_dir_all(&args.out)
        .map_err(|e| Failure::Io(format!("cannot create {}: {e}", args.out.display())))?;
    let ckpt_path = args.out.join(CHECKPOINT);
    let state = start_state(&learner, &config, &ckpt_path, args)?;

    let bar = progress_bar(&learner, &state, args.quiet);
    let on_progress = |p: Progress| match p {
        Progress::Episode => bar.inc(1),
        Progress::Generation {
            generation,
            best,
            mean,
        } => {
            let line = format!(
                "generation {generation}/{}: best {best:.4}, mean {mean:.4}",
                config.ga.generations
            );
            bar.set_message(format!(
                "gen {generation}/{} best {best:.3}",
                config.ga.generations
            ));
            if !args.quiet {
                bar.println(line);
            }
        }
    };
    let mut save = |cp: &Checkpoint| {
        write_atomic(&ckpt_path, &cp.to_bytes())
            .map_err(|e| Failure::Io(format!("cannot write {}: {e}", ckpt_path.display())))
    };
    let state = learner.run(state, &on_progress, &mut save)?;
    bar.finish_and_clear();
    write_outputs(&args.out, &state, &config, &name)
}

/// A fresh start, or the checkpoint to resume; refuses to overwrite a
/// previous run's checkpoint unless told to.
fn start_state(
    learner: &Learner,
    config: &Config,
    path: &Path,
    args: &Args,
) -> Result<Checkpoint, Failure> {
    if args.resume {
        let bytes = std::fs::read(path).map_err(|e| {
            Failure::Io(format!(
                "cannot resume: cannot read {}: {e}",
                path.display()
            ))
        })?;
        return Checkpoint::from_bytes(&bytes, config.fingerprint())
            .map_err(|e| Failure::Input(format!("cannot resume from {}: {e}", path.display())));
    }
    if path.exists() && !args.fresh {
        return Err(Failure::Input(format!(
            "{} holds the checkpoint of an earlier run: pass --resume to continue it, \
             or --fresh to start over",
            path.display()
        )));
    }
    learner
        .initial()
        .map_err(|e| Failure::Input(format!("the a priori rules do not check: {e}")))
}

/// The progress bar of a learning run, over its episodes, starting where `state` is.
pub(crate) fn progress_bar(learner: &Learner, state: &Checkpoint, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let done: usize = (1..=state.generation)
        .map(|g| learner.episodes_in_generation(g))
        .sum();
    let bar = ProgressBar::new(learner.total_episodes() as u64);
    bar.set_position(done as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} episodes  {msg}  ETA {eta}",
        )
        .expect("a valid template"),
    );
    bar
}

/// Writes best.srm, log.csv and curve.svg, and prints the best rulebase.
fn write_outputs(
    out: &Path,
    state: &Checkpoint,
    config: &Config,
    name: &str,
) -> Result<(), Failure> {
    let Some((best, generation)) = &state.best else {
        return Err(Failure::Input("no generation was completed".to_string()));
    };
    let header = vec![
        format!(
            "Evolved by srmc evolve from {name}: setup {}, seed {}.",
            config.setup, config.seed
        ),
        format!(
            "Best of {} generations: generation {generation}, fitness {:.4} (mean reward of equation (2) over {} scenario{}).",
            state.generation,
            best.fitness.unwrap_or(0.0),
            config.scenarios.len(),
            if config.scenarios.len() == 1 { "" } else { "s" }
        ),
        "Rules by strength; counts are from that fitness evaluation.".to_string(),
    ];
    let text = best.to_srm(&header);
    let files = [
        ("best.srm", text.clone()),
        ("log.csv", report::to_csv(&state.log)),
        (
            "curve.svg",
            report::learning_curve_svg(
                &state.log,
                srm_sim::BASELINE,
                &format!("srmc evolve: setup {}, seed {}", config.setup, config.seed),
            ),
        ),
    ];
    for (file, content) in files {
        let path = out.join(file);
        write_atomic(&path, content.as_bytes())
            .map_err(|e| Failure::Io(format!("cannot write {}: {e}", path.display())))?;
    }
    print!("{text}");
    Ok(())
}
