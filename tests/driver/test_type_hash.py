"""Type hashes announced (issue 23 item 4): every reader and writer of both nodes carries
`typehash=RIHS01_<64 hex>;` in its USER_DATA, as rmw_cyclonedds and rmw_fastrtps write it
(`rmw_dds_common::encode_type_hash_for_user_data_qos`), read here by a Cyclone DDS participant from
the DCPSPublication / DCPSSubscription built-in topics. The hash is the one seat_msgs' REP-2011 code
computes (seat_msgs_describe) and, for every standard type, the one Jazzy's rosidl generates for it
(pinned below with its source). Without the vendored RustDDS USER_DATA patch the nodes send no
PID_USER_DATA and every endpoint reads as unknown; without the ros2-client one the built-in
endpoints (parameter services, rosout, parameter_events, ros_discovery_info) have none.

Also the reverse: Cyclone endpoints announcing USER_DATA (ROS 2's form, and odd lengths that need
padding) are discovered by the patched RustDDS and matched (their data flows). That one guards the
reading path the patch changed; it passed before the patch too (measured: with PID_USER_DATA not
written, the first two tests report 48 of 48 endpoints without the hash, this one passes). The
run action's endpoints: without ros2-client fix 11, the 8 report no USER_DATA."""
import json
import re
import subprocess
import time

import pytest
from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication, BuiltinTopicDcpsSubscription
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from seat_driver import launch, wait_until
from testlib import seat_types
from testlib.paths import BIN

