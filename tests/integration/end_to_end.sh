#!/bin/bash
# The paper's point, end to end, with all six services as processes (deploy/run-system.sh, each
# run in its own network namespace): on task 1 (the robot knows table height, the person
# corrects it) both methods learn θ_table upward; on task 2 (the robot knows only cup
# orientation, the person corrects table height) the adaptive method changes θ_cup far less
# than the fixed one — by the length of the θ̂ path (the paper's second measure), since a fixed
# learner can go one way and back and end near where it began. The sequential method (the adaptive update with the relevance filter's
# posterior) must learn θ_table upward on task 1 and change θ_cup on task 2 far less than fixed;
# the sequential-relevance issue's stricter targets (within 10 % of fixed on task 1, at most
# 0.3 × fixed on task 2) are printed, not yet asserted (docs/results.md says where they stand).
# Every run must end at the goal. Runs at twice real time (--speed 2).
# Usage: end_to_end.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
# run-system.sh makes a private network with unshare -rn; without user namespaces: a skip (77).
unshare -rn true 2>/dev/null || { echo "unshare -rn unavailable: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
task_file=$source/deploy/tasks/study.yaml
declare -A final length
for run in "1 adaptive table" "1 fixed table" "1 sequential table" "2 adaptive table" "2 fixed table" "2 sequential table"; do
  read -r task method corrected <<<"$run"
  name=task$task-$method
  if ! PHRI_BUILD=$build timeout 120 "$source/deploy/run-system.sh" --task "$task" --method "$method" --seconds 60 --speed 2 \
      --log "$work/$name.lcmlog" >"$work/$name.out" 2>&1; then
    echo "FAIL: $name did not finish the task"; cat "$work/$name.out"; exit 1
  fi
  "$build/tools/phri/phri" run-report --log "$work/$name.lcmlog" --task "$task_file" --theta-star "$corrected=1" \
    >"$work/$name.json"
  read -r final[$name] length[$name] < <(python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
print(r["theta_path"][-1][0], r["theta_path_length"])' "$work/$name.json")
  echo "$name: θ̂ final ${final[$name]}, path length ${length[$name]}, $(grep -c "interaction [0-9]*:" "$work/$name.out") interactions"
done
python3 - "${final[task1-adaptive]}" "${final[task1-fixed]}" "${length[task2-adaptive]}" "${length[task2-fixed]}" \
  "${final[task1-sequential]}" "${length[task2-sequential]}" <<'PY'
import sys
t1a, t1f, t2a, t2f, t1s, t2s = map(float, sys.argv[1:])  # task 2: θ̂ path lengths
problems = []
if not t1a > 0.05: problems.append(f"task 1 adaptive did not learn θ_table upward ({t1a})")
if not t1f > 0.05: problems.append(f"task 1 fixed did not learn θ_table upward ({t1f})")
if not t2f > 0.05: problems.append(f"task 2 fixed learned nothing about θ_cup (path {t2f}): the test shows nothing")
if not t2a < 0.5 * t2f: problems.append(f"task 2: adaptive's θ_cup path {t2a} is not far shorter than fixed's {t2f}")
if not t1s > 0.05: problems.append(f"task 1 sequential did not learn θ_table upward ({t1s})")
if not t2s < 0.5 * t2f: problems.append(f"task 2: sequential's θ_cup path {t2s} is not far shorter than fixed's {t2f}")
print("task 2: adaptive/fixed θ_cup path = %.2f" % (t2a / t2f if t2f else float("nan")))
print("task 1: sequential/fixed θ_table = %.3f; task 2: sequential/fixed θ_cup path = %.3f" %
      (t1s / t1f if t1f else float("nan"), t2s / t2f if t2f else float("nan")))
if problems:
    print("FAIL: " + "; ".join(problems)); sys.exit(1)
PY
