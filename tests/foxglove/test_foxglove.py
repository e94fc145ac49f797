"""Every recording the pair and the CLI write opens in Foxglove's own readers and in rosbags.

Foxglove: tests/foxglove/read_mcap.mjs runs @mcap/core's indexed reader, @foxglove/rosmsg in ROS 2
mode on each channel's schema and @foxglove/rosmsg2-serialization on each message (the code
Foxglove Studio and Lichtblick run, pinned by package-lock.json). rosbags: rosbag2's reader
reimplemented in Python, its types built from the bag's own schemas (nothing of ours). Both
must take every channel; the values they decode must equal the plant's CSV (bit for bit: the
CSV prints each double's shortest round-trip form), its report, and each other.

Recordings: a lockstep crash of each suspension (the semi-active one with the simulated DAQ on
the sensor topics), a 1 kHz real-time crash, and a bag `seat-testbed bag repair` rebuilt after
the plant was SIGKILLed.
"""
import csv
import json
import math
import pathlib
import signal
import struct
import subprocess
import time

import pytest

from testlib import SUSPENSIONS, TESTBED, p, run_plant

HERE = pathlib.Path(__file__).parent
READER = HERE / "read_mcap.mjs"
HEADER_TOPICS = ["/seat/state", "/seat/body_accelerations", "/seat/yield_force_command", "/seat/injury_assessment"]
SENSOR_TOPICS = ["/seat/sensors/floor_imu", "/seat/sensors/seat_imu", "/seat/sensors/stroke"]
STATE_COLUMNS = {"floor_position": "floor_position_m", "floor_velocity": "floor_velocity_m_s",
                 "floor_acceleration": "floor_acceleration_m_s2", "seat_position": "seat_position_m",
                 "seat_velocity": "seat_velocity_m_s", "seat_acceleration": "seat_acceleration_m_s2"}
BODY_COLUMNS = {f"{s}_acceleration": f"{s}_acceleration_m_s2" for s in ("seat", "pelvis", "upper_torso", "viscera", "head")}


def foxglove(mcap):
    """What Foxglove's readers make of one MCAP file (read_mcap.mjs's JSON)."""
    o = subprocess.run(["node", str(READER), str(mcap)], capture_output=True, text=True, timeout=120, cwd=HERE)
    assert o.returncode == 0, o.stderr[-3000:]
    doc = json.loads(o.stdout, object_hook=lambda d: float(d["f64"]) if d.keys() == {"f64"} else d)
    assert "error" not in doc, f"Foxglove's reader refused {mcap}: {doc['error']}"
    return doc


def bits(x):
    return struct.pack("<d", x)


def stamp_ns(header):
    return header["stamp"]["sec"] * 1_000_000_000 + header["stamp"]["nanosec"]


def csv_by_stamp(path):
    """The CSV's rows by their time in ns (rounded as the plant rounds stamps)."""
    with open(path, newline="") as f:
        return {round(float(r["time_s"]) * 1e9): r for r in csv.DictReader(f)}


def every_channel_decodes(doc, topics):
    """Each expected topic is there with a ros2msg schema Foxglove parsed, and every message of
    every channel decoded. Returns the decoded messages by topic."""
    ch = doc["channels"]
    assert doc["header"]["profile"] == "ros2"
    missing = [t for t in topics if t not in ch]
    assert not missing, f"topics missing: {missing} (have {sorted(ch)})"
    refused = {t: c["error"] for t, c in ch.items() if c["error"]}
    assert not refused, f"Foxglove refused: {refused}"
    assert doc["decode_errors"] == [], doc["decode_errors"][:5]
    for t, c in ch.items():
        assert (c["schema_encoding"], c["message_encoding"]) == ("ros2msg", "cdr"), (t, c)
        assert c["count"] == len(doc["messages"].get(t, [])) > 0, (t, c["count"])
    return {t: [m["msg"] for m in ms] for t, ms in doc["messages"].items()}


SEAT_MASS_KG = 13.5  # M1, Table 1 (the plant's default model.seat.mass)


def states_equal_the_csv(msgs, rows):
    """Every state and body-accelerations message equals the CSV row at its stamp, bit for bit,
    with one exception the physics makes: the seat's acceleration jumps with the yield force, and
    a state goes out at t_k before its command is known, so the topics carry z1'' under the force
    held until t_k while the CSV's row k has it under the force the step from t_k holds. Where the
    CSV's command changed between rows k-1 and k, the two may differ by at most |dF0| / M1 (the
    damper's force moves by at most |dF0|); elsewhere they are equal to the bit. Returns (values
    compared, seat accelerations compared within that bound)."""
    times = sorted(rows)
    prev = dict(zip(times[1:], times[:-1]))
    n = jumps = 0
    for topic, columns in (("/seat/state", STATE_COLUMNS), ("/seat/body_accelerations", BODY_COLUMNS)):
        for m in msgs[topic]:
            t = stamp_ns(m["header"])
            assert t in rows, f"{topic} seq {m['seq']} stamped {t} ns: no CSV row at that time"
            r = rows[t]
            d_force = abs(float(r["yield_force_command_n"]) - float(rows[prev[t]]["yield_force_command_n"])) if t in prev else 0.0
            for field, col in columns.items():
                got, want = m[field], float(r[col])
                n += 1
                if field == "seat_acceleration" and d_force > 0.0:
                    jumps += 1
                    assert abs(got - want) <= d_force / SEAT_MASS_KG * (1 + 1e-9) + 1e-9, \
                        f"{topic} seq {m['seq']} {field}: {got!r} vs CSV {want!r}, the force moved {d_force} N"
                else:
                    assert bits(got) == bits(want), f"{topic} seq {m['seq']} {field}: {got!r} != CSV {r[col]}"
    return n, jumps


