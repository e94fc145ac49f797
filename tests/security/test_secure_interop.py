"""DDS Security across implementations (issue 12, part 3): the secured RustDDS plant against
eProsima Fast DDS 2.9.1 (Debian's build has the PKI-DH, Access-Permissions and AES-GCM-GMAC
plugins) with the same SROS2 keystore, and Cyclone DDS (the Python wheel, no security plugins)
with none. tests/security/fastdds/secure_peer.cpp, built by the
suite, answers every state with a constant yield force.

  - With the controller's enclave, Fast DDS stands in for mr_controller_node: authentication,
    the permissions exchange and the encrypted state and command traffic all work across the two
    implementations. Answering 1500 N (the passive MR seat's F0) every period, the semi-active
    plant reproduces `seat-testbed shock --suspension passive-mr` to 1e-9.
  - With the monitor's enclave, Fast DDS's own access control refuses it the command writer while
    its reader hears the states: the same grant means the same thing to both implementations.
"""
import json
import subprocess
import threading

import pytest

from testlib import REPO, base_env, compare_measures, offline_shock, p
from test_secure_pair import CONTROLLER_ENCLAVE, MONITOR, PLANT_ENCLAVE, crash, keystore, secure_env, secured_crash  # noqa: F401

pytestmark = pytest.mark.usefixtures("node_binaries")

PEER = REPO / "target" / "secure_peer" / "secure_peer"
V0 = 6.71
F0_PASSIVE = 1500.0


def fastdds(env, ks, enclave, force, seconds):
    assert PEER.exists(), f"{PEER} missing: bash tests/security/fastdds/build.sh failed or was not run"
    d = ks / "enclaves" / enclave.lstrip("/")
    return subprocess.Popen([PEER, d, str(force), str(seconds)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def exit_line(proc, timeout):
    out, err = proc.communicate(timeout=timeout)
    assert proc.returncode == 0, err[-2000:]
    lines = [json.loads(x) for x in out.splitlines() if x.startswith("{")]
    assert lines, out + err[-2000:]
    return lines[-1]


def test_a_fastdds_controller_drives_the_secured_plant(launch, domain, keystore):  # noqa: F811
    env = secure_env(domain, keystore)
    peer = fastdds(env, keystore, CONTROLLER_ENCLAVE[1], F0_PASSIVE, 20)
    plant = launch("plant", *PLANT_ENCLAVE, *p(suspension="semi-active", sink_rate=V0, exit_after_run=True), env=env)
    assert plant.wait(40) == 0, plant.stderr_tail(30)
    rep = plant.wait_event("report", 1)
    seen = exit_line(peer, 40)
    print(f"\nFast DDS controller: {seen}\nplant counters: {rep['counters']}\nwriters: {rep['peers']['command_writers']}")
    assert "secured by enclave" in plant.stderr()
    c = rep["counters"]
    assert c["states_published"] == 3000 and c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    assert seen["writer"] == "ok" and seen["states_heard"] >= 3000 and seen["commands_sent"] >= 3000, seen
    writers = rep["peers"]["command_writers"]
    assert len(writers) == 1 and writers[0]["bound"] and writers[0]["accepted"] >= 3000, writers
    bad, n = compare_measures(rep, offline_shock(V0, "passive-mr"), rel=1e-9)
    bad = [b for b in bad if not b.startswith("suspension")]
    assert n >= 40 and not bad, "\n".join(bad)


def test_fastdds_refuses_the_monitor_the_command_writer(launch, domain, keystore):  # noqa: F811
    env = secure_env(domain, keystore)
    peer = fastdds(env, keystore, MONITOR, 0.0, 14)
    # The plant waits 4 s after its controller matched: the Fast DDS listener's handshake with
    # it must be done before the 0.8 s crash, or it hears nothing (seen once in CI at 0.5 s).
    rep, _ = secured_crash(launch, env, settle=4.0)
    seen = exit_line(peer, 40)
    print(f"\nFast DDS monitor: {seen}\nplant counters: {rep['counters']}")
    assert seen["participant"] == "ok" and seen["reader"] == "ok" and seen["states_heard"] > 100, seen
    assert seen["writer"] == "refused" and seen["commands_sent"] == 0, seen
    assert rep["counters"]["commands_foreign"] == 0 and len(rep["peers"]["command_writers"]) == 1, rep["peers"]


def test_cyclone_without_credentials_sees_none_of_the_secured_pair(launch, domain, keystore):  # noqa: F811
    """The same rogue case (a) with another implementation: a plain Cyclone DDS participant (the
    Python driver, no security plugins) on the secured pair's domain discovers none of its
    endpoints or nodes and hears no state; on the unsecured pair it discovers and hears them."""
    from seat_driver import open_driver

    drv = open_driver(domain, "cyclonedds")
    try:
        seen = {}
        states = drv.subscription("/seat/state", "SeatState", depth=5000)
        for label, env, args in (("secured", secure_env(domain, keystore), (PLANT_ENCLAVE, CONTROLLER_ENCLAVE)),
                                 ("unsecured", base_env(domain), ((), ()))):
            # Polled all along the run: the graph forgets the pair's endpoints once it leaves.
            topics, nodes, stop = set(), set(), threading.Event()

            def poll():
                while not stop.wait(0.05):
                    topics.update(e.topic for e in drv.endpoints() if e.kind == "publisher" and e.topic.startswith("/seat/"))
                    nodes.update(drv.nodes())

            t = threading.Thread(target=poll, daemon=True)
            t.start()
            try:
                crash(launch, env, *args)
            finally:
                stop.set()
                t.join(2)
            seen[label] = (sorted(topics), sorted(nodes), len(states.take()))
        print(f"\nCyclone without credentials: (seat publishers, nodes, states heard) {seen}")
        assert seen["secured"] == ([], [], 0), seen
        pair, nodes, heard = seen["unsecured"]
        assert "/seat/state" in pair and "/seat_plant_node" in nodes and heard > 100, seen
    finally:
        drv.close()
