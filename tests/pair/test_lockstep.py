"""(a) a lockstep run through DDS equals the offline engine; (b) it is bit-for-bit reproducible."""
import pytest

from testlib import SUSPENSIONS, base_env, check_counter_identities, compare_measures, offline_shock, p, run_plant

V0 = 6.71


@pytest.mark.parametrize("suspension", SUSPENSIONS)
def test_lockstep_equals_offline(launch, suspension, tmp_path):
    controlled = suspension == "semi-active"
    plant, rep = run_plant(launch, *p(suspension=suspension, sink_rate=V0, output_dir=tmp_path),
                           controller=[] if controlled else None)
    assert rep["mode"] == "lockstep" and rep["control_period"] == 1e-4 and rep["suspension"] == suspension
    assert rep["interrupted"] is False and rep["sim_time_s"] == pytest.approx(0.3, abs=1e-12)

    bad, n = compare_measures(rep, offline_shock(V0, suspension), rel=1e-9)
    assert n >= 40, f"compared only {n} values"
    assert not bad, f"{suspension}: {len(bad)} of {n} measures differ from seat-testbed shock:\n" + "\n".join(bad)

    c = rep["counters"]
    assert c["states_published"] == 3000, c
    assert c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    assert rep["fallback_active_at_end"] is False
    check_counter_identities(c, fallback=False, controlled=controlled)
    if controlled:
        assert c["commands_received"] >= 3000 and c["commands_rejected"] == 0, c
        ctrl = plant.controller["counters"]
        assert ctrl["runs_started"] == 1 and ctrl["commands_sent"] == 3000, ctrl
        # Self-supervision: the plant saw its one controller both ways, from start to end.
        peers = rep["peers"]
        assert peers["command_publishers_at_start"] == peers["command_publishers_at_end"] == 1, peers
        assert peers["state_subscribers_at_start"] >= 1 and not peers["controller_lost_at_s"], peers
    else:
        # A passive seat needs no controller: nothing received, and it did not wait for one
        # (startup_timeout is 10 s by default; a 0.3 s lockstep run takes about 1 s).
        assert c["commands_received"] == 0, c
        assert plant.elapsed() < 5.0, f"passive run took {plant.elapsed():.1f} s: did it wait for a controller?"
    for f in (f"{suspension}.csv", f"{suspension}.mcap", f"{suspension}_report.json"):
        assert (tmp_path / f).stat().st_size > 0, f


def test_lockstep_is_bit_for_bit_reproducible(launch, tmp_path):
    # One controller serves both runs (it restarts its lag at each run's seq 0).
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    csvs = []
    for i in range(2):
        out = tmp_path / f"run{i}"
        plant = launch("plant", *p(output_dir=out, exit_after_run=True))
        assert plant.wait(30) == 0, plant.stderr_tail()
        rep = plant.wait_event("report", 1)
        assert rep["counters"]["commands_missing"] == 0, rep["counters"]
        csvs.append((out / "semi-active.csv").read_bytes())
    ctrl.stop()
    ex = ctrl.wait_event("exit", 1)
    assert ex["counters"]["runs_started"] == 2
    # Answered on the DDS receive thread (the data-available listener), all but each run's first
    # state (a new plant writer: bound by the node's task) and its re-sends while it is bound (7
    # for the two runs, measured); none left for the task's 200 ms look (at most a rare one it
    # took just as it arrived); no command waited for room.
    paths = ex["paths"]
    assert paths["answered_on_receive"] >= 5990 and paths["handed_to_task"] <= 20, paths
    assert paths["found_waiting"] <= 2 and paths["commands_deferred"] == 0, paths
    assert len(csvs[0]) > 100_000 and csvs[0].count(b"\n") == 3002  # header + 3001 samples
    assert csvs[0] == csvs[1], "two lockstep semi-active runs wrote different CSVs"


