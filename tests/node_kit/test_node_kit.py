"""30-node-kit: the ros_node_kit example (target/release/examples/talker) end to end:
  a) --ros-args remaps, -p and --params-file reach the node (its start JSON line);
  b) SIGTERM ends it with exit code 0 after the clean drop order;
  c) bad ROS args / ROS_DOMAIN_ID exit 2 with a message naming them;
  d) localhost-only proof: with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST a talker and a
     listener still exchange samples and send 0 packets out of a veth standing in for a LAN,
     while a control run without the variable does send packets there.
The veth pair is created inside this session's private namespace (both ends) and removed."""
import itertools
import os
import re
import signal
import time

import pytest

from testlib import TALKER, Node
from testlib.paths import require_binaries
from testlib.veth import tx_packets, veth_pair

PARAMS_YAML = """\
/**:
  ros__parameters:
    message: from-file
    gains:
      kp: 1.5
/**/talker:
  ros__parameters:
    rate: 50.0
    names: [a, b]
talker:
  ros__parameters:
    root_only: true
"""
# What (a) passes: the command line's -p must beat the file's rate.
REMAPS_AND_PARAMS = ["-r", "__ns:=/rig2", "-r", "chatter:=/x/y", "-p", "rate:=5.0"]

_domains = itertools.count(150)


@pytest.fixture(scope="module", autouse=True)
def talker_built():
    require_binaries([TALKER], "cargo build --release -p ros_node_kit --example talker")


@pytest.fixture
def domain():
    """A DDS domain of this test's own (150, 151, ...)."""
    return next(_domains)


def kit_env(domain, **extra):
    """As a shell with no ROS 2 discovery settings: the tests set the ones they test."""
    drop = ("ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOCALHOST_ONLY", "ROS_STATIC_PEERS", "ROS_DOMAIN_ID")
    env = {k: v for k, v in os.environ.items() if k not in drop}
    env.setdefault("ROS_DISTRO", "jazzy")
    env["ROS_DOMAIN_ID"] = str(domain)
    env.update(extra)
    return env


@pytest.fixture
def talkers(tmp_path):
    """talkers(name, ros_args, env, args=()) -> Node; every one still running at teardown is killed."""
    started = []

    def start(name, ros_args, env, args=()):
        n = Node(TALKER, ros_args, env, tmp_path, name, args=args)
        started.append(n)
        return n
    yield start
    for n in started:
        n.kill()


def start_with_params(talkers, tmp_path, domain):
    f = tmp_path / "params.yaml"
    f.write_text(PARAMS_YAML)
    t = talkers("talker", [*REMAPS_AND_PARAMS, "--params-file", f], kit_env(domain))
    return t, t.wait_event("start", 15)


def test_remaps_and_parameters_reach_the_node(talkers, tmp_path, domain):
    t, start = start_with_params(talkers, tmp_path, domain)
    print(f"\nstart line: {start}")
    assert start["node"] == "talker" and start["mode"] == "talker", start
    assert start["namespace"] == "/rig2", "__ns:=/rig2 sets the namespace"
    assert start["fqn"] == "/rig2/talker", start
    assert start["topic"] == "/x/y", "chatter:=/x/y remaps the (resolved) topic"
    assert start["domain_id"] == domain and start["localhost_only"] is False, start
    params = start["params"]
    # -p rate:=5.0 beats the file's 50.0, and stays a double.
    assert params["rate"] == 5.0 and isinstance(params["rate"], float), params
    assert params["message"] == "from-file", "the /** file section applies"
    assert params["gains.kp"] == 1.5, "a nested map flattens to gains.kp"
    assert params["names"] == ["a", "b"], "the /**/talker section applies (a string array)"
    assert "root_only" not in params, "a bare 'talker:' section must not match /rig2/talker"
    t.stop()


def test_sigterm_exits_0_after_a_clean_shutdown(talkers, tmp_path, domain):
    t, _ = start_with_params(talkers, tmp_path, domain)
    time.sleep(1.0)  # 5 Hz: a few messages published
    rc = t.stop(expect=None)
    assert rc == 0, f"SIGTERM exit code {rc}\n{t.stderr_tail()}"
    ex = t.wait_event("exit", 1)
    assert ex["signal"] == "SIGTERM" and ex["count"] >= 3, ex
    assert "Cannot remove" not in t.stderr(), "unclean DDS shutdown (Cannot remove Writer/Reader)"


@pytest.mark.parametrize("ros_args,extra_env,message", [
    (["-r", "__ns:=rig2"], {}, r"__ns:=rig2.*must be absolute"),
    (["--frobnicate"], {}, r"unknown argument `--frobnicate`"),
    ([], {"ROS_DOMAIN_ID": "233"}, r'ROS_DOMAIN_ID="233".*0\.\.=232'),
], ids=["relative-namespace", "unknown-ros-arg", "domain-id-out-of-range"])
def test_bad_input_exits_2_naming_it(talkers, domain, ros_args, extra_env, message):
    t = talkers("bad", ros_args, kit_env(domain, **extra_env))
    rc = t.wait(15)
    err = t.stderr()
    assert rc == 2, f"exit code {rc}, expected 2\n{err[-2000:]}"
    assert re.search(message, err), f"stderr does not name it ({message!r}):\n{err[-2000:]}"
    assert not t.events("start"), "a refused node must not start"


A, B = "vethA", "vethB"


def run_pair(talkers, tag, env, window=3.0):
    """A listener and a talker with `env`, up for `window` s (at least until the listener has
    its first sample), then SIGTERMed: (talker, listener, their exit codes)."""
    t0 = time.monotonic()
    listener = talkers(f"{tag}.listener", [], env, args=["--listen"])
    talker = talkers(f"{tag}.talker", [], env)
    listener.wait_event("first_sample", 15)
    time.sleep(max(0.0, window - (time.monotonic() - t0)))
    # Both at once, as a launch's shutdown does.
    talker.signal(signal.SIGTERM)
    listener.signal(signal.SIGTERM)
    return talker, listener, (talker.wait(10), listener.wait(10))


def test_localhost_only_sends_nothing_on_a_lan(talkers, domain):
    with veth_pair(A, B, "10.200.0.1/24"):
        time.sleep(0.5)
        idle0 = tx_packets(A) + tx_packets(B)
        time.sleep(1.0)
        idle = tx_packets(A) + tx_packets(B) - idle0
        print(f"\n{A}/{B} idle: {idle} packets in 1 s")
        assert idle == 0, f"{idle} packets on an idle veth: the measurement would be noisy"

        before = (tx_packets(A), tx_packets(B))
        talker, listener, rcs = run_pair(talkers, "lo", kit_env(domain, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST"))
        lo_delta = tx_packets(A) - before[0] + tx_packets(B) - before[1]
        print(f"LOCALHOST run: {lo_delta} packets out of {A}/{B}; exit codes {rcs}")
        assert talker.wait_event("start", 0)["localhost_only"] is True
        assert listener.wait_event("start", 0)["localhost_only"] is True
        assert rcs == (0, 0), f"LOCALHOST: exit codes on SIGTERM {rcs}"

        before_a = tx_packets(A)
        _, _, rcs_plain = run_pair(talkers, "plain", kit_env(domain))
        plain_delta = tx_packets(A) - before_a
        print(f"control run (no variable): {plain_delta} packets out of {A}; exit codes {rcs_plain}")
        assert rcs_plain == (0, 0), f"control: exit codes on SIGTERM {rcs_plain}"

        assert lo_delta == 0, f"LOCALHOST: {lo_delta} packets left through the veth"
        assert plain_delta > 0, "control: the default range sent nothing on the veth: the test could not have failed"
