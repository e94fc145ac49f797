"""Parameters through the standard rcl_interfaces services (rq/<node>/get_parametersRequest,
rr/<node>/get_parametersReply, rcl_interfaces::srv::dds_::GetParameters_Request_ ...), the
services `ros2 param get/set` calls.

Wire form: the nodes' ROS library (ros2-client 0.12.1) serves them with the RPC-over-DDS
"Enhanced" mapping: the bare request/response in the payload, correlation by the
related-sample-identity inline QoS. That is what rmw_fastrtps_cpp (ROS 2's default RMW) sends,
and what the Cyclone backend speaks. rmw_cyclonedds_cpp instead puts a 16-byte header (client
GUID half + sequence number) in the payload; each node reads every request in the form it comes
in and answers in that form (vendored ros2-client fix 8), whatever its own RMW_IMPLEMENTATION.
"""

import pytest

import seat_driver
from seat_driver import launch, ros_types_available
from seat_driver.compare import assert_flat_close, assessment_measures, measures

PLANT, CTL = "/seat_plant_node", "/mr_controller_node"


def test_get_and_set_plant_parameters_between_runs(procs, driver, domain):
    procs(launch.plant, domain, "autostart:=false")
    ctl = procs(launch.controller, domain)
    got = driver.get_parameters(PLANT, ["sink_rate", "suspension", "mode", "control_period",
                                        "model.pelvis.mass", "exit_after_run", "no_such_parameter"])
    assert got == [6.71, "semi-active", "lockstep", 1e-4, 29.0, False, None], got

    assert driver.set_parameters(PLANT, {"sink_rate": 8.0}) == [(True, "")]
    assert driver.get_parameters(PLANT, ["sink_rate"]) == [8.0]

    # refused, with a reason naming the parameter's allowed values; the value is unchanged
    [(ok, why)] = driver.set_parameters(PLANT, {"suspension": "air"})
    assert not ok and "hydraulic, passive-mr, semi-active" in why, why
    [(ok, why)] = driver.set_parameters(PLANT, {"sink_rate": -1.0})
    assert not ok and "sink_rate" in why and "(0, 100]" in why, why
    [(ok, why)] = driver.set_parameters(PLANT, {"no_such_parameter": 1.0})
    assert not ok, why
    assert driver.get_parameters(PLANT, ["suspension", "sink_rate"]) == ["semi-active", 8.0]

    # the new sink rate drives the next run (start_run := true), and its report agrees with
    # the offline CLI at 8.0 m/s
    inj = driver.subscription("/seat/injury_assessment", "InjuryAssessment")
    assert driver.set_parameters(PLANT, {"start_run": True}) == [(True, "")]
    msg, _ = inj.take_until(lambda m: True, 30)
    assert msg is not None and msg.sink_rate == 8.0
    assert_flat_close(assessment_measures(msg), measures(launch.cli_shock(8.0, "semi-active")), 1e-9,
                      "run at sink_rate 8.0 vs CLI --v0 8.0")
    # controller: its law parameter, and a refusal
    assert driver.get_parameters(CTL, ["law", "model.mr_damper.tau"]) == ["rclf", 0.01]
    [(ok, why)] = driver.set_parameters(CTL, {"law": "bang-bang"})
    assert not ok and "rclf, constant, off" in why, why
    assert ctl.proc.poll() is None


def test_model_parameter_refused_during_a_run(procs, driver, domain):
    # A long real-time run of the passive seat (no controller needed) keeps a run in progress.
    plant = procs(launch.plant, domain, "mode:=realtime", "suspension:=passive-mr", "run_duration:=60.0")
    state = driver.subscription("/seat/state", "SeatState")
    assert state.wait_matched(10) and state.take_until(lambda s: s.seq > 10, 10)[0] is not None
    [(ok, why)] = driver.set_parameters(PLANT, {"model.pelvis.mass": 30.0})
    assert not ok and "run is in progress" in why, why
    assert driver.get_parameters(PLANT, ["model.pelvis.mass"]) == [29.0]
    # a scenario parameter is accepted (it applies to the next run)
    assert driver.set_parameters(PLANT, {"sink_rate": 7.0}) == [(True, "")]
    assert plant.stop() == 0
    assert plant.wait_event("report", 1)["interrupted"] is True


