#!/bin/bash
# Benchmark of `rotordyn sweep` (issue 7): a speed sweep of the paper preset,
# 200 revolutions per point after 100 discarded (300 simulated), 1024 steps
# per revolution, cold starts, timed with 1 and with 2 threads.
#
#     bench/sweep/run.sh [POINTS]      # default 1000 points, 500..8000 rpm
#
# POINTS < 1000 runs an evenly spread subset of the same speed range (use it on
# a shared machine and scale: the cost per point is what is measured). The
# script checks that both thread counts wrote the same sweep.parquet bytes and
# prints wall time, points per second and the speed-up.
set -euo pipefail
POINTS=${1:-1000}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
cargo build --release -p rotordyn-cli --manifest-path "$ROOT/Cargo.toml" >&2
BIN=${CARGO_TARGET_DIR:-$ROOT/target}/release/rotordyn
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
declare -A WALL
for T in 1 2; do
    start=$(date +%s.%N)
    "$BIN" sweep paper --param "speed=500:8000:$POINTS:lin" --observe node4.y \
        --revs 300 --discard 100 --steps-per-rev 1024 --threads "$T" \
        --figures none --quiet --out "$WORK/t$T" >/dev/null
    end=$(date +%s.%N)
    WALL[$T]=$(echo "$end - $start" | bc -l)
    printf 'threads %d: %d points in %.1f s (%.3f points/s, %.3f s/point)\n' \
        "$T" "$POINTS" "${WALL[$T]}" "$(echo "$POINTS / ${WALL[$T]}" | bc -l)" \
        "$(echo "${WALL[$T]} / $POINTS" | bc -l)"
done
cmp "$WORK/t1/sweep.parquet" "$WORK/t2/sweep.parquet" && echo "sweep.parquet identical for 1 and 2 threads"
printf 'speed-up 1→2 threads: %.2f×\n' "$(echo "${WALL[1]} / ${WALL[2]}" | bc -l)"
printf 'projected 1000 points: %.0f s (1 thread), %.0f s (2 threads)\n' \
    "$(echo "${WALL[1]} * 1000 / $POINTS" | bc -l)" "$(echo "${WALL[2]} * 1000 / $POINTS" | bc -l)"
