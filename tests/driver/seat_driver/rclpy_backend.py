"""The `rclpy` backend, for a lab's ROS 2 machine (Jazzy or later: rclpy plus a colcon-built
seat_msgs sourced, see LAB.md). Not exercised in CI (no ROS 2 distribution can be installed
there); importing this module without rclpy raises ImportError, which seat_driver.open_driver
reports as BackendUnavailable.

One rclpy Context per Driver (domain_id from the argument), one node, a SingleThreadedExecutor
spun in a background thread; received samples are queued for take()."""
import collections
import threading
import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy, HistoryPolicy
from rcl_interfaces.srv import GetParameters, SetParameters
from rcl_interfaces.msg import Parameter, ParameterValue
import builtin_interfaces.msg
import std_msgs.msg
import rosgraph_msgs.msg
import seat_msgs.msg

from . import base, params

_TYPES = {
    "SeatState": seat_msgs.msg.SeatState,
    "BodyAccelerations": seat_msgs.msg.BodyAccelerations,
    "YieldForceCommand": seat_msgs.msg.YieldForceCommand,
    "InjuryAssessment": seat_msgs.msg.InjuryAssessment,
    "Clock": rosgraph_msgs.msg.Clock,
}


def to_rclpy_qos(q: base.QosSpec, depth=None):
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth or q.depth,
        reliability=ReliabilityPolicy.RELIABLE if q.reliability == "reliable" else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if q.durability == "transient_local" else DurabilityPolicy.VOLATILE)


def from_rclpy_qos(p):
    rel = "reliable" if p.reliability == ReliabilityPolicy.RELIABLE else "best_effort"
    dur = "transient_local" if p.durability == DurabilityPolicy.TRANSIENT_LOCAL else "volatile"
    return base.QosSpec(rel, dur, p.depth)


class _Sub(base.Subscription):
    def __init__(self, node, topic, cls, qos):
        self._node, self._topic = node, topic
        self._q = collections.deque()
        self._cv = threading.Condition()
        self.sub = node.create_subscription(cls, topic, self._cb, qos)

    def _cb(self, msg):
        with self._cv:
            self._q.append(msg)
            self._cv.notify_all()

    def take(self):
        with self._cv:
            out = list(self._q)
            self._q.clear()
            return out

    def wait(self, timeout):
        with self._cv:
            return self._cv.wait_for(lambda: bool(self._q), timeout)

    def matched(self):
        return self._node.count_publishers(self._topic)


class _Pub(base.Publisher):
    def __init__(self, node, topic, cls, qos):
        self.pub = node.create_publisher(cls, topic, qos)

    def write(self, msg):
        self.pub.publish(msg)

    def matched(self):
        return self.pub.get_subscription_count()


class RclpyDriver(base.Driver):
    backend = "rclpy"

    def __init__(self, domain_id):
        self.ctx = Context()
        rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node("seat_driver", context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self._spin = threading.Thread(target=self._run, daemon=True)
        self._stop = False
        self._spin.start()

    def _run(self):
        while not self._stop and self.ctx.ok():
            self.ex.spin_once(timeout_sec=0.01)

    def subscription(self, topic, type_name, qos=None, depth=None):
        return _Sub(self.node, topic, _TYPES[type_name], to_rclpy_qos(base.qos_for(topic, qos, type_name), depth))

    def publisher(self, topic, type_name, qos=None):
        return _Pub(self.node, topic, _TYPES[type_name], to_rclpy_qos(base.qos_for(topic, qos, type_name)))

    def message(self, type_name, **fields):
        return _TYPES[type_name](**fields)

    def header(self, t, frame_id="seat_base"):
        sec, nsec = base.split_nanos(t)
        return std_msgs.msg.Header(stamp=builtin_interfaces.msg.Time(sec=sec, nanosec=nsec), frame_id=frame_id)

    def endpoints(self):
        out = []
        for topic, _types in self.node.get_topic_names_and_types():
            for kind, infos in (("publisher", self.node.get_publishers_info_by_topic(topic)),
                                ("subscription", self.node.get_subscriptions_info_by_topic(topic))):
                for i in infos:
                    if i.node_name == self.node.get_name():
                        continue
                    fqn = i.node_namespace.rstrip("/") + "/" + i.node_name
                    out.append(base.Endpoint(kind, topic, i.topic_type, from_rclpy_qos(i.qos_profile), fqn, fqn))
        return out

    def nodes(self):
        return sorted((ns.rstrip("/") + "/" + n) for n, ns in self.node.get_node_names_and_namespaces()
                      if n != self.node.get_name())

    def _call(self, srv_type, name, req, timeout):
        cli = self.node.create_client(srv_type, name)
        try:
            if not cli.wait_for_service(timeout_sec=timeout):
                raise TimeoutError(f"{name}: service not available within {timeout} s")
            fut = cli.call_async(req)
            end = time.monotonic() + timeout
            while not fut.done() and time.monotonic() < end:
                time.sleep(0.01)
            if not fut.done():
                raise TimeoutError(f"{name}: no reply within {timeout} s")
            return fut.result()
        finally:
            self.node.destroy_client(cli)

    def get_parameters(self, node, names, timeout=5.0):
        r = self._call(GetParameters, node.rstrip("/") + "/get_parameters",
                       GetParameters.Request(names=list(names)), timeout)
        return [params.from_parameter_value(v) for v in r.values]

    def set_parameters(self, node, values, timeout=5.0):
        plist = []
        for k, v in values.items():
            plist.append(Parameter(name=k, value=ParameterValue(**params.fields_for(v))))
        r = self._call(SetParameters, node.rstrip("/") + "/set_parameters",
                       SetParameters.Request(parameters=plist), timeout)
        return [(x.successful, x.reason) for x in r.results]

    def close(self):
        self._stop = True
        self._spin.join(1.0)
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)
