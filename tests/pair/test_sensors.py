"""The controller closing the loop on the rig's instruments (issue 9): the plant publishes the
simulated DAQ on the standard sensor topics (publish_sensors), the controller estimates the law's
inputs from them (input:=sensors) and answers each seat/state as a tick. In lockstep the pair
equals the offline loop through the same DAQ and estimator (`seat-testbed shock --input
sensors`); the rig bridge replays a recorded drop to the same controller binary."""
import subprocess

from testlib import BRIDGE, TESTBED, Node, base_env, compare_measures, offline_shock, p, run_plant

V0 = 6.71


def test_lockstep_through_the_sensors_equals_the_offline_sensed_loop(launch, tmp_path):
    plant, rep = run_plant(launch, *p(publish_sensors=True, output_dir=tmp_path), controller=["-p", "input:=sensors"], timeout=60)
    c = rep["counters"]
    assert c["commands_missing"] == 0 and c["fallback_activations"] == 0 and c["commands_rejected"] == 0, c
    sensed = offline_shock(V0, "semi-active", "--input", "sensors")
    bad, n = compare_measures(rep, sensed, rel=1e-9)
    assert n >= 40 and not bad, "\n".join(bad)
    # ... and not the ideal loop's (the instruments cost something, within 2 %).
    ideal = offline_shock(V0, "semi-active")
    bad, n = compare_measures(rep, ideal, rel=1e-12)
    assert bad, "the sensed pair equals the ideal loop exactly: were the sensors read at all?"
    _, within = compare_measures(rep, ideal, rel=0.02)
    bad2, _ = compare_measures(rep, ideal, rel=0.02)
    assert not [b for b in bad2 if "tension" not in b and "time" not in b], bad2
    s = plant.controller["sensors"]
    # 50 ms pre-trigger + 300 ms at 10 kHz on three channels, every one used or counted.
    assert s["samples"] >= 3 * 3490 and s["samples_out_of_order"] == 0 and s["samples_non_finite"] == 0, s
    assert s["light_gate_messages"] == 1 and s["no_impact_velocity"] == 0, s
    assert plant.controller["counters"]["commands_sent"] == 3000


def test_a_controller_on_sensors_without_a_light_gate_says_why_and_the_plant_falls_back(launch, tmp_path):
    # The plant publishes no sensors: every tick is refused with the reason, counted; the plant's
    # watchdog takes over.
    plant, rep = run_plant(launch, *p(lockstep_timeout=0.002), controller=["-p", "input:=sensors"], timeout=60, expect_rc=1)
    assert "never answered" in rep["problems"][0], rep["problems"]
    assert rep["counters"]["commands_received"] == 0 and rep["counters"]["fallback_activations"] >= 1, rep["counters"]
    s = plant.controller["sensors"]
    assert s["no_impact_velocity"] >= 100, s


def replay_drop(launch, tmp_path, domain, *flags):
    """The rig bridge replaying `seat-testbed drop-record`'s drop into a sensed controller:
    (answer rows, summary)."""
    if not (tmp_path / "drop.csv").exists():
        subprocess.run([str(TESTBED), "--out", str(tmp_path), "drop-record"], check=True, capture_output=True)
    ctrl = launch("controller", "-p", "input:=sensors")
    ctrl.wait_event("start", 15)
    out = tmp_path / f"replay{'-'.join(flags)}.csv"
    bridge = Node(BRIDGE, [], base_env(domain), tmp_path, "bridge",
                  args=["--drop", tmp_path / "drop.csv", "--out", out, *flags])
    try:
        assert bridge.wait(120) == 0, bridge.stderr_tail()
    finally:
        bridge.kill()
    ctrl.stop()
    rows = out.read_text().splitlines()
    head = rows[0].split(",")
    assert head == ["time_s", "state_seq", "yield_force_n", "desired_force_n", "offline_yield_force_n", "difference_n"], head
    return [dict(zip(head, r.split(","))) for r in rows[1:]], bridge.wait_event("summary", 1)


def test_the_rig_bridge_replays_a_recorded_drop_in_lockstep_to_the_offline_commands(launch, tmp_path, domain):
    # Each frame once the previous tick is answered: the controller over DDS gives exactly the
    # commands its estimator and law give offline on the same frames (replay_drop), every one.
    body, summary = replay_drop(launch, tmp_path, domain, "--lockstep")
    assert len(body) == 3001 and summary["ticks"] == 3001, summary
    cmp = summary["offline"]
    assert cmp["answered"] == 3001 and cmp["identical"] == 3001 and cmp["max_abs_difference_n"] == 0.0, cmp
    forces = [float(b["yield_force_n"]) for b in body]
    assert forces == [float(b["offline_yield_force_n"]) for b in body]
    # ... and the law acted on the replay (a controller answering a constant would fail above).
    assert min(forces) == 0.0 and max(forces) > 750.0 and len(set(forces)) > 1000, (min(forces), max(forces))


def test_the_rig_bridge_replays_a_recorded_drop_at_its_pace(launch, tmp_path, domain):
    # A fifth of the recorded rate: four messages per 0.1 ms frame is more than this 2-core
    # machine's DDS stack carries at full speed (the summary says how long it took).
    body, summary = replay_drop(launch, tmp_path, domain, "--speed", "0.2")
    # One tick per frame after impact (3001), nearly all answered over DDS.
    assert len(body) == 3001
    answered = [b for b in body if b["yield_force_n"] != ""]
    # Best-effort sensor topics: all but a few on an idle machine (1490 of 1501 before the window
    # doubled); 2846 of 3001 with a compile on both cores beside it. 90% is the floor asserted.
    assert len(answered) >= 2700, len(answered)
    assert summary["ticks"] == 3001 and summary["commands"] >= 2700, summary
    # A lost sample or tick changes the estimate and the lag from then on, so the paced answers
    # follow the offline ones within a band, not to the bit: 95% of them within 20% of F_max
    # (300 N; 147 N measured with three compiles beside it). A controller answering a constant
    # 1000 N is ~1000 N off for most of the run (the offline law holds 0 N after the pulse).
    diffs = sorted(abs(float(b["difference_n"])) for b in answered)
    p95 = diffs[int(0.95 * len(diffs))]
    print(f"paced replay: {len(answered)} answered, |answer - offline| p95 {p95:.3g} N, max {diffs[-1]:.3g} N")
    assert p95 <= 300.0, p95
