#!/usr/bin/env bash
# Browser tests of the planner page: headless Debian Chromium driven by playwright-core
# (tests/browser/run.mjs starts its own static server on a free port).
# Installs what is missing (skips what is there) and rebuilds the wasm core when it is missing
# or its sources changed (scripts/build-wasm.sh --if-changed); --rebuild builds it anyway.
#   scripts/test-browser.sh [--rebuild]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --browser
if [ "${1:-}" = "--rebuild" ]; then
  bash scripts/build-wasm.sh
else
  bash scripts/build-wasm.sh --if-changed
fi
node tests/browser/run.mjs
# Issue 31: the page as a lesson (first screen, layers, playground, bugs, drag latency).
node tests/browser/lesson.mjs
# Issue 30: hostile files through the page's Import (a message, the map kept, the page live).
node tests/browser/hostile.mjs
# Issue 28: the side view under the map, buildings' heights and the vehicle's band edited.
node tests/browser/side.mjs
# The single-file page, opened from file:// as course material would be.
node scripts/build-single.mjs
node tests/browser/single.mjs
# <bppt-planner> in a long course page with hostile CSS, its plans compared with the native
# CLI's (built here when missing; scripts/test.sh's cargo test built it already).
cargo build --quiet --bin bppt
BPPT_BIN="$(cargo metadata --format-version 1 --no-deps | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).target_directory))')/debug/bppt" \
  node tests/element/run.mjs
