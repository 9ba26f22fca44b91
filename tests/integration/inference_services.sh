#!/bin/bash
# Multi-process test of phri-beta-estimator and phri-theta-learner: a push becomes a θ̂
# change; bad messages on every channel are dropped without a crash or a change; the learner,
# killed with SIGKILL and restarted, resumes θ̂ from its state file. Runs inside a private
# network namespace it creates, with its own LCM port. Usage: inference_services.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
enter_private_netns "$0" "$@"
url='udpm://239.255.76.67:7783?ttl=0'
# SIGTERM at exit: `timeout` passes it on to the service it runs.
make_workdir
cfg=$source/deploy/config
learner_args=(--config "$cfg/theta_learner.yaml" --set "state_file=$work/theta.json")
timeout 60 "$build/services/phri-beta-estimator" --config "$cfg/beta_estimator.yaml" --lcm-url "$url" \
  >/dev/null 2>"$work/estimator.log" &
# Not under `timeout`: this one is killed with SIGKILL below, by its own pid.
"$build/services/phri-theta-learner" "${learner_args[@]}" --lcm-url "$url" >/dev/null 2>"$work/learner1.log" &
learner=$!
probe="$build/tests/inference_probe"
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "--- $f"; cat "$f"; done; exit 1; }
learned=$(timeout 30 "$probe" "$url" "$source/deploy/tasks/default.yaml" learn) || fail "learning round"
echo "learned: $learned"
grep -q "dropped" "$work/estimator.log" || fail "the estimator logged no dropped message"
grep -q "dropped" "$work/learner1.log" || fail "the learner logged no dropped message"
kill -9 "$learner"
wait "$learner" 2>/dev/null || true
[[ -s "$work/theta.json" ]] || fail "no θ̂ state file"
timeout 60 "$build/services/phri-theta-learner" "${learner_args[@]}" --lcm-url "$url" \
  >/dev/null 2>"$work/learner2.log" &
resumed=$(timeout 30 "$probe" "$url" "$source/deploy/tasks/default.yaml" listen) || fail "no THETA after restart"
echo "after restart: $resumed"
[[ "$resumed" == "$learned" ]] || fail "θ̂ after restart ($resumed) differs from before ($learned)"
grep -q "resumed" "$work/learner2.log" || fail "the restarted learner did not resume"
echo "inference services: ok"
