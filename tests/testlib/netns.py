"""The project's network rule: no DDS process outside a private network namespace holding only
loopback (tests/run-all.sh makes one, and every suite runs inside it). The root conftest.py
applies it to every pytest session under tests/; tests/suites/lib.bash applies the same test to
the suite scripts."""
import os
import subprocess

# A lab's ROS 2 machine (docs/LAB.md) runs the driver suites on its own network and says so
# with this variable; CI never sets it.
ALLOW_NETWORK = "SEAT_DRIVER_ALLOW_NETWORK"
HOW = "run it through tests/run-all.sh (it isolates itself)"


def non_loopback_links():
    """`ip -o link show` lines of every interface other than lo (none inside the namespace)."""
    links = subprocess.run(["ip", "-o", "link", "show"], capture_output=True, text=True, check=True)
    return [line for line in links.stdout.splitlines() if ": lo:" not in line]


def refusal():
    """None when DDS may start here, else why not (naming the interfaces that are not loopback)."""
    others = non_loopback_links()
    if not others or os.environ.get(ALLOW_NETWORK) == "1":
        return None
    return (f"refusing to run DDS: not in a loopback-only network namespace ({HOW}; a lab's ROS 2 "
            f"machine opts out with {ALLOW_NETWORK}=1, docs/LAB.md)\n" + "\n".join(others))