#: The hashes Jazzy's rosidl generates, by DDS type name. Sources (generated
#: `<type>__description.c` of rosidl_generator_c, the same values as the `type_hashes` in
#: /opt/ros/jazzy/share/<pkg>/<msg|srv>/<Type>.json):
#: - Time, Header, Clock: Jazzy's share/*.json (as tests/msgs/test_type_hash.py);
#: - sensor_msgs, geometry_msgs, diagnostic_msgs, rcl_interfaces, std_srvs: micro-ROS's Kilted
#:   build (github.com/hpmicro/hpm_sdk commit a52d08d1, middleware/microros/kilted/include/
#:   <pkg>/<pkg>/<msg|srv>/detail/*__description.c); these packages' .msg/.srv files are the same in
#:   Jazzy (rcl_interfaces: `git diff jazzy rolling -- rcl_interfaces/msg rcl_interfaces/srv` of
#:   github.com/ros2/rcl_interfaces is empty), and a hash depends on nothing else;
#: - rmw_dds_common ParticipantEntitiesInfo: a generated participant_entities_info__description.c
#:   found in public code (the Jazzy .msg files, Gid `char[16]`).
#: A service's request topic carries `<Srv>_Request`'s hash and its response topic
#: `<Srv>_Response`'s (rmw_cyclonedds_cpp rmw_node.cpp, jazzy, create_cdds_client_or_service:
#: `request_typesupport->get_type_hash_func`, `response_typesupport->get_type_hash_func`).
JAZZY = {
    "builtin_interfaces::msg::dds_::Time_": "b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197",
    "std_msgs::msg::dds_::Header_": "f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01",
    "rosgraph_msgs::msg::dds_::Clock_": "692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564",
    "sensor_msgs::msg::dds_::Imu_": "7d9a00ff131080897a5ec7e26e315954b8eae3353c3f995c55faf71574000b5b",
    "sensor_msgs::msg::dds_::JointState_": "a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e",
    "geometry_msgs::msg::dds_::TwistStamped_": "5f0fcd4f81d5d06ad9b4c4c63e3ea51b82d6ae4d0558f1d475229b1121db6f64",
    "diagnostic_msgs::msg::dds_::DiagnosticArray_": "5a8a36efb05fb25070fa0fb3810290c0e6cd4862b54a8fb975a1ee8dc55a333e",
    "rcl_interfaces::msg::dds_::Log_": "e28ce254ca8abc06abf92773b74602cdbf116ed34fbaf294fb9f81da9f318eac",
    "rcl_interfaces::msg::dds_::ParameterEvent_": "043e627780fcad87a22d225bc2a037361dba713fca6a6b9f4b869a5aa0393204",
    "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_": "91a0593bacdcc50ea9bdcf849a938b128412cc1ea821245c663bcd26f83c295e",
    "rcl_interfaces::srv::dds_::GetParameters_Request_": "135a9e1c3d7cebef792f6687d7ddf99949b21a0bd9a320d863a9110a3f5cf4d6",
    "rcl_interfaces::srv::dds_::GetParameters_Response_": "9fa773b46e39cc5d02db6224d8fd520bb9caeeffc2b27c96c1e59431baba9f2a",
    "rcl_interfaces::srv::dds_::GetParameterTypes_Request_": "87d7ec5ef545d4daa289d500025d31fb2437bc8b8365ca367161c4dac4be33fd",
    "rcl_interfaces::srv::dds_::GetParameterTypes_Response_": "ac1335dce67c478e669434f6ac2fbff34fcd529580f272d3006785ba8b54e47f",
    "rcl_interfaces::srv::dds_::SetParameters_Request_": "130d46386b7e84ea9ecf60608a4d83cbe5e5cb7c6cc5b712b7a4e3a6c254e932",
    "rcl_interfaces::srv::dds_::SetParameters_Response_": "7a0e8140a0b8d98308fa81a5403a766e610af29a239caf54b7553227906fc266",
    "rcl_interfaces::srv::dds_::SetParametersAtomically_Request_": "db0bd950ed5ed867a0e90b225e44dea382d762c0762ff3e0ee842190042a59e5",
    "rcl_interfaces::srv::dds_::SetParametersAtomically_Response_": "31b1a38c5b0b9d893ee24da45f69638f4561c78461d82d52750f429b534502b8",
    "rcl_interfaces::srv::dds_::ListParameters_Request_": "a1b0b5d6b967a5b8ac5bc8563c3ea678f349e312a6a4967227c5a96bc5ce38df",
    "rcl_interfaces::srv::dds_::ListParameters_Response_": "31b937b82de3612426be79f231e386259f97e8dc843e3f2845288b4bfa296bdd",
    "rcl_interfaces::srv::dds_::DescribeParameters_Request_": "05dd1c2bc87dec2627105c8070d6f9725c781a4f2ab852975bf105462b82b644",
    "rcl_interfaces::srv::dds_::DescribeParameters_Response_": "ad6747319613c6131589e062e095b469a46cc764f7d0f12a001a49e6cd893995",
    "std_srvs::srv::dds_::Trigger_Request_": "d010825374ce8918e72bfd826c82603e60f45419e932ea976f807b74a863a199",
    "std_srvs::srv::dds_::Trigger_Response_": "2d946c21e2fc3f1e9ca6986a8191d85fcc70097a8bb7771a053564bc47009cdf",
    # Every action's cancel_goal service and status topic (hpm_sdk's Kilted action_msgs, as above;
    # action_msgs is unchanged since Jazzy); the run action's own types are computed by seat_msgs
    # (`seat_msgs_describe --action-types`; the derivation checked in msgs/tests/action_hash.rs).
    "action_msgs::srv::dds_::CancelGoal_Request_": "3d3c84653c1f96918086887e1dcb236faec88b81a5b14fd4cf4840065bcdf8af",
    "action_msgs::srv::dds_::CancelGoal_Response_": "35e682cf3f510e83c70a82a4aac888496dedee56773bf9d8e5e0aa81f9e1c960",
    "action_msgs::msg::dds_::GoalStatusArray_": "6c1684b00f177d37438febe6e709fc4e2b0d4248dca4854946f9ed8b30cda83e",
}
JAZZY = {k: "RIHS01_" + v for k, v in JAZZY.items()}

#: What rmw writes, exactly: nothing before or after, the trailing semicolon included.
USER_DATA = re.compile(rb"typehash=(RIHS01_[0-9a-f]{64});")

