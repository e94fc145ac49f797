"""seat_foxglove_bridge (the live view, suite 65-foxglove) is a ROS node like the pair's, seen
from another DDS implementation (the seat_driver backend): in the graph by its name, its readers
on every seat topic with the QoS it documents (best effort on the volatile topics, as offered on
the latched ones), and its parameters through the rcl_interfaces services `ros2 param` calls,
each start-up only (a set is refused saying so)."""
from seat_driver import wait_until
from testlib import BIN, Node, base_env

BRIDGE = "/seat_foxglove_bridge"


def test_the_bridge_is_a_ros_node_with_its_readers_and_parameters(driver, domain, tmp_path):
    br = Node(BIN / "seat_foxglove_bridge", ["-p", "port:=8781", "-p", "max_rate:=50.0"], base_env(domain), tmp_path, "bridge")
    try:
        br.wait_event("start", 15)

        def readers():
            return {e.topic: e.qos for e in driver.endpoints() if e.node == BRIDGE and e.kind == "subscription"}
        got = wait_until(lambda: BRIDGE in driver.nodes() and "/diagnostics" in readers() and readers(), 15)
        assert got, f"nodes {driver.nodes()}"
        for topic in ("/seat/state", "/seat/body_accelerations", "/seat/yield_force_command", "/clock", "/diagnostics"):
            assert got[topic].reliability == "best_effort" and got[topic].durability == "volatile", (topic, got[topic])
        for topic in ("/seat/injury_assessment", "/seat/sensors/impact_velocity"):
            assert (got[topic].reliability, got[topic].durability) == ("reliable", "transient_local"), (topic, got[topic])
        assert driver.get_parameters(BRIDGE, ["port", "max_rate", "address", "background_scheduling"]) == [8781, 50.0, "0.0.0.0", True]
        [(ok, why)] = driver.set_parameters(BRIDGE, {"max_rate": 10.0})
        assert not ok and "`max_rate` is read at start-up only" in why, why
    finally:
        br.stop()
