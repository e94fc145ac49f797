"""A recorded run replayed into a controller (`seat_rig_bridge --bag DIR`), what a lab does with
`ros2 bag play` to re-test a controller change on yesterday's drop: the bag's states go out again
in order and each answer is set beside the command the bag recorded for the same state.

A lockstep recording replayed with `--lockstep` into an unchanged controller answers every state
with the recorded command, to the bit; a controller with another lag τ does not (so the
comparison can fail); paced at a tenth of the recorded rate, over best-effort DDS, nearly every
state is answered."""
import csv
import json

import pytest

from testlib import BRIDGE, Node, base_env, p, run_plant


@pytest.fixture
def recorded(launch, tmp_path):
    """A lockstep semi-active crash recorded by the pair: its bag directory and report."""
    plant, rep = run_plant(launch, *p(output_dir=tmp_path / "run"), controller=[])
    assert rep["counters"]["commands_missing"] == 0, rep["counters"]
    return tmp_path / "run" / "semi-active", rep


def replay(launch, domain, tmp_path, bag, *bridge_args, controller=()):
    ctrl = launch("controller", *controller)
    ctrl.wait_event("start", 15)
    out = tmp_path / "answers.csv"
    bridge = Node(BRIDGE, [], base_env(domain), tmp_path, "bridge", args=["--bag", bag, "--out", out, *bridge_args])
    try:
        assert bridge.wait(120) == 0, bridge.stderr_tail()
    finally:
        bridge.kill()
    ctrl.stop()
    summary = bridge.wait_event("summary", 1)
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    print(f"\nreplay {bridge_args} {controller}: {json.dumps(summary['comparison'])}, {summary['wall_s']:.2f} s")
    return summary, rows


def test_a_lockstep_recording_replays_to_the_recorded_commands_bit_for_bit(launch, domain, tmp_path, recorded):
    bag, rep = recorded
    summary, rows = replay(launch, domain, tmp_path, bag, "--lockstep")
    assert summary["comparison"] == {"states": 3000, "answered": 3000, "identical": 3000, "max_abs_difference_n": 0.0}
    assert summary["recorded_commands"] == 3000
    assert [int(r["state_seq"]) for r in rows] == list(range(3000))
    assert all(r["difference_n"] == "0.0" for r in rows), [r for r in rows if r["difference_n"] != "0.0"][:3]
    # The answers are the forces the run applied: the plant's CSV holds each over its step.
    with open(bag.parent / "semi-active.csv", newline="") as f:
        applied = [float(r["yield_force_command_n"]) for r in csv.DictReader(f)]
    assert [float(r["yield_force_n"]) for r in rows] == applied[:3000]
    assert max(applied) > 750.0


def test_a_changed_controller_is_told_apart(launch, domain, tmp_path, recorded):
    bag, _ = recorded
    summary, _ = replay(launch, domain, tmp_path, bag, "--lockstep", controller=("-p", "model.mr_damper.tau:=0.02"))
    c = summary["comparison"]
    assert c["answered"] == 3000 and c["identical"] < 100 and c["max_abs_difference_n"] > 50.0, c


def test_a_paced_replay_is_answered_nearly_in_full(launch, domain, tmp_path, recorded):
    """At a tenth of the lockstep recording's 10 kHz (one state a millisecond, the real-time
    loop's rate), best effort: a lost state is unanswered, not waited for."""
    bag, _ = recorded
    summary, rows = replay(launch, domain, tmp_path, bag, "--speed", "0.1")
    c = summary["comparison"]
    assert c["states"] == 3000 and c["answered"] >= 2850, c
    assert 2.9 <= summary["wall_s"] <= 6.0, summary["wall_s"]
    assert sum(r["yield_force_n"] != "" for r in rows) == c["answered"]
