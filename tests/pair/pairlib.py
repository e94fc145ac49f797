"""Helpers of the node-pair tests: node processes, JSON lines, comparisons (see conftest.py)."""
import json
import os
import pathlib
import signal
import subprocess
import threading
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BIN = REPO / "target" / "release"
PLANT = BIN / "seat_plant_node"
CONTROLLER = BIN / "mr_controller_node"
TESTBED = BIN / "seat-testbed"
BRIDGE = BIN / "seat_rig_bridge"
SUSPENSIONS = ["hydraulic", "passive-mr", "semi-active"]


def non_loopback_links():
    links = subprocess.run(["ip", "-o", "link", "show"], capture_output=True, text=True, check=True)
    return [line for line in links.stdout.splitlines() if ": lo:" not in line]


class Node:
    """One node process: stdout JSON lines collected by a thread, stderr into a file."""

    def __init__(self, exe, ros_args, env, log_dir, name, args=()):
        self.name = name
        self.args = [str(exe), *map(str, args)] + (["--ros-args", *ros_args] if ros_args else [])
        self.stderr_path = pathlib.Path(log_dir) / f"{name}.stderr"
        self._err = open(self.stderr_path, "wb")
        self.lines = []  # parsed JSON objects, in order
        self.raw = []  # every stdout line
        self._cv = threading.Condition()
        self.t0 = time.monotonic()
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=self._err, env=env)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self.ended_at = None

    def _read(self):
        for raw in self.proc.stdout:
            line = raw.decode("utf-8", "replace").rstrip("\n")
            with self._cv:
                self.raw.append(line)
                try:
                    self.lines.append(json.loads(line))
                except json.JSONDecodeError:
                    self.lines.append({"event": "<not json>", "line": line})
                self._cv.notify_all()
        with self._cv:
            self._cv.notify_all()

    def events(self, event):
        with self._cv:
            return [d for d in self.lines if d.get("event") == event]

    def wait_event(self, event, timeout):
        """The first JSON line with this event, waiting up to timeout s (fails the test if none)."""
        deadline = time.monotonic() + timeout
        with self._cv:
            while True:
                hits = [d for d in self.lines if d.get("event") == event]
                if hits:
                    return hits[0]
                left = deadline - time.monotonic()
                if left <= 0 or (self.proc.poll() is not None and not self._reader.is_alive()):
                    break
                self._cv.wait(min(left, 0.1))
        pytest.fail(f"{self.name}: no {event!r} line within {timeout} s (exit code {self.proc.poll()})\n"
                    f"stdout: {self.raw[-5:]}\nstderr tail:\n{self.stderr_tail()}")

    def wait_stderr(self, text, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.stderr():
                return
            if self.proc.poll() is not None:
                break
            time.sleep(0.005)
        pytest.fail(f"{self.name}: stderr never said {text!r} within {timeout} s\n{self.stderr_tail()}")

    def stderr(self):
        self._err.flush()
        return self.stderr_path.read_text(errors="replace")

    def stderr_tail(self, n=15):
        # Leave out RustDDS's routine "Message size" warnings.
        lines = [x for x in self.stderr().splitlines() if "Message size" not in x]
        return "\n".join(lines[-n:])

    def wait(self, timeout):
        """Waits for the process to end by itself; returns its exit code (fails on timeout)."""
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            pytest.fail(f"{self.name}: still running after {timeout} s\n{self.stderr_tail()}")
        self._reader.join(5)
        self.ended_at = self.ended_at or time.monotonic()
        return rc

    def elapsed(self):
        return (self.ended_at or time.monotonic()) - self.t0

    def signal(self, sig):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)

    def stop(self, timeout=10, expect=0):
        """SIGTERM, wait, and assert the exit code (0 by default)."""
        self.signal(signal.SIGTERM)
        rc = self.wait(timeout)
        assert rc == expect, f"{self.name}: exit code {rc} after SIGTERM, expected {expect}\n{self.stderr_tail()}"
        return rc

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(5)


