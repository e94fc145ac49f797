"""The plant's parameters that shape what the node does rather than the physics, each proven by
what it changes: the /clock schedule (publish_clock, clock_period), the CSV's rows
(record_period), the files (output_dir), the loop thread's scheduling (realtime_scheduling), when
a run starts (startup_timeout, discovery_settle), how long lockstep waits (lockstep_timeout) and
how long a new controller is held off (controller_rebind_after). The physics parameters:
seat_plant_node/src/settings.rs; the fail-safe ones (command_timeout, fallback_yield_force,
max_fallback_share) over the loop in memory there too; publish_sensors in test_sensors.py,
controller_writer in tests/driver/test_rogue_writers.py, exit_after_run in every run here.
A passive-MR seat needs no controller, so most runs are 0.05 s of sim time."""
import signal
import time

from rosbags.rosbag2 import Reader

from testlib import p, run_plant

SHORT = dict(suspension="passive-mr", run_duration=0.05)


def counts(bag):
    with Reader(bag) as r:
        return {c.topic: c.msgcount for c in r.connections}


def run(launch, out, **kw):
    _, rep = run_plant(launch, *p(**SHORT, output_dir=out, **kw))
    return rep


def test_the_clock_schedule_follows_publish_clock_and_clock_period(launch, tmp_path):
    run(launch, tmp_path / "every")
    run(launch, tmp_path / "decimated", clock_period=0.01)
    run(launch, tmp_path / "none", publish_clock=False)
    # 500 periods of 0.1 ms: a /clock with every state, then one per 10 ms of sim time, then none.
    every, decimated, none = (counts(tmp_path / d / "passive-mr") for d in ("every", "decimated", "none"))
    assert (every["/clock"], decimated["/clock"]) == (500, 5), (every, decimated)
    assert "/clock" not in none and none["/seat/state"] == 500, none


def test_record_period_decimates_the_csv_and_output_dir_places_the_files(launch, tmp_path):
    run(launch, tmp_path / "all")
    run(launch, tmp_path / "ms", record_period=0.001)
    rows = {d: len((tmp_path / d / "passive-mr.csv").read_text().splitlines()) - 1 for d in ("all", "ms")}
    # Every physics step (0..0.05 s at 0.1 ms, both ends) against one row per ms of sim time.
    assert rows == {"all": 501, "ms": 51}, rows
    # The bag keeps every message whatever the CSV's period; each run's files are in its own
    # output_dir and nowhere else under the test's directory.
    assert counts(tmp_path / "ms" / "passive-mr")["/seat/state"] == 500
    assert sorted(f.name for f in tmp_path.glob("*/passive-mr.csv")) == ["passive-mr.csv"] * 2
    assert not list(tmp_path.glob("*.csv")) and not list(tmp_path.glob("*.mcap"))


def test_realtime_scheduling_is_asked_for_or_not(launch, tmp_path):
    modes = {}
    for flag in (True, False):
        _, rep = run_plant(launch, *p(**SHORT, mode="realtime", realtime_scheduling=flag))
        modes[flag] = rep["timing"]["scheduling"]
    print(f"scheduling: {modes}")
    asked, not_asked = modes[True]["class"], modes[False]["class"]
    assert asked == "SCHED_FIFO 50" or asked.startswith("SCHED_OTHER (SCHED_FIFO 50 refused: "), modes
    assert not_asked.startswith("SCHED_OTHER") and "refused" not in not_asked, modes


def log_gap(plant, first, then):
    """Seconds between the plant's log lines containing `first` and `then` (their rcl stamps)."""
    stamp = {}
    for line in plant.stderr().splitlines():
        for key in (first, then):
            if key in line and key not in stamp:
                stamp[key] = float(line.split("] [", 2)[1])
    return stamp[then] - stamp[first]


