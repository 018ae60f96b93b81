//! What `srmc evolve` and `srmc experiment` share: their failures, running
//! LearnRules with a progress bar and a checkpoint after every generation,
//! and the files a learning run leaves.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::render;
use srm_compiler::verify::Verdict;
use srm_compiler::vocab::Vocabulary;
use srm_learn::checkpoint::{Checkpoint, CheckpointError};
use srm_learn::config::{Config, ConfigError, SetupCounts};
use srm_learn::expectations::Expectations;
use srm_learn::learn_rules::{Learner, Progress};
use srm_learn::rulebase::Rulebase;
use srm_learn::sim_eval::SimEvaluator;
use srm_runtime::Program;

use crate::byte_view::{Field, Shown, View};
use crate::cmd::check::Color;
use crate::fsutil::{TextError, write_atomic};
use crate::world_files;

/// Why a command stopped.
pub enum Failure {
    /// A configuration, a checkpoint or a job file is wrong, or work is
    /// missing (exit code 1).
    Input(String),
    /// Reading or writing failed (exit code 2).
    Io(String),
    /// Diagnostics of an input, rendered (exit code 1).
    Report(String),
    /// Diagnostics already reported on standard error; the exit code.
    Reported(ExitCode),
}

impl Failure {
    /// Reports the failure on standard error and gives its exit code.
    pub fn exit(self) -> ExitCode {
        let (msg, code) = match self {
            Failure::Input(m) => (m, 1),
            Failure::Io(m) => (m, 2),
            Failure::Report(text) => {
                let _ = std::io::stderr().lock().write_all(text.as_bytes());
                return ExitCode::from(1);
            }
            Failure::Reported(code) => return code,
        };
        eprintln!("error: {msg}");
        ExitCode::from(code)
    }
}

/// The most worker threads `--threads` takes.
const MAX_THREADS: i64 = 256;

/// `--threads`: 1 to [`MAX_THREADS`].
pub fn threads_arg() -> clap::builder::RangedI64ValueParser<u16> {
    clap::value_parser!(u16).range(1..=MAX_THREADS)
}

/// Starts `threads` worker threads for the parallel evaluation, or one per
/// core if not given.
pub fn start_threads(threads: Option<u16>) -> Result<(), Failure> {
    let Some(n) = threads else {
        return Ok(());
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(n.into())
        .build_global()
        .map_err(|e| Failure::Io(format!("cannot start {n} threads: {e}")))
}

/// The errors of configuration file `name` (text `src`) as coded
/// diagnostics, in the order of the file: `E801` where it is not TOML, a key
/// is unknown or a value has the wrong type, `E802` for a value not allowed.
pub fn config_failure(errors: &[ConfigError], name: &str, src: &str) -> Failure {
    let mut diagnostics: Vec<Diagnostic> = errors
        .iter()
        .map(|e| {
            // toml may point just past the end, at the end of the file.
            let span = e.span.clone().unwrap_or(0..0);
            let span = span.start.min(src.len())..span.end.min(src.len());
            if e.key.is_empty() {
                Diagnostic::new(Code::ConfigSyntax, e.message.clone()).primary(span, "here")
            } else {
                Diagnostic::new(Code::ConfigValue, format!("`{}`: {}", e.key, e.message))
                    .primary(span, "this value")
            }
        })
        .collect();
    diagnostics.sort_by_key(|d| d.labels[0].span.start);
    Failure::Report(render::to_text(
        &diagnostics,
        name,
        src,
        Color::Auto.enabled(),
    ))
}

/// Reads learning configuration `src` (named `name` in messages): every
/// error at once, as [`config_failure`]. Setup files it names are relative
/// to `dir`; one that cannot be used is an `E802` on its name.
pub fn parse_config(src: &str, name: &str, dir: &Path) -> Result<Config, Failure> {
    Config::parse(src, &setup_counts(dir)).map_err(|e| config_failure(&e, name, src))
}

/// What the setups a configuration in `dir` names hold: the built-in ones,
/// and setup files relative to `dir`, read (a file that cannot be used is
/// the message of an `E802` on its name).
pub fn setup_counts(dir: &Path) -> impl Fn(&str) -> Result<usize, String> + '_ {
    let builtin = srm_learn::sim_eval::setup_catalogue();
    move |setup: &str| {
        if world_files::is_file(setup) {
            world_files::setup(setup, dir)
                .map(|s| s.scenarios.len())
                .map_err(|f| format!("cannot use this setup file: {}", f.summary()))
        } else {
            let known: Vec<(&str, usize)> =
                builtin.iter().map(|(id, n)| (id.as_str(), *n)).collect();
            known[..].scenarios(setup)
        }
    }
}

