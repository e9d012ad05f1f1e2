#!/usr/bin/env bash
# Builds the wasm core for the page into www/pkg (ES module, for the served page and its
# worker) and reports its size; runs npm binaryen's wasm-opt (never Debian's: its binaryen 108
# emits wasm that browsers reject).
#   scripts/build-wasm.sh [--dev]
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
profile=--release
[ "${1:-}" = "--dev" ] && profile=--dev
log=$(mktemp)
if ! wasm-pack build $profile --target web --out-dir www/pkg --out-name bppt --no-typescript --no-pack >"$log" 2>&1; then
  cat "$log"; exit 1
fi
rm -f "$log"
wasm=www/pkg/bppt_bg.wasm
before=$(stat -c %s "$wasm")
if [ "$profile" = --release ] && [ -x node_modules/.bin/wasm-opt ]; then
  node_modules/.bin/wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals "$wasm" -o "$wasm.opt"
  mv "$wasm.opt" "$wasm"
fi
after=$(stat -c %s "$wasm")
gz=$(gzip -9 -c "$wasm" | wc -c)
printf '[build-wasm] %s: %d bytes (%d before wasm-opt), %d bytes gzipped\n' "$wasm" "$after" "$before" "$gz"
