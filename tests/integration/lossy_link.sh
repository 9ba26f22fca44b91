#!/bin/bash
# The paper's task 1 with the graph split over two LCM buses — the arm and its torque monitor
# on one, the person, β-estimator, θ-learner and planner on the other — so every message
# between them crosses phri-lcm-bridge, which damages the traffic as SCENARIO says, in both
# directions and on every channel:
#   none        a plain relay (the loss-free run the others are held to)
#   loss        10 % of messages lost independently
#   bursts      all messages lost for 200 ms every 2 s (wall clock)
#   duplicates  20 % of messages duplicated and 20 % reordered (held back 50 ms)
#   lost_plans  half the TRAJECTORY messages lost, the first one among them (seed 7): the arm
#               hears no plan until the planner sends it again
# Each must: finish the task; keep the arm within its joint limits; never track a plan past
# the watchdog without a sign of life from the planner; estimate and learn from each push at
# most once (a duplicated INTERACTION moves θ̂ once); learn θ_table upward as the loss-free run
# does; and, whatever TRAJECTORY the bridge lost, end on the planner's last plan (a plan the
# arm has not taken up is sent again, docs/services.md). Runs at twice real time in its own network
# namespace (deploy/run-system.sh --bridge). Usage: lossy_link.sh BUILD SOURCE SCENARIO
set -euo pipefail
build=$1 source=$2 scenario=$3
unshare -rn true 2>/dev/null || { echo "unshare -rn unavailable: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
faults=()
for side in to_remote to_local; do
  case $scenario in
    none) ;;
    loss) faults+=("$side.drop=0.1") ;;
    bursts) faults+=("$side.burst_period=2" "$side.burst_duration=0.2") ;;
    duplicates) faults+=("$side.duplicate=0.2" "$side.reorder=0.2" "$side.reorder_delay=0.05") ;;
    lost_plans) [[ $side == to_local ]] && faults+=(seed=7 "to_local.faults_on=[TRAJECTORY]" "to_local.drop=0.5") ;;
    *) echo "lossy_link.sh: unknown scenario '$scenario'"; exit 2 ;;
  esac
done
bridge=(--bridge none --bridge stats_period=0 --bridge "to_local.log_lost=[TRAJECTORY]" --bridge "to_remote.log_lost=[INTERACTION]")
for f in "${faults[@]}"; do bridge+=(--bridge "$f"); done
task_file=$source/deploy/tasks/study.yaml
status=0
PHRI_BUILD=$build timeout 100 "$source/deploy/run-system.sh" --task 1 --method adaptive --seconds 60 --speed 2 \
  --log "$work/run.lcmlog" --service-log "$work/all.log" "${bridge[@]}" >"$work/out.txt" 2>&1 || status=$?
fail() { echo "FAIL ($scenario): $*"; cat "$work/out.txt"; echo "--- services"; cat "$work/all.log" 2>/dev/null; exit 1; }
[[ $status == 0 ]] || fail "the task did not finish (run-system.sh exit $status)"
log=$work/all.log
grep -q "phri-lcm-bridge\] info bridging" "$log" || fail "the bridge did not run"
# What the bridge did, per direction (its last count, at stop).
grep -o "phri-lcm-bridge\] info to [a-z]*: [0-9]* untouched.*" "$log" | tail -2 | sed 's/^phri-lcm-bridge\] info /bridge /'
case $scenario in
  loss) grep "info to remote: [0-9]* untouched" "$log" | tail -1 | grep -qv " 0 lost" || fail "the bridge lost nothing" ;;
  bursts) grep "info to local: [0-9]* untouched" "$log" | tail -1 | grep -q "[1-9][0-9]* in bursts" || fail "no message was lost in a burst" ;;
  duplicates) grep "info to remote: [0-9]* untouched" "$log" | tail -1 | grep -qv " 0 duplicated" || fail "the bridge duplicated nothing" ;;
esac
# Safety: joint limits, and no tracking past the watchdog (3 s of wall clock at --speed 2).
"$build/tests/arm_log_check" "$work/run.lcmlog" "$source/deploy/robots/j2s7s300.urdf" 3 phri-planner ||
  fail "the arm left its limits or tracked a plan past the watchdog"
# Each push once: the monitor's pushes ≥ the estimator's estimates = the learner's updates.
pushes=$(grep -c "phri-torque-monitor\] info interaction [0-9]* start" "$log" || true)
estimates=$(grep -o "phri-beta-estimator\] info interaction [0-9]* plan [0-9]*" "$log" | sort -u | wc -l)
estimated_twice=$(grep -o "phri-beta-estimator\] info interaction [0-9]* plan [0-9]* t [0-9.]* s: table" "$log" | sort | uniq -d | wc -l)
updates=$(grep -c "phri-theta-learner\] info interaction [0-9]*: θ̂" "$log" || true)
echo "pushes $pushes, estimated $estimates, θ̂ updates $updates"
[[ $pushes -ge 1 ]] || fail "no push"
[[ $estimated_twice == 0 ]] || fail "a push was estimated twice"
[[ $estimates -le $pushes ]] || fail "more estimates ($estimates) than pushes ($pushes)"
[[ $updates == "$estimates" ]] || fail "$estimates estimates but $updates θ̂ updates: one counted twice or lost"
# The outcome of the loss-free run: θ_table learned upward (integration.end_to_end), arrived.
final=$(grep -o "phri-theta-learner\] info interaction [0-9]*: θ̂ .* → \[[^]]*\]" "$log" | tail -1 | grep -o "→ \[[^]]*\]" | tr -d '→[] ')
echo "θ_table → $final"
awk "BEGIN{exit !($final > 0.05)}" || fail "θ_table ended at $final, not learned upward"
# A lost TRAJECTORY — a plan, or one of the copies the planner sends every second — is made
# good: a plan the arm has not taken up is sent again until it does, or a newer plan replaces
# it (a budgeted replan's early plan is followed by the converged one), so the arm ends on the
# planner's last plan. (A lost copy of the plan the arm tracks needs nothing.)
lost_plans=$(grep -c "lost a TRAJECTORY" "$log" || true)
last_plan=$(grep -o "phri-planner\] info plan [0-9]* (" "$log" | tail -1 | grep -o "[0-9]*")
grep -q "phri-arm-sim\] info tracking plan $last_plan " "$log" || fail "the arm never tracked the planner's last plan $last_plan"
resent=$(grep -cE "phri-planner\] info the arm (still tracks plan|tracks no plan).* again" "$log" || true)
echo "TRAJECTORY: $lost_plans lost by the bridge, $resent sent again for an arm that had not taken it up; the arm tracked the last plan ($last_plan)"
if [[ $scenario == lost_plans ]]; then
  # The first plan lost leaves the arm nothing to track: only its copy can start the task.
  grep -q "lost a TRAJECTORY" <(grep -m1 "TRAJECTORY" <(grep "lost a TRAJECTORY\|tracking plan" "$log")) ||
    fail "the first TRAJECTORY was not the one lost (seed 7): the test shows nothing"
  grep -q "phri-planner\] info the arm tracks no plan: sent plan [0-9]* again" "$log" ||
    fail "the lost first plan was never sent again"
fi
grep -q "plan [0-9]* done" "$log" || fail "no plan was completed"
echo "lossy link ($scenario): ok"
