#!/usr/bin/env bash
# ./humanav bench footsteps: thesis Table 5.1 - ARA* footstep planning on random 2.5 x 2.5 m
# heightmaps (4 mm) with bars, platforms and blocks: success rate, time to first solution and
# suboptimality against the optimal cost (A*, eps = 1, cached per seed in bench-results/cache/)
# for the Dijkstra and Euclidean heuristics at 5 s and 10 s, and the planar-only success rate.
# Writes bench-results/footsteps.json and footsteps_map*.png. Extra arguments go to
# humanav_bench_footsteps (--seed N, --maps M, --problems K per map, --optimal-limit s).
# Default: 10 maps x 3 problems (the full 10 x 10 takes hours on two shared cores).
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
OUT="$ROOT/bench-results/footsteps.json"

[ -x "$BIN/humanav_bench_footsteps" ] || { echo "bench footsteps: $BIN/humanav_bench_footsteps is not built" >&2; exit 1; }
mkdir -p "$ROOT/bench-results/cache"
exec "$BIN/humanav_bench_footsteps" --output "$OUT" --cache "$ROOT/bench-results/cache" --problems 3 "$@"
