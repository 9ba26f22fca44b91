#!/usr/bin/env bash
# Installs the built phri into a temporary prefix, builds the consumer project against it and
# runs it. Usage: run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# phri's libhsl.so (its MA27 for Ipopt) stays out of the system library directory.
if compgen -G "$work/prefix/lib*/libhsl.so*" >/dev/null; then echo "FAIL: libhsl.so installed into the library directory"; exit 1; fi
compgen -G "$work/prefix/lib*/phri/libhsl.so" >/dev/null || { echo "FAIL: no lib/phri/libhsl.so"; exit 1; }
# Installed programs find it by RPATH.
"$work/prefix/bin/phri" --help >/dev/null || { echo "FAIL: the installed phri does not start"; exit 1; }
cmake -S "$source/tests/package_consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
output=$("$work/build/consumer")
echo "$output"
[[ "$output" =~ ^dof\ 7\ z\ 0\.92 ]]
# A user's program gets neither phri's allocator nor its replacement of Ipopt's timing.
if ldd "$work/build/consumer" | grep -q tcmalloc; then echo "FAIL: the consumer links tcmalloc"; exit 1; fi
sleeping=$(sed -n 's/^ipopt_cpu_time_while_sleeping //p' <<<"$output")
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < 0.1 else 1)" "$sleeping" ||
  { echo "FAIL: Ipopt::CpuTime moved $sleeping s while sleeping: phri's timing override reached a user's program"; exit 1; }
