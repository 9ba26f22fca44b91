#!/usr/bin/env bash
# Runs all six services as separate processes — simulated arm, torque monitor, simulated
# person, β-estimator, θ-learner, planner — under phri-launch, for one of the paper's tasks, in
# a private network namespace of its own (nothing leaves this machine), for a bounded time,
# and prints each interaction as the estimator and learner log it. Records an LCM log.
#   deploy/run-system.sh [--task 1|2|3|4] [--method adaptive|fixed|sequential] [--seconds 60] [--speed 1] [--log FILE]
#                        [--bridge KEY=VALUE ...] [--service-log FILE] [--viz [--viz-port 8080]] [--person-seed N]
# --person-seed: the simulated person's seed (human_sim.yaml's seed, 1): another person of the
# same population, other pushes.
# --viz: phri-viz in the run's namespace too, and its page forwarded to this machine's
# http://127.0.0.1:PORT/ (socat on the host, nsenter into the namespace per connection; docs/viz.md).
# --bridge: run split over two LCM buses (deploy/config/stack_bridged.yaml: the arm and torque
# monitor on one, the rest on the other) joined by phri-lcm-bridge with this key of its config
# set (lcm_bridge.yaml, e.g. to_remote.drop=0.1; repeatable; --bridge none: a plain relay). The
# LCM log then records the arm's bus. --service-log: every service's log lines to FILE.
# (sequential: the adaptive update with the relevance filter's posterior, relevance_mode: sequential)
# Tasks (Bobu et al. 2018): 1 knows table, person corrects table; 2 knows cup, corrects table;
# 3 knows cup, corrects cup; 4 knows table, corrects cup. Expects a build in build/ (or $PHRI_BUILD).
# Ends when the arm is at the goal and still (exit 0), or after --seconds (exit 1), then prints
# a summary: θ̂ path, interactions, regret against the person's θ* (phri run-report), and the
# run's plots (phri plot-run) in a directory beside the log, LOG without .lcmlog + "-plots".
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${PHRI_BUILD:-$PWD/build}
task=1 method=adaptive seconds=60 log="" speed=1 service_log="" bridged=0 viz=0 viz_port=8080 person_seed=
bridge_sets=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --bridge) bridged=1; [[ $2 == none ]] || bridge_sets+=(--set "phri-lcm-bridge:$2"); shift 2 ;;
    --service-log) service_log=$2; shift 2 ;;
    --viz) viz=1; shift ;;
    --viz-port) viz_port=$2; shift 2 ;;
    --task) task=$2; shift 2 ;;
    --method) method=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --log) log=$2; shift 2 ;;
    --speed) speed=$2; shift 2 ;;
    --person-seed) person_seed=$2; shift 2 ;;
    *) echo "run-system.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
case $task in
  1) known=table preset=table_relevant ;;
  2) known=cup preset=table_irrelevant ;;
  3) known=cup preset=cup_relevant ;;
  4) known=table preset=cup_irrelevant ;;
  *) echo "run-system.sh: --task must be 1, 2, 3 or 4" >&2; exit 2 ;;
esac
[[ $method == adaptive || $method == fixed || $method == sequential ]] ||
  { echo "run-system.sh: --method must be adaptive, fixed or sequential" >&2; exit 2; }
[[ $speed =~ ^[0-9]+([.][0-9]+)?$ ]] && awk "BEGIN{exit !($speed >= 0.1 && $speed <= 8)}" ||
  { echo "run-system.sh: --speed must be a number from 0.1 to 8, got '$speed'" >&2; exit 2; }
[[ -z $person_seed || $person_seed =~ ^[0-9]+$ ]] ||
  { echo "run-system.sh: --person-seed must be a whole number, got '$person_seed'" >&2; exit 2; }
if [[ "${PHRI_IN_NETNS:-}" != 1 ]]; then
  again=(--task "$task" --method "$method" --seconds "$seconds" --speed "$speed" --log "${log:-$PWD/phri-task$task-$method.lcmlog}")
  [[ -n $service_log ]] && again+=(--service-log "$service_log")
  [[ -n $person_seed ]] && again+=(--person-seed "$person_seed")
  [[ $bridged == 1 ]] && again+=(--bridge none)
  for set in "${bridge_sets[@]}"; do [[ $set == --set ]] || again+=(--bridge "${set#phri-lcm-bridge:}"); done
  [[ $viz == 0 ]] && exec env PHRI_IN_NETNS=1 unshare -rn "$0" "${again[@]}"
  [[ $viz_port =~ ^[0-9]+$ ]] && ((viz_port >= 1 && viz_port <= 65535)) ||
    { echo "run-system.sh: --viz-port must be a port number, got '$viz_port'" >&2; exit 2; }
  command -v socat >/dev/null || { echo "run-system.sh: --viz needs socat (Debian package socat; deploy/install-deps.sh)" >&2; exit 2; }
  # The run's namespace has only its own loopback: a host port forwarded into it, one nsenter +
  # socat per connection (unshare -rn made a user namespace too, so nsenter joins both).
  env PHRI_IN_NETNS=1 unshare -rn "$0" "${again[@]}" --viz --viz-port "$viz_port" &
  run=$!
  for _ in $(seq 100); do  # until unshare has made the namespace
    [[ $(readlink "/proc/$run/ns/net" 2>/dev/null) != "$(readlink /proc/self/ns/net)" ]] && break
    sleep 0.02
  done
  join=(-t "$run" -n -U --preserve-credentials)
  # At idle CPU priority, as phri-viz (viz.yaml's cpu_priority): the relay must not delay a replan.
  chrt --idle 0 socat "TCP-LISTEN:$viz_port,bind=127.0.0.1,reuseaddr,fork" \
    "EXEC:nsenter ${join[*]} -- socat STDIO TCP\:127.0.0.1\:$viz_port" 2>/dev/null &
  forwarder=$!
  trap 'kill $forwarder 2>/dev/null || true' EXIT
  echo "viewer: http://127.0.0.1:$viz_port/ (phri-viz in the run's namespace, forwarded)"
  status=0
  wait "$run" || status=$?
  exit $status
