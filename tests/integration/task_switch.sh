#!/bin/bash
# `phri task` mid-run: the whole graph runs the user study's carry (task 1) under phri-launch;
# 5 s in, `phri task --task study_return.yaml --known cup` sends the robot back. The planner's
# next plan goes to the new goal (phri task confirms it), the β-estimator takes the task's
# features, the θ-learner holds the task until a push on that plan, a planner killed with
# kill -9 after the switch comes back on the switched task, and the arm arrives at the new
# goal within its limits. A bad task file is exit 2. In a private network namespace it
# creates. Usage: task_switch.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
source "$(dirname "$0")/stack.sh"
enter_private_netns "$0" "$@"
make_workdir
url="udpm://239.255.76.67:7798?ttl=0"
task=$source/deploy/tasks/study.yaml
back=$source/deploy/tasks/study_return.yaml
study_sets "$work" "$task" table_relevant table
timeout 70 lcm-logger -f -q --lcm-url="$url" "$work/run.lcmlog" >/dev/null 2>&1 &
timeout 70 "$build/tools/launch/phri-launch" --stack "$source/deploy/config/stack_sim.yaml" --lcm-url "$url" "${study_sets[@]}" \
  --run-for 55 >/dev/null 2>"$work/all.log" &
launcher=$!
fail() { echo "FAIL: $*"; cat "$work/all.log"; exit 1; }
sleep 5
"$build/tools/phri/phri" task --task "$back" --known cup --lcm-url "$url" >"$work/task.json" ||
  fail "phri task was not confirmed: $(cat "$work/task.json")"
cat "$work/task.json"
grep -q '"confirmed":true' "$work/task.json" || fail "no plan to the new goal"
sleep 1
pid=$(grep -o "started phri-planner (pid [0-9]*" "$work/all.log" | tail -1 | grep -o "[0-9]*$")
kill -9 "$pid"
timeout 40 "$build/tools/phri/phri" wait-arrival --task "$back" --lcm-url "$url" --timeout 35 >/dev/null ||
  fail "the arm did not arrive at the new task's goal"
# Bad input: a task file that is not one.
echo "goal: [1, 2]" >"$work/bad.yaml"
rc=0; "$build/tools/phri/phri" task --task "$work/bad.yaml" --lcm-url "$url" 2>"$work/bad.err" || rc=$?
[[ $rc == 2 ]] || fail "a bad task file: exit $rc, expected 2"
[[ $(wc -l <"$work/bad.err") == 1 ]] || fail "a bad task file: not one line: $(cat "$work/bad.err")"
kill -INT "$launcher"
wait "$launcher" || true
sleep 0.5
grep -q "phri-planner\] info TASK [0-9]* (.*study_return.yaml): planning to its goal" "$work/all.log" || fail "the planner did not switch"
grep -q "phri-beta-estimator\] info task [0-9]* (.*): estimating β̂ for \[cup\]" "$work/all.log" || fail "the estimator did not switch"
grep -q "phri-theta-learner\] info task [0-9]* (.*): θ̂ starts over" "$work/all.log" || fail "the learner did not hear TASK"
[[ $(grep -c "started phri-planner " "$work/all.log") == 2 ]] || fail "the killed planner was not restarted once"
grep -q "phri-planner\] info on task [0-9]* (.*study_return.yaml) since TASK" "$work/all.log" ||
  fail "the restarted planner forgot the switched task"
"$build/tests/arm_log_check" "$work/run.lcmlog" "$source/deploy/robots/j2s7s300.urdf" || fail "the arm left its limits"
echo "task_switch: ok"
