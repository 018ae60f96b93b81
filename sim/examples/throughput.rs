//! Runs a fixed number of world steps of a built-in setup's first scenario
//! with `stdlib/apriori.srm`, and prints robot-steps per second of wall time.
//! On a busy machine, run it under `perf stat -e task-clock` and divide the
//! robot-steps by the task clock instead: that is the per-core figure.
//!
//! `cargo run --release -p srm-sim --example throughput -- [SETUP] [STEPS]`

use std::time::Instant;

use srm_compiler::check::check_source;
use srm_compiler::lower::lower;
use srm_sim::{RuleController, SimConfig, World, builtin_setup};

fn main() {
    let mut args = std::env::args().skip(1);
    let setup = args.next().unwrap_or_else(|| "1".into());
    let steps: u64 = args
        .next()
        .map_or(20_000, |s| s.parse().expect("STEPS is a number"));
    let (_, checked) = check_source(include_str!("../../stdlib/apriori.srm"), &|p| {
        Err(p.to_string())
    });
    let program = lower(&checked.rules, &checked.vocab);
    let strengths = program.strengths().to_vec();
    let scenario = builtin_setup(&setup).expect("a built-in setup").scenarios[0].clone();
    let mut world = World::new(&scenario, &SimConfig::default());
    let mut controller = RuleController::new(&program, &strengths, scenario.robots.len()).unwrap();
    let start = Instant::now();
    let mut episode = 0;
    for _ in 0..steps {
        if world.done() {
            episode += 1;
            world.reset(0, episode);
        }
        world.step(&mut controller);
    }
    let robot_steps = steps * scenario.robots.len() as u64;
    let secs = start.elapsed().as_secs_f64();
    println!(
        "{robot_steps} robot-steps in {secs:.3} s: {:.0} robot-steps/s",
        robot_steps as f64 / secs
    );
}
