"""Fixtures for the node-pair tests (seat_plant_node + mr_controller_node over real DDS).

Every test runs the release binaries as separate processes, reads their stdout JSON lines
(`{"event": "start"|"report"|"exit", ...}`), and stops them with SIGTERM expecting exit code 0.
Each test gets a ROS_DOMAIN_ID of its own (10 + index), so no two tests ever see each other's
participants. The whole suite refuses to start unless it is inside a private network namespace
holding only loopback (tests/suites/50-node-pair.sh runs it inside the harness's namespace).
"""
import itertools

import pytest

from pairlib import CONTROLLER, PLANT, TESTBED, Node, base_env, non_loopback_links


@pytest.fixture(scope="session", autouse=True)
def isolated_netns():
    """The project's network rule: never start a DDS process outside a loopback-only namespace."""
    others = non_loopback_links()
    if others:
        pytest.exit("refusing to run DDS: not in a loopback-only network namespace "
                    "(use tests/run-all.sh or /work/shared/tools/isolated)\n" + "\n".join(others),
                    returncode=3)
    for b in (PLANT, CONTROLLER, TESTBED):
        if not b.exists():
            pytest.exit(f"{b} missing: cargo build --release -p seat_plant_node -p mr_controller_node "
                        "-p seat_testbed", returncode=3)


_domains = itertools.count(10)


@pytest.fixture
def domain():
    """A DDS domain of this test's own (10, 11, ...; the suite has far fewer than 222 tests)."""
    d = next(_domains)
    assert d <= 232
    return d


@pytest.fixture
def launch(domain, tmp_path):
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
