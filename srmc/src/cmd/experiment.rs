//! `srmc experiment [CONFIG]`: the paper's experiments in one command. Learn
//! (on setup 1 by default; resumable, as `srmc evolve`), keep the rulebase
//! learning returns (`learn/src/choose.rs`), test it and the a priori rules
//! on the setups of Table 1 with several seeds, and write Table 1 with the
//! results, the statistics and Figures 6–10.
//!
//! The output folder holds the whole state: `learning/checkpoint.srmck`, one
//! small file per finished test job in `jobs/`, then the report. A run
//! resumes from it (`--resume`), shards of the jobs run apart (`--shard
//! i/n`) and merge (`--merge`, or the last shard to finish) into the same
//! bytes as an unsharded run: the report is made from the job files alone.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use srm_compiler::codes::Code;
use srm_compiler::diag::Diagnostic;
use srm_compiler::render;
use srm_learn::checkpoint::Checkpoint;
use srm_learn::config::{Config, ConfigError, DEFAULT_TOML};
use srm_learn::evaluate::Evaluate;
use srm_learn::expectations::Expectations;
use srm_learn::experiment::protocol::{PAPER_TOML, SetupInfo, Test, TestedMix, TestedRules};
use srm_learn::experiment::table::{LearnedSummary, Origin};
use srm_learn::experiment::{Job, JobError, JobResult, Protocol, Report, Rules, Shard, figures};
use srm_learn::learn_rules::Learner;
use srm_learn::sim_eval::SimEvaluator;

use crate::cmd::check::Color;
use crate::fsutil::TextError;
use crate::learning::{self, Failure, checkpoint_failure, config_failure, io};
use crate::rule_file::RuleFile;
use crate::world_files;

/// Run the paper's experiments: learn, test on every setup, report.
#[derive(clap::Args)]
pub struct Args {
    /// The protocol (TOML); examples/experiments/paper.toml when omitted.
    config: Option<PathBuf>,
    /// The folder of the experiment's state and report.
    #[arg(long, default_value = "srm-experiment")]
    out: PathBuf,
    /// Continue the experiment in the output folder: finished learning and
    /// finished jobs are kept, the rest is run.
    #[arg(long)]
    resume: bool,
    /// Start afresh: the output folder's earlier state and report are removed.
    #[arg(long, conflicts_with = "resume")]
    fresh: bool,
    /// Run only shard I of N of the test jobs (1 <= I <= N), learning first
    /// if it is not done; the last shard to finish writes the report. Implies
    /// --resume.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Only learn (or finish learning), for a cluster's first step.
    #[arg(long, conflicts_with_all = ["shard", "merge"])]
    learn_only: bool,
    /// Only merge the shards' job results into the report (every job must be done).
    #[arg(long, conflicts_with = "shard")]
    merge: bool,
    /// Worker threads, 1 to 256 (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = learning::threads_arg())]
    threads: Option<u16>,
    /// No progress bars.
    #[arg(long, short)]
    quiet: bool,
}

const LEARNING: &str = "learning";
const CHECKPOINT: &str = "learning/checkpoint.srmck";
const LOG: &str = "learning/log.csv";
const CURVE: &str = "learning/curve.svg";
const LEARNED: &str = "learned.srm";
const JOBS: &str = "jobs";
/// The report's tables, besides the figures.
const REPORT_FILES: [&str; 4] = ["results.md", "results.csv", "scenarios.csv", "timings.csv"];

pub fn run(args: Args) -> ExitCode {
    let started = Instant::now();
    match experiment(&args) {
        Ok(()) => {
            if !args.quiet {
                eprintln!("wall time {:.1} s", started.elapsed().as_secs_f64());
            }
            ExitCode::SUCCESS
        }
        Err(f) => f.exit(),
    }
}

