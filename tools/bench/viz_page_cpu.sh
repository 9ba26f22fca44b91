#!/bin/bash
# What a connected page costs the machine it is drawn on: in a private network namespace
# (loopback only, ttl=0), phri-viz serves each given page build (web_root) in turn while
# lcm-logplayer plays a recorded run in real time and viz_page_client.mjs (Debian's chromium,
# headless) holds the page open. Prints chromium's CPU seconds and the page's frames per play,
# the page builds alternating for ROUNDS rounds (docs/benchmarks.md, "Service graph with phri-viz").
# SECONDS: how long the page stays open each time, from 4 s before the play (at least the log's
# length + 4 s; a main-job run is about 22 s).
#   tools/bench/viz_page_cpu.sh BUILD LOG SECONDS ROUNDS WEB_ROOT...
set -euo pipefail
if (($# < 5)); then
  echo "usage: $0 BUILD LOG SECONDS ROUNDS WEB_ROOT..." >&2
  exit 2
fi
source "$(dirname "$0")/../../tests/integration/netns.sh"
enter_private_netns "$0" "$@"
build=$(realpath "$1") log=$(realpath "$2") seconds=$3 rounds=$4
shift 4
source_dir=$(realpath "$(dirname "$0")/../..")
make_workdir
url="udpm://239.255.76.67:7802?ttl=0"
port=8790
for round in $(seq "$rounds"); do
  for root in "$@"; do
    "$build/services/phri-viz" --config "$source_dir/deploy/config/viz.yaml" --lcm-url "$url" --set "port=$port" \
      --set "web_root=$(realpath "$root")" 2>"$work/viz.log" &
    viz=$!
    for _ in $(seq 50); do grep -q "page at" "$work/viz.log" && break; sleep 0.1; done
    node "$source_dir/tools/bench/viz_page_client.mjs" --modules "$build/viz/web/node_modules" \
      --url "http://127.0.0.1:$port/" --seconds "$seconds" >"$work/client.txt" 2>&1 &
    client=$!
    sleep 4  # the page connected and drawn once before the run starts
    lcm-logplayer --speed=1 "--lcm-url=$url" "$log"
    wait "$client" || true
    kill "$viz"; wait "$viz" 2>/dev/null || true
    cpu=$(grep -o "chromium used [0-9.]* CPU s" "$work/client.txt" | grep -o "[0-9.]*" | head -1)
    frames=$(grep -o "[0-9]* frames" "$work/client.txt" | tail -1)
    echo "round $round  $root  chromium ${cpu:-?} CPU s in ${seconds} s, ${frames:-? frames}"
  done
done
