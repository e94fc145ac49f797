"""(c) a 1 kHz real-time run completes and reports consistent counters; (d) the fail-safe: the
controller SIGKILLed mid-crash makes the plant fall back within command_timeout."""
import signal
import time
from pathlib import Path

import pytest

from testlib import check_counter_identities, offline_shock, p, run_plant

FORCES = ["pelvis", "upper_torso_compression", "viscera"]
# The fail-safe seat offline: the passive-MR seat with a zero yield force (fallback_yield_force 0).
ZERO_YIELD_CONFIG = Path(__file__).with_name("zero_yield_force.toml")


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
    # The transport delay is in the physics: each answer took effect at the physics step after
    # it arrived, so the applied delay is its round trip rounded up to 0.1 ms (never less).
    t = rep["timing"]
    rt, applied, lateness = t["round_trip_s"], t["applied_delay_s"], t["tick_lateness_s"]
    print(f"round trip {rt}\napplied delay {applied}\ntick lateness {lateness}")
    assert rt["count"] == applied["count"] >= 100 and lateness["count"] == 150, t
    # The loop thread asked for SCHED_FIFO 50 and locked memory, and says what it got.
    sc = t["scheduling"]
    print(f"scheduling {sc}")
    assert sc["class"] == "SCHED_FIFO 50" or sc["class"].startswith("SCHED_OTHER (SCHED_FIFO 50 refused: "), sc
    assert sc["memory"] == "locked (on fault)" or sc["memory"].startswith("not locked: "), sc
    assert applied["median"] >= rt["median"] and applied["median"] - rt["median"] <= 1e-4 + 1e-9, t
    assert 0 < rt["median"] <= rt["p99"] <= rt["p999"] <= rt["max"], t
    # Late and missing commands happen on a loaded 2-core machine (5-15% measured); they must be
    # counted, and the loop must still be mostly closed.
    assert c["commands_received"] > 0 and c["commands_rejected"] == 0, c
    assert c["commands_missing"] <= 0.5 * c["states_published"], c
    ctrl = plant.controller["counters"]
    assert ctrl["runs_started"] == 1 and 0 < ctrl["commands_sent"] <= 150, ctrl
    # The same crash as the lockstep run (0.1 ms control period), told apart from the fail-safe
    # seat (F0 = fallback_yield_force = 0 throughout: the passive-MR seat at zero yield force,
    # offline; pelvis +23%, HIC15 +30%, upper torso +11%, viscera +5% against lockstep).
    lock = offline_shock(6.71, "semi-active")
    fallback = offline_shock(6.71, "passive-mr", "--config", str(ZERO_YIELD_CONFIG))
    measures = {f: (rep["forces_kN"][f], lock["forces_kN"][f], fallback["forces_kN"][f]) for f in FORCES}
    measures["hic15"] = (rep["hic15"], lock["hic15"], fallback["hic15"])
    # Closed: the watchdog never tripped. A missing command leaves the previous one held for a
    # period (zero-order hold): 27% missing on a loaded machine moved the forces by 0.5%.
    closed = c["fallback_activations"] == 0
    print(f"realtime / lockstep / fallback: {measures} (loop closed: {closed})")
    if closed:
        # The loop stayed closed (no fallback): within 5% of lockstep, and for the
        # measures the fail-safe moves by more than 10% (pelvis, HIC15), nearer lockstep than
        # the fail-safe seat (a plant ignoring its controller while counting no fallback fails).
        for f, (x, lk, fb) in measures.items():
            assert x == pytest.approx(lk, rel=0.05), f
            if abs(fb / lk - 1) > 0.10:
                assert abs(x - lk) < 0.5 * abs(fb - lk), (f, x, lk, fb)
    else:
        # A stall of this shared VM tripped the 20 ms watchdog mid-crash (F0 = 0 for a while):
        # every measure between the closed loop and the fail-safe seat (5% margin), and the
        # fallback is in the counters.
        assert c["fallback_periods"] > 0, c
        for f, (x, lk, fb) in measures.items():
            assert 0.95 * min(lk, fb) <= x <= 1.05 * max(lk, fb), (f, x, lk, fb)


# Scheduling slack of this shared 2-core VM for wall-clock bounds, s.
SLACK = 0.025


def log_time(stderr, text, last=False):
    """Wall-clock time (epoch s) of the first (or last) stderr log line containing text (rcl's
    `[LEVEL] [seconds.nanoseconds] [logger]: text`)."""
    lines = stderr.splitlines()
    for line in (reversed(lines) if last else lines):
        if text in line:
            return float(line.split("] [", 2)[1])
    raise AssertionError(f"no log line with {text!r}")


def start_realtime_pair(launch, timeout, period, duration=2.0):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    plant = launch("plant", *p(mode="realtime", run_duration=duration, realtime_period=period,
                               command_timeout=timeout, exit_after_run=True, max_fallback_share=1.0))
    plant.wait_event("start", 15)
    # The run starts (after discovery and discovery_settle) with the plant's "run" event; its
    # clock starts once the controller has answered state 0 (the start-up handshake): the
    # "clock_started" event.
    run = plant.wait_event("run", 15)
    assert run["mode"] == "realtime" and run["control_period"] == period, run
    assert plant.wait_event("clock_started", 15)["state_0_answered"], plant.stderr_tail()
    return ctrl, plant


