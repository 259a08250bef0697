#!/usr/bin/env bash
# ./humanav bench clutter: navigation in clutter on the simulator (issue 6, thesis 5.5). Runs the
# whole chapter-5 stack (deploy/manifests/clutter_sim.yaml: sim, depth_odometry, heightmap,
# footstep_planner, navigator in footstep mode) on the clutter_course scenarios of
# humanav_nav_scenario - step over the bar, the two steps up and down, the narrow passage, the
# whole course - and grades each against ground truth: goal reached, world collisions and falls
# counted by the simulator, depth-odometry and raw-odometry drift per metre. Then the scripted
# drift course of `bench clutter_drift` (the thesis' 3-4 m localization experiment).
# Writes bench-results/clutter/<scenario>_seed<N>.{json,png,log} and bench-results/clutter.json.
# Options: --seed N (default 1), --scenarios "a b ..." (default all four).
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
OUT="$ROOT/bench-results/clutter"
seed=1
scenarios="clutter_bar clutter_steps clutter_passage clutter_course"
while [ $# -gt 0 ]; do
  case "$1" in
    --seed) seed="$2"; shift 2 ;;
    --scenarios) scenarios="$2"; shift 2 ;;
    *) echo "bench clutter: unknown option '$1' (--seed N, --scenarios \"...\")" >&2; exit 2 ;;
  esac
done
for exe in humanav_nav_scenario humanav_bench_clutter_drift humanav_launch sim depth_odometry heightmap footstep_planner navigator; do
  [ -x "$BIN/$exe" ] || { echo "bench clutter: $BIN/$exe is not built" >&2; exit 1; }
done
mkdir -p "$OUT"
export HUMANAV_SOURCE_DIR="$ROOT" HUMANAV_BIN_DIR="$BIN"

status=0
runs=()
for scenario in $scenarios; do
  echo "== $scenario (seed $seed)"
  "$BIN/humanav_nav_scenario" --scenario "$scenario" --seed "$seed" --output-dir "$OUT" --wall-timeout 1500 || status=1
  runs+=("$OUT/${scenario}_seed${seed}.json")
done
echo "== drift course (bench clutter_drift, seed $seed)"
"$BIN/humanav_bench_clutter_drift" --seed "$seed" --no-plain --output "$OUT/drift_seed${seed}.json" | tail -12 || status=1

# One JSON with every run, and a table.
{
  echo "{\"benchmark\": \"clutter\", \"seed\": $seed, \"runs\": ["
  sep=""
  for f in "${runs[@]}"; do [ -f "$f" ] && { printf '%s' "$sep"; cat "$f"; sep=","; }; done
  echo "], \"drift_course\": $(cat "$OUT/drift_seed${seed}.json" 2>/dev/null || echo null)}"
} > "$ROOT/bench-results/clutter.json"
printf '\n%-18s %-8s %-10s %-6s %-6s %-8s %-14s %-14s\n' scenario reached collisions self falls replans "depth cm/m deg/m" "odom cm/m deg/m"
for f in "${runs[@]}"; do
  [ -f "$f" ] || continue
  get() { sed -n "s/.*\"$1\": \([^,]*\),*/\1/p" "$f" | head -1; }
  printf '%-18s %-8s %-10s %-6s %-6s %-8s %-14s %-14s\n' "$(get scenario | tr -d '"')" "$(get reached_goal)" "$(get body_collisions)" \
    "$(get self_collisions)" "$(get falls)" "$(get replans)" "$(get depth_odometry_drift_cm_per_m) $(get depth_odometry_drift_deg_per_m)" \
    "$(get odometry_drift_cm_per_m) $(get odometry_drift_deg_per_m)"
done
echo "wrote $ROOT/bench-results/clutter.json and $OUT/*.png (heightmap, footstep plans, trajectories)"
exit $status
