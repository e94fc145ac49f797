"""(c) a 1 kHz real-time run completes and reports consistent counters; (d) the fail-safe: the
controller SIGKILLed mid-crash makes the plant fall back within command_timeout."""
import signal
import time

import pytest

from pairlib import check_counter_identities, offline_shock, p, run_plant

FORCES = ["pelvis", "upper_torso_compression", "viscera"]


def test_realtime_1khz_run(launch):
    plant, rep = run_plant(launch, *p(mode="realtime", run_duration=0.15, realtime_period=0.001), controller=[])
    c = rep["counters"]
    print(f"\nrealtime 1 kHz counters: {c}; wall {rep['wall_time_s']:.3f} s")
    assert rep["mode"] == "realtime" and rep["control_period"] == 0.001
    assert rep["interrupted"] is False
    assert c["states_published"] == 150, c  # run_duration / realtime_period
    assert rep["sim_time_s"] == pytest.approx(0.15, abs=1e-9)
    # Real time: 150 periods of 1 ms take >= 0.149 s of wall clock (and not many times more).
    assert 0.149 <= rep["wall_time_s"] < 1.0, rep["wall_time_s"]
    check_counter_identities(c, fallback=False)
    # Late and missing commands happen on a loaded 2-core machine (5-15% measured); they must be
    # counted, and the loop must still be mostly closed.
    assert c["commands_received"] > 0 and c["commands_rejected"] == 0, c
    assert c["commands_missing"] <= 0.5 * c["states_published"], c
    ctrl = plant.controller["counters"]
    assert ctrl["runs_started"] == 1 and 0 < ctrl["commands_sent"] <= 150, ctrl
    # The same crash as the lockstep run (0.1 ms control period), within 5 %.
    lock = offline_shock(6.71, "semi-active")
    for f in FORCES:
        assert rep["forces_kN"][f] == pytest.approx(lock["forces_kN"][f], rel=0.05), f
    assert rep["hic15"] == pytest.approx(lock["hic15"], rel=0.05)


def test_controller_killed_mid_crash_falls_back(launch):
    timeout, period = 0.02, 0.001
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    plant = launch("plant", *p(mode="realtime", run_duration=2.0, realtime_period=period,
                               command_timeout=timeout, exit_after_run=True))
    plant.wait_event("start", 15)
    # The run starts (after discovery and discovery_settle) when the plant logs "run: ...";
    # kill the controller ~60 ms into the crash (the pulse lasts 30 ms, the peaks come at 50-120 ms).
    plant.wait_stderr("run: semi-active crash Realtime", 15)
    time.sleep(0.06)
    ctrl.signal(signal.SIGKILL)
    assert ctrl.wait(5) == -signal.SIGKILL
    assert plant.wait(20) == 0, plant.stderr_tail()
    rep = plant.wait_event("report", 1)
    c, ft = rep["counters"], rep["fallback_times"]
    print(f"\nkilled mid-crash: counters {c}, fallback_times {ft}")
    assert c["states_published"] == 2000, c
    assert c["fallback_activations"] >= 1, c
    assert rep["fallback_active_at_end"] is True
    check_counter_identities(c, fallback=False)
    last, first = ft["last_valid_before_fallback_s"], ft["first_fallback_s"]
    assert last is not None and first is not None, ft
    # It was killed partway (not before the run, not at its end) ...
    assert 0.02 < last < 1.0, ft
    # ... and fell back within command_timeout (+ the period the check runs in, + one of slack).
    assert 0 < first - last <= timeout + 2 * period + 1e-9, ft
    # From then on every period used the fallback force.
    assert c["fallback_periods"] >= 2000 - round(first / period) - 1, c
    log = plant.stderr()
    assert "fail-safe" in log and "fallback_yield_force" in log, plant.stderr_tail()
