//! `srmc prune RULES.srm --setup ID...`: the rules and tests a rulebase does
//! as well without, removed one at a time while its reward on the setups'
//! episodes stays within a tolerance (`srm_learn::prune`) and, with
//! `--agreement`, while it decides as the original in a share of the
//! original's robot-steps; then the pruned and the original rules are
//! compared on episodes that chose nothing. The rule file's expectations,
//! and those of `--expect SPEC.srm`, keep holding: a removal that would
//! break one is not tried. With
//! `-o`, a journal of every removal tried lets `--resume` continue an
//! interrupted pruning (`journal.rs`).

mod journal;
mod report;
mod scoring;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use srm_compiler::ast::{File, Item, UseDecl, UseTarget};
use srm_compiler::check::Checked;
use srm_compiler::cond::CheckedExpect;
use srm_compiler::diag::Diagnostic;
use srm_compiler::render;
use srm_learn::assess::Summary;
use srm_learn::evaluate::Evaluate;
use srm_learn::experiment::protocol::MAX_SEEDS;
use srm_learn::prune::{self, Options};
use srm_learn::sim_eval::SimEvaluator;
use srm_sim::{NoiseConfig, Setup};

use self::journal::{Journal, Read};
use self::report::Report;
use self::scoring::{Episodes, Replay, Scoring};
use crate::cmd::assess::ASSESS_SEED;
use crate::cmd::build::{checked_rules, failed_expectations};
use crate::cmd::check::Color;
use crate::fsutil::relative_to_file;
use crate::learning::{self, Failure, io};
use crate::load::Source;
use crate::mix_args::MixArgs;
use crate::noise_args::NoiseArgs;
use crate::number_arg::between;
use crate::program_file::simulated;
use crate::spec::Spec;
use crate::world_files;