#: Endpoints that must be seen (so the test cannot pass on an empty graph): (kind, DDS topic).
MUST_SEE = [
    ("w", "rt/seat/state"), ("r", "rt/seat/state"), ("w", "rt/seat/yield_force_command"),
    ("r", "rt/seat/yield_force_command"), ("w", "rt/seat/body_accelerations"),
    ("w", "rt/seat/injury_assessment"), ("w", "rt/clock"),
    ("w", "rt/diagnostics"), ("w", "rt/rosout"), ("w", "rt/parameter_events"), ("w", "ros_discovery_info"),
    ("r", "ros_discovery_info"),
    ("r", "rq/seat_plant_node/start_runRequest"), ("w", "rr/seat_plant_node/start_runReply"),
] + [(k, f"{p}/{node}/{srv}{s}") for node in ("seat_plant_node", "mr_controller_node")
     for srv in ("get_parameters", "get_parameter_types", "set_parameters", "set_parameters_atomically",
                 "list_parameters", "describe_parameters")
     for k, p, s in (("r", "rq", "Request"), ("w", "rr", "Reply"))]


def our_hashes():
    """DDS type name -> the hash seat_msgs' REP-2011 code computes (seat_msgs_describe), the run
    action's derived types included."""
    hashes = {}
    for args in ([], ["--action-types"]):
        out = subprocess.run([BIN / "seat_msgs_describe", *args], check=True, capture_output=True, text=True).stdout
        hashes.update({d["dds_type_name"]: d["type_hash"] for d in json.loads(out)})
    return hashes


@pytest.fixture(scope="module")
def computed():
    if not (BIN / "seat_msgs_describe").exists():
        pytest.fail(f"{BIN / 'seat_msgs_describe'} missing: cargo build --release -p seat_msgs --bins")
    h = our_hashes()
    # Our code and Jazzy agree wherever both have the type (the rest: msgs/tests/type_hash.rs).
    for t in set(h) & set(JAZZY):
        assert h[t] == JAZZY[t], t
    return {**JAZZY, **h}


def endpoints(dp, seconds, done):
    """{(kind, topic, guid): (type, user data bytes)} of every other participant's endpoint, read
    until done(found) or `seconds` pass."""
    readers = [("w", BuiltinDataReader(dp, BuiltinTopicDcpsPublication)),
               ("r", BuiltinDataReader(dp, BuiltinTopicDcpsSubscription))]
    found = {}
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        for kind, r in readers:
            for s in r.take(N=1000):
                if getattr(s, "topic_name", None) is None or s.participant_key == dp.guid:
                    continue
                ud = s.qos[Policy.Userdata]
                found[(kind, s.topic_name, str(s.key))] = (s.type_name, ud.data if ud else None)
        if done(found):
            break
        time.sleep(0.1)
    return found


# The plant's `~/run` action (seat_msgs/action/Run): its 8 endpoints (3 services, feedback,
# status) announce their types' hashes too (ros2-client fix 11); counted so that none is missed.
ACTION_TOPIC = "/_action/"


def test_every_endpoint_announces_its_type_hash(procs, domain, computed):
    procs(launch.plant, domain, "autostart:=false")
    procs(launch.controller, domain)
    dp = DomainParticipant(domain)
    got = endpoints(dp, 20.0, lambda f: set(MUST_SEE) <= {(k, t) for k, t, _ in f})
    seen = {(k, t) for k, t, _ in got}
    assert set(MUST_SEE) <= seen, f"not discovered in 20 s: {sorted(set(MUST_SEE) - seen)}"
    bad = []
    actions = 0
    for (kind, topic, _), (ty, ud) in sorted(got.items()):
        m = USER_DATA.fullmatch(ud or b"")
        want = computed.get(ty)
        actions += ACTION_TOPIC in topic
        if want is None:
            bad.append(f"{kind} {topic} {ty}: no expected hash for the type")
        elif m is None or m.group(1).decode() != want:
            bad.append(f"{kind} {topic} {ty}: USER_DATA {ud!r}, want typehash={want};")
    print(f"\n{len(got)} endpoints ({actions} of the run action), {len(bad)} without the right typehash")
    assert actions == 8 and not bad, "\n".join(bad)


