//! A world step allocates nothing: sensing, deciding with the rule engine,
//! recording experience, moving, with and without noise and tracing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use srm_compiler::check::check_source;
use srm_compiler::lower::lower;
use srm_sim::{NoiseConfig, RuleController, SimConfig, World, builtin_setup};

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The allocations `f` makes on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    COUNT.with(Cell::get)
}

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
