"""Only the controller may command the damper, with DDS Security (issue 12, parts 2 and 3).

The pair runs secured the SROS2 way: a keystore from launch-scripts/make-keystore.sh,
ROS_SECURITY_ENABLE=true, ROS_SECURITY_STRATEGY=Enforce, ROS_SECURITY_KEYSTORE, and each node's
`--enclave`. A rogue (crates/seat_node/examples/rogue_commander.rs) answers every state it hears
with a plausible 0 N command and sends one every 10 ms blind. Proved here:
  (a) without credentials the rogue discovers none of the pair's topics and none of its commands
      reaches the plant (the same rogue against the unsecured pair does reach it: counted as
      foreign, which is what makes the zero mean something);
  (b) with a valid identity (the keystore's monitor enclave) its own middleware refuses it the
      command writer, though it hears the states; with that identity and forged permissions
      granting everything (signed by a CA of its own) the plant refuses it the topic: it hears
      nothing and its commands never arrive;
  (c) the secured crash equals the unsecured one exactly (every measure), and security's cost in
      lockstep wall time is printed (figures: BENCHMARKS.md, bench/loop.sh --secure);
and the rcl rules: Enforce with a missing enclave stops the node naming the directory,
Permissive runs it unsecured with a warning.
"""
import re
import shutil
import subprocess
import threading

import pytest

from testlib import REPO, ROGUE, Node, base_env, leaves, p, run_plant

pytestmark = pytest.mark.usefixtures("node_binaries")
SCRIPT = REPO / "launch-scripts" / "make-keystore.sh"
PLANT_ENCLAVE = ["--enclave", "/seat_testbed/seat_plant_node"]
CONTROLLER_ENCLAVE = ["--enclave", "/seat_testbed/mr_controller_node"]
MONITOR = "/seat_testbed/monitor"
# Long enough to discover the pair and cover a whole lockstep crash (about 1-2 s of wall time).
ROGUE_SECONDS = 8


@pytest.fixture
def keystore(domain, tmp_path):
    ks = tmp_path / "keystore"
    subprocess.run(["bash", SCRIPT, ks, "--domain", str(domain)], check=True, capture_output=True)
    return ks


def secure_env(domain, ks, strategy="Enforce"):
    return base_env(domain, ROS_SECURITY_ENABLE="true", ROS_SECURITY_STRATEGY=strategy, ROS_SECURITY_KEYSTORE=ks)


class Rogue:
    """rogue_commander in its own thread; `.result` is its exit line."""

    def __init__(self, env, tmp_path, *ros_args):
        self.node = Node(ROGUE, list(ros_args), env, tmp_path, f"rogue{len(list(tmp_path.glob('rogue*')))}",
                         args=["--seconds", ROGUE_SECONDS])

    def result(self):
        assert self.node.wait(ROGUE_SECONDS + 20) == 0, self.node.stderr_tail()
        return self.node.wait_event("exit", 1)


def crash(launch, env, plant_args=(), controller_args=()):
    """One lockstep semi-active crash: (plant report, plant node)."""
    plant, rep = run_plant(launch, *plant_args, controller=list(controller_args), env=env, timeout=60)
    return rep, plant


def measures(rep):
    """Every number of the report that the physics decides (not counters, timing or peers)."""
    skip = ("counters", "peers", "wall_time_s", "output", "files", "round_trip", "timing", "pid")
    return {k: v for k, v in leaves(rep).items() if not k.startswith(skip) and isinstance(v, (int, float))}


def secured_crash(launch, env, settle=None):
    """`settle`: seconds the plant waits, once its controller matched, before the run (so a
    listener that is still authenticating hears the crash; 0.5 s by default)."""
    extra = p(discovery_settle=settle) if settle else []
    return crash(launch, env, [*PLANT_ENCLAVE, *extra], CONTROLLER_ENCLAVE)


