//! Nanoseconds per decision, the decision-table engine against the
//! tree-walking reference evaluator, on the same random type-correct
//! rulebases (8 to 256 rules, checked and lowered) and percepts (0 to 20
//! tracks) against the standard vocabulary. Each iteration decides on the
//! next of 1024 different percepts. `cargo bench -p srm-compiler --bench
//! engine` measures wall time with criterion; on a loaded machine,
//! `SRM_BENCH_CPU=SECONDS cargo bench -p srm-compiler --bench engine`
//! instead prints the table of CPU time per decision (the thread's own, at
//! least SECONDS of it per measurement, the lowest of `SRM_BENCH_ROUNDS`
//! measurements, default 3, engine and reference alternating), which other
//! processes inflate less.

mod support {
    pub mod rulegen;
}
#[path = "../../runtime/benches/support/cpu_time.rs"]
mod cpu_time;

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use srm_compiler::ast::Rule;
use srm_compiler::check::{check_rule, standard_vocabulary};
use srm_compiler::lower::lower;
use srm_compiler::reference;
use srm_compiler::vocab::Vocabulary;
use srm_runtime::{Percept, Program, Scratch, decide};
use support::rulegen;

const PERCEPTS: usize = 1024;
const RULES: [usize; 4] = [8, 32, 64, 256];
const TRACKS: [usize; 4] = [0, 5, 10, 20];

/// A rulebase of `n` rules, as syntax trees and lowered, and for each track
/// count its percepts; all from seed `n`.
struct Case {
    rules: Vec<Rule>,
    program: Program,
    views: Vec<(usize, Vec<Percept>)>,
}

fn case(vocab: &Vocabulary, n: usize) -> Case {
    let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
    let rules = rulegen::rules(&mut rng, vocab, n);
    let checked: Vec<_> = rules
        .iter()
        .map(|r| check_rule(r, vocab).expect("type-correct"))
        .collect();
    let program = lower(&checked, vocab);
    let views = TRACKS
        .iter()
        .map(|&tracks| {
            let views = (0..PERCEPTS)
                .map(|_| rulegen::percept(&mut rng, vocab, tracks))
                .collect();
            (tracks, views)
        })
        .collect();
    Case {
        rules,
        program,
        views,
    }
}

/// One engine decision on the `i`-th percept (cycling), and one reference
/// evaluation; the tie breaks draw from `rng`.
struct Deciders<'a> {
    case: &'a Case,
    views: &'a [Percept],
    vocab: &'a Vocabulary,
    scratch: Scratch,
    rng: ChaCha8Rng,
    i: usize,
}

impl<'a> Deciders<'a> {
    fn new(case: &'a Case, views: &'a [Percept], vocab: &'a Vocabulary) -> Self {
        Deciders {
            case,
            views,
            vocab,
            scratch: Scratch::new(&case.program),
            rng: ChaCha8Rng::seed_from_u64(1),
            i: 0,
        }
    }

    fn engine(&mut self) {
        self.i = (self.i + 1) % PERCEPTS;
        let p = &self.case.program;
        let d = decide(
            p,
            black_box(&self.views[self.i]),
            &mut self.rng,
            &mut self.scratch,
        );
        black_box(d);
    }

    fn reference(&mut self) {
        self.i = (self.i + 1) % PERCEPTS;
        black_box(reference::evaluate(
            &self.case.rules,
            self.vocab,
            black_box(&self.views[self.i]),
            &mut self.rng,
        ));
    }
}

fn engine_vs_reference(c: &mut Criterion) {
    let vocab = standard_vocabulary();
    let mut group = c.benchmark_group("decision");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    for n in RULES {
        let case = case(&vocab, n);
        for (tracks, views) in &case.views {
            let id = |what: &str| {
                BenchmarkId::new(format!("{what}/{n} rules"), format!("{tracks} tracks"))
            };
            let mut d = Deciders::new(&case, views, &vocab);
            group.bench_function(id("engine"), |b| b.iter(|| d.engine()));
            group.bench_function(id("reference"), |b| b.iter(|| d.reference()));
        }
    }
    group.finish();
}

/// The CPU-time table, a Markdown row per rulebase: each figure the lowest
/// of `rounds` measurements, the engine's and the reference's alternating.
fn cpu_table(seconds: f64, rounds: usize) {
    let vocab = standard_vocabulary();
    let ns = |v: f64| {
        if v < 1e3 {
            format!("{v:.0} ns")
        } else {
            format!("{:.2} us", v / 1e3)
        }
    };
    println!("| rules | tracks | engine | reference | ratio |");
    println!("| ---: | ---: | ---: | ---: | ---: |");
    for n in RULES {
        let case = case(&vocab, n);
        let (mut engine, mut refer) = (Vec::new(), Vec::new());
        for (_, views) in &case.views {
            let mut d = Deciders::new(&case, views, &vocab);
            let (mut e, mut r) = (f64::INFINITY, f64::INFINITY);
            for _ in 0..rounds {
                e = e.min(cpu_time::cpu_ns_per_call(seconds, || d.engine()));
                r = r.min(cpu_time::cpu_ns_per_call(seconds, || d.reference()));
            }
            engine.push(e);
            refer.push(r);
        }
        let join = |xs: Vec<String>| xs.join(" / ");
        println!(
            "| {n} | {} | {} | {} | {} |",
            join(TRACKS.iter().map(|t| t.to_string()).collect()),
            join(engine.iter().map(|&e| ns(e)).collect()),
            join(refer.iter().map(|&r| ns(r)).collect()),
            join(
                engine
                    .iter()
                    .zip(&refer)
                    .map(|(e, r)| format!("{:.0}x", r / e))
                    .collect()
            ),
        );
    }
}

fn main() {
    if let Ok(seconds) = std::env::var("SRM_BENCH_CPU") {
        let rounds = std::env::var("SRM_BENCH_ROUNDS").map_or(3, |r| {
            r.parse().expect("SRM_BENCH_ROUNDS=N, a number of rounds")
        });
        cpu_table(seconds.parse().expect("SRM_BENCH_CPU=SECONDS"), rounds);
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    engine_vs_reference(&mut c);
    c.final_summary();
}
