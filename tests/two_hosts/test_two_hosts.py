"""Two machines: the plant on host A, the controller on host B, two network namespaces joined by
a veth pair (testlib.twohost: no loopback between them, SPDP multicast across the link), clean
and with 1% random loss on the link (nftables; no netem here, so the link adds no delay of its
own). (a) lockstep equals the offline engine to 1e-9; (b) real time at 1 kHz: round trip, late
and missing share; (c) the link cut for 200 ms: the fail-safe engages within command_timeout and
the loop closes again when the link returns; (d) localhost-only mode does not talk across the
link (the plant finds no controller and fails, as the README documents), a control run does."""
import time

import pytest

from testlib import base_env, check_counter_identities, compare_measures, leaves, offline_shock, p

V0 = 6.71
PERIOD = 0.001
TIMEOUT = 0.02  # command_timeout (the default)
# Scheduling slack of this shared 2-core VM for wall-clock bounds, s (tests/pair/test_realtime.py).
SLACK = 0.025


def shares(c):
    n = c["states_published"]
    return c["commands_late"] / n, c["commands_missing"] / n


def load():
    """The 1-minute load average (this 2-core machine is shared: printed with every figure)."""
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def max_deviation(report, offline):
    """The largest relative difference of any numeric measure of the offline entry."""
    got, worst = leaves(report), 0.0
    for k, v in leaves(offline).items():
        g = got.get(k)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and isinstance(g, (int, float)) and v != g:
            worst = max(worst, abs(g - v) / max(abs(g), abs(v)))
    return worst


def log_lines(stderr, text):
    """(wall-clock time (epoch s), line) of every stderr log line containing text (rcl's
    `[LEVEL] [seconds.nanoseconds] [logger]: text`)."""
    return [(float(line.split("] [", 2)[1]), line) for line in stderr.splitlines() if text in line]


def start_pair(hosts, *plant_args, controller=()):
    """The controller on B, then the plant on A (exit_after_run); returns (ctrl, plant)."""
    ctrl = hosts.launch(hosts.b, "controller", *controller)
    ctrl.wait_event("start", 15)
    plant = hosts.launch(hosts.a, "plant", *plant_args, *p(exit_after_run=True))
    plant.wait_event("start", 15)
    return ctrl, plant


def finish(ctrl, plant, timeout=30, expect_rc=0):
    """Waits for the plant's exit, stops the controller; returns (report, controller's exit line)."""
    rc = plant.wait(timeout)
    assert rc == expect_rc, f"plant exit code {rc}, expected {expect_rc}\n{plant.stderr_tail()}"
    reports = plant.events("report")
    assert len(reports) == 1, plant.raw[-3:]
    ctrl.stop()
    return reports[0], ctrl.wait_event("exit", 1)


def crossed(before, after):
    """Packets each end of the link sent between two link_counters() readings."""
    return {h: after[h][1] - before[h][1] for h in after}


