#!/usr/bin/env bash
# 55-two-hosts: the node pair on two machines (pytest, tests/two_hosts): the plant on host A, the
# controller on host B, two child network namespaces joined by a veth pair (tests/testlib/
# twohost.py: no loopback between them, SPDP multicast across the link; 1% random loss by
# nftables, no netem here):
#   a) lockstep across the link == offline engine (seat-testbed shock) to 1e-9, clean and at 1% loss;
#   b) real time at 1 kHz (3 s) across the link, clean and at 1% loss: round trip, late and
#      missing shares, bounded;
#   c) the link cut for 200 ms (packets dropped both ways; A's carrier lost): the fail-safe
#      within command_timeout, the loop closed again when the link returns;
#   d) localhost-only (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, ROS_LOCALHOST_ONLY=1): the plant
#      on A never finds the controller on B (0 packets on the link, the run fails as documented);
#      a control run without it pairs.
# The harness runs it inside a private network namespace (loopback + multicast route only); the
# hosts' namespaces and their link are made inside it, per test, and checked gone afterwards,
# so nothing leaves the machine. About 45 s.
set -u
. "$(dirname "$0")/lib.bash"
unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_LOCALHOST_ONLY ROS_STATIC_PEERS ROS_DOMAIN_ID
require_loopback_only
for tool in unshare nsenter nft; do
  if ! command -v "$tool" >/dev/null; then
    echo "$suite: $tool missing (tests/apt.d: util-linux, nftables)" >&2
    summary 0 1
    exit 1
  fi
done
# The binaries under test (no-op when setup.sh already built them).
require_build "the nodes" -p seat_plant_node -p mr_controller_node -p seat_testbed
run_pytest -v -rfEsxX --durations=10 tests/two_hosts
