#!/usr/bin/env python3
"""The report of one soak (soak.sh): tasks.csv, resources.csv and kills.csv of OUT, as markdown
on stdout. Exit 1 when the soak failed: a task not started or not finished, the arm outside
its limits, a task with pushes whose θ̂ ended where it started (0: the learner's initial
value; a lost θ̂), or a process that grew its open descriptors or its memory while it ran.
   soak_report.py OUT"""
import csv
import statistics
import sys
from collections import defaultdict

# A process leaks when, over the second half of a life of at least this many samples (5 s
# apart), its RSS grows faster than this, or its descriptor count rises and stays up.
MIN_SAMPLES = 12
MAX_RSS_GROWTH_KB_PER_MIN = 512.0


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def slope(xs, ys):
    """Least-squares slope of ys over xs."""
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    var = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / var if var > 0 else 0.0


def main(out):
    tasks = read(f"{out}/tasks.csv")
    samples = read(f"{out}/resources.csv")
    with open(f"{out}/kills.csv") as f:
        kills = [line.strip().split(",") for line in f if line.strip()]
    with open(f"{out}/services.log", errors="replace") as f:
        log = f.read()
    problems = []
    for t in tasks:
        if t["started"] != "1" or t["finished"] != "1":
            problems.append(f"task {t['task']} ({t['goal']}): {'not started' if t['started'] != '1' else 'not finished'}")
        if t["within_limits"] != "1":
            problems.append(f"task {t['task']}: the arm left its limits")
        if int(t["pushes"]) > 0 and (t["theta_table"] == "nan" or float(t["theta_table"]) == 0.0):
            problems.append(f"task {t['task']}: {t['pushes']} pushes, θ̂ ended at its initial value")

    lives = defaultdict(list)  # (service, pid) -> [(t, rss, fds)]
    for s in samples:
        lives[(s["service"], s["pid"])].append((float(s["time"]), int(s["rss_kb"]), int(s["fds"])))
    per_service = defaultdict(lambda: {"lives": 0, "max_rss": 0, "max_fds": 0, "longest": 0, "growth": None, "fd_rise": None})
    for (service, _), life in lives.items():
        row = per_service[service]
        row["lives"] += 1
        row["max_rss"] = max(row["max_rss"], max(r for _, r, _ in life))
        row["max_fds"] = max(row["max_fds"], max(f for _, _, f in life))
        if len(life) <= row["longest"]:
            continue
        row["longest"] = len(life)
        if len(life) < MIN_SAMPLES:
            continue
        half = life[len(life) // 2:]
        row["growth"] = 60.0 * slope([t for t, _, _ in half], [r for _, r, _ in half])
        # The least of the last three samples: a file being written at the moment of one sample
        # (the simulator's state file, 20 times a second at 2×) is not a leak; a leaked one stays.
        row["fd_rise"] = min(f for _, _, f in half[-3:]) - half[0][2]
    for service, row in sorted(per_service.items()):
        if row["growth"] is not None and row["growth"] > MAX_RSS_GROWTH_KB_PER_MIN:
            problems.append(f"{service}: RSS grew {row['growth']:.0f} kB/min over its longest life")
        if row["fd_rise"]:
            problems.append(f"{service}: {row['fd_rise']} more open descriptors at the end of its longest life")

    # A killed simulator must come back with the arm where it was (its state file), not at its
    # initial pose, and its clock must not go back behind what the others heard.
    arm_restarts = log.count("[phri-launch] info phri-arm-sim killed by signal 9")
    resumed = log.count("[phri-arm-sim] info the arm resumes where it was")
    old_statuses = log.count("is not after the last one")
    if resumed < arm_restarts:
        problems.append(f"phri-arm-sim restarted {arm_restarts} times, resumed where the arm was {resumed} times")

    finished = sum(t["finished"] == "1" for t in tasks)
    within = sum(t["within_limits"] == "1" for t in tasks)
    pushed = [t for t in tasks if int(t["pushes"]) > 0]
    walls = [float(t["wall_s"]) for t in tasks]
    killed = defaultdict(int)
    for _, service, _ in kills:
        killed[service] += 1
    print(f"# Soak: {len(tasks)} tasks, {len(kills)} kill -9\n")
    print(f"- finished: {finished}/{len(tasks)}; arm within its limits: {within}/{len(tasks)}")
    print(f"- tasks with pushes: {len(pushed)}; θ̂_table at their end: median "
          f"{statistics.median(float(t['theta_table']) for t in pushed) if pushed else float('nan'):.3f}, "
          f"moved from 0 in {sum(t['theta_table'] not in ('nan', '0', '0.0') and float(t['theta_table']) != 0.0 for t in pushed)}")
    print(f"- wall time per task: median {statistics.median(walls):.1f} s, max {max(walls):.1f} s")
    print(f"- kills: {', '.join(f'{s} {n}' for s, n in sorted(killed.items())) or 'none'}")
    print(f"- phri-arm-sim restarts: {arm_restarts}, resumed where the arm was: {resumed}; "
          f"statuses dropped as older than one already heard: {old_statuses}\n")
    print("| service | processes | max RSS (MB) | max fds | longest life (samples) | RSS growth there (kB/min) | fd rise |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for service, row in sorted(per_service.items()):
        growth = "–" if row["growth"] is None else f"{row['growth']:.0f}"
        rise = "–" if row["fd_rise"] is None else str(row["fd_rise"])
        print(f"| {service} | {row['lives']} | {row['max_rss'] / 1024:.1f} | {row['max_fds']} | {row['longest']} | {growth} | {rise} |")
    print()
    if problems:
        print("FAILED:\n" + "\n".join(f"- {p}" for p in problems))
        return 1
    print("soak: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
