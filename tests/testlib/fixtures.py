"""The node-pair fixtures, shared by tests/pair, tests/security and tests/foxglove (their
conftest.py files import them): a ROS domain per test, node processes that cannot outlive their
test, and the seat_msgs crate's binaries (also tests/msgs's)."""
import itertools

import pytest

from .node import Node
from .pair import base_env
from .paths import BIN, CONTROLLER, PAIR_BINARIES, PAIR_BUILD, PLANT, require_binaries

_domains = itertools.count(10)


@pytest.fixture(scope="session")
def node_binaries():
    """The release binaries of the pair (and the offline engine it is compared with) are built."""
    require_binaries(PAIR_BINARIES, PAIR_BUILD)


@pytest.fixture(scope="session")
def rust_bin():
    """Path of a binary of the seat_msgs crate (built by the suite script)."""
    def path(name):
        p = BIN / name
        assert p.exists(), f"{p} missing: cargo build --release -p seat_msgs --bins"
        return p
    return path


@pytest.fixture
def domain():
    """A DDS domain of this test's own (10, 11, ...; a suite has far fewer than 222 tests)."""
    d = next(_domains)
    assert d <= 232
    return d


@pytest.fixture
def launch(node_binaries, domain, tmp_path):
    """launch(kind, *ros_args, env=None, name=None) starts 'plant' or 'controller' in this
    test's domain; every process still running at teardown is killed (and the test fails if
    it had to be: tests stop their nodes themselves)."""
    started = []

    def start(kind, *ros_args, env=None, name=None):
        exe = {"plant": PLANT, "controller": CONTROLLER}[kind]
        n = Node(exe, list(ros_args), env or base_env(domain), tmp_path, name or f"{kind}{len(started)}")
        started.append(n)
        return n

    yield start
    leftovers = [n.name for n in started if n.proc.poll() is None]
    for n in started:
        n.kill()
    assert not leftovers, f"nodes left running by the test: {leftovers}"
