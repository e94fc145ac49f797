"""A soak: the node pair in real time at 1 kHz for a long run (bench/soak.sh: 30 min by default;
tests/pair/test_soak.py: 2 min), sampled from outside every second, then checked:

- resident memory (VmRSS) of each node flat within 1 MB after the first 10 s of the run;
- sim time within one period of wall time at the end (the plant's `progress` events: the sim
  time reached against the wall clock since its real-time clock started; the least lag of the
  last 10 s, so a stall on the very last ticks is not taken for a drift);
- late and missing commands, and overruns, per minute of sim time (the plant's `progress`
  events carry its counters every second of sim time);
- every file complete: the report JSON (complete, the report event's counters), the CSV (one row
  per record_period from 0 to the end), the MCAP read to its end by the `mcap` reader (one state,
  one body-accelerations message and one /clock per state published, one command message per
  command received, the state seqs 0..N-1 in order, its summary's counts equal to what was read)
  and the bag opened by `rosbags` (metadata.yaml's counts equal to the MCAP's).

The scenario is vibration (z0 = A sin 2 pi f t, 5 Hz, 25.4 mm: the nodes' defaults) on the
semi-active seat: a crash is over in 0.3 s and leaves the seat at rest, so for the rest of a long
run the law would answer a still seat; under vibration every period's command differs, so the
law, the lag, the command path and the recordings are all busy for the whole run.

Importable (tests/pair/test_soak.py loads this file: one copy of the sampler and the checks) and
runnable (`python bench/soak.py --seconds S --out DIR`, through bench/soak.sh, which isolates the
network). Standard library plus the venv's `mcap` and `rosbags` (tests/requirements.d/).
"""
import argparse
import csv
import json
import os
import pathlib
import struct
import subprocess
import sys
import threading
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
BIN = REPO / "target" / "release"
HZ = os.sysconf("SC_CLK_TCK")
PERIOD = 0.001
# The sampler's interval, s.
SAMPLE_EVERY = 1.0
# Memory is judged after this much of the run (start-up transient: DDS discovery, the first
# chunks, the allocator's arenas), s; flat means max - value at SETTLE within FLAT_KB.
SETTLE = 10.0
FLAT_KB = 1024
# A short run (the 2-minute test) also extrapolates: the slope of RSS from SLOPE_FROM s to the
# run's end (the median over 10 s spans: a steady growth, not an allocator's one-off step;
# steady_growth() says why),
# beyond the allowance, times the 30-minute soak's judged span (1800 s - SETTLE), must stay within
# FLAT_KB too, so slow growth that only a long run would push past 1 MB fails in 2 minutes.
SLOPE_FROM = 30.0
SOAK_SECONDS = 1800.0
# The one growth allowed for, and only for the plant, which records: the MCAP writer (mcap 0.24)
# keeps a chunk index entry in memory per chunk until it writes the summary at the end, and the
# plant closes a chunk every 50 ms flush so a killed plant loses at most 50 ms: ~19 chunks/s at
# ~340 bytes each, measured 6.4 KB/s (11.5 MB over 30 minutes, 23 MB at the 3600 s maximum run).
# Splitting the bag into files, as rosbag2's max_bag_duration does, would bound it; until then the
# checks judge the growth beyond it and print both.
MCAP_INDEX_KB_PER_S = {"plant": 6.5}
# Late and missing commands of any one minute, as a share of its 60,000 periods. Measured on this
# 2-core VM: 0.1-0.3% each when the machine is otherwise idle; ~4% late and 17-21% missing (fail-
# safe windows: the controller is not real-time scheduled) while other sessions compiled with rustc
# on both cores. 5% is the plant's own default limit on fail-safe periods (max_fallback_share): a
# loop that degrades over the run, or breaks, crosses it; a CI machine running its suites one
# after another stays well under it.
LATE_BOUND = 0.05
MISSING_BOUND = 0.05
SUSPENSION = "semi-active"


def physics_step(seconds):
    """The default 0.1 ms RK4 step, or 0.2 ms where the config refuses a run of more than 1e7
    steps (its combined check, from when a run kept every step: 1000 s at 0.1 ms)."""
    return 1e-4 if seconds / 1e-4 <= 1e7 else 2e-4


