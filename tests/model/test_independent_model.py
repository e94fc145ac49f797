"""The engine against an independent model of the same paper (issue 22, item 2): bench/scipy_model.py
writes Eqs. 1-13 (and the semi-active law with its lag as an ODE state) plainly with scipy's
solve_ivp (LSODA), sharing no code with the Rust engine, only the configuration `seat-testbed
config` prints. This suite runs it as a test: every figure `seat-testbed shock --v0 6.71` reports
for each suspension (five segment peaks, four segment forces, HIC15, max stroke) and the
transmissibility of every segment at three frequencies, each within the tolerance the README
states, with the worst difference printed.

Why those tolerances (the README's "Benchmarks" states them): the engine holds F0 over 0.1 ms
control periods and samples on its 0.1 ms grid, scipy integrates the lag continuously at rtol
1e-4. Measured worst differences (deterministic: same configuration, pinned scipy): crash 0.150%
(semi-active seat peak; the passive seats 0.06%), transmissibility 0.39% (semi-active seat at
4.84 Hz; the passive seats 0.05%). The README used to say 0.15% and 0.3%, measured on
bench/run.sh's four frequencies only; the bounds are the measured worst rounded up."""
import importlib.util
import json
import subprocess

import pytest

from testlib import REPO, TESTBED

CRASH_TOLERANCE = 0.0016
VIBRATION_TOLERANCE = 0.004
FREQUENCIES_HZ = (2.0, 5.0, 10.0)


@pytest.fixture(scope="module")
def scipy_model():
    spec = importlib.util.spec_from_file_location("scipy_model", REPO / "bench" / "scipy_model.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def cfg(tmp_path_factory):
    import tomllib
    path = tmp_path_factory.mktemp("model") / "cfg.toml"
    path.write_text(subprocess.run([str(TESTBED), "config"], check=True, capture_output=True, text=True).stdout)
    with open(path, "rb") as fh:
        return tomllib.load(fh)


def cli(*args):
    o = subprocess.run([str(TESTBED), *args, "--format", "json"], check=True, capture_output=True, text=True)
    return json.loads(o.stdout)["suspensions"]


OPTS = {"method": "LSODA", "rtol": 1e-4, "atol": 1e-6}


@pytest.mark.parametrize("suspension", ["hydraulic", "passive-mr", "semi-active"])
def test_the_crash_agrees_with_an_independent_scipy_model(scipy_model, cfg, suspension):
    rust = cli("shock", "--v0", "6.71", "--suspension", suspension)[suspension]
    ref = scipy_model.crash(cfg, suspension, 6.71, cfg["crash"]["duration"], OPTS)
    diffs = {f"peaks.{s}": scipy_model.rel(rust["peaks"][s]["decel_g"], ref["peaks"][s]["decel_g"]) for s in scipy_model.SEGMENTS}
    diffs.update({f"forces_kN.{k}": scipy_model.rel(rust["forces_kN"][k], ref["forces_kN"][k])
                  for k in ("pelvis", "upper_torso_compression", "upper_torso_tension", "viscera")})
    diffs["hic15"] = scipy_model.rel(rust["hic15"], ref["hic15"])
    diffs["max_stroke_m"] = scipy_model.rel(rust["max_stroke_m"], ref["max_stroke_m"])
    worst = max(diffs, key=diffs.get)
    print(f"\n{suspension}: {len(diffs)} figures, worst {100 * diffs[worst]:.3f}% ({worst}); "
          f"tension {rust['forces_kN']['upper_torso_tension']:.4f} / {ref['forces_kN']['upper_torso_tension']:.4f} kN")
    assert len(diffs) == 11
    assert diffs[worst] <= CRASH_TOLERANCE, {k: f"{100 * v:.3f}%" for k, v in diffs.items()}


@pytest.mark.parametrize("suspension", ["hydraulic", "passive-mr", "semi-active"])
def test_transmissibility_agrees_with_an_independent_scipy_model(scipy_model, cfg, suspension):
    rows = cli("vibration", "--from", "0.5", "--to", "20", "--points", "40", "--suspension", suspension)[suspension]["rows"]
    worst = (0.0, "")
    for f in FREQUENCIES_HZ:
        row = min(rows, key=lambda r: abs(r["frequency_hz"] - f))
        ref = scipy_model.vibration_point(cfg, suspension, row["frequency_hz"], OPTS)
        for s in scipy_model.SEGMENTS:
            d = scipy_model.rel(row["transmissibility"][s], ref["transmissibility"][s])
            worst = max(worst, (d, f"{s} at {row['frequency_hz']:.2f} Hz"))
    print(f"\n{suspension}: transmissibility worst {100 * worst[0]:.3f}% ({worst[1]})")
    assert worst[0] <= VIBRATION_TOLERANCE, worst


def test_the_comparison_tells_a_one_percent_model_change(scipy_model, cfg):
    """The control: the same comparison with the pelvis 1% heavier on the scipy side only fails
    the crash tolerance, so the agreement above is not loose enough to hide a wrong parameter."""
    import copy
    heavier = copy.deepcopy(cfg)
    heavier["pelvis"]["mass"] *= 1.01
    rust = cli("shock", "--v0", "6.71", "--suspension", "passive-mr")["passive-mr"]
    ref = scipy_model.crash(heavier, "passive-mr", 6.71, cfg["crash"]["duration"], OPTS)
    worst = max(scipy_model.rel(rust["peaks"][s]["decel_g"], ref["peaks"][s]["decel_g"]) for s in scipy_model.SEGMENTS)
    print(f"\npelvis +1% on the scipy side: worst peak difference {100 * worst:.3f}%")
    assert worst > 2 * CRASH_TOLERANCE, worst
