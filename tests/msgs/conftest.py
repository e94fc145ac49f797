"""Shared fixtures for the seat_msgs Python tests (the network rule is every session's:
tests/conftest.py)."""
import os

import pytest

from testlib import BIN


@pytest.fixture(scope="session")
def rust_bin():
    """Path of a Rust binary of the seat_msgs crate (built by the suite script)."""
    def path(name):
        p = BIN / name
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
