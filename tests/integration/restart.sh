#!/bin/bash
# Kill -9 every service in turn while the paper's task runs under phri-launch: each is
# restarted, θ̂ survives the learner's death, the arm never leaves its joint limits, and the
# task still finishes. In a private network namespace it creates. Usage: restart.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
source "$(dirname "$0")/stack.sh"
enter_private_netns "$0" "$@"
make_workdir
url="udpm://239.255.76.67:7788?ttl=0"
state_sets "$work"
timeout 60 lcm-logger -f -q --lcm-url="$url" "$work/run.lcmlog" >/dev/null 2>&1 &
timeout 60 "$build/tools/launch/phri-launch" --stack "$source/deploy/config/stack_sim.yaml" --lcm-url "$url" "${state_sets[@]}" \
  --set restart.initial_backoff=0.2 --run-for 32 >/dev/null 2>"$work/all.log" &
launcher=$!
pid_of() { grep -o "started $1 (pid [0-9]*" "$work/all.log" | tail -1 | grep -o "[0-9]*$"; }
sleep 4
for service in phri-torque-monitor phri-human-sim phri-beta-estimator phri-theta-learner phri-planner; do
  pid=$(pid_of "$service")
  [[ -n "$pid" ]] || { echo "FAIL: $service never started"; cat "$work/all.log"; exit 1; }
  kill -9 "$pid"
  sleep 3
done
wait "$launcher" || true
sleep 0.5
fail() { echo "FAIL: $*"; cat "$work/all.log"; exit 1; }
for service in phri-torque-monitor phri-human-sim phri-beta-estimator phri-theta-learner phri-planner; do
  [[ $(grep -c "started $service " "$work/all.log") -ge 2 ]] || fail "$service was not restarted"
done
grep -q "phri-arm-sim\] info plan [0-9]* done" "$work/all.log" || fail "the task did not finish"
before=$(grep -o "phri-theta-learner\] info interaction [0-9]*: θ̂ .* → \[[^]]*\]" "$work/all.log" | head -n 1 || true)
resumed=$(grep -o "phri-theta-learner\] info resumed θ̂ .*" "$work/all.log" | head -n 1 || true)
if [[ -n "$before" ]]; then
  [[ -n "$resumed" ]] || fail "the learner had learned but did not resume θ̂ after its restart"
fi
echo "learned: ${before:-nothing before the learner died}"
echo "${resumed:-}"
"$build/tests/arm_log_check" "$work/run.lcmlog" "$source/deploy/robots/j2s7s300.urdf" || fail "the arm left its joint limits"
echo "restart: ok"
