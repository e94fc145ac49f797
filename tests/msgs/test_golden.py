"""The committed golden bytes are what Cyclone DDS's encoder produces today (the Rust test
msgs/tests/golden.rs compares the Rust encoding with the same files), and they decode back to the
cases bit for bit."""
import math
import pathlib
import struct

import gen_fixtures  # beside this file (pytest puts a test module's own directory on the import path)
from testlib import seat_types

FIXTURES = pathlib.Path(__file__).parent / "fixtures"


def bits_equal(a, b):
    """Deep equality where floats compare by bit pattern (NaN == same NaN, -0.0 != 0.0)."""
    if isinstance(a, float):
        return isinstance(b, float) and struct.pack("<d", a) == struct.pack("<d", b)
    if hasattr(a, "__dataclass_fields__"):
        return type(a) is type(b) and all(bits_equal(getattr(a, f), getattr(b, f))
                                           for f in a.__dataclass_fields__)
    return a == b


def test_regenerated_fixtures_equal_committed():
    fresh = gen_fixtures.generate()
    committed = {p.name for p in FIXTURES.glob("*.bin")}
    assert committed == set(fresh), "fixture set changed: run PYTHONPATH=tests .venv/bin/python tests/msgs/gen_fixtures.py"
    for name, data in fresh.items():
        assert (FIXTURES / name).read_bytes() == data, name


def test_every_type_has_typical_and_awkward_cases():
    cs = seat_types.cases()
    assert set(cs) == set(seat_types.TYPES)
    for name, cases in cs.items():
        assert [c for c, _ in cases] == ["typical", "awkward"], name


def test_fixtures_decode_to_the_cases_bit_for_bit():
    for type_name, cases in seat_types.cases().items():
        cls = seat_types.TYPES[type_name]
        for case, msg in cases:
            back = cls.deserialize((FIXTURES / f"{type_name}.{case}.bin").read_bytes())
            assert bits_equal(back, msg), f"{type_name}.{case}"


def test_bits_equal_is_strict():
    # The comparison used above must distinguish what == would not.
    assert not bits_equal(0.0, -0.0)
    assert bits_equal(math.nan, math.nan)
    assert not bits_equal(seat_types.NAN, seat_types.NAN_PAYLOAD)


def test_encapsulation_is_xcdr1_little_endian():
    data = (FIXTURES / "SeatState.typical.bin").read_bytes()
    assert data[:4] == b"\x00\x01\x00\x00"
