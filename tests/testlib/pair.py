"""What the node-pair tests share (tests/pair, tests/security, tests/colcon): the nodes'
environment and ROS args, the offline engine's numbers, comparisons, the counters' identities,
and one plant run."""
import json
import os
import subprocess

from .paths import TESTBED

SUSPENSIONS = ["hydraulic", "passive-mr", "semi-active"]


def base_env(domain, **extra):
    """The environment of a node on ROS domain `domain`: no inherited discovery range, localhost
    or static peers (the tests that need them set them), ROS_DISTRO and RUST_LOG defaults."""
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
    """`seat-testbed shock --format json` for one suspension: its entry of "suspensions"."""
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
