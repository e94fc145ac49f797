"""The Python module seat_testbed (crates/seat_testbed_py, pip-installed by tests/setup.sh):
every study returns exactly json.loads of the CLI's `--format json` stdout, options as keyword
arguments with the CLI's defaults and range errors, histories as numpy arrays, the GIL released
while a study runs. No DDS."""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import seat_testbed

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.path.join(TOP, "target", "release", "seat-testbed")


def cli(*args):
    out = subprocess.run([CLI, *args, "--format", "json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


# (study, keyword arguments, the same as CLI flags): the defaults, and options of every kind
# (floats, names, lists, switches, the reserved word `from`).
CASES = [
    ("shock", {}, []),
    ("shock", {"v0": 8.5, "ts": 0.025, "suspension": "passive-mr", "occupant": "hybrid3-95m"},
     ["--v0", "8.5", "--ts", "0.025", "--suspension", "passive-mr", "--occupant", "hybrid3-95m"]),
    ("sweep", {"from_": 6.1, "to": 7.3, "step": 0.3}, ["--from", "6.1", "--to", "7.3", "--step", "0.3"]),
    ("vibration", {"points": 5, "suspension": "semi-active"}, ["--points", "5", "--suspension", "semi-active"]),
    ("compare", {"laws": ["rclf", "constant"], "occupants": ["hybrid3-50m", "85kg"], "pulses": ["paper"]},
     ["--laws", "rclf,constant", "--occupants", "hybrid3-50m,85kg", "--pulses", "paper"]),
    ("sensing", {"default_only": True, "control_periods": [1e-3]}, ["--default-only", "--control-periods", "0.001"]),
]


@pytest.mark.parametrize("study,kwargs,flags", CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(CASES)])
def test_each_study_returns_the_clis_json(study, kwargs, flags):
    got, want = getattr(seat_testbed, study)(**kwargs), cli(study, *flags)
    # The one field that differs between any two runs: how long this one took.
    for r in (got, want):
        if isinstance(r, dict):
            r.pop("wall_time_s", None)
    assert got == want


def test_numpy_values_and_negative_numbers_pass_as_the_cli_reads_them():
    # np.float64 reprs as `np.float64(6.71)`; a sweep over np.linspace must still work.
    assert seat_testbed.shock(v0=np.float64(6.71), suspension="hydraulic") == seat_testbed.shock(v0=6.71, suspension="hydraulic")
    r = seat_testbed.vibration(from_=np.float64(1.0), to=np.float32(2.0), points=np.int64(2), suspension="hydraulic")
    assert r["frequencies_hz"] == [1.0, 2.0]
    # A negative value reaches the range check (not read as a flag), named.
    with pytest.raises(ValueError) as e:
        seat_testbed.shock(ts=-0.01)
    assert str(e.value).startswith("ts: ") and "-0.01" in str(e.value), str(e.value)


def test_only_the_studies_run_in_the_module():
    with pytest.raises(ValueError) as e:
        seat_testbed.run("config")
    assert "only the studies" in str(e.value), str(e.value)


def test_defaults_are_the_clis():
    # No keyword: the CLI's defaults (62 sink rates from 6.1 to 12.2 by 0.1).
    r = seat_testbed.sweep()
    rows = r["suspensions"]["semi-active"]["rows"]
    assert len(rows) == 62 and rows[0]["sink_rate"] == 6.1, rows[0]


def test_a_bad_value_is_a_value_error_naming_the_keyword_and_range():
    with pytest.raises(ValueError) as e:
        seat_testbed.shock(v0=500.0)
    msg = str(e.value)
    assert msg.startswith("v0: ") and "(0, 100] m/s" in msg and "500" in msg, msg
    with pytest.raises(ValueError) as e:
        seat_testbed.sweep(from_=13.0, to=12.0)
    assert str(e.value).startswith("from_: ") and "must be <=" in str(e.value), str(e.value)
    with pytest.raises(ValueError) as e:
        seat_testbed.vibration(points=1)
    assert str(e.value).startswith("points: "), str(e.value)
    with pytest.raises(ValueError) as e:
        seat_testbed.sensing(default_only="yes")
    assert str(e.value).startswith("default_only: "), str(e.value)


def test_an_unknown_keyword_is_a_type_error_listing_the_allowed():
    with pytest.raises(TypeError) as e:
        seat_testbed.shock(sink_speed=6.71)
    assert "sink_speed" in str(e.value) and "v0" in str(e.value), str(e.value)


def test_histories_are_numpy_arrays_of_the_run():
    r = seat_testbed.shock(history=True, suspension="all")
    assert set(r["history"]) == {"hydraulic", "passive-mr", "semi-active"}
    for s, h in r["history"].items():
        t = h["time"]
        assert isinstance(t, np.ndarray) and t.dtype == np.float64 and t.shape == (3001,), t.shape
        assert t[0] == 0.0 and abs(t[-1] - 0.3) < 1e-12 and np.allclose(np.diff(t), 1e-4, atol=1e-12)
        for k in ["stroke", "yield_force", "yield_force_command", "floor_acceleration"]:
            assert h[k].shape == t.shape, k
        # The peak segment forces of the JSON are the peaks of M_i times the deceleration.
        forces = r["suspensions"][s]["forces_kN"]
        for seg in ["pelvis", "viscera"]:
            assert h["force"][seg].shape == t.shape
            assert abs(h["force"][seg].max() / 1e3 - forces[seg]) <= 1e-9 * forces[seg], (s, seg)
        # Stroke is the JSON's max stroke at its peak.
        assert abs(h["stroke"].max() - r["suspensions"][s]["max_stroke_m"]) < 1e-12, s
    # The passive MR seat's damper yields at F0 = 1.5 kN (|F_y| <= F0).
    assert np.abs(r["history"]["passive-mr"]["yield_force"]).max() <= 1500.0 + 1e-9
    # Another occupant: the forces are its scaled masses times its decelerations (95th male:
    # every mass x 101.3 / 78.2), as the JSON's peaks are.
    big = seat_testbed.shock(history=True, suspension="hydraulic", occupant="hybrid3-95m")
    f, peak = big["history"]["hydraulic"]["force"]["pelvis"], big["suspensions"]["hydraulic"]["forces_kN"]["pelvis"]
    assert abs(f.max() / 1e3 - peak) <= 1e-9 * peak
    a = big["history"]["hydraulic"]["acceleration"]["pelvis"]
    assert abs(f.max() / (-a).max() - 29.0 * 101.3 / 78.2) < 1e-9, f.max() / (-a).max()


def test_the_gil_is_released_while_a_study_runs():
    ticks, stop = [], threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=count)
    th.start()
    time.sleep(0.05)
    t0 = time.perf_counter()
    seat_testbed.vibration(points=40)  # ~0.7 s of native work
    t1 = time.perf_counter()
    stop.set()
    th.join()
    inside = [t for t in ticks if t0 + 0.05 < t < t1 - 0.05]
    print(f"\nvibration took {t1 - t0:.2f} s; the other thread ticked {len(inside)} times meanwhile")
    # Held, the other thread could not tick at all (0, seen); released, it ticks about once a
    # ms on a quiet machine, less while the study's threads hold both cores: at least 10.
    assert t1 - t0 > 0.2 and len(inside) >= 10, (t1 - t0, len(inside))


def test_the_readmes_notebook_example_runs_as_written(tmp_path, monkeypatch):
    readme = open(os.path.join(TOP, "README.md"), encoding="utf-8").read()
    start = readme.index("A sink-rate sweep in a notebook:")
    block = readme[readme.index("```python\n", start) + len("```python\n"):]
    code = block[: block.index("```")]
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    exec(compile(code, "README.md", "exec"), {})
    png = tmp_path / "sweep.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