/// The simulator's evaluator for `config`, read by [`parse_config`] from a
/// file in `dir`, with its `[mix]` robots on `mixed_in` (as
/// [`crate::rule_file::mix`] reads them).
pub fn evaluator(
    config: &Config,
    dir: &Path,
    vocab: &Vocabulary,
    mixed_in: Option<&Program>,
) -> Result<SimEvaluator, Failure> {
    let load = |setup: &str| world_files::setup(setup, dir).map_err(|f| f.summary());
    let evaluator = SimEvaluator::new(config, &load, vocab).map_err(Failure::Input)?;
    match (&config.mix, mixed_in) {
        (Some(mix), Some(program)) => (evaluator.with_companions(program.clone(), mix.robots))
            .map_err(|e| Failure::Input(format!("mix.robots = {}: {e}", mix.robots))),
        _ => Ok(evaluator),
    }
}

/// A checkpoint's header fields (`srm_learn::checkpoint`).
const CHECKPOINT_FIELDS: &[Field] = &[
    Field::new("magic", 0..8, Shown::Text),
    Field::new("fingerprint", 8..16, Shown::Hex),
    Field::new("length", 16..24, Shown::Number),
    Field::new("checksum", 24..32, Shown::Hex),
];

/// Why checkpoint `path` (its `bytes`) cannot be used to `what` ("resume",
/// "continue"): a coded diagnostic labelled in a view of its bytes (`E707`
/// damaged, `E708` of another configuration).
pub fn checkpoint_failure(path: &Path, bytes: &[u8], e: &CheckpointError, what: &str) -> Failure {
    let view = View::new(bytes, CHECKPOINT_FIELDS);
    let header = CHECKPOINT_FIELDS[3].end();
    let here = view.span(&e.bytes(bytes.len()));
    let payload = view.span(&(header..bytes.len()));
    let message = format!("cannot {what} from {}: {e}", path.display());
    let code = match e {
        CheckpointError::Foreign { .. } => Code::CheckpointForeign,
        _ => Code::CheckpointDamaged,
    };
    let d = Diagnostic::new(code, message);
    let d = match e {
        CheckpointError::Foreign { expected, found } => d.primary(
            here,
            format!("written under configuration {found:016x}; this one is {expected:016x}"),
        ),
        CheckpointError::NotACheckpoint => d.primary(here, "a checkpoint starts with \"SRMCKPT2\""),
        CheckpointError::Truncated { got, .. } if *got < header => d.primary(
            here,
            format!("the file ends after {got} bytes, inside the {header}-byte header"),
        ),
        CheckpointError::Truncated { expected, got } => d
            .primary(
                here,
                format!("announces {} payload bytes", expected - header),
            )
            .secondary(payload, format!("the file holds {}", got - header)),
        CheckpointError::Corrupted => d
            .primary(here, "does not match the payload")
            .secondary(payload, "these bytes"),
        CheckpointError::Undecodable(_) => d.primary(here, "does not decode"),
    };
    let name = format!("{} as fields", path.display());
    Failure::Report(render::to_text(
        &[d],
        &name,
        view.text(),
        Color::Auto.enabled(),
    ))
}

/// An I/O failure: "cannot WHAT PATH: ERROR".
pub fn io(what: &str, path: &Path, e: std::io::Error) -> Failure {
    Failure::Io(format!("cannot {what} {}: {e}", path.display()))
}

/// The text of configuration file `path`: one that is not UTF-8 is `E801`
/// at its first bad byte.
pub fn read_config(path: &Path) -> Result<String, Failure> {
    crate::fsutil::read_text(path).map_err(|e| unreadable_config(path, e))
}