@pytest.mark.skipif(not ros_types_available() or seat_driver.backend_name() != "cyclonedds",
                    reason="crafts raw rmw_cyclonedds bytes with the cyclonedds backend's types")
# rmw_cyclonedds_cpp's service wire form (the 16-byte request header in the payload): the nodes
# answer in it when they run with RMW_IMPLEMENTATION=rmw_cyclonedds_cpp, as they do when started
# from a lab shell set up for Cyclone (vendored ros2-client fix 3, third_party/PATCHES.md; before
# it, the plant logged `GetParameter request error Deserialization` and answered nothing).
def test_rmw_cyclonedds_wire_form(procs, domain):
    from seat_driver.cyclone_backend import CycloneDriver
    from seat_driver import ros_types
    procs(launch.plant, domain, "autostart:=false", env={"RMW_IMPLEMENTATION": "rmw_cyclonedds_cpp"})
    d = CycloneDriver(domain)
    try:
        # rmw_cyclonedds: header = last 8 bytes of the client's request-writer GUID + seq (i64)
        req = ros_types.CycloneGetParametersRequest(guid=[0, 0, 0x12, 0x34, 0, 0, 0x04, 0x03],
                                                    seq_high=0, seq_low=1, names=["sink_rate"])
        r = d.call(PLANT, "get_parameters", ros_types.CycloneGetParametersRequest,
                   ros_types.CycloneGetParametersResponse, req, timeout=3.0)
        assert r is not None, "no reply to an rmw_cyclonedds-style request"
        assert (list(r.guid), r.seq_low) == (list(req.guid), 1)
        assert [ros_types.from_parameter_value(v) for v in r.values] == [6.71]
    finally:
        d.close()


@pytest.mark.skipif(not ros_types_available() or seat_driver.backend_name() != "cyclonedds",
                    reason="the service calls are in the cyclonedds backend")
@pytest.mark.parametrize("rmw", ["", "rmw_cyclonedds_cpp"])
def test_one_node_answers_both_wire_forms(procs, domain, rmw):
    """`ros2 param` under rmw_fastrtps (the bare request) and under rmw_cyclonedds (a 16-byte
    header first) against one running node, whatever its own RMW_IMPLEMENTATION says: each
    request is read in the form its payload is in and answered in that form (vendored
    ros2-client fix 8). The parameter services and the start_run Trigger alike; the calls go one
    after the other, as both forms share the reply topic."""
    from seat_driver.cyclone_backend import CycloneDriver
    from seat_driver import ros_types
    # A passive seat: a run needs no controller.
    plant = procs(launch.plant, domain, "autostart:=false", "suspension:=passive-mr", "run_duration:=0.05",
                  env={"RMW_IMPLEMENTATION": rmw})
    d = CycloneDriver(domain)
    try:
        for k in range(2):
            assert d.get_parameters(PLANT, ["sink_rate"]) == [6.71]
            req = ros_types.CycloneGetParametersRequest(guid=[0, 0, 0x12, 0x34, 0, 0, 0x04, 0x03],
                                                        seq_high=0, seq_low=1 + k, names=["sink_rate", "suspension"])
            r = d.call(PLANT, "get_parameters", ros_types.CycloneGetParametersRequest,
                       ros_types.CycloneGetParametersResponse, req, timeout=3.0)
            assert r is not None, f"RMW_IMPLEMENTATION={rmw!r}: no reply to an rmw_cyclonedds-style request"
            assert (list(r.guid), r.seq_low) == (list(req.guid), 1 + k)
            assert [ros_types.from_parameter_value(v) for v in r.values] == [6.71, "passive-mr"]
        assert d.set_parameters(PLANT, {"sink_rate": 8.0}) == [(True, "")]
        trig = ros_types.CycloneTriggerRequest(guid=[0, 0, 0x12, 0x34, 0, 0, 0x05, 0x03], seq_high=0, seq_low=7)
        r = d.call(PLANT, "start_run", ros_types.CycloneTriggerRequest, ros_types.CycloneTriggerResponse, trig,
                   timeout=5.0, retries=0)
        assert r is not None and (r.seq_low, r.success, r.message) == (7, True, "run starting"), r
        assert plant.wait_event("run", 15)
        rep = plant.wait_event("report", 30)
        assert rep["sink_rate"] == 8.0, rep["sink_rate"]
        r = d.call(PLANT, "start_run", ros_types.TriggerRequest, ros_types.TriggerResponse, ros_types.TriggerRequest(),
                   timeout=5.0, retries=0)
        assert r is not None and r.success, r
    finally:
        d.close()


