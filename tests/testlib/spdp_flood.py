"""A participant re-announcing itself in discovery as fast as it can: one real SPDP announcement
(captured from the domain's multicast group, so every field is what a DDS participant sends)
replayed with a fresh sequence number each time, so each copy is a new sample to every
participant's SPDP reader, not a duplicate it may drop unread.

    python -m testlib.spdp_flood --domain 7 --seconds 5 [--rate 10000] [--exclude PREFIX_HEX ...]

prints {"event": "exit", "sent": N, "per_s": R, "guid_prefix": "..."}."""
import argparse
import json
import socket
import struct
import time

SPDP_WRITER = bytes.fromhex("000100c2")
DATA = 0x15


def spdp_group(domain):
    """The SPDP multicast locator of `domain` (DDSI-RTPS 9.6.1.1: PB 7400, DG 250, d0 0)."""
    return "239.255.0.1", 7400 + 250 * domain


def spdp_sn_offset(datagram):
    """Offset of the SPDP writer's DATA sequence number (its low 32 bits) in an RTPS message,
    or None if the message holds no SPDP DATA."""
    if datagram[:4] != b"RTPS":
        return None
    at = 20
    while at + 4 <= len(datagram):
        kind, flags = datagram[at], datagram[at + 1]
        length = int.from_bytes(datagram[at + 2:at + 4], "little" if flags & 1 else "big")
        if kind == DATA and datagram[at + 12:at + 16] == SPDP_WRITER:
            return at + 20
        if length == 0:
            return None
        at += 4 + length
    return None


def capture(domain, exclude=(), timeout=10.0):
    """The first SPDP announcement heard on `domain`'s group from a participant whose GUID
    prefix (hex) is not in `exclude`: (datagram, prefix hex)."""
    group, port = spdp_group(domain)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.bind(("", port))
    s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, struct.pack("4s4s", socket.inet_aton(group), socket.inet_aton("0.0.0.0")))
    s.settimeout(timeout)
    try:
        while True:
            data, _ = s.recvfrom(65536)
            prefix = data[8:20].hex()
            if spdp_sn_offset(data) is not None and prefix not in exclude:
                return data, prefix
    finally:
        s.close()


def flood(datagram, domain, seconds, rate=0.0):
    """Sends `datagram` to the SPDP group for `seconds`, `rate` per second (0: as fast as one
    thread can), its sequence number counting up from 1,000,000; the number sent."""
    at = spdp_sn_offset(datagram)
    little = datagram[at - 20 + 1] & 1
    msg = bytearray(datagram)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
    dest = spdp_group(domain)
    sent, sn = 0, 1_000_000
    t0 = time.monotonic()
    end = t0 + seconds
    burst = 256 if rate <= 0 else max(1, int(rate / 1000))
    while True:
        if rate > 0:
            ahead = t0 + sent / rate - time.monotonic()
            if ahead > 0:
                time.sleep(ahead)
        for _ in range(burst):
            msg[at:at + 4] = sn.to_bytes(4, "little" if little else "big")
            try:
                s.sendto(msg, dest)
                sent += 1
            except BlockingIOError:
                pass
            sn += 1
        if time.monotonic() >= end:
            return sent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--rate", type=float, default=0.0, help="announcements per second (0: flat out)")
    ap.add_argument("--exclude", nargs="*", default=[], help="GUID prefixes (hex) not to capture")
    a = ap.parse_args()
    datagram, prefix = capture(a.domain, set(a.exclude))
    t0 = time.monotonic()
    n = flood(datagram, a.domain, a.seconds, a.rate)
    wall = time.monotonic() - t0
    print(json.dumps({"event": "exit", "sent": n, "per_s": n / wall, "guid_prefix": prefix}), flush=True)


if __name__ == "__main__":
    main()
