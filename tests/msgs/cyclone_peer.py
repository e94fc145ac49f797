#!/usr/bin/env python3
"""Cyclone DDS (Python) side of the live interop test; the mirror of msgs/src/bin/seat_msgs_interop.

For every type T: subscribe to `rt/interop/rust_to_peer/T` and check that each received sample,
re-encoded by Cyclone, equals the encoding of one case of testlib.seat_types.cases() (a bit-exact check
of every field); publish the cases, one per type per 50 ms round, on `rt/interop/peer_to_rust/T`.
QoS per type as msgs/src/qos.rs chooses for the topic carrying it.

Exit 0 when every case arrived bit-exact, nothing else arrived, and --linger seconds passed since.
Usage: PYTHONPATH=tests cyclone_peer.py [--timeout S] [--linger S]   (ROS_DOMAIN_ID honoured;
test_interop_cyclone.py runs it so)
"""
import argparse
import os
import sys
import time

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

USAGE = ".venv/bin/python tests/msgs/cyclone_peer.py [--timeout S] [--linger S]"
try:
    from testlib import seat_types
except ModuleNotFoundError as e:  # run by hand without tests/ on the import path
    sys.exit(f"{e}: run it with tests/ on the import path: PYTHONPATH=tests {USAGE}")

XCDR1 = Policy.DataRepresentation(use_cdrv0_representation=True)


def qos_for(type_name):
    """Mirror of qos_for() in the Rust interop binary (and of msgs/src/qos.rs)."""
    reliable = Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100))
    if type_name in ("SeatState", "BodyAccelerations"):  # REP 2003 sensor data
        return Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile,
                   Policy.History.KeepLast(5), XCDR1)
    if type_name == "YieldForceCommand":
        return Qos(reliable, Policy.Durability.Volatile, Policy.History.KeepLast(1), XCDR1)
    if type_name == "InjuryAssessment":
        return Qos(reliable, Policy.Durability.TransientLocal, Policy.History.KeepLast(1), XCDR1)
    if type_name == "Clock":
        return Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile,
                   Policy.History.KeepLast(1), XCDR1)
    return Qos(reliable, Policy.Durability.Volatile, Policy.History.KeepLast(10), XCDR1)


class Pair:
    def __init__(self, dp, type_name, cases):
        cls = seat_types.TYPES[type_name]
        q = qos_for(type_name)
        self.name = type_name
        self.cases = cases
        self.encoded = [seat_types.encode(m) for _, m in cases]
        self.writer = DataWriter(dp, Topic(dp, f"rt/interop/peer_to_rust/{type_name}", cls, qos=q), qos=q)
        self.reader = DataReader(dp, Topic(dp, f"rt/interop/rust_to_peer/{type_name}", cls, qos=q), qos=q)
        self.received = set()
        self.mismatches = 0

    def publish(self, rnd):
        self.writer.write(self.cases[rnd % len(self.cases)][1])

    def drain(self):
        for s in self.reader.take(N=64):
            if not isinstance(s, seat_types.TYPES[self.name]):
                continue  # an invalid sample (instance state change), not data
            data = seat_types.encode(s)
            if data in self.encoded:
                case = self.cases[self.encoded.index(data)][0]
                if case not in self.received:
                    print(f"cyclone: received {self.name}.{case} bit-exact", flush=True)
                self.received.add(case)
            else:
                self.mismatches += 1
                print(f"cyclone: MISMATCH {self.name}: {data[:96].hex()}...", file=sys.stderr, flush=True)

    def done(self):
        return len(self.received) == len(self.cases)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--timeout", type=float, default=40.0)
    ap.add_argument("--linger", type=float, default=3.0)
    a = ap.parse_args()
    dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "0")))
    pairs = [Pair(dp, name, cases) for name, cases in seat_types.cases().items()]
    start = time.monotonic()
    done_at = None
    rnd = 0
    next_round = start
    while True:
        now = time.monotonic()
        if now >= next_round:
            for p in pairs:
                p.publish(rnd)
            rnd += 1
            next_round = now + 0.05
        for p in pairs:
            p.drain()
        if done_at is None and all(p.done() for p in pairs):
            print(f"cyclone: all cases from rust received after {now - start:.2f} s", flush=True)
            done_at = now
        if done_at is not None and now - done_at >= a.linger:
            break
        if now - start >= a.timeout:
            break
        time.sleep(0.002)
    passed = sum(1 for p in pairs if p.done() and p.mismatches == 0)
    for p in pairs:
        if not (p.done() and p.mismatches == 0):
            missing = [c for c, _ in p.cases if c not in p.received]
            print(f"cyclone: {p.name} from rust: missing {missing}, {p.mismatches} mismatching",
                  file=sys.stderr)
    print(f"interop cyclone<-rust: {passed} types passed, {len(pairs) - passed} failed", flush=True)
    sys.exit(0 if passed == len(pairs) else 1)


if __name__ == "__main__":
    main()