@pytest.mark.skipif(not ros_types_available() or seat_driver.backend_name() != "cyclonedds",
                    reason="the describe_parameters call is in the cyclonedds backend")
def test_parameters_describe_themselves(procs, driver, domain):
    # `ros2 param describe`: description with its unit, the allowed range in words and as a
    # floating-point range, read-only for what is read at start-up (vendored ros2-client fix 4;
    # before it every descriptor read "(description missing, not implemented)").
    procs(launch.plant, domain, "autostart:=false")
    procs(launch.controller, domain)
    d = driver.describe_parameters(PLANT, ["sink_rate", "model.pelvis.mass", "model_config_file", "mode"])
    s = d["sink_rate"]
    assert s.type == 3 and "sink rate" in s.description and s.description.endswith("[m/s]"), s
    assert s.additional_constraints == "finite, (0, 100] m/s" and not s.read_only, s
    assert [(r.from_value, r.to_value, r.step) for r in s.floating_point_range] == [(0.0, 100.0, 0.0)], s
    m = d["model.pelvis.mass"]
    assert "M2" in m.description and m.description.endswith("[kg]") and m.floating_point_range == [], m
    assert d["model_config_file"].read_only and d["model_config_file"].type == 4
    assert "lockstep" in d["mode"].description
    c = driver.describe_parameters(CTL, ["input", "stamp_tolerance", "model.mr_damper.tau"])
    assert c["input"].read_only and "sensors" in c["input"].description, c["input"]
    assert [(r.from_value, r.to_value) for r in c["stamp_tolerance"].floating_point_range] == [(0.0, 1.0)]
    assert "lag" in c["model.mr_damper.tau"].description


@pytest.mark.skipif(not ros_types_available() or seat_driver.backend_name() != "cyclonedds",
                    reason="the service call is in the cyclonedds backend")
def test_start_run_service(procs, driver, domain):
    # `ros2 service call /seat_plant_node/start_run std_srvs/srv/Trigger`: a run starts, and a
    # second call while it goes is refused with the reason (answered at once, not queued).
    from seat_driver import ros_types
    plant = procs(launch.plant, domain, "autostart:=false", "run_duration:=3.0")
    procs(launch.controller, domain)
    call = lambda: driver.call(PLANT, "start_run", ros_types.TriggerRequest, ros_types.TriggerResponse,
                               ros_types.TriggerRequest(), timeout=5.0, retries=0)
    r = call()
    assert r is not None and r.success and r.message == "run starting", r
    run = plant.wait_event("run", 15)
    assert (run["suspension"], run["scenario"], run["mode"]) == ("semi-active", "crash", "lockstep"), run
    r = call()
    assert r is not None and not r.success and "in progress" in r.message, r
    rep = plant.wait_event("report", 60)
    assert rep["complete"] and rep["sim_time_s"] > 2.9, rep["sim_time_s"]
    assert plant.stop() == 0
