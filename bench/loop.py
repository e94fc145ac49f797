"""The control-loop benchmark: the node pair's round trip at 1 kHz real time (from the
plant's own report: state published -> its command received), lockstep control steps per
second, and, side by side in the same run, Cyclone DDS's ddsperf ping/pong at 1 kHz (it prints
half the round trip; doubled here) and a raw UDP ping/pong on loopback (Python endpoints, so an
upper bound on what the kernel costs). CPU (% of one core) and resident memory of each node over
the real-time run. Prints a table and writes JSON. Run through bench/loop.sh (a private network
namespace); figures, not assertions: nothing here fails on a slow machine.

`--secure[=ENCRYPT|SIGN|NONE]` measures what DDS Security costs instead (the keystore's
rtps_protection_kind; ENCRYPT by default): the real-time round trip, CPU and lockstep
rate of the pair unsecured and secured (a keystore from launch-scripts/make-keystore.sh, ENCRYPT
for the control loop, Enforce), alternating, twice each."""
import json
import os
import pathlib
import re
import shutil
import socket
import statistics
import subprocess
import sys
import threading
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
# SEAT_BENCH_BIN: another build's binaries (a before/after pair, interleaved by the caller).
BIN = pathlib.Path(os.environ.get("SEAT_BENCH_BIN", REPO / "target" / "release"))
HZ = os.sysconf("SC_CLK_TCK")


def env(domain, keystore=None):
    e = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_DISTRO="jazzy", RUST_LOG="warn")
    for k in ("ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOCALHOST_ONLY", "ROS_STATIC_PEERS", "ROS_SECURITY_ENABLE"):
        e.pop(k, None)
    if keystore:
        e.update(ROS_SECURITY_ENABLE="true", ROS_SECURITY_STRATEGY="Enforce", ROS_SECURITY_KEYSTORE=str(keystore))
    return e


def enclave(node, keystore):
    return ["--enclave", f"/seat_testbed/{node}"] if keystore else []


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / HZ


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1)) / 1024


def report_of(out):
    for line in out.splitlines():
        if line.startswith("{") and '"event":"report"' in line.replace(" ", ""):
            return json.loads(line)
    raise RuntimeError("no report line:\n" + out[-2000:])


