#!/bin/bash
# phri-theta-learner with a state file it cannot use or cannot write, as a process: it never
# exits for it (under phri-launch that was a crash loop), moves the file aside, logs one error
# line, and takes θ̂ from the bus when a THETA is heard there, else starts from its configured
# initial θ̂; a write that fails (a full disk: the temporary file is /dev/full) keeps it
# learning with an error and the previous file intact. In a private network namespace it
# creates, with its own LCM port. Usage: state_files.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
enter_private_netns "$0" "$@"
url='udpm://239.255.76.67:7791?ttl=0'
make_workdir
cfg=$source/deploy/config
task=$source/deploy/tasks/default.yaml
probe="$build/tests/inference_probe"
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "--- $f"; cat "$f"; done; exit 1; }
learner() {  # learner NAME STATE_FILE: a θ-learner in the background, its pid in $pid
  "$build/services/phri-theta-learner" --config "$cfg/theta_learner.yaml" --set "state_file=$2" --lcm-url "$url" \
    >/dev/null 2>"$work/$1.log" &
  pid=$!
}
alive() { kill -0 "$1" 2>/dev/null; }
wait_for() {  # wait_for FILE PATTERN: up to 10 s
  for _ in $(seq 100); do grep -q "$2" "$1" && return 0; sleep 0.1; done
  return 1
}
timeout 60 "$build/services/phri-beta-estimator" --config "$cfg/beta_estimator.yaml" --lcm-url "$url" \
  >/dev/null 2>"$work/estimator.log" &
mkdir -p "$work/a" "$work/b" "$work/c"

# A learner that learns one push and keeps θ̂ in a/theta.json.
learner first "$work/a/theta.json"
first=$pid
learned=$(timeout 30 "$probe" "$url" "$task" learn) || fail "learning round"
read -r _ seq value <<<"$learned"
echo "learned: θ̂ seq $seq = $value"

# 1. A truncated file while another learner still publishes THETA: θ̂ from the bus.
head -c 40 "$work/a/theta.json" >"$work/b/theta.json"
learner truncated "$work/b/theta.json"
wait_for "$work/truncated.log" "adopted θ̂ seq $seq" || fail "the learner with a truncated file did not adopt θ̂ seq $seq from the bus"
alive "$pid" || fail "the learner with a truncated file exited"
[[ $(grep -c "\] error" "$work/truncated.log") == 1 ]] || fail "not one error line for the truncated file"
grep "\] error" "$work/truncated.log" | grep -q "moved to $work/b/theta.json.corrupt-" || fail "the error line does not say where the file went"
cmp -s <(head -c 40 "$work/a/theta.json") "$work/b/theta.json.corrupt-"* || fail "the truncated file was not kept as it was"
grep -q "\"seq\": $seq" "$work/b/theta.json" || fail "the adopted θ̂ was not saved"
echo "truncated: $(grep -o "error .*" "$work/truncated.log")"
kill "$pid" "$first"
wait "$pid" "$first" 2>/dev/null || true

# 2. An empty file and no THETA on the bus: the configured initial θ̂, said so.
: >"$work/c/theta.json"
learner empty "$work/c/theta.json"
empty=$pid
heard=$(timeout 30 "$probe" "$url" "$task" listen) || fail "no THETA from the learner with an empty file"
[[ $heard == "theta 0 0" ]] || fail "the learner with an empty file published $heard, not its initial θ̂ (seq 0)"
grep "\] error" "$work/empty.log" | grep -q "starting from the configured initial θ̂" || fail "the error line does not say θ̂ is the initial one"
echo "empty: $(grep -o "error .*" "$work/empty.log")"

# 3. A full disk: the state write fails, the learner goes on learning, the old file stays.
cp "$work/a/theta.json" "$work/c/theta.json"
ln -s /dev/full "$work/c/theta.json.tmp"
timeout 30 "$probe" "$url" "$task" pushes >/dev/null 2>&1 || true  # some of its pushes are older than the first round's
wait_for "$work/empty.log" "θ̂ not saved: .*No space left on device" || fail "a failed state write was not reported"
alive "$empty" || fail "the learner exited after a failed state write"
cmp -s "$work/a/theta.json" "$work/c/theta.json" || fail "the failed write changed the previous state file"
grep -q "interaction [0-9]*: θ̂" "$work/empty.log" || fail "the learner stopped learning"
echo "full disk: $(grep -m1 -o "error θ̂ not saved.*" "$work/empty.log")"
echo "state files: ok"
