//! `srmc evolve [CONFIG]`: Algorithm LearnRules on a setup, with a progress
//! bar, a checkpoint after every generation, `--resume`, and the outputs: the
//! best rulebase as formatted `.srm`, a per-generation CSV log and a
//! learning-curve SVG. With `--runs N`, N independent runs, each in its own
//! folder, and the best of their results (`runs.rs`).

mod runs;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use indicatif::MultiProgress;
use srm_compiler::vocab::Vocabulary;
use srm_learn::checkpoint::{Checkpoint, CheckpointError};
use srm_learn::config::{Config, DEFAULT_TOML, MAX_GENERATIONS};
use srm_learn::expectations::Expectations;
use srm_learn::learn_rules::Learner;
use srm_learn::sim_eval::SimEvaluator;

use crate::learning::{self, Failure, checkpoint_failure, io};
use crate::rule_file::RuleFile;

/// Evolve a rulebase (the paper's GA + RL) and print the best one.
#[derive(clap::Args)]
pub struct Args {
    /// The learning configuration (TOML); the paper's setup 1 defaults when omitted.
    config: Option<PathBuf>,
    /// The master seed, instead of the configuration's `seed`: one
    /// configuration, several independent runs (`--seed 2 --out run2`); a
    /// run resumes only with the same `--seed`.
    #[arg(long)]
    seed: Option<u64>,
    /// Generations, instead of the configuration's `ga.generations`; with
    /// --resume, a finished run of fewer generations continues to this many,
    /// ending exactly as a run of this many from the start.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=MAX_GENERATIONS as u64))]
    generations: Option<u64>,
    /// Independent runs, 1 to 64, of seeds SEED, SEED + 1, ..., one after
    /// another (or `--jobs` at a time), each in its own folder `seed-S` of
    /// the output folder (as `--seed S` would make it); the result is the
    /// best of theirs on fresh episodes. Finished runs are reused, so a
    /// larger count adds runs.
    #[arg(long, default_value_t = 1, value_parser = runs::runs_arg())]
    runs: u16,
    /// With --runs, how many runs go side by side, 1 to 64 (default 1, one
    /// after another): on a machine with more cores than the population
    /// (10 rulebases by default), side by side keeps them busy. Results do
    /// not depend on it.
    #[arg(long, default_value_t = 1, value_parser = runs::runs_arg(), requires = "runs")]
    jobs: u16,
    /// Where the checkpoint, best.srm, log.csv and curve.svg go.
    #[arg(long, default_value = "srm-out")]
    out: PathBuf,
    /// Continue the run whose checkpoint is in the output folder.
    #[arg(long)]
    resume: bool,
    /// Start afresh even if the output folder holds a checkpoint (it is replaced).
    #[arg(long, conflicts_with = "resume")]
    fresh: bool,
    /// Worker threads, 1 to 256 (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = learning::threads_arg())]
    threads: Option<u16>,
    /// No progress bar and no per-generation lines.
    #[arg(long, short)]
    quiet: bool,
}

const CHECKPOINT: &str = "checkpoint.srmck";

pub fn run(args: Args) -> ExitCode {
    match evolve(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => f.exit(),
    }
}

/// What every run of one `srmc evolve` shares.
struct Context<'a> {
    args: &'a Args,
    /// How the configuration is named in the outputs.
    name: String,
    /// Its folder, which the files it names are relative to.
    dir: PathBuf,
    /// The configuration, with `--seed` applied: run 0's.
    config: Config,
    apriori: RuleFile,
    /// The rules `[mix]` puts robots on.
    mixed_in: Option<srm_runtime::Program>,
    /// The expectations the result should meet, and how their file is named.
    expects: (Expectations, String),
    vocab: std::sync::Arc<Vocabulary>,
}

fn evolve(args: &Args) -> Result<(), Failure> {
    let (name, src) = match &args.config {
        Some(p) => (p.display().to_string(), learning::read_config(p)?),
        None => (
            "<default setup 1 config>".to_string(),
            DEFAULT_TOML.to_string(),
        ),
    };
    let dir = args
        .config
        .as_deref()
        .and_then(Path::parent)
        .unwrap_or(Path::new(""))
        .to_path_buf();
    let mut config = learning::parse_config(&src, &name, &dir)?;
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    if let Some(generations) = args.generations {
        config.ga.generations = generations as usize;
    }
    learning::start_threads(args.threads)?;

    let apriori = crate::rule_file::apriori(&config, &dir, &name, &src)?;
    let expects = crate::rule_file::expectations(&config, &dir, &name, &src)?;
    let mixed_in = crate::rule_file::mix(&config, &dir, &name, &src)?;
    let cx = Context {
        args,
        name,
        dir,
        config,
        apriori,
        mixed_in,
        expects,
        vocab: srm_compiler::check::standard_vocabulary(),
    };
    if args.runs > 1 {
        return runs::evolve(&cx, args.runs.into());
    }
    let state = one_run(&cx, &cx.config, &args.out, "", None)?;
    print!("{}", outputs(&cx, &cx.config, &state)?.best);
    Ok(())
}

/// The learner of `config` (its evaluator made by the caller).
fn learner<'a>(cx: &'a Context, config: &'a Config, evaluator: &'a SimEvaluator) -> Learner<'a> {
    Learner {
        config,
        vocab: cx.vocab.clone(),
        apriori: &cx.apriori.rules,
        expects: &cx.expects.0,
        evaluator,
    }
}

