#!/usr/bin/env bash
# The README's main job: builds phri (installing its Debian packages first), then runs the
# paper's correction task in simulation with every service as its own process, in a private
# network namespace (deploy/run-system.sh). Options go to run-system.sh:
#   bash deploy/demo.sh [--task 1|2|3|4] [--method adaptive|fixed|sequential] [--seconds 60] [--speed 1] [--log FILE]
#                       [--viz [--viz-port 8080]]   (the 3-D page at the URL it prints; docs/viz.md)
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh >/dev/null
cmake -S . -B build -G Ninja >/dev/null
cmake --build build -j2 >/dev/null
exec deploy/run-system.sh "$@"