def plant_args(seconds, out_dir, period=PERIOD, extra=()):
    """The plant's ROS args for a soak run of `seconds` of sim time writing into `out_dir`
    (one CSV row per control period: every physics step would be 10 rows per period)."""
    # max_fallback_share 1: a run with many fail-safe periods still ends with exit 0 and its files,
    # and the per-minute shares judge it.
    params = dict(mode="realtime", realtime_period=period, run_duration=seconds, scenario="vibration",
                  suspension=SUSPENSION, output_dir=out_dir, record_period=period, exit_after_run="true",
                  max_fallback_share=1.0, physics_step=physics_step(seconds))
    out = []
    for k, v in params.items():
        out += ["-p", f"{k}:={v}"]
    return out + list(extra)


def node_env(domain):
    """The nodes' environment on `domain`, with their own default logging (RUST_LOG unset: info,
    RustDDS at warn; RUST_LOG=info would add RustDDS's ~2,000 info lines a second at 1 kHz)."""
    e = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_DISTRO=os.environ.get("ROS_DISTRO", "jazzy"))
    for k in ("ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOCALHOST_ONLY", "ROS_STATIC_PEERS", "ROS_SECURITY_ENABLE", "RUST_LOG"):
        e.pop(k, None)
    return e


class Proc:
    """A node process: its stdout JSON events with the monotonic time each was read, stderr in a file."""

    def __init__(self, name, args, env, log_dir):
        self.name = name
        self.stderr_path = pathlib.Path(log_dir) / f"{name}.stderr"
        self._err = open(self.stderr_path, "wb")
        self.events = []  # (monotonic time read, parsed JSON line)
        self._cv = threading.Condition()
        self.proc = subprocess.Popen([str(a) for a in args], stdout=subprocess.PIPE, stderr=self._err, env=env)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for raw in self.proc.stdout:
            try:
                ev = json.loads(raw)
            except json.JSONDecodeError:
                ev = {"event": "<not json>", "line": raw.decode("utf-8", "replace")}
            with self._cv:
                self.events.append((time.monotonic(), ev))
                self._cv.notify_all()
        with self._cv:
            self._cv.notify_all()

    def all(self, event):
        with self._cv:
            return [e for _, e in self.events if e.get("event") == event]

    def wait_event(self, event, timeout):
        """(time read, event) of the first `event` line, waiting up to timeout s; raises on timeout."""
        deadline = time.monotonic() + timeout
        with self._cv:
            while True:
                for t, e in self.events:
                    if e.get("event") == event:
                        return t, e
                left = deadline - time.monotonic()
                if left <= 0 or (self.proc.poll() is not None and not self._reader.is_alive()):
                    raise RuntimeError(f"{self.name}: no {event!r} event within {timeout} s "
                                       f"(exit code {self.proc.poll()}); stderr tail:\n{self.stderr_tail()}")
                self._cv.wait(min(left, 0.2))

    def stderr_tail(self, n=15):
        self._err.flush()
        lines = [x for x in self.stderr_path.read_text(errors="replace").splitlines() if "Message size" not in x]
        return "\n".join(lines[-n:])

    def stop(self, timeout=10):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        self._reader.join(5)
        self._err.close()
        return self.proc.returncode


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise OSError("no VmRSS")


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / HZ


def sample(procs, samples, stop):
    """Every SAMPLE_EVERY s until `stop` is set: (monotonic time, RSS KiB, CPU s) of each process."""
    nxt = time.monotonic()
    while not stop.is_set():
        now = time.monotonic()
        for name, pid in procs.items():
            try:
                samples[name].append((now, rss_kb(pid), cpu_s(pid)))
            except (OSError, ValueError):
                pass
        nxt += SAMPLE_EVERY
        stop.wait(max(0.0, nxt - time.monotonic()))


