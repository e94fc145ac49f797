"""Hostile traffic on the DDS ports costs nothing: DATA_FRAGs from forged GUIDs claiming huge
samples (third_party/PATCHES.md, 2: RustDDS 0.15.1 zero-fills a buffer of whatever size the
first fragment claims, from any sender) and random datagrams to every port of a node. The node
stays up, its resident memory stays within a few MB, and the pair still runs a crash after it."""
import os
import random
import re
import socket
import struct
import subprocess
import time

from testlib import p, run_plant

ENTITY_SEDP_PUBLICATIONS_WRITER = bytes.fromhex("000003c2")
ENTITY_SPDP_WRITER = bytes.fromhex("000100c2")
ENTITY_UNKNOWN = bytes(4)


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))


def udp_ports(pid):
    out = subprocess.run(["ss", "-uanp"], capture_output=True, text=True, check=True).stdout
    ports = set()
    for line in out.splitlines():
        if f"pid={pid}," in line:
            ports.add(int(line.split()[3].rsplit(":", 1)[1]))
    return sorted(ports)


def data_frag(writer_id, sn, sample_size, prefix):
    """One RTPS message: header + DATA_FRAG (little endian) carrying 1 fragment of 16 bytes."""
    header = b"RTPS" + bytes([2, 3]) + b"\x01\x0f" + prefix
    payload = bytes(16)
    body = struct.pack("<HH", 0, 28) + ENTITY_UNKNOWN + writer_id + struct.pack("<iI", 0, sn)
    body += struct.pack("<IHHI", 1, 1, 16, sample_size) + payload
    return header + struct.pack("<BBH", 0x16, 0x01, len(body)) + body


def test_forged_fragments_and_random_datagrams_cost_no_memory(launch, domain):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    time.sleep(1.0)  # let its own allocations settle
    pid = ctrl.proc.pid
    ports = udp_ports(pid)
    assert ports, "the controller has no UDP sockets?"
    before = rss_kib(pid)
    mcast = ("239.255.0.1", 7400 + 250 * domain)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
    targets = [mcast] + [("127.0.0.1", port) for port in ports]
    # 256 MiB claimed per packet, 4 sequence numbers per forged writer, to SEDP and SPDP readers.
    for i, writer in enumerate([ENTITY_SEDP_PUBLICATIONS_WRITER, ENTITY_SPDP_WRITER]):
        for sn in range(1, 5):
            msg = data_frag(writer, sn, 256 << 20, bytes([0xAB, i]) + os.urandom(10))
            for t in targets:
                s.sendto(msg, t)
    rng = random.Random(7)
    for k in range(10_000):
        junk = (b"RTPS\x02\x03\x01\x0f" if k % 2 else b"") + rng.randbytes(rng.randrange(1, 600))
        s.sendto(junk, targets[k % len(targets)])
    # A forged GUID the node has matched: this very participant's own (Cyclone's) SEDP writer,
    # its prefix announced in SPDP for all to read. 60 MiB claims, 4 sequence numbers.
    from cyclonedds.domain import DomainParticipant
    dp = DomainParticipant(domain)
    time.sleep(1.5)  # discovered both ways
    prefix = dp.guid.bytes[:12]
    for sn in range(1000, 1004):
        msg = data_frag(ENTITY_SEDP_PUBLICATIONS_WRITER, sn, 60 << 20, prefix)
        for t in targets:
            s.sendto(msg, t)
    time.sleep(1.5)
    assert ctrl.proc.poll() is None, f"the controller died:\n{ctrl.stderr_tail()}"
    after = rss_kib(pid)
    print(f"\ncontroller RSS {before} KiB -> {after} KiB after 8 forged 256 MiB DATA_FRAGs from unknown GUIDs, "
          f"4 forged 60 MiB ones from a matched GUID and 10000 random datagrams to {len(targets)} ports")
    assert after - before < 8 * 1024, (before, after)
    # It still does its job: a crash through the pair, closed loop.
    plant, rep = run_plant(launch, *p(run_duration=0.05), controller=None)
    c = rep["counters"]
    assert c["commands_received"] == c["states_published"] == 500 and c["fallback_activations"] == 0, c
    ctrl.stop()
