#!/usr/bin/env bash
# Benchmark (not a test): wall time of the three studies in the Rust engine (median of N runs,
# both cores) and in the plain scipy model of bench/scipy_model.py (one core; its sweep and
# vibration are timed on a subset and extrapolated per run), with the ratio and the targets.
#   bash bench/run.sh [N] [SWEEP_SUBSET] [VIBRATION_SUBSET]      (defaults 11 6 4)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
n=${1:-11}; sweep_sub=${2:-6}; vib_sub=${3:-4}
py=.venv/bin/python
if [ ! -x "$py" ]; then
  python3 -m venv .venv && .venv/bin/pip install -q -r tests/requirements.d/bench.txt
fi

cargo build --release -q -p seat_testbed --bin seat-testbed --example bench
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
bin=target/release/seat-testbed
$bin config > "$tmp/cfg.toml"
$bin shock --v0 6.71 --format json > "$tmp/rust_shock.json"
$bin vibration --from 0.5 --to 20 --points 40 --format json > "$tmp/rust_vibration.json"

echo "bench: Rust studies, median of $n runs (vibration: of min($n, 3)) ..." >&2
target/release/examples/bench "$n" > "$tmp/rust.json"
echo "bench: scipy model (sweep: $sweep_sub of 62 sink rates, vibration: $vib_sub of 40 frequencies, x3 suspensions) ..." >&2
# Unset the OpenBLAS overrides for this command only (they slow a current numpy; see env notes).
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$py" bench/scipy_model.py --config "$tmp/cfg.toml" \
  --rust-shock "$tmp/rust_shock.json" --rust-vibration "$tmp/rust_vibration.json" \
  --sweep-subset "$sweep_sub" --vibration-subset "$vib_sub" > "$tmp/scipy.json"

"$py" - "$tmp/rust.json" "$tmp/scipy.json" <<'PY'
import json, sys
rust, sp = (json.load(open(p)) for p in sys.argv[1:3])
targets = {"shock": 5.0, "sweep": 100.0, "vibration": 2000.0}
print(f"Rust: {rust['threads']} threads, median of {rust['repetitions']} runs "
      f"(vibration {rust['vibration_repetitions']}); scipy {sp['method']} rtol={sp['rtol']} atol={sp['atol']}, 1 thread")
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
