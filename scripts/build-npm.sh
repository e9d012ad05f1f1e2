#!/usr/bin/env bash
# Builds the npm package of the wasm core: the page's build (www/pkg, `wasm-pack build
# --target web` + wasm-opt: an ES module that browsers, bundlers and Node all load), the
# hand-written TypeScript definitions, a Node entry that initialises itself, and a README,
# versioned with the crate; `npm pack` writes target/npm/bppt-VERSION.tgz.
#   scripts/build-npm.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
bash scripts/build-wasm.sh --if-changed
out=target/npm/bppt
rm -rf "$out"
mkdir -p "$out"
cp www/pkg/bppt.js www/pkg/bppt_bg.wasm npm/bppt.d.ts npm/node.js npm/node.d.ts npm/README.md "$out/"
version=$(sed -n 's/^version = "\(.*\)"$/\1/p' Cargo.toml | head -1)
description=$(sed -n 's/^description = "\(.*\)"$/\1/p' Cargo.toml | head -1)
VERSION="$version" DESCRIPTION="$description" node -e '
const pkg = {
  name: "bppt",
  version: process.env.VERSION,
  description: process.env.DESCRIPTION,
  license: "MIT",
  type: "module",
  main: "./bppt.js",
  module: "./bppt.js",
  types: "./bppt.d.ts",
  exports: {
    ".": { types: "./bppt.d.ts", node: "./node.js", default: "./bppt.js" },
    "./node": { types: "./node.d.ts", default: "./node.js" },
    "./web": { types: "./bppt.d.ts", default: "./bppt.js" },
    "./bppt_bg.wasm": "./bppt_bg.wasm",
    "./package.json": "./package.json",
  },
  files: ["bppt.js", "bppt_bg.wasm", "bppt.d.ts", "node.js", "node.d.ts", "README.md"],
  sideEffects: ["./node.js"],
  keywords: ["uav", "path-planning", "b-spline", "wasm", "drone"],
};
require("fs").writeFileSync(process.argv[1] + "/package.json", JSON.stringify(pkg, null, 2) + "\n");
' "$out"
tgz=$(cd "$out" && npm pack --silent --pack-destination ..)
echo "[build-npm] target/npm/$tgz ($(stat -c %s "target/npm/$tgz") bytes)"
