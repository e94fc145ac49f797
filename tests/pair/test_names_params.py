"""(e) remapping and namespaces move the topics, and a one-sided remap breaks the loop (so the
fail-safe engages); (f) params files in both forms set parameters, bad values are refused."""
import textwrap

import pytest

from testlib import compare_measures, offline_shock, p, run_plant

# Keep the broken-loop runs short: wait 1 s for a controller, then 50 ms per state.
FAST_FAIL = p(lockstep_timeout=0.05, startup_timeout=1.0)


def assert_closed_loop(rep):
    c = rep["counters"]
    assert c["states_published"] == 3000 and c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    assert c["commands_received"] >= 3000, c


def assert_open_loop(rep):
    # A controlled run nobody answered fails (exit 1, run_plant's expect_rc) and says why.
    assert rep["problems"] and "never answered" in rep["problems"][0], rep["problems"]
    c = rep["counters"]
    assert c["commands_received"] == 0, c
    assert c["fallback_activations"] >= 1 and rep["fallback_active_at_end"] is True, c
    assert c["commands_missing"] == c["states_published"] == 3000, c


def test_namespace_moves_every_topic(launch):
    ns = ["-r", "__ns:=/rig2"]
    plant, rep = run_plant(launch, *ns, controller=ns)
    start = plant.wait_event("start", 0)
    assert start["node"] == "/rig2/seat_plant_node"
    assert start["topics"] == {
        "state": "/rig2/seat/state",
        "body": "/rig2/seat/body_accelerations",
        "commands": "/rig2/seat/yield_force_command",
        "injury": "/rig2/seat/injury_assessment",
        "clock": "/clock",  # absolute: a namespace does not move sim time
        "floor_imu": "/rig2/seat/sensors/floor_imu",
        "seat_imu": "/rig2/seat/sensors/seat_imu",
        "stroke": "/rig2/seat/sensors/stroke",
        "impact_velocity": "/rig2/seat/sensors/impact_velocity",
    }
    assert_closed_loop(rep)


def test_namespace_isolates_rigs(launch):
    # The plant in /rig2, the controller in the root namespace: they must not talk.
    plant, rep = run_plant(launch, "-r", "__ns:=/rig2", *FAST_FAIL, controller=[], expect_rc=1)
    assert plant.controller["counters"]["states_received"] == 0
    assert_open_loop(rep)


def test_controller_start_line_in_namespace(launch):
    ctrl = launch("controller", "-r", "__ns:=/rig2", "-r", "__node:=ctl")
    start = ctrl.wait_event("start", 15)
    ctrl.stop()
    assert start["node"] == "/rig2/ctl"
    assert start["state_topic"] == "/rig2/seat/state"
    assert start["command_topic"] == "/rig2/seat/yield_force_command"


def test_topic_remap_on_both_sides(launch):
    remap = ["-r", "seat/state:=/rig/seat_state"]
    plant, rep = run_plant(launch, *remap, controller=remap)
    assert plant.wait_event("start", 0)["topics"]["state"] == "/rig/seat_state"
    assert plant.wait_event("start", 0)["topics"]["commands"] == "/seat/yield_force_command"
    assert_closed_loop(rep)


def test_topic_remap_on_one_side_only_falls_back(launch):
    plant, rep = run_plant(launch, "-r", "seat/state:=/rig/seat_state", *FAST_FAIL, controller=[], expect_rc=1)
    assert plant.controller["counters"]["states_received"] == 0
    assert_open_loop(rep)
    assert "no controller matched within startup_timeout" in plant.stderr()


PLANT_FILE_FORMS = {
    "wildcard": """
        /**:
          ros__parameters:
            sink_rate: 8.0
            suspension: hydraulic
        """,
    "node-name": """
        seat_plant_node:
          ros__parameters:
            sink_rate: 8.0
            suspension: hydraulic
        other_node:
          ros__parameters:
            sink_rate: 50.0
        """,
}


@pytest.mark.parametrize("form", sorted(PLANT_FILE_FORMS))
def test_params_file_sets_parameters(launch, tmp_path, form):
    f = tmp_path / "plant.yaml"
    f.write_text(textwrap.dedent(PLANT_FILE_FORMS[form]))
    plant, rep = run_plant(launch, "--params-file", str(f))
    assert rep["suspension"] == "hydraulic" and rep["sink_rate"] == 8.0
    bad, n = compare_measures(rep, offline_shock(8.0, "hydraulic"), rel=1e-9)
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("yaml_text, name", [
    ("/**:\n  ros__parameters:\n    suspension: air\n", "suspension"),
    ("seat_plant_node:\n  ros__parameters:\n    model:\n      head:\n        mass: -1.0\n", "head.mass"),
    ("/**:\n  ros__parameters:\n    model.head.mass: -1\n", "head.mass"),
    ("/**:\n  ros__parameters:\n    mode: fast\n", "mode"),
], ids=["suspension-air", "nested-head-mass", "flat-head-mass-int", "mode-fast"])
def test_bad_params_file_value_is_refused(launch, tmp_path, yaml_text, name):
    f = tmp_path / "bad.yaml"
    f.write_text(yaml_text)
    plant = launch("plant", "--params-file", str(f), *p(exit_after_run=True))
    rc = plant.wait(15)
    assert rc != 0, "a bad parameter value was accepted"
    err = plant.stderr()
    assert "seat_plant_node: error:" in err and f"`{name}`" in err, plant.stderr_tail()
    assert not plant.events("report") and not plant.events("start"), "refused before starting"


def test_bad_controller_law_is_refused(launch, tmp_path):
    f = tmp_path / "ctl.yaml"
    f.write_text("mr_controller_node:\n  ros__parameters:\n    law: bangbang\n")
    ctrl = launch("controller", "--params-file", str(f))
    assert ctrl.wait(15) != 0
    assert "`law`" in ctrl.stderr() and "rclf, constant, off" in ctrl.stderr(), ctrl.stderr_tail()
