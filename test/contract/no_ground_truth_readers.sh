#!/usr/bin/env bash
# Fails when a component other than the simulator (which produces them) refers to a sim/*
# ground-truth topic: algorithms only ever get measurements (docs: ARCHITECTURE "Contracts").
set -euo pipefail
root="$1"
ground_truth=$(grep -oE 'name: sim/[a-z0-9_/]+' "$root/idl/topics.yaml" | sed 's/name: //')
[ -n "$ground_truth" ] || { echo "no sim/* topics found in idl/topics.yaml" >&2; exit 1; }
status=0
for topic in $ground_truth; do
  id="topics::$(echo "$topic" | tr '/' '_')"
  hits=$(grep -rnE "($id\b|\"$topic\")" "$root/components" --include='*.cpp' --include='*.hpp' --include='*.yaml' \
         | grep -v "^$root/components/sim/" || true)
  if [ -n "$hits" ]; then
    echo "component code uses ground-truth topic $topic:" >&2
    echo "$hits" >&2
    status=1
  fi
done
# The check itself must see the simulator publishing them, or it checks nothing.
grep -rq "topics::sim_ground_truth" "$root/components/sim" || { echo "check is blind: sim does not use topics::sim_ground_truth" >&2; exit 1; }
[ $status -eq 0 ] && echo "no component reads $(echo $ground_truth | wc -w) ground-truth topics"
exit $status
