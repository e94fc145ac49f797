"""Hostile input files through the real plant (issue 21, part 5): a params file with an alias
bomb, with nesting 100,000 deep, of 1 GB; a floor CSV of 1 GB, with NaN, with a repeated or a
decreasing time, with invalid UTF-8; and a floor CSV with a BOM and CRLF line ends, which is read.

Each refused file stops the plant at start-up (before its participant exists: no `start` event)
with one `seat_plant_node: error:` line naming the file, the line and the rule, within a few
seconds and without reading a 1 GB file (a sparse file: refused by its size). The unit tests of
ros_node_kit (params files), seat_config (textfile, TOML) and seat_physics (floor CSV) cover
every case in detail; these prove the node shows the same error.
"""
import os
import subprocess
import sys

import pytest

from testlib import PLANT, base_env, p, run_plant

GIB = 1 << 30
# Generous: a refusal takes milliseconds; a node that reads the file takes far longer.
REFUSE_WITHIN_S = 8


def sparse(path, size):
    with open(path, "wb") as f:
        f.truncate(size)
    return path


def refused(launch, *ros_args):
    """The plant's error line; asserts it exited non-zero before starting, within the bound."""
    plant = launch("plant", *ros_args, *p(exit_after_run=True))
    rc = plant.wait(REFUSE_WITHIN_S + 2)
    err = plant.stderr()
    assert rc not in (0, None) and rc > 0, f"exit code {rc} (a signal means a crash)\n{plant.stderr_tail()}"
    assert plant.elapsed() < REFUSE_WITHIN_S, plant.elapsed()
    assert not plant.events("start") and not plant.events("report"), "refused before starting"
    lines = [x for x in err.splitlines() if x.startswith("seat_plant_node: error:")]
    assert len(lines) == 1, plant.stderr_tail()
    print(f"\n{plant.elapsed() * 1e3:.0f} ms: {lines[0]}")
    return lines[0]


def params_file(tmp_path, name, text):
    f = tmp_path / name
    f.write_text(text)
    return f


ALIAS_BOMB = """/**:
  ros__parameters:
    a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]
    b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]
    c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]
    d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]
"""


def test_params_file_alias_bomb_is_refused_at_the_first_alias(launch, tmp_path):
    f = params_file(tmp_path, "bomb.yaml", ALIAS_BOMB)
    line = refused(launch, "--params-file", str(f))
    assert f"params file {f}: line 4: alias *a: YAML aliases are not allowed in parameter files" in line, line


def test_params_file_nested_100000_deep_is_refused_by_depth(launch, tmp_path):
    f = params_file(tmp_path, "deep.yaml", "/**:\n  ros__parameters:\n    x:\n      " + "- " * 100_000 + "1\n")
    line = refused(launch, "--params-file", str(f))
    assert f"params file {f}: line 4: maps and sequences nested deeper than allowed: at most 64 levels" in line, line


def test_params_file_of_1_gib_is_refused_by_its_size(launch, tmp_path):
    f = sparse(tmp_path / "huge.yaml", GIB)
    line = refused(launch, "--params-file", str(f))
    assert f"params file {f}: {GIB} bytes is larger than the limit of {1 << 20} bytes" in line, line


CSV_CASES = {
    "nan": ("time_s,acceleration_m_s2\n0,0\n0.01,NaN\n0.02,0\n", "line 3, column 6: `acceleration_m_s2` is NaN"),
    "inf-time": ("# drop 7\ntime_s,acceleration_m_s2\n0,0\ninf,1\n", "line 4, column 1: `time_s` is inf"),
    "repeated": ("time_s,acceleration_m_s2\r\n0,0\r\n# a comment\r\n0.01,1\r\n0.01,2\r\n", "line 5: time 0.01 s repeats or goes back"),
    "decreasing": ("time_s,deceleration_g\n0,0\n0.02,1\n0.01,2\n", "line 4: time 0.01 s repeats or goes back"),
    "utf8": (b"time_s,acceleration_m_s2\n0,0\n0.01,1\xff\n", "line 3, column 7 (byte offset 35): invalid UTF-8"),
}


@pytest.mark.parametrize("case", CSV_CASES)
def test_hostile_floor_csv_names_the_file_the_line_and_the_rule(launch, tmp_path, case):
    text, want = CSV_CASES[case]
    f = tmp_path / f"{case}.csv"
    f.write_bytes(text if isinstance(text, bytes) else text.encode())
    line = refused(launch, *p(scenario="floor_csv", floor_csv=f))
    assert f"floor CSV {f}: {want}" in line, line


def peak_rss_kib(cmd, env):
    """The peak RSS of `cmd` alone, KiB: run by a fresh Python whose only child it is, so that
    Python's RUSAGE_CHILDREN is the command's (this process's own counts every node the session
    ever started: a suite run had seen a 458 MiB one before this test)."""
    code = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, "
            "stderr=subprocess.DEVNULL); print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    o = subprocess.run([sys.executable, "-c", code, *map(str, cmd)], capture_output=True, text=True, env=env, timeout=30)
    return int(o.stdout)


def test_floor_csv_of_1_gib_is_refused_by_its_size(launch, domain, tmp_path):
    f = sparse(tmp_path / "huge.csv", GIB)
    line = refused(launch, *p(scenario="floor_csv", floor_csv=f))
    assert f"floor CSV {f}: {GIB} bytes is larger than the limit of {64 << 20} bytes" in line, line
    # The plant never held the file: its peak RSS is a node's (~10 MiB), not a GiB.
    peak = peak_rss_kib([PLANT, "--ros-args", *p(scenario="floor_csv", floor_csv=f, exit_after_run=True)], base_env(domain))
    print(f"peak RSS of the refusing plant: {peak} KiB")
    assert 1024 < peak < 64 << 10, peak


def test_floor_csv_with_bom_and_crlf_is_read(launch, tmp_path):
    """The same pulse as a plain file gives the very same run."""
    rows = ["time_s,deceleration_g"] + [f"{i * 1e-3:.3f},{v}" for i, v in enumerate([0, 10, 20, 10, 0])]
    plain, hostile = tmp_path / "plain.csv", tmp_path / "bom.csv"
    plain.write_text("\n".join(rows) + "\n")
    hostile.write_bytes(b"\xef\xbb\xbf" + ("# drop 7\r\n" + "\r\n".join(rows) + "\r\n").encode())
    reps = []
    for f in (plain, hostile):
        _, rep = run_plant(launch, *p(scenario="floor_csv", floor_csv=f, sink_rate=0.392, suspension="hydraulic",
                                     run_duration=0.05))
        reps.append(rep)
    assert reps[0]["forces_kN"] == reps[1]["forces_kN"], reps
    assert os.path.getsize(hostile) > os.path.getsize(plain)