/// Why configuration file `path` could not be read, as [`read_config`]
/// reports it.
pub fn unreadable_config(path: &Path, e: TextError) -> Failure {
    match e {
        TextError::Io(e) => io("read", path, e),
        TextError::NotUtf8 { text, at, message } => {
            let e = ConfigError {
                key: String::new(),
                span: Some(at),
                message,
            };
            config_failure(&[e], &path.display().to_string(), &text)
        }
    }
}

/// Writes `bytes` atomically, as a failure if it cannot.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    write_atomic(path, bytes).map_err(|e| io("write", path, e))
}

/// A progress bar over `len` episodes (called `what`, e.g. "test
/// episodes"), with a message and the time left; hidden when `quiet`. On
/// standard error, drawn only when that is a terminal.
pub fn episode_bar(len: u64, what: &str, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{{spinner}} [{{elapsed_precise}}] {{bar:30}} {{pos}}/{{len}} {what}  {{msg}}  ETA {{eta}}"
        ))
        .expect("a valid template"),
    );
    bar
}

/// A progress bar over the episodes of a whole run, positioned after the
/// generations `state` has done; hidden when `quiet`; one of `bars` when
/// several runs go side by side.
fn progress_bar(
    learner: &Learner,
    state: &Checkpoint,
    quiet: bool,
    bars: Option<&MultiProgress>,
) -> ProgressBar {
    let done: usize = (1..=state.generation)
        .map(|g| learner.episodes_in_generation(g))
        .sum();
    let bar = episode_bar(learner.total_episodes() as u64, "episodes", quiet);
    bar.set_position(done as u64);
    match bars {
        Some(bars) if !quiet => bars.add(bar),
        _ => bar,
    }
}

/// Runs LearnRules from `state` to the end, showing progress (a line per
/// generation unless `quiet`, each after `label`, e.g. "seed 2: ") and
/// writing the checkpoint to `checkpoint` after every generation and after
/// the final choice.
pub fn run(
    learner: &Learner,
    state: Checkpoint,
    checkpoint: &Path,
    quiet: bool,
    label: &str,
    bars: Option<&MultiProgress>,
    write_outputs: &dyn Fn(&Checkpoint) -> Result<(), Failure>,
) -> Result<Checkpoint, Failure> {
    let generations = learner.config.ga.generations;
    let bar = progress_bar(learner, &state, quiet, bars);
    let on_progress = |p: Progress| match p {
        Progress::Episode => bar.inc(1),
        Progress::Generation {
            generation,
            best,
            mean,
        } => {
            bar.set_message(format!(
                "{label}generation {generation}/{generations} best {best:.3}"
            ));
            if !quiet {
                bar.println(format!(
                    "{label}generation {generation}/{generations}: best {best:.4}, mean {mean:.4}"
                ));
            }
        }
        Progress::Choosing {
            candidates,
            episodes,
        } => {
            bar.set_length(bar.position() + episodes as u64);
            bar.set_message(format!("{label}choosing among {candidates} rulebases"));
        }
    };
    // The checkpoint first: outputs never run ahead of what can resume.
    let mut save = |cp: &Checkpoint| {
        write(checkpoint, &cp.to_bytes())?;
        write_outputs(cp)
    };
    let state = learner.run(state, &on_progress, &mut save)?;
    bar.finish_and_clear();
    Ok(state)
}

/// What the header says of `expects` on `best`: that it meets them all, or
/// which it fails and where; nothing without expectations.
fn expectations_line(best: &Rulebase, (expects, file): &(Expectations, String)) -> Option<String> {
    if expects.is_empty() {
        return None;
    }
    let vocab = srm_compiler::check::standard_vocabulary();
    let rules = best.deciding();
    let verdicts = expects.verdicts(&rules, &vocab);
    let n = crate::words::count(verdicts.len(), "expectation");
    let failed: Vec<String> = expects
        .checked
        .iter()
        .zip(&verdicts)
        .filter_map(|(e, v)| match v {
            Verdict::Holds => None,
            Verdict::Undecided => Some(format!("{} (not proved)", e.name)),
            Verdict::Fails(cx) => {
                let what = match cx.rule {
                    Some(r) => format!("rule `{}` may fire", rules[r].name),
                    None => "no rule fires".to_string(),
                };
                let state = srm_compiler::check::expect::state(&cx.percept, &vocab);
                Some(format!("{} ({what} when {state})", e.name))
            }
        })
        .collect();
    Some(match failed.is_empty() {
        true => format!("Meets the {n} of {file}, proved in every state."),
        false => format!(
            "Fails {} of the {n} of {file}: {}. `srmc check --expect` says more.",
            failed.len(),
            failed.join("; ")
        ),
    })
}

