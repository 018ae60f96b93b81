#!/usr/bin/env bash
# The flash the C interface takes in a firmware: libsrm built without the
# standard library for TARGET (default thumbv7em-none-eabihf, a Cortex-M4F;
# `rustup target add` it first), optimised for size, linked keeping every
# srm_* function and nothing unused, with the C heap's functions left to
# the firmware. Prints the code and constant bytes.
#
#   capi/firmware-size.sh [TARGET]
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:-thumbv7em-none-eabihf}
dir=target/firmware-size
CARGO_PROFILE_RELEASE_OPT_LEVEL=s CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
  cargo build --quiet --locked --release -p srm-capi --no-default-features \
  --target "$target" --target-dir "$dir" 2>&1 |
  grep -v -e '^$' -e 'dropping unsupported crate type `cdylib`' -e 'generated 1 warning' || true
lib=$dir/$target/release/libsrm.a
host=$(rustc -vV | sed -n 's/^host: //p')
lld=$(rustc --print sysroot)/lib/rustlib/$host/bin/rust-lld
keep=$(nm "$lib" 2> /dev/null | awk '$2 == "T" && $3 ~ /^srm_/ { print "--undefined=" $3 }' | sort -u)
"$lld" -flavor gnu --gc-sections $keep --defsym=malloc=0 --defsym=calloc=0 \
  --defsym=realloc=0 --defsym=free=0 --defsym=abort=0 -o "$dir/libsrm.elf" "$lib" 2> /dev/null
echo "$target: $(echo "$keep" | wc -l) srm_* functions linked"
size -A "$dir/libsrm.elf" | awk '$1 == ".text" { code = $2 } $1 == ".rodata" { data = $2 }
  END { print "code " code " bytes, constants " data " bytes" }'
