//! A decision allocates nothing, nor does giving the engine new strengths: a
//! counting allocator sees no allocation on this thread while the engine
//! decides, over many percepts, strengths and programs.

#[path = "../../tests/support/counting_alloc.rs"]
mod counting_alloc;

mod common;

use common::*;
use counting_alloc::allocations;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_runtime::{Program, Scratch, decide};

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
        // Learned strengths: many ties, set anew every ten decisions.
        let learned: Vec<Vec<f64>> = (0..10)
            .map(|k| (0..n).map(|r| ((r * k) % 7) as f64 / 7.0).collect())
            .collect();
        let mut fired = 0;
        let count = allocations(|| {
            for (i, v) in views.iter().enumerate() {
                if i % 10 == 0 {
                    scratch.set_strengths(&learned[i / 10]);
                }
                fired += decide(&p, v, &mut rng, &mut scratch).is_some() as usize;
            }
        });
        assert_eq!(count, 0, "{n} rules");
        assert!(fired > 0);
    }
}
