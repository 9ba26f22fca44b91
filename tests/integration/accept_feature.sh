#!/bin/bash
# The paper's task 2 under phri-launch (the robot knows cup, the person corrects table height):
# the θ-learner's misspecification alarm is published on MISSPECIFICATION; `phri accept-feature
# table` adds table to the hypothesis space, THETA names it, the β-estimator follows, θ_table is
# learned from the next pushes, and each of the β-estimator, the planner and the θ-learner,
# killed with kill -9 in turn, carries on with table. In a private network namespace it
# creates. Usage: accept_feature.sh BUILD SOURCE
# PHRI_ACCEPT_AT (s, default 3: before the first push) runs the acceptance later, e.g. 5.5: after
# the first push, whose learning then moves from cup to table.
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
source "$(dirname "$0")/stack.sh"
enter_private_netns "$0" "$@"
make_workdir
url="udpm://239.255.76.67:7797?ttl=0"
task=$source/deploy/tasks/study.yaml
study_sets "$work" "$task" table_irrelevant cup
timeout 60 lcm-logger -f -q --lcm-url="$url" "$work/run.lcmlog" >/dev/null 2>&1 &
timeout 60 "$build/tools/launch/phri-launch" --stack "$source/deploy/config/stack_sim.yaml" --lcm-url "$url" "${study_sets[@]}" \
  --run-for 28 >/dev/null 2>"$work/all.log" &
launcher=$!
fail() { echo "FAIL: $*"; cat "$work/all.log"; exit 1; }
sleep "${PHRI_ACCEPT_AT:-3}"
"$build/tools/phri/phri" accept-feature table --lcm-url "$url" --timeout 5 >"$work/accept.json" || fail "accept-feature was not confirmed"
grep -q '"features":\["cup","table"\]' "$work/accept.json" || fail "THETA does not name [cup, table]: $(cat "$work/accept.json")"
# Pushes end every ~3 s from ~4 s: each kill leaves the restarted service a push to handle.
kill_service() { kill -9 "$(grep -o "started $1 (pid [0-9]*" "$work/all.log" | tail -1 | grep -o "[0-9]*$")"; }
sleep 1.5
kill_service phri-beta-estimator
sleep 3
kill_service phri-planner
sleep 3
kill_service phri-theta-learner
wait "$launcher" || true
sleep 0.5
grep -q "phri-theta-learner\] info accepted feature table" "$work/all.log" || fail "the learner did not accept table"
grep -q "phri-beta-estimator\] info estimating β̂ for \[.*table.*\] from now on" "$work/all.log" || fail "the estimator did not follow THETA"
grep -q "phri-theta-learner\] info resumed θ̂ \[cup, table\]" "$work/all.log" || fail "the restarted learner lost the accepted feature"
# What each restarted service did after its restart (its second "started" line on).
after_restart() { tail -n +"$(grep -n "started $1 " "$work/all.log" | sed -n 2p | cut -d: -f1)" "$work/all.log" | grep "\[$1\]"; }
after_restart phri-beta-estimator | grep -q "info estimating β̂ for \[cup, table\] from now on" ||
  fail "the restarted estimator did not take up the accepted feature from THETA"
# It hears the plan the arm tracks within a second (the planner sends it again), so it goes on
# estimating the pushes of the task, for table too.
after_restart phri-beta-estimator | grep -q "info interaction [0-9]* plan [0-9]* t [0-9.]* s: table ΔΦ" ||
  fail "the restarted estimator estimated no push of the rest of the task"
accepted_seq=$(grep -o "phri-theta-learner\] info accepted feature table.*seq [0-9]*" "$work/all.log" | grep -o "[0-9]*$")
replanned_seq=$(after_restart phri-planner | grep -o "info plan [0-9]* (.*) for θ̂ seq [0-9]*" | head -1 | grep -o "[0-9]*$" || true)
[[ -n "$replanned_seq" && "$replanned_seq" -gt "$accepted_seq" ]] ||
  fail "the restarted planner made no plan for a θ̂ learned after the acceptance (seq ${replanned_seq:-none}, accepted at $accepted_seq)"
# Pushes came between the acceptance (~3 s) and the learner's kill (~11.5 s).
grep -q "phri-theta-learner\] info resumed the misspecification monitor's evidence over [1-9] push" "$work/all.log" ||
  fail "the restarted learner did not resume the monitor's evidence of the task's pushes"
# θ_table is learned from the pushes after the acceptance: some θ̂ [cup, table] update moves it up.
updates=$(grep -o "phri-theta-learner\] info interaction [0-9]*: θ̂ \[[^]]*, [^]]*\] → \[[^]]*\]" "$work/all.log" || true)
[[ -n "$updates" ]] || fail "no push was learned after table was accepted"
grep -o "phri-theta-learner\] info accepted feature table.*" "$work/all.log"
echo "$updates"
python3 - "$updates" <<'PY' || fail "θ_table was not learned upward"
import re, sys
final = [float(m.split(",")[1]) for m in re.findall(r"→ \[([^]]*)\]", sys.argv[1])]
print("θ_table after each push:", final)
sys.exit(0 if final and final[-1] > 0.0 else 1)
PY
"$build/tests/arm_log_check" "$work/run.lcmlog" "$source/deploy/robots/j2s7s300.urdf" || fail "the arm left its limits"
echo "accept_feature: ok"