/// The protocol and the learning configuration, read and validated.
struct Setup {
    protocol: Protocol,
    learning: Config,
    /// How the report names the learning configuration, with its setup,
    /// seed, population and generations.
    learning_name: String,
    /// Where the learning configuration comes from, for the rulebase's header
    /// (which adds setup and seed itself).
    learning_source: String,
    /// The rules learning starts from, tested beside the learned ones.
    apriori: RuleFile,
    /// The expectations the learned rules should meet (`expect`), and
    /// how their file is named.
    expects: (Expectations, String),
    /// What learning runs its episodes on.
    evaluator: SimEvaluator,
    /// The rules the protocol names to test instead of learning (`rules`).
    given: Option<RuleFile>,
    /// The setups tested, by the name the protocol gives them.
    tested_setups: Vec<(String, srm_sim::Setup)>,
    /// The robots of every team on other rules, learning and tested
    /// (`[mix]` of the learning configuration), and how the report names them.
    mix: Option<(TestedMix, String)>,
}

impl Setup {
    /// The robots on other rules in every test, if any.
    fn tested_mix(&self) -> Option<&TestedMix> {
        self.mix.as_ref().map(|(m, _)| m)
    }

    /// The tested setup the protocol names `name`.
    fn tested_setup(&self, name: &str) -> &srm_sim::Setup {
        let found = self.tested_setups.iter().find(|(n, _)| n == name);
        &found.expect("every tested setup is loaded").1
    }
}

impl Setup {
    /// What the learning checkpoint is stored under.
    fn fingerprint(&self) -> u64 {
        srm_learn::learn_rules::fingerprint(
            &self.learning,
            &self.apriori.rules,
            &self.expects.0.written,
            self.evaluator.fingerprint(),
        )
    }
}

fn read_setup(args: &Args) -> Result<Setup, Failure> {
    let (name, src) = match &args.config {
        Some(p) => (p.display().to_string(), learning::read_config(p)?),
        None => ("<default protocol>".to_string(), PAPER_TOML.to_string()),
    };
    // The files the protocol names are relative to it.
    let base = args
        .config
        .as_deref()
        .and_then(Path::parent)
        .unwrap_or(Path::new(""));
    let protocol = Protocol::parse(&src, &learning::setup_counts(base))
        .map_err(|e| config_failure(&e, &name, &src))?;
    let mut tested_setups: Vec<(String, srm_sim::Setup)> = Vec::new();
    for test in &protocol.tests {
        if tested_setups.iter().all(|(n, _)| *n != test.setup) {
            let loaded =
                world_files::setup(&test.setup, base).map_err(|f| Failure::Input(f.summary()))?;
            tested_setups.push((test.setup.clone(), loaded));
        }
    }
    let (learning_name, file, learning_src, dir) = match &protocol.learning {
        None => (
            "the built-in setup 1 configuration (examples/evolve/setup1.toml)".to_string(),
            "<default setup 1 config>".to_string(),
            DEFAULT_TOML.to_string(),
            PathBuf::new(),
        ),
        Some(rel) => {
            let path = base.join(rel);
            let text = match crate::fsutil::read_text(&path) {
                // The file named cannot be read: a wrong value of `learning`.
                Err(TextError::Io(e)) => {
                    let e = ConfigError {
                        key: "learning".to_string(),
                        span: protocol.learning_span.clone(),
                        message: format!("cannot read {}: {e}", path.display()),
                    };
                    return Err(config_failure(&[e], &name, &src));
                }
                Err(e) => return Err(learning::unreadable_config(&path, e)),
                Ok(text) => text,
            };
            let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
            (format!("`{rel}`"), path.display().to_string(), text, dir)
        }
    };
    let given = match &protocol.rules {
        Some(rel) => Some(crate::rule_file::read(
            rel,
            base,
            "rules",
            protocol.rules_span.clone(),
            &name,
            &src,
        )?),
        None => None,
    };
    let learning = learning::parse_config(&learning_src, &file, &dir)?;
    let mixed_in = crate::rule_file::mix(&learning, &dir, &file, &learning_src)?;
    let apriori = crate::rule_file::apriori(&learning, &dir, &file, &learning_src)?;
    let expects = crate::rule_file::expectations(&learning, &dir, &file, &learning_src)?;
    let vocab = srm_compiler::check::standard_vocabulary();
    let evaluator = learning::evaluator(&learning, &dir, &vocab, mixed_in.as_ref())?;
    let mix = match (&learning.mix, mixed_in) {
        (Some(m), Some(program)) => {
            let errors = setups_too_small(&tested_setups, m.robots, &learning);
            if !errors.is_empty() {
                return Err(config_failure(&errors, &file, &learning_src));
            }
            Some((TestedMix::new(program, m.robots), m.describe()))
        }
        _ => None,
    };
    Ok(Setup {
        learning_name: format!(
            "{learning_name}: {}, seed {}, population {}, {} generations",
            learning.setup_label(),
            learning.seed,
            learning.ga.population,
            learning.ga.generations
        ),
        learning_source: learning_name,
        protocol,
        learning,
        apriori,
        expects,
        evaluator,
        given,
        tested_setups,
        mix,
    })
}

