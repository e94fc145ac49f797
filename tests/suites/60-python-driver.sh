#!/usr/bin/env bash
# 60-python-driver: the node pair driven from Python the way a lab drives it (pytest, tests/driver):
# a small driver module (seat_driver) with a Cyclone DDS backend (run here) and an rclpy backend
# (a lab's ROS 2 machine, see docs/LAB.md), and suites that start the real release
# binaries: discovery, echo + crash report vs the CLI, Python controller swap, rig (plant) swap
# by CSV replay on remapped topics, namespaces/domains without cross-talk, parameter services,
# type hashes in every endpoint's USER_DATA (read by Cyclone DDS and Fast DDS).
# The harness runs it inside a private network namespace; it refuses to start DDS anywhere else.
set -u
. "$(dirname "$0")/lib.bash"
unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_LOCALHOST_ONLY ROS_STATIC_PEERS ROS_DOMAIN_ID
require_loopback_only
# The binaries under test (no-op when setup.sh already built them).
require_build "the nodes" -p seat_plant_node -p mr_controller_node -p seat_testbed
# test_type_hash.py: the hashes seat_msgs computes (seat_msgs_describe), and the Fast DDS 2.9
# listener that reads every endpoint's USER_DATA (its build failure is reported by its test).
require_build "seat_msgs_describe" -p seat_msgs --bins
bash tests/msgs/fastdds/build.sh tests/driver/fastdds/typehash_listener.cpp typehash_listener \
  || echo "60-python-driver: Fast DDS listener build FAILED (see above)"
run_pytest -q -rxs --durations=0 tests/driver