/// Remove the rules and tests a rulebase does as well without, and print
/// what is left.
#[derive(clap::Args)]
pub struct Args {
    /// The rule file (`-` reads standard input), or a compiled `.srmb` of
    /// the standard vocabulary, as the rules it reads back as.
    file: String,
    /// The Table 1 setup scored on: 1, 2, 3 (or 3-15 .. 3-35), 4a, 4b, 4c,
    /// 5a, 5b, 5c, 6; or a setup file (FILE.toml, as `srmc setup` writes).
    /// Given several times, the scenarios of all of them: a rulebase pruned
    /// on one setup may lose what it needs on another.
    #[arg(long, default_value = "1", action = clap::ArgAction::Append)]
    setup: Vec<String>,
    /// Episodes per scenario that score each removal (seeds 1..=N); as many
    /// more (seeds N+1..=2N) compare the result with the original.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=MAX_SEEDS))]
    seeds: u64,
    /// A removal is kept while the mean reward stays at least the
    /// original's minus this (so all removals together lose at most this).
    #[arg(long, default_value_t = 0.01, value_parser = between(0.0, 1.0))]
    tolerance: f64,
    /// Also keep a removal only if, with the original rules driving the
    /// scoring episodes, the rules without it would decide as they do in at
    /// least this share of robot-steps (0 to 1; 1: no decision may change
    /// there). Without it, any behaviour that scores as well will do.
    #[arg(long, value_name = "SHARE", value_parser = between(0.0, 1.0))]
    agreement: Option<f64>,
    /// At most this many passes over the rules (1 to 20); passes stop
    /// earlier when one removes nothing.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u16).range(1..=20))]
    passes: u16,
    /// Keep the expectations (`EXPECT`) of this file holding, as the rule
    /// file's own are: a removal after which one would fail is not tried.
    /// The rules must meet them to begin with.
    #[arg(long, value_name = "SPEC.srm")]
    expect: Option<String>,
    #[command(flatten)]
    noise: NoiseArgs,
    #[command(flatten)]
    mix: MixArgs,
    /// Score on the setups, scenarios, noise and mix of this learning
    /// configuration, as `srmc evolve CONFIG` learned on them, instead of
    /// --setup, --noise and --mix.
    #[arg(long, value_name = "CONFIG", conflicts_with_all = ["setup", "noise", "noise_scale", "mix"])]
    config: Option<PathBuf>,
    /// Also write the pruned rules here, and beside it the journal of every
    /// removal tried (`PRUNED.prune.csv`), which `--resume` continues from.
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Continue the pruning whose journal is beside `--output`.
    #[arg(long, requires = "output")]
    resume: bool,
    /// Start afresh even if `--output` or its journal exist (both are replaced).
    #[arg(long, requires = "output", conflicts_with = "resume")]
    fresh: bool,
    /// Worker threads, 1 to 256 (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = learning::threads_arg())]
    threads: Option<u16>,
    /// No progress bar and no per-pass lines.
    #[arg(long, short)]
    quiet: bool,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

pub fn run(args: Args) -> ExitCode {
    match prune_file(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => f.exit(),
    }
}

fn prune_file(args: &Args) -> Result<(), Failure> {
    let (source, checked) = checked_rules(&args.file, args.color).map_err(Failure::Reported)?;
    let program = simulated(&source, &checked, args.color).map_err(Failure::Reported)?;
    let mut file = source.tree();
    let (expects, spec_text) = expectations(args, &source, &file, &checked)?;
    if let Some(output) = &args.output {
        use_from(&mut file, Path::new(&args.file), output);
    }
    let vocab = checked.vocab.clone();
    let scoring = scoring_on(args)?;
    learning::start_threads(args.threads)?;
    let eval = SimEvaluator::from_setups(
        &scoring.setups,
        scoring.scenarios.as_deref(),
        scoring.noise.clone(),
        ASSESS_SEED,
        &vocab,
    )
    .map_err(Failure::Io)?;
    let eval = match scoring.mixed_in {
        Some((program, robots)) => eval
            .with_companions(program, robots)
            .map_err(Failure::Input)?,
        None => args
            .mix
            .apply(eval, args.color)
            .map_err(Failure::Reported)?,
    };
    let episodes = Episodes {
        eval: &eval,
        vocab: &vocab,
        seeds: (1..=args.seeds).collect(),
    };
    let key = inputs_key(
        args,
        &(source.text.clone() + &spec_text),
        &eval,
        &scoring.noise,
    );
    let journal_path = args.output.as_ref().map(|o| o.with_extension("prune.csv"));
    let recorded = match &journal_path {
        Some(path) => earlier(args, path, key)?,
        None => None,
    };
    if let (Some(path), None) = (&journal_path, &recorded) {
        learning::write(path, Journal::new(key).text().as_bytes())?;
    }
    let (original, usage) = episodes.rewards(&file);
    let baseline = Summary::of(&original).mean;
    let options = Options {
        tolerance: args.tolerance,
        max_passes: args.passes as usize,
        agreement: args.agreement,
    };
    let mut scorer = Scoring {
        episodes: &episodes,
        original: &program,
        bar: learning::episode_bar(0, "removals", args.quiet),
        journal: Journal::new(key),
        replay: recorded.map(|(read, text)| Replay {
            entries: read.journal.entries,
            spans: read.spans,
            text,
        }),
        path: journal_path.as_deref(),
        color: args.color,
        passes: (!args.quiet)
            .then(|| (baseline, (prune::rules(&file).count(), prune::tests(&file)))),
        pass: 0,
        enough: f64::NAN,
        agreeing: None,
    };
    let mut pruned = prune::prune(
        file.clone(),
        &vocab,
        baseline,
        &usage.fired,
        &expects,
        options,
        &mut scorer,
    )?;
    scorer.pass_ended();
    scorer.bar.finish_and_clear();
    prune::round_strengths(&mut pruned.file);
    let held_out = Episodes {
        seeds: (args.seeds + 1..=2 * args.seeds).collect(),
        ..episodes
    };
    let (after, usage) = episodes.rewards(&pruned.file);
    let check = [held_out.rewards(&file).0, held_out.rewards(&pruned.file).0];
    let agreement = [
        episodes.agreement(&program, &pruned.file),
        held_out.agreement(&program, &pruned.file),
    ];
    let report = Report {
        args,
        scored_on: &scoring.label,
        source: &source.name,
        file: &file,
        pruned: &pruned,
        before: Summary::of(&original),
        after: Summary::of(&after),
        usage: &usage,
        check: &check,
        agreement,
        per: held_out.seeds.len(),
        expects: expects.len(),
    };
    let text = report.text();
    if let (Some(out), Some(journal)) = (&args.output, &journal_path) {
        learning::write(out, text.as_bytes())?;
        scorer.journal.done = true;
        learning::write(journal, scorer.journal.text().as_bytes())?;
    }
    print!("{text}");
    Ok(())
}

/// The expectations a pruning keeps: the rule file's own (which its
/// rules meet, or it would not have checked) and those of `--expect`, which
/// they must meet too; with the spec's text, which the journal's key takes.
fn expectations(
    args: &Args,
    source: &Source,
    file: &File,
    checked: &Checked,
) -> Result<(Vec<CheckedExpect>, String), Failure> {
    if failed_expectations(checked) > 0 {
        return Err(Failure::Input(format!(
            "`{}` fails its expectations: the rules must meet them before they are pruned",
            source.name
        )));
    }
    let mut all = checked.expects.clone();
    let Some(path) = &args.expect else {
        return Ok((all, String::new()));
    };
    let (spec_source, spec_checked) = checked_rules(path, args.color).map_err(Failure::Reported)?;
    if spec_checked.expects.is_empty() {
        return Err(Failure::Input(format!(
            "{path} has no EXPECT to keep (--expect)"
        )));
    }
    let spec = Spec {
        source: spec_source,
        checked: spec_checked,
    };
    let color = args.color.enabled();
    if let Some(d) = spec.other_vocabulary(file, checked) {
        return Err(Failure::Report(render::to_text(
            &[d],
            &source.name,
            &source.text,
            color,
        )));
    }
    let failing: Vec<Diagnostic> = spec
        .judge(checked, &source.name)
        .into_iter()
        .filter_map(|(_, d)| d)
        .collect();
    if !failing.is_empty() {
        let text = render::to_text(&failing, &spec.source.name, &spec.source.text, color);
        return Err(Failure::Report(
            text + "error: the rules must meet the expectations before they are pruned\n",
        ));
    }
    all.extend(spec.checked.expects);
    Ok((all, spec.source.text))
}

/// What a pruning scores on, from `--setup` and `--noise` or from a
/// learning configuration.
struct ScoredOn {
    setups: Vec<Setup>,
    /// The scenarios of those setups (all when `None`).
    scenarios: Option<Vec<usize>>,
    noise: Option<NoiseConfig>,
    /// The configuration's `[mix]`: the rules its robots run, and how many.
    mixed_in: Option<(srm_runtime::Program, usize)>,
    /// How the report names it: "setup 1", "setups 1, 4b of my.toml with noise".
    label: String,
}

/// The setups, scenarios and noise `args` ask to score on.
fn scoring_on(args: &Args) -> Result<ScoredOn, Failure> {
    let with = |noise: Option<String>| noise.map_or(String::new(), |n| format!(" with {n}"));
    let setups_named = |ids: &[String]| {
        let word = if ids.len() == 1 { "setup" } else { "setups" };
        format!("{word} {}", ids.join(", "))
    };
    let load = |ids: &[String], dir: &Path| {
        ids.iter()
            .map(|id| world_files::setup(id, dir))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|f| Failure::Reported(f.report(args.color)))
    };
    let Some(path) = &args.config else {
        return Ok(ScoredOn {
            setups: load(&args.setup, Path::new(""))?,
            scenarios: None,
            noise: args.noise.config(),
            mixed_in: None,
            label: setups_named(&args.setup) + &with(args.noise.name()) + &args.mix.suffix(),
        });
    };
    let name = path.display().to_string();
    let dir = path.parent().unwrap_or(Path::new(""));
    let src = learning::read_config(path)?;
    let config = learning::parse_config(&src, &name, dir)?;
    let mixed_in = crate::rule_file::mix(&config, dir, &name, &src)?;
    let mix = (config.mix.as_ref()).map_or(String::new(), |m| {
        let mix = crate::mix_args::Mix {
            file: m.rules.clone(),
            robots: m.robots,
        };
        format!(", {}", mix.describe())
    });
    Ok(ScoredOn {
        setups: load(&config.setups, dir)?,
        scenarios: Some(config.scenarios.clone()),
        noise: config.noise.then(NoiseConfig::default),
        mixed_in: mixed_in.zip(config.mix.as_ref().map(|m| m.robots)),
        label: format!(
            "{} of {name}{}{mix}",
            setups_named(&config.setups),
            with(config.noise.then(|| "noise".to_string()))
        ),
    })
}

