"""`<plant>/run` (seat_msgs/action/Run) over DDS with the action's own wire types, as rclpy's
ActionClient and `ros2 action send_goal` speak it: a goal with overrides runs with them (the
node's parameters untouched), feedback comes at ~20 Hz while it runs, the result is the run's
InjuryAssessment; a goal out of range or while a run goes is rejected; a cancel stops the run
and ends the goal as cancelled."""
import time

import pytest

import seat_driver
from seat_driver import launch, ros_types_available

pytestmark = pytest.mark.skipif(not ros_types_available() or seat_driver.backend_name() != "cyclonedds",
                                reason="the action client is written over the cyclonedds backend")

PLANT = "/seat_plant_node"
G = 9.80665
FEEDBACK_PERIOD = 0.05  # s of wall time (seat_plant_node/src/action.rs)


@pytest.fixture
def client(domain):
    from seat_driver.cyclone_backend import CycloneDriver
    from seat_driver.action_client import RunActionClient
    d = CycloneDriver(domain)
    yield d, RunActionClient(d.dp, PLANT)
    d.close()


def wait_feedback(c, goal_id, timeout):
    end, got = time.monotonic() + timeout, []
    while not got and time.monotonic() < end:
        got = c.feedback_of(goal_id)
        time.sleep(0.02)
    return got


def test_a_goal_runs_with_its_overrides_and_reports_feedback_and_result(procs, domain, client):
    from seat_driver import ros_types as rt
    d, c = client
    plant = procs(launch.plant, domain, "autostart:=false")
    procs(launch.controller, domain)
    c.wait_matched()
    goal_id, r = c.send_goal(rt.RunGoal(suspension="semi-active", sink_rate=8.0, run_duration=1.0))
    assert r is not None and r.accepted, r
    res = c.get_result(goal_id, timeout=60)
    assert res is not None, "no result"
    rep = plant.wait_event("report", 10)
    feedback = c.feedback_of(goal_id)
    assert res.status == rt.STATUS_SUCCEEDED and res.result.message == "", (res.status, res.result.message)
    a = res.result.assessment
    # The overrides drove the run; the node's own parameters did not change.
    assert (a.suspension, a.sink_rate, a.shock_duration) == ("semi-active", 8.0, 0.03), a
    assert (rep["sink_rate"], rep["sim_time_s"]) == (8.0, pytest.approx(1.0, abs=2e-4)), rep["sim_time_s"]
    assert d.get_parameters(PLANT, ["sink_rate", "run_duration"]) == [6.71, 0.3]
    # Feedback every 50 ms of the run's wall time (±50%: the tokio interval against a loaded
    # machine), in order, its peak never falling, ending at the assessment's seat peak.
    expected = rep["wall_time_s"] / FEEDBACK_PERIOD
    assert 0.5 * expected <= len(feedback) <= 1.5 * expected + 2, (len(feedback), rep["wall_time_s"])
    times = [f.sim_time for f in feedback]
    assert times == sorted(times) and 0.0 <= times[0] and times[-1] <= 1.0 + 1e-9, times
    peaks = [f.peak_seat_deceleration for f in feedback]
    assert peaks == sorted(peaks), peaks
    # The seat peaks ~60 ms into the pulse: every feedback after 0.2 s of sim time holds it. The
    # feedback's peak is over the published states, the report's (in g) over the engine's own
    # samples: 0.002% apart measured, so within 0.1% (a wrong sign or unit is 100% or 10x off).
    late = [f for f in feedback if f.sim_time > 0.2]
    assert late, times
    assert late[-1].peak_seat_deceleration == pytest.approx(a.seat.peak_deceleration * G, rel=1e-3)
    assert all(abs(f.stroke) < 0.2 for f in feedback), [f.stroke for f in feedback]
    assert max(f.stroke for f in feedback) > 0.0
    assert c.statuses_of(goal_id)[-1:] == [rt.STATUS_SUCCEEDED]


def test_a_goal_out_of_range_or_while_a_run_goes_is_rejected(procs, domain, client):
    from seat_driver import ros_types as rt
    d, c = client
    plant = procs(launch.plant, domain, "autostart:=false")
    procs(launch.controller, domain)
    c.wait_matched()
    _, r = c.send_goal(rt.RunGoal(sink_rate=-1.0))
    assert r is not None and not r.accepted, r
    plant.wait_stderr("run goal rejected", 5)
    line = [ln for ln in plant.stderr().splitlines() if "run goal rejected" in ln][-1]
    assert "sink_rate" in line and "(0, 100]" in line, line
    _, r = c.send_goal(rt.RunGoal(suspension="bungee"))
    assert r is not None and not r.accepted, r
    # A run in progress (started by the Trigger's sibling, the parameter): refused, not queued.
    assert d.set_parameters(PLANT, {"run_duration": 3.0, "start_run": True}) == [(True, ""), (True, "")]
    assert plant.wait_event("run", 15)
    _, r = c.send_goal(rt.RunGoal())
    assert r is not None and not r.accepted, r
    time.sleep(0.2)
    line = [ln for ln in plant.stderr().splitlines() if "run goal rejected" in ln][-1]
    assert "a run is in progress" in line, line
    plant.wait_event("report", 60)
    # Idle again (the run ends ~100 ms after its report line: the assessment's grace): accepted.
    time.sleep(0.5)
    goal_id, r = c.send_goal(rt.RunGoal(run_duration=0.05))
    assert r is not None and r.accepted, r
    res = c.get_result(goal_id, timeout=30)
    assert res is not None and res.status == rt.STATUS_SUCCEEDED, res


def test_a_cancel_stops_the_run_and_ends_the_goal_cancelled(procs, domain, client):
    from seat_driver import ros_types as rt
    d, c = client
    plant = procs(launch.plant, domain, "autostart:=false")
    procs(launch.controller, domain)
    c.wait_matched()
    goal_id, r = c.send_goal(rt.RunGoal(run_duration=60.0))
    assert r is not None and r.accepted, r
    assert wait_feedback(c, goal_id, 20), "no feedback before the cancel"
    cr = c.cancel(goal_id)
    assert cr is not None and cr.return_code == 0, cr
    assert [list(g.goal_id.uuid) for g in cr.goals_canceling] == [list(goal_id.uuid)], cr
    res = c.get_result(goal_id, timeout=30)
    assert res is not None and res.status == rt.STATUS_CANCELED, res
    rep = plant.wait_event("report", 10)
    assert rep["interrupted"] and rep["complete"], rep
    stamp = res.result.assessment.header.stamp
    at = stamp.sec + stamp.nanosec * 1e-9
    # Stopped at the period it was asked to (the report's sim time), well before its 60 s.
    assert at == pytest.approx(rep["sim_time_s"], abs=1e-4) and 0.0 < at < 30.0, (at, rep["sim_time_s"])
    assert res.result.message.startswith("cancelled at sim time"), res.result.message
    assert c.statuses_of(goal_id)[-1:] == [rt.STATUS_CANCELED]
    # A cancel of no running goal is refused (ERROR_REJECTED = 1); the node takes the next goal.
    cr = c.cancel(goal_id)
    assert cr is not None and cr.return_code == 1 and cr.goals_canceling == [], cr
    goal2, r = c.send_goal(rt.RunGoal(run_duration=0.05))
    assert r is not None and r.accepted, r
    res = c.get_result(goal2, timeout=30)
    assert res is not None and res.status == rt.STATUS_SUCCEEDED, res
    assert plant.stop() == 0
