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
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
export ROS_DISTRO=${ROS_DISTRO:-jazzy}

if ip -o link show | grep -v ': lo:' | grep -q .; then
  echo "20-msgs: refusing: not in a loopback-only network namespace (run under tools/isolated)" >&2
  echo "20-msgs: 0 passed, 1 failed"
  exit 1
fi

# The Rust peers (no-op when setup.sh already built them).
if ! cargo build -p seat_msgs --release --offline --bins -q; then
  echo "20-msgs: 0 passed, 1 failed (cargo build -p seat_msgs)"
  exit 1
fi
# The Fast DDS peer; a build failure is reported by its pytest test (the binary is missing).
bash tests/msgs/fastdds/build.sh || echo "20-msgs: Fast DDS peer build FAILED (see above)"

.venv/bin/python -m pytest -p no:cacheprovider -v tests/msgs
