#!/bin/bash
# lcm-spy's view of phri: with tools/phri-spy's class path, java loads every class of the
# types jar (and jchart2d's, which lcm-spy's plots need) and decodes every message of a log
# recorded from phri-arm-sim (ARM_STATUS, HEARTBEAT); the first ARM_STATUS's q must be the
# sim's configured initial_q (within 0.02 rad: the arm settles under gravity as it starts). In a private network namespace. Usage: lcm_spy_types.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
enter_private_netns "$0" "$@"
make_workdir
fail() { echo "FAIL: $*"; tail -n 20 "$work"/*.log 2>/dev/null; exit 1; }
classpath=$(PHRI_BUILD=$build "$source/tools/phri-spy" --print-classpath) || fail "phri-spy found no class path"
jar=${classpath%%:*}
echo "class path: $classpath"
url='udpm://239.255.76.67:7791?ttl=0'
q0=0.1,0.2,0.3,0.4,0.5,0.6,0.7
timeout 20 lcm-logger -f --lcm-url="$url" "$work/arm.lcmlog" >/dev/null 2>&1 &
logger=$!
sleep 0.3
timeout 3 "$build/services/phri-arm-sim" --config "$source/deploy/config/arm_sim.yaml" --set "initial_q=[$q0]" \
  --lcm-url "$url" >/dev/null 2>"$work/arm.log" || [[ $? == 124 ]] || fail "phri-arm-sim failed"
kill -INT "$logger"; wait "$logger" || true
out=$(java -Djava.net.preferIPv4Stack=true -cp "$classpath" "$source/tests/integration/LcmTypesCheck.java" "$jar" \
  "$work/arm.lcmlog") || { echo "$out"; fail "java could not load the types or decode the log"; }
echo "$out"
types=$(ls "$source"/lcmtypes/*.lcm | wc -l)
[[ $(grep -c '^class phri\.' <<<"$out") == "$types" ]] || fail "expected $types phri classes in $jar"
grep -Eq '^channel ARM_STATUS phri\.arm_status_t [0-9]{2,}$' <<<"$out" || fail "no ARM_STATUS decoded"
grep -q '^channel HEARTBEAT phri\.heartbeat_t ' <<<"$out" || fail "no HEARTBEAT decoded"
q=$(sed -n 's/^ARM_STATUS q //p' <<<"$out")
python3 -c '
import sys
q, q0 = ([float(x) for x in a.split(",")] for a in sys.argv[1:])
sys.exit(0 if len(q) == len(q0) and max(abs(a - b) for a, b in zip(q, q0)) < 0.02 else 1)' "$q" "$q0" ||
  fail "decoded q $q is not the initial q $q0"
echo "lcm-spy types: ok"
