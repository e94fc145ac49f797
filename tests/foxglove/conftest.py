"""Fixtures for suite 65-foxglove: the node pair's (testlib.fixtures), the seat_msgs sample
recorder, and Foxglove's npm packages installed by tests/setup.sh."""
import pathlib

import pytest

from testlib.fixtures import domain, launch, node_binaries, rust_bin  # noqa: F401  (fixtures of this suite)

HERE = pathlib.Path(__file__).parent


@pytest.fixture(scope="session", autouse=True)
def readers_installed(node_binaries):  # noqa: F811
    """The pair's binaries (node_binaries checks them) and Foxglove's readers, once, first."""
    if not (HERE / "node_modules" / "@foxglove" / "rosmsg2-serialization").is_dir():
        pytest.exit("tests/foxglove/node_modules missing: bash tests/setup.sh (npm ci)", returncode=3)