def test_cyclone_endpoints_with_user_data_are_matched(procs, domain):
    """Remote USER_DATA (rmw's form with a Cyclone service id before it, 1 and 3 octets: padded to
    4) on readers of /seat/state: RustDDS decodes their SEDP data and sends them the states."""
    dp = DomainParticipant(domain)
    topic = Topic(dp, "rt/seat/state", seat_types.SeatState,
                  qos=Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(10),
                          Policy.DataRepresentation(use_cdrv0_representation=True)))
    values = [b"clientid=01.0f.2a.6b.00.00.00.00.00.00.00.00;typehash=" + JAZZY["std_msgs::msg::dds_::Header_"].encode()
              + b";", b"x", b"abc", None]
    # (the last one announces none: the control)
    readers = [DataReader(dp, topic, qos=Qos(*([Policy.Userdata(v)] if v else []), Policy.Reliability.BestEffort,
                                             Policy.History.KeepLast(10),
                                             Policy.DataRepresentation(use_cdrv0_representation=True)))
               for v in values]
    # A writer with USER_DATA on a topic the nodes read (its samples are not needed).
    cmd = Topic(dp, "rt/seat/yield_force_command", seat_types.YieldForceCommand)
    writer = DataWriter(dp, cmd, qos=Qos(Policy.Userdata(b"typehash=RIHS01_" + b"0" * 64 + b";"),
                                         Policy.Reliability.Reliable(duration(milliseconds=100)),
                                         Policy.DataRepresentation(use_cdrv0_representation=True)))
    procs(launch.controller, domain)
    procs(launch.plant, domain, "exit_after_run:=true")  # a run: states at every step
    got = [0] * len(readers)

    def all_got():
        for i, r in enumerate(readers):
            got[i] += len(r.take(N=100))
        return all(got)
    assert wait_until(all_got, 20.0, 0.05), f"states received per reader (USER_DATA {values}): {got}"
    del writer


LISTENER = BIN.parent / "typehash_listener" / "typehash_listener"


def test_fastdds_reads_every_endpoints_type_hash(procs, domain, computed):
    """The same, read by eProsima Fast DDS 2.9 (rmw_fastrtps's DDS): a DomainParticipantListener
    prints each discovered endpoint's WriterProxyData/ReaderProxyData `m_qos.m_userData`
    (tests/driver/fastdds/typehash_listener.cpp, built by the suite into target/)."""
    if not LISTENER.exists():
        pytest.fail(f"{LISTENER} missing: bash tests/msgs/fastdds/build.sh "
                    "tests/driver/fastdds/typehash_listener.cpp typehash_listener")
    procs(launch.plant, domain, "autostart:=false")
    procs(launch.controller, domain)
    env = {"ROS_DOMAIN_ID": str(domain), "PATH": "/usr/bin:/bin"}
    out = subprocess.run([LISTENER, "8"], env=env, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    got = []
    for line in out.stdout.splitlines():
        kind, name, ty, ud = line.split("\t")
        if kind != "p":
            got.append((kind, name, ty, bytes.fromhex(ud)))
    seen = {(k, t) for k, t, _, _ in got}
    assert set(MUST_SEE) <= seen, f"Fast DDS did not discover: {sorted(set(MUST_SEE) - seen)}"
    bad = [f"{k} {t} {ty}: USER_DATA {ud!r}, want typehash={computed.get(ty)};"
           for k, t, ty, ud in sorted(got)
           if not (m := USER_DATA.fullmatch(ud)) or m.group(1).decode() != computed.get(ty)]
    actions = sum(ACTION_TOPIC in t for _, t, _, _ in got)
    print(f"\nFast DDS: {len(got)} endpoints ({actions} of the run action), {len(bad)} without the right typehash")
    assert actions == 8 and not bad, "\n".join(bad)
