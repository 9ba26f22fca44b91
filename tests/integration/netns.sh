# Sourced by the multi-process tests. enter_private_netns "$0" "$@" re-executes the calling
# script inside a network namespace of its own (unshare -rn: only loopback, no route out),
# brings lo up and routes multicast onto it, so LCM test traffic never leaves the machine.
enter_private_netns() {
  if [[ "${PHRI_IN_NETNS:-}" != 1 ]]; then
    # Without user namespaces there is no safe network to test on: skip (ctest code 77),
    # never fall back to the real interfaces.
    unshare -rn true 2>/dev/null || { echo "unshare -rn unavailable: skipped"; exit 77; }
    exec env PHRI_IN_NETNS=1 unshare -rn "$@"
  fi
  ip link set lo up
  ip route add 224.0.0.0/4 dev lo
}

# make_workdir sets $work to a new temporary directory; when the script exits, its background
# jobs are stopped and the directory removed.
make_workdir() {
  work=$(mktemp -d)
  trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$work"' EXIT
}
