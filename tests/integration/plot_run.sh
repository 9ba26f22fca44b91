#!/bin/bash
# phri plot-run on a recorded run: deploy/run-system.sh (task 1, at 4× real time, in its own
# network namespace) records a run and its summary names the plots; each PNG must exist with
# sane dimensions and size, and the series must hold the run's pushes, estimates (with every
# candidate's ρ), misspecification verdicts and θ̂. Bad
# input is a one-line error with exit code 2. Usage: plot_run.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
unshare -rn true 2>/dev/null || { echo "unshare -rn unavailable: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
PHRI_BUILD=$build timeout 90 "$source/deploy/run-system.sh" --task 1 --seconds 40 --speed 4 --log "$work/run.lcmlog" \
  >"$work/out.txt" 2>&1 || { cat "$work/out.txt"; fail "the recorded run did not finish"; }
grep -F "plots: $work/run-plots/theta.png" "$work/out.txt" || { cat "$work/out.txt"; fail "the summary names no plots"; }
python3 - "$work/run-plots" <<'PY' || fail "the plots or their series are not sane"
import json, os, struct, sys
out = sys.argv[1]
problems = []
for name in ("theta.png", "pushes.png", "path.png", "torque.png"):
    path = os.path.join(out, name)
    size = os.path.getsize(path) if os.path.exists(path) else 0
    head = open(path, "rb").read(24) if size else b""
    w, h = struct.unpack(">II", head[16:24]) if head[:8] == b"\x89PNG\r\n\x1a\n" else (0, 0)
    print(f"{name}: {size} bytes, {w}×{h}")
    if not (20_000 < size < 3_000_000 and 600 <= w <= 2000 and 400 <= h <= 2000):
        problems.append(f"{name}: {size} bytes, {w}×{h}")
run = json.load(open(os.path.join(out, "run.json")))
print(f"series: {len(run['pushes'])} pushes, {len(run['estimates'])} estimates, {len(run['theta'])} θ̂, "
      f"{len(run['plans'])} plans, {len(run['torque']['t'])} torque samples")
if not run["pushes"] or not run["estimates"] or len(run["theta"]) < 2 or len(run["plans"]) < 2:
    problems.append("a task-1 run has pushes, estimates, θ̂ changes and replans")
# Task 1's robot knows table: every estimate has ρ of table and of the four candidates, each in
# [0, 1] or null (a solve that said nothing); a misspecification verdict follows each counted push.
for e in run["estimates"]:
    rhos = [e["features"]["table"]["rho"]] + [c["rho"] for c in e["candidates"].values()]
    if sorted(e["candidates"]) != ["cup", "human", "laptop", "origin"] or any(r is not None and not 0 <= r <= 1 for r in rhos):
        problems.append(f"estimate {e['interaction_seq']}: candidates {e['candidates']}, table {e['features']['table']}")
if not 1 <= len(run["misspecification"]) <= len(run["estimates"]) or any("suggestion" not in v for v in run["misspecification"]):
    problems.append(f"{len(run['misspecification'])} verdicts for {len(run['estimates'])} estimates")
if run["undecodable_messages"]:
    problems.append(f"{run['undecodable_messages']} undecodable messages")
if problems:
    print("\n".join(problems)); sys.exit(1)
PY
# Bad input: one line naming it, exit code 2.
status=0
err=$("$build/tools/phri/phri" plot-run --log "$work/missing.lcmlog" --task "$source/deploy/tasks/study.yaml" \
  --out "$work/bad" 2>&1 >/dev/null) || status=$?
[[ $status == 2 && $(wc -l <<<"$err") == 1 && $err == *missing.lcmlog* ]] || fail "missing log: exit $status, '$err'"
echo "plot-run: ok"
