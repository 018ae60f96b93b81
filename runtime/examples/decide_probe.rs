//! CPU time per decision, for measuring on a loaded machine: wall time
//! counts the time other processes hold the core, the thread's CPU time
//! (`benches/support/cpu_time.rs`, Linux) does not.
//!
//! `cargo run --release -p srm-runtime --example decide_probe -- RULES TRACKS [DECISIONS]`
//! builds a random paper-like rulebase of RULES rules (the benchmark's,
//! `benches/decide.rs`, same seed), makes 1024 different percepts of TRACKS
//! tracks, and decides DECISIONS times (default 20 million) cycling through
//! them. It prints CPU and wall nanoseconds per decision; the rest of the
//! run (building, percepts) is outside the timed part.

#[path = "../tests/common/mod.rs"]
mod common;
#[path = "../benches/support/cpu_time.rs"]
mod cpu_time;

use std::hint::black_box;
use std::time::Instant;

use cpu_time::thread_cpu_ns;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_runtime::{Program, Scratch, decide};

const PERCEPTS: usize = 1024;

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("numbers: RULES TRACKS [DECISIONS]"))
        .collect();
    let (rules, tracks) = match args[..] {
        [r, t, ..] => (r, t),
        _ => panic!("usage: decide_probe RULES TRACKS [DECISIONS]"),
    };
    let decisions = args.get(2).copied().unwrap_or(20_000_000);

    let mut rng = ChaCha8Rng::seed_from_u64(rules as u64);
    let specs: Vec<_> = (0..rules)
        .map(|i| common::random_rule(&mut rng, format!("R{i}")))
        .collect();
    let program = Program::build(1, common::signature(), &specs).expect("valid rules");
    let views: Vec<_> = (0..PERCEPTS)
        .map(|_| common::random_percept(&mut rng, tracks))
        .collect();
    let mut scratch = Scratch::new(&program);

    let (cpu, wall) = (thread_cpu_ns(), Instant::now());
    let mut fired = 0usize;
    for i in 0..decisions {
        let d = decide(
            &program,
            black_box(&views[i % PERCEPTS]),
            &mut rng,
            &mut scratch,
        );
        fired += usize::from(black_box(d).is_some());
    }
    let (cpu, wall) = (thread_cpu_ns() - cpu, wall.elapsed());
    let per = |ns: f64| ns / decisions as f64;
    println!(
        "{rules} rules, {tracks} tracks: {:.1} ns CPU, {:.1} ns wall per decision ({:.0}% fired)",
        per(cpu as f64),
        per(wall.as_nanos() as f64),
        100.0 * fired as f64 / decisions as f64
    );
}
