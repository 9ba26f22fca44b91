#!/bin/bash
# phri-viz's page in a real browser: deploy/run-system.sh records a task-1 run (its own
# namespace, 4× real time); then, in a private namespace of this test's own (port 7801, ttl=0),
# phri-viz serves the page, Debian's chromium (headless, driven by viz_page.mjs through
# puppeteer-core) opens it, and lcm-logplayer plays the run twice: the second play starts at
# older utimes, so the page must reset and show the run once. The page must show the last
# ARM_STATUS with link 7 where phri fk puts it (1 mm), the last THETA in its θ̂ panel, the
# last MISSPECIFICATION verdict in its panel, one arrow per push, and a canvas that is not blank; malformed messages sent during the second
# play are each dropped with one warning line and change nothing. Screenshot: BUILD/tests/viz_page/page.png.
# Usage: viz_page.sh BUILD SOURCE
set -euo pipefail
build=$1 source=$2
source "$source/tests/integration/netns.sh"
fail() { echo "FAIL: $*"; exit 1; }
if [[ "${PHRI_IN_NETNS:-}" != 1 ]]; then
  unshare -rn true 2>/dev/null || { echo "unshare -rn unavailable: skipped"; exit 77; }
  # Recorded outside this test's namespace: run-system.sh makes one of its own.
  recorded=$(mktemp -d)
  trap 'rm -rf "$recorded"' EXIT
  PHRI_BUILD=$build timeout 90 "$source/deploy/run-system.sh" --task 1 --seconds 40 --speed 4 \
    --log "$recorded/run.lcmlog" >"$recorded/out.txt" 2>&1 || { cat "$recorded/out.txt"; fail "the recorded run did not finish"; }
  status=0
  env PHRI_IN_NETNS=1 VIZ_LOG="$recorded/run.lcmlog" unshare -rn "$0" "$@" || status=$?
  exit $status
fi
enter_private_netns "$0" "$@"
make_workdir
url="udpm://239.255.76.67:7801?ttl=0"
port=8780
out=$build/tests/viz_page
mkdir -p "$out"
"$build/tests/viz_log_facts" "$VIZ_LOG" 7 >"$work/facts.json" || fail "cannot read the recorded log"
q=$(python3 -c 'import json,sys; print(",".join(repr(v) for v in json.load(open(sys.argv[1]))["last_arm"]["q"]))' "$work/facts.json")
"$build/tools/phri/phri" fk --robot "$source/deploy/robots/j2s7s300.urdf" --q "$q" --link j2s7s300_link_7 >"$work/fk.json"
"$build/services/phri-viz" --config "$source/deploy/config/viz.yaml" --lcm-url "$url" --set "port=$port" \
  2>"$work/viz.log" &
for _ in $(seq 50); do grep -q "page at" "$work/viz.log" && break; sleep 0.1; done
grep -q "page at http://127.0.0.1:$port/" "$work/viz.log" || { cat "$work/viz.log"; fail "phri-viz did not start"; }
node "$source/tests/integration/viz_page.mjs" --modules "$build/viz/web/node_modules" --url "http://127.0.0.1:$port/" \
  --log "$VIZ_LOG" --lcm-url "$url" --facts "$work/facts.json" --fk "$work/fk.json" --screenshot "$out/page.png" \
  --bad-publisher "$build/tests/viz_bad_publisher" \
  || { echo "--- phri-viz"; cat "$work/viz.log"; fail "the page"; }
# Each malformed message dropped with one line naming its channel and why; nothing else warned
# about but the replay's restart (older utimes dropped until the clock gate follows them).
while IFS='|' read -r channel why; do
  grep -q "warning dropped ([0-9]* so far on $channel): .*$why" "$work/viz.log" ||
    { cat "$work/viz.log"; fail "no drop of '$why' logged on $channel"; }
done <<'EXPECTED'
ARM_STATUS|q is not finite
ARM_STATUS|unknown mode 9
ARM_STATUS|utime
TRAJECTORY|non-finite waypoint value
TRAJECTORY|times must strictly increase
INTERACTION|u_h is not finite
INTERACTION|unknown phase 7
BETA_ESTIMATE|non-finite or negative value
THETA|θ̂ is not finite
THETA|p_sequential of 'table' is not strictly inside
MISSPECIFICATION|evidence of 'table' is nan
MISSPECIFICATION|'table' is named twice
HEARTBEAT|name has 0 characters
HEARTBEAT|unknown state 9
EXPECTED
! grep -E "\] (warning|error) " "$work/viz.log" | grep -v "warning dropped (" || fail "phri-viz warned about more than the malformed messages (above)"
echo "viz page: ok ($out/page.png)"
