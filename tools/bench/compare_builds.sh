#!/usr/bin/env bash
# Runs two builds' planner benchmarks in turn, ROUNDS times each, and prints every run's cold
# and warm median CPU time and the ratio of the medians (B/A). On a shared machine whose speed
# drifts from minute to minute, alternating is what makes two commits comparable.
#
#   tools/bench/compare_builds.sh BENCH_A BENCH_B ROUNDS [phri_bench_planner options]
#   e.g. tools/bench/compare_builds.sh /tmp/old/tools/bench/phri_bench_planner \
#          build/tools/bench/phri_bench_planner 4 --seed 1 --problems 30 --mode sqp
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: compare_builds.sh BENCH_A BENCH_B ROUNDS [phri_bench_planner options]" >&2
  exit 2
fi
a=$1 b=$2 rounds=$3
shift 3
for bench in "$a" "$b"; do
  [ -x "$bench" ] || { echo "compare_builds.sh: $bench is not an executable" >&2; exit 2; }
done
for ((round = 1; round <= rounds; ++round)); do
  for which in A B; do
    bench=$a
    [ "$which" = B ] && bench=$b
    # Summary rows: | variant | cold plan | success | median | p95 | p99 | median CPU | p95 CPU |
    # mean Ipopt iterations | mean QPs |
    "$bench" "$@" | awk -F'|' -v tag="$which" '/plan \|/ && NR > 1 && !seen[$3]++ {
      split($3, kind, " "); printf "%s %s %s %s %s\n", tag, kind[1], $8, $10, $11 }'
  done
done | /usr/bin/python3 -c '
import collections, statistics, sys
runs, work = collections.defaultdict(list), {}
for line in sys.stdin:
    tag, kind, cpu, iterations, qps = line.split()
    runs[tag, kind].append(float(cpu))
    work[tag, kind] = f"{iterations} Ipopt iterations, {qps} QPs"
for kind in ("cold", "warm"):
    a, b = runs["A", kind], runs["B", kind]
    ratio = statistics.median(b) / statistics.median(a)
    print(kind + ": A", a, "(" + work["A", kind] + ") | B", b, "(" + work["B", kind] + ")",
          "| median B/A %.3f" % ratio)
'
