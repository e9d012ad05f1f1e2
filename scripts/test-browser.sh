#!/usr/bin/env bash
# Browser tests of the planner page: headless Debian Chromium driven by playwright-core.
# Builds the wasm core first if it is missing (pass --rebuild to build it anyway).
#   scripts/test-browser.sh [--rebuild]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f www/pkg/bppt_bg.wasm ] || [ "${1:-}" = "--rebuild" ]; then
  bash scripts/setup.sh --browser
  bash scripts/build-wasm.sh
fi
[ -d node_modules/playwright-core ] || npm ci --no-audit --no-fund --silent
exec node tests/browser/run.mjs
