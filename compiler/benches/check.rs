//! Time to check a whole rule file (names, types, normal form, and the
//! duplicate and shadowed-rule warnings across rules), on random
//! type-correct rulebases of 100 to 4000 rules against the standard
//! vocabulary, already parsed. `cargo bench -p srm-compiler --bench check`.

mod support {
    pub mod rulegen;
}

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::ast::{File, Item};
use srm_compiler::check::{check, check_rule, lint, standard_vocabulary};
use support::rulegen;

fn no_files(_: &str) -> Result<String, String> {
    Err("no vocabulary files in this benchmark".into())
}

fn checking(c: &mut Criterion) {
    let vocab = standard_vocabulary();
    let mut group = c.benchmark_group("check");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for n in [100, 1000, 4000] {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let rules = rulegen::rules(&mut rng, &vocab, n);
        let checked: Vec<_> = rules
            .iter()
            .map(|r| check_rule(r, &vocab).expect("type-correct"))
            .collect();
        let file = File {
            items: rules.into_iter().map(Item::Rule).collect(),
        };
        group.bench_function(BenchmarkId::new("file", format!("{n} rules")), |b| {
            b.iter(|| black_box(check(black_box(&file), &no_files)))
        });
        group.bench_function(BenchmarkId::new("lint", format!("{n} rules")), |b| {
            b.iter(|| black_box(lint(black_box(&checked), &vocab)))
        });
    }
    group.finish();
}

criterion_group!(benches, checking);
criterion_main!(benches);
