"""REP-2011 hashes: the Rust crate's (seat_msgs::TYPE_HASHES, via seat_msgs_describe) equal those
computed from the .msg files by ROS 2's own parser and Python's json.dumps
(rihs01_from_rosidl.py), and the ROS types' equal the hashes Jazzy ships."""
import json
import pathlib
import subprocess

from testlib import REPO

HERE = pathlib.Path(__file__).parent
JAZZY = {  # /opt/ros/jazzy/share/<pkg>/msg/<Type>.json, type_hashes[0]
    "builtin_interfaces/msg/Time": "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197",
    "std_msgs/msg/Header": "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01",
    "rosgraph_msgs/msg/Clock": "RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564",
}


def rosidl_hashes():
    out = subprocess.run(["/usr/bin/python3", HERE / "rihs01_from_rosidl.py", REPO / "msgs" / "msg"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def test_rosidl_side_reproduces_jazzy_hashes():
    h = rosidl_hashes()
    for name, want in JAZZY.items():
        assert h[name] == want, name


def test_rust_hashes_equal_rosidl_hashes(rust_bin):
    desc = json.loads(subprocess.run([rust_bin("seat_msgs_describe")], check=True,
                                     capture_output=True, text=True).stdout)
    rust = {d["name"]: d["type_hash"] for d in desc}
    assert rust == rosidl_hashes()
    # DDS names as ROS 2 spells them.
    dds = {d["name"]: d["dds_type_name"] for d in desc}
    assert dds["seat_msgs/msg/SeatState"] == "seat_msgs::msg::dds_::SeatState_"
    assert dds["rosgraph_msgs/msg/Clock"] == "rosgraph_msgs::msg::dds_::Clock_"
