"""Start the real node binaries as a launch file (or launch_testing) would, and read their
JSON-lines stdout. The process class is the tests' one (testlib.Node: stdout events with
wait_event, stderr file and tail, signal, wait with a timeout, elapsed)."""
import os
import pathlib

from testlib import Node, offline_shock
from testlib.paths import BIN, REPO  # noqa: F401  (this module's names before testlib)

# The name this package has always used for a started node.
NodeProcess = Node


def node_env(domain_id, env=None):
    """The environment of a node on `domain_id`: ours, with ROS_DISTRO defaulted and, unless the
    lab opted out of the namespace (SEAT_DRIVER_ALLOW_NETWORK=1), no discovery range (CI: the
    network namespace is the isolation); `env` overrides last."""
    out = dict(os.environ)
    out["ROS_DOMAIN_ID"] = str(domain_id)
    out.setdefault("ROS_DISTRO", "jazzy")
    if os.environ.get("SEAT_DRIVER_ALLOW_NETWORK") != "1":
        out.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)
    out.update(env or {})
    return out


def start(exe, domain_id, params=(), remaps=(), env=None, name=None, log_dir=None):
    """`exe` (a binary of target/release) with -r for each remap and -p for each "name:=value"."""
    args = []
    for r in remaps:
        args += ["-r", r]
    for p in params:
        args += ["-p", p]
    return Node(exe, args, node_env(domain_id, env), log_dir or "/tmp", name or exe)


def plant(domain_id, *params, remaps=(), **kw):
    """seat_plant_node with -p name:=value for each "name:=value" in params."""
    return start("seat_plant_node", domain_id, params, remaps, **kw)


def controller(domain_id, *params, remaps=(), **kw):
    """mr_controller_node with -p name:=value for each "name:=value" in params."""
    return start("mr_controller_node", domain_id, params, remaps, **kw)


def cli_shock(v0=6.71, suspension="semi-active"):
    """`seat-testbed shock` for one suspension: its entry of "suspensions"."""
    return offline_shock(v0, suspension)


def read_csv(path):
    """The plant's <suspension>.csv as {column: [float]} (floats parse back exactly)."""
    lines = pathlib.Path(path).read_text().splitlines()
    cols = lines[0].split(",")
    data = {c: [] for c in cols}
    for line in lines[1:]:
        for c, v in zip(cols, line.split(",")):
            data[c].append(float(v))
    return data
