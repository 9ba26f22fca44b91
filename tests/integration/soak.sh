#!/bin/bash
# A soak of the whole graph as processes, in a private network namespace: the user study's
# carry there and back (deploy/tasks/study.yaml, study_return.yaml) as TASKS tasks back to back,
# switched by `phri task`, at SPEED × real time, while a seeded chooser kill -9s a random
# service (the arm included) every KILL s of simulated time and phri-launch restarts it.
# Per task (tasks.csv): finished, pushes, θ̂ at the end, the arm within its limits, the kills
# during it; per service (resources.csv, every 5 s): RSS and open file descriptors of the
# running process. It fails when a task does not finish, the arm leaves its limits, a task
# with pushes ends with θ̂ where it started, or a process grows its descriptors or memory.
#   soak.sh BUILD SOURCE [--tasks N] [--speed S] [--kill-every SIM_S] [--seed N] [--out DIR]
# ctest runs a short one; docs/results.md ("Soak") has the long one's figures and command.
set -euo pipefail
build=$1 source=$2
shift 2
tasks=4 speed=2 kill_every=30 seed=1 out=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --tasks) tasks=$2 ;; --speed) speed=$2 ;; --kill-every) kill_every=$2 ;; --seed) seed=$2 ;; --out) out=$2 ;;
    *) echo "soak.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift 2
done
[[ $tasks =~ ^[1-9][0-9]*$ && $seed =~ ^[0-9]+$ ]] || { echo "soak.sh: --tasks and --seed must be whole numbers" >&2; exit 2; }
source "$(dirname "$0")/netns.sh"
source "$(dirname "$0")/stack.sh"
enter_private_netns "$0" "$build" "$source" --tasks "$tasks" --speed "$speed" --kill-every "$kill_every" --seed "$seed" \
  ${out:+--out "$out"}
make_workdir
[[ -n $out ]] || out=$work/out
mkdir -p "$out"
url="udpm://239.255.76.67:7800?ttl=0"
phri=$build/tools/phri/phri
forward=$source/deploy/tasks/study.yaml
back=$source/deploy/tasks/study_return.yaml
scaled() { awk "BEGIN{print $1 * $speed}"; }
services=(phri-arm-sim phri-torque-monitor phri-human-sim phri-beta-estimator phri-theta-learner phri-planner)
budget=$((tasks * 40 + 60))  # wall s: a task takes about 25 s of arm time
# The simulated arm keeps its rest state, so a killed simulator comes back with the arm where it
# was and its clock going on, as a real arm and driver would (sim/arm_rest.hpp).
study_sets "$work" "$forward" table_relevant table
# The log exists before the launcher's redirection opens it: the first task counts its lines.
: >"$work/all.log"
timeout $((budget + 20)) "$build/tools/launch/phri-launch" --stack "$source/deploy/config/stack_sim.yaml" --lcm-url "$url" \
  "${study_sets[@]}" --set "phri-arm-sim:state_file=$work/arm.json" --set "phri-arm-sim:time_scale=$speed" \
  --set "phri-arm-sim:safety.watchdog_timeout=$(scaled 3)" --set "phri-planner:replan_lookahead=$(scaled 1)" \
  --set restart.max_restarts=100000 --run-for "$budget" >/dev/null 2>"$work/all.log" &
launcher=$!
pid_of() { grep -o "started $1 (pid [0-9]*" "$work/all.log" | tail -1 | grep -o "[0-9]*$" || true; }

: >"$out/kills.csv"  # this run's kills only, in an --out used before too
# The chooser: every KILL s of arm time, kill -9 one service drawn with the seeded RANDOM.
(
  RANDOM=$seed
  wall=$(awk "BEGIN{print $kill_every / $speed}")
  while sleep "$wall"; do
    service=${services[RANDOM % ${#services[@]}]}
    pid=$(pid_of "$service")
    [[ -n $pid ]] && kill -9 "$pid" 2>/dev/null && echo "$(date +%s.%N),$service,$pid" >>"$out/kills.csv"
  done
) &
# The sampler: RSS (kB) and open descriptors of each service's current process every 5 s.
echo "time,service,pid,rss_kb,fds" >"$out/resources.csv"
(
  while sleep 5; do
    for service in "${services[@]}"; do
      pid=$(pid_of "$service")
      [[ -n $pid && -d /proc/$pid ]] || continue
      rss=$(awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
      fds=$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)
      [[ -n $rss ]] && echo "$(date +%s.%N),$service,$pid,$rss,$fds" >>"$out/resources.csv"
    done
  done
) &

echo "task,goal,started,finished,wall_s,pushes,theta_table,within_limits,kills" >"$out/tasks.csv"
for ((i = 1; i <= tasks; i++)); do
  file=$forward
  (( i % 2 == 0 )) && file=$back
  kills_before=$(wc -l <"$out/kills.csv")
  log_before=$(wc -l <"$work/all.log")
  t0=$(date +%s.%N)
  timeout 120 lcm-logger -f -q --lcm-url="$url" "$work/task.lcmlog" >/dev/null 2>&1 &
  logger=$!
  started=1
  if (( i > 1 )); then
    # A TASK that no planner heard (it was being restarted) is not confirmed: the operator
    # sends it again, as this does, at most three times.
    started=0
    for attempt in 1 2 3; do
      "$phri" task --task "$file" --lcm-url "$url" --timeout 3 >"$work/task.json" 2>>"$work/task.err" && { started=1; break; }
    done
  fi
  finished=0
  [[ $started == 1 ]] && timeout 100 "$phri" wait-arrival --task "$file" --lcm-url "$url" --timeout 90 >/dev/null && finished=1
  sleep 0.3
  kill -INT "$logger" 2>/dev/null || true
  wait "$logger" || true
  within=0
  "$build/tests/arm_log_check" "$work/task.lcmlog" "$source/deploy/robots/j2s7s300.urdf" >"$work/limits.txt" 2>&1 && within=1
  pushes=0 theta=nan
  if "$phri" run-report --log "$work/task.lcmlog" --task "$file" --theta-star table=1 >"$work/report.json" 2>/dev/null; then
    read -r pushes theta < <(python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
names = r["learned_features"]
print(r["interactions"], r["theta_path"][-1][names.index("table")] if "table" in names and r["theta_path"] else "nan")' "$work/report.json")
  fi
  kills=$(( $(wc -l <"$out/kills.csv") - kills_before ))
  goal=forward; [[ $file == "$back" ]] && goal=back
  echo "$i,$goal,$started,$finished,$(awk "BEGIN{printf \"%.1f\", $(date +%s.%N) - $t0}"),$pushes,$theta,$within,$kills" | tee -a "$out/tasks.csv"
  [[ $within == 1 ]] || cp "$work/task.lcmlog" "$out/task$i-limits.lcmlog"
  if [[ $finished == 0 ]]; then  # what the arm and the planner said meanwhile, for the failure's report
    echo "--- task $i not finished: the arm's and the planner's last lines since it began"
    tail -n +"$((log_before + 1))" "$work/all.log" | grep -E "phri-(arm-sim|planner)\]|phri-launch" | grep -v "dropped (" | tail -40 | cut -c1-240 || true
  fi
done
kill -INT "$launcher" 2>/dev/null || true
wait "$launcher" || true
cp "$work/all.log" "$out/services.log"
python3 "$source/tests/integration/soak_report.py" "$out" | tee "$out/report.md"
