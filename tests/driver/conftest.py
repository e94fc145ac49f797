"""Fixtures for the seat_driver suites (tests/driver): the network rule, one ROS domain per
test, node processes that are always stopped, and one reference run (plant + Rust controller,
recorded) shared by the echo, rig and controller-swap suites."""
import itertools
import os
import pathlib
import subprocess
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import seat_driver  # noqa: E402
from seat_driver import launch  # noqa: E402

_domains = itertools.count(101)


def pytest_report_header(config):
    return [f"seat_driver backend: {seat_driver.backend_name()} "
            f"(available: {', '.join(seat_driver.available_backends())})"]


@pytest.fixture(scope="session", autouse=True)
def isolated_netns():
    """Refuse to start any DDS process outside a private network namespace (loopback only)."""
    links = subprocess.run(["ip", "-o", "link", "show"], capture_output=True, text=True, check=True)
    others = [line for line in links.stdout.splitlines() if ": lo:" not in line]
    # A lab's ROS 2 machine (LAB.md) opts out explicitly; CI never sets this.
    if others and os.environ.get("SEAT_DRIVER_ALLOW_NETWORK") != "1":
        pytest.exit("refusing to run DDS: not in a loopback-only network namespace "
                    "(use tests/run-all.sh or /work/shared/tools/isolated)\n" + "\n".join(others), 2)
    for exe in ("seat_plant_node", "mr_controller_node", "seat-testbed"):
        if not (launch.BIN / exe).exists():
            pytest.exit(f"{launch.BIN / exe} missing: cargo build --release "
                        "-p seat_plant_node -p mr_controller_node -p seat_testbed", 2)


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
    """start(factory, *args, **kw) -> NodeProcess; every process is SIGTERMed at teardown."""
    started = []

    def start(factory, *args, **kw):
        kw.setdefault("log_dir", tmp_path)
        p = factory(*args, **kw)
        started.append(p)
        return p
    start.all = started
    yield start
    for p in reversed(started):
        p.stop()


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
        plant.stop()
        crc = ctl.stop()
    assert rc == 0 and crc == 0, (rc, crc, plant.stderr_tail())
    exit_line = ctl.wait_event("exit", 1)
    c = report["counters"]
    assert c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    return {"report": report, "csv": out / "semi-active.csv", "dir": out, "controller_exit": exit_line}
