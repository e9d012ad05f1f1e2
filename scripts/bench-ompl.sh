#!/usr/bin/env bash
# Measures OMPL's RRT-Connect (alone, with OMPL's path simplification, and in the Dubins space of
# bppt's default vehicle), PRM, RRT* and BIT* on the same maps as bppt, in the same run,
# and writes docs/comparison.md with them beside bppt's planners. Installs what it needs
# (Debian's libompl-dev, a C++ compiler) when missing; never run by scripts/test.sh.
#
#   bash scripts/bench-ompl.sh [--seeds N] [--scenarios K] [--images K] [--time SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
SEEDS=5 SCENARIOS=5 IMAGES=5 TIME=1.0
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) SEEDS="$2"; shift 2 ;;
    --scenarios) SCENARIOS="$2"; shift 2 ;;
    --images) IMAGES="$2"; shift 2 ;;
    --time) TIME="$2"; shift 2 ;;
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
COMMON=(--scenarios "$SCENARIOS" --images "$IMAGES")
"$BPPT" experiment compare "${COMMON[@]}" --export-cases "$OUT/cases.txt"
: > "$OUT/ompl.jsonl"
for seed in $(seq 1 "$SEEDS"); do
  echo "[bench-ompl] OMPL, seed $seed of $SEEDS (${TIME} s per run at most)"
  # --radius: the turning radius of bppt's default vehicle (5 m/s at 1 rad/s), for OMPL's Dubins run.
  "$OUT/harness" "$OUT/cases.txt" --seed "$seed" --time "$TIME" --radius 5 >> "$OUT/ompl.jsonl"
done
echo "[bench-ompl] bppt on the same maps, one run at a time as OMPL's"
"$BPPT" experiment compare --seeds "$SEEDS" "${COMMON[@]}" --threads 1 --ompl "$OUT/ompl.jsonl" -o docs/comparison.md
echo "[bench-ompl] wrote docs/comparison.md"
