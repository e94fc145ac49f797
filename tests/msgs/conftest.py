"""Shared fixtures for the seat_msgs Python tests (the network rule is every session's:
tests/conftest.py)."""
import os

import pytest

from testlib.fixtures import rust_bin  # noqa: F401  (a fixture of this suite)


@pytest.fixture
def dds_env():
    env = dict(os.environ)
    # A domain of our own, so no other test's participants ever see ours.
    env["ROS_DOMAIN_ID"] = "42"
    env.setdefault("ROS_DISTRO", "jazzy")
    return env
