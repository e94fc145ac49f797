"""The soak's 2-minute version (the 30-minute one is bench/soak.sh, figures in BENCHMARKS.md): the
pair in real time at 1 kHz, vibration on the semi-active seat, recorded, both nodes sampled every
second from outside. The sampler and the checks are bench/soak.py's (one copy, loaded from there):
RSS of each node flat within 1 MB after the first 10 s, sim time within one period of wall time at
the end, late and missing share of each minute under a bound, every file complete (report, CSV,
MCAP read to its end, metadata.yaml as rosbags reads it)."""
import importlib.util
import json
import time

import pytest

from testlib import REPO


def _soak():
    spec = importlib.util.spec_from_file_location("soak", REPO / "bench" / "soak.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


soak = _soak()

SECONDS = 120.0
# Late and missing share of any one minute: at most 5% each (bench/soak.py says why).
LATE_BOUND, MISSING_BOUND = soak.LATE_BOUND, soak.MISSING_BOUND


def test_two_minute_soak(domain, tmp_path):
    t0 = time.monotonic()
    res = soak.run(SECONDS, tmp_path / "soak", domain=domain, log=lambda s: print(s, flush=True))
    figs, problems = soak.check(res, LATE_BOUND, MISSING_BOUND)
    print("\n" + "\n".join(soak.summary_lines(figs)))
    for m in figs.get("minutes", []):
        print(f"  minute to {m['to_s']:.0f} s: late {m['late_share']:.3%}, missing {m['missing_share']:.3%}, "
              f"fail-safe periods {m['fallback']}, overruns {m['overruns']}")
    print(f"soak test wall time {time.monotonic() - t0:.1f} s; figures in {tmp_path / 'soak' / 'soak.json'}")
    (tmp_path / "soak" / "soak.json").write_text(json.dumps(dict(figs, problems=problems), indent=1, default=str))
    assert not problems, "\n".join(problems)
    assert len(figs["minutes"]) == 2, figs["minutes"]
    # One progress event per second of sim time (the last one after the last period).
    assert figs["drift"]["events"] == SECONDS, figs["drift"]


def test_the_soak_checks_catch_a_leak_a_drift_and_a_short_file(tmp_path):
    """The checks themselves, on made-up material: a node growing 24 bytes a period (what keeping
    one f64 per period for three series cost) or 7 KiB a second beyond what is allowed for, a loop whose ticks slip 20 µs each (a relative
    sleep instead of the fixed grid), a degrading late share, and a CSV one row short."""
    period, n = 0.001, 120
    flat = [(float(t), 20_000 + (t % 3), 0.1 * t) for t in range(n + 1)]
    leaky = [(float(t), 20_000 + 24 * t, 0.1 * t) for t in range(n + 1)]
    figs, bad = soak.memory({"plant": leaky, "controller": flat}, 0.0, float(n))
    assert len(bad) == 2 and all(b.startswith("plant:") for b in bad), bad  # over 1 MB, and its slope
    assert figs["plant"]["rss_growth_kb"] == 24 * (n - 10)
    # Growth too slow to pass 1 MB in 2 minutes (7 KiB/s) still fails, by its slope: ~12 MB
    # over the 30-minute soak.
    slow = [(float(t), 20_000 + 7 * t, 0.1 * t) for t in range(n + 1)]
    figs, bad = soak.memory({"controller": slow}, 0.0, float(n))
    assert figs["controller"]["rss_growth_kb"] < 1024 and len(bad) == 1 and "30-minute soak" in bad[0], (figs, bad)
    # The plant's MCAP chunk index (6.5 KiB/s, bench/soak.py says why) is allowed for, and only
    # that: the same 7 KiB/s on top of it fails the plant.
    index = [(float(t), 20_000 + 6 * t, 0.1 * t) for t in range(n + 1)]
    assert soak.memory({"plant": index}, 0.0, float(n))[1] == []
    both = [(float(t), 20_000 + 13 * t, 0.1 * t) for t in range(n + 1)]
    figs, bad = soak.memory({"plant": both}, 0.0, float(n))
    assert len(bad) == 1 and "30-minute soak" in bad[0], (figs, bad)
    # The index as measured: 2 KiB/s between its vector's doublings, jumps of 108 KiB at 52 s
    # and 420 KiB at 100 s (the CI of 93fc177): a least-squares slope failed it (536 KiB/min);
    # the steady rate passes, and the same series with 7 KiB/s more fails.
    steps = lambda t: 2 * t + (108 if t >= 52 else 0) + (420 if t >= 100 else 0)
    measured = [(float(t), 20_000 + steps(t), 0.1 * t) for t in range(n + 1)]
    assert soak.memory({"plant": measured}, 0.0, float(n))[1] == []
    leak = [(float(t), 20_000 + steps(t) + 7 * t, 0.1 * t) for t in range(n + 1)]
    figs, bad = soak.memory({"plant": leak}, 0.0, float(n))
    assert any("30-minute soak" in b for b in bad), (figs, bad)

    def progress(slip, late_per_s):
        out, late = [], 0
        for s in range(1, n + 1):
            late += late_per_s(s)
            c = {"states_published": 1000 * s, "commands_late": late, "commands_missing": 0, "fallback_periods": 0,
                 "overruns": 0, "commands_received": 1000 * s}
            out.append({"sim_time_s": float(s), "wall_time_s": s + 30e-6 + slip * 1000 * s, "counters": c})
        return out

    steady = progress(0.0, lambda s: 2)
    assert soak.drift(steady, period)[1] == []
    drifting = progress(20e-6, lambda s: 2)
    assert soak.drift(drifting, period)[1], "a loop 2.4 s behind wall time must fail"
    # A 50 ms stall on the last tick is a stall, not a drift; sim time 2 ms behind for the last
    # 10 s is a drift.
    stalled = steady[:-1] + [dict(steady[-1], wall_time_s=steady[-1]["wall_time_s"] + 0.05)]
    assert soak.drift(stalled, period)[1] == []
    behind = steady[:-10] + [dict(p, wall_time_s=p["wall_time_s"] + 0.002) for p in steady[-10:]]
    assert soak.drift(behind, period)[1]
    minutes = soak.per_minute(steady)
    assert [m["late_share"] for m in minutes] == [pytest.approx(0.002)] * 2
    assert soak.shares(minutes, LATE_BOUND, MISSING_BOUND)[1] == []
    worse = soak.per_minute(progress(0.0, lambda s: 2 if s <= 60 else 100))
    assert soak.shares(worse, LATE_BOUND, MISSING_BOUND)[1], "a minute at 10% late must fail"
    # A CSV one row short of the run (a lost last flush) fails the file check.
    rec = tmp_path / "rec"
    rec.mkdir()
    (rec / "semi-active.csv").write_text("time_s,x\n" + "".join(f"{k * period:.4f},0\n" for k in range(1000)))
    rep = {"counters": {"states_published": 1000, "commands_received": 1000}, "sim_time_s": 1.0}
    _, bad = soak.files(rec, rep, period, 1.0)
    assert any("rows (expected 1001)" in b for b in bad), bad
