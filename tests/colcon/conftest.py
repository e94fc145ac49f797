"""Fixtures of the colcon tests (tests/suites/70-colcon.sh): the ROS 2 package seat_testbed
(crates/seat_testbed, build type ament_cargo) built by colcon from PyPI (tests/requirements.d/
colcon.txt) the way a ROS 2 machine builds it, into a temporary install tree.

The build base (colcon's build/, holding build/seat_testbed, cargo's target dir for the package)
is kept under target/colcon/ so that a second run is incremental; the install tree, colcon's log
and the colcon workspace directory are new for every run. SEAT_COLCON_BUILD_BASE moves the build
base elsewhere.
"""
import itertools
import os
import pathlib
import subprocess
import time

import pytest

from colconlib import PKG, REPO, SKIPPED, VENV_BIN, colcon, colcon_env


@pytest.fixture(scope="session", autouse=True)
def tools():
    for t in ("colcon", "cargo-ament-build"):
        if not (VENV_BIN / t).exists():
            pytest.exit(f"{VENV_BIN / t} missing: bash tests/setup.sh (tests/requirements.d/colcon.txt)", returncode=3)


@pytest.fixture(scope="session")
def colcon_ws(tmp_path_factory):
    """A colcon workspace directory (colcon's cwd; colcon-ros-cargo writes .cargo/config.toml there)."""
    return tmp_path_factory.mktemp("colcon_ws")


@pytest.fixture(scope="session")
def built(colcon_ws):
    """`colcon build` of the repository (seat_msgs skipped); returns (install base, seconds, log)."""
    build_base = pathlib.Path(os.environ.get("SEAT_COLCON_BUILD_BASE", REPO / "target" / "colcon" / "build"))
    build_base.mkdir(parents=True, exist_ok=True)
    # The package's build directory (cargo-ament-build's --target-dir) is the workspace's own
    # target/, and the build is the release profile (`--cargo-args --release`, the README's
    # advice for optimised nodes), which tests/setup.sh has built already: the package build
    # reuses it instead of compiling the dependency tree a second time (a dev-profile build of
    # it, DDS Security's crates included, took 280 s here). A ROS user's first `colcon build`
    # is the same cargo build, just from nothing.
    pkg_build = build_base / PKG
    if not pkg_build.is_symlink():
        if pkg_build.exists():
            import shutil
            shutil.rmtree(pkg_build)
        pkg_build.symlink_to(REPO / "target", target_is_directory=True)
    install = colcon_ws / "install"
    t0 = time.monotonic()
    r = colcon("--log-base", colcon_ws / "log", "build", "--base-paths", REPO,
               "--build-base", build_base, "--install-base", install,
               "--packages-ignore", *SKIPPED, "--event-handlers", "console_direct+",
               # A lock that cargo would have to change fails the build (see the lock test).
               "--cargo-args", " --release", " --locked",
               cwd=colcon_ws)
    seconds = time.monotonic() - t0
    print(f"colcon build: {seconds:.1f} s (build base {build_base})")
    return install, seconds, r.stdout + r.stderr


@pytest.fixture(scope="session")
def prefix(built):
    """The package's install prefix (colcon's default isolated layout: install/seat_testbed)."""
    return built[0] / PKG


@pytest.fixture(scope="session")
def sourced_env(built):
    """The environment after `. install/setup.sh` (what a user does before ros2 run)."""
    install = built[0]
    base = {k: v for k, v in colcon_env().items() if not k.startswith(("AMENT_", "COLCON_"))}
    r = subprocess.run(["sh", "-c", f'. "{install}/setup.sh" && env -0'], env=base, capture_output=True, check=True)
    env = dict(x.split("=", 1) for x in r.stdout.decode().split("\0") if "=" in x)
    return env


_domains = itertools.count(60)


@pytest.fixture
def domain():
    """A DDS domain of this test's own (60, 61, ...)."""
    return next(_domains)
