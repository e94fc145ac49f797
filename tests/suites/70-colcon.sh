#!/usr/bin/env bash
# 70-colcon: the ROS 2 package seat_testbed (crates/seat_testbed, build type ament_cargo) with colcon
# from PyPI (tests/requirements.d/colcon.txt: colcon-common-extensions, colcon-cargo,
# colcon-ros-cargo, cargo-ament-build), as a ROS 2 machine builds it (pytest, tests/colcon):
#   a) it is the workspace member whose [[bin]]s are the node shells (and the CLI);
#   b) `colcon list` on the repository: exactly seat_msgs (ros.ament_cmake) and seat_testbed;
#   c) `colcon build` (seat_msgs skipped: ROS 2's rosidl generators are not on this machine)
#      into a new install tree, the build base kept in target/colcon/ (incremental after the
#      first run; a first build compiles the nodes' dependency tree once more);
#   d) the install: share/ament_index/resource_index/packages/seat_testbed, lib/seat_testbed/
#      {seat_plant_node,mr_controller_node,seat_foxglove_bridge} (--help exits 0),
#      share/seat_testbed/{package.xml, launch/seat_testbed.launch.py, params/*.yaml};
#   e) `ros2 run` / `ros2 launch` lookups (ros2cli's rules over Debian's ament_index_python)
#      after sourcing install/setup.sh find those executables and the launch file;
#   f) the installed launch file (against tests/pair/launch_stub) starts the installed pair with
#      the installed params: the semi-active crash in lockstep equals the offline engine to 1e-9.
# The harness runs it inside a private network namespace (loopback + multicast route only); (f)
# speaks DDS, so the suite refuses to run anywhere else.
set -u
. "$(dirname "$0")/lib.bash"
unset ROS_AUTOMATIC_DISCOVERY_RANGE ROS_LOCALHOST_ONLY ROS_STATIC_PEERS ROS_DOMAIN_ID
require_loopback_only
# seat-testbed (the offline engine (f) compares with; no-op when setup.sh already built it).
require_build "seat-testbed" -p seat_testbed
run_pytest -v -rfEsxX --durations=5 tests/colcon
