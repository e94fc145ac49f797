"""The ROS 2 launch file (launch-scripts/seat_testbed.launch.py, or an installed copy) evaluated
against the stand-in of the launch API in tests/pair/launch_stub (no ROS 2 on these machines),
the command line launch_ros would run for each Node it returns, and a run of those commands as
launch would run them (tests/pair/test_launch.py, tests/colcon, tests/security)."""
import importlib.util
import json
import subprocess
import sys

from .pair import base_env
from .paths import BIN, REPO, TESTS

LAUNCH_DIR = REPO / "launch-scripts"
LAUNCH_FILE = LAUNCH_DIR / "seat_testbed.launch.py"
STUB = TESTS / "pair" / "launch_stub"


def _load_stub(package):
    """The stub package `package` (launch, launch_ros) as sys.modules[package]: the launch file's
    `from launch.actions import ...` then finds the stub's submodules through its __path__,
    without putting the stub directory on sys.path."""
    d = STUB / package
    spec = importlib.util.spec_from_file_location(package, d / "__init__.py", submodule_search_locations=[str(d)])
    mod = importlib.util.module_from_spec(spec)
    sys.modules[package] = mod
    spec.loader.exec_module(mod)
    return mod


def load_launch_file(path=LAUNCH_FILE):
    """A launch file loaded against a fresh copy of the stub."""
    for m in [m for m in sys.modules if m in ("launch", "launch_ros") or m.startswith(("launch.", "launch_ros."))]:
        del sys.modules[m]
    for package in ("launch", "launch_ros"):
        _load_stub(package)
    spec = importlib.util.spec_from_file_location("seat_testbed_launch", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def evaluate(launch_file=LAUNCH_FILE, **args):
    """generate_launch_description() with these launch arguments: (declared arguments, env vars
    set, Node stubs)."""
    mod = load_launch_file(launch_file)
    from launch import LaunchContext  # the stub, loaded by load_launch_file
    from launch.actions import DeclareLaunchArgument, OpaqueFunction, SetEnvironmentVariable
    from launch_ros.actions import Node
    ld = mod.generate_launch_description()
    declared = {a.name: a.default_value for a in ld.entities if isinstance(a, DeclareLaunchArgument)}
    unknown = set(args) - set(declared)
    assert not unknown, f"not launch arguments: {unknown}"
    ctx = LaunchContext({**declared, **{k: str(v) for k, v in args.items()}})
    actions = []
    for e in ld.entities:
        if isinstance(e, OpaqueFunction):
            actions += e.function(ctx)
    env = {a.name: a.value for a in actions if isinstance(a, SetEnvironmentVariable)}
    nodes = [a for a in actions if isinstance(a, Node)]
    return declared, env, nodes


def yaml_scalar(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    return json.dumps(str(v))


def command_line(node, tmp_path):
    """What launch_ros runs for a Node: executable, --ros-args, -r __node:=, -r __ns:=, one
    --params-file per entry (a dict becomes a temporary `/**: ros__parameters:` file)."""
    cmd = [node.executable, *node.arguments, "--ros-args", *node.ros_arguments]
    if node.name:
        cmd += ["-r", f"__node:={node.name}"]
    if node.namespace:
        cmd += ["-r", f"__ns:={node.namespace}"]
    for i, prm in enumerate(node.parameters):
        if isinstance(prm, dict):
            f = tmp_path / f"{node.name}_params_{i}.yaml"
            f.write_text("/**:\n  ros__parameters:\n" + "".join(f"    {k}: {yaml_scalar(v)}\n" for k, v in prm.items()))
            cmd += ["--params-file", str(f)]
        else:
            cmd += ["--params-file", str(prm)]
    for a, b in node.remappings:
        cmd += ["-r", f"{a}:={b}"]
    return cmd


def run_launch(domain, tmp_path, **args):
    """Runs what the launch file starts (the repository's build, exec_dir target/release): the
    controller first (if any), then the plant; when the plant exits (exit_after_run) the launch
    would shut down: the controller gets SIGINT. Each node's stdout and stderr go to
    tmp_path/<node name>.out / .err, as launch's log files would. Returns (Node stubs, env vars
    set, the plant's stdout JSON lines)."""
    _, env_vars, nodes = evaluate(exec_dir=str(BIN), **args)
    env = base_env(domain, **env_vars)
    procs = []
    try:
        for n in nodes:
            out = open(tmp_path / f"{n.name}.out", "w+")
            err = open(tmp_path / f"{n.name}.err", "w")
            procs.append((n, out, subprocess.Popen(command_line(n, tmp_path), stdout=out, stderr=err, env=env)))
        plant = [x for x in procs if x[0].name == "seat_plant_node"][0]
        assert plant[2].wait(60) == 0, (tmp_path / "seat_plant_node.err").read_text()[-2000:]
        for n, _, proc in procs:
            if n.name != "seat_plant_node":
                proc.send_signal(2)  # what launch's Shutdown sends first
                assert proc.wait(10) == 0
        plant[1].seek(0)
        lines = [json.loads(x) for x in plant[1].read().splitlines()]
        return nodes, env_vars, lines
    finally:
        for _, _, proc in procs:
            if proc.poll() is None:
                proc.kill()
