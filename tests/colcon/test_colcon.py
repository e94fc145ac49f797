"""The ROS 2 package seat_testbed (crates/seat_testbed, ament_cargo) under colcon from PyPI:
  - it is the workspace member whose [[bin]]s are the node shells and the CLI;
  - `colcon list` finds exactly the two ROS packages of the repository;
  - `colcon build` installs what `ros2 run` and `ros2 launch` need: the ament index marker,
    lib/seat_testbed/<executable>, share/seat_testbed/{package.xml, launch/, params/};
  - ros2cli's and ros2launch's lookup rules over the real ament_index_python find them once the
    install's setup.sh is sourced;
  - the installed launch file (evaluated against tests/pair/launch_stub) picks the installed
    executables and params, and that pair runs the paper's crash like the offline engine.
"""
import json
import os
import pathlib
import subprocess
import tomllib

import pytest

from colconlib import EXECUTABLES, INSTALLED, LIVE_VIEW, PKG, PKG_DIR, REPO, colcon, which_system_python
from testlib import base_env, compare_measures, offline_shock
from testlib.launch_file import command_line
from testlib.launch_file import evaluate as evaluate_launch_file

NODE_CRATES = ("seat_plant_node", "mr_controller_node")
LAUNCH_FILE = "seat_testbed.launch.py"
SUSPENSION = "semi-active"


def load_toml(path):
    return tomllib.loads(pathlib.Path(path).read_text())


def test_the_package_is_the_workspace_crate_with_the_node_shells():
    """One Cargo workspace, one lock: the ROS package is the member crates/seat_testbed, whose
    [[bin]]s are the CLI and one-line shells over the node crates (which have no binaries of
    their own, so no two packages build the same executable)."""
    root = load_toml(REPO / "Cargo.toml")
    assert "crates/seat_testbed" in root["workspace"]["members"]
    pkg = load_toml(PKG_DIR / "Cargo.toml")
    assert pkg["package"]["name"] == PKG
    assert {b["name"] for b in pkg["bin"]} == {"seat-testbed", *INSTALLED}
    for crate, path in [(c, REPO / c) for c in NODE_CRATES] + [(LIVE_VIEW, REPO / "crates" / LIVE_VIEW)]:
        assert not (path / "src" / "main.rs").exists() and not load_toml(path / "Cargo.toml").get("bin"), crate
        shell = (PKG_DIR / "src" / "bin" / f"{crate}.rs").read_text()
        assert f"{crate}::main()" in shell and shell.count("\n") < 8, shell
    assert pkg["package"]["metadata"]["ros"]["install_to_share"] == ["launch", "params"]


def test_colcon_finds_exactly_the_ros_packages(colcon_ws):
    r = colcon("list", "--base-paths", REPO, cwd=colcon_ws)
    rows = sorted(tuple(line.split("\t")) for line in r.stdout.splitlines() if line.strip())
    assert rows == [("seat_msgs", str(REPO / "msgs"), "(ros.ament_cmake)"),
                    (PKG, str(PKG_DIR), "(ament_cargo)")], r.stdout + r.stderr
    info = colcon("info", "--base-paths", REPO, "--packages-select", PKG, cwd=colcon_ws).stdout
    assert "seat_msgs" in info.split("run:")[1].splitlines()[0], info


def test_colcon_build(built):
    install, seconds, log = built
    assert "Finished <<< seat_testbed" in log, log[-3000:]
    assert (install / "setup.sh").is_file() and (install / PKG / "share" / PKG / "package.sh").is_file()


def test_ament_index_marker(prefix):
    assert (prefix / "share" / "ament_index" / "resource_index" / "packages" / PKG).is_file()


