"""A veth pair standing in for a lab network, made inside the test's private namespace (both
ends there, so nothing it carries leaves the namespace), for the localhost-only proofs: a node
in localhost-only mode must send nothing through it, a control run must."""
import contextlib
import pathlib
import subprocess
import time


def ip(*args):
    subprocess.run(["ip", *args], check=True, capture_output=True, text=True)


def tx_packets(dev):
    """Packets sent by `dev`: /proc/net/dev is per network namespace (sysfs is not, unless
    remounted)."""
    for line in pathlib.Path("/proc/net/dev").read_text().splitlines():
        name, _, rest = line.partition(":")
        if name.strip() == dev:
            return int(rest.split()[9])
    raise AssertionError(f"{dev} not in /proc/net/dev")


@contextlib.contextmanager
def veth_pair(a, b, addr_a, addr_b=None):
    """Creates a <-> b (addresses "10.x.y.z/24"; b's optional), up; removes it afterwards and
    asserts that it is gone."""
    subprocess.run(["ip", "link", "del", a], capture_output=True)
    ip("link", "add", a, "type", "veth", "peer", "name", b)
    try:
        for d in (a, b):
            # No IPv6: router solicitations / MLD reports would be counted as noise.
            try:
                pathlib.Path(f"/proc/sys/net/ipv6/conf/{d}/disable_ipv6").write_text("1")
            except OSError:
                pass
        ip("addr", "add", addr_a, "dev", a)
        if addr_b:
            ip("addr", "add", addr_b, "dev", b)
        ip("link", "set", a, "up")
        ip("link", "set", b, "up")
        time.sleep(0.5)
        yield
    finally:
        subprocess.run(["ip", "link", "del", a], capture_output=True)
        links = subprocess.run(["ip", "-o", "link", "show"], capture_output=True, text=True).stdout
        assert a not in links and b not in links, f"veth pair {a}/{b} not removed"
