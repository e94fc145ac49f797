"""An MCAP file written by seat_msgs::McapRecorder (through the seat_msgs_mcap_sample binary) is
read back by the Python `mcap` + `mcap-ros2-support` packages (what Foxglove's and rosbag2's
readers follow): ROS 2 profile, ros2msg schemas with their dependencies, CDR messages, and every
decoded field equal, bit for bit, to what was written."""
import pathlib
import struct
import subprocess

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from testlib import seat_types

FIXTURES = pathlib.Path(__file__).parent / "fixtures"
REAL_TOPICS = {"SeatState": "/seat/state", "BodyAccelerations": "/seat/body_accelerations",
               "YieldForceCommand": "/seat/yield_force_command",
               "InjuryAssessment": "/seat/injury_assessment", "Clock": "/clock"}
ROS_NAMES = {"Time": "builtin_interfaces/msg/Time", "Header": "std_msgs/msg/Header",
             "Clock": "rosgraph_msgs/msg/Clock"}


def same(expected, decoded, path=""):
    """Recursive comparison of a seat_types case with mcap_ros2's decoded object; floats by bits."""
    if isinstance(expected, float):
        assert isinstance(decoded, float), path
        assert struct.pack("<d", expected) == struct.pack("<d", decoded), \
            f"{path}: {expected!r} != {decoded!r}"
    elif hasattr(expected, "__dataclass_fields__"):
        for f in expected.__dataclass_fields__:
            same(getattr(expected, f), getattr(decoded, f), f"{path}.{f}")
    else:
        assert type(expected) is type(decoded) and expected == decoded, \
            f"{path}: {expected!r} != {decoded!r}"


@pytest.fixture(scope="module")
def recorded(tmp_path_factory, rust_bin):
    out = tmp_path_factory.mktemp("mcap") / "sample.mcap"
    subprocess.run([rust_bin("seat_msgs_mcap_sample"), out], check=True, capture_output=True)
    with open(out, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        msgs = [(s, c, m, d) for s, c, m, d in reader.iter_decoded_messages()]
    return header, summary, msgs


def test_ros2_profile_schemas_and_channels(recorded):
    header, summary, _ = recorded
    assert header.profile == "ros2"
    schemas = {s.name: s for s in summary.schemas.values()}
    for type_name in seat_types.TYPES:
        name = ROS_NAMES.get(type_name, f"seat_msgs/msg/{type_name}")
        assert schemas[name].encoding == "ros2msg", name
    # rosbag2 layout (Jazzy's LocalMessageDefinitionSource): the top-level .msg first, then each
    # dependency after a newline and 80 '=', headed "MSG: pkg/Type" as the field names it, in
    # sorted order, depth first (Time right after Header, which nests it).
    text = schemas["seat_msgs/msg/InjuryAssessment"].data.decode()
    sep = "\n\n" + "=" * 80 + "\n"
    parts = text.split(sep)
    assert parts[0].startswith("# Injury assessment of one finished crash run")
    deps = [p.splitlines()[0] for p in parts[1:]]
    assert deps == ["MSG: seat_msgs/InjuryMeasure", "MSG: seat_msgs/SegmentPeak",
                    "MSG: std_msgs/Header", "MSG: builtin_interfaces/Time"]
    chans = {c.topic: c for c in summary.channels.values()}
    for type_name, topic in REAL_TOPICS.items():
        assert chans[topic].message_encoding == "cdr"
        assert "reliability:" in chans[topic].metadata["offered_qos_profiles"]
        assert chans[topic].metadata["topic_type_hash"].startswith("RIHS01_")
    # The latched injury topic is offered transient-local, state best effort (rosbag2 v9 names).
    assert "durability: transient_local" in chans["/seat/injury_assessment"].metadata["offered_qos_profiles"]
    assert "reliability: best_effort" in chans["/seat/state"].metadata["offered_qos_profiles"]


def test_every_message_decodes_to_what_was_written(recorded):
    _, _, msgs = recorded
    expected = [(t, case, m) for t, cs in seat_types.cases().items() for case, m in cs]
    assert len(msgs) == len(expected) == 18
    for k, ((schema, channel, message, decoded), (t, case, m)) in enumerate(zip(msgs, expected)):
        assert channel.topic == REAL_TOPICS.get(t, f"/samples/{t}")
        assert message.log_time == (k + 1) * 1_000_000
        # Raw payload: CDR with encapsulation header, identical to Cyclone's golden bytes.
        assert message.data == (FIXTURES / f"{t}.{case}.bin").read_bytes(), f"{t}.{case}"
        same(m, decoded, f"{t}.{case}")


def test_comparison_is_strict():
    with pytest.raises(AssertionError):
        same(seat_types.SegmentPeak(peak_deceleration=0.0, time=1.0),
             seat_types.SegmentPeak(peak_deceleration=-0.0, time=1.0))
