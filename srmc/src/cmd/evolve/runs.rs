//! `srmc evolve --runs N`: N independent runs of the configuration, of seeds
//! S, S + 1, …, one after another (or `--jobs` at a time), each in folder
//! `seed-S` of the output folder exactly as `srmc evolve --seed S --out
//! OUT/seed-S` makes it (and started, resumed or reused as such). Then the pick (`srm_learn::runs`):
//! each run's result scored again on the same fresh episodes, the best
//! printed and written to `best.srm` (with its mean on further held-out
//! episodes), every run's figures to `runs.csv`, and the runs' learning
//! curves, each and their mean, to `curves.svg`.

use std::fmt::Write as _;
use std::path::Path;

use indicatif::MultiProgress;
use rayon::prelude::*;

use srm_learn::assess::Summary;
use srm_learn::learn_rules::Progress;
use srm_learn::report::{GenerationRecord, runs_curve_svg};
use srm_learn::rulebase::Rulebase;
use srm_learn::runs::{MAX_RUNS, Pick, run_config};

use super::{CHECKPOINT, Context, learner, one_run};
use crate::learning::{self, Failure, io};

/// The table of the runs, written beside the best rulebase.
const RUNS_CSV: &str = "runs.csv";
/// The runs' learning curves, beside it.
const CURVES_SVG: &str = "curves.svg";

/// `--runs`: 1 to [`MAX_RUNS`].
pub fn runs_arg() -> clap::builder::RangedI64ValueParser<u16> {
    clap::value_parser!(u16).range(1..=MAX_RUNS as i64)
}

/// One finished run, for the table.
struct Run {
    seed: u64,
    generations: usize,
    /// The generation its result is from, and that result's learning fitness.
    generation: usize,
    fitness: Option<f64>,
    /// Its result's mean on its own final choice's episodes.
    chosen: Option<f64>,
    /// Its generations' records, for the runs' learning curves.
    log: Vec<GenerationRecord>,
}

/// Runs `n` runs (at least 2) and picks the best result.
pub(super) fn evolve(cx: &Context, n: usize) -> Result<(), Failure> {
    let base = &cx.config;
    if base.ga.final_episodes == 0 {
        return Err(Failure::Input(
            "--runs compares the runs' results on fresh episodes: it needs \
             `ga.final_episodes` of at least 1 in the configuration"
                .to_string(),
        ));
    }
    let out = &cx.args.out;
    check_folder(out, cx.args.fresh)?;

    // `--jobs` runs at a time, each learning on the shared thread pool; a
    // batch with a failed run is the last.
    let jobs = usize::from(cx.args.jobs).clamp(1, n);
    let bars = (jobs > 1).then(MultiProgress::new);
    let ks: Vec<usize> = (0..n).collect();
    let mut runs = Vec::with_capacity(n);
    // Each run's result and the generation it is from, as the pick takes them.
    let mut results: Vec<(Rulebase, usize)> = Vec::with_capacity(n);
    for batch in ks.chunks(jobs) {
        let finished: Vec<Result<Finished, Failure>> = batch
            .par_iter()
            .map(|&k| finish(cx, k, n, bars.as_ref()))
            .collect();
        for f in finished {
            let (run, result) = f?;
            runs.push(run);
            results.push(result);
        }
    }

    let evaluator = learning::evaluator(base, &cx.dir, &cx.vocab, cx.mixed_in.as_ref())?;
    let learner = learner(cx, base, &evaluator);
    let bar = learning::episode_bar(
        ((n + 1) * learner.final_episodes()) as u64,
        "episodes",
        cx.args.quiet,
    );
    bar.set_message(format!("comparing the results of {n} runs"));
    let count = |p: Progress| {
        if let Progress::Episode = p {
            bar.inc(1);
        }
    };
    let pick = learner
        .pick(&results, &count)
        .expect("runs, and episodes to compare them on");
    bar.finish_and_clear();

    let best = learning::result_text(&pick.choice.rulebase, header(cx, &runs, &pick), &cx.expects);
    learning::write(&out.join(RUNS_CSV), table(&runs, &pick).as_bytes())?;
    let logs: Vec<&[GenerationRecord]> = runs.iter().map(|r| r.log.as_slice()).collect();
    let title = format!(
        "srmc evolve --runs {n}: {}, seeds {} to {}",
        base.setup_label(),
        runs[0].seed,
        runs[n - 1].seed
    );
    let curves = runs_curve_svg(&logs, srm_sim::BASELINE, &title);
    learning::write(&out.join(CURVES_SVG), curves.as_bytes())?;
    learning::write(&out.join("best.srm"), best.as_bytes())?;
    print!("{best}");
    Ok(())
}

