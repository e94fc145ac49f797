"""The live view: seat_foxglove_bridge serves a running pair to a real Foxglove WebSocket client.

The client (tests/foxglove/ws_live.mjs) is @foxglove/ws-protocol's FoxgloveClient with Foxglove's
own ros2msg parser and CDR reader, pinned by package-lock.json: what Foxglove Studio and
Lichtblick do with a "Foxglove WebSocket" connection. It subscribes to every channel the bridge
advertises before the run starts and decodes from the schemas the server sends, nothing of ours.

Asserted: every topic of seat_msgs' table is advertised with its ros2msg schema and cdr; every
`seat/state` and `seat/body_accelerations` received equals the plant's CSV row at its stamp (bit
for bit: the CSV prints each double's shortest round-trip form; the one exception, the seat's
acceleration where the yield force stepped, is test_foxglove.states_equal_the_csv's, bounded by
|dF0| / M1); log time = header stamp; each topic at most max_rate a second of its stamps (+10%
and one message: the turns jitter) and flowing (20 or more in the 2 s run); /diagnostics and
the assessment (== the plant's report) arrive, and a client that connects after the run still
gets the latched assessment; the bridge forwarded exactly what the client received. The control:
the same messages against the CSV shifted by one row fail the comparison.
"""
import json
import pathlib
import signal
import subprocess
import threading
import time

import pytest

from test_foxglove import assessment_equals_the_report, csv_by_stamp, stamp_ns, states_equal_the_csv
from testlib import BIN, Node, base_env, p, run_plant

HERE = pathlib.Path(__file__).parent

BRIDGE = BIN / "seat_foxglove_bridge"
CLIENT = HERE / "ws_live.mjs"
# Every topic of msgs/src/topics.rs, resolved in the root namespace, with its type.
TOPICS = {
    "/seat/state": "seat_msgs/msg/SeatState",
    "/seat/body_accelerations": "seat_msgs/msg/BodyAccelerations",
    "/seat/yield_force_command": "seat_msgs/msg/YieldForceCommand",
    "/seat/injury_assessment": "seat_msgs/msg/InjuryAssessment",
    "/clock": "rosgraph_msgs/msg/Clock",
    "/seat/sensors/floor_imu": "sensor_msgs/msg/Imu",
    "/seat/sensors/seat_imu": "sensor_msgs/msg/Imu",
    "/seat/sensors/stroke": "sensor_msgs/msg/JointState",
    "/seat/sensors/impact_velocity": "geometry_msgs/msg/TwistStamped",
    "/seat/estimated_state": "seat_msgs/msg/SeatState",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
}
# The topics a real-time run with publish_sensors streams (at 1 kHz and faster).
STREAMS = ["/seat/state", "/seat/body_accelerations", "/seat/yield_force_command", "/clock",
           "/seat/sensors/floor_imu", "/seat/sensors/seat_imu", "/seat/sensors/stroke"]
MAX_RATE = 100.0
RATE_MARGIN = 0.10


@pytest.fixture
def bridge(domain, tmp_path):
    """bridge(*ros_args) starts seat_foxglove_bridge in this test's domain; killed at teardown."""
    started = []

    def start(*ros_args, name="bridge"):
        n = Node(BRIDGE, list(ros_args), base_env(domain), tmp_path, name)
        started.append(n)
        return n

    yield start
    for n in started:
        n.kill()


