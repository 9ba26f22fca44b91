#!/usr/bin/python3
"""Runs two builds of one Google Benchmark executable in turn, ROUNDS times each, and prints
per benchmark the median real time of each build over its rounds and the ratio B/A.

On a shared machine whose speed drifts from minute to minute, alternating A and B is what
makes two commits comparable (compare_builds.sh does the same for phri_bench_planner).

  tools/bench/compare_gbench_builds.py BENCH_A BENCH_B ROUNDS [benchmark options]
  e.g. tools/bench/compare_gbench_builds.py /tmp/old/tools/bench/phri_bench_inference \\
         build/tools/bench/phri_bench_inference 5 --benchmark_min_time=0.2
"""
import collections
import json
import os
import statistics
import subprocess
import sys


def run(bench, options):
    out = subprocess.run([bench, "--benchmark_format=json", *options], check=True,
                         capture_output=True, text=True).stdout
    report = json.loads(out)
    return {b["name"]: (b["real_time"], b["time_unit"]) for b in report["benchmarks"]
            if b.get("run_type", "iteration") == "iteration"}


def main(argv):
    if len(argv) < 4:
        sys.exit("usage: compare_gbench_builds.py BENCH_A BENCH_B ROUNDS [benchmark options]")
    a, b, rounds, options = argv[1], argv[2], int(argv[3]), argv[4:]
    for bench in (a, b):
        if not os.access(bench, os.X_OK):
            sys.exit(f"compare_gbench_builds.py: {bench} is not an executable")
    times = collections.defaultdict(list)
    units = {}
    for _ in range(rounds):
        for tag, bench in (("A", a), ("B", b)):
            for name, (value, unit) in run(bench, options).items():
                times[tag, name].append(value)
                units[name] = unit
    print("| benchmark | A median | B median | B/A |")
    print("|---|---|---|---|")
    for name in units:
        if not times["A", name] or not times["B", name]:
            continue
        ma, mb = statistics.median(times["A", name]), statistics.median(times["B", name])
        print(f"| {name} | {ma:.4g} {units[name]} | {mb:.4g} {units[name]} | {mb / ma:.3f} |")


if __name__ == "__main__":
    main(sys.argv)
