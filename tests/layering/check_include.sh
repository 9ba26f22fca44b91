#!/usr/bin/env bash
# Compiles one source with exactly the include path a phri library target gets and checks the
# outcome. Usage: check_include.sh COMPILER FLAGS_FILE SOURCE allowed|refused [HEADER]
# "refused" passes only when the compile fails because HEADER cannot be found (any other
# failure is a failure of the test, not proof of the layering).
set -uo pipefail
compiler=$1 flags=$2 source=$3 expect=$4 header=${5:-}
output=$("$compiler" -std=c++17 -fsyntax-only "@$flags" "$source" 2>&1)
status=$?
if [[ $expect == allowed ]]; then
  [[ $status -eq 0 ]] && exit 0
  echo "FAIL: $source should compile with this target's include path:"; echo "$output"; exit 1
fi
if [[ $status -eq 0 ]]; then echo "FAIL: $source compiled: the wrong-way include of $header is not refused"; exit 1; fi
if grep -q "$header: No such file or directory" <<<"$output"; then
  echo "refused as expected: $(grep -m1 "$header" <<<"$output")"; exit 0
fi
echo "FAIL: $source failed for another reason than $header being out of reach:"; echo "$output"; exit 1
