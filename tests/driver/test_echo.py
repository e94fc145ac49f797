"""Echo: a Python listener (like `ros2 topic echo`) on the plant's streams and its crash report."""
import math
import time

from seat_driver import launch
from seat_driver.base import stamp_seconds
from seat_driver.compare import assert_flat_close, assessment_measures, measures

STATE_FIELDS = ("floor_position", "floor_velocity", "floor_acceleration", "seat_position",
                "seat_velocity", "seat_acceleration")
BODY_FIELDS = ("seat_acceleration", "pelvis_acceleration", "upper_torso_acceleration",
               "viscera_acceleration", "head_acceleration")


def unique_in_order(samples):
    """Samples with immediate re-sends (same seq) dropped: the plant re-sends an unanswered state."""
    out = []
    for s in samples:
        if out and out[-1].seq == s.seq:
            continue
        out.append(s)
    return out


def check_stream(samples, fields, n, period, max_lost=0):
    seqs = [s.seq for s in samples]
    if max_lost:
        # best effort at 1 kHz: a lost datagram is a documented possibility; order must hold.
        assert all(b > a for a, b in zip(seqs, seqs[1:])) and set(seqs) <= set(range(n)), seqs
        assert n - len(seqs) <= max_lost, f"{n - len(seqs)} of {n} samples lost"
    else:
        assert seqs == list(range(n)), f"seq not contiguous 0..{n - 1}: first gaps at " \
        f"{[i for i, (a, b) in enumerate(zip(seqs, seqs[1:])) if b != a + 1][:5]} ({len(seqs)} samples)"
    for s in samples:
        # Stamp t_k = k * period, quantised to ns like the nodes (round(t * 1e9)).
        assert s.header.stamp.sec * 10**9 + s.header.stamp.nanosec == round(s.seq * period * 1e9), s
        assert s.header.frame_id == "seat_base"
        bad = [f for f in fields if not math.isfinite(getattr(s, f))]
        assert not bad, f"seq {s.seq}: non-finite {bad}"
    stamps = [stamp_seconds(s.header) for s in samples]
    assert all(b > a for a, b in zip(stamps, stamps[1:])), "stamps must move forward"


def test_lockstep_streams_and_crash_report(procs, driver, domain):
    state = driver.subscription("/seat/state", "SeatState", depth=5000)
    body = driver.subscription("/seat/body_accelerations", "BodyAccelerations", depth=5000)
    report = driver.subscription("/seat/injury_assessment", "InjuryAssessment")
    procs(launch.controller, domain)
    plant = procs(launch.plant, domain)
    assert state.wait_matched(10) and body.wait_matched(10) and report.wait_matched(10)
    got_report, _ = report.take_until(lambda m: True, 30.0)
    assert got_report is not None, "no InjuryAssessment within 30 s"
    line = plant.wait_event("report", 5)
    time.sleep(0.2)
    states, bodies = unique_in_order(state.take()), unique_in_order(body.take())
    n = line["counters"]["states_published"]
    assert n == 3000
    check_stream(states, STATE_FIELDS, n, 1e-4)
    check_stream(bodies, BODY_FIELDS, n, 1e-4)
    # body accelerations: seat_acceleration equals the state's (same sample)
    assert all(b.seat_acceleration == s.seat_acceleration for s, b in zip(states, bodies))

    # The report agrees with the offline CLI for the same parameters to 1e-9 relative ...
    cli = launch.cli_shock(6.71, "semi-active")
    worst = assert_flat_close(assessment_measures(got_report), measures(cli), 1e-9,
                              "InjuryAssessment vs `seat-testbed shock --format json`")
    print(f"InjuryAssessment vs CLI: worst relative difference {worst:.3g}")
    # ... and with the plant's own report line; the header says what the run was.
    assert_flat_close(assessment_measures(got_report), measures(line), 1e-12, "InjuryAssessment vs report line")
    assert (got_report.suspension, got_report.sink_rate, got_report.shock_duration) == ("semi-active", 6.71, 0.03)
    assert got_report.commands_missing == 0 and got_report.fallback_activations == 0
    assert not got_report.fallback_active_at_end
    rows = {r["measure"]: r for r in line["injury"]}
    level = {"none": 0, "moderate": 1, "severe": 2}
    for field, name in (("pelvis_force", "pelvis"), ("upper_torso_compression", "upper_torso_compression"),
                        ("upper_torso_tension", "upper_torso_tension"), ("viscera_force", "viscera"),
                        ("hic15", "hic15")):
        m = getattr(got_report, field)
        assert (m.moderate, m.severe, m.level) == (rows[name]["moderate"], rows[name]["severe"],
                                                   level[rows[name]["level"]]), field

    # Latched (transient local, keep last 1): a subscriber that joins after the run gets it.
    late = driver.subscription("/seat/injury_assessment", "InjuryAssessment")
    again, all_late = late.take_until(lambda m: True, 5.0)
    assert again is not None, "a late subscriber did not get the latched InjuryAssessment"
    time.sleep(0.3)
    assert len(all_late) + len(late.take()) == 1
    assert assessment_measures(again) == assessment_measures(got_report) or \
        assert_flat_close(assessment_measures(again), assessment_measures(got_report), 0, "late copy")