def test_recording_is_a_rosbag2_bag(launch, tmp_path):
    # output_dir/<suspension>/ is a rosbag2 directory (metadata.yaml + the MCAP), read here by
    # `rosbags`, an implementation of rosbag2's reader that shares no code with ours; the CSV
    # is decimated by record_period while the bag keeps every message.
    from rosbags.rosbag2 import Reader
    plant, rep = run_plant(launch, *p(output_dir=tmp_path, record_period=0.001), controller=[])
    bag = tmp_path / "semi-active"
    with Reader(bag) as r:
        got = {c.topic: (c.msgtype, c.msgcount) for c in r.connections}
        n = sum(1 for _ in r.messages())
        duration = r.duration
    print(f"\nbag {bag}: {got}, {n} messages, {duration} ns")
    assert got["/seat/state"] == ("seat_msgs/msg/SeatState", 3000), got
    assert got["/seat/body_accelerations"] == ("seat_msgs/msg/BodyAccelerations", 3000), got
    assert got["/clock"] == ("rosgraph_msgs/msg/Clock", 3000), got
    assert got["/seat/yield_force_command"][1] >= 3000 and got["/seat/injury_assessment"][1] == 1, got
    assert n == sum(c for _, c in got.values())
    # Sim-time stamps: the bag spans the run (0 .. 0.3 s, inclusive of the last state at 0.2999 s).
    assert 0.299e9 <= duration <= 0.3001e9 + 1, duration
    # The old place still opens the same MCAP.
    assert (tmp_path / "semi-active.mcap").resolve() == (bag / "semi-active_0.mcap").resolve()
    # 0.3 s at 1 ms: 301 rows (+ header), not 3001.
    assert (tmp_path / "semi-active.csv").read_text().count("\n") == 302


@pytest.mark.parametrize("level", [None, "warn"])
def test_a_clean_run_logs_no_warning_or_error(launch, domain, level):
    # The console as rcl prints it ([LEVEL] [time] [logger]: text); RustDDS and ros2-client at
    # WARN unless --log-level says otherwise; with --log-level warn a clean run prints nothing.
    # As on a machine with no ROS 2 sourced: no ROS_DISTRO, no RUST_LOG (vendored fixes: RustDDS
    # warned about every datagram over 1500 bytes, ros2-client about an unset ROS_DISTRO).
    args = ["--log-level", level] if level else []
    env = {k: v for k, v in base_env(domain).items() if k not in ("ROS_DISTRO", "RUST_LOG")}
    ctrl = launch("controller", *args, env=env)
    ctrl.wait_event("start", 15)
    plant = launch("plant", *args, *p(exit_after_run=True, publish_sensors=True), env=env)
    assert plant.wait(60) == 0, plant.stderr_tail()
    ctrl.stop()
    for who, n in (("plant", plant), ("controller", ctrl)):
        log = n.stderr()
        bad = [line for line in log.splitlines() if line.startswith(("[WARN]", "[ERROR]")) or " WARN " in line or " ERROR " in line]
        assert not bad, f"{who}: {bad[:5]}"
        if level == "warn":
            assert log.strip() == "", f"{who} printed with --log-level warn: {log[:500]}"
        else:
            first = log.splitlines()[0]
            assert first.startswith("[INFO] [") and "]: " in first, first
    # The run is announced both ways: the JSON event (what tests and scripts wait on) and one
    # rosout INFO line naming the suspension and the scenario (for whoever reads the console).
    run = plant.wait_event("run", 0)
    assert run == {"event": "run", "suspension": "semi-active", "scenario": "crash", "mode": "lockstep",
                   "control_period": 1e-4, "time_step": 1e-4}, run
    if level is None:
        said = [line for line in plant.stderr().splitlines()
                if line.startswith("[INFO]") and f"[seat_plant_node]: run: {run['suspension']} {run['scenario']}" in line]
        assert len(said) == 1, plant.stderr_tail()
