#!/usr/bin/env bash
# Installs the build into a prefix under the build tree (cmake --install), then imports the
# `phri` Python module from that install tree: one push's β̂ must equal `phri infer`'s to
# 1e-12 and FK `phri fk`'s; the example of docs/python.md must run.
# Usage: run.sh BUILD SOURCE [PYTHON] (PYTHON: the interpreter the module was built for)
set -euo pipefail
build=$1 source=$2 python=${3:-python3}
prefix=$build/python-test-prefix
rm -rf "$prefix"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
fail() { echo "FAIL: $*"; exit 1; }
site=$(find "$prefix" -name 'phri.cpython-*.so' -printf '%h\n' | head -n 1)
[[ -n $site ]] || fail "no phri Python module under $prefix"
compgen -G "$prefix/share/phri/lcmtypes/*.lcm" >/dev/null || fail "no .lcm files under $prefix/share/phri/lcmtypes"
# Everything from the install tree: its data, its phri, its module; run away from the build tree.
export PHRI_DATA_DIR=$prefix/share/phri PYTHONPATH=$site
cd "$prefix"
task=$PHRI_DATA_DIR/tasks/default.yaml robot=$PHRI_DATA_DIR/robots/j2s7s300.urdf
push=0.5,-6,0.3,-4,0.2,0.1,-0.1 push_time=6.0 q=1.8,2.6,0.1,1.7,3.9,3.8,5.4
"$prefix/bin/phri" line --task "$task" --out line.json
"$prefix/bin/phri" infer --task "$task" --trajectory line.json --push-time $push_time --push "$push" --known table,cup \
  --theta 0.2,-0.1 >infer.json
"$prefix/bin/phri" fk --robot "$robot" --q $q >fk.json
"$python" "$source/tests/python/check_module.py" "$prefix" "$task" line.json $push_time $push infer.json "$robot" $q fk.json
# The documented example, exactly as docs/python.md shows it.
"$python" - "$source/docs/python.md" >example.py <<'PY'
import re, sys
blocks = re.findall(r"```python\n(.*?)```", open(sys.argv[1]).read(), re.S)
sys.stdout.write(blocks[0] if blocks else "")
PY
[[ -s example.py ]] || fail "docs/python.md has no python example"
output=$("$python" example.py) || fail "the docs/python.md example failed"
echo "$output"
grep -Eq "^table: β̂ = [0-9]" <<<"$output" || fail "the example printed no β̂ for table"
echo "python module: ok"
