#!/usr/bin/env bash
# Builds the wasm core for the page into www/pkg (ES module, for the served page and its
# worker) and reports its size; runs npm binaryen's wasm-opt (never Debian's: its binaryen 108
# emits wasm that browsers reject).
# --if-changed skips the build when www/pkg was built from the same sources (a hash of src/,
# Cargo.toml, Cargo.lock, .cargo/config.toml and this script, kept in www/pkg/.sources) and profile.
#   scripts/build-wasm.sh [--dev] [--if-changed]
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
profile=--release
if_changed=0
for arg in "$@"; do
  case "$arg" in
    --dev) profile=--dev ;;
    --if-changed) if_changed=1 ;;
    *) echo "build-wasm.sh: unknown option $arg (use --dev, --if-changed)" >&2; exit 2 ;;
  esac
done
wasm=www/pkg/bppt_bg.wasm
stamp=www/pkg/.sources
sources=$( { find src -type f -print0 | sort -z | xargs -0 sha256sum; sha256sum Cargo.toml Cargo.lock .cargo/config.toml scripts/build-wasm.sh; echo "$profile"; if [ -x node_modules/.bin/wasm-opt ]; then echo wasm-opt; fi; } | sha256sum | cut -d' ' -f1)
if [ "$if_changed" = 1 ] && [ -f "$wasm" ] && [ -f www/pkg/bppt.js ] && [ "$(cat "$stamp" 2>/dev/null)" = "$sources" ]; then
  echo "[build-wasm] $wasm is up to date (same sources)"
  exit 0
fi
rm -f "$stamp"   # a build that fails midway leaves no stamp to trust
log=$(mktemp)
if ! wasm-pack build $profile --target web --out-dir www/pkg --out-name bppt --no-typescript --no-pack >"$log" 2>&1; then
  cat "$log"; exit 1
fi
rm -f "$log"
before=$(stat -c %s "$wasm")
if [ "$profile" = --release ] && [ -x node_modules/.bin/wasm-opt ]; then
  node_modules/.bin/wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals "$wasm" -o "$wasm.opt"
  mv "$wasm.opt" "$wasm"
fi
after=$(stat -c %s "$wasm")
gz=$(gzip -9 -c "$wasm" | wc -c)
printf '[build-wasm] %s: %d bytes (%d before wasm-opt), %d bytes gzipped\n' "$wasm" "$after" "$before" "$gz"
echo "$sources" >"$stamp"
