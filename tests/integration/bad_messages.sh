#!/bin/bash
# Bad messages on every channel while the whole graph runs the paper's task under phri-launch:
# truncated, NaN, wrong joint counts, stale and far-future utimes, unknown plans and features.
# No service may crash or restart, each that reads a bad message logs why it dropped it, θ̂
# stays finite, the arm stays within its limits, and the task still finishes. In a private
# network namespace it creates. Usage: bad_messages.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
source "$(dirname "$0")/stack.sh"
enter_private_netns "$0" "$@"
make_workdir
url="udpm://239.255.76.67:7789?ttl=0"
state_sets "$work"
fail() { echo "FAIL: $*"; cat "$work/all.log"; exit 1; }
timeout 60 lcm-logger -f -q --lcm-url="$url" "$work/run.lcmlog" >/dev/null 2>&1 &
timeout 60 "$build/tools/launch/phri-launch" --stack "$source/deploy/config/stack_sim.yaml" --lcm-url "$url" "${state_sets[@]}" \
  --run-for 45 >/dev/null 2>"$work/all.log" &
launcher=$!
timeout 30 "$build/tests/bad_publisher" "$url" || fail "bad_publisher"
timeout 40 "$build/tools/phri/phri" wait-arrival --task "$source/deploy/tasks/default.yaml" --lcm-url "$url" --timeout 35 \
  >/dev/null || fail "the task did not finish after the bad messages"
kill -INT "$launcher"
wait "$launcher" || true
sleep 0.5
for service in phri-arm-sim phri-torque-monitor phri-human-sim phri-beta-estimator phri-theta-learner phri-planner; do
  [[ $(grep -c "started $service " "$work/all.log") == 1 ]] || fail "$service crashed and was restarted"
done
grep -E "exited|killed by signal" "$work/all.log" | grep -v "exited with status 0" && fail "a service died"
for service in phri-arm-sim phri-torque-monitor phri-human-sim phri-beta-estimator phri-theta-learner phri-planner; do
  grep -qE "\[$service\] warning .*(dropped|rejected|ignored)" "$work/all.log" || fail "$service logged no dropped message"
done
# 12 bad messages at most per channel, within the drop log's 20 in full: none only counted.
grep -E "warning [0-9]+ more (dropped|rejected) on" "$work/all.log" && fail "a bad message was counted, not logged in full"
grep -q "jump, followed only once confirmed" "$work/all.log" || fail "no service said it dropped the far-future ARM_STATUS"
grep -q "s off its time on plan" "$work/all.log" || fail "the β-estimator did not drop the INTERACTION an hour off"
grep -E "TASK [0-9]+ .*planning to its goal|task [0-9]+ .*(estimating β̂|θ̂ starts over)" "$work/all.log" && fail "a bad TASK switched a service"
for service in phri-beta-estimator phri-theta-learner phri-planner; do
  grep -qE "\[$service\] warning .*TASK" "$work/all.log" || fail "$service did not say it dropped the bad TASKs"
done
grep "theta-learner\] info interaction" "$work/all.log" | grep -qi "nan" && fail "θ̂ became NaN"
"$build/tests/arm_log_check" "$work/run.lcmlog" "$source/deploy/robots/j2s7s300.urdf" || fail "the arm left its joint limits"
echo "bad messages: every service dropped them and the task finished"
