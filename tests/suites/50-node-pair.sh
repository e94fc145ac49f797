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
# the suite (and tests/conftest.py) refuses to start DDS anywhere else.
set -u
. "$(dirname "$0")/lib.bash"
unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_LOCALHOST_ONLY ROS_STATIC_PEERS ROS_DOMAIN_ID
require_loopback_only
# The binaries under test (no-op when setup.sh already built them).
require_build "the nodes" -p seat_plant_node -p mr_controller_node -p seat_testbed
run_pytest -v -rfEsxX --durations=15 tests/pair
