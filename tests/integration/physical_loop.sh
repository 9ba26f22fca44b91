#!/bin/bash
# Multi-process test of the physical half of the loop: phri-arm-sim (real time),
# phri-torque-monitor and phri-human-sim as separate processes, with loop_commander standing in
# for the planner. Runs inside a private network namespace it creates (no traffic leaves the
# machine), with its own LCM port. Usage: physical_loop.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
enter_private_netns "$0" "$@"
url='udpm://239.255.76.67:7781?ttl=0'
logs=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$logs"' EXIT
svc=$build/services cfg=$source/deploy/config
timeout 30 "$svc/phri-torque-monitor" --config "$cfg/torque_monitor.yaml" --lcm-url "$url" 2>"$logs/monitor" &
monitor=$!
timeout 30 "$svc/phri-human-sim" --config "$cfg/human_sim.yaml" --lcm-url "$url" 2>"$logs/human" &
human=$!
sleep 0.5
timeout 30 "$svc/phri-arm-sim" --config "$cfg/arm_sim.yaml" --lcm-url "$url" 2>"$logs/arm" &
arm=$!
status=0
timeout 30 "$build/tests/loop_commander" "$url" "$source/deploy/tasks/default.yaml" 8 || status=$?
# SIGTERM: each service must stop by itself, exit 0 (timeout(1) forwards the signal).
kill -TERM "$arm" "$monitor" "$human"
for pid in "$arm" "$monitor" "$human"; do
  wait "$pid" || { echo "a service (pid $pid) did not stop cleanly: $?"; status=1; }
done
for f in arm monitor human; do echo "--- $f"; cat "$logs/$f"; done
exit $status