/// A finished run: its row of the table, and its result (rulebase and the
/// generation it is from) for the pick.
type Finished = (Run, (Rulebase, usize));

/// Run `k` of `n`, started, resumed or reused.
fn finish(
    cx: &Context,
    k: usize,
    n: usize,
    bars: Option<&MultiProgress>,
) -> Result<Finished, Failure> {
    let config = run_config(&cx.config, k);
    let label = format!("seed {} (run {}/{n}): ", config.seed, k + 1);
    let dir = cx.args.out.join(format!("seed-{}", config.seed));
    let state = one_run(cx, &config, &dir, &label, bars)?;
    let Some((rb, generation)) = state.result() else {
        return Err(Failure::Input(format!(
            "the run in {} completed no generation",
            dir.display()
        )));
    };
    let run = Run {
        seed: config.seed,
        generations: state.generation,
        generation,
        fitness: rb.fitness,
        chosen: state.choice.as_ref().map(|c| c.scored.mean),
        log: state.log.clone(),
    };
    Ok((run, (rb.clone(), generation)))
}

/// Refuses an output folder that holds a single run, or a `best.srm` or
/// `curves.svg` that no runs account for (unless `fresh`).
fn check_folder(out: &Path, fresh: bool) -> Result<(), Failure> {
    std::fs::create_dir_all(out).map_err(|e| io("create", out, e))?;
    if out.join(CHECKPOINT).exists() {
        return Err(Failure::Input(format!(
            "{} holds a single run ({CHECKPOINT}): choose another --out for --runs",
            out.display()
        )));
    }
    if fresh || out.join(RUNS_CSV).exists() {
        return Ok(());
    }
    match ["best.srm", CURVES_SVG]
        .into_iter()
        .find(|f| out.join(f).exists())
    {
        Some(f) => Err(Failure::Input(format!(
            "{} holds {f} but no {RUNS_CSV}: pass --fresh to write over it, or choose another \
             --out",
            out.display()
        ))),
        None => Ok(()),
    }
}

/// The picked rulebase's header: where it comes from, how it was picked, and
/// how the other runs did.
fn header(cx: &Context, runs: &[Run], pick: &Pick) -> Vec<String> {
    let c = &cx.config;
    let s = &pick.choice.scored;
    let winner = &runs[pick.run];
    let fitness = pick.choice.rulebase.fitness.unwrap_or(0.0);
    let others: Vec<String> = runs
        .iter()
        .zip(&pick.scores)
        .filter(|(r, _)| r.seed != winner.seed)
        .map(|(r, score)| format!("seed {} {:.4}", r.seed, score.mean))
        .collect();
    vec![
        format!(
            "Evolved by srmc evolve --runs {} from {}: {}, seeds {} to {} (a folder each).",
            runs.len(),
            cx.name,
            c.setup_label(),
            runs[0].seed,
            runs[runs.len() - 1].seed,
        ),
        format!(
            "The best of the runs' results, each scored again on {} fresh episodes ({} per \
             scenario):",
            s.episodes, c.ga.final_episodes
        ),
        format!(
            "seed {} (generation {}), mean reward {:.4} ± {:.4} in them (fitness during \
             learning {fitness:.4}).",
            winner.seed, pick.choice.generation, s.mean, s.std
        ),
        format!("The other runs: {}.", others.join(", ")),
        format!(
            "That mean is the best of {} and flatters it; on {} further episodes, held out from \
             every choice: {:.4} ± {:.4}.",
            runs.len(),
            pick.held_out.n,
            pick.held_out.mean,
            pick.held_out.std
        ),
        format!(
            "Rules by strength; counts are from those {} episodes.",
            s.episodes
        ),
    ]
}

/// `runs.csv`: a row per run.
fn table(runs: &[Run], pick: &Pick) -> String {
    let mut csv = String::from(
        "run,seed,generations,generation,fitness,chosen_mean,pick_mean,pick_std,picked,\
         held_out_mean,held_out_std\n",
    );
    let figure = |x: Option<f64>| x.map(|x| format!("{x:.6}")).unwrap_or_default();
    for (k, (r, score)) in runs.iter().zip(&pick.scores).enumerate() {
        let Summary { mean, std, .. } = score;
        let picked = k == pick.run;
        let held_out = |x: f64| figure(picked.then_some(x));
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{mean:.6},{std:.6},{picked},{},{}",
            k + 1,
            r.seed,
            r.generations,
            r.generation,
            figure(r.fitness),
            figure(r.chosen),
            held_out(pick.held_out.mean),
            held_out(pick.held_out.std),
        );
    }
    csv
}