/// The files a finished run leaves, as (what, text): the best rulebase as
/// formatted `.srm` (headed by `by`, e.g. "Evolved by srmc evolve from
/// x.toml"), the per-generation CSV log and the learning-curve SVG.
pub struct Outputs {
    pub best: String,
    pub log: String,
    pub curve: String,
}

/// The outputs of `state`, or why there are none; `expects` are the
/// expectations its result should meet, with their file's name.
pub fn outputs(
    state: &Checkpoint,
    config: &Config,
    expects: &(Expectations, String),
    by: &str,
    title: &str,
) -> Result<Outputs, Failure> {
    let Some((best, generation)) = state.result() else {
        return Err(Failure::Input("no generation was completed".to_string()));
    };
    let n = config.scenarios.len();
    let scenarios = crate::words::count(n, "scenario");
    let fitness = best.fitness.unwrap_or(0.0);
    let mut header = vec![format!(
        "{by}: {}, seed {}.",
        config.setup_label(),
        config.seed
    )];
    match &state.choice {
        Some(choice) => {
            let s = &choice.scored;
            header.extend([
                format!(
                    "Chosen among the best rulebases of {} generations ({} distinct), each \
                     scored again on {} fresh episodes ({} per scenario):",
                    state.generation, s.candidates, s.episodes, config.ga.final_episodes,
                ),
                format!(
                    "generation {generation}, mean reward {:.4} ± {:.4} in them (its fitness \
                     during learning, {fitness:.4}, was partly luck).",
                    s.mean, s.std,
                ),
                format!(
                    "Rules by strength; counts are from those {} episodes.",
                    s.episodes
                ),
            ]);
        }
        None => {
            let of = if !state.done {
                format!(
                    "the first {} of {} generations (the run is not finished)",
                    state.generation, config.ga.generations
                )
            } else if !state.finished(config) {
                format!(
                    "{} generations (the run is not finished: the final choice is still to make)",
                    state.generation
                )
            } else {
                format!("{} generations", state.generation)
            };
            header.extend([
                format!(
                    "Best of {of}: generation {generation}, fitness {fitness:.4} \
                     (mean reward of equation (2) over {scenarios})."
                ),
                "Rules by strength; counts are from that fitness evaluation.".to_string(),
            ]);
        }
    }
    Ok(Outputs {
        best: result_text(best, header, expects),
        log: srm_learn::report::to_csv(&state.log),
        curve: srm_learn::report::learning_curve_svg(&state.log, srm_sim::BASELINE, title),
    })
}

/// A learned rulebase as formatted `.srm` under `header` (lines, without
/// `//`), leaving out the rules that can never fire; the header goes on to
/// name them, to count the rules that never fired, and to say which of
/// `expects` (with their file's name) it meets.
pub fn result_text(
    best: &Rulebase,
    mut header: Vec<String>,
    expects: &(Expectations, String),
) -> String {
    let (best, dropped) = srm_learn::delete::drop_shadowed(best);
    header.extend(expectations_line(&best, expects));
    if !dropped.is_empty() {
        header.push(format!(
            "Left out: {}, which could never fire (a stronger rule holds wherever it does).",
            dropped.join(", ")
        ));
    }
    let idle = best.rules.iter().filter(|r| r.stats.fired == 0).count();
    if idle > 0 {
        header.push(format!(
            "{idle} of {} rules never fired in it: check them before they go to a robot \
             (`srmc prune --agreement 0.99` removes the rules and tests it does as well \
             without, keeping its decisions).",
            best.rules.len()
        ));
    }
    best.to_srm(&header)
}