class LiveClient:
    """ws_live.mjs connected to `url`: its stdout events collected by a thread, `result()` stops it
    and returns what it received."""

    def __init__(self, url, out, subprotocol=None):
        self.out = out
        args = ["node", str(CLIENT), url, str(out)] + ([subprotocol] if subprotocol else [])
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=HERE, text=True)
        self.events = []
        self._cv = threading.Condition()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            with self._cv:
                self.events.append(json.loads(line))
                self._cv.notify_all()

    def wait_event(self, pred, what, timeout):
        with self._cv:
            if not self._cv.wait_for(lambda: any(pred(e) for e in self.events), timeout):
                pytest.fail(f"client: no {what} within {timeout} s (events {self.events[-3:]})\n{self.stderr()}")
        return next(e for e in self.events if pred(e))

    def wait_subscribed(self, timeout=15):
        return self.wait_event(lambda e: e["event"] == "subscribed", "subscription", timeout)

    def wait_first(self, topic, timeout=15):
        """Until the first message of `topic` is decoded (the bridge may lag on a busy machine:
        it runs at nice 10)."""
        return self.wait_event(lambda e: e == {"event": "first", "topic": topic}, f"{topic} message", timeout)

    def result(self, timeout=15):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        assert self.proc.wait(timeout) == 0, self.stderr()
        return load(self.out)

    def stderr(self):
        if self.proc.poll() is None:
            self.proc.kill()
        return self.proc.stderr.read()[-3000:]


def load(path):
    """The client's JSON, its spelt-out doubles ({"f64": "-0"}) back to floats (as test_foxglove's)."""
    return json.loads(path.read_text(), object_hook=lambda d: float(d["f64"]) if d.keys() == {"f64"} else d)


def rate_hz(msgs):
    """Messages a second over the span of their log times (the stamps: sim time, which a real-time
    run keeps to the wall clock), n - 1 intervals. On the stamps, not the receive times: a bridge
    that lagged on a busy machine hands over a burst at once, each message still at least
    1/max_rate after the one before it."""
    span = (int(msgs[-1]["log_time"]) - int(msgs[0]["log_time"])) / 1e9
    return (len(msgs) - 1) / span if span > 0 else float("inf")


def shifted_by_one_row(rows):
    """The control's CSV: each stamp given the next row's values."""
    times = sorted(rows)
    return {t: rows[n] for t, n in zip(times, times[1:])}


