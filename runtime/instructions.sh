#!/usr/bin/env bash
# Instructions per decision, by function: `runtime/instructions.sh RULES
# TRACKS`. Unlike time on a shared machine, the count does not vary between
# runs, so it shows what a change to the engine saves. Runs the decision
# probe (`examples/decide_probe.rs`: the benchmark's random rulebase, 1024
# percepts) under valgrind's callgrind twice, for 20,000 and 60,000
# decisions, and divides the difference by 40,000, which leaves out building
# the rules and percepts. Counts are exclusive: a function's own
# instructions, those of what is inlined into it included. Needs valgrind.
set -euo pipefail
rules="${1:?usage: instructions.sh RULES TRACKS}"
tracks="${2:?usage: instructions.sh RULES TRACKS}"
root="$(cd "$(dirname "$0")/.." && pwd)"
(cd "$root" && cargo build --release -q -p srm-runtime --example decide_probe)
probe="$root/target/release/examples/decide_probe"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# Prints "function<TAB>instructions" for a run of $1 decisions, sorted.
count() {
  valgrind --tool=callgrind --callgrind-out-file="$work/out" \
    "$probe" "$rules" "$tracks" "$1" >/dev/null 2>&1
  callgrind_annotate --auto=no --threshold=100 "$work/out" |
    sed -n 's/^ *\([0-9,]*\) ([ 0-9.]*%)  /\1 /p' | tr -d , |
    awk '{ n = $1; $1 = ""; sub(/^ /, ""); sub(/^[^:]*:/, ""); sub(/ \[.*/, ""); s[$0] += n }
         END { for (f in s) print f "\t" s[f] }' | sort -t "$(printf '\t')" -k1,1
}
count 20000 >"$work/a"
count 60000 >"$work/b"
echo "$rules rules, $tracks tracks: instructions per decision"
join -t "$(printf '\t')" -a2 -e0 -o 0,1.2,2.2 "$work/a" "$work/b" |
  awk -F '\t' '{ d = ($3 - $2) / 40000 }
               $1 == "PROGRAM TOTALS" { total = d; next }
               d >= 1 { printf "%8.0f  %s\n", d, $1 }
               END { printf "%8.0f  in all\n", total }' | sort -rn