@pytest.mark.parametrize("exe", (*INSTALLED, "seat-testbed"))
def test_executable_installed_and_runs(prefix, exe):
    path = prefix / "lib" / PKG / exe
    assert path.is_file() and not path.is_symlink() and os.access(path, os.X_OK), path
    r = subprocess.run([str(path), "--help"], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0 and f"Usage: {exe}" in r.stdout, (r.returncode, r.stdout, r.stderr)


def test_share_files(prefix):
    share = prefix / "share" / PKG
    assert (share / "package.xml").read_bytes() == (PKG_DIR / "package.xml").read_bytes()
    launch = share / "launch" / LAUNCH_FILE
    assert launch.is_file() and not launch.is_symlink()
    assert launch.read_bytes() == (REPO / "launch-scripts" / LAUNCH_FILE).read_bytes()
    want = {p.name: p.read_bytes() for p in (REPO / "launch-scripts" / "params").glob("*.yaml")}
    got = {p.name: p.read_bytes() for p in (share / "params").glob("*.yaml")}
    assert got == want and len(want) == 3


def system_python():
    py = which_system_python()
    r = subprocess.run([py or "python3", "-c", "import ament_index_python"], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.fail(f"{py}: no ament_index_python (Debian's python3-ament-index, tests/apt.d/colcon.txt)\n{r.stderr}")
    return py


def lookup(verb, name, env):
    r = subprocess.run([system_python(), str(pathlib.Path(__file__).parent / "ros2_lookup.py"), verb, PKG, name],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, (r.stdout, r.stderr)
    return r.stdout.strip()


@pytest.mark.parametrize("exe", INSTALLED)
def test_ros2_run_finds_the_executable(sourced_env, prefix, exe):
    assert str(prefix) in sourced_env.get("AMENT_PREFIX_PATH", "").split(os.pathsep), sourced_env.get("AMENT_PREFIX_PATH")
    assert lookup("run", exe, sourced_env) == str(prefix / "lib" / PKG / exe)


def test_ros2_launch_finds_the_launch_file(sourced_env, prefix):
    assert lookup("launch", LAUNCH_FILE, sourced_env) == str(prefix / "share" / PKG / "launch" / LAUNCH_FILE)


def test_not_found_without_the_install(prefix):
    env = {k: v for k, v in os.environ.items() if k != "AMENT_PREFIX_PATH"}
    env["AMENT_PREFIX_PATH"] = str(prefix.parent / "nonexistent")
    r = subprocess.run([system_python(), str(pathlib.Path(__file__).parent / "ros2_lookup.py"), "run", PKG, EXECUTABLES[0]],
                       capture_output=True, text=True, env=env)
    assert r.returncode != 0 and "not found" in r.stderr, (r.stdout, r.stderr)


def evaluate(path, **args):
    """The launch file at `path` evaluated against tests/pair/launch_stub: (env vars, Node stubs)."""
    _, env, nodes = evaluate_launch_file(launch_file=path, **args)
    return env, nodes


def test_package_launch_file_is_the_repository_one():
    link = PKG_DIR / "launch" / LAUNCH_FILE
    assert link.resolve() == (REPO / "launch-scripts" / LAUNCH_FILE).resolve()
    assert (PKG_DIR / "params").resolve() == (REPO / "launch-scripts" / "params").resolve()
    # Through the symlink it still runs the repository's build (HERE is launch-scripts/).
    _, nodes = evaluate(link)
    assert {n.executable for n in nodes} == {str(REPO / "target" / "release" / e) for e in EXECUTABLES}


def test_installed_launch_file_runs_the_installed_pair(domain, prefix, tmp_path):
    env_vars, nodes = evaluate(prefix / "share" / PKG / "launch" / LAUNCH_FILE,
                               suspension=SUSPENSION, output_dir=tmp_path / "rec")
    assert {n.name: n.executable for n in nodes} == {e: str(prefix / "lib" / PKG / e) for e in EXECUTABLES}
    for n in nodes:
        assert n.parameters[0] == str(prefix / "share" / PKG / "params" / f"{SUSPENSION}.yaml"), n.parameters
    env = base_env(domain, **env_vars)
    procs = []
    try:
        for n in sorted(nodes, key=lambda n: n.name != "mr_controller_node"):  # controller first
            out = open(tmp_path / f"{n.name}.out", "w+")
            err = open(tmp_path / f"{n.name}.err", "w")
            procs.append((n, out, subprocess.Popen(command_line(n, tmp_path), stdout=out, stderr=err, env=env)))
        plant = next(x for x in procs if x[0].name == "seat_plant_node")
        assert plant[2].wait(120) == 0, (tmp_path / "seat_plant_node.err").read_text()[-2000:]
        for n, _, proc in procs:
            if n.name != "seat_plant_node":
                proc.send_signal(2)  # launch's Shutdown: SIGINT first
                assert proc.wait(10) == 0
        plant[1].seek(0)
        lines = [json.loads(x) for x in plant[1].read().splitlines()]
    finally:
        for _, _, proc in procs:
            if proc.poll() is None:
                proc.kill()
    rep = next(x for x in lines if x["event"] == "report")
    assert rep["suspension"] == SUSPENSION and rep["sink_rate"] == 6.71 and rep["mode"] == "lockstep"
    bad, n = compare_measures(rep, offline_shock(6.71, SUSPENSION), rel=1e-9)
    assert not bad and n > 10, "\n".join(bad)
    assert rep["counters"]["commands_missing"] == 0 and rep["counters"]["fallback_activations"] == 0
    assert (tmp_path / "rec" / f"{SUSPENSION}_report.json").exists()
