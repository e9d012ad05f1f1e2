#!/usr/bin/env bash
# Builds dist/bppt.html, the planner as one self-contained file that works from file://.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
bash scripts/setup.sh
bash scripts/build-wasm.sh
node scripts/build-single.mjs
