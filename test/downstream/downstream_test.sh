#!/usr/bin/env bash
# Installs this build into a temporary prefix and builds + runs test/downstream against it.
set -euo pipefail
build_dir="$1" source_dir="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/test/downstream" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/downstream" 211 "$source_dir/deploy/cyclonedds/loopback.xml"
