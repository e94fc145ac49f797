"""Shared fixtures for the seat_msgs Python tests."""
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def isolated_netns():
    """Refuse to start any DDS process outside a private network namespace (loopback only):
    the project's network rule. tests/suites/20-msgs.sh runs inside the harness's namespace."""
    links = subprocess.run(["ip", "-o", "link", "show"], capture_output=True, text=True, check=True)
    others = [line for line in links.stdout.splitlines() if ": lo:" not in line]
    if others:
        pytest.fail("refusing to run DDS: not in a loopback-only network namespace "
                    "(use tests/run-all.sh or /work/shared/tools/isolated)\n" + "\n".join(others))


@pytest.fixture(scope="session")
def rust_bin():
    """Path of a Rust binary of the seat_msgs crate (built by the suite script)."""
    def path(name):
        p = REPO / "target" / "release" / name
        assert p.exists(), f"{p} missing: cargo build -p seat_msgs --release"
        return p
    return path


@pytest.fixture
def dds_env():
    env = dict(os.environ)
    # A domain of our own, so no other test's participants ever see ours.
    env["ROS_DOMAIN_ID"] = "42"
    env.setdefault("ROS_DISTRO", "jazzy")
    return env