/// Names the vocabulary file that `file` (read from `input`) uses by a
/// relative path from `output` instead, so that the pruned rules written
/// there find it.
fn use_from(file: &mut File, input: &Path, output: &Path) {
    let input = if input == Path::new("-") {
        Path::new("stdin")
    } else {
        input
    };
    let folder = input.parent().unwrap_or(Path::new(""));
    for item in &mut file.items {
        if let Item::Use(UseDecl {
            target: UseTarget::Path { path, .. },
            ..
        }) = item
            && Path::new(path.as_str()).is_relative()
        {
            let moved = relative_to_file(&folder.join(path.as_str()), output);
            *path = moved.to_string_lossy().into_owned();
        }
    }
}

/// The key of what a pruning's scores depend on: the rules as written, the
/// scenarios, the noise, the seeds, the tolerance, the agreement and the
/// passes.
fn inputs_key(args: &Args, rules: &str, eval: &SimEvaluator, noise: &Option<NoiseConfig>) -> u64 {
    let inputs = format!(
        "srmc prune 2\n{rules}\n{:016x}\n{:?}\n{}\n{}\n{:?}\n{}",
        eval.fingerprint(),
        noise,
        args.seeds,
        args.tolerance,
        args.agreement,
        args.passes
    );
    srm_runtime::hash(inputs.as_bytes())
}

