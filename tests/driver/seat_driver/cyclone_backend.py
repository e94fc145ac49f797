"""The `cyclonedds` backend: Eclipse Cyclone DDS's Python binding with ROS 2 naming.

ROS topic /seat/state = DDS topic rt/seat/state, type seat_msgs/msg/SeatState = DDS type
seat_msgs::msg::dds_::SeatState_, plain CDR (XCDR1; an XCDR2 writer never matches RustDDS).
Parameter services: ros2-client (the nodes' ROS library) serves them with the "Enhanced"
RPC-over-DDS mapping (no header in the payload; the reply carries the request's identity as
inline QoS), so a Cyclone client writes the bare request on rq/<node>/get_parametersRequest and,
being the only client in flight, takes the reply from rr/<node>/get_parametersReply.
"""
import threading
import time

from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication, BuiltinTopicDcpsSubscription
from cyclonedds.core import Policy, Qos, ReadCondition, ViewState, SampleState, InstanceState, WaitSet
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from testlib import seat_types  # every seat_msgs IdlStruct (tests/testlib/seat_types.py)

from . import base, ros_types

XCDR1 = Policy.DataRepresentation(use_cdrv0_representation=True)


def to_cyclone_qos(q: base.QosSpec, depth=None):
    rel = (Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100))
           if q.reliability == "reliable" else Policy.Reliability.BestEffort)
    dur = Policy.Durability.TransientLocal if q.durability == "transient_local" else Policy.Durability.Volatile
    return Qos(rel, dur, Policy.History.KeepLast(depth or q.depth), XCDR1)


def from_cyclone_qos(q):
    rel = "best_effort"
    dur = "volatile"
    depth = 1
    try:
        r = q[Policy.Reliability]
        rel = "best_effort" if r == Policy.Reliability.BestEffort else "reliable"
    except KeyError:
        pass
    try:
        d = q[Policy.Durability]
        dur = {Policy.Durability.Volatile: "volatile",
               Policy.Durability.TransientLocal: "transient_local",
               Policy.Durability.Transient: "transient",
               Policy.Durability.Persistent: "persistent"}.get(d, str(d))
    except KeyError:
        pass
    try:
        h = q[Policy.History]
        depth = h.depth if hasattr(h, "depth") else -1  # -1: keep all
    except KeyError:
        pass
    return base.QosSpec(rel, dur, depth)


class _Sub(base.Subscription):
    def __init__(self, dp, dds_topic, cls, qos):
        self.cls = cls
        self.topic = Topic(dp, dds_topic, cls, qos=qos)
        self.reader = DataReader(dp, self.topic, qos=qos)
        self.cond = ReadCondition(self.reader, ViewState.Any | SampleState.Any | InstanceState.Any)
        self.ws = WaitSet(dp)
        self.ws.attach(self.cond)

    def take(self):
        out = []
        while True:
            batch = self.reader.take(N=256)
            out.extend(s for s in batch if isinstance(s, self.cls))
            if len(batch) < 256:
                return out

    def wait(self, timeout):
        return self.ws.wait(duration(seconds=max(0.0, timeout))) > 0

    def matched(self):
        return self.reader.get_subscription_matched_status().current_count


class _Pub(base.Publisher):
    def __init__(self, dp, dds_topic, cls, qos):
        self.topic = Topic(dp, dds_topic, cls, qos=qos)
        self.writer = DataWriter(dp, self.topic, qos=qos)

    def write(self, msg):
        self.writer.write(msg)

    def matched(self):
        return self.writer.get_publication_matched_status().current_count


def dds_topic(topic):
    if not topic.startswith("/"):
        raise ValueError(f"{topic}: give an absolute ROS topic name")
    return "rt" + topic


