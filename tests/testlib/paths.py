"""Where things are: the repository, the release binaries every suite runs (tests use the
release profile, as tests/setup.sh builds it), the venv."""
import pathlib

import pytest

TESTS = pathlib.Path(__file__).resolve().parents[1]
REPO = TESTS.parent
BIN = REPO / "target" / "release"
PLANT = BIN / "seat_plant_node"
CONTROLLER = BIN / "mr_controller_node"
TESTBED = BIN / "seat-testbed"
BRIDGE = BIN / "seat_rig_bridge"
TALKER = BIN / "examples" / "talker"
ROGUE = BIN / "examples" / "rogue_commander"
FLOODER = BIN / "examples" / "flooder"
VENV_BIN = REPO / ".venv" / "bin"

# The node pair and the offline engine the pair is compared with.
PAIR_BINARIES = (PLANT, CONTROLLER, TESTBED)
PAIR_BUILD = "cargo build --release -p seat_plant_node -p mr_controller_node -p seat_testbed"


def require_binaries(paths, build):
    """Ends the session (exit code 3) naming the first missing binary and the command that builds it."""
    for b in paths:
        if not pathlib.Path(b).exists():
            pytest.exit(f"{b} missing: {build}", returncode=3)