def base_env(domain, **extra):
    env = {k: v for k, v in os.environ.items()
           if k not in ("ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOCALHOST_ONLY", "ROS_STATIC_PEERS")}
    env["ROS_DOMAIN_ID"] = str(domain)
    env.setdefault("ROS_DISTRO", "jazzy")
    env.setdefault("RUST_LOG", "info")
    env.update({k: str(v) for k, v in extra.items()})
    return env


def p(**params):
    """ROS args `-p name:=value` for each keyword (booleans as true/false)."""
    out = []
    for k, v in params.items():
        if isinstance(v, bool):
            v = "true" if v else "false"
        out += ["-p", f"{k}:={v}"]
    return out


def offline_shock(v0, suspension, *extra):
    """`seat-testbed shock --format json` for one suspension: its entry, and the whole JSON."""
    o = subprocess.run([str(TESTBED), "shock", "--v0", str(v0), "--suspension", suspension, "--format", "json", *extra],
                       capture_output=True, text=True, check=True)
    j = json.loads(o.stdout)
    return j["suspensions"][suspension]


def leaves(d, prefix=""):
    """Flattens nested dicts/lists to {path: value}."""
    out = {}
    if isinstance(d, dict):
        for k, v in d.items():
            out.update(leaves(v, f"{prefix}.{k}" if prefix else k))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            out.update(leaves(v, f"{prefix}[{i}]"))
    else:
        out[prefix] = d
    return out


def rel_close(a, b, rel):
    if a is None or b is None:
        return a is b
    if isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or isinstance(b, str):
        return a == b
    return abs(a - b) <= rel * max(abs(a), abs(b)) or a == b


def compare_measures(report, offline, rel):
    """Every measure of the offline shock entry (peaks, forces_kN, hic15 and its window,
    max_stroke_m, end_stop, peak damper force, injury rows) against the plant's report.
    Returns the list of mismatches and the number of values compared."""
    want = leaves(offline)
    got = leaves(report)
    bad = []
    for k, v in want.items():
        if k not in got:
            bad.append(f"{k}: missing from the plant report")
        elif not rel_close(got[k], v, rel):
            bad.append(f"{k}: plant {got[k]!r} vs offline {v!r}")
    return bad, len(want)


def check_counter_identities(c, fallback, controlled=True):
    """What the counters must satisfy whatever the timing: every received command is classed
    exactly once (current, late, duplicate or rejected), and every period integrated (one per
    state published) either had the answer to its own state or is counted missing. A passive
    seat expects no command, so none is missing."""
    if not controlled:
        assert c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
        return
    current = c["commands_received"] - c["commands_rejected"] - c["commands_duplicate"] - c["commands_late"]
    periods_answered = c["states_published"] - c["commands_missing"]
    assert current >= 0 and periods_answered >= 0, c
    if fallback:
        # On fallback (lockstep) a late answer taken without waiting also ends a period as answered.
        assert current <= periods_answered, c
    else:
        assert current == periods_answered, c
    assert c["fallback_periods"] <= c["states_published"], c
    assert (c["fallback_activations"] == 0) == (c["fallback_periods"] == 0), c


def run_plant(launch, *ros_args, controller=None, timeout=30, env=None, expect_rc=0):
    """Starts the plant with exit_after_run, waits for it to exit 0, returns (plant, report).
    `controller`: ROS args of a controller to start first (None: no controller); it is stopped
    with SIGTERM (exit 0 asserted) after the run, and its exit line is in `plant.controller`.
    `expect_rc`: the plant's exit code (1: a run that failed, e.g. its controller never answered)."""
    ctrl = None
    if controller is not None:
        ctrl = launch("controller", *controller, env=env)
        ctrl.wait_event("start", 15)
    plant = launch("plant", *ros_args, *p(exit_after_run=True), env=env)
    plant.wait_event("start", 15)
    rc = plant.wait(timeout)
    assert rc == expect_rc, f"plant exit code {rc}, expected {expect_rc}\n{plant.stderr_tail()}"
    reports = plant.events("report")
    assert len(reports) == 1, f"plant printed {len(reports)} report lines: {plant.raw[-3:]}"
    plant.controller = None
    if ctrl is not None:
        ctrl.stop()
        plant.controller = ctrl.wait_event("exit", 1)
    return plant, reports[0]
