#!/bin/bash
# Runs one libFuzzer harness: first every regression input of tests/fuzz/regressions/<name>/
# (inputs that once crashed it) once, then SECONDS of fuzzing (seed 1) from its seed corpus:
# repository files of the harness's kind and the generated seeds (fuzz_seeds). Fails on any
# crash, hang (10 s per input), leak, sanitizer report or escaped exception; the input that did
# it is left in WORK/<name>/ (crash-*, timeout-*, leak-*, oom-*) to copy into regressions/.
# Prints the executions in a summary line. Usage: run_fuzzer.sh HARNESS FUZZ_SOURCE_DIR WORK SECONDS
set -euo pipefail
harness=$1 here=$2 work_root=$3 seconds=$4
name=$(basename "$harness"); name=${name#fuzz_}
repo=$(cd "$here/../.." && pwd)
work="$work_root/$name"
rm -rf "$work"
mkdir -p "$work/corpus" "$work/seeds"

# Seeds: the repository's own files of this harness's kind.
case $name in
  task_files) seeds=("$repo"/deploy/tasks/*.yaml "$repo"/deploy/scenes/*.yaml) ;;
  config_files) seeds=("$repo"/deploy/config/*.yaml "$repo"/deploy/tasks/*.yaml) ;;
  urdf) seeds=("$repo"/deploy/robots/*.urdf "$repo"/tests/fixtures/*.urdf) ;;
  *) seeds=() ;;
esac
for f in "${seeds[@]}"; do cp "$f" "$work/seeds/"; done
"$(dirname "$harness")/fuzz_seeds" "$work/generated"
[[ -d "$work/generated/$name" ]] && cp "$work/generated/$name"/* "$work/seeds/"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$here/lsan.supp:print_suppressions=0

regressions="$here/regressions/$name"
corpora=("$work/corpus" "$work/seeds")  # new inputs go to the first, never into the repository
if compgen -G "$regressions/*" >/dev/null; then
  echo "== $name: $(ls "$regressions" | wc -l) regression inputs"
  status=0
  "$harness" -timeout=10 -rss_limit_mb=2048 "$regressions"/* >"$work/regressions.log" 2>&1 || status=$?
  if [[ $status != 0 ]]; then
    tail -n 60 "$work/regressions.log"
    echo "FAIL: $name: a regression input fails again (exit $status)"
    exit 1
  fi
  corpora+=("$regressions")
fi

echo "== $name: $seconds s of fuzzing"
status=0
"$harness" -seed=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/" -close_fd_mask=1 "${corpora[@]}" >"$work/log" 2>&1 || status=$?
grep -E "^(==|SUMMARY|stat::number_of_executed_units|stat::peak_rss_mb|INFO: seed corpus)" "$work/log" | tail -n 20
if [[ $status != 0 ]]; then
  tail -n 60 "$work/log"
  echo "FAIL: $name: exit $status; the input is in $work/ (copy it into tests/fuzz/regressions/$name/)"
  ls "$work" | grep -E "^(crash|timeout|leak|oom|slow-unit)-" || true
  exit 1
fi
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log")
echo "fuzz_$name: $runs executions in $seconds s, corpus $(ls "$work/corpus" | wc -l) new inputs, no crash"
