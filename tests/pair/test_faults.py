"""Faults a testbed must survive without a quietly wrong number (issue: "survives faults"):
a killed and restarted controller, a killed plant (its recordings readable up to the last
flush), random packet loss on loopback in both modes, and a full disk. Each case prints what
happened to the occupant (vs the undisturbed run) and to the data."""
import csv
import json
import pathlib
import signal
import subprocess
import time

import pytest

from testlib import TESTBED, base_env, check_counter_identities, offline_shock, p

FORCES = ["pelvis", "upper_torso_compression", "viscera"]


def deviation(rep):
    lock = offline_shock(6.71, "semi-active")
    return {f: round(rep["forces_kN"][f] / lock["forces_kN"][f] - 1, 4) for f in FORCES}


@pytest.fixture
def loss():
    """loss(percent): drops that share of every UDP datagram sent in this namespace (nftables)."""
    added = []

    def set_loss(percent):
        cmds = [["nft", "add", "table", "inet", "seat_loss"],
                ["nft", "add", "chain", "inet", "seat_loss", "out", "{ type filter hook output priority 0; }"],
                ["nft", "add", "rule", "inet", "seat_loss", "out", "meta", "l4proto", "udp",
                 "numgen", "random", "mod", "100", "<", str(percent), "drop"]]
        for c in cmds:
            subprocess.run(c, check=True)
        added.append(percent)

    yield set_loss
    if added:
        subprocess.run(["nft", "delete", "table", "inet", "seat_loss"], check=False)


@pytest.mark.parametrize("kill_at", [0.005, 0.020, 0.060])
def test_controller_killed_and_restarted_closes_the_loop_again(launch, kill_at):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    plant = launch("plant", *p(mode="realtime", run_duration=3.0, realtime_period=0.001, exit_after_run=True,
                                max_fallback_share=1.0))
    assert plant.wait_event("clock_started", 15)["state_0_answered"], plant.stderr_tail()
    time.sleep(kill_at)
    ctrl.signal(signal.SIGKILL)
    assert ctrl.wait(5) == -signal.SIGKILL
    again = launch("controller", name="controller-restarted")
    again.wait_event("start", 15)
    assert plant.wait(30) == 0, plant.stderr_tail()
    rep = plant.wait_event("report", 1)
    again.stop()
    c, events = rep["counters"], rep["fallback_times"]["events"]
    print(f"\ncontroller killed at {kill_at * 1e3:.0f} ms and restarted: counters {c}, "
          f"fallback windows start {[e['at_s'] for e in events][:5]}, forces vs lockstep {deviation(rep)}, "
          f"peers {rep['peers']}")
    assert c["fallback_activations"] >= 1 and events[0]["at_s"] < 1.5, c
    # The restarted controller closed the loop again before the end.
    assert rep["fallback_active_at_end"] is False, c
    assert c["commands_missing"] < 0.8 * c["states_published"], c


