"""Studies spread over jobs: `seat-testbed compare --shard I/N` + `seat-testbed merge` (a Slurm
job array) and `seat_testbed.compare(..., client=...)` on a Dask distributed cluster (a
LocalCluster of two worker processes) give the unsharded study's result, value for value; only
`wall_time_s` (how long the work took) differs. No DDS."""
import json
import os
import subprocess

import pytest

import seat_testbed

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.path.join(TOP, "target", "release", "seat-testbed")
# 3 laws x 2 occupants x 2 pulses x 2 rates = 24 cases, the told-mass study, and (bound) 4 bounds.
GRID = ["--laws", "rclf,constant,hydraulic", "--occupants", "hybrid3-50m,hybrid3-5f",
        "--pulses", "paper,14cfr27.562", "--fractions", "0.8,1"]
KW = {"laws": ["rclf", "constant", "hydraulic"], "occupants": ["hybrid3-50m", "hybrid3-5f"],
      "pulses": ["paper", "14cfr27.562"], "fractions": [0.8, 1.0]}


def cli(*args, check=True):
    return subprocess.run([CLI, *args], capture_output=True, text=True, check=check)


def timeless(r):
    r = dict(r)
    r.pop("wall_time_s")
    return r


@pytest.mark.parametrize("n,extra", [(1, []), (3, []), (7, []), (30, []), (3, ["--bound", "--segments", "8"])])
def test_shards_merge_into_the_unsharded_study(tmp_path, n, extra):
    whole = json.loads(cli("compare", *GRID, *extra, "--format", "json").stdout)
    files = []
    for i in reversed(range(n)):  # any order
        f = tmp_path / f"share{i}.json"
        f.write_text(cli("compare", *GRID, *extra, "--shard", f"{i}/{n}", "--format", "json").stdout)
        files.append(str(f))
    merged = json.loads(cli("merge", *files).stdout)
    assert timeless(merged) == timeless(whole)
    assert len(merged["cases"]) == 24 and len(merged["told"]) == len(whole["told"]) > 0
    if extra:
        assert len(merged["bounds"]) == 4
    # A share is only its part (30 shares of 24 cases: some hold none).
    one = json.loads(open(files[-1]).read())
    assert one["shard"] == {"index": 0, "count": n, "cases": 24, "bounds": 4}
    assert len(one["cases"]) == 24 // n or n > 24


def test_merge_refuses_missing_doubled_and_foreign_shares(tmp_path):
    share = lambda i, n, *g: cli("compare", *(g or GRID), "--shard", f"{i}/{n}", "--format", "json").stdout
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(share(0, 2))
    r = cli("merge", str(a), check=False)
    assert r.returncode == 2 and "1 of 2 shares given" in r.stderr, r.stderr
    r = cli("merge", str(a), str(a), check=False)
    assert r.returncode == 2 and "share 0 of 2 given twice" in r.stderr, r.stderr
    b.write_text(share(1, 2, "--laws", "rclf"))
    r = cli("merge", str(a), str(b), check=False)
    assert r.returncode == 2 and "`grid` differs" in r.stderr and "b.json" in r.stderr, r.stderr
    a.write_text(share(0, 2, *GRID, "--bound", "--segments", "8"))
    b.write_text(share(1, 2, *GRID, "--bound", "--segments", "9"))
    r = cli("merge", str(a), str(b), check=False)
    assert r.returncode == 2 and "`bound_settings` differs" in r.stderr, r.stderr
    b.write_text(cli("compare", *GRID, "--format", "json").stdout)
    r = cli("merge", str(b), check=False)
    assert r.returncode == 2 and "has no `shard`" in r.stderr, r.stderr
    r = cli("compare", "--shard", "2/2", check=False)
    assert r.returncode == 2 and "0 <= I < N" in r.stderr, r.stderr


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    # Two worker processes, one thread each, on this machine only (no dashboard, no network
    # but loopback: the namespace has nothing else).
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


def test_compare_on_a_dask_cluster_equals_the_local_run(client):
    local = seat_testbed.compare(**KW)
    for chunks in [None, 5]:
        spread = seat_testbed.compare(client=client, chunks=chunks, **KW)
        assert timeless(spread) == timeless(local), chunks
    # The cluster kept its two worker processes throughout (no task killed one).
    assert len(client.scheduler_info()["workers"]) == 2


def test_a_bad_value_on_the_cluster_names_the_keyword(client):
    with pytest.raises(ValueError) as e:
        seat_testbed.compare(client=client, **{**KW, "fractions": [3.0]})
    assert str(e.value).startswith("fractions: "), str(e.value)


MC = {"runs": 60, "seed": 11, "mass_cv": 0.2, "tau_cv": 0.3}


@pytest.mark.parametrize("n", [1, 4, 61])
def test_monte_carlo_shards_merge_into_the_unsharded_study(tmp_path, n):
    flags = ["--runs", "60", "--seed", "11", "--mass-cv", "0.2", "--tau-cv", "0.3"]
    whole = json.loads(cli("monte-carlo", *flags, "--format", "json").stdout)
    files = []
    for i in range(n):
        f = tmp_path / f"mc{i}.json"
        f.write_text(cli("monte-carlo", *flags, "--shard", f"{i}/{n}", "--format", "json").stdout)
        files.append(str(f))
    merged = json.loads(cli("merge", *files).stdout)
    assert timeless(merged) == timeless(whole)
    assert [d["run"] for d in merged["draws"]] == list(range(60))
    s = merged["summary"]["semi-active"]["lumbar_load_kN"]
    assert s["p5"] <= s["p50"] <= s["p95"] <= s["max"] and s["sd"] > 0, s
    # Foreign shares are refused: another seed's, another seat list's.
    if n > 1:
        for bad, why in [(["--seed", "12"], "seed"), (["--suspension", "hydraulic"], "seats (--suspension) differ")]:
            other = tmp_path / "other.json"
            flags2 = [f for f in flags if f not in ("--seed", "11")] if bad[0] == "--seed" else flags
            other.write_text(cli("monte-carlo", *flags2, *bad, "--shard", f"0/{n}", "--format", "json").stdout)
            r = cli("merge", str(other), *files[1:], check=False)
            assert r.returncode == 2 and why in r.stderr, r.stderr


def test_monte_carlo_refuses_spreads_that_leave_the_models_ranges(tmp_path):
    # A 0.2 s pulse in a 0.3 s run: at cv 0.3 the longest pulse drawn (0.49 s) outlasts the run.
    cfg = tmp_path / "long.toml"
    cfg.write_text("[crash]\nduration = 0.2\n")
    r = cli("monte-carlo", "--config", str(cfg), "--duration-cv", "0.3", "--runs", "5", check=False)
    assert r.returncode == 2 and "--duration-cv 0.3" in r.stderr and "crash.run_duration" in r.stderr, r.stderr
    assert cli("monte-carlo", "--config", str(cfg), "--duration-cv", "0.1", "--runs", "2", check=False).returncode == 0


def test_monte_carlo_on_a_dask_cluster_equals_the_local_run(client):
    local = seat_testbed.monte_carlo(**MC)
    spread = seat_testbed.monte_carlo(client=client, chunks=7, **MC)
    assert timeless(spread) == timeless(local)
    with pytest.raises(ValueError) as e:
        seat_testbed.monte_carlo(client=client, **{**MC, "tau_cv": 0.5})
    assert str(e.value).startswith("tau_cv: ") and "[0, 0.3]" in str(e.value), str(e.value)
