#!/usr/bin/env bash
# Fuzzes the program loader on the stable toolchain: `runtime/fuzz/run.sh
# [SECONDS]` (default 60). Builds the libFuzzer target `load` with
# sanitizer-coverage instrumentation (what `cargo fuzz` does, less the
# address sanitizer, which needs nightly; the runtime has no `unsafe`),
# seeds a corpus with the example programs compiled by `srmc build`, and
# runs libFuzzer on it. Crashes land in `runtime/fuzz/artifacts/`. With a
# nightly toolchain, `cargo +nightly fuzz run load` from `runtime/` works too.
set -euo pipefail
seconds="${1:-60}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
target="$(rustc -vV | sed -n 's/^host: //p')"

flags=(
  -Cpasses=sancov-module
  -Cllvm-args=-sanitizer-coverage-level=4
  -Cllvm-args=-sanitizer-coverage-inline-8bit-counters
  -Cllvm-args=-sanitizer-coverage-pc-table
  -Cllvm-args=-sanitizer-coverage-trace-compares
  --cfg fuzzing
  -Cdebug-assertions
  -Coverflow-checks
)
# `--target` keeps the instrumentation out of build scripts.
(cd "$here" && RUSTFLAGS="${flags[*]}" cargo build --release --target "$target" --bin load)

corpus="$here/corpus/load"
mkdir -p "$corpus" "$here/artifacts"
(cd "$root" && cargo build --release -q -p srmc)
for f in "$root"/examples/*.srm "$root"/stdlib/apriori.srm; do
  "$root/target/release/srmc" build "$f" -o "$corpus/$(basename "$f" .srm).srmb" >/dev/null
done

"$here/target/$target/release/load" "$corpus" \
  -artifact_prefix="$here/artifacts/" -max_len=4096 -max_total_time="$seconds"
