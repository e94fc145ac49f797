"""A flood cannot take the seat: a plain DDS participant (crates/seat_node/examples/flooder.rs,
no ROS node, so it never names itself) writes well-formed `seat/state`s and plausible 0 N
`seat/yield_force_command`s as fast as a 2-core machine lets it, starting before the plant (so
it is the first state writer the controller hears). The controller answers its plant by
identity (the participant announcing /seat_plant_node), the plant obeys its controller by
identity, and each ignores the flooder's writers (RustDDS ignore_publication: its samples are
dropped on arrival, so they cannot evict the peer's from a reader's history).

Before the fix the controller answered the flooder and none of its plant's states: a lockstep
run fell back every period, a real-time one ran 97% of its periods on the fail-safe (pelvis
3.72 kN instead of 3.03)."""
import json
import pathlib
import re
import subprocess
import sys
import time

import pytest

from testlib import FLOODER, base_env, compare_measures, offline_shock, p

V0 = 6.71


def start_flood(domain, seconds, rate):
    """The flooder in the test's domain, for `seconds`, `rate` samples/s on each topic (0: flat out)."""
    return subprocess.Popen([FLOODER, "--seconds", str(seconds), "--rate", str(rate)], env=base_env(domain),
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)


def flood_result(flood):
    out, _ = flood.communicate(timeout=30)
    assert flood.returncode == 0, out
    return json.loads(out.strip().splitlines()[-1])


def pair_under_flood(launch, domain, flood_s, rate, *plant_args):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    flood = start_flood(domain, flood_s, rate)
    # The flooder's states reach the controller before the plant exists (its 0.5 s of
    # discovery, then a second of flooding): whoever speaks first must not keep the controller.
    time.sleep(1.5)
    plant = launch("plant", *plant_args, *p(exit_after_run=True))
    plant.wait_event("start", 15)
    assert plant.wait(60) == 0, plant.stderr_tail()
    rep = plant.events("report")[0]
    ctrl.stop()
    return rep, ctrl.wait_event("exit", 1), flood_result(flood)


def check_identities(rep, ctrl_exit, min_answered):
    """The plant obeyed only its controller and the controller answered only its plant, each
    naming the other by node, and each dropped the flooder's samples on arrival."""
    bound = [w for w in rep["peers"]["command_writers"] if w["bound"]]
    assert len(bound) == 1 and bound[0]["node"] == "/mr_controller_node", rep["peers"]["command_writers"]
    # (Once the plant has gone quiet the controller may take the flooder again: it answers
    # whoever speaks when its plant is silent. During the run it answered the plant.)
    plant = [w for w in ctrl_exit["state_writers"] if w.get("node") == "/seat_plant_node"]
    assert len(plant) == 1 and plant[0]["accepted"] >= min_answered, ctrl_exit["state_writers"]
    assert rep["peers"]["ignored_messages"] > 100, rep["peers"]
    assert ctrl_exit["ignored_messages"] > 100, ctrl_exit


def test_a_flood_changes_nothing_in_lockstep(launch, domain, tmp_path):
    rep, ctrl_exit, flood = pair_under_flood(launch, domain, 8.0, 20000, *p(sink_rate=V0, output_dir=tmp_path))
    print(f"\nflood: {flood}\nplant peers: {rep['peers']}\ncontroller: {ctrl_exit}")
    assert flood["states_per_s"] > 5000 and flood["commands_per_s"] > 5000, flood
    c = rep["counters"]
    assert c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    bad, n = compare_measures(rep, offline_shock(V0, "semi-active"), rel=1e-9)
    assert n >= 40 and not bad, "\n".join(bad)
    check_identities(rep, ctrl_exit, 3000)
    # The flooder's commands that reached the gate before its writer was ignored: a handful.
    assert c["commands_foreign"] <= 50, c


