#!/usr/bin/env bash
# The inference core alone, no processes: builds phri (installing Debian packages first) and
# runs β̂, P(relevant) and both θ̂ updates on the paper's task for two
# scripted corrections, one relevant and one the robot cannot represent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh >/dev/null
cmake -S . -B build -G Ninja >/dev/null
cmake --build build -j2 >/dev/null
phri=build/tools/phri/phri
task=deploy/tasks/default.yaml
line=$(mktemp --suffix=.json)
trap 'rm -f "$line"' EXIT
"$phri" line --task "$task" --out "$line"

# At 4.1 s these joint torques (Kinova sign) move link 7 mostly downward: a table correction.
push_down=0.5,6.0,-0.3,5.0,-0.2,1.0,-0.1
summarise() { /usr/bin/python3 tools/report/summarise_infer.py; }
echo "== Task 1: the robot knows the table feature; the person pushes the cup down toward the table =="
"$phri" infer --task "$task" --trajectory "$line" --push-time 4.1 --push "$push_down" --known table | summarise
echo "== Task 2: the robot knows only cup orientation; the same push (irrelevant to it) =="
"$phri" infer --task "$task" --trajectory "$line" --push-time 4.1 --push "$push_down" --known cup | summarise