/// An error on `mix.robots` for each tested setup that `robots` on other
/// rules would leave a scenario without a robot on the rules tested.
fn setups_too_small(
    tested: &[(String, srm_sim::Setup)],
    robots: usize,
    learning: &Config,
) -> Vec<ConfigError> {
    let fewest = |s: &srm_sim::Setup| s.scenarios.iter().map(|c| c.robots.len()).min();
    (tested.iter())
        .filter_map(|(name, s)| Some((name, fewest(s)?)))
        .filter(|&(_, fewest)| fewest <= robots)
        .map(|(name, fewest)| ConfigError {
            key: "mix.robots".to_string(),
            span: learning.mix_robots_span.clone(),
            message: format!(
                "setup {name}, which the protocol tests, has a scenario of {fewest} robots: \
                 {robots} on other rules leave it none to test; mix fewer, or leave setup \
                 {name} out of the protocol's `setups`"
            ),
        })
        .collect()
}

fn experiment(args: &Args) -> Result<(), Failure> {
    let setup = read_setup(args)?;
    learning::start_threads(args.threads)?;
    let out = &args.out;
    prepare_folder(out, args)?;

    let Some((learned, origin, state)) = learned_rules(out, &setup, args)? else {
        return Ok(());
    };
    let tested = Tested {
        apriori: TestedRules::apriori(setup.apriori.source()).map_err(Failure::Input)?,
        learned,
    };
    let protocol = &setup.protocol;
    let jobs = protocol.jobs();
    let info = |test: &Test| SetupInfo::from_setup(setup.tested_setup(&test.setup));
    let infos: Vec<SetupInfo> = jobs
        .iter()
        .map(|j| info(&j.test))
        .collect::<Result<_, _>>()
        .map_err(Failure::Input)?;

    let mine: Vec<usize> = match (args.merge, args.shard) {
        (true, _) => Vec::new(),
        (false, Some(shard)) => {
            let costs: Vec<u64> = infos.iter().map(|i| i.cost() * protocol.seeds).collect();
            shard.select(&costs)
        }
        (false, None) => (0..jobs.len()).collect(),
    };
    let mut pending = Vec::new();
    for &j in &mine {
        let job = &jobs[j];
        if read_job(out, job, &setup, tested.get(job.rules), &infos[j])?.is_none() {
            pending.push(j);
        }
    }
    run_jobs(out, &jobs, &pending, &setup, &infos, &tested, args.quiet)?;

    let mut results = Vec::new();
    let mut missing = Vec::new();
    for (j, job) in jobs.iter().enumerate() {
        match read_job(out, job, &setup, tested.get(job.rules), &infos[j])? {
            Some(r) => results.push(r),
            None => missing.push(job.id()),
        }
    }
    if !missing.is_empty() {
        if args.merge {
            return Err(Failure::Input(format!(
                "cannot merge: {} not done ({}); run the missing shards first",
                crate::words::count(missing.len(), "job"),
                missing.join(", ")
            )));
        }
        let shard = args.shard.expect("an unsharded run does every job");
        eprintln!(
            "shard {}/{}: done; {} of other shards still to run, then the last shard \
             (or --merge) writes the report",
            shard.index,
            shard.count,
            crate::words::count(missing.len(), "job"),
        );
        return Ok(());
    }
    let summary = LearnedSummary {
        setups: match origin {
            Origin::Learned { .. } => setup.learning.setups.clone(),
            Origin::Given { .. } => Vec::new(),
        },
        origin,
        apriori: setup.apriori.name.clone(),
        rules: tested.learned.strengths.len(),
        mix: setup.mix.as_ref().map(|(_, name)| name.clone()),
    };
    let test_infos: Vec<SetupInfo> = protocol
        .tests
        .iter()
        .map(info)
        .collect::<Result<_, _>>()
        .map_err(Failure::Input)?;
    let report = Report::new(protocol, summary, &results, &test_infos).map_err(Failure::Input)?;
    write_report(out, &report, &results, state.as_ref())
}

