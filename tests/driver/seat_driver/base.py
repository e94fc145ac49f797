"""The backend-neutral interface and the project's documented topic table.

A test only ever uses:

    d = open_driver(domain_id)
    sub = d.subscription("/seat/state", "SeatState", qos=None, depth=None)   # qos: documented one
    pub = d.publisher("/rig/seat_state", "SeatState")
    pub.wait_matched(5.0); sub.wait_matched(5.0)       # discovery, both ways
    pub.write(d.message("SeatState", header=d.header(t), seq=k, ...))
    for msg in sub.take(): ...                         # non-blocking; sub.wait(timeout) blocks
    d.endpoints()        # every DDS endpoint seen: ROS topic name, ROS type, kind, QoS
    d.topic_list()       # {topic: sorted types}, what `ros2 topic list -t` prints
    d.nodes()            # fully qualified node names (ros_discovery_info / rcl graph)
    d.get_parameters("/seat_plant_node", ["sink_rate"])            -> [6.71]
    d.set_parameters("/seat_plant_node", {"sink_rate": 8.0})       -> [(True, "")]
    d.close()

Messages are the backend's own classes (Cyclone IdlStructs or rclpy message classes) with the
.msg field names, so `msg.header.stamp.sec`, `msg.seq`, `msg.yield_force` read the same in both.
"""
from dataclasses import dataclass
import time


class BackendUnavailable(RuntimeError):
    pass


@dataclass(frozen=True)
class QosSpec:
    reliability: str   # "reliable" | "best_effort"
    durability: str    # "volatile" | "transient_local"
    depth: int         # KEEP_LAST depth

    def __str__(self):
        return f"{self.reliability}, {self.durability}, keep last {self.depth}"


SENSOR = QosSpec("best_effort", "volatile", 5)
#: msgs/src/qos.rs, per topic name relative to the node namespace (and /clock).
TOPIC_QOS = {
    "seat/state": SENSOR,
    "seat/body_accelerations": SENSOR,
    "seat/yield_force_command": QosSpec("reliable", "volatile", 1),
    "seat/injury_assessment": QosSpec("reliable", "transient_local", 1),
    "/clock": QosSpec("best_effort", "volatile", 1),
}
#: Readers that deliberately differ from their topic's writers (msgs/src/qos.rs): the plant reads
#: commands best effort (it matches the reliable writer, without head-of-line blocking).
READER_QOS = {
    ("seat/yield_force_command", "seat_plant_node"): QosSpec("best_effort", "volatile", 16),
}
#: ROS type of each topic (msgs/README.md).
TOPIC_TYPES = {
    "seat/state": "seat_msgs/msg/SeatState",
    "seat/body_accelerations": "seat_msgs/msg/BodyAccelerations",
    "seat/yield_force_command": "seat_msgs/msg/YieldForceCommand",
    "seat/injury_assessment": "seat_msgs/msg/InjuryAssessment",
    "/clock": "rosgraph_msgs/msg/Clock",
}
TYPE_BY_SHORT = {"SeatState": "seat_msgs/msg/SeatState",
                 "BodyAccelerations": "seat_msgs/msg/BodyAccelerations",
                 "YieldForceCommand": "seat_msgs/msg/YieldForceCommand",
                 "InjuryAssessment": "seat_msgs/msg/InjuryAssessment",
                 "Clock": "rosgraph_msgs/msg/Clock"}


def documented_qos(topic):
    """The documented QoS for an absolute or relative topic name (suffix match)."""
    if topic == "/clock":
        return TOPIC_QOS["/clock"]
    for rel, q in TOPIC_QOS.items():
        if rel != "/clock" and (topic == rel or topic.endswith("/" + rel)):
            return q
    return None


@dataclass(frozen=True)
class Endpoint:
    kind: str        # "publisher" | "subscription"
    topic: str       # ROS name, e.g. /seat/state (DDS rt/ prefix removed); services keep rq/rr
    type: str        # ROS type, e.g. seat_msgs/msg/SeatState
    qos: QosSpec
    participant: str  # participant key / gid, for grouping
    node: str = None  # fully qualified node owning it (ros_discovery_info), None if unknown


def ros_topic_name(dds_name):
    """rt/seat/state -> /seat/state; other prefixes (rq/, rr/, ros_discovery_info) unchanged."""
    return "/" + dds_name[3:] if dds_name.startswith("rt/") else dds_name


