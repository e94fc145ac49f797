"""Live interop, Rust (ros2-client/RustDDS) <-> eProsima Fast DDS 2.9 (C++, types from
fastddsgen), both directions, every message type, bit-exact values. The peer is built by
tests/msgs/fastdds/build.sh (the suite script runs it) into target/fastdds_peer/."""
import pathlib
import subprocess

from testlib import REPO

HERE = pathlib.Path(__file__).parent
PEER = REPO / "target" / "fastdds_peer" / "fastdds_peer"


def test_rust_and_fastdds_exchange_every_type_bit_exact(rust_bin, dds_env):
    assert PEER.exists(), f"{PEER} missing: bash tests/msgs/fastdds/build.sh failed or was not run"
    rust = subprocess.Popen([rust_bin("seat_msgs_interop"), "--peer", "fastdds", "--timeout", "40"],
                            env=dds_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    peer = subprocess.Popen([PEER, HERE / "fixtures", "40", "3"],
                            env=dds_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    peer_out, _ = peer.communicate(timeout=90)
    rust_out, _ = rust.communicate(timeout=90)
    print(rust_out)
    print(peer_out)
    assert "interop rust<-fastdds: 9 types passed, 0 failed" in rust_out
    assert "interop fastdds<-rust: 9 types passed, 0 failed" in peer_out
    assert rust.returncode == 0 and peer.returncode == 0
    for t in ("SeatState", "InjuryAssessment", "Clock"):
        for case in ("typical", "awkward"):
            assert f"received {t}.{case} bit-exact" in rust_out
            assert f"received {t}.{case} bit-exact" in peer_out
