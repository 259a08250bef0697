#!/usr/bin/env bash
# ./humanav bench clutter_drift: depth-camera odometry (GICP on combined clouds, thesis 5.1) and raw
# FK odometry against ground truth on the simulated clutter_course (3.65 m over the bar, up and
# down the steps; thesis 5.5.2: 5.9 cm, 0.99 deg vs 15.3 cm, 1.76 deg per metre); time per
# alignment next to plain PCL GICP on the raw clouds (printed as a ratio) and heightmap update
# time per combined cloud. Writes bench-results/clutter_drift.json, clutter_drift.png
# (trajectories) and clutter_drift_heightmap.png. Extra arguments go to the executable
# (--seed N, --voxel M, --resolution M, --no-plain).
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
OUT="$ROOT/bench-results/clutter_drift.json"

[ -x "$BIN/humanav_bench_clutter_drift" ] || { echo "bench clutter_drift: $BIN/humanav_bench_clutter_drift is not built" >&2; exit 1; }
mkdir -p "$(dirname "$OUT")"
exec "$BIN/humanav_bench_clutter_drift" --output "$OUT" "$@"
