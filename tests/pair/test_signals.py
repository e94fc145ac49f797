"""(g) SIGTERM/SIGINT end both nodes with exit code 0; SIGTERM during a long lockstep run makes
the plant report what it has (interrupted: true) and exit 0."""
import signal
import time

import pytest

from testlib import p


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_idle_plant_exits_0(launch, sig):
    plant = launch("plant", *p(autostart=False))
    start = plant.wait_event("start", 15)
    assert start["node"] == "/seat_plant_node"
    time.sleep(0.3)
    assert plant.proc.poll() is None, "an idle plant (autostart false) must keep running"
    plant.signal(sig)
    assert plant.wait(10) == 0, plant.stderr_tail()
    assert not plant.events("report"), "autostart false: no run, no report"
    assert "Cannot remove" not in plant.stderr(), "unclean DDS shutdown"


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_controller_exits_0(launch, sig):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    time.sleep(0.3)
    ctrl.signal(sig)
    assert ctrl.wait(10) == 0, ctrl.stderr_tail()
    ex = ctrl.wait_event("exit", 1)
    assert ex["signal"] == {signal.SIGTERM: "Terminate", signal.SIGINT: "Interrupt"}[sig], ex
    assert ex["counters"]["states_received"] == 0
    assert "Cannot remove" not in ctrl.stderr(), "unclean DDS shutdown"


def test_sigterm_during_long_lockstep_run_reports_interrupted(launch):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    # 100 s of sim time in lockstep = 10^6 round trips: far longer than the test waits.
    plant = launch("plant", *p(run_duration=100.0, exit_after_run=False))
    plant.wait_event("start", 15)
    assert plant.wait_event("run", 15)["mode"] == "lockstep"
    time.sleep(0.5)
    t = time.monotonic()
    plant.stop(timeout=10)
    stopped_in = time.monotonic() - t
    rep = plant.wait_event("report", 0)
    c = rep["counters"]
    print(f"\ninterrupted run: sim_time {rep['sim_time_s']} s, counters {c}, stopped in {stopped_in:.2f} s")
    assert rep["interrupted"] is True
    assert 0 < rep["sim_time_s"] < 100.0
    assert c["states_published"] > 100 and c["commands_missing"] == 0, c
    # The measures of what was run are still there (the crash is over by 0.15 s of sim time).
    assert rep["forces_kN"]["pelvis"] > 1.0 and rep["hic15"] > 0
    assert stopped_in < 5.0
    ctrl.stop()
