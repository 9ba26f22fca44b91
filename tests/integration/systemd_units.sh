#!/bin/bash
# phri-launch --systemd: the units of both hosts of the hardware example stack (phri-arm-sim in
# the driver's line, as in hardware_stack.sh) carry what a robot's computer needs — a service
# user, StateDirectory (state files under /var/lib/phri, not in / or beside the config),
# RestartPreventExitStatus=2, Wants= and After=network-online.target, the multicast route
# unit — and `systemd-analyze verify` accepts them. Skipped (77) without systemd-analyze.
# Usage: systemd_units.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
command -v systemd-analyze >/dev/null || { echo "systemd-analyze not installed: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$source/deploy" "$work/deploy"
stack=$work/deploy/config/stack_hardware.example.yaml
sed -i 's|{exec: phri-arm-kinova, config: arm_kinova.example.yaml, host: robot}|{exec: phri-arm-sim, config: arm_sim.yaml, host: robot}|' "$stack"
fail() { echo "FAIL: $*"; exit 1; }
for host in robot brain; do
  units=$work/units-$host
  (cd / && "$build/tools/launch/phri-launch" --stack "$stack" --host "$host" --systemd "$units" \
     --service-user phri --multicast-dev lo >/dev/null) || fail "phri-launch --systemd --host $host"
  for unit in "$units"/phri-*.service; do
    [[ $unit == */phri-multicast-route.service ]] && continue
    for line in "User=phri" "StateDirectory=phri" "WorkingDirectory=%S/phri" "RestartPreventExitStatus=2" \
                "Wants=network-online.target" "After=network-online.target" "Requires=phri-multicast-route.service"; do
      grep -qx "$line" "$unit" || fail "$(basename "$unit") lacks $line"
    done
    grep -q "^ExecStart=.* '--config' '/" "$unit" || fail "$(basename "$unit"): the config path is not absolute"
  done
  grep -qx "ExecStart=/sbin/ip route replace 224.0.0.0/4 dev lo" "$units/phri-multicast-route.service" \
    || fail "no multicast route unit"
  out=$(timeout 60 systemd-analyze verify "$units"/*.service "$units"/*.target 2>&1) || fail "systemd-analyze verify: $out"
  [[ -z $out ]] || fail "systemd-analyze verify warned: $out"
done
grep -q "state_file=%S/phri/phri-planner-state.json" "$work/units-brain/phri-planner.service" || fail "planner state not in StateDirectory"
grep -q "state_file=%S/phri/phri-theta-learner-state.json" "$work/units-brain/phri-theta-learner.service" \
  || fail "θ-learner state not in StateDirectory"
grep -q "state_file" "$work/units-robot/phri-arm-sim.service" && fail "a state file for a service without state"
ls "$work/units-robot" | grep -q phri-human-sim && fail "a simulated person on the hardware stack"
echo "systemd units of both hosts: ok"
