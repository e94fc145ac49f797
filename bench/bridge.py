"""What the live view costs the loop: the pair's real-time round trip at 1 kHz (the plant's own
report: state published -> its command received), late and missing answers, and CPU, without
and with seat_foxglove_bridge attached (max_rate 200 Hz, default) and a Foxglove WebSocket client
subscribed to every channel (tests/foxglove/ws_live.mjs, needs `npm ci` there), alternating, N
runs of each. Run through `bash bench/loop.sh --bridge [SECONDS] [RUNS]` (a private network
namespace); figures, not assertions.
"""
import json
import os
import pathlib
import select
import signal
import subprocess
import sys
import tempfile
import threading
import time

import loop

CLIENT_DIR = loop.REPO / "tests" / "foxglove"
PORT = 8765
# A command to start the bridge under (e.g. `chrt --idle 0`), from SEAT_BENCH_BRIDGE_PREFIX.
PREFIX = os.environ.get("SEAT_BENCH_BRIDGE_PREFIX", "").split()
# SEAT_BENCH_NO_CLIENT=1: the bridge alone, no WebSocket client (what serving costs, apart).
NO_CLIENT = os.environ.get("SEAT_BENCH_NO_CLIENT") == "1"
STOP_BRIDGE = NO_CLIENT and os.environ.get("SEAT_BENCH_STOP_BRIDGE") == "1"


def line_of(proc, timeout):
    """The next stdout line of `proc` (JSON), or an error after `timeout` s."""
    ready, _, _ = select.select([proc.stdout], [], [], timeout)
    if not ready:
        raise RuntimeError(f"{proc.args[0]}: no line within {timeout} s")
    return json.loads(proc.stdout.readline())


def with_bridge(seconds, domain, out_dir):
    """pair_realtime with the bridge and a subscribed client; also the bridge's CPU and what the
    client received."""
    bridge = subprocess.Popen([*PREFIX, loop.BIN / "seat_foxglove_bridge", "--ros-args", "-p", f"port:={PORT}"],
                              env=loop.env(domain), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line_of(bridge, 15)
    if NO_CLIENT:
        # SEAT_BENCH_STOP_BRIDGE=1: SIGSTOP the bridge once the plant has matched it (2 s in):
        # its readers stay matched, the writers still send to it, it takes no CPU.
        stopper = threading.Timer(2.0, bridge.send_signal, (signal.SIGSTOP,)) if STOP_BRIDGE else None
        if stopper:
            stopper.start()
        t0, b0 = time.monotonic(), loop.cpu_s(bridge.pid)
        rep, cpu = loop.pair_realtime(seconds, domain)[:2]
        t1, b1 = time.monotonic(), loop.cpu_s(bridge.pid)
        bridge.send_signal(signal.SIGCONT)
        bridge.send_signal(signal.SIGTERM)
        bridge.wait(15)
        cpu["bridge"] = round(100 * (b1 - b0) / (t1 - t0), 1)
        return rep, cpu, 0
    out = out_dir / f"client-{time.monotonic_ns()}.json"
    client = subprocess.Popen(["node", "ws_live.mjs", f"ws://127.0.0.1:{PORT}", str(out)], cwd=CLIENT_DIR,
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    line_of(client, 15)
    t0, b0, k0 = time.monotonic(), loop.cpu_s(bridge.pid), loop.cpu_s(client.pid)
    rep, cpu = loop.pair_realtime(seconds, domain)[:2]
    t1, b1, k1 = time.monotonic(), loop.cpu_s(bridge.pid), loop.cpu_s(client.pid)
    client.send_signal(signal.SIGTERM)
    client.wait(15)
    bridge.send_signal(signal.SIGTERM)
    bridge.wait(15)
    cpu["bridge"] = round(100 * (b1 - b0) / (t1 - t0), 1)
    cpu["client"] = round(100 * (k1 - k0) / (t1 - t0), 1)
    states = len(json.loads(out.read_text())["messages"].get("/seat/state", []))
    return rep, cpu, states


def figures(rep, cpu, seconds):
    rt, c = rep["timing"]["round_trip_s"], rep["counters"]
    return {"round_trip_us": {q: round(rt[q] * 1e6, 1) for q in ("median", "p99", "max")},
            "late_percent": round(100 * c["commands_late"] / max(1, c["states_published"]), 3),
            "missing_percent": round(100 * c["commands_missing"] / max(1, c["states_published"]), 3),
            "cpu_percent": cpu, "seconds": seconds}


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    out_dir = pathlib.Path(tempfile.mkdtemp(prefix="bridge-bench-"))
    runs = {"without": [], "with": []}
    for k in range(n):
        rep, cpu, _ = loop.pair_realtime(seconds, domain=45)
        runs["without"].append(figures(rep, cpu, seconds))
        rep, cpu, states = with_bridge(seconds, 46, out_dir)
        runs["with"].append(dict(figures(rep, cpu, seconds), client_states=states))
        print(f"run {k + 1}/{n}: without {runs['without'][-1]['round_trip_us']}, with {runs['with'][-1]['round_trip_us']}",
              flush=True)
    (out_dir / "bridge.json").write_text(json.dumps(runs, indent=2))
    span = lambda label, f: "-".join(str(v) for v in sorted({f(r) for r in runs[label]}))
    rows = [("round trip at 1 kHz, median (us)", lambda r: round(r["round_trip_us"]["median"])),
            ("round trip at 1 kHz, p99 (us)", lambda r: round(r["round_trip_us"]["p99"])),
            ("round trip at 1 kHz, max (us)", lambda r: round(r["round_trip_us"]["max"])),
            ("commands late (%)", lambda r: r["late_percent"]),
            ("commands missing (%)", lambda r: r["missing_percent"]),
            ("CPU of one core: plant (%)", lambda r: r["cpu_percent"]["plant"]),
            ("CPU of one core: controller (%)", lambda r: r["cpu_percent"]["controller"]),
            ("CPU of one core: bridge (%)", lambda r: r["cpu_percent"].get("bridge", "-")),
            ("CPU of one core: the ws client (node) (%)", lambda r: r["cpu_percent"].get("client", "-")),
            ("seat/state messages the client received", lambda r: r.get("client_states", "-"))]
    print(f"\n{f'figure ({n} runs of {seconds:g} s each, alternating)':46} {'without bridge':>16} {'with bridge':>16}")
    for name, f in rows:
        print(f"{name:46} {span('without', f):>16} {span('with', f):>16}")
    print(f"\n(JSON: {out_dir / 'bridge.json'})")


if __name__ == "__main__":
    main()
