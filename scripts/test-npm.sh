#!/usr/bin/env bash
# The npm package as its users get it: builds it (scripts/build-npm.sh), installs the .tgz
# into a fresh consumer folder (target/npm/consumer), then runs there a plain ES-module
# consumer in Node (tests/npm/consumer.mjs, node:test: each plan compared with the native
# CLI's), tsc --strict over a typed consumer (tests/npm/types.ts) and over the real results
# the Node consumer wrote as typed literals (results.ts), and the package in headless
# Chromium (tests/npm/browser.mjs).
#   scripts/test-npm.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
repo=$PWD
bash scripts/build-npm.sh
# The native CLI the plans are compared with (scripts/test.sh's cargo test built it already).
cargo build --quiet --bin bppt
bin="$(cargo metadata --format-version 1 --no-deps | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).target_directory))')/debug/bppt"
version=$(node -p 'require("./target/npm/bppt/package.json").version')
consumer=target/npm/consumer
rm -rf "$consumer"
mkdir -p "$consumer"
cp tests/npm/consumer.mjs tests/npm/same-plan.mjs tests/npm/types.ts tests/npm/tsconfig.json tests/npm/page.html "$consumer/"
echo '{"name": "bppt-consumer", "private": true, "type": "module"}' >"$consumer/package.json"
(cd "$consumer" && npm install --silent --no-audit --no-fund --offline "$repo/target/npm/bppt-$version.tgz")
export BPPT_REPO="$repo" BPPT_BIN="$bin"
echo "[npm] Node consumer (plain ES module)"
(cd "$consumer" && node --test --test-reporter=dot consumer.mjs)
echo "[npm] the README's Node example, as written"
(cd "$consumer" && awk '/^```js$/ {on = 1; next} /^```$/ {if (on) exit} on' node_modules/bppt/README.md >readme-example.mjs &&
  node readme-example.mjs | tee readme-example.out && grep -q '^found .* s true$' readme-example.out && grep -qx 'true Plan' readme-example.out)
echo "[npm] tsc --strict over a typed consumer and the real results"
(cd "$consumer" && "$repo/node_modules/.bin/tsc" -p tsconfig.json)
echo "[npm] Chromium consumer (import map, no bundler)"
node tests/npm/browser.mjs "$repo/$consumer"
