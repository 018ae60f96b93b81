//! A decision allocates nothing: a counting allocator sees no allocation on
//! this thread while the engine decides, over many percepts and programs.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_runtime::{Program, Scratch, decide};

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
fn deciding_allocates_nothing() {
    assert_eq!(allocations(|| drop(vec![1u8])), 1, "the counter counts");
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for n in [1, 64, 200] {
        let rules: Vec<_> = (0..n)
            .map(|i| random_rule(&mut rng, format!("R{i}")))
            .collect();
        let p = Program::build(1, signature(), &rules).unwrap();
        let views: Vec<_> = (0..100).map(|i| random_percept(&mut rng, i % 21)).collect();
        let mut scratch = Scratch::new(&p);
        let mut fired = 0;
        let count = allocations(|| {
            for v in &views {
                fired += decide(&p, p.strengths(), v, &mut rng, &mut scratch).is_some() as usize;
            }
        });
        assert_eq!(count, 0, "{n} rules");
        assert!(fired > 0);
    }
}
