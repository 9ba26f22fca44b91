#!/bin/bash
# A test that cannot run here must be reported by ctest as skipped, never as passed:
#  - every integration test carries SKIP_RETURN_CODE 77 and every GoogleTest test the
#    "[  SKIPPED ]" rule (GTEST_SKIP), as ctest itself lists them;
#  - no test script skips with any exit code other than 77;
#  - multi_host.sh, run by an unprivileged user (it needs root for ip netns), exits 77.
# Usage: skips.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
fail() { echo "FAIL: $*"; exit 1; }
ctest --test-dir "$build" --show-only=json-v1 | python3 -c '
import json, sys
tests = json.load(sys.stdin)["tests"]
problems = []
for t in tests:
    props = {p["name"]: p["value"] for p in t.get("properties", [])}
    name = t["name"]
    if name.startswith("integration.") and str(props.get("SKIP_RETURN_CODE")) != "77":
        problems.append(name + ": no SKIP_RETURN_CODE 77")
    command = " ".join(t.get("command", []))
    if "/tests/test_" in command and "SKIPPED" not in str(props.get("SKIP_REGULAR_EXPRESSION", "")):
        problems.append(name + ": GTEST_SKIP would count as a pass")
print(f"{len(tests)} tests listed")
if problems:
    print("\n".join(problems)); sys.exit(1)
' || fail "a test whose skip ctest would count as a pass"
# A skip written as another exit code (exit 0 is a pass, exit 1 a failure).
bad=$(grep -nE -i "skip" "$source"/tests/integration/*.sh "$source"/tests/*/run.sh | grep -vE "^[^:]+:[0-9]+: *#" | grep -E "exit [0-9]+" | grep -vE "exit 77" || true)
[[ -z "$bad" ]] || fail "a script skips with an exit code other than 77: $bad"
# multi_host.sh as nobody: a skip, not a pass.
if [[ $(id -u) == 0 ]]; then
  status=0
  setpriv --reuid=65534 --regid=65534 --clear-groups "$source/tests/integration/multi_host.sh" "$build" "$source" >/dev/null 2>&1 ||
    status=$?
  [[ $status == 77 ]] || fail "multi_host.sh without root exited $status, not 77 (a skip)"
  echo "multi_host.sh without root: exit 77 (skip)"
fi
echo "skips: ok"
