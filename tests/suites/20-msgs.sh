#!/usr/bin/env bash
# 20-msgs: seat_msgs against software nobody on this project wrote (pytest, tests/msgs):
#   - golden bytes: Cyclone DDS Python's encoder regenerates the committed fixtures
#     (msgs/tests/golden.rs, run by cargo test, compares the Rust bytes with the same files);
#   - live interop, both directions, every type, bit-exact: Rust <-> Cyclone DDS (Python) and
#     Rust <-> eProsima Fast DDS 2.9 (C++, built here with fastddsgen + g++ into target/);
#   - an MCAP written by the crate decodes with the Python mcap + mcap-ros2-support readers.
# The harness runs it inside a private network namespace (loopback + multicast route only);
# it refuses to start DDS anywhere else.
set -u
. "$(dirname "$0")/lib.bash"
require_loopback_only

# The Rust peers (no-op when setup.sh already built them).
require_build "cargo build -p seat_msgs --bins" -p seat_msgs --bins
# The Fast DDS peer; a build failure is reported by its pytest test (the binary is missing).
bash tests/msgs/fastdds/build.sh || echo "20-msgs: Fast DDS peer build FAILED (see above)"

run_pytest -v tests/msgs
