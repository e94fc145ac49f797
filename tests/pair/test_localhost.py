"""(h) localhost-only: with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST the pair still runs and not
one packet leaves through a veth pair standing in for a lab network; a control run without the
variable does send there (so this test can fail). The veth pair is created inside this private
namespace (both ends) and removed afterwards."""
import time

import pytest

from testlib import base_env, p, run_plant
from testlib.veth import tx_packets, veth_pair

A, B = "pairveth0", "pairveth1"


@pytest.fixture
def veth():
    with veth_pair(A, B, "10.201.0.1/24", "10.201.0.2/24"):
        yield


def tx_total():
    return tx_packets(A) + tx_packets(B)


def test_localhost_only_sends_nothing_on_the_lan(launch, domain, veth):
    idle0 = tx_total()
    time.sleep(0.5)
    idle = tx_total() - idle0
    assert idle == 0, f"{idle} packets on an idle veth: the measurement would be noisy"

    env = base_env(domain, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    before = tx_total()
    plant, rep = run_plant(launch, controller=[], env=env)
    lo_delta = tx_total() - before
    assert plant.wait_event("start", 0)["localhost_only"] is True
    c = rep["counters"]
    assert c["states_published"] == 3000 and c["commands_missing"] == 0 and c["fallback_activations"] == 0, c

    # ROS_LOCALHOST_ONLY=1 (Humble's variable) does the same.
    env1 = base_env(domain, ROS_LOCALHOST_ONLY="1")
    before = tx_total()
    plant1, rep1 = run_plant(launch, *p(suspension="hydraulic"), env=env1)
    lo1_delta = tx_total() - before
    assert plant1.wait_event("start", 0)["localhost_only"] is True

    # Control: the default range (SUBNET) does reach the veth.
    before = tx_total()
    plant2, rep2 = run_plant(launch, controller=[], env=base_env(domain))
    plain_delta = tx_total() - before
    assert plant2.wait_event("start", 0)["localhost_only"] is False
    assert rep2["counters"]["commands_missing"] == 0
    print(f"\nveth tx packets: LOCALHOST pair {lo_delta}, ROS_LOCALHOST_ONLY plant {lo1_delta}, default pair {plain_delta}")
    assert lo_delta == 0, f"{lo_delta} packets left through the veth in LOCALHOST mode"
    assert lo1_delta == 0, f"{lo1_delta} packets left through the veth with ROS_LOCALHOST_ONLY=1"
    assert plain_delta > 0, "control run sent nothing on the veth: the test could not have failed"
