#!/usr/bin/env bash
# Measures OMPL's RRT-Connect (alone, with OMPL's path simplification, and in the Dubins space of
# bppt's default vehicle), PRM, RRT* and BIT* on the same maps as bppt, in the same run,
# and writes docs/comparison.md with them beside bppt's planners. Installs what it needs
# (Debian's libompl-dev, a C++ compiler) when missing; never run by scripts/test.sh.
#
#   bash scripts/bench-ompl.sh [--seeds N] [--scenarios K] [--images K] [--time SECONDS] [--rounds R]
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
SEEDS=5 SCENARIOS=5 IMAGES=5 TIME=1.0 ROUNDS=7
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) SEEDS="$2"; shift 2 ;;
    --scenarios) SCENARIOS="$2"; shift 2 ;;
    --images) IMAGES="$2"; shift 2 ;;
    --time) TIME="$2"; shift 2 ;;
    --rounds) ROUNDS="$2"; shift 2 ;;
    *) echo "bench-ompl: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ ! -f /usr/include/ompl-1.5/ompl/geometric/SimpleSetup.h ] || ! command -v g++ > /dev/null; then
  echo "[bench-ompl] installing libompl-dev and g++"
  apt-get install -y libompl-dev g++ > /dev/null || { apt-get update > /dev/null && apt-get install -y libompl-dev g++ > /dev/null; }
fi
OUT=target/ompl
mkdir -p "$OUT"
if [ ! -x "$OUT/harness" ] || [ bench/ompl/harness.cpp -nt "$OUT/harness" ]; then
  echo "[bench-ompl] building bench/ompl/harness.cpp"
  g++ -O2 bench/ompl/harness.cpp -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 \
    -lompl -lpthread -o "$OUT/harness"
fi
echo "[bench-ompl] building bppt (release)"
cargo build --release --quiet
BPPT=target/release/bppt
# bppt runs the harness itself, in rounds that alternate with its own runs (each round: OMPL's
# first-solution planners on every case and seed, then bppt's), so that both sides' times are
# taken seconds apart; RRT* and BIT* (which spend the whole budget) run once.
"$BPPT" experiment compare --seeds "$SEEDS" --scenarios "$SCENARIOS" --images "$IMAGES" \
  --threads 1 --harness "$OUT/harness" --rounds "$ROUNDS" --time "$TIME" -o docs/comparison.md
echo "[bench-ompl] wrote docs/comparison.md"
