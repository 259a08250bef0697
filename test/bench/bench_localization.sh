#!/usr/bin/env bash
# ./humanav bench localization: Monte Carlo localization (thesis 4.2) on the simulated Nao.
# (a) timing: thread CPU time of one update with 500 particles x 100 rays (target <= 10 ms), and
#     the ray term on the same particles and rays with our dense-grid caster and with the
#     straightforward per-particle, per-ray octomap castRay, in the same run, as a ratio;
# (b) accuracy: the Simulator walks thesis Scenario 1 (lower level of two_level) for 3 seeds; mean
#     and max horizontal error against ground truth (targets 0.05 m per run, 0.20 m overall).
# Writes bench-results/localization.json and localization.png (ground truth, estimate, odometry).
# Exits 1 when a target is missed. Extra arguments go to humanav_bench_localization (--seeds 5,
# --first-seed 11, --timing-updates 30, --nominal).
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
OUT="$ROOT/bench-results/localization.json"

[ -x "$BIN/humanav_bench_localization" ] || { echo "bench localization: $BIN/humanav_bench_localization is not built" >&2; exit 1; }
mkdir -p "$(dirname "$OUT")"
exec "$BIN/humanav_bench_localization" --output "$OUT" "$@"
