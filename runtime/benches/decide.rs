//! Nanoseconds per decision: random paper-like rulebases of 8 to 256 rules,
//! percepts with 0 to 20 tracks. Each iteration decides on the next of 1024
//! different percepts, so branch predictors cannot learn one state.
//! `cargo bench -p srm-runtime`; the engine against the tree-walking
//! reference is `cargo bench -p srm-compiler`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_runtime::{Program, Scratch, decide};

const PERCEPTS: usize = 1024;

fn decisions(c: &mut Criterion) {
    let mut group = c.benchmark_group("decide");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    for n in [8, 32, 64, 256] {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let rules: Vec<_> = (0..n)
            .map(|i| common::random_rule(&mut rng, format!("R{i}")))
            .collect();
        let program = Program::build(1, common::signature(), &rules).unwrap();
        for tracks in [0, 5, 10, 20] {
            let views: Vec<_> = (0..PERCEPTS)
                .map(|_| common::random_percept(&mut rng, tracks))
                .collect();
            let mut scratch = Scratch::new(&program);
            let mut i = 0;
            group.bench_function(
                BenchmarkId::new(format!("{n} rules"), format!("{tracks} tracks")),
                |b| {
                    b.iter(|| {
                        i = (i + 1) % PERCEPTS;
                        let d = decide(&program, black_box(&views[i]), &mut rng, &mut scratch);
                        black_box(d)
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, decisions);
criterion_main!(benches);
