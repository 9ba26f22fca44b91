#!/usr/bin/env bash
# The README's main job. Builds phri (installing Debian packages first) and runs it on the
# paper's task. What it runs grows with the project; see README "Status".
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh >/dev/null
cmake -S . -B build -G Ninja >/dev/null
cmake --build build -j2 >/dev/null
phri=build/tools/phri/phri
task=deploy/tasks/default.yaml
start=$(sed -n "s/^start: *\[\(.*\)\]/\1/p" "$task" | tr -d " ")
echo "== link 7 at the authors' start pose =="
"$phri" fk --robot deploy/robots/j2s7s300.urdf --q "$start" --link j2s7s300_link_7
echo "== features of the straight-line plan from start to goal =="
line=$(mktemp --suffix=.json)
trap 'rm -f "$line"' EXIT
"$phri" line --task "$task" --out "$line" >/dev/null
"$phri" features --task "$task" --trajectory "$line"
