#!/bin/bash
# phri-launch with the real β-estimator and θ-learner: both start, a SIGKILLed service is
# restarted, SIGTERM to the launcher stops everything, and --systemd writes units. Inside a
# private network namespace it creates, with its own LCM port. Usage: launcher.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
enter_private_netns "$0" "$@"
make_workdir
cfg=$source/deploy/config
cat > "$work/stack.yaml" <<YAML
lcm_url: udpm://239.255.76.67:7784?ttl=0
restart: {initial_backoff: 0.2, max_backoff: 1, stable_after: 10, max_restarts: 5, stop_grace: 3}
services:
  - {exec: phri-beta-estimator, config: $cfg/beta_estimator.yaml}
  - {exec: phri-theta-learner, config: $cfg/theta_learner.yaml, host: brain}
  - {exec: phri-arm-sim, config: $cfg/arm_sim.yaml, host: robot}
YAML
fail() { echo "FAIL: $*"; cat "$work/launch.log"; exit 1; }
timeout 30 "$build/tools/launch/phri-launch" --stack "$work/stack.yaml" --host brain --run-for 20 \
  --set "phri-theta-learner:state_file=$work/theta.json" \
  >/dev/null 2>"$work/launch.log" &
launcher=$!
for _ in $(seq 50); do grep -q "started phri-theta-learner" "$work/launch.log" && break; sleep 0.1; done
sleep 1
grep -q "started phri-arm-sim" "$work/launch.log" && fail "started a service of another host"
learner=$(grep -o "started phri-theta-learner (pid [0-9]*" "$work/launch.log" | grep -o "[0-9]*$")
kill -9 "$learner"
for _ in $(seq 50); do [[ $(grep -c "started phri-theta-learner" "$work/launch.log") -ge 2 ]] && break; sleep 0.1; done
[[ $(grep -c "started phri-theta-learner" "$work/launch.log") -ge 2 ]] || fail "the killed learner was not restarted"
grep -q "phri-theta-learner killed by signal 9" "$work/launch.log" || fail "the crash was not logged"
kill -TERM "$launcher"
wait "$launcher" || fail "phri-launch exited non-zero"
grep -q "stopped phri-beta-estimator" "$work/launch.log" || fail "estimator not stopped cleanly"
grep -q "stopped phri-theta-learner" "$work/launch.log" || fail "learner not stopped cleanly"
"$build/tools/launch/phri-launch" --stack "$work/stack.yaml" --host brain --systemd "$work/units" >/dev/null
grep -q "^ExecStart=.*phri-theta-learner' *--config\|^ExecStart=.*phri-theta-learner '--config'" "$work/units/phri-theta-learner.service" \
  || fail "systemd unit lacks ExecStart: $(cat "$work/units/phri-theta-learner.service")"
grep -q "^Restart=on-failure" "$work/units/phri-theta-learner.service" || fail "systemd unit lacks Restart"
[[ -f "$work/units/phri-brain.target" ]] || fail "no target unit"
echo "launcher: ok"
