#!/usr/bin/env bash
# 50-node-pair: seat_plant_node + mr_controller_node over real DDS (pytest, tests/pair):
#   a) lockstep == offline engine (seat-testbed shock) to 1e-9 for the three suspensions;
#   b) two lockstep runs write identical CSVs;  c) a 1 kHz real-time run and its counters;
#   d) the controller SIGKILLed mid-crash -> fail-safe within command_timeout;
#   e) namespaces / remaps;  f) params files;  g) SIGTERM/SIGINT -> exit 0, interrupted run;
#   h) localhost-only: 0 packets on a veth (created and removed here), control run > 0;
#   launch-scripts/: the ROS 2 launch file compiles and its YAML files are accepted by the
#   nodes; run-pair.sh prints the injury table and writes recordings and Fig. 4.
# The harness runs it inside a private network namespace (loopback + multicast route only);
# the conftest refuses to start DDS anywhere else.
set -u
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
export ROS_DISTRO=${ROS_DISTRO:-jazzy}
unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_LOCALHOST_ONLY ROS_STATIC_PEERS ROS_DOMAIN_ID

if ip -o link show | grep -v ': lo:' | grep -q .; then
  echo "50-node-pair: refusing: not in a loopback-only network namespace (run under tools/isolated)" >&2
  echo "50-node-pair: 0 passed, 1 failed"
  exit 1
fi
# The binaries under test (no-op when setup.sh already built them).
if ! cargo build --release --offline -q -p seat_plant_node -p mr_controller_node -p seat_testbed; then
  echo "50-node-pair: 0 passed, 1 failed (cargo build)"
  exit 1
fi
.venv/bin/python -m pytest -p no:cacheprovider -v -rfEsxX --durations=15 tests/pair