class CycloneDriver(base.Driver):
    backend = "cyclonedds"

    def __init__(self, domain_id):
        self.domain_id = domain_id
        self.dp = DomainParticipant(domain_id)
        self._pubs = BuiltinDataReader(self.dp, BuiltinTopicDcpsPublication)
        self._subs = BuiltinDataReader(self.dp, BuiltinTopicDcpsSubscription)
        self._endpoints = {}
        info_qos = Qos(Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100)),
                       Policy.Durability.TransientLocal, Policy.History.KeepLast(100), XCDR1)
        t = Topic(self.dp, "ros_discovery_info", ros_types.ParticipantEntitiesInfo, qos=info_qos)
        self._info = DataReader(self.dp, t, qos=info_qos)
        self._participants = {}
        self._owner = {}
        self._services = {}
        self._lock = threading.Lock()

    # --- topics -------------------------------------------------------------------------------
    def subscription(self, topic, type_name, qos=None, depth=None):
        q = base.qos_for(topic, qos, type_name)
        return _Sub(self.dp, dds_topic(topic), seat_types.TYPES[type_name], to_cyclone_qos(q, depth))

    def publisher(self, topic, type_name, qos=None):
        q = base.qos_for(topic, qos, type_name)
        return _Pub(self.dp, dds_topic(topic), seat_types.TYPES[type_name], to_cyclone_qos(q))

    def message(self, type_name, **fields):
        return seat_types.TYPES[type_name](**fields)

    def header(self, t, frame_id="seat_base"):
        sec, nsec = base.split_nanos(t)
        return seat_types.Header(stamp=seat_types.Time(sec=sec, nanosec=nsec), frame_id=frame_id)

    # --- graph --------------------------------------------------------------------------------
    def _poll_graph(self):
        for reader, kind in ((self._pubs, "publisher"), (self._subs, "subscription")):
            for s in reader.take(N=1000):
                if not hasattr(s, "topic_name"):
                    continue
                if s.topic_name is None:  # disposed: the endpoint is gone
                    self._endpoints.pop(s.key.bytes, None)
                    continue
                if s.participant_key == self.dp.guid:
                    continue  # our own endpoints: not part of the graph under test
                self._endpoints[s.key.bytes] = (kind, s)
        for s in self._info.take(N=100):
            if isinstance(s, ros_types.ParticipantEntitiesInfo):
                self._participants[bytes(s.gid.data)] = s.node_entities_info_seq
        self._owner = {}
        for infos in self._participants.values():
            for n in infos:
                fqn = n.node_namespace.rstrip("/") + "/" + n.node_name
                for g in list(n.reader_gid_seq) + list(n.writer_gid_seq):
                    self._owner[bytes(g.data)] = fqn

    def endpoints(self):
        self._poll_graph()
        return [base.Endpoint(kind, base.ros_topic_name(s.topic_name), base.ros_type_name(s.type_name),
                              from_cyclone_qos(s.qos), str(s.participant_key), self._owner.get(key))
                for key, (kind, s) in self._endpoints.items()]

    def nodes(self):
        self._poll_graph()
        return sorted({n.node_namespace.rstrip("/") + "/" + n.node_name
                       for infos in self._participants.values() for n in infos})

    # --- parameter services -------------------------------------------------------------------
    def _service(self, node, srv, req_cls, resp_cls):
        key = (node, srv, req_cls)
        if key not in self._services:
            q = Qos(Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100)),
                    Policy.Durability.Volatile, Policy.History.KeepLast(1), XCDR1)
            name = node.rstrip("/") + "/" + srv
            rq = _Pub(self.dp, "rq" + name + "Request", req_cls, q)
            rr = _Sub(self.dp, "rr" + name + "Reply", resp_cls, q)
            self._services[key] = (rq, rr)
        return self._services[key]

    def call(self, node, srv, req_cls, resp_cls, request, timeout=5.0, retries=2):
        """One service call: the bare request (ros2-client's Enhanced mapping); None on timeout.

        Matching is asymmetric: our request writer can match the server's reader before the
        server's reply writer knows our reply reader, and a volatile reply to an unknown reader
        is lost. So a first call waits a moment after matching, and an unanswered request is
        re-sent (get/set of the same values are idempotent)."""
        first = (node, srv, req_cls) not in self._services
        rq, rr = self._service(node, srv, req_cls, resp_cls)
        if not (rq.wait_matched(timeout) and rr.wait_matched(timeout)):
            raise TimeoutError(f"{node}/{srv}: service not discovered within {timeout} s")
        if first:
            time.sleep(0.5)
        for _ in range(retries + 1):
            rr.take()  # drop any stale reply
            rq.write(request)
            got, _ = rr.take_until(lambda s: True, timeout / (retries + 1))
            if got is not None:
                return got
        return None

    def get_parameters(self, node, names, timeout=5.0):
        r = self.call(node, "get_parameters", ros_types.GetParametersRequest,
                      ros_types.GetParametersResponse, ros_types.GetParametersRequest(names=list(names)), timeout)
        if r is None:
            raise TimeoutError(f"{node}/get_parameters: no reply within {timeout} s")
        return [ros_types.from_parameter_value(v) for v in r.values]

    def set_parameters(self, node, values, timeout=5.0):
        req = ros_types.SetParametersRequest(parameters=[
            ros_types.Parameter(name=k, value=ros_types.to_parameter_value(v)) for k, v in values.items()])
        r = self.call(node, "set_parameters", ros_types.SetParametersRequest,
                      ros_types.SetParametersResponse, req, timeout)
        if r is None:
            raise TimeoutError(f"{node}/set_parameters: no reply within {timeout} s")
        return [(x.successful, x.reason) for x in r.results]

    def describe_parameters(self, node, names, timeout=5.0):
        """`ros2 param describe`: {name: ParameterDescriptor} over rcl_interfaces/DescribeParameters."""
        r = self.call(node, "describe_parameters", ros_types.DescribeParametersRequest,
                      ros_types.DescribeParametersResponse, ros_types.DescribeParametersRequest(names=list(names)), timeout)
        if r is None:
            raise TimeoutError(f"{node}/describe_parameters: no reply within {timeout} s")
        return {d.name: d for d in r.descriptors}

    def close(self):
        self._services.clear()
        # Entities go with the participant; give the goodbye messages a moment.
        del self.dp
        time.sleep(0.05)