def test_c_the_secured_pair_runs_the_crash_exactly_as_the_unsecured(launch, domain, keystore):
    plain, plain_plant = crash(launch, base_env(domain))
    secure, plant = secured_crash(launch, secure_env(domain, keystore))
    err = plant.stderr()
    assert "secured by enclave" in err and "seat_testbed/seat_plant_node" in err, err[-2000:]
    assert "secured by enclave" not in plain_plant.stderr()
    a, b = measures(plain), measures(secure)
    assert len(a) >= 40 and a.keys() == b.keys(), sorted(set(a) ^ set(b))
    diff = {k: (a[k], b[k]) for k in a if a[k] != b[k]}
    assert not diff, f"the secured crash differs from the unsecured one in {len(diff)} of {len(a)} values: {diff}"
    c = secure["counters"]
    assert c["states_published"] == 3000 and c["commands_missing"] == 0 and c["commands_foreign"] == 0, c
    print(f"\nlockstep crash (3000 steps) wall time: unsecured {plain['wall_time_s']:.3f} s "
          f"({3000 / plain['wall_time_s']:.0f} steps/s), secured {secure['wall_time_s']:.3f} s "
          f"({3000 / secure['wall_time_s']:.0f} steps/s); {len(a)} measures identical")


def test_a_a_rogue_without_credentials_sees_nothing_and_commands_nothing(launch, domain, keystore, tmp_path):
    # Control: the same rogue against the unsecured pair reaches the plant (rejected there by
    # writer identity, part 1 of the issue, and counted).
    rogue = Rogue(base_env(domain), tmp_path)
    rep, _ = crash(launch, base_env(domain))
    seen = rogue.result()
    assert "rt/seat/state" in seen["discovered_seat_topics"] and seen["states_heard"] > 100, seen
    # (Rejected by writer, then dropped on arrival once that writer is ignored.)
    assert rep["counters"]["commands_foreign"] + rep["peers"]["ignored_messages"] > 100, (rep["counters"], rep["peers"])
    assert len(rep["peers"]["command_writers"]) == 2, rep["peers"]

    # Secured: the rogue has no credentials at all.
    rogue = Rogue(base_env(domain), tmp_path)
    rep, _ = secured_crash(launch, secure_env(domain, keystore))
    seen = rogue.result()
    print(f"\nunauthenticated rogue: {seen}\nplant counters: {rep['counters']}")
    assert seen["publisher"] == "ok" and seen["commands_sent"] > 100, seen
    assert seen["discovered_seat_topics"] == [], seen
    assert seen["states_heard"] == 0 and seen["state_writers_matched"] == 0 and seen["command_readers_matched"] == 0, seen
    assert rep["counters"]["commands_foreign"] == 0, rep["counters"]
    writers = rep["peers"]["command_writers"]
    assert len(writers) == 1 and writers[0]["bound"], writers


def test_b_a_valid_identity_without_the_grant_is_refused_the_command_writer(launch, domain, keystore, tmp_path):
    env = secure_env(domain, keystore)
    rogue = Rogue(env, tmp_path, "--enclave", MONITOR)
    rep, _ = secured_crash(launch, env, settle=3.0)
    seen = rogue.result()
    print(f"\nmonitor-enclave rogue: {seen}\nplant counters: {rep['counters']}")
    # Authenticated and allowed to listen: it hears the states...
    assert seen["subscription"] == "ok" and seen["states_heard"] > 100, seen
    # ...but its own middleware will not create a writer its permissions do not grant.
    assert seen["publisher"] != "ok" and re.search("security|permission|NotAllowed", seen["publisher"], re.I), seen
    assert seen["commands_sent"] == 0, seen
    assert rep["counters"]["commands_foreign"] == 0 and len(rep["peers"]["command_writers"]) == 1, rep