def test_killed_plant_leaves_readable_recordings(launch, tmp_path):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    plant = launch("plant", *p(mode="realtime", run_duration=5.0, realtime_period=0.001, output_dir=tmp_path, max_fallback_share=1.0,
                               exit_after_run=True))
    assert plant.wait_event("clock_started", 15)["state_0_answered"], plant.stderr_tail()
    time.sleep(1.45)
    plant.signal(signal.SIGKILL)
    assert plant.wait(5) == -signal.SIGKILL
    ctrl.stop()
    # The placeholder report says the run never finished, and the report tool says so.
    rep = json.loads((tmp_path / "semi-active_report.json").read_text())
    assert rep["complete"] is False and rep["mode"] == "realtime", rep
    o = subprocess.run([str(TESTBED), "report", str(tmp_path)], capture_output=True, text=True)
    assert o.returncode == 2 and "incomplete" in o.stderr, o.stderr
    # The CSV holds whole rows up to the last flush (every 50 ms): at least 1.3 s of the 1.45 s
    # (flushed every 0.5 s it kept only 1.0 s).
    with open(tmp_path / "semi-active.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    complete = [r for r in rows if None not in r.values() and all(v != "" for v in r.values())]
    t_last = float(complete[-1]["time_s"])
    # The MCAP's closed chunks are readable by a streaming reader (no summary: killed; the
    # chunk being written when the kill came is cut off, and a reader stops there).
    from mcap.records import Message
    from mcap.stream_reader import StreamReader
    n, tail = 0, None
    with open(tmp_path / "semi-active.mcap", "rb") as f:
        try:
            for record in StreamReader(f, emit_chunks=False).records:
                n += isinstance(record, Message)
        except Exception as e:  # the cut-off chunk
            tail = e
    print(f"\nplant SIGKILLed 1.45 s into a real-time run: CSV rows to t = {t_last:.3f} s, {n} MCAP messages "
          f"readable (then: {type(tail).__name__})")
    assert t_last >= 1.3, t_last
    assert n >= 1300 * 3, n  # state + body + clock per period, >= 1.3 s of them
    # `seat-testbed bag repair` rebuilds the killed bag (summary, metadata.yaml): rosbag2's
    # reader (rosbags) then opens it, with every message the streaming reader could read.
    bag = tmp_path / "semi-active"
    assert not (bag / "metadata.yaml").exists()
    o = subprocess.run([str(TESTBED), "bag", "repair", str(bag), "--format", "json"], capture_output=True, text=True)
    assert o.returncode == 0, o.stderr
    repaired = json.loads(o.stdout)
    assert repaired["message_count"] == n, (repaired, n)
    from rosbags.rosbag2 import Reader
    with Reader(bag) as r:
        got = {c.topic: c.msgcount for c in r.connections}
        read = sum(1 for _ in r.messages())
    print(f"repaired bag: {got}")
    assert read == n and got["/seat/state"] >= 1300, got


@pytest.mark.parametrize("mode,percent", [("lockstep", 5), ("lockstep", 20), ("lockstep", 50), ("realtime", 5), ("realtime", 20),
                                          ("realtime", 50)])
def test_random_loss(launch, loss, mode, percent):
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    # Discovery first, loss after (but before the run starts, so the crash itself is under
    # loss): what is measured is the loop, not a lossy discovery. The plant reads commands best
    # effort (msgs/src/qos.rs): no head-of-line blocking behind a command being repaired.
    plant = launch("plant", *p(mode=mode, run_duration=0.5 if mode == "realtime" else 0.15, exit_after_run=True, max_fallback_share=1.0,
                               discovery_settle=2.0))
    plant.wait_event("start", 15)
    time.sleep(1.0)
    loss(percent)
    assert plant.wait_event("run", 15)["mode"] == mode
    assert plant.wait(120) == 0, plant.stderr_tail()
    rep = plant.wait_event("report", 1)
    ctrl.stop()
    c = rep["counters"]
    print(f"\n{percent}% loss, {mode}: counters {c}, fallback windows {len(rep['fallback_times']['events'])}, "
          f"forces vs undisturbed lockstep {deviation(rep)}")
    check_counter_identities(c, fallback=mode == "lockstep")
    assert rep["interrupted"] is False and c["commands_rejected"] == 0, c
    if mode == "lockstep":
        # Lost states are re-sent, lost commands repeated: the loop stays closed.
        assert rep["fallback_active_at_end"] is False, c
        if percent <= 20:
            assert c["fallback_activations"] == 0, c
            assert deviation(rep) == {f: 0.0 for f in FORCES}
    else:
        # Real time cannot wait: lost states go unanswered, and a reliable command repaired by
        # retransmission arrives periods late. Counted (the identities above), never applied
        # out of order; at 5% the loop stays mostly closed.
        assert c["commands_received"] > 0, c
        if percent <= 5:
            assert c["commands_missing"] < 0.5 * c["states_published"], c


@pytest.mark.parametrize("size", ["16k", "200k", "1m"])
def test_full_disk_names_every_file_and_finishes_the_others(launch, domain, tmp_path, size):
    """The plant writes into a tmpfs of `size` (a private mount namespace): whatever does not fit
    is named in the report and the exit code, and the run itself is unaffected."""
    mnt = tmp_path / "small"
    mnt.mkdir()
    ctrl = launch("controller")
    ctrl.wait_event("start", 15)
    # What is left in the tmpfs is listed before its mount namespace (and the tmpfs) goes.
    left = tmp_path / "left.txt"
    script = (f"mount -t tmpfs -o size={size} tmpfs {mnt} || exit 9; {pathlib.Path(__file__).parents[2]}/target/release/"
              f"seat_plant_node --ros-args -p output_dir:={mnt}/out -p exit_after_run:=true; rc=$?; "
              f"find {mnt} -type f > {left}; cp -a {mnt}/out {tmp_path}/kept; exit $rc")
    out = subprocess.run(["unshare", "-m", "sh", "-c", script], capture_output=True, text=True, timeout=60,
                         env=base_env(domain))
    ctrl.stop()
    reports = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{") and '"report"' in line]
    assert reports, out.stderr[-2000:]
    rep = reports[-1]
    errors = rep["output_errors"]
    print(f"\ndisk of {size}: exit {out.returncode}, output errors {errors}, sim time {rep['sim_time_s']}")
    assert rep["sim_time_s"] == pytest.approx(0.3) and rep["counters"]["commands_missing"] == 0
    assert errors, "a 1.3 MB CSV cannot fit: something must be reported"
    assert all(str(mnt) in e for e in errors), errors
    # Each failure says why, the OS's own words included (the MCAP's said only "I/O error from
    # writing, or reading a compression stream").
    assert all("No space left on device" in e for e in errors), errors
    files = left.read_text().split()
    assert not [f for f in files if f.endswith(".tmp")], f"temporary files left behind: {files}"
    assert out.returncode == 1
    assert "output" in out.stderr
    # What was written before the disk filled stays readable: the MCAP's tail that no reader
    # can use (the chunk open when the write failed) is at most one chunk, and `bag repair`
    # on a copy with room rebuilds a bag rosbag2's reader opens, its states one per period
    # from the start. With the mcap crate's 768 KiB chunks the 200 KiB disk kept 90 KB of
    # which only the 4 messages of the first flush were readable.
    kept = tmp_path / "kept" / "semi-active"
    size, tail = mcap_unreadable_tail(kept / "semi-active_0.mcap")
    states = repaired_states(kept)
    print(f"MCAP of {size} B: {tail} B unreadable at its end; {len(states)} states kept after repair")
    assert tail <= MCAP_CHUNK_BYTES + 4096, (size, tail)
    assert states == pytest.approx([i * 1e-4 for i in range(len(states))], abs=1e-9)
    assert len(states) >= (size - MCAP_CHUNK_BYTES - 8192) / 700, (size, len(states))


# seat_msgs::mcap_rec::CHUNK_BYTES: a chunk is closed once it holds this much.
MCAP_CHUNK_BYTES = 64 * 1024


def mcap_unreadable_tail(path):
    """(file size, bytes after the last whole record): walks the MCAP's records (opcode, u64
    length, body) from the 8-byte magic; a record that runs past the end is the cut-off one."""
    data = path.read_bytes()
    at = 8
    while at + 9 <= len(data):
        end = at + 9 + int.from_bytes(data[at + 1:at + 9], "little")
        if end > len(data):
            break
        at = end
    return len(data), len(data) - at


def repaired_states(bag):
    """The sim times (s) of the /seat/state messages of `bag` after `seat-testbed bag repair`,
    read by rosbag2's reader (rosbags)."""
    o = subprocess.run([str(TESTBED), "bag", "repair", str(bag), "--format", "json"], capture_output=True, text=True)
    assert o.returncode == 0, o.stderr
    from rosbags.rosbag2 import Reader
    with Reader(bag) as r:
        conns = [c for c in r.connections if c.topic == "/seat/state"]
        return [t * 1e-9 for _, t, _ in r.messages(connections=conns)]