def test_a_live_run_reaches_a_foxglove_client_decimated_and_equal_to_the_csv(launch, bridge, tmp_path):
    br = bridge(*p(port=8765, max_rate=MAX_RATE))
    start = br.wait_event("start", 15)
    assert (start["port"], start["max_rate_hz"], sorted(start["topics"])) == (8765, MAX_RATE, sorted(TOPICS))
    client = LiveClient("ws://127.0.0.1:8765", tmp_path / "live.json")
    assert sorted(client.wait_subscribed()["topics"]) == sorted(TOPICS)
    t0 = time.monotonic()
    plant, rep = run_plant(launch, *p(mode="realtime", realtime_period=0.001, run_duration=2.0, publish_sensors=True,
                                      output_dir=tmp_path, max_fallback_share=1.0), controller=[], timeout=60)
    run_s = time.monotonic() - t0
    client.wait_first("/seat/injury_assessment")  # the run's last message
    time.sleep(0.3)
    doc = client.result()
    assert doc["server"] == {"name": "seat_foxglove_bridge", "capabilities": []}, doc["server"]  # read-only
    assert doc["errors"] == [] and doc["decode_errors"] == [], (doc["errors"], doc["decode_errors"][:5])
    for topic, type_name in TOPICS.items():
        ch = doc["channels"][topic]
        assert (ch["schema"], ch["schema_encoding"], ch["message_encoding"], ch["error"]) == (type_name, "ros2msg", "cdr", None), ch
    got = {t: ms for t, ms in doc["messages"].items()}
    msgs = {t: [m["msg"] for m in ms] for t, ms in got.items()}
    print("\nreceived:", {t: len(ms) for t, ms in got.items()}, f"over a {run_s:.1f} s run;",
          "Hz:", {t: round(rate_hz(ms)) for t, ms in got.items() if len(ms) > 1})

    # The values: each state and body-accelerations message is the CSV's row at its stamp.
    rows = csv_by_stamp(tmp_path / "semi-active.csv")
    n, jumps = states_equal_the_csv(msgs, rows)
    assert n == 6 * len(msgs["/seat/state"]) + 5 * len(msgs["/seat/body_accelerations"]) > 0, n
    print(f"{n} values equal the CSV ({jumps} seat accelerations within a force step)")
    for topic in ("/seat/state", "/seat/body_accelerations", "/seat/yield_force_command"):
        assert all(int(m["log_time"]) == stamp_ns(m["msg"]["header"]) for m in got[topic]), topic
    # The control: the same messages against the CSV one row off fail.
    with pytest.raises(AssertionError):
        states_equal_the_csv(msgs, shifted_by_one_row(rows))

    # The rate: at most max_rate a second per topic, and the stream does flow.
    for topic in STREAMS:
        ms = got.get(topic, [])
        # It flows (at nice 10 on a machine busy with other work it may get well under max_rate).
        assert len(ms) >= 20, (topic, len(ms))
        assert rate_hz(ms) <= MAX_RATE * (1 + RATE_MARGIN) + 1, (topic, rate_hz(ms))
    # Health and the result: /diagnostics (1 Hz, wall clock) and the assessment (== the report).
    assert any(s["name"] == "seat_plant_node: loop" for d in msgs["/diagnostics"] for s in d["status"]), msgs["/diagnostics"][:1]
    (a,) = msgs["/seat/injury_assessment"]
    assessment_equals_the_report(a, rep)

    # A client connecting after the run still gets the assessment (latched, as in ROS).
    late = LiveClient("ws://127.0.0.1:8765", tmp_path / "late.json")
    late.wait_subscribed()
    late.wait_first("/seat/injury_assessment")
    late_doc = late.result()
    assert [m["msg"] for m in late_doc["messages"]["/seat/injury_assessment"]] == [a]

    br.stop()
    counts = br.wait_event("exit", 1)["topics"]
    for topic, c in counts.items():
        # Nothing lost between the bridge and the client (the late client's assessment aside).
        assert c["forwarded"] == len(got.get(topic, [])), (topic, c)
        assert c["undecodable"] == 0, (topic, c)
    # It took what the plant published (best effort, keep-last: not every sample) and forwarded
    # a decimated part of it.
    c = counts["/seat/state"]
    assert c["forwarded"] < c["received"] <= rep["counters"]["states_published"], (c, rep["counters"]["states_published"])


@pytest.mark.parametrize("param, value, allowed", [
    ("port", "0", "[1, 65535]"), ("port", "70000", "[1, 65535]"), ("port", "8765.5", "whole number"),
    ("max_rate", "0.0", "(0, 10000] Hz"), ("max_rate", "-5.0", "(0, 10000] Hz"), ("max_rate", "20000.0", "(0, 10000] Hz"),
])
def test_a_bad_parameter_is_refused_naming_it_and_its_range(bridge, param, value, allowed):
    br = bridge("-p", f"{param}:={value}")
    assert br.wait(15) == 2
    err = br.stderr()
    assert f"`{param}`" in err and allowed in err, err
    assert br.events("start") == []


def test_a_port_in_use_is_refused_naming_it(bridge):
    first = bridge(*p(port=8771), name="first")
    first.wait_event("start", 15)
    second = bridge(*p(port=8771), name="second")
    assert second.wait(15) == 2
    assert "parameter `port`" in second.stderr() and "0.0.0.0:8771" in second.stderr(), second.stderr()
    first.stop()


def test_the_old_subprotocol_name_is_refused(bridge, tmp_path):
    """What an older Lichtblick meets: the SDK's server speaks foxglove.sdk.v1 only (HTTP 400 for
    foxglove.websocket.v1), so the README names the versions that connect."""
    br = bridge(*p(port=8772))
    br.wait_event("start", 15)
    old = LiveClient("ws://127.0.0.1:8772", tmp_path / "old.json", subprotocol="foxglove.websocket.v1")
    assert old.proc.wait(15) == 0
    assert any("400" in e for e in load(old.out)["errors"]), old.out.read_text()
    br.stop()
