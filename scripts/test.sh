#!/usr/bin/env bash
# Sets up what is missing and runs every check: format and lints (`cargo fmt --check`,
# `cargo clippy`), native tests (`cargo test`), the exported missions in real ground-station
# parsers (`scripts/test-missions.sh`), the wasm API in Node
# (`wasm-pack test --node -- --test wasm`), the page and the <bppt-planner> element in headless
# Chromium, the npm package (`scripts/test-npm.sh`) and the Python package
# (`scripts/test-python.sh`).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
bash scripts/setup.sh --browser
echo "[test] cargo fmt --check"
cargo fmt --check
echo "[test] cargo clippy"
cargo clippy --all-targets --quiet -- -D warnings
echo "[test] cargo test"
cargo test --quiet
echo "[test] missions read back by pymavlink, MAVSDK and shapely"
bash scripts/test-missions.sh
echo "[test] speed profiles against TOPP-RA (toppra), limits checked on the exact curvature"
bash scripts/test-profiles.sh
# Only tests/wasm.rs holds wasm tests: the other integration-test crates would each be
# compiled to wasm (about 10 minutes) to run none.
echo "[test] wasm-pack test --node -- --test wasm"
wasm-pack test --node -- --test wasm
if [ -f scripts/test-browser.sh ]; then
  echo "[test] browser tests (headless Chromium)"
  bash scripts/test-browser.sh
fi
# After the browser tests, which built www/pkg: the package reuses that build.
echo "[test] npm package: Node, tsc --strict, Chromium (scripts/test-npm.sh)"
bash scripts/test-npm.sh
echo "[test] Python package: the wheel built and installed into target/python-venv, pytest (scripts/test-python.sh)"
bash scripts/test-python.sh
echo "[test] all passed"
