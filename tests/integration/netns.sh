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

# two_hosts ROBOT BRAIN SUBNET (needs root): two network namespaces joined by a veth pair, each
# with lo up, an address 10.SUBNET.(pid % 250).{1,2}/24 and multicast routed onto the link (LCM
# with ttl=1 crosses it, nothing else exists). Sets $work like make_workdir; on exit the jobs
# are stopped, the namespaces deleted and $work removed.
two_hosts() {
  local robot=$1 brain=$2 subnet=$3 id=$$
  work=$(mktemp -d)
  trap "kill \$(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; ip netns del '$robot' 2>/dev/null || true; ip netns del '$brain' 2>/dev/null || true; rm -rf '$work'" EXIT
  ip netns add "$robot"
  ip netns add "$brain"
  ip link add "r$subnet-$id" type veth peer name "b$subnet-$id"
  ip link set "r$subnet-$id" netns "$robot"
  ip link set "b$subnet-$id" netns "$brain"
  local ns name dev host
  for ns in "$robot:r$subnet-$id:1" "$brain:b$subnet-$id:2"; do
    IFS=: read -r name dev host <<<"$ns"
    ip -n "$name" link set lo up
    ip -n "$name" link set "$dev" up
    ip -n "$name" addr add "10.$subnet.$((id % 250)).$host/24" dev "$dev"
    ip -n "$name" route add 224.0.0.0/4 dev "$dev"
  done
}
