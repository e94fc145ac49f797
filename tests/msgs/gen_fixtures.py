#!/usr/bin/env python3
"""Writes the golden bytes: tests/msgs/fixtures/<Type>.<case>.bin, each the payload Eclipse
Cyclone DDS's Python IdlStruct encoder produces for a case of testlib.seat_types.cases(). The Rust test
msgs/tests/golden.rs compares its own encoding with these committed files; test_golden.py
regenerates them and compares with the committed ones (so a change of either side is noticed).

Usage: PYTHONPATH=tests .venv/bin/python tests/msgs/gen_fixtures.py [OUTDIR]
(the cases are testlib.seat_types; PYTHONPATH=tests is what tests/pytest.ini's pythonpath gives
the tests)
"""
import pathlib
import sys

USAGE = ".venv/bin/python tests/msgs/gen_fixtures.py [OUTDIR]"
try:
    from testlib import seat_types
except ModuleNotFoundError as e:  # run by hand without tests/ on the import path
    sys.exit(f"{e}: run it with tests/ on the import path: PYTHONPATH=tests {USAGE}")


def generate():
    """{file name: bytes}."""
    out = {}
    for type_name, cases in seat_types.cases().items():
        for case, msg in cases:
            out[f"{type_name}.{case}.bin"] = seat_types.encode(msg)
    return out


def main():
    outdir = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent / "fixtures")
    outdir.mkdir(parents=True, exist_ok=True)
    for name, data in generate().items():
        (outdir / name).write_bytes(data)
        print(f"{name}: {len(data)} bytes")


if __name__ == "__main__":
    main()
