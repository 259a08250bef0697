#!/usr/bin/env bash
# ./humanav bench walking_drift: FK-odometry drift of the simulated Nao (encoders with the true
# joint offsets, nominal model, IMU-corrected, thesis Appendix B.1) over 20 seeded 3 m straight
# walks, against thesis 5.5.2 (15.3 cm and 1.76 deg per metre). Prints a per-seed table; writes
# bench-results/walking_drift.json and walking_drift.png (true vs odometry paths). Exits 1 if the
# mean drift is off the thesis by more than 30 %. Extra arguments go to humanav_bench_walking_drift
# (e.g. --runs 50, --first-seed 21, --distance 5, --no-imu).
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
OUT="$ROOT/bench-results/walking_drift.json"

[ -x "$BIN/humanav_bench_walking_drift" ] || { echo "bench walking_drift: $BIN/humanav_bench_walking_drift is not built" >&2; exit 1; }
mkdir -p "$(dirname "$OUT")"
exec "$BIN/humanav_bench_walking_drift" --output "$OUT" "$@"
