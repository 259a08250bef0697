#!/usr/bin/env bash
# ./humanav bench dds: latency and throughput of common/dds (typed Writer/Reader, two processes,
# loopback UDP) next to ddsperf with the same payload size, config and domain, interleaved.
# Prints a table; writes bench-results/dds.json. Extra arguments go to `humanav_bench_dds run`
# (e.g. --rounds 5 --seconds 6, --payloads image, --batch).
set -euo pipefail

ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
BIN="${HUMANAV_BIN_DIR:-$ROOT/build/bin}"
CONFIG="$ROOT/deploy/cyclonedds/loopback.xml"
OUT="$ROOT/bench-results/dds.json"

command -v ddsperf >/dev/null || { echo "bench dds: ddsperf not found (Debian package cyclonedds-tools)" >&2; exit 1; }
[ -x "$BIN/humanav_bench_dds" ] || { echo "bench dds: $BIN/humanav_bench_dds is not built" >&2; exit 1; }
mkdir -p "$(dirname "$OUT")"

# Socket buffers cap Cyclone's SocketReceiveBufferSize (loopback.xml asks for up to 4 MiB).
echo "[bench dds] net.core.rmem_max=$(cat /proc/sys/net/core/rmem_max 2>/dev/null || echo '?')" \
     "load average: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?') on $(nproc) cores" >&2

exec "$BIN/humanav_bench_dds" run --config "$CONFIG" --json "$OUT" "$@"