@pytest.mark.parametrize("loss", [0, 1], ids=["clean", "loss1"])
def test_lockstep_across_the_link_equals_offline(hosts, loss, tmp_path):
    if loss:
        hosts.loss(loss)  # from before discovery on: the lab's link is lossy all the time
    before = hosts.link_counters()
    t0 = time.monotonic()
    ctrl, plant = start_pair(hosts, *p(sink_rate=V0, output_dir=tmp_path))
    rep, ctrl_exit = finish(ctrl, plant)
    wall = time.monotonic() - t0
    sent = crossed(before, hosts.link_counters())
    dropped = hosts.dropped() if loss else {"A": 0, "B": 0}
    assert rep["mode"] == "lockstep" and rep["interrupted"] is False
    offline = offline_shock(V0, "semi-active")
    bad, n = compare_measures(rep, offline, rel=1e-9)
    c = rep["counters"]
    print(f"\nlockstep across the link, {loss}% loss (load {load()}): {n} measures compared, {len(bad)} differ, "
          f"max relative deviation {max_deviation(rep, offline):.1e}; counters {c}; "
          f"packets sent A->B {sent['A']}, B->A {sent['B']}, dropped by the loss rule {dropped}; wall {wall:.2f} s")
    assert n >= 40, f"compared only {n} values"
    assert not bad, f"{len(bad)} of {n} measures differ from seat-testbed shock:\n" + "\n".join(bad)
    # Every state answered in its own period: lost states re-sent, lost commands repeated.
    assert c["states_published"] == 3000 and c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    assert c["commands_rejected"] == 0 and c["commands_foreign"] == 0, c
    check_counter_identities(c, fallback=False)
    assert ctrl_exit["counters"]["runs_started"] == 1, ctrl_exit
    # The loop ran over the link (3000 states one way, 3000 commands the other, and discovery).
    assert sent["A"] >= 3000 and sent["B"] >= 3000, sent
    if loss:
        # 1% of ~6000 datagrams each way: the loss was really there.
        assert dropped["A"] > 0 and dropped["B"] > 0, dropped
    peers = rep["peers"]
    assert peers["command_publishers_at_start"] == peers["command_publishers_at_end"] == 1, peers
    assert not peers["controller_lost_at_s"], peers


@pytest.mark.parametrize("loss", [0, 1], ids=["clean", "loss1"])
def test_realtime_1khz_across_the_link(hosts, loss):
    if loss:
        hosts.loss(loss)
    ctrl, plant = start_pair(hosts, *p(mode="realtime", run_duration=3.0, realtime_period=PERIOD,
                                       max_fallback_share=1.0))
    assert plant.wait_event("clock_started", 15)["state_0_answered"], plant.stderr_tail()
    rep, ctrl_exit = finish(ctrl, plant)
    c, t = rep["counters"], rep["timing"]
    rt = t["round_trip_s"]
    late, missing = shares(c)
    dropped = hosts.dropped() if loss else {"A": 0, "B": 0}
    print(f"\nreal time 1 kHz across the link, {loss}% loss (load {load()}): "
          f"round trip median {rt['median'] * 1e6:.0f} us, p99 {rt['p99'] * 1e6:.0f} us, "
          f"p99.9 {rt['p999'] * 1e6:.0f} us, max {rt['max'] * 1e6:.0f} us; "
          f"late {100 * late:.2f}%, missing {100 * missing:.2f}%, fallback windows {c['fallback_activations']} "
          f"({c['fallback_periods']} periods), overruns {c['overruns']}; dropped by the loss rule {dropped}; "
          f"scheduling {t['scheduling']}")
    assert rep["mode"] == "realtime" and rep["interrupted"] is False and rep["complete"] is True
    assert c["states_published"] == 3000, c
    check_counter_identities(c, fallback=False)
    assert c["commands_rejected"] == 0 and c["commands_foreign"] == 0, c
    assert 2.99 <= rep["wall_time_s"] < 4.0, rep["wall_time_s"]
    # The round trip over the link (no switch, no injected delay) fits inside a period; its
    # tail, on this shared 2-core machine, within a few periods.
    assert 0 < rt["count"] <= c["states_published"], rt
    assert 0 < rt["median"] <= rt["p99"] <= rt["p999"] <= rt["max"], rt
    # Measured 190-430 us median (loopback at the same load: 160-450 us), p99 0.4-1.1 ms.
    assert rt["median"] < PERIOD, rt
    assert rt["p99"] < 5 * PERIOD, rt
    # Late and missing shares: a quiet run (no stall of this shared VM: no overrun, no fail-safe
    # window) misses only what the link lost (1% each way: ~2% of the periods; measured 0.2%
    # clean, 2.4% at 1% loss) and at most 5%. A stall of the VM or of one node costs tens to
    # hundreds of periods, on loopback just as much (measured side by side at load 1-7: 0.2-60%
    # missing on both); the pair suite's bound then applies (tests/pair/test_realtime.py: the loop still
    # mostly closed).
    quiet = c["overruns"] == 0 and c["fallback_activations"] == 0
    bound = 0.05 if quiet else 0.5
    print(f"{'quiet run' if quiet else 'stalled run (overruns or fail-safe windows)'}: missing bound {bound:.0%}")
    assert missing <= bound and late <= bound, c
    assert c["fallback_periods"] <= bound * c["states_published"], c
    if quiet:
        assert rep["fallback_active_at_end"] is False, c  # (a stall may come at the very end)
    if loss:
        assert dropped["A"] > 0 and dropped["B"] > 0, dropped
    assert ctrl_exit["counters"]["commands_sent"] >= 0.5 * c["states_published"], ctrl_exit