def test_a_flood_does_not_put_a_realtime_seat_on_the_fail_safe(launch, domain):
    # 10,000 samples/s on each topic (the lockstep test's 20,000 leave this 2-core machine too
    # little CPU for a 1 kHz loop whatever the nodes do: BENCHMARKS.md has the figures by rate).
    rep, ctrl_exit, flood = pair_under_flood(
        launch, domain, 7.0, 10000, *p(mode="realtime", run_duration=3.0, realtime_period=0.001, max_fallback_share=1.0))
    c = rep["counters"]
    print(f"\nflood: {flood}\ncounters: {c}\npeers: {rep['peers']}\ncontroller: {ctrl_exit['counters']}")
    # Best effort under a flood on 2 cores: some of the plant's states are lost on the way
    # (2,750-2,900 of 3,000 reached the controller at 20,000/s).
    check_identities(rep, ctrl_exit, 2400)
    assert c["commands_foreign"] <= 50, c
    # The loop stays closed: without the fix 2,981 of 3,000 periods ran on the fail-safe. Stalls
    # of this 2-core machine (the flooder takes most of a core) still trip the 20 ms watchdog
    # now and then: at most 20% of the periods.
    assert c["states_published"] == 3000, c
    assert c["fallback_periods"] <= 600, c
    assert c["commands_missing"] <= 900, c
    lock = offline_shock(V0, "semi-active")
    assert rep["forces_kN"]["pelvis"] == pytest.approx(lock["forces_kN"]["pelvis"], rel=0.05), rep["forces_kN"]


def start_discovery_flood(domain, seconds, rate):
    """A participant (the flooder's, captured from its first announcement; the flooder writes
    nothing and exits) re-announcing itself on the SPDP group for `seconds`, `rate` times a
    second (0: as fast as one thread can)."""
    spdp = subprocess.Popen([sys.executable, "-m", "testlib.spdp_flood", "--domain", str(domain), "--seconds", str(seconds),
                             "--rate", str(rate)], env=base_env(domain), cwd=pathlib.Path(__file__).parents[1], stdout=subprocess.PIPE, text=True)
    time.sleep(0.3)  # its socket joined the group
    subprocess.run([FLOODER, "--seconds", "0", "--no-states", "--no-commands"], env=base_env(domain), check=True,
                   capture_output=True, timeout=15)
    return spdp


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))


def test_a_participant_reannouncing_itself_does_not_take_the_seat(launch, domain):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    spdp = start_discovery_flood(domain, 7.0, 0)
    time.sleep(1.5)
    rss0 = rss_kib(ctrl.proc.pid)
    plant = launch("plant", *p(mode="realtime", run_duration=3.0, realtime_period=0.001, max_fallback_share=1.0,
                               exit_after_run=True))
    plant.wait_event("start", 15)
    assert plant.wait(60) == 0, plant.stderr_tail()
    rss1 = rss_kib(ctrl.proc.pid)
    out, _ = spdp.communicate(timeout=30)
    flood = json.loads(out.strip().splitlines()[-1])
    rep = plant.events("report")[0]
    ctrl.stop()
    c = rep["counters"]
    print(f"\nSPDP flood: {flood}\ncounters: {c}\ncontroller RSS {rss0} -> {rss1} KiB\nforces {rep['forces_kN']}")
    # One Python thread announces ~50,000-70,000 times a second, on the same 2 cores.
    assert flood["per_s"] > 20000, flood
    assert c["states_published"] == 3000, c
    # Each node now drops the repeats on arrival (vendored rustdds fix 5); what is left is
    # receiving the datagrams, on cores the flood shares: 339-872 of the 3,000 periods ran on
    # the fail-safe, against 2,232-2,820 before the fix (BENCHMARKS.md).
    assert c["fallback_periods"] <= 1200, c
    # Memory stays bounded: under a minute of this flood the controller's RSS levels off ~20 MB
    # above its start (receive buffers), where a leak of 100 bytes an announcement would add
    # 6 MB/s.
    assert rss1 - rss0 < 24 * 1024, (rss0, rss1)
    # Not asserted: the injury numbers. With a few hundred fail-safe periods they depend on
    # when the stalls fall (pelvis 3.03-3.55 kN against 3.03 undisturbed, BENCHMARKS.md).
