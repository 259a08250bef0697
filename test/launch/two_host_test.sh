#!/usr/bin/env bash
# Two hosts on one machine: network namespaces for the robot and the laptop, joined by a veth
# pair (10.231.0.1/24 and 10.231.0.2/24), each running its share of
# test/launch/data/two_hosts.yaml with `humanav_launch --host`, over
# deploy/cyclonedds/robot_laptop.xml (unicast peers, no multicast).
# Passes when samples flow both ways: the laptop's monitor counts the robot's camera images,
# and the robot's monitor counts the laptop's pattern.
#
# Usage: two_host_test.sh [BIN_DIR]    (default $HUMANAV_BIN_DIR)
# Needs root and `ip netns` (iproute2). Without them it fails: it never passes by skipping.
set -euo pipefail

BIN="${1:-${HUMANAV_BIN_DIR:-}}"
ROOT="${HUMANAV_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
export HUMANAV_SOURCE_DIR="$ROOT"
MANIFEST="$ROOT/test/launch/data/two_hosts.yaml"
DURATION="${HUMANAV_TWO_HOST_SECONDS:-8}"
DOMAIN=$(( $$ % 200 + 1 ))
NS_ROBOT="humanav-robot-$$"
NS_LAPTOP="humanav-laptop-$$"
WORK="$(mktemp -d)"
LAUNCHERS=()

say() { printf '[two-host] %s\n' "$*" >&2; }
fail() { say "FAIL: $*"; exit 1; }

cleanup() {
  for pid in "${LAUNCHERS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${LAUNCHERS[@]}"; do wait "$pid" 2>/dev/null || true; done
  ip netns del "$NS_ROBOT" 2>/dev/null || true
  ip netns del "$NS_LAPTOP" 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT

check_prerequisites() {
  [ "$(id -u)" -eq 0 ] || fail "needs root to create network namespaces (CI runs as root; try: sudo $0 $BIN)"
  command -v ip >/dev/null || fail "needs the 'ip' command (Debian package iproute2)"
  [ -n "$BIN" ] && [ -x "$BIN/humanav_launch" ] || fail "no humanav_launch in '$BIN': pass the build's bin/ directory"
  [ -f "$MANIFEST" ] || fail "missing $MANIFEST"
}

# robot (10.231.0.1) <-- veth --> laptop (10.231.0.2), loopback up in both.
make_network() {
  ip netns add "$NS_ROBOT" || fail "'ip netns add' failed: no permission to create network namespaces here"
  ip netns add "$NS_LAPTOP"
  ip -n "$NS_ROBOT" link add veth-robot type veth peer name veth-laptop netns "$NS_LAPTOP"
  ip -n "$NS_ROBOT" addr add 10.231.0.1/24 dev veth-robot
  ip -n "$NS_LAPTOP" addr add 10.231.0.2/24 dev veth-laptop
  ip -n "$NS_ROBOT" link set lo up
  ip -n "$NS_LAPTOP" link set lo up
  ip -n "$NS_ROBOT" link set veth-robot up
  ip -n "$NS_LAPTOP" link set veth-laptop up
  say "namespaces $NS_ROBOT (10.231.0.1) and $NS_LAPTOP (10.231.0.2) joined by a veth pair"
}

# launch_host HOST NAMESPACE: that host's share of the manifest, in the background.
launch_host() {
  ip netns exec "$2" "$BIN/humanav_launch" "$MANIFEST" --host "$1" --domain "$DOMAIN" --duration "$DURATION" \
    --report "$WORK/$1.json" >"$WORK/$1.log" 2>&1 &
  LAUNCHERS+=($!)
}

# received LOG MONITOR TOPIC: the sample count of the monitor's last report line on the topic.
received() {
  { grep -E "^$2 +\| .* $3: .* received" "$1" || true; } | tail -n 1 | sed -nE 's/.* ([0-9]+) received.*/\1/p'
}

check_direction() {
  local log="$1" monitor="$2" topic="$3" from="$4" to="$5" count
  count=$(received "$log" "$monitor" "$topic")
  if [ -z "$count" ] || [ "$count" -eq 0 ]; then
    say "FAIL: $from -> $to: $monitor received nothing on $topic"
    return 1
  fi
  say "ok: $from -> $to: $monitor received $count samples of $topic"
}

check_prerequisites
make_network
say "running test/launch/data/two_hosts.yaml for $DURATION s on domain $DOMAIN"
launch_host robot "$NS_ROBOT"
launch_host laptop "$NS_LAPTOP"
status=0
for pid in "${LAUNCHERS[@]}"; do wait "$pid" || status=$?; done
LAUNCHERS=()
for host in robot laptop; do
  say "--- $host ---"
  cat "$WORK/$host.log" >&2
done
[ "$status" -eq 0 ] || fail "a launcher exited with code $status"

ok=0
check_direction "$WORK/laptop.log" laptop_monitor demo/test_pattern robot laptop || ok=1
check_direction "$WORK/robot.log" robot_monitor demo/test_pattern_reliable laptop robot || ok=1
[ "$ok" -eq 0 ] || fail "samples did not flow both ways"
say "PASS: samples flow both ways between the namespaces"