def test_startup_timeout_is_how_long_a_run_waits_for_its_controller(launch, tmp_path):
    # No controller: the run starts once startup_timeout has passed since the node came up
    # (with a warning), whatever the timeout; 0.5 s of slack for this shared machine.
    gaps = {}
    for timeout in (0.3, 2.0):
        plant, _ = run_plant(launch, *p(run_duration=0.05, lockstep_timeout=0.0005, startup_timeout=timeout), expect_rc=1)
        gaps[timeout] = log_gap(plant, "seat_plant_node up", "no controller matched within startup_timeout")
    print(f"up -> run without a controller: {gaps}")
    for timeout, gap in gaps.items():
        assert timeout <= gap < timeout + 0.5, gaps


def test_discovery_settle_delays_the_first_state_after_the_controller_matched(launch, tmp_path):
    # With a controller: the run starts discovery_settle after both directions matched.
    gaps = {}
    for settle in (0.0, 1.5):
        plant, rep = run_plant(launch, *p(run_duration=0.05, discovery_settle=settle), controller=[])
        assert rep["counters"]["commands_missing"] == 0, rep["counters"]
        gaps[settle] = log_gap(plant, "seat_plant_node up", "run: semi-active")
    print(f"up -> run with a controller: {gaps}")
    # Matching takes 0.1-0.5 s here, the same for both: the difference is the settle.
    assert gaps[1.5] >= 1.5 and 1.0 <= gaps[1.5] - gaps[0.0] < 2.0, gaps


def test_lockstep_timeout_is_how_long_a_state_waits_before_the_fail_safe(launch, tmp_path):
    # No controller: state 0 waits lockstep_timeout for its answer, then the run is on the
    # fail-safe and each later state waits FALLBACK_WAIT (1 ms, seat_loop's lockstep.rs) for a
    # returning controller. So the run's wall time grows by the timeout's difference: 1 ms
    # against 1 s here, 0.999 s apart (±0.25 s for this shared machine).
    walls = {}
    for timeout in (0.001, 1.0):
        _, rep = run_plant(launch, *p(run_duration=0.05, lockstep_timeout=timeout, startup_timeout=0.1), expect_rc=1)
        assert rep["counters"]["fallback_periods"] == 500 and rep["counters"]["fallback_activations"] == 1, rep["counters"]
        walls[timeout] = rep["wall_time_s"]
    print(f"lockstep wall time without a controller: {walls}")
    assert 0.75 <= walls[1.0] - walls[0.001] < 1.25, walls


def test_controller_rebind_after_holds_a_new_controller_off_that_long(launch, tmp_path):
    # Real time: the controller is killed 20 ms into a 4 s run and a new one started at once. The
    # plant obeys the new writer only once the bound one has been silent controller_rebind_after,
    # so the run stays on the fail-safe at least that long (from ~20 ms), and a short rebind lets
    # the new controller close the loop well before a long one does.
    periods = {}
    for rebind in (0.3, 2.5):
        ctrl = launch("controller")
        ctrl.wait_event("start", 15)
        plant = launch("plant", *p(mode="realtime", run_duration=4.0, realtime_period=0.001, exit_after_run=True,
                                   max_fallback_share=1.0, controller_rebind_after=rebind))
        assert plant.wait_event("clock_started", 15)["state_0_answered"], plant.stderr_tail()
        time.sleep(0.02)
        ctrl.signal(signal.SIGKILL)
        assert ctrl.wait(5) == -signal.SIGKILL
        again = launch("controller", name=f"controller-after-{rebind}")
        again.wait_event("start", 15)
        assert plant.wait(30) == 0, plant.stderr_tail()
        rep = plant.wait_event("report", 1)
        again.stop()
        assert rep["fallback_active_at_end"] is False, rep["counters"]
        periods[rebind] = rep["counters"]["fallback_periods"]
    print(f"fallback periods (1 ms each) by controller_rebind_after: {periods}")
    assert periods[2.5] >= 2450 and periods[0.3] <= periods[2.5] - 1000, periods
