"""A stopped and resumed process (SIGSTOP/SIGCONT: a debugger attach, Ctrl-Z and `fg`) keeps
its DDS, and the loop closes again once it answers: the fail-safe covers the stall and only the
stall. Without the vendored rustdds fix (third_party/PATCHES.md, 1) the resumed process's DDS
event loop has ended on EINTR: it stays up, deaf and mute, and the plant runs to the end on
the fail-safe."""
import signal
import time

import pytest

from testlib import check_counter_identities, offline_shock, p

FORCES = ["pelvis", "upper_torso_compression", "viscera"]


def deviation(rep):
    """What the stall did to the occupant: relative change of the peak forces vs the undisturbed run."""
    lock = offline_shock(6.71, "semi-active")
    return {f: round(rep["forces_kN"][f] / lock["forces_kN"][f] - 1, 4) for f in FORCES}


def stall(node, seconds):
    node.signal(signal.SIGSTOP)
    time.sleep(seconds)
    node.signal(signal.SIGCONT)


def start_pair(launch, *plant_args):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    # The stalls are the point here: a long fail-safe share must not fail the run.
    plant = launch("plant", *plant_args, *p(exit_after_run=True, max_fallback_share=1.0))
    plant.wait_event("start", 15)
    return ctrl, plant


def finish(ctrl, plant):
    assert plant.wait(60) == 0, plant.stderr_tail()
    rep = plant.wait_event("report", 1)
    ctrl.stop()
    return rep, ctrl.wait_event("exit", 1)


@pytest.mark.parametrize("who,seconds", [("controller", 0.1), ("controller", 1.0), ("plant", 0.1), ("plant", 1.0)])
def test_lockstep_recovers_after_a_stall(launch, who, seconds):
    # 0.6 s of sim time = 6000 lockstep periods (~1-2 s of wall clock before any stall).
    ctrl, plant = start_pair(launch, *p(run_duration=0.6, lockstep_timeout=0.05))
    assert plant.wait_event("run", 15)["mode"] == "lockstep"
    time.sleep(0.2)
    stall(ctrl if who == "controller" else plant, seconds)
    rep, ctrl_exit = finish(ctrl, plant)
    c = rep["counters"]
    print(f"\n{who} stopped {seconds} s: counters {c}, fallback {rep['fallback_times']['events'][:3]}, "
          f"forces vs undisturbed {deviation(rep)}")
    check_counter_identities(c, fallback=True)
    assert c["states_published"] == 6000, c
    # The fail-safe covered the stall and only the stall, judged by the plant's own counters:
    # a stalled controller opens exactly one fallback window, which lasts the stall less the
    # 50 ms lockstep_timeout at one period per <= 1 ms wait while on the fallback (the plant
    # waits up to 1 ms a period for a controller that comes back; measured 1.07 ms quiet, 1.56 ms
    # with a release build running beside the suite on the 2 cores): between (S - 0.05 s) / 2.5 ms
    # and (S + 0.05 s) / 1 ms periods. A stalled plant needs none: sim time stops with it, and
    # the wait in flight does not count the time its own thread was stopped (seat_loop::OWN_STALL;
    # before that rule, the period in flight fell back, and a slow catch-up made it 2).
    if who == "controller":
        assert c["fallback_activations"] == 1 and len(rep["fallback_times"]["events"]) == 1, rep["fallback_times"]
        assert (seconds - 0.05) / 2.5e-3 <= c["fallback_periods"] <= (seconds + 0.05) / 1e-3, c
    else:
        assert c["fallback_activations"] == 0 and c["fallback_periods"] == 0, c
    # The loop closed again: the run did not end on the fail-safe, and most periods were answered.
    assert rep["fallback_active_at_end"] is False, c
    assert c["commands_missing"] < 0.5 * c["states_published"], c
    # The controller kept answering after it (or the plant) came back.
    assert ctrl_exit["counters"]["commands_sent"] > 0.5 * c["states_published"], ctrl_exit


def test_realtime_recovers_after_a_controller_stall(launch):
    ctrl, plant = start_pair(launch, *p(mode="realtime", run_duration=2.0, realtime_period=0.001, command_timeout=0.02))
    assert plant.wait_event("clock_started", 15)["state_0_answered"], plant.stderr_tail()
    time.sleep(0.3)
    stall(ctrl, 0.3)
    rep, _ = finish(ctrl, plant)
    c, events = rep["counters"], rep["fallback_times"]["events"]
    print(f"\ncontroller stopped 0.3 s in real time: counters {c}, fallback events {events[:3]}")
    assert c["fallback_activations"] >= 1 and events, c
    assert rep["fallback_active_at_end"] is False, c
    # About 300 of 2000 periods without an answer (the stall), not the 1700 left after it.
    assert c["commands_missing"] < 1000, c
