#!/usr/bin/env bash
# Builds the Python package (python/: PyO3 bindings, maturin) into a wheel,
# target/wheels/bppt-VERSION-cp39-abi3-*.whl, and installs it into the venv target/python-venv
# with numpy and pytest. maturin, numpy and pytest come from PyPI (pinned); python/ is its own
# Cargo workspace, so the main crate's build and lock file are untouched.
#   scripts/build-python.sh
# Exit status 3: PyPI could not be reached for the packages the venv lacks.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
VENV=${BPPT_PYTHON_VENV:-target/python-venv}
PACKAGES=(maturin==1.16.0 numpy==2.3.5 pytest==8.4.2)
if ! "$VENV/bin/python" -c "import numpy, pytest" 2>/dev/null || ! [ -x "$VENV/bin/maturin" ]; then
  echo "[python] installing ${PACKAGES[*]} into $VENV"
  python3 -m venv "$VENV"
  if ! "$VENV/bin/pip" install --quiet --disable-pip-version-check "${PACKAGES[@]}"; then
    # Unreachable, or a real failure (a pin gone)? Only the first may skip: ask for pip itself.
    probe=$(mktemp -d)
    if ! "$VENV/bin/pip" download --quiet --disable-pip-version-check --no-deps --dest "$probe" pip >/dev/null 2>&1; then
      rm -rf "$probe"
      echo "[python] PyPI is not reachable: cannot install ${PACKAGES[*]}" >&2
      exit 3
    fi
    rm -rf "$probe"
    exit 1
  fi
fi
rm -f target/wheels/bppt-*.whl
t0=$SECONDS
"$VENV/bin/maturin" build --quiet --release --manifest-path python/Cargo.toml --interpreter "$VENV/bin/python" --out target/wheels
wheel=$(ls target/wheels/bppt-*.whl)
"$VENV/bin/pip" install --quiet --disable-pip-version-check --force-reinstall --no-deps "$wheel"
echo "[python] built and installed $wheel ($(stat -c %s "$wheel") bytes) in $((SECONDS - t0)) s"
