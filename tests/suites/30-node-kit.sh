#!/usr/bin/env bash
# 30-node-kit: the ros_node_kit example (target/release/examples/talker) end to end (pytest,
# tests/node_kit):
#   a) --ros-args remaps, -p and --params-file reach the node (its start JSON line);
#   b) SIGTERM ends it with exit code 0 after the clean drop order;
#   c) bad ROS args / ROS_DOMAIN_ID exit 2 with a message naming them;
#   d) localhost-only proof: with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST a talker and a
#      listener still exchange samples and send 0 packets out of a veth standing in for a LAN,
#      while a control run without the variable does send packets there.
# The harness runs it inside a private network namespace (loopback + multicast route only); it
# refuses to start DDS anywhere else. The veth pair is created there (both ends) and removed.
set -u
. "$(dirname "$0")/lib.bash"
unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_LOCALHOST_ONLY ROS_STATIC_PEERS ROS_DOMAIN_ID
require_loopback_only
# The example under test is built by setup.sh / cargo test (the session names the build if not).
run_pytest -v -rfEsxX tests/node_kit
