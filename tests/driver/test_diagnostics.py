"""/diagnostics (diagnostic_msgs/DiagnosticArray at 1 Hz, as ROS 2 drivers report health): both
nodes, idle and running; the plant says WARN while the seat is on the fail-safe."""
import pytest

import seat_driver
from seat_driver import launch, ros_types_available
from seat_driver.base import QosSpec


@pytest.mark.skipif(not ros_types_available() or seat_driver.backend_name() != "cyclonedds",
                    reason="reads /diagnostics with the cyclonedds backend's types")
def test_both_nodes_report_health_once_a_second(procs, driver, domain):
    from seat_driver import ros_types
    from seat_driver.cyclone_backend import _Sub, dds_topic, to_cyclone_qos
    sub = _Sub(driver.dp, dds_topic("/diagnostics"), ros_types.DiagnosticArray, to_cyclone_qos(QosSpec("reliable", "volatile", 10), 100))
    # No controller: a long semi-active run falls back to the fail-safe and stays there.
    plant = procs(launch.plant, domain, "run_duration:=20.0", "lockstep_timeout:=0.002", "startup_timeout:=0.5",
                  "max_fallback_share:=1.0")
    ctl = procs(launch.controller, domain, remaps=("__ns:=/elsewhere",))
    seen = {}

    def collect(m):
        for s in m.status:
            seen.setdefault(s.name, []).append(s)
        return "seat_plant_node: loop" in seen and "elsewhere/mr_controller_node: law" in seen and any(
            s.level == 1 for s in seen.get("seat_plant_node: loop", []))
    got, _ = sub.take_until(collect, 15)
    assert got is not None, {k: [(s.level, s.message) for s in v] for k, v in seen.items()}
    p = [s for s in seen["seat_plant_node: loop"] if s.level == 1][-1]
    vals = {kv.key: kv.value for kv in p.values}
    assert "fail-safe" in p.message and vals["state"] == "running" and vals["fallback_active"] == "true", (p.message, vals)
    assert int(vals["states_published"]) > 0 and p.hardware_id == "seat_testbed"
    c = seen["elsewhere/mr_controller_node: law"][-1]
    assert c.level == 0 and {kv.key: kv.value for kv in c.values}["state_publishers"] == "0", c
    assert plant.stop() == 0 and ctl.stop() == 0
