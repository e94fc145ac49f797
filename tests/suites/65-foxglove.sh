#!/usr/bin/env bash
# 65-foxglove: every recording the pair and the CLI write, opened with Foxglove's own TypeScript
# readers (tests/foxglove/read_mcap.mjs: @mcap/core + @foxglove/rosmsg in ROS 2 mode +
# @foxglove/rosmsg2-serialization, pinned by tests/foxglove/package-lock.json) and with rosbags
# (types from the bag's own schemas): every channel's schema parses, every message decodes, and
# the decoded values equal the plant's CSV and report. And the live view: seat_foxglove_bridge
# serving a real-time run to a Foxglove WebSocket client (tests/foxglove/ws_live.mjs:
# @foxglove/ws-protocol + the same readers), decimated to max_rate, equal to the CSV; its bad
# parameters refused; the layout file (docs/foxglove/) checked against the schemas it serves.
set -u
. "$(dirname "$0")/lib.bash"
require_loopback_only
require_build "the node pair, the live view, the CLI and the sample recorder" -p seat_plant_node -p mr_controller_node -p seat_testbed -p seat_msgs --bins
run_pytest -v tests/foxglove
