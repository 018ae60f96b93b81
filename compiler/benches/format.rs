//! Time to format a rule file with `format_source` (parse, print with the
//! comments put back, and verify by parsing again), and to print a parsed
//! tree with `print_file` (what the learner does with evolved rulebases), on
//! the commented a priori rulebase repeated to 100 KB and 1 MB.
//! `cargo bench -p srm-compiler --bench format`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use srm_compiler::print::print_file;
use srm_compiler::{format_source, parse};

const APRIORI: &str = include_str!("../../stdlib/apriori.srm");

fn formatting(c: &mut Criterion) {
    let mut group = c.benchmark_group("format");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(10);
    for kb in [100, 1000] {
        let src = APRIORI.repeat(kb * 1000 / APRIORI.len() + 1);
        let (file, diags) = parse(&src);
        assert!(diags.is_empty(), "{diags:?}");
        group.throughput(Throughput::Bytes(src.len() as u64));
        group.bench_function(BenchmarkId::new("format_source", format!("{kb} KB")), |b| {
            b.iter(|| black_box(format_source(black_box(&src))))
        });
        group.bench_function(BenchmarkId::new("print_file", format!("{kb} KB")), |b| {
            b.iter(|| black_box(print_file(black_box(&file))))
        });
    }
    group.finish();
}

criterion_group!(benches, formatting);
criterion_main!(benches);
