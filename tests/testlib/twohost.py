"""Two "machines" inside the test's own private network namespace (tests/two_hosts): two child
network namespaces, A and B, each holding only its loopback and one end of a veth pair, the lab
network between them (10.77.0.1/24 on A, 10.77.0.2/24 on B, multicast routed onto the veth).
A process on A reaches one on B only through that link: there is no loopback between them, and
DDS discovery crosses it by multicast as on a lab's LAN. Everything stays inside the test's
namespace (tests/conftest.py's rule): the veth is created inside A with its peer placed straight
into B, so the test's own namespace never holds an interface other than loopback.

Each host is held open by a `unshare --net sleep infinity` process; commands run inside it with
`nsenter -t PID -n` (only the network namespace changes: the file system, /tmp and the test's
log directory are shared). Closing the context kills every process left in either namespace,
then asserts the namespaces (and with them the veth and any nftables rule) are gone.

Link faults (nftables; this kernel has no netem, so no injected delay):
- `loss(percent)`: that share of the UDP datagrams each host sends on the link is dropped (both
  directions, each datagram once: a lossy link, loopback untouched);
- `cut()` / `restore()`: every packet on the link dropped both ways (at A's end), the hosts'
  interfaces left up (a switch that stops forwarding, a cable pulled between two switches:
  neither machine is told, packets just vanish, the worst case for the loop);
- `carrier_down()` / `carrier_up()`: B's end set down, so A sees NO-CARRIER (a cable pulled at
  A's NIC as A sees it; veth has no `carrier off` of its own, so B's end is administratively down
  and loses its routes, which `carrier_up` puts back as a network manager would).
"""
import contextlib
import os
import pathlib
import signal
import subprocess
import time

from .node import Node
from .paths import CONTROLLER, PLANT

NFT_TABLE = "seat_link"


class Host:
    """One machine: the holder process of its network namespace, its link device and address."""

    def __init__(self, name, dev, addr):
        self.name, self.dev, self.addr = name, dev, addr
        self.holder = subprocess.Popen(["unshare", "--net", "sleep", "infinity"])
        self.pid = self.holder.pid
        # The holder is in its own namespace once unshare has exec'd sleep.
        me = os.readlink("/proc/self/ns/net")
        deadline = time.monotonic() + 5
        while os.readlink(f"/proc/{self.pid}/ns/net") == me:
            assert time.monotonic() < deadline, f"host {name}: unshare --net never entered a namespace"
            time.sleep(0.01)
        self.netns = os.readlink(f"/proc/{self.pid}/ns/net")

    def prefix(self):
        """The command prefix that runs a program on this host."""
        return ["nsenter", "-t", str(self.pid), "-n", "--"]

    def run(self, *argv, check=True):
        """Runs argv on this host; returns the CompletedProcess (text output)."""
        out = subprocess.run([*self.prefix(), *map(str, argv)], capture_output=True, text=True)
        if check and out.returncode != 0:
            raise AssertionError(f"host {self.name}: {' '.join(map(str, argv))} -> exit {out.returncode}: {out.stderr}")
        return out

    def nft(self, *args):
        self.run("nft", *args)

    def dev_counters(self, dev=None):
        """(rx packets, tx packets) of `dev` (default: the link) as this host counts them."""
        dev = dev or self.dev
        for line in pathlib.Path(f"/proc/{self.pid}/net/dev").read_text().splitlines():
            name, _, rest = line.partition(":")
            if name.strip() == dev:
                f = rest.split()
                return int(f[1]), int(f[9])
        raise AssertionError(f"host {self.name}: {dev} not in its /proc/net/dev")

    def processes(self):
        """Pids of every process in this host's network namespace but its holder."""
        out = []
        for d in pathlib.Path("/proc").iterdir():
            if not d.name.isdigit() or int(d.name) == self.pid:
                continue
            try:
                if os.readlink(d / "ns" / "net") == self.netns:
                    out.append(int(d.name))
            except OSError:
                pass
        return out


