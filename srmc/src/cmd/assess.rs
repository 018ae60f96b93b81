//! `srmc assess RULES.srm --setup ID`: the paper's performance metric for a
//! fixed rulebase: the reward of equation (2) over every scenario of a setup
//! and several seeds, as mean ± standard deviation.

use std::process::ExitCode;

use srm_learn::assess::{Summary, rewards};
use srm_learn::config::setup_list;
use srm_learn::experiment::protocol::MAX_SEEDS;
use srm_learn::sim_eval::{SimEvaluator, setup_catalogue};

use crate::cmd::check::Color;
use crate::program_file::rulebase;

/// Score a rulebase on a Table 1 setup: mean ± std of equation (2).
#[derive(clap::Args)]
pub struct Args {
    /// The rule file (`-` reads standard input), or a compiled `.srmb` of
    /// the standard vocabulary.
    file: String,
    /// The Table 1 setup: 1, 2, 3 (or 3-15 .. 3-35), 4a, 4b, 4c, 5a, 5b, 5c, 6.
    #[arg(long, default_value = "1")]
    setup: String,
    /// Episodes per scenario, each with its own random streams (seeds 1..=N),
    /// at most 10000 (as in an experiment protocol).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=MAX_SEEDS))]
    seeds: u64,
    /// Run with the simulator's noise model (the stand-in for hardware).
    #[arg(long)]
    noise: bool,
    /// Colour in diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

/// The seed all assessments key their episodes under, apart from the
/// learner's streams.
pub const ASSESS_SEED: u64 = 0xA55E55;

pub fn run(args: Args) -> ExitCode {
    let (program, vocab) = match rulebase(&args.file, args.color) {
        Ok(r) => r,
        Err(code) => return code,
    };
    let known = setup_catalogue();
    if !known.iter().any(|(id, _)| *id == args.setup) {
        let ids = setup_list(known.iter().map(|(id, _)| id.as_str()));
        eprintln!("error: no setup `{}`; choose one of {ids}", args.setup);
        return ExitCode::from(2);
    }
    let eval = match SimEvaluator::for_setup(&args.setup, None, args.noise, ASSESS_SEED, &vocab) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let strengths = program.strengths().to_vec();
    let seeds: Vec<u64> = (1..=args.seeds).collect();
    let all = rewards(&eval, eval.n_scenarios(), &program, &strengths, &seeds);
    for (k, chunk) in all.chunks(seeds.len()).enumerate() {
        println!("scenario {k}: {}", Summary::of(chunk));
    }
    println!(
        "setup {}{}: reward {} over {} scenarios x {} seeds",
        args.setup,
        if args.noise { " with noise" } else { "" },
        Summary::of(&all),
        eval.n_scenarios(),
        seeds.len()
    );
    ExitCode::SUCCESS
}