/// One run of LearnRules under `config` in folder `out`: started, resumed
/// or reused as the flags say, its outputs written after every generation;
/// its last state. `label` heads its progress lines; `bars` holds its
/// progress bar when runs go side by side.
fn one_run(
    cx: &Context,
    config: &Config,
    out: &Path,
    label: &str,
    bars: Option<&MultiProgress>,
) -> Result<Checkpoint, Failure> {
    let evaluator = learning::evaluator(config, &cx.dir, &cx.vocab, cx.mixed_in.as_ref())?;
    let learner = learner(cx, config, &evaluator);
    std::fs::create_dir_all(out).map_err(|e| io("create", out, e))?;
    let ckpt_path = out.join(CHECKPOINT);
    let args = cx.args;
    if !(args.fresh || args.resume || ckpt_path.exists()) {
        refuse_foreign_outputs(out)?;
    }
    let state = start_state(&learner, &ckpt_path, args)?;
    // After every generation, so that an interrupted run leaves its best so far.
    let write_outputs = |state: &Checkpoint| {
        let out_files = outputs(cx, config, state)?;
        for (file, text) in
            OUTPUTS
                .into_iter()
                .zip([&out_files.best, &out_files.log, &out_files.curve])
        {
            learning::write(&out.join(file), text.as_bytes())?;
        }
        Ok(())
    };
    let state = learning::run(
        &learner,
        state,
        &ckpt_path,
        args.quiet,
        label,
        bars,
        &write_outputs,
    )?;
    write_outputs(&state)?;
    Ok(state)
}

/// The outputs of a run of `config` at `state`.
fn outputs(
    cx: &Context,
    config: &Config,
    state: &Checkpoint,
) -> Result<learning::Outputs, Failure> {
    learning::outputs(
        state,
        config,
        &cx.expects,
        &format!("Evolved by srmc evolve from {}", cx.name),
        &format!(
            "srmc evolve: {}, seed {}",
            config.setup_label(),
            config.seed
        ),
    )
}

/// The checkpoint in `bytes` to resume under `learner`'s configuration: a
/// run of it, or a finished run of it with fewer generations, to continue
/// to its generations (`Learner::extended`).
fn resumable(learner: &Learner, bytes: &[u8]) -> Result<Checkpoint, CheckpointError> {
    match Checkpoint::from_bytes(bytes, learner.fingerprint()) {
        Err(e @ CheckpointError::Foreign { found, .. }) => Checkpoint::from_bytes(bytes, found)
            .ok()
            .and_then(|shorter| learner.extended(shorter))
            .ok_or(e),
        read => read,
    }
}

/// The files a run writes besides its checkpoint.
const OUTPUTS: [&str; 3] = ["best.srm", "log.csv", "curve.svg"];

/// Refuses to write over outputs in `out` that no checkpoint accounts for:
/// they are not a run's (or its checkpoint was removed), and may be the
/// user's own.
fn refuse_foreign_outputs(out: &Path) -> Result<(), Failure> {
    let found: Vec<&str> = OUTPUTS
        .into_iter()
        .filter(|f| out.join(f).exists())
        .collect();
    if found.is_empty() {
        return Ok(());
    }
    Err(Failure::Input(format!(
        "{} holds {} but no checkpoint: pass --fresh to write over it, or choose another --out",
        out.display(),
        found.join(", ")
    )))
}

/// A fresh start, or the checkpoint to resume. Without `--resume` or
/// `--fresh`, a finished run of the same configuration is reused (running it
/// again would give the same bytes), and any other checkpoint is refused
/// rather than overwritten: an unfinished one with a hint to resume it, a
/// damaged or foreign one with its diagnostic.
fn start_state(learner: &Learner, path: &Path, args: &Args) -> Result<Checkpoint, Failure> {
    // Of several runs, those not started yet start with `--resume` too.
    let not_started = args.runs > 1 && !path.exists();
    if args.resume && !not_started {
        let bytes = crate::fsutil::read(path).map_err(|e| io("resume: cannot read", path, e))?;
        return resumable(learner, &bytes)
            .map_err(|e| checkpoint_failure(path, &bytes, &e, "resume"));
    }
    if path.exists() && !args.fresh {
        // One that cannot be resumed either says so (E707, E708).
        let bytes = crate::fsutil::read(path).map_err(|e| io("read", path, e))?;
        let earlier = match Checkpoint::from_bytes(&bytes, learner.fingerprint()) {
            Err(CheckpointError::Foreign { .. }) if resumable(learner, &bytes).is_ok() => {
                return Err(Failure::Input(format!(
                    "{} holds this configuration's finished run of fewer generations: pass \
                     --resume to continue it to {}, or --fresh to start over",
                    path.display(),
                    learner.config.ga.generations
                )));
            }
            earlier => {
                earlier.map_err(|e| checkpoint_failure(path, &bytes, &e, "reuse or resume"))?
            }
        };
        if !earlier.finished(learner.config) {
            return Err(Failure::Input(format!(
                "{} holds this configuration's unfinished run: pass --resume to continue it, \
                 or --fresh to start over",
                path.display()
            )));
        }
        if !args.quiet {
            eprintln!(
                "{} holds this configuration's finished run: its result is reused \
                 (--fresh runs it again)",
                path.display()
            );
        }
        return Ok(earlier);
    }
    learner
        .initial()
        .map_err(|e| Failure::Input(format!("the a priori rules do not check: {e}")))
}