def assessment_equals_the_report(a, rep):
    assert a["suspension"] == rep["suspension"]
    assert bits(a["max_stroke"]) == bits(rep["max_stroke_m"])
    assert bits(a["hic15"]["value"]) == bits(rep["hic15"])
    assert [a["hic15_t1"], a["hic15_t2"]] == rep["hic15_window_s"]
    for seg in ("seat", "pelvis", "upper_torso", "viscera", "head"):
        assert bits(a[seg]["peak_deceleration"]) == bits(rep["peaks"][seg]["decel_g"]), seg
    c = rep["counters"]
    for k in ("commands_received", "commands_rejected", "commands_late", "commands_missing", "fallback_activations"):
        assert int(a[k]) == c[k], k
    assert a["fallback_active_at_end"] == rep["fallback_active_at_end"]


def rosbags_decode(bag):
    """Every message of the bag deserialized by rosbags with types built from the bag's own
    schemas (nothing registered beforehand): {topic: [message objects]}."""
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    store = get_typestore(Stores.EMPTY)
    out = {}
    with Reader(bag) as r:
        types = {}
        for c in r.connections:
            text = getattr(c.msgdef, "data", c.msgdef)
            types.update(get_types_from_msg(text, c.msgtype))
        store.register(types)
        for c, _, raw in r.messages():
            out.setdefault(c.topic, []).append(store.deserialize_cdr(raw, c.msgtype))
    return out


def same_as_rosbags(fox, rb, topic):
    """Foxglove's and rosbags' decoding of one topic agree field by field (doubles by bits)."""
    assert len(fox) == len(rb), topic
    for a, b in zip(fox, rb):
        _same(a, b, (topic,))


def _same(a, b, path):
    if isinstance(a, dict):
        for k, v in a.items():
            _same(v, getattr(b, k), path + (k,))
    elif isinstance(a, list):
        b = list(b)
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, path + (i,))
    elif isinstance(a, float) or isinstance(b, float):
        assert bits(a) == bits(b), f"{'.'.join(map(str, path))}: {a!r} != {b!r}"
    elif isinstance(a, str) and not isinstance(b, str):
        assert int(a) == int(b), path  # 64-bit integers come as strings from read_mcap.mjs
    else:
        assert a == b, f"{'.'.join(map(str, path))}: {a!r} != {b!r}"


@pytest.mark.parametrize("suspension", SUSPENSIONS)
def test_lockstep_recordings_open_in_foxglove(launch, suspension, tmp_path):
    controlled = suspension == "semi-active"
    plant, rep = run_plant(launch, *p(suspension=suspension, output_dir=tmp_path, publish_sensors=controlled),
                           controller=[] if controlled else None, timeout=60)
    bag = tmp_path / suspension
    doc = foxglove(bag / f"{suspension}_0.mcap")
    topics = ["/seat/state", "/seat/body_accelerations", "/seat/injury_assessment", "/clock"]
    topics += ["/seat/yield_force_command"] + SENSOR_TOPICS if controlled else []
    msgs = every_channel_decodes(doc, topics)
    rows = csv_by_stamp(tmp_path / f"{suspension}.csv")
    n, jumps = states_equal_the_csv(msgs, rows)
    print(f"\n{suspension}: {n} values equal the CSV, {jumps} seat accelerations within a force step; "
          f"{ {t: c['count'] for t, c in doc['channels'].items()} }")
    assert n == 11 * rep["counters"]["states_published"] == 33000, n
    assert (jumps == 0) == (not controlled), jumps
    # /clock carries each state's stamp; the assessment the report's figures.
    assert [stamp_ns({"stamp": m["clock"]}) for m in msgs["/clock"]] == [stamp_ns(m["header"]) for m in msgs["/seat/state"]]
    (a,) = msgs["/seat/injury_assessment"]
    assessment_equals_the_report(a, rep)
    if controlled:
        # Each command answers a state, and is the force the CSV held over that state's step.
        by_t = sorted(rows)
        for m in msgs["/seat/yield_force_command"]:
            t = stamp_ns(m["header"])
            assert 0 <= int(m["state_seq"]) < 3000 and 0.0 <= m["yield_force"] <= 2224.0, m
            assert bits(m["yield_force"]) == bits(float(rows[t]["yield_force_command_n"])), (m, rows[t])
        assert len(by_t) == 3001
        for t in SENSOR_TOPICS:
            assert len(msgs[t]) >= 300, (t, len(msgs[t]))
    # The bag's metadata record (as rosbag2 writes at close) says what metadata.yaml says.
    meta = doc["metadata"]["rosbag2"]["serialized_metadata"]
    assert "version: 9" in meta and f"message_count: {sum(c['count'] for c in doc['channels'].values())}" in meta
    # rosbags, from the same bag's schemas, decodes every message to the same values.
    rb = rosbags_decode(bag)
    assert sorted(rb) == sorted(msgs)
    for topic in msgs:
        same_as_rosbags(msgs[topic], rb[topic], topic)


