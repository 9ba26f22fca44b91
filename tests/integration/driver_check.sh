#!/bin/bash
# `phri driver-check` against phri-arm-sim in a private network namespace: the simulator as
# shipped passes every clause (the start guard too: the check starts first); then one simulator
# broken on purpose (test_faults and safety settings: no watchdog, no plan-age check, plan
# limits ignored, torque sign flipped) must fail exactly the clauses it breaks and pass the
# rest. Usage: driver_check.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
enter_private_netns "$0" "$@"
make_workdir
url="udpm://239.255.76.67:7799?ttl=0"
status=0

# check NAME [--set KEY=VALUE ...]: driver-check started before the driver; the report in $work/NAME.json.
check() {
  local name=$1; shift
  timeout 60 "$build/tools/phri/phri" driver-check --task "$source/deploy/tasks/default.yaml" --lcm-url "$url" \
    --wrench --report "$work/$name.json" >"$work/$name.out" 2>&1 &
  local checker=$!
  sleep 0.3
  timeout 60 "$build/services/phri-arm-sim" --config "$source/deploy/config/arm_sim.yaml" --lcm-url "$url" \
    --run-for 50 "$@" 2>"$work/$name.arm" &
  local arm=$!
  local rc=0
  wait "$checker" || rc=$?
  kill -INT "$arm" 2>/dev/null || true
  wait "$arm" || true
  echo "--- $name (exit $rc)"
  cat "$work/$name.out"
  return $rc
}
# verdict NAME CLAUSE: the verdict of CLAUSE in NAME's report.
verdict() {
  python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print(next(c["verdict"] for c in r["clauses"] if c["clause"]==sys.argv[2]))' \
    "$work/$1.json" "$2"
}
fail() { echo "FAIL: $*"; status=1; }

rc=0; check shipped || rc=$?
[[ $rc == 0 ]] || fail "the shipped simulator did not pass (exit $rc)"
! grep -q "NOT CHECKED" "$work/shipped.out" || fail "a clause was not checked against the simulator"

broken_clauses=("watchdog" "refuses: stale" "refuses: too fast" "refuses: beyond a position limit" "torque sign")
rc=0; check broken --set safety.watchdog_timeout=0 --set safety.max_plan_age=0 \
  --set test_faults.ignore_plan_limits=true --set test_faults.flip_torque_sign=true || rc=$?
[[ $rc == 1 ]] || fail "the broken simulator: exit $rc, expected 1"
for clause in "${broken_clauses[@]}"; do
  [[ $(verdict broken "$clause") == FAIL ]] || fail "the broken simulator passed \"$clause\""
done
for clause in "status rate" "monotonic utime" "plan acceptance" "tracking" "refuses: starts away from the arm" \
              "refuses: malformed (six joints)" "refuses: malformed (a NaN waypoint)" "e-stop latch" "e-stop release" "start guard"; do
  [[ $(verdict broken "$clause") == PASS ]] || fail "the broken simulator failed \"$clause\", which it keeps"
done
grep -q "TEST FAULTS" "$work/broken.arm" || fail "the broken simulator did not warn about its test faults"

# Bad input: a --joint the arm does not have is exit 2 with one line.
rc=0; "$build/tools/phri/phri" driver-check --task "$source/deploy/tasks/default.yaml" --lcm-url "$url" --joint 9 2>"$work/bad" || rc=$?
[[ $rc == 2 && $(wc -l <"$work/bad") == 1 ]] || fail "--joint 9: exit $rc, expected 2 with one line: $(cat "$work/bad")"
[[ $status == 0 ]] && echo "driver_check: ok" || { cat "$work/broken.arm"; }
exit $status
