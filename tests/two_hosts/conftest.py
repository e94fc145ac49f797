"""Fixtures of the two-machine tests (tests/two_hosts): the plant and the controller on two
"hosts", child network namespaces joined by a veth pair (testlib.twohost), made and torn down
inside the test's own private namespace. The session refuses to start outside a loopback-only
namespace (tests/conftest.py); the hosts' link exists only in the children, never in it."""
import pytest

from testlib import base_env
from testlib.fixtures import domain, node_binaries  # noqa: F401  (fixtures of this suite)
from testlib.twohost import two_hosts


@pytest.fixture(scope="session", autouse=True)
def binaries_built(node_binaries):  # noqa: F811
    """Every test here runs the pair or the offline engine: check the binaries once, first."""


@pytest.fixture
def hosts(node_binaries, domain, tmp_path):  # noqa: F811
    """Hosts A and B (testlib.twohost.TwoHosts) with nodes on this test's ROS domain; every
    process still on either host at teardown is killed (and the test fails if a node had to be)."""
    with two_hosts(tmp_path, lambda: base_env(domain)) as h:
        yield h