/// The journal an earlier pruning left at `path` for inputs `key` (and its
/// text), if this one continues it; or the reason this pruning may not
/// start there.
fn earlier(args: &Args, path: &Path, key: u64) -> Result<Option<(Read, String)>, Failure> {
    let output = args
        .output
        .as_deref()
        .expect("a journal is beside an output");
    if args.fresh {
        return Ok(None);
    }
    let text = match crate::fsutil::read_text(path) {
        Ok(text) => text,
        Err(crate::fsutil::TextError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => {
            if args.resume {
                return Err(Failure::Input(format!(
                    "nothing to resume: there is no journal {}",
                    path.display()
                )));
            }
            if output.exists() {
                return Err(Failure::Input(format!(
                    "{} exists and no journal accounts for it: give another --output, or --fresh to replace it",
                    output.display()
                )));
            }
            return Ok(None);
        }
        Err(crate::fsutil::TextError::Io(e)) => return Err(io("read", path, e)),
        Err(crate::fsutil::TextError::NotUtf8 { text, .. }) => text,
    };
    let read = Journal::parse(&text, key).map_err(|d| {
        Failure::Report(render::to_text(
            &[d.help("`--fresh` starts the pruning over")],
            &path.display().to_string(),
            &text,
            args.color.enabled(),
        ))
    })?;
    if !read.journal.done && !args.resume {
        return Err(Failure::Input(format!(
            "{} records an unfinished pruning of these rules: --resume continues it, --fresh starts over",
            path.display()
        )));
    }
    Ok(Some((read, text)))
}
