"""A peer with the wrong QoS matches nothing, and the nodes say so by name (issue 9): a reliable
reader of the best-effort seat/state, a transient-local reader of the volatile body
accelerations."""
from seat_driver import launch
from seat_driver.base import QosSpec


def test_incompatible_qos_is_logged_with_the_policy_and_reported(procs, driver, domain):
    # A lab script that asks seat/state for reliable delivery (the writer offers best effort), and
    # one that wants the body accelerations latched (the writer is volatile). (Kept referenced: a
    # collected endpoint is deleted.)
    reader = driver.subscription("/seat/state", "SeatState", qos=QosSpec("reliable", "volatile", 5))
    latched = driver.subscription("/seat/body_accelerations", "BodyAccelerations", qos=QosSpec("best_effort", "transient_local", 5))
    ctl = procs(launch.controller, domain)
    plant = procs(launch.plant, domain, "exit_after_run:=true")
    assert plant.wait(60) == 0, plant.stderr_tail()
    rep = plant.wait_event("report", 1)
    ctl.stop()
    found = rep["peers"]["incompatible_qos"]
    print("\n" + "\n".join(found))
    assert any(m.startswith("incompatible QoS on /seat/state: the reader") and "reliability: requested" in m
               and "BestEffort" in m for m in found), found
    assert any(m.startswith("incompatible QoS on /seat/body_accelerations: the reader") and "durability: requested" in m
               and "TransientLocal" in m and "Volatile" in m for m in found), found
    log = plant.stderr_tail(100000)
    assert "incompatible QoS on /seat/state" in log, plant.stderr_tail()
    # The pair itself still closed the loop: the wrong peers cost nothing but the message.
    c = rep["counters"]
    assert c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    del reader, latched