def run(seconds, out_dir, domain=42, period=PERIOD, log=print, plant_extra=(), plant_bin=None):
    """Runs the pair for `seconds` of real time at `period`, sampling both nodes; returns the raw
    material of the checks (samples, the plant's events, exit codes, paths), also written to
    out_dir/raw.json (`--recheck DIR` checks it again). `plant_bin`: another plant binary."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rec = out_dir / "recordings"
    env = node_env(domain)
    ctrl = Proc("controller", [BIN / "mr_controller_node"], env, out_dir)
    plant = None
    try:
        ctrl.wait_event("start", 15)
        plant = Proc("plant", [plant_bin or BIN / "seat_plant_node", "--ros-args", *plant_args(seconds, rec, period, plant_extra)], env, out_dir)
        samples = {"plant": [], "controller": []}
        stop = threading.Event()
        sampler = threading.Thread(target=sample, args=({"plant": plant.proc.pid, "controller": ctrl.proc.pid}, samples, stop),
                                   daemon=True)
        sampler.start()
        t_clock, started = plant.wait_event("clock_started", 30)
        if not started.get("state_0_answered"):
            raise RuntimeError(f"the real-time clock started without an answer to state 0: {started}")
        log(f"soak: clock started; {seconds:.0f} s at {1 / period:.0f} Hz, scenario vibration, {SUSPENSION}, "
            f"physics step {physics_step(seconds) * 1e3:g} ms")
        last_told = time.monotonic()
        while plant.proc.poll() is None:
            time.sleep(0.5)
            if time.monotonic() - last_told >= 60:
                last_told = time.monotonic()
                prog = plant.all("progress")
                if prog:
                    p, s = prog[-1], samples["plant"][-1:]
                    c = p["counters"]
                    log(f"soak: sim {p['sim_time_s']:.0f} s, wall {p['wall_time_s']:.3f} s, late {c['commands_late']}, "
                        f"missing {c['commands_missing']}, plant RSS {s[0][1] if s else '?'} KiB")
            if time.monotonic() - t_clock > seconds + 600:
                raise RuntimeError("the plant is still running 10 min after its run should have ended")
        t_end, _ = plant.wait_event("report", 60)
        stop.set()
        sampler.join(5)
        rc_plant = plant.stop()
        rc_ctrl = ctrl.stop()
        res = {"seconds": seconds, "period": period, "out_dir": str(out_dir), "recordings": str(rec), "samples": samples,
               "t_clock": t_clock, "t_report": t_end, "progress": plant.all("progress"), "report": plant.all("report"),
               "rc_plant": rc_plant, "rc_controller": rc_ctrl}
        (out_dir / "raw.json").write_text(json.dumps(res))
        return res
    finally:
        for p in (plant, ctrl):
            if p is not None and p.proc.poll() is None:
                p.proc.kill()


# ---- the checks: each returns (figures, problems) -------------------------------------------

def steady_growth(samples, window=10.0):
    """RSS growth rate (KiB/s) of (t, rss, ...) samples: the median of the growth over
    consecutive `window`-second spans. A steady growth (a leak) raises every span; an
    allocator's one-off step raises one: the MCAP index's vector doubles its capacity at ~26,
    52, 104 s of a run (measured: 100-450 KiB jumps of RSS within 2 s, 2-4 KiB/s between them),
    and a least-squares slope over a 2-minute run read the one at 104 s as 536 KiB/min
    (the CI of 93fc177 failed on it), a median of pairwise slopes as 460."""
    spans, k = [], 0
    for i, s in enumerate(samples):
        if s[0] - samples[k][0] >= window:
            spans.append((s[1] - samples[k][1]) / (s[0] - samples[k][0]))
            k = i
    if not spans:
        return None
    spans.sort()
    m = len(spans) // 2
    return spans[m] if len(spans) % 2 else 0.5 * (spans[m - 1] + spans[m])


def memory(samples, t_clock, t_run_end, settle=SETTLE, flat_kb=FLAT_KB):
    """RSS of each node at `settle` s after the clock started and its max from then until the run
    ended (the report's own allocations after the last period are not the run's), and CPU."""
    figs, bad = {}, []
    for name, ss in samples.items():
        run = [s for s in ss if t_clock + settle <= s[0] <= t_run_end]
        if len(run) < 2:
            bad.append(f"{name}: {len(run)} RSS samples between {settle} s and the run's end")
            continue
        allowed = MCAP_INDEX_KB_PER_S.get(name, 0.0)
        base = run[0][1]
        top = max(s[1] for s in run)
        t_top = next(s[0] for s in run if s[1] == top) - t_clock
        # Growth beyond the allowance: RSS less the index written by each sample's time.
        net_top = max(s[1] - allowed * (s[0] - run[0][0]) for s in run) - base
        cpu = (run[-1][2] - run[0][2]) / (run[-1][0] - run[0][0])
        tail = [s for s in run if s[0] >= t_clock + SLOPE_FROM]
        slope = steady_growth(tail) if len(tail) >= 10 else None
        projected = None if slope is None else (slope - allowed) * (SOAK_SECONDS - settle)
        after = [s[1] for s in ss if s[0] > t_run_end]
        figs[name] = {"rss_at_settle_kb": base, "rss_max_kb": top, "rss_max_at_s": round(t_top, 1),
                      "rss_growth_kb": top - base, "rss_end_kb": run[-1][1], "rss_max_after_run_kb": max(after, default=None),
                      "rss_first_kb": ss[0][1] if ss else None, "cpu_share": round(cpu, 4), "samples": len(run),
                      "rss_slope_kb_per_min": None if slope is None else round(slope * 60, 2),
                      "rss_projected_soak_growth_kb": None if projected is None else round(projected),
                      "mcap_index_allowance_kb_per_s": allowed, "rss_growth_beyond_allowance_kb": round(net_top)}
        if net_top > flat_kb:
            bad.append(f"{name}: RSS {base} KiB at {settle:.0f} s -> max {top} KiB at {t_top:.0f} s "
                       f"(+{net_top:.0f} KiB beyond the MCAP index's {allowed} KiB/s > {flat_kb} KiB)")
        if projected is not None and projected > flat_kb:
            bad.append(f"{name}: RSS grows {slope * 60:.0f} KiB/min from {SLOPE_FROM:.0f} s on ({allowed * 60:.0f} KiB/min "
                       f"allowed for the MCAP index): {projected:.0f} KiB more over a {SOAK_SECONDS / 60:.0f}-minute soak (> {flat_kb} KiB)")
    return figs, bad


def drift(progress, period, window=10.0):
    """Sim time against the plant's wall clock at the end: wall - sim of the progress events of
    the last `window` s of sim time (one a second, the last one after the last period), judged by
    the smallest. A tick grid that drifts (a relative sleep, missed periods skipped) is behind by
    as much in every one of them; a stall that happens to fall on the run's last ticks (this VM
    stalls a process for up to ~100 ms under load) delays only those, and the loop catches up."""
    if not progress:
        return {}, ["no progress event from the plant"]
    last = progress[-1]
    end = [p for p in progress if p["sim_time_s"] >= last["sim_time_s"] - window + 1e-9]
    lag = min(p["wall_time_s"] - p["sim_time_s"] for p in end)
    lags = [p["wall_time_s"] - p["sim_time_s"] for p in progress]
    figs = {"sim_time_s": last["sim_time_s"], "wall_time_s": last["wall_time_s"],
            "wall_minus_sim_s": last["wall_time_s"] - last["sim_time_s"], "end_lag_s": lag, "end_events": len(end),
            "max_wall_minus_sim_s": max(lags), "min_wall_minus_sim_s": min(lags), "events": len(progress)}
    bad = []
    if abs(lag) > period:
        bad.append(f"sim time {last['sim_time_s']:.6f} s vs wall {last['wall_time_s']:.6f} s at the end: wall - sim is at "
                   f"least {lag * 1e3:+.3f} ms over the last {window:g} s, more than one period ({period * 1e3:g} ms)")
    return figs, bad


def per_minute(progress, minute=60.0):
    """Late, missing, fail-safe and overrun shares of each minute of sim time (a last partial
    minute of at least half a minute counts too), from the counters of the progress events."""
    rows, prev = [], {"sim_time_s": 0.0, "counters": {}}
    edges = [p for p in progress if abs(p["sim_time_s"] / minute - round(p["sim_time_s"] / minute)) < 1e-6
             and round(p["sim_time_s"] / minute) >= 1]
    if progress and progress[-1] not in edges and progress[-1]["sim_time_s"] - (edges[-1]["sim_time_s"] if edges else 0) >= minute / 2:
        edges.append(progress[-1])
    for p in edges:
        c, c0 = p["counters"], prev["counters"]
        d = {k: c[k] - c0.get(k, 0) for k in ("states_published", "commands_late", "commands_missing", "fallback_periods",
                                            "overruns", "commands_received")}
        n = d["states_published"]
        rows.append({"to_s": p["sim_time_s"], "states": n, "late": d["commands_late"], "missing": d["commands_missing"],
                     "fallback": d["fallback_periods"], "overruns": d["overruns"],
                     "late_share": d["commands_late"] / n if n else None,
                     "missing_share": d["commands_missing"] / n if n else None})
        prev = p
    return rows


def shares(minutes, late_bound, missing_bound):
    figs = {"minutes": len(minutes)}
    bad = []
    if not minutes:
        return figs, ["no whole minute of progress"]
    for key, bound in (("late_share", late_bound), ("missing_share", missing_bound)):
        vals = [m[key] for m in minutes]
        figs[f"{key}_min"], figs[f"{key}_max"] = min(vals), max(vals)
        for m in minutes:
            if m[key] > bound:
                bad.append(f"minute to {m['to_s']:.0f} s: {key} {m[key]:.3%} > {bound:.1%} ({m})")
    return figs, bad


def _state_seq(data):
    """SeatState's seq from its CDR bytes: header (stamp: int32 + uint32, frame_id: uint32 length
    + bytes), then uint64 seq aligned to 8 (CDR offsets count from after the 4-byte encapsulation)."""
    (n,) = struct.unpack_from("<I", data, 4 + 8)
    off = 8 + 4 + n
    off += -off % 8
    return struct.unpack_from("<Q", data, 4 + off)[0]


def files(rec_dir, report_event, period, seconds):
    """Every recording of the run complete and consistent with the report."""
    from mcap.reader import make_reader

    bad, figs = [], {}
    rec_dir = pathlib.Path(rec_dir)
    c = report_event["counters"]
    n = c["states_published"]
    # The report file: the final one, the run's own.
    rp = rec_dir / f"{SUSPENSION}_report.json"
    try:
        rj = json.loads(rp.read_text())
        if rj.get("complete") is not True:
            bad.append(f"{rp}: complete = {rj.get('complete')!r}")
        if rj.get("counters") != c or rj.get("sim_time_s") != report_event["sim_time_s"]:
            bad.append(f"{rp}: counters/sim time differ from the report event")
        if rj.get("output_errors"):
            bad.append(f"{rp}: output_errors {rj['output_errors']}")
    except (OSError, ValueError) as e:
        bad.append(f"{rp}: {e}")
    leftovers = [p.name for p in rec_dir.rglob("*.tmp")]
    if leftovers:
        bad.append(f"temporary files left: {leftovers}")
    # The CSV: a header, then one row per record period from 0 to the end, in order.
    cp = rec_dir / f"{SUSPENSION}.csv"
    t0 = time.monotonic()
    rows, last_t, gaps = 0, None, 0
    with open(cp, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        ti = header.index("time_s")
        for row in r:
            t = float(row[ti])
            if abs(t - rows * period) > 1e-9:
                gaps += 1
            last_t = t
            rows += 1
    want_rows = round(seconds / period) + 1
    figs["csv"] = {"rows": rows, "expected": want_rows, "last_time_s": last_t, "off_grid": gaps,
                   "bytes": cp.stat().st_size, "read_s": round(time.monotonic() - t0, 1)}
    if rows != want_rows or gaps or last_t is None or abs(last_t - seconds) > 1e-9:
        bad.append(f"{cp}: {rows} rows (expected {want_rows}), last time {last_t}, {gaps} off the {period} s grid")
    # The MCAP, read to its end.
    mp = rec_dir / SUSPENSION / f"{SUSPENSION}_0.mcap"
    t0 = time.monotonic()
    counts, seq_bad, last_state_t, expect_seq = {}, 0, None, 0
    try:
        with open(mp, "rb") as f:
            reader = make_reader(f)
            for _schema, channel, msg in reader.iter_messages(log_time_order=False):
                counts[channel.topic] = counts.get(channel.topic, 0) + 1
                if channel.topic.endswith("seat/state"):
                    if _state_seq(msg.data) != expect_seq:
                        seq_bad += 1
                    expect_seq += 1
                    last_state_t = msg.log_time
            summary = reader.get_summary()
        stats = summary.statistics if summary else None
        summary_counts = {summary.channels[k].topic: v for k, v in stats.channel_message_counts.items()} if stats else None
    except Exception as e:  # noqa: BLE001  (any reader failure is the finding)
        bad.append(f"{mp}: unreadable to its end: {type(e).__name__}: {e}")
        summary_counts = None
    topic = {k: next((t for t in counts if t.endswith(k)), None) for k in
             ("seat/state", "seat/body_accelerations", "/clock", "seat/yield_force_command")}
    want = {"seat/state": n, "seat/body_accelerations": n, "/clock": n, "seat/yield_force_command": c["commands_received"]}
    figs["mcap"] = {"counts": counts, "summary_counts": summary_counts, "bytes": mp.stat().st_size if mp.exists() else None,
                    "read_s": round(time.monotonic() - t0, 1), "last_state_log_time_ns": last_state_t}
    for k, v in want.items():
        got = counts.get(topic[k]) if topic[k] else 0
        if got != v:
            bad.append(f"{mp}: {got} messages on {k}, expected {v}")
    if seq_bad:
        bad.append(f"{mp}: {seq_bad} states out of sequence")
    if summary_counts is not None and summary_counts != counts:
        bad.append(f"{mp}: summary counts {summary_counts} != read {counts}")
    if last_state_t is not None and last_state_t != round((n - 1) * period * 1e9):
        bad.append(f"{mp}: last state at {last_state_t} ns, expected {(n - 1) * period * 1e9:.0f}")
    # The bag as rosbag2 opens it: metadata.yaml's counts are the MCAP's.
    try:
        from rosbags.rosbag2 import Reader

        with Reader(rec_dir / SUSPENSION) as bag:
            meta = {x.topic: x.msgcount for x in bag.connections}
            figs["metadata"] = {"message_count": bag.message_count, "duration_ns": bag.duration}
        if meta != counts:
            bad.append(f"metadata.yaml counts {meta} != the MCAP's {counts}")
    except Exception as e:  # noqa: BLE001
        bad.append(f"{rec_dir / SUSPENSION}: rosbags cannot open the bag: {type(e).__name__}: {e}")
    return figs, bad


def check(res, late_bound, missing_bound, log=print):
    """Every check on a run's material; returns (figures, problems)."""
    period, seconds = res["period"], res["seconds"]
    problems = []
    prog = res["progress"]
    if res["rc_plant"] != 0:
        problems.append(f"plant exit code {res['rc_plant']}")
    if res["rc_controller"] != 0:
        problems.append(f"controller exit code {res['rc_controller']} after SIGTERM")
    if len(res["report"]) != 1:
        problems.append(f"{len(res['report'])} report events")
        return {}, problems
    rep = res["report"][0]
    c = rep["counters"]
    # The run's end on the sampler's clock: the progress event after the last period.
    t_run_end = res["t_clock"] + (prog[-1]["wall_time_s"] if prog else seconds)
    mem, b1 = memory(res["samples"], res["t_clock"], t_run_end)
    dr, b2 = drift(prog, period)
    minutes = per_minute(prog)
    sh, b3 = shares(minutes, late_bound, missing_bound)
    fl, b4 = files(res["recordings"], rep, period, seconds)
    if c["states_published"] != round(seconds / period):
        problems.append(f"states_published {c['states_published']}, expected {round(seconds / period)}")
    if prog and prog[-1]["counters"]["states_published"] != c["states_published"]:
        problems.append("the last progress event's counters are not the report's")
    problems += b1 + b2 + b3 + b4
    t = rep.get("timing", {})
    figs = {"seconds": seconds, "period": period, "memory": mem, "drift": dr, "shares": sh, "minutes": minutes, "files": fl,
            "counters": c, "tick_lateness_s": t.get("tick_lateness_s"), "round_trip_s": t.get("round_trip_s"),
            "scheduling": t.get("scheduling"), "report_after_run_s": round(res["t_report"] - t_run_end, 2),
            "loadavg": open("/proc/loadavg").read().split()[:3]}
    return figs, problems


