#!/usr/bin/env bash
# ./humanav bench calibration: the whole-body self-calibration (thesis ch. 2) on the simulated Nao.
# Records a database in the in-process simulator through the real path (pool of 2.2.1, joint
# trajectories, settling, rendered top-camera image, checkerboard detection; default 1200
# postures, 300 per end effector, so that Algorithm 1 selects from 960 training postures per
# fold; the thesis used 3000), then the 5-fold cross-validation of thesis 2.3: O_D-select vs
# random (3x) vs all training postures, the four indices, arms and legs separately, 0-16 %
# outliers (Huber vs quadratic), residuals before/after, and the error of every recovered
# parameter against the simulator's true robot. Also the camera-only mode end to end on the
# rendered hand-board images (`humanav calibrate-camera`). Prints a table; writes
# bench-results/calibration.json and calibration_*.png (HUMANAV_RESULTS_DIR moves them). Extra
# arguments go to humanav_bench_calibration (e.g. --seed 2 draws another true robot, --postures
# 3000, --quick, --save-database db.txt / --load-database db.txt [--postures 400: its first 100
# per end effector], --record-only). ~35 min at load average 5 on 2 cores (recording ~18 min).
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
OUT="${HUMANAV_RESULTS_DIR:-$ROOT/bench-results}/calibration.json"

for exe in humanav_bench_calibration humanav_calibrate_camera; do
  [ -x "$BIN/$exe" ] || { echo "bench calibration: $BIN/$exe is not built" >&2; exit 1; }
done
mkdir -p "$(dirname "$OUT")"
echo "[bench calibration] load average: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?') on $(nproc) cores" >&2

HUMANAV_SOURCE_DIR="$ROOT" "$BIN/humanav_bench_calibration" --json "$OUT" "$@"

IMAGES="$(dirname "$OUT")/calibration_images"
if [ -d "$IMAGES" ]; then
  echo
  echo "camera-only mode: humanav calibrate-camera $IMAGES --board 4x3 --square 0.006"
  "$BIN/humanav_calibrate_camera" "$IMAGES" --board 4x3 --square 0.006 -o "$(dirname "$OUT")/calibration_camera_only.yaml" 2>/dev/null
fi
