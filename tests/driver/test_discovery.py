"""Discovery: every documented topic and type appears with the documented QoS, as
`ros2 topic list -t` would show it, owned by the right node; both nodes appear in
ros_discovery_info under their names."""
import pytest

from seat_driver import TOPIC_QOS, TOPIC_TYPES, launch, wait_until
from seat_driver.base import READER_QOS

#: who publishes / subscribes what (README, node docs)
ROLES = {
    "/seat/state": ({"/seat_plant_node"}, {"/mr_controller_node"}),
    "/seat/body_accelerations": ({"/seat_plant_node"}, set()),
    "/seat/yield_force_command": ({"/mr_controller_node"}, {"/seat_plant_node"}),
    "/seat/injury_assessment": ({"/seat_plant_node"}, set()),
    # The controller reads /clock only under use_sim_time (its stamps are not read otherwise).
    "/clock": ({"/seat_plant_node"}, set()),
}


DOC_TYPES = set(TOPIC_TYPES.values())


def abs_name(rel):
    return rel if rel.startswith("/") else "/" + rel


@pytest.fixture
def graph(procs, driver, domain):
    procs(launch.plant, domain, "autostart:=false")
    procs(launch.controller, domain)
    want = {abs_name(t) for t in TOPIC_TYPES}

    def complete():
        tl = driver.topic_list()
        eps = driver.endpoints()
        nodes = driver.nodes()
        ok = (want <= set(tl) and {"/seat_plant_node", "/mr_controller_node"} <= set(nodes)
              and all(e.node for e in eps if e.topic in want and e.type in DOC_TYPES))
        return (tl, eps, nodes) if ok else None
    got = wait_until(complete, 15.0, 0.1)
    assert got, f"graph incomplete after 15 s: topics {driver.topic_list()}, nodes {driver.nodes()}"
    # A little longer, so late endpoints (parameter services, rosout) are in too.
    wait_until(lambda: False, 0.5)
    return driver.topic_list(), driver.endpoints(), driver.nodes()


def test_topic_list_shows_documented_topics_and_types(graph):
    tl, _, _ = graph
    print("ros2 topic list -t (as seen over DDS):")
    for t, types in tl.items():
        print(f"  {t} [{', '.join(types)}]")
    for rel, typ in TOPIC_TYPES.items():
        assert typ in tl[abs_name(rel)], f"{abs_name(rel)}: {tl[abs_name(rel)]} lacks {typ}"


@pytest.mark.parametrize("rel", list(TOPIC_QOS))
def test_documented_qos_and_owner(graph, rel):
    _, eps, _ = graph
    topic, typ = abs_name(rel), TOPIC_TYPES[rel]
    mine = [e for e in eps if e.topic == topic and e.type == typ]
    pubs = {e.node for e in mine if e.kind == "publisher"}
    subs = {e.node for e in mine if e.kind == "subscription"}
    want_pubs, want_subs = ROLES[topic]
    assert pubs == want_pubs, f"{topic}: publishers {pubs}"
    assert want_subs <= subs, f"{topic}: subscriptions {subs}"
    # Reliability and durability travel in discovery (SEDP); the history depth does not (DDS
    # leaves it out of the discovered endpoint data, so `ros2 topic info -v` prints UNKNOWN
    # for it too): depth is checked by behaviour in test_echo (keep-last-1 latched report).
    for e in mine:
        doc = TOPIC_QOS[rel]
        if e.kind == "subscription":
            doc = READER_QOS.get((rel, e.node.rsplit("/", 1)[-1]), doc)
        assert (e.qos.reliability, e.qos.durability) == (doc.reliability, doc.durability), \
            f"{topic} {e.kind} of {e.node}: {e.qos} != documented {doc}"


def test_nodes_in_ros_discovery_info(graph):
    _, _, nodes = graph
    assert "/seat_plant_node" in nodes and "/mr_controller_node" in nodes, nodes


def test_parameter_services_advertised(graph):
    _, eps, _ = graph
    names = {e.topic for e in eps}
    for node in ("/seat_plant_node", "/mr_controller_node"):
        for srv in ("get_parameters", "set_parameters", "list_parameters", "describe_parameters",
                    "get_parameter_types", "set_parameters_atomically"):
            assert f"rq{node}/{srv}Request" in names and f"rr{node}/{srv}Reply" in names, (node, srv)


# ros2-client's spinner subscribed /clock as builtin_interfaces/msg/Time, a second type on the
# topic (ros2cli refuses `ros2 topic hz /clock` then); vendored ros2-client fix 2 uses
# rosgraph_msgs/msg/Clock and only with use_sim_time.
def test_every_topic_has_one_type(graph):
    tl, _, _ = graph
    multi = {t: ty for t, ty in tl.items() if len(ty) > 1}
    assert not multi, f"topics with more than one type: {multi}"
