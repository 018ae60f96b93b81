//! Nanoseconds per decision, the decision-table engine against the
//! tree-walking reference evaluator, on the same random type-correct
//! rulebases (8 to 256 rules, checked and lowered) and percepts (0 to 20
//! tracks) against the standard vocabulary. Each iteration decides on the
//! next of 1024 different percepts. `cargo bench -p srm-compiler`.

mod support {
    pub mod rulegen;
}

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::check::{check_rule, standard_vocabulary};
use srm_compiler::lower::lower;
use srm_compiler::reference;
use srm_runtime::{Scratch, decide};
use support::rulegen;

const PERCEPTS: usize = 1024;

fn engine_vs_reference(c: &mut Criterion) {
    let vocab = standard_vocabulary();
    let mut group = c.benchmark_group("decision");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    for n in [8, 32, 64, 256] {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let rules = rulegen::rules(&mut rng, &vocab, n);
        let checked: Vec<_> = rules
            .iter()
            .map(|r| check_rule(r, &vocab).expect("type-correct"))
            .collect();
        let program = lower(&checked, &vocab);
        for tracks in [0, 5, 10, 20] {
            let views: Vec<_> = (0..PERCEPTS)
                .map(|_| rulegen::percept(&mut rng, &vocab, tracks))
                .collect();
            let id = |what: &str| {
                BenchmarkId::new(format!("{what}/{n} rules"), format!("{tracks} tracks"))
            };
            let mut scratch = Scratch::new(&program);
            let mut i = 0;
            group.bench_function(id("engine"), |b| {
                b.iter(|| {
                    i = (i + 1) % PERCEPTS;
                    let d = decide(
                        &program,
                        program.strengths(),
                        black_box(&views[i]),
                        &mut rng,
                        &mut scratch,
                    );
                    black_box(d)
                })
            });
            group.bench_function(id("reference"), |b| {
                b.iter(|| {
                    i = (i + 1) % PERCEPTS;
                    black_box(reference::evaluate(
                        &rules,
                        &vocab,
                        black_box(&views[i]),
                        &mut rng,
                    ))
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, engine_vs_reference);
criterion_main!(benches);
