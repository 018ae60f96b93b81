//! A world step allocates nothing: sensing, deciding with the rule engine,
//! recording experience, moving, with and without noise and tracing.

#[path = "../../tests/support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;
use srm_compiler::check::check_source;
use srm_compiler::lower::lower;
use srm_sim::{NoiseConfig, RuleController, SimConfig, World, builtin_setup};

#[test]
fn stepping_the_world_allocates_nothing() {
    let (_, checked) = check_source(include_str!("../../stdlib/apriori.srm"), &|p| {
        Err(p.to_string())
    });
    let program = lower(&checked.rules, &checked.vocab);
    let strengths = program.strengths().to_vec();
    for (setup, noise, trace) in [
        ("1", None, false),
        ("3-35", Some(NoiseConfig::default()), true),
    ] {
        let scenario = builtin_setup(setup).unwrap().scenarios[0].clone();
        let mut world = World::new(
            &scenario,
            &SimConfig {
                noise,
                trace,
                ..SimConfig::default()
            },
        );
        let c = RuleController::new(&program, &strengths, scenario.robots.len()).unwrap();
        let pool = c.new_pool(64);
        let mut c = c.with_pool(pool);
        world.reset(1, 1);
        let n = allocations(|| {
            for _ in 0..300 {
                world.step(&mut c);
            }
        });
        assert_eq!(n, 0, "setup {setup}: {n} allocations in 300 steps");
        assert_eq!(c.pool().unwrap().steps, 300 * scenario.robots.len() as u64);
        // Resetting for the next episode reuses the memory too.
        let n = allocations(|| {
            world.reset(1, 2);
            c.pool_mut().unwrap().clear(1, 2);
        });
        assert_eq!(n, 0, "setup {setup}: reset allocated");
    }
}