/// The rules of the learned column, where they come from, and the learning
/// run that made them: learned (or finished learning) with its outputs
/// written, or the rule file the protocol names. `None` once `--learn-only`
/// has learned.
fn learned_rules(
    out: &Path,
    setup: &Setup,
    args: &Args,
) -> Result<Option<(TestedRules, Origin, Option<Checkpoint>)>, Failure> {
    if let Some(given) = &setup.given {
        if args.learn_only {
            return Err(Failure::Input(
                "the protocol names the rules to test (`rules`): there is nothing to learn"
                    .to_string(),
            ));
        }
        let tested =
            TestedRules::compile(Rules::Learned, given.source()).map_err(Failure::Input)?;
        let origin = Origin::Given {
            file: given.name.clone(),
        };
        return Ok(Some((tested, origin, None)));
    }
    let state = if args.merge {
        finished_learning(out, setup)?
    } else {
        learn(out, setup, args)?
    };
    let Some((best, generation)) = state.result() else {
        return Err(Failure::Input(
            "learning completed no generation".to_string(),
        ));
    };
    // As `learned.srm` prints it.
    let (best, _) = srm_learn::delete::drop_shadowed(best);
    write_learning_outputs(out, &state, setup)?;
    if args.learn_only {
        return Ok(None);
    }
    let origin = Origin::Learned {
        config: setup.learning_name.clone(),
        generation,
        generations: state.generation,
        fitness: best.fitness.unwrap_or(0.0),
        scored: state.choice.as_ref().map(|c| c.scored),
    };
    let tested = TestedRules::learned(&best).map_err(Failure::Input)?;
    Ok(Some((tested, origin, Some(state))))
}

/// The files of an experiment that `--fresh` removes: its state and report,
/// by name, and nothing else the folder holds.
fn state_files(out: &Path) -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = [CHECKPOINT, LOG, CURVE, LEARNED]
        .into_iter()
        .chain(REPORT_FILES)
        .chain(figures::FILE_NAMES)
        .map(|f| out.join(f))
        .collect();
    let prefixes = [Rules::Learned, Rules::Apriori].map(|r| format!("{}-", r.name()));
    if let Ok(entries) = std::fs::read_dir(out.join(JOBS)) {
        let mut jobs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                    n.ends_with(".json") && prefixes.iter().any(|pre| n.starts_with(pre))
                })
            })
            .collect();
        jobs.sort();
        paths.extend(jobs);
    }
    paths
}

/// Removes the experiment in `out` (`--fresh`): its files, then its folders
/// if that left them empty.
fn remove_experiment(out: &Path) -> Result<(), Failure> {
    let gone = |r: std::io::Result<()>, p: &Path| match r {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io("remove", p, e)),
        _ => Ok(()),
    };
    for p in state_files(out) {
        gone(std::fs::remove_file(&p), &p)?;
    }
    for dir in [out.join(LEARNING), out.join(JOBS)] {
        // A folder that still holds files of the user's stays.
        if std::fs::read_dir(&dir).is_ok_and(|mut d| d.next().is_none()) {
            gone(std::fs::remove_dir(&dir), &dir)?;
        }
    }
    Ok(())
}

