"""The Python tests' one library (every suite under tests/ imports it; tests/pytest.ini puts
tests/ on the import path, so nothing edits sys.path):

- paths: the repository, the release binaries (target/release), the venv;
- netns: the network rule (no DDS outside a loopback-only namespace), applied to every session
  by tests/conftest.py;
- node: `Node`, the one node-process class (stdout JSON events, stderr file, signals, waits);
- pair: the node pair's environment, ROS args, offline numbers, comparisons, `run_plant`;
- fixtures: the pair's `domain` and `launch` fixtures (tests/pair, tests/security);
- veth: a veth pair standing in for a LAN (localhost-only proofs);
- twohost: two "machines" (child namespaces joined by a veth; loss, cuts) for tests/two_hosts;
- spdp_flood: a participant re-announcing itself in discovery as fast as it can (flood tests);
- launch_file: the ROS 2 launch file evaluated against tests/pair/launch_stub;
- seat_types: the seat_msgs IDL types for Cyclone DDS Python, and the interop cases (imported
  as `from testlib import seat_types`; it needs the cyclonedds wheel, so it is not imported here).
"""
from .node import Node
from .pair import (SUSPENSIONS, base_env, check_counter_identities, compare_measures, leaves, offline_shock, p,
                   rel_close, run_plant)
from .paths import BIN, BRIDGE, CONTROLLER, FLOODER, PLANT, REPO, ROGUE, TALKER, TESTBED, TESTS, VENV_BIN

__all__ = ["Node", "SUSPENSIONS", "base_env", "check_counter_identities", "compare_measures", "leaves",
           "offline_shock", "p", "rel_close", "run_plant", "BIN", "BRIDGE", "CONTROLLER", "FLOODER", "PLANT", "REPO", "ROGUE",
           "TALKER", "TESTBED", "TESTS", "VENV_BIN"]
