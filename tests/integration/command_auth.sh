#!/bin/bash
# Command authentication with the arm simulator and the planner as processes, both with the
# same key file: the arm tracks the planner's signed plans; an intruder on the bus
# (command_forger) sends an unsigned plan, one signed with another key, a genuine tag with
# tampered plan bytes, a replay of a genuine plan with its tag, and a forged ESTOP release: the
# arm refuses each with its reason and tracks none of them. The intruder's TASKs (unsigned,
# another key) are refused by the planner; `phri task --auth-key` with the key is obeyed. In a private network namespace it
# creates, with its own LCM port. Usage: command_auth.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$(dirname "$0")/netns.sh"
enter_private_netns "$0" "$@"
url='udpm://239.255.76.67:7793?ttl=0'
make_workdir
cfg=$source/deploy/config
head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \n' >"$work/command.key"
chmod 600 "$work/command.key"
timeout 40 "$build/services/phri-arm-sim" --config "$cfg/arm_sim.yaml" --lcm-url "$url" \
  --set "auth_key_file=$work/command.key" >/dev/null 2>"$work/arm.log" &
timeout 40 "$build/services/phri-planner" --config "$cfg/planner.yaml" --lcm-url "$url" \
  --set "auth_key_file=$work/command.key" --set "state_file=$work/planner.json" >/dev/null 2>"$work/planner.log" &
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "--- $f"; cat "$f"; done; exit 1; }
genuine=$(timeout 25 "$build/tests/command_forger" "$url") || fail "the forger heard no signed plan"
sleep 0.5
grep -q "phri-arm-sim\] info executing only TRAJECTORY and ESTOP releases signed" "$work/arm.log" || fail "the arm did not load the key"
grep -q "phri-arm-sim\] info tracking plan $genuine " "$work/arm.log" || fail "the arm did not track the signed plan $genuine"
for reason in "TRAJECTORY: unsigned (no TRAJECTORY_AUTH tag" "TRAJECTORY: forged" "TRAJECTORY: replayed (counter" "ESTOP: forged"; do
  grep -q "rejected.*$reason" "$work/arm.log" || fail "the arm did not refuse a command as '$reason'"
done
[[ $(grep -c "rejected.*TRAJECTORY: unsigned" "$work/arm.log") -ge 2 ]] || fail "the tampered plan was not refused as unsigned"
for forged in $((genuine + 1000)) $((genuine + 2000)); do
  grep -q "tracking plan $forged " "$work/arm.log" && fail "the arm tracked forged plan $forged"
done
grep -q "emergency stop released" "$work/arm.log" && fail "a forged ESTOP release was executed"
for reason in "TASK: unsigned (no TASK_AUTH tag" "TASK: forged"; do
  grep -q "rejected.*$reason" "$work/planner.log" || fail "the planner did not refuse a TASK as '$reason'"
done
grep -q "info TASK" "$work/planner.log" && fail "the planner obeyed a forged TASK"
# The operator's TASK, signed with the key: the task's way back, with absolute paths.
sed "s|\.\./|$source/deploy/|" "$source/deploy/tasks/default.yaml" |
  sed -e "s/^start:/goal_was:/" -e "s/^goal:/start:/" -e "s/^goal_was:/goal:/" >"$work/back.yaml"
timeout 15 "$build/tools/phri/phri" task --task "$work/back.yaml" --lcm-url "$url" --auth-key "$work/command.key" --expect phri-planner \
  >"$work/task.json" || fail "a signed TASK was not confirmed: $(cat "$work/task.json")"
grep -q "info TASK [0-9]* (.*back.yaml): planning to its goal" "$work/planner.log" || fail "the planner did not obey the signed TASK"
grep -o "rejected.*" "$work/arm.log" | sed 's/^/arm: /'
echo "command auth: ok"
