"""The seat-testbed studies from Python (Choi & Wereley 2005, an MR helicopter crew seat).

Each study takes the CLI's options as keyword arguments (the flag's name with underscores:
``--table-step`` is ``table_step``; ``--from`` is ``from_``, ``from`` being a Python keyword),
with the CLI's defaults and range checks, and returns exactly the dictionary the CLI prints
with ``--format json`` (``json.loads`` of its stdout): the module runs the CLI's own parser and
studies, with the GIL released. A bad value raises ``ValueError`` naming the keyword and the
allowed range; an unknown keyword ``TypeError``.

    >>> import seat_testbed
    >>> r = seat_testbed.shock(v0=6.71, suspension="semi-active", history=True)
    >>> r["suspensions"]["semi-active"]["hic15"]
    >>> h = r["history"]["semi-active"]        # numpy arrays: time, stroke, yield_force, ...
"""
import json
import re

import numpy as np

from . import _native

__all__ = ["shock", "sweep", "vibration", "compare", "monte_carlo", "sensing", "run"]

_FLAG = re.compile(r"--([a-z0-9][a-z0-9-]*)")


def _argv(study, kwargs):
    """The command line `seat-testbed STUDY ...` for `kwargs`, from the CLI's declared options."""
    declared = dict(_native.options(study))
    argv = [study]
    for key, value in kwargs.items():
        flag = key.rstrip("_").replace("_", "-")
        if flag not in declared:
            allowed = ", ".join(sorted(f.replace("-", "_") for f in declared))
            raise TypeError(f"{study}() got an unexpected keyword argument '{key}' (allowed: {allowed})")
        if not declared[flag]:  # a switch: True sets it, False leaves it off
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"{key}: must be True or False, got {value!r}")
            if value:
                argv.append(f"--{flag}")
            continue
        if isinstance(value, (list, tuple, np.ndarray)):
            value = ",".join(_text(v) for v in value)
        else:
            value = _text(value)
        # One argument, `--flag=value`: a value starting with `-` is not read as a flag.
        argv.append(f"--{flag}={value}")
    return argv


def _text(v):
    # float's repr is its shortest round-trip form: the CLI parses the very same f64 (numpy's
    # floats are floats, but repr as `np.float64(...)`).
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v)).lower()
    if isinstance(v, (float, np.floating)):
        return float.__repr__(float(v))
    if isinstance(v, np.integer):
        return str(int(v))
    return str(v)


def _named(err, kwargs):
    """The CLI's message with the keyword it is about in front (`v0: ... '--v0 <M_S>' ...`)."""
    # clap's rendering: "error: ..." then a hint about --help, which a caller cannot use.
    msg = str(err).strip().split("\n\n")[0].removeprefix("error: ")
    m = _FLAG.search(msg)
    if m:
        name = m.group(1).replace("-", "_")
        name = next((k for k in kwargs if k.rstrip("_") == name), name)
        return f"{name}: {msg}"
    return msg


def run(study, history=False, **kwargs):
    """Runs `seat-testbed STUDY --format json` with `kwargs` as its options; the parsed JSON."""
    argv = _argv(study, kwargs)
    try:
        out, histories = _native.run(argv, history)
    except ValueError as e:
        raise ValueError(_named(e, kwargs)) from None
    result = json.loads(out)
    if history:
        result["history"] = {s: _arrays(h) for s, h in histories.items()}
    return result


def _arrays(h):
    """Bytes of f64 into numpy arrays (nested dicts kept)."""
    return {k: _arrays(v) if isinstance(v, dict) else np.frombuffer(v, dtype=np.float64) for k, v in h.items()}


def shock(history=False, **kwargs):
    """One crash per suspension (Fig. 4), as `seat-testbed shock`. `history=True` adds
    result["history"][suspension]: numpy arrays `time` (s), `stroke` (m), `yield_force` (the
    damper's F_y, N), `yield_force_command` (F0, N), `floor_acceleration`, and per segment
    (seat, pelvis, upper_torso, viscera, head) `acceleration` (m/s², z down as in the paper) and
    `force` (M_i times the deceleration, N)."""
    return run("shock", history=history, **kwargs)


def sweep(**kwargs):
    """Peak forces and HIC15 over sink rates, threshold crossings (Fig. 5): `seat-testbed sweep`."""
    return run("sweep", **kwargs)


def vibration(**kwargs):
    """Transmissibility per segment over log-spaced frequencies (Fig. 3): `seat-testbed vibration`."""
    return run("vibration", **kwargs)


def compare(client=None, chunks=None, **kwargs):
    """Control laws x occupants x crash pulses: `seat-testbed compare`, on every local core; or,
    with `client` (a ``dask.distributed.Client``), as `chunks` tasks on its cluster (default
    4 per worker), each `compare --shard I/N`, joined as `seat-testbed merge` joins them: the
    same result as the local run, value for value (`wall_time_s` is the tasks' summed time)."""
    return _study("compare", client, chunks, kwargs)


def monte_carlo(client=None, chunks=None, **kwargs):
    """The three seats over spreads of occupant mass, pulse duration and sink rate, damper F_max
    and tau (`seat-testbed monte-carlo`: runs, seed, mass_cv, duration_cv, sink_rate_cv,
    max_yield_force_cv, tau_cv, suspension): per seat every run's lumbar load and seat
    deceleration and their distribution. With `client`, spread over a Dask cluster as
    :func:`compare` is; the result equals the local run's bit for bit (each run draws from its
    own generator, seeded from the seed and its index)."""
    return _study("monte-carlo", client, chunks, kwargs)


def _study(study, client, chunks, kwargs):
    """`study` locally, or as `chunks` shares on `client`'s cluster joined by the CLI's merge."""
    if client is None:
        return run(study, **kwargs)
    if "shard" in kwargs:
        raise TypeError(f"{study.replace('-', '_')}(client=...) shards the study itself: give `shard` or `client`, not both")
    n = chunks or 4 * max(1, len(client.scheduler_info()["workers"]))
    if not isinstance(n, int) or not 1 <= n <= 10_000:
        raise ValueError(f"chunks: {n!r} is out of range: allowed a whole number in [1, 10000]")
    base = _argv(study, kwargs)  # the options looked up once, not once per task
    argvs = [[*base, f"--shard={i}/{n}"] for i in range(n)]
    try:
        _native.check(argvs[0])  # a flag's value out of range: said here, not by every task
        texts = client.gather(client.map(_share_json, argvs, pure=False))
    except ValueError as e:
        raise ValueError(_named(e, kwargs)) from None
    return json.loads(_native.merge(texts))


def _share_json(argv):
    """One task of a cluster study: the CLI's JSON text for `argv` (a share)."""
    return _native.run(argv, False)[0]


def sensing(**kwargs):
    """The paper's law fed from simulated sensors: `seat-testbed sensing`."""
    return run("sensing", **kwargs)