/// Creates the output folder; refuses to run over an earlier experiment
/// unless told to continue it (`--resume`, a shard, `--merge`) or remove it
/// (`--fresh`).
fn prepare_folder(out: &Path, args: &Args) -> Result<(), Failure> {
    let earlier = out.join(JOBS).exists() || state_files(out).iter().any(|p| p.exists());
    if args.fresh {
        remove_experiment(out)?;
    } else if earlier && !(args.resume || args.shard.is_some() || args.merge || args.learn_only) {
        return Err(Failure::Input(format!(
            "{} holds an earlier experiment: pass --resume to continue it, or --fresh to start over",
            out.display()
        )));
    }
    let jobs = out.join(JOBS);
    std::fs::create_dir_all(&jobs).map_err(|e| io("create", &jobs, e))
}

/// The learning checkpoint in `out`, if any, checked against `setup`.
fn read_checkpoint(out: &Path, setup: &Setup) -> Result<Option<Checkpoint>, Failure> {
    let path = out.join(CHECKPOINT);
    let bytes = match crate::fsutil::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io("read", &path, e)),
    };
    Checkpoint::from_bytes(&bytes, setup.fingerprint())
        .map(Some)
        .map_err(|e| checkpoint_failure(&path, &bytes, &e, "continue"))
}

/// For `--merge`: the finished learning run.
fn finished_learning(out: &Path, setup: &Setup) -> Result<Checkpoint, Failure> {
    match read_checkpoint(out, setup)? {
        Some(cp) if cp.finished(&setup.learning) => Ok(cp),
        _ => Err(Failure::Input(format!(
            "cannot merge: learning has not finished in {}; run `srmc experiment` (or one shard) first",
            out.display()
        ))),
    }
}

/// Learns, or finishes learning, with a checkpoint after each generation.
fn learn(out: &Path, setup: &Setup, args: &Args) -> Result<Checkpoint, Failure> {
    let folder = out.join(LEARNING);
    std::fs::create_dir_all(&folder).map_err(|e| io("create", &folder, e))?;
    let config = &setup.learning;
    let learner = Learner {
        config,
        vocab: srm_compiler::check::standard_vocabulary(),
        apriori: &setup.apriori.rules,
        expects: &setup.expects.0,
        evaluator: &setup.evaluator,
    };
    let state = match read_checkpoint(out, setup)? {
        Some(cp) => cp,
        None => learner
            .initial()
            .map_err(|e| Failure::Input(format!("the a priori rules do not check: {e}")))?,
    };
    if state.finished(config) {
        return Ok(state);
    }
    // After every generation, so that an interrupted run leaves its best so far.
    let write_outputs = |state: &Checkpoint| write_learning_outputs(out, state, setup);
    learning::run(
        &learner,
        state,
        &out.join(CHECKPOINT),
        args.quiet,
        "",
        None,
        &write_outputs,
    )
}

/// `learned.srm`, and the learning log and curve in `learning/`.
fn write_learning_outputs(out: &Path, state: &Checkpoint, setup: &Setup) -> Result<(), Failure> {
    if state.result().is_none() {
        return Ok(());
    }
    let config = &setup.learning;
    let outputs = learning::outputs(
        state,
        config,
        &setup.expects,
        &format!("Learned by srmc experiment from {}", setup.learning_source),
        &format!(
            "srmc experiment: learning on {}, seed {}",
            config.setup_label(),
            config.seed
        ),
    )?;
    learning::write(&out.join(LEARNED), outputs.best.as_bytes())?;
    learning::write(&out.join(LOG), outputs.log.as_bytes())?;
    learning::write(&out.join(CURVE), outputs.curve.as_bytes())?;
    Ok(())
}

/// The result of `job` in `out`, if it ran; one that is not a result of
/// this job (`rules` on its setup, of `info`) under `setup` is an error.
fn read_job(
    out: &Path,
    job: &Job,
    setup: &Setup,
    rules: &TestedRules,
    info: &SetupInfo,
) -> Result<Option<JobResult>, Failure> {
    let protocol = &setup.protocol;
    let path = out.join(JOBS).join(job.file_name());
    let bytes = match crate::fsutil::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io("read", &path, e)),
    };
    let key = job.key(protocol, rules.hash, info.digest, setup.tested_mix());
    JobResult::from_json(&bytes, job, key, info.scenarios, protocol.seeds as usize)
        .map(Some)
        .map_err(|e| job_failure(&path, &bytes, &e))
}

