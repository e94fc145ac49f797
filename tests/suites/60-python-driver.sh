#!/usr/bin/env bash
# 60-python-driver: the node pair driven from Python the way a lab drives it (pytest, tests/driver):
# a small driver module (seat_driver) with a Cyclone DDS backend (run here) and an rclpy backend
# (a lab's ROS 2 machine, see docs/LAB.md), and suites that start the real release
# binaries: discovery, echo + crash report vs the CLI, Python controller swap, rig (plant) swap
# by CSV replay on remapped topics, namespaces/domains without cross-talk, parameter services.
# The harness runs it inside a private network namespace; it refuses to start DDS anywhere else.
set -u
. "$(dirname "$0")/lib.bash"
unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_LOCALHOST_ONLY ROS_STATIC_PEERS ROS_DOMAIN_ID
require_loopback_only
# The binaries under test (no-op when setup.sh already built them).
require_build "the nodes" -p seat_plant_node -p mr_controller_node -p seat_testbed
run_pytest -q -rxs --durations=0 tests/driver
