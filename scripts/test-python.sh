#!/usr/bin/env bash
# The Python package as its users get it: builds the wheel and installs it into
# target/python-venv (scripts/build-python.sh), then runs python/tests with pytest from
# outside the source folder (so `import bppt` is the installed wheel), each plan compared with
# the native CLI's. Skips, saying so, when PyPI cannot be reached for maturin, numpy, pytest.
#   scripts/test-python.sh
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${BPPT_PYTHON_VENV:-target/python-venv}
export PATH="$HOME/.cargo/bin:$PATH"
cargo fmt --check --manifest-path python/Cargo.toml
status=0
bash scripts/build-python.sh || status=$?
if [ "$status" = 3 ]; then
  echo "[python] skipped: PyPI is not reachable for the test tools"
  exit 0
elif [ "$status" != 0 ]; then
  exit "$status"
fi
repo=$PWD
# The native CLI the plans are compared with (scripts/test.sh's cargo test built it already).
cargo build --quiet --bin bppt
bin="$(cargo metadata --format-version 1 --no-deps | "$VENV/bin/python" -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')/debug/bppt"
python=$(cd "$VENV" && pwd)/bin/python
cd target
BPPT_REPO="$repo" BPPT_BIN="$bin" "$python" -m pytest -q -p no:cacheprovider "$repo/python/tests"
