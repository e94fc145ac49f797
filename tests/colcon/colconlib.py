"""Helpers of the colcon tests (see conftest.py): paths, and colcon run as a ROS 2 user runs it."""
import os
import shutil
import subprocess

import pytest

from testlib.paths import REPO, VENV_BIN

PKG = "seat_testbed"
PKG_DIR = REPO / "crates" / PKG
EXECUTABLES = ("seat_plant_node", "mr_controller_node")
# Installed beside the pair, not started by the launch file: the live view (a node of its own).
LIVE_VIEW = "seat_foxglove_bridge"
INSTALLED = (*EXECUTABLES, LIVE_VIEW)
# seat_msgs (msgs/, ament_cmake + rosidl) needs ROS 2's rosidl_default_generators, builtin_interfaces
# and std_msgs, which no registry here has: colcon lists it, the build ignores it (--packages-ignore;
# --packages-skip would still want its install for seat_testbed's environment).
SKIPPED = ("seat_msgs",)


def colcon_env():
    """The environment colcon runs in: the venv's colcon and cargo-ament-build first on PATH,
    cargo offline (the test namespace has no network; setup.sh fetched every crate)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("COLCON_", "AMENT_", "CARGO_TARGET_DIR"))}
    env["PATH"] = f"{VENV_BIN}{os.pathsep}{env.get('PATH', '')}"
    env["CARGO_NET_OFFLINE"] = "true"
    return env


def colcon(*args, cwd, timeout=1800, check=True):
    cmd = ["nice", "-n", "10", str(VENV_BIN / "colcon"), *map(str, args)]
    r = subprocess.run(cmd, cwd=cwd, env=colcon_env(), capture_output=True, text=True, timeout=timeout)
    if check and r.returncode != 0:
        pytest.fail(f"{' '.join(cmd)}: exit code {r.returncode}\nstdout:\n{r.stdout[-6000:]}\nstderr:\n{r.stderr[-6000:]}")
    return r


def which_system_python():
    """The system interpreter (the one a ROS 2 install's tools run with): Debian's python3, which
    holds python3-ament-index (tests/apt.d/colcon.txt)."""
    for p in ("/usr/bin/python3", shutil.which("python3")):
        if p and os.path.exists(p):
            return p
    return None