CUT = 0.2  # s


@pytest.mark.parametrize("how", ["drop", "carrier"])
def test_link_cut_engages_the_fail_safe_and_the_loop_closes_again(hosts, how):
    """`drop`: the link stops carrying for 200 ms, both hosts' interfaces up (a switch glitch, a
    cable pulled between switches: nobody is told, packets vanish); `carrier`: A's NIC loses its
    carrier for 200 ms (a cable pulled at the plant's machine; B's end is down meanwhile)."""
    cut, restore = {"drop": (hosts.cut, hosts.restore), "carrier": (hosts.carrier_down, hosts.carrier_up)}[how]
    ctrl, plant = start_pair(hosts, *p(mode="realtime", run_duration=3.0, realtime_period=PERIOD,
                                       command_timeout=TIMEOUT, max_fallback_share=1.0))
    assert plant.wait_event("clock_started", 15)["state_0_answered"], plant.stderr_tail()
    time.sleep(1.0)
    cut0, cut1 = cut()
    time.sleep(max(0.0, CUT - (time.time() - cut0)))
    back0, back1 = restore()
    rep, ctrl_exit = finish(ctrl, plant)
    c, ft = rep["counters"], rep["fallback_times"]
    late, missing = shares(c)
    log = plant.stderr()
    # The fail-safe window of the cut: the activation in effect when the link returned (the last
    # one before; a stall of this VM may have started and ended one just before or at the cut,
    # answered from socket buffers), and the first return to valid commands after it.
    # Wall-clock figures are from the middle of the fault's command (its bracket, +-half of it,
    # is printed).
    engaged = [(x, line) for x, line in log_lines(log, "fail-safe") if x < back0]
    assert engaged and engaged[-1][0] >= cut0 - 1.0, f"no fail-safe during the cut:\n{plant.stderr_tail()}"
    t_engaged, line = engaged[-1]
    left = [x for x, _ in log_lines(log, "leaving fallback") if x > t_engaged]
    t_cut, t_back = (cut0 + cut1) / 2, (back0 + back1) / 2
    latency = t_engaged - t_cut
    reclosed = left[0] - t_back if left else None
    # Its event in the report, by the sim time the log line names ("(sim time 1.0260 s)").
    at = float(line.split("(sim time ")[1].split(" s)")[0])
    window = [e for e in ft["events"] if abs(e["at_s"] - at) < 1e-3]
    assert window, (line, ft)
    back = f"{1e3 * reclosed:.1f} ms after the link returned" if reclosed is not None else "NEVER"
    print(f"\n200 ms link cut ({how}), real time 1 kHz (load {load()}): "
          f"fail-safe {1e3 * latency:.1f} ms after the cut (+-{1e3 * (cut1 - cut0) / 2:.1f}; the watchdog's own measure "
          f"{1e3 * window[0]['wall_latency_s']:.1f} ms), loop closed again {back} "
          f"(+-{1e3 * (back1 - back0) / 2:.1f}), fail-safe window "
          f"{1e3 * (left[0] - t_engaged) if left else float('nan'):.0f} ms; link out {1e3 * (t_back - t_cut):.0f} ms; "
          f"late {100 * late:.2f}%, missing {100 * missing:.2f}%, {c['fallback_periods']} periods on the fail-safe; "
          f"counters {c}; "
          f"fail-safe windows at sim {[round(e['at_s'], 3) for e in ft['events']]} s; "
          f"peers lost/back {rep['peers']['controller_lost_at_s']}/{rep['peers']['controller_back_at_s']}")
    assert c["states_published"] == 3000 and rep["interrupted"] is False, c
    check_counter_identities(c, fallback=False)
    assert c["commands_rejected"] == 0 and c["commands_foreign"] == 0, c
    # The watchdog engaged command_timeout after the last command that got through (which came
    # at or a little before the cut), checked once per period (upper bound only: a stall just
    # before the cut may have engaged it already).
    assert latency <= TIMEOUT + 2 * PERIOD + SLACK + (cut1 - cut0), latency
    assert TIMEOUT <= window[0]["wall_latency_s"] <= TIMEOUT + PERIOD + SLACK, (window, ft)
    # The cut cost its periods: at least the ~180 ms between the watchdog and the link's return.
    assert c["fallback_periods"] >= (CUT - TIMEOUT - SLACK) / PERIOD, c
    # And the loop closed again: valid commands soon after the link returned, to the end.
    assert reclosed is not None, f"the loop never closed again after the link returned\n{plant.stderr_tail()}"
    # Not before the link returned (nothing crossed while it was out), and at once after it.
    assert -(back1 - back0) / 2 - 0.002 <= reclosed <= 0.5, reclosed
    assert rep["fallback_active_at_end"] is False, ft
    assert ctrl_exit["counters"]["commands_sent"] >= 0.5 * c["states_published"], ctrl_exit


