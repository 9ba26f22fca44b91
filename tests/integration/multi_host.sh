#!/bin/bash
# Two hosts: network namespaces "robot" (arm simulator, torque monitor, simulated person) and
# "brain" (β-estimator, θ-learner, planner) joined by a veth pair, LCM multicast with ttl=1,
# each half started by phri-launch --host from one stack file. The loop must close across the
# link: the brain plans and learns from the robot's pushes, the robot tracks the brain's plans,
# the task finishes, and θ_table is learned upward as on one host (the paper's task 1).
# Needs root (ip netns; without it: exit 77, a skip in ctest); the namespaces and their addresses exist only for this test.
# With OFFSET (s), the brain's services run with their wall clock shifted by it
# (PHRI_TEST_CLOCK_OFFSET), as a compute host whose clock is off the robot's: the outcome must
# be the same (docs/hardware.md, "Clocks").
# Usage: multi_host.sh BUILD SOURCE [OFFSET]
set -euo pipefail
build=$1 source=$2 offset=${3:-0}
if [[ $(id -u) != 0 ]]; then echo "skipped: needs root for ip netns"; exit 77; fi
id=$$
robot=phri-robot-$id brain=phri-brain-$id
source "$(dirname "$0")/netns.sh"
two_hosts "$robot" "$brain" 231
source "$(dirname "$0")/stack.sh"
state_sets "$work"
launch=("$build/tools/launch/phri-launch" --stack "$source/deploy/config/stack_two_host.yaml"
        --lcm-url "udpm://239.255.76.67:7787?ttl=1" "${state_sets[@]}")
ip netns exec "$brain" env PHRI_TEST_CLOCK_OFFSET="$offset" timeout 45 "${launch[@]}" --host brain --run-for 26 \
  >/dev/null 2>"$work/brain.log" &
ip netns exec "$robot" timeout 45 "${launch[@]}" --host robot --run-for 25 >/dev/null 2>"$work/robot.log" &
wait
fail() { echo "FAIL: $*"; echo "--- robot"; cat "$work/robot.log"; echo "--- brain"; cat "$work/brain.log"; exit 1; }
grep -q "phri-arm-sim\] info tracking plan" "$work/robot.log" || fail "the robot never tracked a plan from the brain"
grep -q "phri-torque-monitor\] info interaction 1 start" "$work/robot.log" || fail "no push detected on the robot"
grep -q "phri-beta-estimator\] info interaction 1 " "$work/brain.log" || fail "the brain never estimated a push"
grep -q "phri-theta-learner\] info interaction 1: θ̂" "$work/brain.log" || fail "the brain never learned"
grep -q "phri-arm-sim\|phri-torque-monitor\|phri-human-sim" <(grep "started" "$work/brain.log") && fail "robot services ran on the brain"
grep -q "phri-arm-sim\] info plan [0-9]* done" "$work/robot.log" || fail "the task did not finish on the robot"
if [[ $offset != 0 ]]; then
  for service in phri-beta-estimator phri-theta-learner phri-planner; do
    grep -q "$service\] warning wall clock shifted by" "$work/brain.log" || fail "$service ran without the clock offset $offset"
  done
fi
grep -qE "phri-arm-sim\] .*(plan [0-9]+: (stale|starts .* in the future)|watchdog: )" "$work/robot.log" &&
  fail "the arm refused a plan for its timing or its watchdog fired"
grep -o "phri-theta-learner\] info interaction [0-9]*: θ̂ .*" "$work/brain.log"
# The same outcome as on one host (task 1, integration.end_to_end): θ_table learned upward.
final=$(grep -o "phri-theta-learner\] info interaction [0-9]*: θ̂ .* → \[[^]]*\]" "$work/brain.log" | tail -1 | grep -o "→ \[[^]]*\]" | tr -d '→[] ')
awk "BEGIN{exit !($final > 0.05)}" || fail "θ_table ended at $final, not learned upward"
echo "multi-host (compute host clock offset $offset s): ok, θ_table → $final"
