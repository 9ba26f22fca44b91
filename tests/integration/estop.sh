#!/bin/bash
# `phri estop` from outside against phri-arm-sim (real time) in a private network namespace:
# estop_probe tracks a plan, `phri estop` latches the stop (the probe checks the arm holds
# within one status period and refuses a new plan), `phri estop --release` releases it (the arm
# holds, MODE_HOLDING, until the probe's new plan). Usage: estop.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
enter_private_netns "$0" "$@"
make_workdir
url='udpm://239.255.76.67:7794?ttl=0'
timeout 30 "$build/services/phri-arm-sim" --config "$source/deploy/config/arm_sim.yaml" --lcm-url "$url" \
  --run-for 12 2>"$work/arm" &
arm=$!
timeout 30 "$build/tests/estop_probe" "$url" "$source/deploy/tasks/default.yaml" 9 >"$work/probe" &
probe=$!
sleep 3
status=0
"$build/tools/phri/phri" estop --lcm-url "$url" --reason "test engage" | tee "$work/engage"
grep -q '"confirmed":true' "$work/engage" || { echo "phri estop: not confirmed"; status=1; }
sleep 2.5
"$build/tools/phri/phri" estop --release --lcm-url "$url" --reason "test release" | tee "$work/release"
grep -q '"confirmed":true' "$work/release" || { echo "phri estop --release: not confirmed"; status=1; }
# Bad usage is exit 2 with one line.
rc=0; "$build/tools/phri/phri" estop --lcm-url "$url" --timeout -1 2>"$work/bad" || rc=$?
[[ $rc == 2 ]] || { echo "bad --timeout: exit $rc, expected 2"; status=1; }
wait "$probe" || { echo "estop_probe failed"; status=1; }
cat "$work/probe"
wait "$arm" || true
[[ $status == 0 ]] || { echo "--- arm"; cat "$work/arm"; }
exit $status
