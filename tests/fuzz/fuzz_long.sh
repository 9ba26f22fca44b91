#!/bin/bash
# The longer fuzzing run of docs/results.md ("Fuzzing"): every harness for SECONDS (default 60)
# with run_fuzzer.sh, JOBS at a time (default 1), then one table row per harness: executions,
# executions per second, inputs the run added to the corpus, peak RSS, result. Exits 1 if any
# harness found something (its input is then in WORK/<name>/).
# Usage: fuzz_long.sh BUILD [SECONDS] [JOBS]   (BUILD: the main build tree; it holds fuzz-tree/)
set -uo pipefail
build=$(cd "$1" && pwd) seconds=${2:-60} jobs=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
harnesses="$build/fuzz-tree/tests/fuzz/harnesses"
work="$build/tests/fuzz/long"
mkdir -p "$work"
names=()
for program in "$harnesses"/fuzz_*; do
  name=$(basename "$program"); name=${name#fuzz_}
  [[ $name == seeds ]] || names+=("$name")
done
[[ ${#names[@]} -gt 0 ]] || { echo "fuzz_long: no harnesses in $harnesses (build with clang available)"; exit 1; }
running=0
for name in "${names[@]}"; do
  "$here/run_fuzzer.sh" "$harnesses/fuzz_$name" "$here" "$work" "$seconds" >"$work/$name.out" 2>&1 &
  running=$((running + 1))
  if [[ $running -ge $jobs ]]; then wait -n; running=$((running - 1)); fi
done
wait
failed=0
echo "| harness | executions in ${seconds} s | per second | inputs added | peak RSS MB | result |"
echo "|---|---|---|---|---|---|"
for name in "${names[@]}"; do
  log="$work/$name/log"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  added=$(sed -n 's/^stat::new_units_added: *//p' "$log")
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log")
  if grep -q "no crash" "$work/$name.out"; then result=ok; else result="FOUND: $(ls "$work/$name" | grep -E '^(crash|timeout|leak|oom)-' | head -1)"; failed=1; fi
  echo "| fuzz_$name | ${runs:-?} | ${rate:-?} | ${added:-?} | ${rss:-?} | $result |"
done
exit $failed