def forge_enclave(ks, tmp_path):
    """The monitor's real identity (cert.pem, key.pem, the identity CA) with permissions that
    grant everything and a governance, both signed by a permissions CA of the rogue's own."""
    real = ks / "enclaves" / MONITOR.lstrip("/")
    forged = ks / "enclaves" / "seat_testbed" / "forged"
    forged.mkdir()
    for f in ("cert.pem", "key.pem", "identity_ca.cert.pem"):
        shutil.copy(real / f, forged / f)
    ca_key, ca_cert = tmp_path / "rogue_ca.key.pem", forged / "permissions_ca.cert.pem"
    subprocess.run(["openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
                    "-keyout", ca_key, "-out", ca_cert, "-subj", "/CN=sros2CA", "-days", "30", "-sha256"],
                   check=True, capture_output=True)
    xml = (real / "permissions.xml").read_text()
    everything = re.sub(r"<topic>[^<]*</topic>", "<topic>*</topic>", re.sub(r"(?s)<deny_rule>.*?</deny_rule>\s*", "", xml))
    assert everything.count("<topic>*</topic>") >= 4
    (tmp_path / "permissions.xml").write_text(everything)
    for src, out in ((tmp_path / "permissions.xml", "permissions.p7s"), (ks / "enclaves" / "governance.xml", "governance.p7s")):
        subprocess.run(["openssl", "smime", "-sign", "-text", "-md", "sha256", "-in", src, "-out", forged / out,
                        "-signer", ca_cert, "-inkey", ca_key], check=True, capture_output=True)
    return "/seat_testbed/forged"


def test_b_forged_permissions_are_refused_by_the_plant(launch, domain, keystore, tmp_path):
    env = secure_env(domain, keystore)
    rogue = Rogue(env, tmp_path, "--enclave", forge_enclave(keystore, tmp_path))
    rep, _ = secured_crash(launch, env)
    seen = rogue.result()
    print(f"\nforged-permissions rogue: {seen}\nplant counters: {rep['counters']}")
    # Its own middleware believes the forged grant and gives it the writer...
    assert seen["publisher"] == "ok" and seen["commands_sent"] > 100, seen
    # ...but the pair checks its permissions against the keystore's CA: it sees and hears nothing.
    assert seen["discovered_seat_topics"] == [], seen
    assert seen["states_heard"] == 0 and seen["state_writers_matched"] == 0 and seen["command_readers_matched"] == 0, seen
    assert rep["counters"]["commands_foreign"] == 0 and len(rep["peers"]["command_writers"]) == 1, rep


def test_enforce_refuses_a_missing_enclave_and_permissive_runs_unsecured(launch, domain, keystore, tmp_path):
    plant = launch("plant", "--enclave", "/seat_testbed/nobody", *p(exit_after_run=True), env=secure_env(domain, keystore))
    assert plant.wait(20) != 0
    err = plant.stderr()
    want = f"directory '{keystore}/enclaves/seat_testbed/nobody' does not exist"
    assert want in err, err[-2000:]
    # Permissive: the same node runs, unsecured, and says so.
    rep, plant = crash(launch, secure_env(domain, keystore, "Permissive"), ["--enclave", "/seat_testbed/nobody"])
    assert "runs WITHOUT security" in plant.stderr()
    assert rep["counters"]["commands_missing"] == 0
    # A bad enclave name is a ROS-argument error naming it.
    plant = launch("plant", "--enclave", "no_slash", env=base_env(domain))
    assert plant.wait(20) != 0
    assert "--enclave" in plant.stderr() and "no_slash" in plant.stderr(), plant.stderr_tail()


def test_the_launch_file_and_run_pair_secure_the_pair(domain, keystore, tmp_path, monkeypatch):
    """`enclave_prefix:=/seat_testbed` gives each node its enclave; security itself comes from
    the environment, as in ROS 2. run-pair.sh --keystore does both for its three crashes."""
    from testlib.launch_file import LAUNCH_DIR, run_launch

    for k, v in (("ROS_SECURITY_ENABLE", "true"), ("ROS_SECURITY_STRATEGY", "Enforce"), ("ROS_SECURITY_KEYSTORE", str(keystore))):
        monkeypatch.setenv(k, v)
    nodes, _, lines = run_launch(domain, tmp_path, enclave_prefix="/seat_testbed")
    assert sorted(n.ros_arguments[-1] for n in nodes) == ["/seat_testbed/mr_controller_node", "/seat_testbed/seat_plant_node"]
    rep = next(x for x in lines if x["event"] == "report")
    assert rep["counters"]["commands_missing"] == 0 and rep["counters"]["states_published"] == 3000
    for n in ("seat_plant_node", "mr_controller_node"):
        err = (tmp_path / f"{n}.err").read_text()
        assert f"secured by enclave {keystore}/enclaves/seat_testbed/{n}" in err, err[-1500:]
    monkeypatch.delenv("ROS_SECURITY_ENABLE")

    r = subprocess.run(["bash", str(LAUNCH_DIR / "run-pair.sh"), "--out", str(tmp_path / "pair"), "--no-build",
                        "--keystore", str(tmp_path / "ks2")],
                       capture_output=True, text=True, env=base_env(domain), timeout=600, cwd=REPO)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "DDS Security: Enforce" in r.stdout and "made keystore" in r.stdout, r.stdout[-2000:]
    err = (tmp_path / "pair" / "logs" / "semi-active.err").read_text()
    assert "secured by enclave" in err, err[-1500:]


