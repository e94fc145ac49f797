"""Fixtures for the seat_driver suites (tests/driver): the binaries checked, one ROS domain per
test, node processes that are always stopped, and one reference run (plant + Rust controller,
recorded) shared by the echo, rig and controller-swap suites. The network rule (with docs/LAB.md's
SEAT_DRIVER_ALLOW_NETWORK=1 opt-out for a lab's ROS 2 machine) is every session's:
tests/conftest.py."""
import itertools

import pytest

import seat_driver
from seat_driver import launch
from testlib.paths import PAIR_BINARIES, PAIR_BUILD, require_binaries

_domains = itertools.count(101)


def pytest_report_header(config):
    return [f"seat_driver backend: {seat_driver.backend_name()} "
            f"(available: {', '.join(seat_driver.available_backends())})"]


@pytest.fixture(scope="session", autouse=True)
def binaries_built():
    require_binaries(PAIR_BINARIES, PAIR_BUILD)


@pytest.fixture
def new_domain():
    """Returns a fresh ROS_DOMAIN_ID (101, 102, ...) each call: no two tests share one."""
    def make():
        d = next(_domains)
        assert d <= 232, "out of ROS domain ids"
        return d
    return make


@pytest.fixture
def domain(new_domain):
    return new_domain()


@pytest.fixture
def procs(tmp_path):
    """start(factory, *args, **kw) -> testlib.Node; every process still running at teardown is
    SIGTERMed (SIGKILLed if it does not end; its exit code is the test's business)."""
    started = []

    def start(factory, *args, **kw):
        kw.setdefault("log_dir", tmp_path)
        p = factory(*args, **kw)
        started.append(p)
        return p
    start.all = started
    yield start
    for p in reversed(started):
        p.stop(expect=None)


@pytest.fixture
def drivers():
    opened = []

    def open_(domain_id):
        d = seat_driver.open_driver(domain_id)
        opened.append(d)
        return d
    yield open_
    for d in opened:
        d.close()


@pytest.fixture
def driver(drivers, domain):
    return drivers(domain)


@pytest.fixture(scope="session")
def reference_run(tmp_path_factory):
    """The crash run with seat_plant_node + mr_controller_node (lockstep, semi-active, defaults),
    recorded with output_dir: {"report": plant report line, "csv": path, "dir": path,
    "controller_exit": the controller's exit line}."""
    out = tmp_path_factory.mktemp("reference")
    dom = 100
    ctl = launch.controller(dom, log_dir=out)
    plant = launch.plant(dom, "exit_after_run:=true", f"output_dir:={out}", log_dir=out)
    try:
        rc = plant.wait(60)
        report = plant.wait_event("report", 1)
    finally:
        plant.stop(expect=None)
        crc = ctl.stop(expect=None)
    assert rc == 0 and crc == 0, (rc, crc, plant.stderr_tail())
    exit_line = ctl.wait_event("exit", 1)
    c = report["counters"]
    assert c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    return {"report": report, "csv": out / "semi-active.csv", "dir": out, "controller_exit": exit_line}
