//! Robot-steps per second: one robot sensing, deciding with
//! `stdlib/apriori.srm` through the rule engine, and moving one step.
//!
//! `cargo bench -p srm-sim --bench world`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use srm_compiler::check::check_source;
use srm_compiler::lower::lower;
use srm_sim::{RuleController, SimConfig, World, builtin_setup};

fn robot_steps(c: &mut Criterion) {
    let text = include_str!("../../stdlib/apriori.srm");
    let (_, checked) = check_source(text, &|p| Err(format!("no file {p}")));
    let program = lower(&checked.rules, &checked.vocab);
    let strengths = program.strengths().to_vec();
    let mut group = c.benchmark_group("robot-steps");
    for (name, setup) in [
        ("setup 1, 8 rooms, 10 robots", "1"),
        ("setup 5c, 30 rooms, 35 robots", "5c"),
    ] {
        let scenario = builtin_setup(setup).unwrap().scenarios[0].clone();
        let mut world = World::new(&scenario, &SimConfig::default());
        let mut controller =
            RuleController::new(&program, &strengths, scenario.robots.len()).unwrap();
        let mut episode = 0;
        group.throughput(Throughput::Elements(scenario.robots.len() as u64));
        group.bench_function(name, |b| {
            b.iter(|| {
                if world.done() {
                    episode += 1;
                    world.reset(0, episode);
                }
                world.step(&mut controller);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, robot_steps);
criterion_main!(benches);