def ros_type_name(dds_type):
    """seat_msgs::msg::dds_::SeatState_ -> seat_msgs/msg/SeatState."""
    parts = dds_type.split("::")
    if len(parts) == 4 and parts[2] == "dds_" and parts[3].endswith("_"):
        return f"{parts[0]}/{parts[1]}/{parts[3][:-1]}"
    return dds_type


def wait_until(cond, timeout, step=0.01):
    """Polls cond() until truthy or timeout (s); returns its last value."""
    end = time.monotonic() + timeout
    while True:
        v = cond()
        if v or time.monotonic() >= end:
            return v
        time.sleep(step)


class Subscription:
    def take(self):
        """Every sample received since the last take (non-blocking), oldest first."""
        raise NotImplementedError

    def wait(self, timeout):
        """Blocks until a sample is available or timeout (s); True if one is."""
        raise NotImplementedError

    def matched(self):
        """Number of matched publishers."""
        raise NotImplementedError

    def wait_matched(self, timeout, n=1):
        return wait_until(lambda: self.matched() >= n, timeout)

    def take_until(self, pred, timeout):
        """Takes samples until pred(sample) is true; returns (that sample or None, all taken)."""
        got = []
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for s in self.take():
                got.append(s)
                if pred(s):
                    return s, got
            self.wait(min(0.05, max(0.0, end - time.monotonic())))
        return None, got


class Publisher:
    def write(self, msg):
        raise NotImplementedError

    def matched(self):
        """Number of matched subscriptions."""
        raise NotImplementedError

    def wait_matched(self, timeout, n=1):
        return wait_until(lambda: self.matched() >= n, timeout)


class Driver:
    backend = "?"

    def subscription(self, topic, type_name, qos=None, depth=None) -> Subscription:
        """topic: absolute ROS name; type_name: SeatState, BodyAccelerations, YieldForceCommand,
        InjuryAssessment or Clock; qos: QosSpec (default: the documented one for the topic);
        depth: reader history depth override (keep everything a test wants to count)."""
        raise NotImplementedError

    def publisher(self, topic, type_name, qos=None) -> Publisher:
        raise NotImplementedError

    def message(self, type_name, **fields):
        raise NotImplementedError

    def header(self, t, frame_id="seat_base"):
        """std_msgs/Header at t seconds, quantised like the nodes (round(t*1e9) ns)."""
        raise NotImplementedError

    def endpoints(self):
        raise NotImplementedError

    def topic_list(self):
        out = {}
        for e in self.endpoints():
            if e.topic.startswith("/"):
                out.setdefault(e.topic, set()).add(e.type)
        return {k: sorted(v) for k, v in sorted(out.items())}

    def nodes(self):
        raise NotImplementedError

    def get_parameters(self, node, names, timeout=5.0):
        raise NotImplementedError

    def set_parameters(self, node, values, timeout=5.0):
        raise NotImplementedError

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


QOS_BY_TYPE = {"SeatState": TOPIC_QOS["seat/state"], "BodyAccelerations": TOPIC_QOS["seat/body_accelerations"],
               "YieldForceCommand": TOPIC_QOS["seat/yield_force_command"],
               "InjuryAssessment": TOPIC_QOS["seat/injury_assessment"], "Clock": TOPIC_QOS["/clock"]}


def qos_for(topic, qos, type_name=None):
    """The QoS to use: given, else the documented one for the topic, else (a remapped topic
    such as /rig/seat_state) the one the nodes use for that type."""
    q = qos or documented_qos(topic) or QOS_BY_TYPE.get(type_name)
    if q is None:
        raise ValueError(f"no documented QoS for {topic}: pass qos=QosSpec(...)")
    return q


def stamp_seconds(header):
    """Seconds of a header stamp, exactly as the nodes compute it (sec + nanosec*1e-9)."""
    return header.stamp.sec + header.stamp.nanosec * 1e-9


def split_nanos(t):
    """(sec, nanosec) of t seconds like Rust's `(t * 1e9).round() as i64` (half away from 0)."""
    import math
    x = t * 1e9
    n = int(math.copysign(math.floor(abs(x) + 0.5), x))
    return n // 1_000_000_000, n % 1_000_000_000
