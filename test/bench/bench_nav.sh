#!/usr/bin/env bash
# ./humanav bench nav [--seed N] [--quick] [--timing-only]: camera-based navigation (issue 5, thesis chapter 4).
#  1. per-update costs (humanav_bench_nav_timing): inserting a full 320x240 depth cloud (every
#     pixel) into the local OctoMap beside OctoMap's insertPointCloud on the same points,
#     projection + distance transform, A* across the lab map (thread CPU time, medians);
#  2. the scenarios on the simulator (humanav_nav_scenario, the whole stack of
#     deploy/manifests/nav_sim.yaml): Scenario 1 (lower level of two_level, map matches),
#     Scenario 2 (same path, unmapped obstacles), Scenario 3 (two circles on the upper level with an
#     unmapped table, plant and cabinet), Scenario 1 repeated with seeds N .. N+4, and a person
#     walking into the planned path.
# Writes bench-results/nav.json (per scenario: reached_goal, body_collisions, localization error
# mean/max; the timings) and bench-results/nav/<run>.png|json|log. --quick: Scenario 1 and the
# timings only. --timing-only: the per-update costs only (about a minute; prints the table).
# Exit code 1 when a target is missed.
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
export HUMANAV_SOURCE_DIR="$ROOT" HUMANAV_BIN_DIR="$BIN"
OUT="$ROOT/bench-results/nav"
SEED=1
QUICK=0
TIMING_ONLY=0
RTF="${HUMANAV_NAV_REAL_TIME_FACTOR:-1.0}"
while [ $# -gt 0 ]; do
  case "$1" in
    --seed) SEED="$2"; shift 2 ;;
    --quick) QUICK=1; shift ;;
    --timing-only) TIMING_ONLY=1; shift ;;
    --real-time-factor) RTF="$2"; shift 2 ;;
    *) echo "bench nav: unknown argument '$1' (--seed N, --quick, --timing-only, --real-time-factor F)" >&2; exit 2 ;;
  esac
done
for exe in humanav_bench_nav_timing humanav_nav_scenario humanav_nav_summary humanav_scene_to_octomap humanav_launch \
           sim map_server localization mapping planner2d navigator; do
  [ -x "$BIN/$exe" ] || { echo "bench nav: $BIN/$exe is not built" >&2; exit 1; }
done
mkdir -p "$OUT"

echo "[bench nav] per-update costs (two_level_cluttered, 40 clouds, one core)" >&2
taskset -c 0 "$BIN/humanav_bench_nav_timing" --clouds 40 --stride 1 --json "$OUT/timing.json" >"$OUT/timing.txt"
rm -f "$OUT/timing_full.json" "$OUT/timing_full.txt"   # stride 1 is the default now: one table
if [ "$TIMING_ONLY" -eq 1 ]; then
  cat "$OUT/timing.txt"
  awk '$1 == "cloud_insert_ms_median" { exit !($2 <= 30) }' "$OUT/timing.txt" || exit 1
  awk '$1 == "projection_and_distance_transform_ms_median" { exit !($2 <= 10) }' "$OUT/timing.txt" || exit 1
  exit 0
fi

echo "[bench nav] static map of two_level (map_server loads it in every run)" >&2
"$BIN/humanav_scene_to_octomap" two_level -o "$OUT/two_level.bt" >"$OUT/two_level_export.log" 2>&1

runs=()
run() {   # label scenario seed
  local label="$1" scenario="$2" seed="$3"
  "$BIN/humanav_nav_scenario" --scenario "$scenario" --seed "$seed" --name "$label" --output-dir "$OUT" \
    --map-file "$OUT/two_level.bt" --real-time-factor "$RTF" || true
  runs+=("$label=$OUT/$label.json")
}
run scenario1 scenario1 "$SEED"
if [ "$QUICK" -eq 0 ]; then
  run scenario2 scenario2 "$SEED"
  run scenario3 scenario3 "$SEED"
  run dynamic dynamic "$SEED"
  cp "$OUT/scenario1.json" "$OUT/repeat_seed$SEED.json"; cp "$OUT/scenario1.png" "$OUT/repeat_seed$SEED.png"
  runs+=("repeat_seed$SEED=$OUT/repeat_seed$SEED.json")
  for k in 1 2 3 4; do run "repeat_seed$((SEED + k))" scenario1 $((SEED + k)); done
fi

"$BIN/humanav_nav_summary" --output "$ROOT/bench-results/nav.json" --timing "$OUT/timing.json" --seed "$SEED" "${runs[@]}"