def test_realtime_rate(procs, driver, domain):
    """Real-time mode: state and body accelerations at the documented 1 kHz (realtime_period)."""
    state = driver.subscription("/seat/state", "SeatState", depth=5000)
    body = driver.subscription("/seat/body_accelerations", "BodyAccelerations", depth=5000)
    ctl = procs(launch.controller, domain)
    plant = procs(launch.plant, domain, "mode:=realtime", "run_duration:=0.5")
    assert state.wait_matched(10)
    arrivals, states, bodies = [], [], []
    end = time.monotonic() + 30
    while time.monotonic() < end and not plant.events("report"):
        state.wait(0.002)
        now = time.monotonic()
        for s in state.take():
            # The first state is the start-up handshake, re-sent every 5 ms until answered.
            if states and states[-1].seq == s.seq:
                continue
            arrivals.append(now)
            states.append(s)
        bodies.extend(body.take())
    line = plant.wait_event("report", 5)
    time.sleep(0.1)
    states = unique_in_order(states + state.take())
    bodies = unique_in_order(bodies + body.take())
    n = line["counters"]["states_published"]
    assert n == 500, line["counters"]
    ctl.stop()
    ctl_got = ctl.wait_event("exit", 2)["counters"]["states_received"]
    # Best effort: samples the plant could not send on time (its real-time loop overran on a
    # loaded 2-core machine) are lost for every reader alike; the listener must see what the
    # Rust controller saw, in order, with exact stamps.
    check_stream(states, STATE_FIELDS, n, 1e-3, max_lost=n // 2)
    check_stream(bodies, BODY_FIELDS, n, 1e-3, max_lost=n // 2)
    assert len(states) >= ctl_got - 5, f"listener got {len(states)} states, the controller {ctl_got}"
    # Rate: samples arriving per wall second, from the least-squares slope of arrival time over
    # seq, after the start-up handshake (state 0 is re-sent every 5 ms until answered, before
    # the real-time clock starts) and over all states rather than the first and last, whose
    # Python arrival times carry this process's scheduling jitter (2 ms polls).
    pts = [(s.seq, t) for s, t in zip(states, arrivals) if s.seq >= 1]
    assert len(pts) >= 100, len(pts)
    ms, mt = sum(q for q, _ in pts) / len(pts), sum(t for _, t in pts) / len(pts)
    slope = sum((q - ms) * (t - mt) for q, t in pts) / sum((q - ms) ** 2 for q, _ in pts)
    rate = 1.0 / slope
    print(f"real time: {n - len(states)} states and {n - len(bodies)} body samples of {n} lost (best effort; the controller received {ctl_got}); "
          f"{len(arrivals)} states received at {rate:.0f} Hz (documented 1000 Hz), "
          f"plant overruns {line['counters']['overruns']}, missing commands {line['counters']['commands_missing']}")
    # The slope sees the pacing itself: 10% either way is a wrong rate, not jitter.
    assert 900 <= rate <= 1100, f"state rate {rate:.0f} Hz, documented 1000 Hz"
