"""Live interop, Rust (ros2-client/RustDDS) <-> Eclipse Cyclone DDS (Python), both directions,
every message type, bit-exact values. Both processes run in this (private) network namespace."""
import os
import pathlib
import subprocess
import sys

from testlib import TESTS

HERE = pathlib.Path(__file__).parent


def test_rust_and_cyclone_exchange_every_type_bit_exact(rust_bin, dds_env):
    rust = subprocess.Popen([rust_bin("seat_msgs_interop"), "--peer", "cyclone", "--timeout", "40"],
                            env=dds_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # The peer imports testlib.seat_types: tests/ on its import path, as pytest.ini gives ours.
    peer_env = {**dds_env, "PYTHONPATH": os.pathsep.join(filter(None, [str(TESTS), dds_env.get("PYTHONPATH")]))}
    peer = subprocess.Popen([sys.executable, HERE / "cyclone_peer.py", "--timeout", "40"],
                            env=peer_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    peer_out, _ = peer.communicate(timeout=90)
    rust_out, _ = rust.communicate(timeout=90)
    print(rust_out)
    print(peer_out)
    # Each side checks what it received against its own construction of the cases.
    assert "interop rust<-cyclone: 9 types passed, 0 failed" in rust_out
    assert "interop cyclone<-rust: 9 types passed, 0 failed" in peer_out
    assert rust.returncode == 0 and peer.returncode == 0
    for t in ("SeatState", "InjuryAssessment", "Clock"):
        for case in ("typical", "awkward"):
            assert f"received {t}.{case} bit-exact" in rust_out
            assert f"received {t}.{case} bit-exact" in peer_out