class TwoHosts:
    """Hosts `a` and `b` joined by one veth pair; node launching and link faults."""

    def __init__(self, log_dir, env_of):
        self.log_dir = pathlib.Path(log_dir)
        self.env_of = env_of  # base environment of a node (testlib.pair.base_env bound to a domain)
        self.nodes = []
        self.a = Host("A", "lab0", "10.77.0.1/24")
        try:
            self.b = Host("B", "lab1", "10.77.0.2/24")
        except BaseException:
            self.a.holder.kill()
            raise
        try:
            self._link()
        except BaseException:
            self.close()
            raise

    def _link(self):
        a, b = self.a, self.b
        a.run("ip", "link", "add", a.dev, "type", "veth", "peer", "name", b.dev, "netns", b.pid)
        for h in (a, b):
            # No IPv6: router solicitations / MLD reports would be traffic of no one's.
            h.run("sysctl", "-q", "-w", f"net.ipv6.conf.{h.dev}.disable_ipv6=1")
            h.run("ip", "link", "set", "lo", "up")
            h.run("ip", "addr", "add", h.addr, "dev", h.dev)
            h.run("ip", "link", "set", h.dev, "multicast", "on", "up")
            self._routes(h)
        deadline = time.monotonic() + 5
        while "LOWER_UP" not in a.run("ip", "-o", "link", "show", a.dev).stdout:
            assert time.monotonic() < deadline, a.run("ip", "-o", "link", "show", a.dev).stdout
            time.sleep(0.01)

    @staticmethod
    def _routes(h):
        # SPDP's multicast (239.255.0.1) goes out on the link, not on loopback.
        h.run("ip", "route", "replace", "224.0.0.0/4", "dev", h.dev)

    # -- nodes ------------------------------------------------------------------------------

    def launch(self, host, kind, *ros_args, env=None, name=None):
        """Starts 'plant' or 'controller' (or a path) on `host` (self.a / self.b) as a
        testlib Node: nsenter execs the node itself, so the Node's pid and signals are the
        node's own."""
        exe = {"plant": PLANT, "controller": CONTROLLER}.get(kind, kind)
        name = name or f"{kind}{len(self.nodes)}-{host.name}"
        n = Node("/usr/bin/nsenter", list(ros_args), env or self.env_of(), self.log_dir, name,
                 args=["-t", host.pid, "-n", "--", exe])
        n.host = host
        self.nodes.append(n)
        return n

    # -- link faults ------------------------------------------------------------------------

    def loss(self, percent):
        """Drops `percent`% of the UDP datagrams each host sends on the link (at random)."""
        for h in (self.a, self.b):
            h.nft("add", "table", "inet", NFT_TABLE)
            h.nft("add", "chain", "inet", NFT_TABLE, "loss", "{ type filter hook output priority 0; }")
            h.nft("add", "rule", "inet", NFT_TABLE, "loss", "oifname", h.dev, "meta", "l4proto", "udp",
                  "numgen", "random", "mod", "100", "<", str(percent), "counter", "drop")

    def dropped(self):
        """{host name: datagrams dropped by loss() on its way out}."""
        out = {}
        for h in (self.a, self.b):
            text = h.run("nft", "list", "chain", "inet", NFT_TABLE, "loss").stdout
            out[h.name] = int(text.split("counter packets ")[1].split()[0])
        return out

    def cut(self):
        """The link stops carrying anything, both ways (every packet in or out of A's end
        dropped), the interfaces left up. One nft call; returns its wall-clock bracket (epoch s
        before, after): the cut began in between."""
        rules = (f"add table inet {NFT_TABLE}_cut\n"
                 f"add chain inet {NFT_TABLE}_cut out {{ type filter hook output priority -10; }}\n"
                 f"add chain inet {NFT_TABLE}_cut in {{ type filter hook input priority -10; }}\n"
                 f"add rule inet {NFT_TABLE}_cut out oifname {self.a.dev} drop\n"
                 f"add rule inet {NFT_TABLE}_cut in iifname {self.a.dev} drop\n")
        t = time.time()
        subprocess.run([*self.a.prefix(), "nft", "-f", "-"], input=rules, text=True, check=True)
        return t, time.time()

    def restore(self):
        """Ends cut(); returns the bracket of the one nft call that ended it."""
        t = time.time()
        self.a.nft("delete", "table", "inet", f"{NFT_TABLE}_cut")
        return t, time.time()

    def carrier_down(self):
        """B's end down: A's interface loses its carrier (NO-CARRIER, its routes kept as
        linkdown), as when A's cable is pulled. Returns the bracket of that call."""
        t = time.time()
        self.b.run("ip", "link", "set", self.b.dev, "down")
        return t, time.time()

    def carrier_up(self):
        """B's end up again (the link carries from then on); returns the bracket from that call
        to A's carrier seen back. B's multicast route is put back afterwards (the kernel re-adds
        only the subnet's route, as a network manager would)."""
        t = time.time()
        self.b.run("ip", "link", "set", self.b.dev, "up")
        deadline = time.monotonic() + 5
        while "NO-CARRIER" in self.a.run("ip", "-o", "link", "show", self.a.dev).stdout:
            assert time.monotonic() < deadline, "A's carrier never came back"
            time.sleep(0.001)
        up = time.time()
        self._routes(self.b)
        return t, up

    def link_counters(self):
        """{host name: (rx, tx)} packets of each end of the link."""
        return {h.name: h.dev_counters() for h in (self.a, self.b)}

    # -- teardown ---------------------------------------------------------------------------

    def close(self):
        """Kills every process left on either host (the tests stop their nodes themselves: the
        names of those left running are returned), then the holders; asserts both namespaces,
        the veth and the rules are gone."""
        leftovers = [n.name for n in self.nodes if n.proc.poll() is None]
        for n in self.nodes:
            n.kill()
        for h in (self.a, self.b):
            for pid in h.processes():
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGKILL)
            h.holder.kill()
            h.holder.wait(5)
        # A namespace is freed once no process (and no open ns file) is left in it.
        deadline = time.monotonic() + 5
        while True:
            left = {h.name: h.processes() for h in (self.a, self.b)}
            if not any(left.values()):
                break
            assert time.monotonic() < deadline, f"processes still in the hosts' namespaces: {left}"
            time.sleep(0.01)
        links = subprocess.run(["ip", "-o", "link", "show"], capture_output=True, text=True, check=True).stdout
        assert self.a.dev not in links and self.b.dev not in links, f"link device in the test namespace:\n{links}"
        return leftovers


@contextlib.contextmanager
def two_hosts(log_dir, env_of):
    """TwoHosts for the body of a `with`; torn down (and checked gone) afterwards. Fails if a
    node was left running by the body."""
    hosts = TwoHosts(log_dir, env_of)
    try:
        yield hosts
    finally:
        leftovers = hosts.close()
    assert not leftovers, f"nodes left running by the test: {leftovers}"
