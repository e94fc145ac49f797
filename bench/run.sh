#!/usr/bin/env bash
# Benchmark (not a test): wall time of the offline engine's studies, each printed with its ratio
# to the figure recorded in BENCHMARKS.md (the table under "The offline engine's studies", the
# one source of truth) and its target, so a regression shows; then the three paper studies
# against the plain scipy model of bench/scipy_model.py (one core; its sweep and vibration are
# timed on a subset and extrapolated per run).
#   bash bench/run.sh [N] [SWEEP_SUBSET] [VIBRATION_SUBSET]      (defaults 11 6 4)
#   bash bench/run.sh --engine [N]                               (the engine's studies only)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
engine_only=0
if [ "${1:-}" = "--engine" ]; then engine_only=1; shift; fi
n=${1:-11}; sweep_sub=${2:-6}; vib_sub=${3:-4}
py=.venv/bin/python
if [ ! -x "$py" ]; then
  python3 -m venv .venv && .venv/bin/pip install -q -r tests/requirements.d/bench.txt
fi

cargo build --release -q -p seat_testbed --bin seat-testbed --example bench
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
bin=target/release/seat-testbed

echo "bench: engine studies in process, median of $n runs (vibration, compare: of min($n, 3)) ..." >&2
target/release/examples/bench "$n" > "$tmp/rust.json"
echo "bench: figures, compare and compare --bound as whole CLI runs, median of min($n, 3) ..." >&2
"$py" - "$tmp" "$bin" "$n" <<'PY'
import json, statistics, subprocess, sys, time
tmp, binary, n = sys.argv[1], sys.argv[2], min(int(sys.argv[3]), 3)
cmds = {
    "figures": [binary, "figures", "--out", f"{tmp}/figures", "--format", "json"],
    "compare": [binary, "compare", "--format", "json"],
    "compare_bound": [binary, "compare", "--bound", "--format", "json"],
}
out = {}
for key, cmd in cmds.items():
    times = []
    for k in range(n + 1):  # the first is a warm-up (page cache)
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        if k:
            times.append((time.perf_counter() - t) * 1e3)
    out[f"{key}_ms"] = statistics.median(times)
json.dump(out, open(f"{tmp}/cli.json", "w"))
PY

"$py" - "$tmp/rust.json" "$tmp/cli.json" BENCHMARKS.md <<'PY'
import json, sys
rust, cli = (json.load(open(p)) for p in sys.argv[1:3])
measured = {**{k: v for k, v in rust.items() if k.endswith("_ms")}, **cli}
# The recorded figures: the table after the marker in BENCHMARKS.md, columns
# | study | key | runs | before (ms) | after (ms) | target (ms) | met |
lines = open(sys.argv[3]).read().splitlines()
start = next(i for i, l in enumerate(lines) if "<!-- engine figures" in l)
rows = []
for l in lines[start + 1:]:
    if not l.startswith("|"):
        if rows:
            break
        continue
    cells = [c.strip() for c in l.strip("|").split("|")]
    if cells[1].startswith("`") and cells[1].endswith("`"):
        rows.append(cells)
print(f"Engine: {rust['threads']} threads; in process, median of {rust['repetitions']} runs "
      f"(vibration, compare grid, bounds: {rust['few_repetitions']}); figures, compare, compare --bound: "
      "whole CLI runs, median of up to 3")
import os
load, cores = os.getloadavg()[0], os.cpu_count()
print(f"ratio = now / recorded (BENCHMARKS.md, 'after'); > 1.25 flags a regression, or a loaded machine: "
      f"load average {load:.1f} on {cores} cores now (the recorded figures: about 1.7 on 2)")
hdr = f"{'study':<26} {'now ms':>10} {'recorded ms':>12} {'ratio':>7} {'target ms':>10}  met"
print(hdr); print("-" * len(hdr))
for cells in rows:
    name, key, after, target = cells[0], cells[1].strip("`"), float(cells[4].replace(",", "")), float(cells[5].lstrip("< ").replace(",", ""))
    now = measured[f"{key}_ms"]
    ratio = now / after
    flag = "  <- regression?" if ratio > 1.25 else ""
    print(f"{name:<26} {now:>10.1f} {after:>12.1f} {ratio:>6.2f}x {target:>10g}  {'yes' if now < target else 'no'}{flag}")
PY
[ "$engine_only" = 1 ] && exit 0

$bin config > "$tmp/cfg.toml"
$bin shock --v0 6.71 --format json > "$tmp/rust_shock.json"
$bin vibration --from 0.5 --to 20 --points 40 --format json > "$tmp/rust_vibration.json"
echo "bench: scipy model (sweep: $sweep_sub of 62 sink rates, vibration: $vib_sub of 40 frequencies, x3 suspensions) ..." >&2
# Unset the OpenBLAS overrides for this command only (they slow a current numpy; see env notes).
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$py" bench/scipy_model.py --config "$tmp/cfg.toml" \
  --rust-shock "$tmp/rust_shock.json" --rust-vibration "$tmp/rust_vibration.json" \
  --sweep-subset "$sweep_sub" --vibration-subset "$vib_sub" > "$tmp/scipy.json"

"$py" - "$tmp/rust.json" "$tmp/scipy.json" <<'PY'
import json, sys
rust, sp = (json.load(open(p)) for p in sys.argv[1:3])
targets = {"shock": 5.0, "sweep": 100.0, "vibration": 2000.0}
print()
print(f"Rust: {rust['threads']} threads, median of {rust['repetitions']} runs "
      f"(vibration {rust['few_repetitions']}); scipy {sp['method']} rtol={sp['rtol']} atol={sp['atol']}, 1 thread")
print(f"scipy sweep timed on {sp['sweep_timed_runs']} of {sp['sweep_runs']} runs, vibration on "
      f"{sp['vibration_timed_runs']} of {sp['vibration_runs']} runs, extrapolated (vibration by simulated time)")
print()
hdr = f"{'study':<10} {'runs':>5} {'Rust ms':>10} {'scipy ms':>12} {'ratio':>8}  {'target':<22} met"
print(hdr); print("-" * len(hdr))
for s in ["shock", "sweep", "vibration"]:
    r, p = rust[f"{s}_ms"], sp[f"{s}_ms"]
    ratio = p / r
    ok = r < targets[s] and ratio >= 100
    tgt = f"< {targets[s]:g} ms, >= 100x"
    print(f"{s:<10} {rust[s + '_runs']:>5} {r:>10.2f} {p:>12.1f} {ratio:>7.0f}x  {tgt:<22} "
          f"{'yes' if ok else 'no'} (time {'yes' if r < targets[s] else 'no'}, ratio {'yes' if ratio >= 100 else 'no'})")
print()
print("Agreement scipy vs Rust, 6.71 m/s crash (peaks, forces, HIC15, max stroke):")
for s, a in sp["agreement_6_71"].items():
    print(f"  {s:<12} max relative difference {100 * a['max_rel_diff']:.3f}% ({a['worst']})")
print("Agreement, vibration transmissibility on the timed frequencies:")
for s, a in sp["agreement_vibration"].items():
    print(f"  {s:<12} max relative difference {100 * a['max_rel_diff']:.3f}% ({a['worst']})")
PY
