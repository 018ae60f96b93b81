//! Time to prove or refute an expectation, on random paper-like rulebases
//! of 8 to 256 rules over the standard vocabulary and 16 random
//! expectations each (conditions like a rule's, one or two actions, half of
//! them `NOT`): the figures are for all 16 at once, as `srmc check` proves
//! a file's (`verify_all`, the classes of states made once), and one at a
//! time (`verify`, made for each); the counts of those that hold, fail and
//! are left undecided are printed once per size.
//! `cargo bench -p srm-compiler --bench verify`.

mod support {
    pub mod rulegen;
}

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use srm_compiler::ast::{Expect, File, Ident, Item};
use srm_compiler::check::{check, standard_vocabulary};
use srm_compiler::verify::{DEFAULT_BUDGET, Verdict, verify, verify_all};
use support::rulegen;

fn no_files(_: &str) -> Result<String, String> {
    Err("no vocabulary files in this benchmark".into())
}

fn ident(name: String) -> Ident {
    Ident { name, span: 0..0 }
}

fn proving(c: &mut Criterion) {
    let vocab = standard_vocabulary();
    let mut group = c.benchmark_group("verify");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(10);
    for n in [8, 32, 64, 256] {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let mut items: Vec<Item> = rulegen::rules(&mut rng, &vocab, n)
            .into_iter()
            .map(Item::Rule)
            .collect();
        for e in 0..16 {
            let k = rng.random_range(1..=2);
            let actions = rand::seq::index::sample(&mut rng, vocab.actions.len(), k)
                .into_iter()
                .map(|a| ident(vocab.actions[a].name.clone()))
                .collect();
            items.push(Item::Expect(Expect {
                name: ident(format!("E{e}")),
                condition: rulegen::rule(&mut rng, &vocab, String::new()).condition,
                negated: rng.random_bool(0.5),
                actions,
                params: Vec::new(),
                then_span: 0..0,
                span: 0..0,
            }));
        }
        let checked = check(&File { items }, &no_files);
        let tally =
            |want: fn(&Verdict) -> bool| checked.verdicts.iter().filter(|v| want(v)).count();
        eprintln!(
            "{n} rules: of {} expectations, {} hold, {} fail, {} undecided",
            checked.expects.len(),
            tally(|v| *v == Verdict::Holds),
            tally(|v| matches!(v, Verdict::Fails(_))),
            tally(|v| *v == Verdict::Undecided),
        );
        let (rules, expects) = (&checked.rules, &checked.expects);
        let all = BenchmarkId::new("all at once", format!("{n} rules"));
        group.bench_function(all, |b| {
            b.iter(|| black_box(verify_all(rules, expects, &vocab, DEFAULT_BUDGET)))
        });
        let each = BenchmarkId::new("one at a time", format!("{n} rules"));
        group.bench_function(each, |b| {
            b.iter(|| {
                for e in expects {
                    black_box(verify(rules, e, &vocab, DEFAULT_BUDGET));
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, proving);
criterion_main!(benches);
