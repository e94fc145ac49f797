"""launch-scripts/: the ROS 2 launch file compiles and, evaluated against a stand-in of the
launch API (tests/pair/launch_stub), starts the right nodes with arguments the real nodes accept;
the params YAMLs are accepted by the nodes; run-pair.sh prints the table and writes the files."""
import json
import os
import subprocess

import pytest

from testlib import REPO, SUSPENSIONS, base_env, compare_measures, offline_shock, run_plant
from testlib.launch_file import LAUNCH_DIR, LAUNCH_FILE, evaluate, run_launch


def test_launch_file_compiles(tmp_path):
    # With the system interpreter (the one ROS 2's launch would use), not the venv's.
    r = subprocess.run(["python3", "-m", "py_compile", str(LAUNCH_FILE)], capture_output=True, text=True,
                       env={**os.environ, "PYTHONPYCACHEPREFIX": str(tmp_path)})
    assert r.returncode == 0, r.stderr


def test_launch_arguments_declared():
    declared, _, _ = evaluate()
    for a in ("suspension", "sink_rate", "mode", "namespace", "params_file", "exec_dir"):
        assert a in declared, a
    assert declared["suspension"] == "semi-active" and declared["sink_rate"] == "6.71" and declared["mode"] == "lockstep"


@pytest.mark.parametrize("bad", [{"suspension": "air"}, {"mode": "fast"}, {"sink_rate": "-1"}, {"params_file": "/nonexistent.yaml"}],
                         ids=["suspension", "mode", "sink_rate", "params_file"])
def test_launch_refuses_bad_arguments(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        evaluate(**bad)


@pytest.mark.parametrize("suspension", SUSPENSIONS)
def test_launch_file_runs_each_suspension(domain, tmp_path, suspension):
    nodes, env_vars, lines = run_launch(domain, tmp_path, suspension=suspension, output_dir=tmp_path / "rec")
    names = sorted(n.name for n in nodes)
    assert names == (["mr_controller_node", "seat_plant_node"] if suspension == "semi-active" else ["seat_plant_node"])
    assert env_vars.get("ROS_AUTOMATIC_DISCOVERY_RANGE") == "LOCALHOST"
    start = next(x for x in lines if x["event"] == "start")
    rep = next(x for x in lines if x["event"] == "report")
    assert start["localhost_only"] is True and start["domain_id"] == domain
    assert rep["suspension"] == suspension and rep["sink_rate"] == 6.71 and rep["mode"] == "lockstep"
    bad, _ = compare_measures(rep, offline_shock(6.71, suspension), rel=1e-9)
    assert not bad, "\n".join(bad)
    assert rep["counters"]["commands_missing"] == 0
    assert (tmp_path / "rec" / f"{suspension}_report.json").exists()


def test_launch_file_namespace_and_sink_rate(domain, tmp_path):
    nodes, _, lines = run_launch(domain, tmp_path, namespace="/rig2", sink_rate=8.0, suspension="semi-active")
    start = next(x for x in lines if x["event"] == "start")
    rep = next(x for x in lines if x["event"] == "report")
    assert start["node"] == "/rig2/seat_plant_node" and start["topics"]["state"] == "/rig2/seat/state"
    assert rep["sink_rate"] == 8.0 and rep["suspension"] == "semi-active"
    assert rep["counters"]["commands_missing"] == 0 and rep["counters"]["fallback_activations"] == 0


@pytest.mark.parametrize("suspension", SUSPENSIONS)
@pytest.mark.parametrize("ns", [None, "/rig2"], ids=["root", "rig2"])
def test_params_yaml_accepted_by_the_nodes(launch, suspension, ns):
    f = str(LAUNCH_DIR / "params" / f"{suspension}.yaml")
    ros = ["--params-file", f] + (["-r", f"__ns:={ns}"] if ns else [])
    controlled = suspension == "semi-active"
    plant, rep = run_plant(launch, *ros, controller=ros if controlled else None)
    assert plant.wait_event("start", 0)["node"] == f"{ns or ''}/seat_plant_node"
    # Each file selects its suspension (the plant's default is semi-active, so hydraulic and
    # passive-mr prove the node-name section was applied, in a namespace too).
    assert rep["suspension"] == suspension and rep["sink_rate"] == 6.71 and rep["mode"] == "lockstep"
    assert rep["counters"]["commands_missing"] == 0 and rep["counters"]["fallback_activations"] == 0
    if controlled:
        assert plant.controller["counters"]["commands_sent"] == 3000


def test_run_pair_script(domain, tmp_path):
    out = tmp_path / "pair"
    env = base_env(domain)
    r = subprocess.run(["bash", str(LAUNCH_DIR / "run-pair.sh"), "--out", str(out)],
                       capture_output=True, text=True, env=env, timeout=600, cwd=REPO)
    print(r.stdout[-4000:])
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    # Isolated and localhost-only by default.
    assert "inside a private network namespace" in r.stdout and "localhost only" in r.stdout
    assert "mr_controller_node stopped with SIGTERM: exit 0" in r.stdout
    # The table: the same as `seat-testbed shock` prints (lockstep == offline).
    shock = subprocess.run([str(REPO / "target/release/seat-testbed"), "shock", "--v0", "6.71"],
                           capture_output=True, text=True, check=True).stdout
    assert shock in r.stdout, "run-pair.sh's table is not seat-testbed shock's"
    assert (out / "table.txt").read_text().startswith(shock)
    for s in SUSPENSIONS:
        for f in (f"{s}.csv", f"{s}.mcap", f"{s}_report.json"):
            assert (out / f).stat().st_size > 1000, f
        rep = json.loads((out / f"{s}_report.json").read_text())
        bad, _ = compare_measures(rep, offline_shock(6.71, s), rel=1e-9)
        assert not bad, "\n".join(bad)
    png = (out / "figures" / "fig4_shock_response.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 20_000


def test_run_pair_bad_option(tmp_path):
    r = subprocess.run(["bash", str(LAUNCH_DIR / "run-pair.sh"), "--mode", "fast"], capture_output=True, text=True)
    assert r.returncode == 2 and "lockstep, realtime" in r.stderr