def finish_killed_run(ctrl, plant, n_states):
    assert ctrl.wait(5) == -signal.SIGKILL
    assert plant.wait(20) == 0, plant.stderr_tail()
    rep = plant.wait_event("report", 1)
    c, ft = rep["counters"], rep["fallback_times"]
    print(f"\nkilled mid-crash: counters {c}, fallback_times {ft}")
    assert c["states_published"] == n_states, c
    assert c["fallback_activations"] >= 1, c
    assert rep["fallback_active_at_end"] is True
    check_counter_identities(c, fallback=False)
    # The fail-safe may also have tripped earlier (a start-up stall of the loaded machine, before
    # any command arrived); the kill is the last activation, and it has a valid command before it.
    assert ft["events"] and len(ft["events"]) == c["fallback_activations"], ft
    last = ft["events"][-1]
    assert last["last_valid_s"] is not None and last["at_s"] is not None, ft
    return rep


def test_controller_killed_mid_crash_falls_back(launch):
    timeout, period = 0.02, 0.001
    ctrl, plant = start_realtime_pair(launch, timeout, period)
    # Kill the controller ~60 ms into the crash (the pulse lasts 30 ms, the peaks come at 50-120 ms).
    time.sleep(0.06)
    killed_at = time.time()
    ctrl.signal(signal.SIGKILL)
    rep = finish_killed_run(ctrl, plant, 2000)
    c, ft = rep["counters"], rep["fallback_times"]
    last = ft["events"][-1]
    # It was killed partway (not before the run, not at its end), and stayed on fallback: every
    # period after the last activation used the fallback force.
    assert 0.02 < last["last_valid_s"] < 1.0, ft
    assert c["fallback_periods"] >= 2000 - round(last["at_s"] / period) - 1, c
    log = plant.stderr()
    assert "fail-safe" in log and "fallback_yield_force" in log, plant.stderr_tail()
    # The fail-safe is a wall-clock watchdog: it engaged command_timeout after the last valid
    # command, which came at or before the kill (a stalled period can make it several ms
    # before), checked once per period. SLACK: this shared 2-core VM stalls a process for up to
    # ~20 ms now and then (measured overruns); a broken watchdog (none, or 100 ms late) still fails.
    latency = log_time(log, "fail-safe", last=True) - killed_at
    print(f"fail-safe engaged {latency * 1e3:.1f} ms (wall clock) after SIGKILL; "
          f"sim-time gap {1e3 * (last['at_s'] - last['last_valid_s']):.1f} ms, "
          f"overruns {c['overruns']}")
    # Upper bound only: if the controller had already gone quiet (stalled) just before the kill,
    # the watchdog rightly engaged a little before it (seen: 0.2 ms before); the report's
    # wall_latency_s below is the watchdog's own, exact measure.
    assert latency <= timeout + 2 * period + SLACK, latency
    # The report's own measure of the watchdog, on the wall clock it runs on: from the last
    # valid command to the first fallback period, at most command_timeout plus one period
    # (plus the same scheduling slack).
    wall = last["wall_latency_s"]
    assert wall is not None and timeout <= wall <= timeout + period + SLACK, ft
    # In sim time the gap is larger after an overrun: the loop then integrates the missed
    # periods back to back to keep sim time = wall time on average (printed, not asserted).
    gap = last["at_s"] - last["last_valid_s"]
    assert gap > 0, ft


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        return int(next(line for line in f if line.startswith("VmRSS:")).split()[1])


def test_memory_stays_flat_in_a_long_realtime_run(launch, tmp_path):
    # 8 s at 1 kHz, recorded (CSV + MCAP streamed): the plant keeps no history (Recording::Stream,
    # measures computed as the steps come), so its resident memory after the start-up transient
    # does not grow with the run. Before: 1.9 MB per second (25 f64 per 0.1 ms step kept).
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    plant = launch("plant", *p(mode="realtime", run_duration=8.0, realtime_period=0.001, output_dir=tmp_path,
                               exit_after_run=True))
    assert plant.wait_event("clock_started", 15)["state_0_answered"], plant.stderr_tail()
    time.sleep(1.5)
    early = rss_kib(plant.proc.pid)
    time.sleep(5.0)
    late = rss_kib(plant.proc.pid)
    assert plant.wait(30) == 0, plant.stderr_tail()
    rep = plant.wait_event("report", 1)
    ctrl.stop()
    growth_mb_s = (late - early) / 1024 / 5.0
    print(f"\nplant RSS {early} KiB at 1.5 s -> {late} KiB at 6.5 s: {growth_mb_s:.3f} MB/s "
          f"(CSV {(tmp_path / 'semi-active.csv').stat().st_size / 1e6:.0f} MB on disk)")
    assert rep["counters"]["states_published"] == 8000, rep["counters"]
    # 80,000 CSV rows were written; in memory they would be 16 MB (25 f64 each). Allow 0.2 MB/s
    # (the per-period timing samples, 24 bytes a period until 2^14 are kept, and the MCAP
    # writer's chunk index, ~6 KB/s; tests/pair/test_soak.py judges a longer run).
    assert growth_mb_s < 0.2, (early, late)
    # The streamed measures are the run's: a complete report with a finite HIC.
    assert rep["complete"] is True and rep["hic15"] > 0
    # RUST_LOG=info (the tests' default) logs no line per sample: RustDDS logged every
    # wake-up byte its full socketpair refused ("PollEventSender.send: Resource temporarily
    # unavailable", ~1,900 lines/s from the controller; vendored rustdds fix 6).
    for node in (plant, ctrl):
        noise = node.stderr().count("PollEventSender.send")
        assert noise == 0, f"{node.name}: {noise} PollEventSender lines"
