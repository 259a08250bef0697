#!/usr/bin/env bash
# ./humanav bench footsteps: thesis Table 5.1 - ARA* footstep planning on random 2.5 x 2.5 m
# heightmaps (4 mm) with bars, platforms and blocks: success rate, time to first solution and
# suboptimality against the optimal cost (A*, eps = 1, cached per seed in bench-results/cache/)
# for the Dijkstra and Euclidean heuristics at 5 s and 10 s, and the planar-only success rate.
# Writes bench-results/footsteps.json and footsteps_map*.png. Extra arguments go to
# humanav_bench_footsteps (--seed N, --maps M, --problems K per map, --optimal-limit s).
# Default: the thesis' 10 maps x 10 problems (~50 min: three 10 s runs per problem). Optimal costs
# come from ARA* runs that completed eps = 1; A* from scratch (hours) is a separate pass that
# fills the cache: `--optimal-only --optimal-limit 600`, then `--summarize` redoes the table.
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
OUT="$ROOT/bench-results/footsteps.json"

[ -x "$BIN/humanav_bench_footsteps" ] || { echo "bench footsteps: $BIN/humanav_bench_footsteps is not built" >&2; exit 1; }
mkdir -p "$ROOT/bench-results/cache"
exec "$BIN/humanav_bench_footsteps" --output "$OUT" --cache "$ROOT/bench-results/cache" --problems 10 --optimal-limit 0 "$@"