def pair_realtime(seconds, domain=41, keystore=None, period=0.001):
    ctrl = subprocess.Popen([BIN / "mr_controller_node", "--ros-args", *enclave("mr_controller_node", keystore)],
                            env=env(domain, keystore), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.5)
    plant = subprocess.Popen([BIN / "seat_plant_node", "--ros-args", "-p", "mode:=realtime", "-p", f"run_duration:={seconds}",
                              "-p", f"realtime_period:={period}", "-p", "exit_after_run:=true", *enclave("seat_plant_node", keystore)],
                             env=env(domain, keystore), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    samples = {"plant": [], "controller": []}
    out = []
    reader = threading.Thread(target=lambda: out.append(plant.stdout.read()), daemon=True)
    reader.start()
    t0, c0 = time.monotonic(), {"plant": cpu_s(plant.pid), "controller": cpu_s(ctrl.pid)}
    while plant.poll() is None:
        for name, p in (("plant", plant), ("controller", ctrl)):
            try:
                samples[name].append(rss_mb(p.pid))
            except OSError:
                pass
        time.sleep(0.5)
        try:
            c1 = {"plant": cpu_s(plant.pid), "controller": cpu_s(ctrl.pid)}
            t1 = time.monotonic()
        except OSError:
            break
    reader.join(10)
    cpu = {k: round(100 * (c1[k] - c0[k]) / (t1 - t0), 1) for k in c0}
    ctrl.terminate()
    ctrl.wait(10)
    rep = report_of(out[0] if out else "")
    return rep, cpu, {k: (round(v[0], 1), round(v[-1], 1)) for k, v in samples.items() if v}


def lockstep_rate(sim_seconds=1.0, domain=42, keystore=None):
    ctrl = subprocess.Popen([BIN / "mr_controller_node", "--ros-args", *enclave("mr_controller_node", keystore)],
                            env=env(domain, keystore), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.5)
    out = subprocess.run([BIN / "seat_plant_node", "--ros-args", "-p", f"run_duration:={sim_seconds}", "-p", "exit_after_run:=true",
                          *enclave("seat_plant_node", keystore)],
                         env=env(domain, keystore), capture_output=True, text=True, timeout=600).stdout
    ctrl.terminate()
    ctrl.wait(10)
    rep = report_of(out)
    return rep["counters"]["states_published"] / rep["wall_time_s"], rep


def ddsperf(seconds, domain=43):
    exe = shutil.which("ddsperf")
    if not exe:
        return None
    e = env(domain)
    pong = subprocess.Popen([exe, "-D", str(seconds + 2), "pong"], env=e, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.5)
    out = subprocess.run([exe, "-D", str(seconds), "ping", "1000Hz", "size", "84"], env=e, capture_output=True, text=True).stdout
    pong.wait(10)
    rows = re.findall(r"mean ([\d.]+)us min ([\d.]+)us 50% ([\d.]+)us 90% ([\d.]+)us 99% ([\d.]+)us max ([\d.]+)us cnt (\d+)", out)
    if not rows:
        return None
    rows = rows[1:] or rows  # the first second includes discovery
    med = statistics.median(float(r[2]) for r in rows) * 2
    p99 = statistics.median(float(r[4]) for r in rows) * 2
    mx = max(float(r[5]) for r in rows) * 2
    return {"median_us": round(med, 1), "p99_us": round(p99, 1), "max_us": round(mx, 1), "seconds": len(rows)}


def raw_udp(seconds):
    srv = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    srv.bind(("127.0.0.1", 0))
    stop = threading.Event()

    def echo():
        srv.settimeout(0.2)
        while not stop.is_set():
            try:
                data, addr = srv.recvfrom(256)
                srv.sendto(data, addr)
            except socket.timeout:
                pass

    threading.Thread(target=echo, daemon=True).start()
    cli = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    payload = bytes(84)
    rts = []
    next_t = time.monotonic()
    end = next_t + seconds
    while time.monotonic() < end:
        t = time.perf_counter_ns()
        cli.sendto(payload, srv.getsockname())
        cli.recvfrom(256)
        rts.append((time.perf_counter_ns() - t) / 1e3)
        next_t += 1e-3
        d = next_t - time.monotonic()
        if d > 0:
            time.sleep(d)
    stop.set()
    rts.sort()
    q = lambda p: rts[int((len(rts) - 1) * p)]
    return {"median_us": round(q(0.5), 1), "p99_us": round(q(0.99), 1), "max_us": round(rts[-1], 1), "count": len(rts)}


def security_overhead(seconds, out_dir, domain=44, protection="ENCRYPT"):
    ks = out_dir / "keystore"
    subprocess.run(["bash", REPO / "launch-scripts" / "make-keystore.sh", ks, "--domain", str(domain), "--force",
                    "--rtps-protection", protection], check=True, capture_output=True)
    print(f"keystore: rtps_protection_kind {protection} (the control loop's topics: ENCRYPT)")
    runs = {"unsecured": [], "secured": []}
    for _ in range(2):
        for label, k in (("unsecured", None), ("secured", ks)):
            rep, cpu, _ = pair_realtime(seconds, domain, k)
            rate, _ = lockstep_rate(domain=domain, keystore=k)
            rt = rep["timing"]["round_trip_s"]
            c = rep["counters"]
            runs[label].append({"round_trip_us": {q: round(rt[q] * 1e6, 1) for q in ("median", "p99", "max")},
                                "late_percent": round(100 * c["commands_late"] / max(1, c["states_published"]), 3),
                                "missing_percent": round(100 * c["commands_missing"] / max(1, c["states_published"]), 3),
                                "cpu_percent": cpu, "lockstep_steps_per_s": round(rate)})
    (out_dir / "security.json").write_text(json.dumps(runs, indent=2))
    span = lambda label, f: "-".join(str(v) for v in sorted({f(r) for r in runs[label]}))
    rows = [("round trip at 1 kHz, median (us)", lambda r: round(r["round_trip_us"]["median"])),
            ("round trip at 1 kHz, p99 (us)", lambda r: round(r["round_trip_us"]["p99"])),
            ("round trip at 1 kHz, max (us)", lambda r: round(r["round_trip_us"]["max"])),
            (f"{seconds} s at 1 kHz: commands late (%)", lambda r: r["late_percent"]),
            (f"{seconds} s at 1 kHz: commands missing (%)", lambda r: r["missing_percent"]),
            ("CPU of one core: plant (%)", lambda r: r["cpu_percent"]["plant"]),
            ("CPU of one core: controller (%)", lambda r: r["cpu_percent"]["controller"]),
            ("lockstep control steps per second", lambda r: r["lockstep_steps_per_s"])]
    print(f"{'figure (two runs each, alternating)':46} {'unsecured':>16} {'secured':>16}")
    for name, f in rows:
        print(f"{name:46} {span('unsecured', f):>16} {span('secured', f):>16}")
    print(f"\n(JSON: {out_dir / 'security.json'})")


def rigs(n, seconds, domain=45):
    """N pairs at 1 kHz at once, each in its own ROS namespace (/rig0 ...), one domain: each pair's
    late and missing share, round trip and CPU."""
    procs = []
    for k in range(n):
        ns = ["-r", f"__ns:=/rig{k}"]
        procs.append(subprocess.Popen([BIN / "mr_controller_node", "--ros-args", *ns], env=env(domain),
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    time.sleep(1.0)
    plants = [subprocess.Popen([BIN / "seat_plant_node", "--ros-args", "-r", f"__ns:=/rig{k}", "-p", "mode:=realtime",
                                "-p", f"run_duration:={seconds}", "-p", "realtime_period:=0.001", "-p", "exit_after_run:=true"],
                               env=env(domain), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True) for k in range(n)]
    outs = [[] for _ in plants]
    readers = [threading.Thread(target=lambda p=p, o=o: o.append(p.stdout.read()), daemon=True) for p, o in zip(plants, outs)]
    for r in readers:
        r.start()
    pids = [(p.pid, c.pid) for p, c in zip(plants, procs)]
    t0, c0 = time.monotonic(), [(cpu_s(a), cpu_s(b)) for a, b in pids]
    time.sleep(seconds * 0.8)
    t1, c1 = time.monotonic(), [(cpu_s(a), cpu_s(b)) for a, b in pids]
    for r in readers:
        r.join(seconds + 60)
    for c in procs:
        c.terminate()
        c.wait(10)
    rows = []
    for k, (o, (a0, b0), (a1, b1)) in enumerate(zip(outs, c0, c1)):
        rep = report_of(o[0] if o else "")
        c, rt = rep["counters"], rep["timing"]["round_trip_s"]
        n_st = max(1, c["states_published"])
        rows.append({"rig": f"/rig{k}", "late_percent": round(100 * c["commands_late"] / n_st, 3),
                     "missing_percent": round(100 * c["commands_missing"] / n_st, 3),
                     "round_trip_us": {q: round(rt[q] * 1e6, 1) for q in ("median", "p99")},
                     "cpu_percent": {"plant": round(100 * (a1 - a0) / (t1 - t0), 1),
                                     "controller": round(100 * (b1 - b0) / (t1 - t0), 1)}})
    return rows


def main():
    args = sys.argv[1:]
    if args and args[0] == "--rigs":
        # bash bench/loop.sh --rigs N [SECONDS]
        n, seconds = int(args[1]), int(args[2]) if len(args) > 2 else 10
        rows = rigs(n, seconds)
        print(f"{n} pairs at 1 kHz, {seconds} s, one domain:")
        print(f"{'rig':8} {'late %':>8} {'missing %':>10} {'RT median / p99 (us)':>22} {'CPU plant / ctl (%)':>20}")
        for r in rows:
            print(f"{r['rig']:8} {r['late_percent']:>8} {r['missing_percent']:>10} "
                  f"{r['round_trip_us']['median']:>10} / {r['round_trip_us']['p99']:<9} "
                  f"{r['cpu_percent']['plant']:>8} / {r['cpu_percent']['controller']:<8}")
        return None
    if args and args[0] == "--period":
        # bash bench/loop.sh --period P [SECONDS]: one real-time run at that period (0.0001: 10 kHz).
        period, seconds = float(args[1]), int(args[2]) if len(args) > 2 else 5
        rep, cpu, _ = pair_realtime(seconds, period=period)
        c, t = rep["counters"], rep["timing"]
        n_st = max(1, c["states_published"])
        print(f"{seconds} s at {1 / period:.0f} Hz: states {c['states_published']}, late {100 * c['commands_late'] / n_st:.2f}%, "
              f"missing {100 * c['commands_missing'] / n_st:.2f}%, fallback periods {c['fallback_periods']}, "
              f"round trip median / p99 {t['round_trip_s']['median'] * 1e6:.0f} / {t['round_trip_s']['p99'] * 1e6:.0f} us, "
              f"tick lateness p99 {t['tick_lateness_s']['p99'] * 1e6:.0f} us, CPU plant / controller {cpu['plant']} / {cpu['controller']}%")
        return None
    secure = [a for a in args if a.startswith("--secure")]
    args = [a for a in args if not a.startswith("--secure")]
    seconds = int(args[0]) if args else 20
    if secure:
        out_dir = REPO / "out" / "bench-loop"
        out_dir.mkdir(parents=True, exist_ok=True)
        # --secure=SIGN: the RTPS messages only signed (sros2's default), not encrypted.
        protection = secure[0].partition("=")[2] or "ENCRYPT"
        return security_overhead(seconds, out_dir, protection=protection)
    out_dir = REPO / "out" / "bench-loop"
    out_dir.mkdir(parents=True, exist_ok=True)
    rep, cpu, rss = pair_realtime(seconds)
    t = rep["timing"]
    rate, _ = lockstep_rate()
    dds = ddsperf(seconds)
    udp = raw_udp(min(seconds, 10))
    c = rep["counters"]
    result = {
        "pair_realtime_1khz": {"round_trip_s": t["round_trip_s"], "applied_delay_s": t["applied_delay_s"],
                               "tick_lateness_s": t["tick_lateness_s"], "counters": c, "cpu_percent": cpu, "rss_mb_start_end": rss},
        "lockstep_steps_per_s": round(rate),
        "ddsperf_1khz_round_trip": dds,
        "raw_udp_python_1khz_round_trip": udp,
    }
    (out_dir / "loop.json").write_text(json.dumps(result, indent=2))
    rt = t["round_trip_s"]
    late = 100 * c["commands_late"] / max(1, c["states_published"])
    print(f"{'figure':46} {'the pair':>22} {'Cyclone ddsperf':>18} {'raw UDP (Python)':>18}")
    print(f"{'round trip at 1 kHz, median / p99 (us)':46} {rt['median'] * 1e6:>10.0f} / {rt['p99'] * 1e6:<9.0f}"
          f" {(dds or {}).get('median_us', float('nan')):>8} / {(dds or {}).get('p99_us', float('nan')):<7}"
          f" {udp['median_us']:>8} / {udp['p99_us']:<7}")
    print(f"{'round trip max (us)':46} {rt['max'] * 1e6:>22.0f} {(dds or {}).get('max_us', float('nan')):>18} {udp['max_us']:>18}")
    print(f"{'lockstep control steps per second':46} {rate:>22.0f}")
    print(f"{f'{seconds} s at 1 kHz: commands late / missing (%)':46} {late:>10.2f} / {100 * c['commands_missing'] / max(1, c['states_published']):<9.2f}")
    print(f"{'CPU of one core: plant / controller (%)':46} {cpu['plant']:>10} / {cpu['controller']:<9}")
    print(f"{'resident memory start -> end: plant (MB)':46} {rss['plant'][0]:>10} -> {rss['plant'][1]:<8}")
    print(f"\n(JSON: {out_dir / 'loop.json'})")


if __name__ == "__main__":
    main()