class Sniffer:
    """Every frame on loopback while it runs (an AF_PACKET socket: root in the test namespace)."""

    def __init__(self):
        import socket
        self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(3))  # ETH_P_ALL
        self.sock.bind(("lo", 0))
        self.sock.settimeout(0.2)
        self.frames = []
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.stop.is_set():
            try:
                self.frames.append(self.sock.recv(65536))
            except OSError:
                pass

    def close(self):
        self.stop.set()
        self.thread.join(2)
        self.sock.close()
        return self.frames


def test_d_nothing_of_the_control_loop_crosses_the_wire_in_clear(launch, domain, keystore):
    """Unsecured, topic names and every state's frame id are on the wire in clear. Secured
    (rtps_protection_kind ENCRYPT), no sample and no discovery datum is: what remains in clear
    is what DDS Security's authentication sends in clear by design, the identity certificates
    (their CN names the enclave) and the permissions documents (they name the granted topics),
    in SPDP identity tokens and the handshake's stateless messages."""
    markers = (b"rt/seat/", b"seat_base", b"seat_plant_node", b"mr_controller_node")
    seen = {}
    for label, env, args in (("unsecured", base_env(domain), ((), ())),
                             ("secured", secure_env(domain, keystore), (PLANT_ENCLAVE, CONTROLLER_ENCLAVE))):
        sniff = Sniffer()
        crash(launch, env, *args)
        seen[label] = sniff.close()
    count = {k: (len(v), {m.decode(): sum(m in f for f in v) for m in markers}) for k, v in seen.items()}
    print(f"\nframes on lo, and those holding each marker: {count}")
    (n_plain, plain), (n_secure, secure) = count["unsecured"], count["secured"]
    assert n_plain > 6000 and n_secure > 6000, count
    assert plain["seat_base"] >= 3000 and plain["rt/seat/"] > 0, count
    assert secure["seat_base"] == 0, count
    # Authentication's own documents only: a certificate or a signed permissions document.
    auth = (b"-----BEGIN CERTIFICATE-----", b"<grant name=", b"CN=/seat_testbed/", b"dds.cert.sn")
    clear = [f for f in seen["secured"] if any(m in f for m in markers)]
    other = [f for f in clear if not any(a in f for a in auth)]
    assert not other, f"{len(other)} secured frames name the pair outside authentication: {other[0][:400]!r}"
    print(f"secured frames naming the pair: {len(clear)}, all of them certificates or permissions documents")


def test_a_tampered_permissions_document_stops_the_node(launch, domain, keystore):
    """One granted topic edited in the plant's signed permissions.p7s (its signature no longer
    matches): under Enforce the participant is not created, and the error names the enclave."""
    p7s = keystore / "enclaves" / "seat_testbed" / "seat_plant_node" / "permissions.p7s"
    text = p7s.read_text()
    assert "<topic>rt/seat/yield_force_command</topic>" in text
    p7s.write_text(text.replace("<topic>rt/seat/yield_force_command</topic>", "<topic>rt/seat/yield_force_commanX</topic>", 1))
    plant = launch("plant", *PLANT_ENCLAVE, *p(exit_after_run=True), env=secure_env(domain, keystore))
    assert plant.wait(20) != 0
    err = plant.stderr()
    assert "cannot create DDS participant" in err and 'secured by enclave "/seat_testbed/seat_plant_node"' in err, err[-2000:]
    print("\n" + [line for line in err.splitlines() if "cannot create DDS participant" in line][0])