def test_a_realtime_recording_opens_in_foxglove(launch, tmp_path):
    plant, rep = run_plant(launch, *p(mode="realtime", realtime_period=0.001, record_period=0.001, output_dir=tmp_path,
                                      max_fallback_share=1.0), controller=[], timeout=60)
    doc = foxglove(tmp_path / "semi-active" / "semi-active_0.mcap")
    msgs = every_channel_decodes(doc, HEADER_TOPICS + ["/clock"])
    n, _ = states_equal_the_csv(msgs, csv_by_stamp(tmp_path / "semi-active.csv"))
    assert n == 11 * rep["counters"]["states_published"] == 3300, n
    assert len(msgs["/seat/yield_force_command"]) == rep["counters"]["commands_received"] > 0
    assessment_equals_the_report(msgs["/seat/injury_assessment"][0], rep)
    rb = rosbags_decode(tmp_path / "semi-active")
    for topic in msgs:
        same_as_rosbags(msgs[topic], rb[topic], topic)


def test_a_repaired_bag_opens_in_foxglove(launch, tmp_path):
    """The CLI's recording: a killed plant's bag rebuilt by `seat-testbed bag repair`."""
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    plant = launch("plant", *p(mode="realtime", run_duration=5.0, realtime_period=0.001, record_period=0.001,
                               output_dir=tmp_path, max_fallback_share=1.0, exit_after_run=True))
    assert plant.wait_event("clock_started", 15)["state_0_answered"], plant.stderr_tail()
    time.sleep(0.8)
    plant.signal(signal.SIGKILL)
    assert plant.wait(5) == -signal.SIGKILL
    ctrl.stop()
    bag = tmp_path / "semi-active"
    o = subprocess.run([str(TESTBED), "bag", "repair", str(bag), "--format", "json"], capture_output=True, text=True)
    assert o.returncode == 0, o.stderr
    kept = json.loads(o.stdout)["message_count"]
    doc = foxglove(bag / "semi-active_0.mcap")
    msgs = every_channel_decodes(doc, ["/seat/state", "/seat/body_accelerations", "/seat/yield_force_command", "/clock"])
    assert sum(c["count"] for c in doc["channels"].values()) == kept
    # What was kept is the run's first ~0.75 s, each state still equal to the CSV.
    n, _ = states_equal_the_csv(msgs, csv_by_stamp(tmp_path / "semi-active.csv"))
    assert n >= 11 * 700, n
    assert [int(m["seq"]) for m in msgs["/seat/state"]] == list(range(len(msgs["/seat/state"])))
    assert doc["metadata"]["rosbag2"]["serialized_metadata"].count("message_count: ") >= 2
    rb = rosbags_decode(bag)
    for topic in msgs:
        same_as_rosbags(msgs[topic], rb[topic], topic)


def test_a_schema_headed_by_the_full_name_is_refused_by_foxglove(tmp_path, rust_bin):
    """The control: the same recording with each dependency headed by its full name (`MSG:
    std_msgs/msg/Header`, what the recorder wrote before) fails in Foxglove's parser with the
    error labs saw, so the tests above can fail."""
    from mcap.reader import make_reader
    from mcap.writer import CompressionType, Writer
    good = tmp_path / "sample.mcap"
    subprocess.run([rust_bin("seat_msgs_mcap_sample"), good], check=True, capture_output=True)
    bad = tmp_path / "full-names.mcap"
    with open(good, "rb") as f, open(bad, "wb") as g:
        reader = make_reader(f)
        w = Writer(g, compression=CompressionType.NONE)
        w.start(profile="ros2", library="control")
        ids = {}
        for schema, channel, message in reader.iter_messages():
            if channel.topic not in ids:
                text = schema.data.decode()
                for dep in ("std_msgs/Header", "builtin_interfaces/Time"):
                    pkg, name = dep.split("/")
                    text = text.replace(f"MSG: {dep}\n", f"MSG: {pkg}/msg/{name}\n")
                sid = w.register_schema(schema.name, schema.encoding, text.encode())
                ids[channel.topic] = w.register_channel(channel.topic, channel.message_encoding, sid, dict(channel.metadata))
            w.add_message(ids[channel.topic], message.log_time, message.data, message.publish_time)
        w.finish()
    assert foxglove(good)["channels"]["/seat/state"]["error"] is None
    refused = {t: c["error"] for t, c in foxglove(bad)["channels"].items() if c["error"]}
    assert "Expected 1 top level type definition for 'std_msgs/Header' but found 0" in refused.get("/seat/state", ""), refused
