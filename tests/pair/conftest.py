"""Fixtures for the node-pair tests (seat_plant_node + mr_controller_node over real DDS).

Every test runs the release binaries as separate processes (testlib.Node), waits on their stdout
JSON events (`{"event": "start"|"run"|"report"|"exit", ...}`), and stops them with SIGTERM
expecting exit code 0. Each test gets a ROS_DOMAIN_ID of its own (10 + index), so no two tests
ever see each other's participants. The whole session refuses to start unless it is inside a
private network namespace holding only loopback (tests/conftest.py).
"""
import pytest

from testlib.fixtures import domain, launch, node_binaries  # noqa: F401  (fixtures of this suite)


@pytest.fixture(scope="session", autouse=True)
def binaries_built(node_binaries):  # noqa: F811
    """Every test here runs the pair or the offline engine: check the binaries once, first."""
