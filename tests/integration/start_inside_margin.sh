#!/bin/bash
# The arm starts with link 7 2.6 mm inside the laptop on the table (a person pressed it there,
# or a simulator resumed mid-push: a 200-task soak held there for its last 113 tasks). The
# planner's way out was then refused ("no way out"); it now plans its first segments out of
# the margin, warns naming the pair, and the arm carries out the study's task to its goal within
# its limits. The whole graph under phri-launch, the simulated person correcting the table, in a
# private network namespace it creates. Usage: start_inside_margin.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
source "$(dirname "$0")/stack.sh"
enter_private_netns "$0" "$@"
make_workdir
url="udpm://239.255.76.67:7802?ttl=0"
task=$source/deploy/tasks/study.yaml
in_laptop="[3.293259, 1.191358, 4.105909, 2.867366, 4.024301, 5.149000, 2.588704]"
study_sets "$work" "$task" table_relevant table "$in_laptop"
timeout 60 lcm-logger -f -q --lcm-url="$url" "$work/run.lcmlog" >/dev/null 2>&1 &
timeout 60 "$build/tools/launch/phri-launch" --stack "$source/deploy/config/stack_sim.yaml" --lcm-url "$url" "${study_sets[@]}" \
  --run-for 45 >/dev/null 2>"$work/all.log" &
launcher=$!
fail() { echo "FAIL: $*"; cat "$work/all.log"; exit 1; }
timeout 45 "$build/tools/phri/phri" wait-arrival --task "$task" --lcm-url "$url" --timeout 40 >/dev/null ||
  fail "the arm did not arrive at the task's goal"
kill -INT "$launcher"
wait "$launcher" || true
sleep 0.5
grep -q "phri-planner\] warning plan [0-9]*: start is in collision: j2s7s300_link_7 / laptop at -0.002[0-9]* m, and the first .* the margin" \
  "$work/all.log" || fail "the planner did not plan a way out of the laptop"
if grep -q "no way out" "$work/all.log"; then fail "a plan was refused: $(grep -m1 "no way out" "$work/all.log")"; fi
"$build/tests/arm_log_check" "$work/run.lcmlog" "$source/deploy/robots/j2s7s300.urdf" || fail "the arm left its limits"
echo "start_inside_margin: ok"