def summary_lines(f):
    m, d, s, c = f["memory"], f["drift"], f["shares"], f["counters"]
    n = c["states_published"]
    out = [f"soak: {f['seconds'] / 60:g} min at {1 / f['period']:.0f} Hz (vibration, {SUSPENSION}); load average {' '.join(f['loadavg'])}"]
    for k in ("plant", "controller"):
        if k in m:
            x = m[k]
            out.append(f"  {k:10s} RSS {x['rss_at_settle_kb'] / 1024:.2f} MB at {SETTLE:.0f} s, max {x['rss_max_kb'] / 1024:.2f} MB "
                       f"(+{x['rss_growth_kb']} KiB, at {x['rss_max_at_s']:.0f} s; slope {x['rss_slope_kb_per_min']} KiB/min; "
                       f"+{x['rss_growth_beyond_allowance_kb']} KiB beyond the MCAP index's {x['mcap_index_allowance_kb_per_s']} KiB/s), "
                       f"CPU {x['cpu_share']:.1%} of a core")
    if d:
        out.append(f"  sim {d['sim_time_s']:.3f} s vs wall {d['wall_time_s']:.6f} s at the end: {d['wall_minus_sim_s'] * 1e6:+.0f} µs "
                   f"(least over the last 10 s {d['end_lag_s'] * 1e6:+.0f} µs; largest lag during the run {d['max_wall_minus_sim_s'] * 1e3:.1f} ms)")
    if "late_share_min" in s:
        out.append(f"  per minute ({s['minutes']}): late {s['late_share_min']:.3%}-{s['late_share_max']:.3%}, "
                   f"missing {s['missing_share_min']:.3%}-{s['missing_share_max']:.3%}")
    out.append(f"  whole run: late {c['commands_late']} ({c['commands_late'] / n:.3%}), missing {c['commands_missing']} "
               f"({c['commands_missing'] / n:.3%}), fail-safe {c['fallback_activations']}x / {c['fallback_periods']} periods, "
               f"overruns {c['overruns']}")
    tl = f.get("tick_lateness_s") or {}
    if tl:
        out.append(f"  tick lateness median/p99/p99.9 {tl['median'] * 1e6:.0f}/{tl['p99'] * 1e6:.0f}/{tl['p999'] * 1e6:.0f} µs, "
                   f"max {tl['max'] * 1e3:.1f} ms; scheduling {f.get('scheduling')}")
    fl = f["files"]
    if "csv" in fl:
        out.append(f"  CSV {fl['csv']['rows']} rows ({fl['csv']['bytes'] / 1e6:.0f} MB), MCAP {fl['mcap']['counts']} "
                   f"({(fl['mcap']['bytes'] or 0) / 1e6:.0f} MB, read in {fl['mcap']['read_s']} s); report {f['report_after_run_s']} s after the run")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=1800.0)
    ap.add_argument("--out", default=str(REPO / "out" / "soak"))
    ap.add_argument("--domain", type=int, default=42)
    ap.add_argument("--late-bound", type=float, default=LATE_BOUND, help="largest late share of any minute (default 5%%)")
    ap.add_argument("--missing-bound", type=float, default=MISSING_BOUND, help="largest missing share of any minute (default 5%%)")
    ap.add_argument("--plant", help="another seat_plant_node binary (default target/release's)")
    ap.add_argument("--recheck", action="store_true", help="no run: check --out's raw.json and recordings again")
    a = ap.parse_args(argv)
    t0 = time.monotonic()
    if a.recheck:
        res = json.loads((pathlib.Path(a.out) / "raw.json").read_text())
    else:
        res = run(a.seconds, a.out, a.domain, log=lambda s: print(s, flush=True), plant_bin=a.plant)
    figs, problems = check(res, a.late_bound, a.missing_bound)
    print("\n".join(summary_lines(figs)))
    for m in figs["minutes"]:
        print(f"  minute to {m['to_s']:6.0f} s: late {m['late_share']:.3%}, missing {m['missing_share']:.3%}, "
              f"fail-safe periods {m['fallback']}, overruns {m['overruns']}")
    figs["problems"] = problems
    figs["wall_s"] = round(time.monotonic() - t0, 1)
    out = pathlib.Path(a.out) / "soak.json"
    out.write_text(json.dumps(figs, indent=1, default=str))
    print(f"soak: {len(problems)} problem(s); figures in {out}")
    for p in problems:
        print(f"  FAIL {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
