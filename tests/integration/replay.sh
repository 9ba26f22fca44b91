#!/bin/bash
# Record/replay: a run of phri-beta-estimator and phri-theta-learner is recorded with
# lcm-logger; its TRAJECTORY and INTERACTION messages, replayed with lcm-logplayer into fresh
# services on another port, reproduce the recorded BETA_ESTIMATE and THETA messages to 1e-9.
# Inside a private network namespace it creates. Usage: replay.sh BUILD SOURCE
# (Debian lcm-logger 1.3.1 rejects the short option -l: use --lcm-url=.)
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
enter_private_netns "$0" "$@"
make_workdir
cfg=$source/deploy/config
fail() { echo "FAIL: $*"; tail -n 20 "$work"/*.log 2>/dev/null; exit 1; }
run_services() {  # PORT STATE_FILE TAG
  local url="udpm://239.255.76.67:$1?ttl=0"
  timeout 60 lcm-logger -f --lcm-url="$url" "$work/$3.lcmlog" >/dev/null 2>&1 &
  timeout 60 "$build/services/phri-beta-estimator" --config "$cfg/beta_estimator.yaml" --set "known=[table, cup]" \
    --lcm-url "$url" >/dev/null 2>"$work/estimator_$3.log" &
  timeout 60 "$build/services/phri-theta-learner" --config "$cfg/theta_learner.yaml" --set "known=[table, cup]" \
    --set "initial_theta=[0.0, 0.0]" --set "state_file=$2" --lcm-url "$url" >/dev/null 2>"$work/learner_$3.log" &
}
stop_services() { kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; }

run_services 7785 "$work/theta_rec.json" rec
timeout 30 "$build/tests/inference_probe" "udpm://239.255.76.67:7785?ttl=0" "$source/deploy/tasks/default.yaml" pushes \
  || fail "the recorded run did not estimate every push"
stop_services

run_services 7786 "$work/theta_rep.json" rep
sleep 1  # fresh services subscribed before the first replayed message
timeout 30 lcm-logplayer --lcm-url="udpm://239.255.76.67:7786?ttl=0" -e '^(TRAJECTORY|INTERACTION)$' "$work/rec.lcmlog" \
  || fail "lcm-logplayer failed"
sleep 1
stop_services
"$build/tests/log_compare" "$work/rec.lcmlog" "$work/rep.lcmlog" || fail "replay differs from the recording"
echo "replay: ok"
