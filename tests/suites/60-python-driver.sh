#!/usr/bin/env bash
# 60-python-driver: the node pair driven from Python the way a lab drives it (pytest, tests/driver):
# a small driver module (seat_driver) with a Cyclone DDS backend (run here) and an rclpy backend
# (a lab's ROS 2 machine, see tests/driver/LAB.md), and suites that start the real release
# binaries: discovery, echo + crash report vs the CLI, Python controller swap, rig (plant) swap
# by CSV replay on remapped topics, namespaces/domains without cross-talk, parameter services.
# The harness runs it inside a private network namespace; it refuses to start DDS anywhere else.
set -u
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
export ROS_DISTRO=${ROS_DISTRO:-jazzy}
unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_LOCALHOST_ONLY ROS_STATIC_PEERS ROS_DOMAIN_ID

if ip -o link show | grep -v ': lo:' | grep -q .; then
  echo "60-python-driver: refusing: not in a loopback-only network namespace (run under tools/isolated)" >&2
  exit 1
fi
# The binaries under test (no-op when setup.sh already built them).
if ! cargo build --release --offline -q -p seat_plant_node -p mr_controller_node -p seat_testbed; then
  echo "60-python-driver: cargo build of the nodes failed" >&2
  exit 1
fi
exec .venv/bin/python -m pytest -p no:cacheprovider -q -rxs --durations=0 tests/driver