/// Why job file `path` (its `bytes`) cannot be used: a coded diagnostic
/// labelled in its text (`E709` damaged, `E710` of another job or protocol).
fn job_failure(path: &Path, bytes: &[u8], e: &JobError) -> Failure {
    let text = String::from_utf8_lossy(bytes);
    let (code, label) = match e {
        JobError::Undecodable { .. } => (Code::JobDamaged, "decoding stops here"),
        JobError::Malformed { .. } => (Code::JobDamaged, "this field"),
        JobError::Foreign => (
            Code::JobForeign,
            "not the key of this job in this experiment",
        ),
    };
    let d = Diagnostic::new(
        code,
        format!(
            "{e}; remove it (the job runs again), or pass --fresh to start the experiment over"
        ),
    )
    .primary(e.span(&text), label);
    Failure::Report(render::to_text(
        &[d],
        &path.display().to_string(),
        &text,
        Color::Auto.enabled(),
    ))
}

/// The rulebases under test.
struct Tested {
    learned: TestedRules,
    apriori: TestedRules,
}

impl Tested {
    fn get(&self, rules: Rules) -> &TestedRules {
        match rules {
            Rules::Learned => &self.learned,
            Rules::Apriori => &self.apriori,
        }
    }
}

/// Runs the `pending` jobs one after the other (each in parallel over its
/// scenarios and seeds), writing each result as soon as it is done.
fn run_jobs(
    out: &Path,
    jobs: &[Job],
    pending: &[usize],
    setup: &Setup,
    infos: &[SetupInfo],
    tested: &Tested,
    quiet: bool,
) -> Result<(), Failure> {
    let protocol = &setup.protocol;
    let episodes = |j: usize| infos[j].scenarios as u64 * protocol.seeds;
    let total = pending.iter().map(|&j| episodes(j)).sum();
    let bar = learning::episode_bar(total, "test episodes", quiet);
    for (done, &j) in pending.iter().enumerate() {
        let job = &jobs[j];
        bar.set_message(format!("job {}/{}: {}", done + 1, pending.len(), job.id()));
        let world = setup.tested_setup(&job.test.setup);
        let result = JobResult::run(
            job,
            protocol,
            tested.get(job.rules),
            world,
            setup.tested_mix(),
        )
        .map_err(Failure::Input)?;
        let path = out.join(JOBS).join(job.file_name());
        learning::write(&path, result.to_json().as_bytes())?;
        bar.inc(episodes(j));
    }
    bar.finish_and_clear();
    Ok(())
}

/// The report files, and `timings.csv` (wall times: the only output that
/// differs between runs of one protocol). Prints one line per test.
fn write_report(
    out: &Path,
    report: &Report,
    results: &[JobResult],
    state: Option<&Checkpoint>,
) -> Result<(), Failure> {
    let mut timings = String::from("part,seconds\n");
    let learning: f64 = state.map_or(0.0, |s| s.log.iter().map(|g| g.seconds).sum());
    timings.push_str(&format!("learning,{learning:.3}\n"));
    for r in results {
        let job = Job {
            rules: r.rules,
            test: r.test.clone(),
        };
        timings.push_str(&format!("{},{:.3}\n", job.id(), r.seconds));
    }
    let tables = [
        report.markdown(),
        report.csv(),
        report.scenarios_csv(),
        timings,
    ];
    let mut files: Vec<(&str, String)> = REPORT_FILES.into_iter().zip(tables).collect();
    files.extend(
        figures::figures(report)
            .into_iter()
            .map(|f| (f.file, f.svg)),
    );
    for (file, text) in &files {
        let path = out.join(file);
        learning::write(&path, text.as_bytes())?;
    }
    for row in &report.rows {
        let cells: Vec<String> = row
            .cells
            .iter()
            .map(|(rules, c)| {
                let s = c.summary();
                format!("{} {:.3} ± {:.3}", rules.label(), s.mean, s.std)
            })
            .collect();
        println!("setup {}: {}", row.name(), cells.join(", "));
    }
    println!("report: {}", out.join(REPORT_FILES[0]).display());
    Ok(())
}
