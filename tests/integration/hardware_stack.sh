#!/bin/bash
# deploy/config/stack_hardware.example.yaml played on two hosts (network namespaces "robot" and
# "brain" joined by a veth pair, ttl=1), with phri-arm-sim standing in for the hardware driver:
# a copy of deploy/ whose stack file names phri-arm-sim/arm_sim.yaml in the driver's line —
# config only. No simulated person: the brain plans, the robot tracks, the task finishes.
# Needs root (ip netns). Usage: hardware_stack.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
if [[ $(id -u) != 0 ]]; then echo "skipped: needs root for ip netns"; exit 77; fi
id=$$
robot=phri-hwr-$id brain=phri-hwb-$id
source "$(dirname "$0")/netns.sh"
two_hosts "$robot" "$brain" 232
cp -r "$source/deploy" "$work/deploy"
stack=$work/deploy/config/stack_hardware.example.yaml
sed -i 's|{exec: phri-arm-kinova, config: arm_kinova.example.yaml, host: robot}|{exec: phri-arm-sim, config: arm_sim.yaml, host: robot}|' "$stack"
grep -q "exec: phri-arm-sim" "$stack" || { echo "FAIL: the driver's line of the example changed; update this test"; exit 1; }
grep -q "phri-human-sim" "$stack" && { echo "FAIL: the hardware stack runs a simulated person"; exit 1; }
source "$(dirname "$0")/stack.sh"
state_sets "$work"
launch=("$build/tools/launch/phri-launch" --stack "$stack" --lcm-url "udpm://239.255.76.67:7796?ttl=1" "${state_sets[@]}")
ip netns exec "$brain" timeout 45 "${launch[@]}" --host brain --run-for 26 >/dev/null 2>"$work/brain.log" &
ip netns exec "$robot" timeout 45 "${launch[@]}" --host robot --run-for 25 >/dev/null 2>"$work/robot.log" &
wait
fail() { echo "FAIL: $*"; echo "--- robot"; cat "$work/robot.log"; echo "--- brain"; cat "$work/brain.log"; exit 1; }
grep -q "phri-arm-sim\] info tracking plan" "$work/robot.log" || fail "the robot never tracked a plan from the brain"
grep -q "phri-arm-sim\] info plan [0-9]* done" "$work/robot.log" || fail "the task did not finish on the robot"
grep -q "phri-arm-sim\|phri-torque-monitor" <(grep "started" "$work/brain.log") && fail "robot services ran on the brain"
for s in phri-beta-estimator phri-theta-learner phri-planner; do
  grep -q "$s" "$work/brain.log" || fail "$s did not run on the brain"
done
grep -q "phri-human-sim" "$work/robot.log" "$work/brain.log" && fail "a simulated person ran"
echo "hardware stack on two hosts: ok ($(grep -o 'phri-arm-sim\] info plan [0-9]* done' "$work/robot.log" | tail -1))"
