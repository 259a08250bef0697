#!/usr/bin/env bash
# ./humanav bench sim: rendering speed of the simulator on ONE core (taskset -c 0): the top
# camera's 640x480 RGB plus the RGB-D camera's 320x240 depth per frame pair, in two_level_cluttered
# with the robot looking around, without and with the sensor models. Target: >= 30 Hz.
# Prints a table; writes bench-results/sim.json. Extra arguments go to humanav_bench_sim
# (e.g. --frames 600, --scene clutter_course). Times are thread CPU time, so other processes on a
# busy machine do not count; HUMANAV_BENCH_CLOCK=wall measures wall time instead.
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
OUT="$ROOT/bench-results/sim.json"

[ -x "$BIN/humanav_bench_sim" ] || { echo "bench sim: $BIN/humanav_bench_sim is not built" >&2; exit 1; }
mkdir -p "$(dirname "$OUT")"
echo "[bench sim] load average: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?') on $(nproc) cores;" \
     "pinned to core 0" >&2

HUMANAV_SOURCE_DIR="$ROOT" exec taskset -c 0 "$BIN/humanav_bench_sim" --json "$OUT" "$@"
