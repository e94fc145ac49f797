"""seat_driver: drive the seat-testbed nodes from Python through a real DDS stack.

One interface (`Driver`, see base.py), two backends:

* ``cyclonedds`` -- Eclipse Cyclone DDS's Python binding (PyPI ``cyclonedds``), speaking ROS 2's
  topic and type naming (``rt/seat/state``, ``seat_msgs::msg::dds_::SeatState_``, XCDR1). No ROS 2
  installation needed; this is the backend CI runs.
* ``rclpy`` -- a ROS 2 machine with ``rclpy`` and a colcon-built ``seat_msgs`` (see LAB.md).

``open_driver(domain_id)`` picks the backend from ``SEAT_DRIVER_BACKEND`` (``cyclonedds``,
``rclpy`` or ``auto``; default ``auto`` = rclpy when ``import rclpy`` and ``import seat_msgs.msg``
both work, else cyclonedds).
"""
import os

from .base import (Driver, Endpoint, QosSpec, TOPIC_QOS, TOPIC_TYPES, BackendUnavailable,
                   wait_until)

__all__ = ["open_driver", "available_backends", "Driver", "Endpoint", "QosSpec", "TOPIC_QOS",
           "TOPIC_TYPES", "BackendUnavailable", "wait_until", "ros_types_available"]


def _rclpy_importable():
    try:
        import rclpy  # noqa: F401
        import seat_msgs.msg  # noqa: F401
        return True
    except Exception:  # ImportError, or a broken ROS environment
        return False


def ros_types_available():
    """True when the Cyclone DDS binding (and so seat_driver.ros_types) imports."""
    try:
        import cyclonedds.idl  # noqa: F401
        return True
    except ImportError:
        return False


def available_backends():
    out = ["cyclonedds"]
    if _rclpy_importable():
        out.append("rclpy")
    return out


def backend_name():
    """The backend open_driver() will use."""
    want = os.environ.get("SEAT_DRIVER_BACKEND", "auto")
    if want == "auto":
        return "rclpy" if _rclpy_importable() else "cyclonedds"
    if want not in ("cyclonedds", "rclpy"):
        raise ValueError(f"SEAT_DRIVER_BACKEND={want!r}: allowed cyclonedds, rclpy, auto")
    return want


def open_driver(domain_id, backend=None):
    """A Driver on ROS domain `domain_id` with the chosen backend."""
    name = backend or backend_name()
    if name == "cyclonedds":
        from .cyclone_backend import CycloneDriver
        return CycloneDriver(domain_id)
    if name == "rclpy":
        if not _rclpy_importable():
            raise BackendUnavailable("rclpy backend: `import rclpy` or `import seat_msgs.msg` "
                                     "failed; source your ROS 2 and colcon workspace (LAB.md)")
        from .rclpy_backend import RclpyDriver
        return RclpyDriver(domain_id)
    raise ValueError(f"unknown backend {name!r}")