fi
ip link set lo up
ip route add 224.0.0.0/4 dev lo
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$work"' EXIT
cfg=$PWD/deploy/config
task_file=$PWD/deploy/tasks/study.yaml   # the posture of the authors' user study
url="udpm://239.255.76.67:7667?ttl=0"
brain_url="udpm://239.255.76.68:7668?ttl=0"   # bridged: the bus of everything but the arm's side
# A duration in the arm clock's seconds for a wall-clock duration (the graph runs --speed × real time).
scaled() { awk "BEGIN{print $1 * $speed}"; }
learning=$method mode=per_push
[[ $method == sequential ]] && learning=adaptive mode=sequential
start=$(sed -n 's/^start: *//p' "$task_file")   # the arm starts where the task does
# The shipped stack and configs, with this run's task, person and learner set on the command
# line. Faster than real time: the arm's clock runs at --speed × the wall clock; the intervals
# that must cover wall-clock work (the planner's heartbeat for the watchdog, a replan's compute
# time for the lookahead) grow with it in simulated time.
sets=(
  --set "phri-arm-sim:initial_q=$start" --set "phri-arm-sim:time_scale=$speed"
  --set "phri-arm-sim:safety.watchdog_timeout=$(scaled 3)"
  --set "phri-human-sim:preset=$preset" --set "phri-human-sim:task=$task_file"
  --set "phri-beta-estimator:known=[$known]" --set "phri-beta-estimator:task=$task_file"
  --set "phri-theta-learner:known=[$known]" --set "phri-theta-learner:method=$learning"
  --set "phri-theta-learner:relevance_mode=$mode" --set "phri-theta-learner:state_file=$work/theta.json"
  --set "phri-planner:task=$task_file" --set "phri-planner:state_file=$work/planner.json"
  --set "phri-planner:replan_lookahead=$(scaled 1)"
)
[[ -n $person_seed ]] && sets+=(--set "phri-human-sim:seed=$person_seed")
echo "task $task ($preset; the robot knows [$known]), $method learning, at most $seconds s, ${speed}× real time, log $log"
echo "watch the bus: tools/phri-spy --pid $$"
lcm-logger -f -q --lcm-url="$url" "$log" &
logger=$!
if [[ $viz == 1 ]]; then
  $bin/services/phri-viz --config "$cfg/viz.yaml" --lcm-url "$url" --set "task=$task_file" --set "port=$viz_port" \
    2>>"$work/viz.log" &
fi
if [[ $bridged == 1 ]]; then
  echo "split over two buses joined by phri-lcm-bridge (${bridge_sets[*]:-no faults})"
  launch=("$bin/tools/launch/phri-launch" --stack "$cfg/stack_bridged.yaml" "${sets[@]}" --run-for "$seconds")
  timeout $((seconds + 15)) "${launch[@]}" --host brain --lcm-url "$brain_url" 2>>"$work/all.log" &
  brain=$!
  timeout $((seconds + 15)) "${launch[@]}" --host robot --lcm-url "$url" --set "phri-lcm-bridge:remote_url=$brain_url" \
    "${bridge_sets[@]}" 2>>"$work/all.log" &
else
  timeout $((seconds + 15)) $bin/tools/launch/phri-launch --stack "$cfg/stack_sim.yaml" --lcm-url "$url" "${sets[@]}" \
    --run-for "$seconds" 2>"$work/all.log" &
fi
launcher=$!
# One line per interaction and θ̂ change, as the services log them.
tail -F -n +1 "$work/all.log" "$work/viz.log" 2>/dev/null | grep --line-buffered -E "phri-viz\] (info page|error)|phri-(beta-estimator|theta-learner)\] info (interaction|initial)|phri-theta-learner\] (warning|info) misspecification|phri-human-sim\] info push|watchdog|rejected" &
# The task ends when the arm is at the goal and still; --seconds bounds the run either way.
arrived=0
$bin/tools/phri/phri wait-arrival --task "$task_file" --lcm-url "$url" --timeout "$seconds" >/dev/null && arrived=1
kill -INT "$launcher" ${brain:-} 2>/dev/null || true
wait "$launcher" || true
[[ -n ${brain:-} ]] && { wait "$brain" || true; }
[[ -n $service_log ]] && cp "$work/all.log" "$service_log"
sleep 0.3
kill -INT "$logger" 2>/dev/null || true
wait "$logger" || true
echo "--- summary ($([[ $arrived == 1 ]] && echo "task finished" || echo "stopped after $seconds s"))"
$bin/tools/phri/phri run-report --log "$log" --task "$task_file" --person "$cfg/human_sim.yaml" --person-set "preset=$preset" --text
plots=${log%.lcmlog}-plots
if $bin/tools/phri/phri plot-run --log "$log" --task "$task_file" --out "$plots" >/dev/null; then
  echo "plots: $plots/theta.png (θ̂ over time), pushes.png (β̂, P(r) and each feature's share ρ per push, the misspecification verdict), path.png (planned and executed path), torque.png (torque monitor)"
else
  echo "plots: not made (phri plot-run failed)"
fi
[[ $arrived == 1 ]]
