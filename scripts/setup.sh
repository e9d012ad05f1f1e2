#!/usr/bin/env bash
# Installs what bppt needs and skips what is already there.
#   scripts/setup.sh            Rust wasm target, wasm-pack, wasm-bindgen-cli, wasm-opt
#   scripts/setup.sh --browser  also Debian's Chromium and the npm packages for browser tests
set -euo pipefail
cd "$(dirname "$0")/.."

WASM_PACK_VERSION=0.15.1
WASM_BINDGEN_VERSION=0.2.130   # must equal the `wasm-bindgen = "=..."` pin in Cargo.toml
BINARYEN_NPM_VERSION=132       # Debian's binaryen 108 breaks wasm in the browser: never use it

log() { printf '[setup] %s\n' "$*"; }
# Runs an install step and says how long it took (the estimates below were measured so).
timed() {
  local t0=$SECONDS
  "$@"
  log "  took $(( (SECONDS - t0) / 60 )) min $(( (SECONDS - t0) % 60 )) s"
}
# apt-get that waits for the package manager's lock (another apt or dpkg, e.g. a boot-time
# update or a second setup, holds it) instead of failing: up to 10 minutes.
apt_get() {
  local out i
  for i in $(seq 1 120); do
    if out=$(DEBIAN_FRONTEND=noninteractive $SUDO apt-get -o DPkg::Lock::Timeout=5 "$@" 2>&1); then
      return 0
    fi
    if grep -qiE 'could not get lock|unable to acquire|another process' <<<"$out"; then
      [ "$i" = 1 ] && log "waiting for the package manager's lock (another apt or dpkg is running)"
      sleep 5
      continue
    fi
    printf '%s\n' "$out" >&2
    return 1
  done
  log "the package manager's lock was held for 10 minutes: giving up"
  return 1
}
SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

if [ "$(wasm-pack --version 2>/dev/null)" != "wasm-pack $WASM_PACK_VERSION" ]; then
  # Measured: 6 min on 2 idle cores (2026-12-19), more while they are busy.
  log "installing wasm-pack $WASM_PACK_VERSION (compiles it: about 6 minutes on 2 cores)"
  timed cargo install --locked wasm-pack --version "$WASM_PACK_VERSION"
fi

if [ "$(wasm-bindgen --version 2>/dev/null)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
  # No --locked: its lock file pins a crate version the registry here does not serve.
  # Measured: 8.5 min on 2 idle cores (2026-12-19), more while they are busy.
  log "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (compiles it: about 9 minutes on 2 cores)"
  timed cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
fi

need_npm=0
[ -x node_modules/.bin/wasm-opt ] && [ -x node_modules/.bin/esbuild ] && [ -x node_modules/.bin/tsc ] || need_npm=1
if [ "${1:-}" = "--browser" ]; then
  if ! command -v chromium >/dev/null 2>&1; then
    log "installing Debian's chromium (about 1 minute)"
    timed apt_get update -qq
    timed apt_get install -y -qq chromium
  fi
  [ -d node_modules/playwright-core ] || need_npm=1
fi
if [ "$need_npm" = 1 ]; then
  log "installing npm packages (package-lock.json)"
  if [ -f package-lock.json ]; then npm ci --no-audit --no-fund --silent; else npm install --no-audit --no-fund --silent; fi
fi
log "ready"