@pytest.mark.parametrize("env", [{"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}, {"ROS_LOCALHOST_ONLY": "1"}],
                         ids=["discovery-range", "localhost-only"])
def test_localhost_only_does_not_talk_across(hosts, domain, env):
    # Localhost-only on both machines: DDS bound to loopback, so the plant on A never finds the
    # controller on B; it waits startup_timeout, runs its crash on the fail-safe and fails
    # (README: "no controller matched within startup_timeout", a run never answered exits 1).
    both = base_env(domain, **env)
    before = hosts.link_counters()
    ctrl = hosts.launch(hosts.b, "controller", env=both)
    ctrl.wait_event("start", 15)
    plant = hosts.launch(hosts.a, "plant", *p(startup_timeout=2.0, lockstep_timeout=0.05, exit_after_run=True), env=both)
    assert plant.wait_event("start", 15)["localhost_only"] is True
    rep, ctrl_exit = finish(ctrl, plant, expect_rc=1)
    sent = crossed(before, hosts.link_counters())
    c = rep["counters"]
    print(f"\nlocalhost-only ({env}) on both hosts: plant exit 1, problems {rep['problems']}, "
          f"controller states received {ctrl_exit['counters']['states_received']}, packets on the link {sent}")
    assert "no controller matched within startup_timeout" in plant.stderr(), plant.stderr_tail()
    assert rep["problems"] and "never answered" in rep["problems"][0], rep["problems"]
    assert c["commands_received"] == 0 and c["commands_missing"] == c["states_published"] == 3000, c
    assert c["fallback_activations"] >= 1 and rep["fallback_active_at_end"] is True, c
    assert ctrl_exit["counters"]["states_received"] == 0, ctrl_exit
    assert sent == {"A": 0, "B": 0}, f"localhost-only nodes sent on the lab link: {sent}"

    # Control: the same two hosts without the variable pair at once (so this test can fail).
    before = hosts.link_counters()
    ctrl, plant = start_pair(hosts, *p(startup_timeout=2.0))
    assert plant.wait_event("start", 0)["localhost_only"] is False
    rep, ctrl_exit = finish(ctrl, plant)
    sent = crossed(before, hosts.link_counters())
    print(f"control run (default discovery range): counters {rep['counters']}, packets on the link {sent}")
    assert rep["counters"]["commands_missing"] == 0 and rep["counters"]["fallback_activations"] == 0, rep["counters"]
    assert sent["A"] >= 3000 and sent["B"] >= 3000, sent
