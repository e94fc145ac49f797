"""A ROS 2 action client for the plant's `<node>/run` (seat_msgs/action/Run) over plain Cyclone
DDS, written from rosidl's action mapping as rclpy's ActionClient uses it: the SendGoal,
GetResult and action_msgs/CancelGoal services on rq/<node>/run/_action/<name>Request and
rr/...Reply (bare requests, the Enhanced mapping), feedback on rt/<node>/run/_action/feedback,
the goals' states on rt/<node>/run/_action/status (transient local)."""
import os
import time

from cyclonedds.core import Policy, Qos
from cyclonedds.util import duration

from . import ros_types as rt
from .cyclone_backend import XCDR1, _Pub, _Sub


def _qos(durability=Policy.Durability.Volatile, depth=10):
    return Qos(Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100)), durability,
               Policy.History.KeepLast(depth), XCDR1)


class RunActionClient:
    def __init__(self, dp, node="/seat_plant_node"):
        base = node.rstrip("/") + "/run/_action/"
        services = {"send_goal": (rt.RunSendGoalRequest, rt.RunSendGoalResponse),
                    "get_result": (rt.RunGetResultRequest, rt.RunGetResultResponse),
                    "cancel_goal": (rt.CancelGoalRequest, rt.CancelGoalResponse)}
        self.rq, self.rr = {}, {}
        for name, (req, resp) in services.items():
            self.rq[name] = _Pub(dp, "rq" + base + name + "Request", req, _qos())
            self.rr[name] = _Sub(dp, "rr" + base + name + "Reply", resp, _qos())
        self.feedback = _Sub(dp, "rt" + base + "feedback", rt.RunFeedbackMessage, _qos(depth=1000))
        self.status = _Sub(dp, "rt" + base + "status", rt.GoalStatusArray,
                           _qos(Policy.Durability.TransientLocal, 1))

    def wait_matched(self, timeout=10.0):
        """Every endpoint matched both ways, then a moment for the replies' writers to know us
        (a volatile reply to a reader its writer has not matched yet is lost)."""
        end = time.monotonic() + timeout
        ends = list(self.rq.values()) + list(self.rr.values()) + [self.feedback, self.status]
        while not all(e.matched() > 0 for e in ends):
            if time.monotonic() > end:
                raise TimeoutError("the run action's endpoints did not match")
            time.sleep(0.05)
        time.sleep(0.5)

    def _call(self, name, request, timeout):
        self.rr[name].take()
        self.rq[name].write(request)
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            got = self.rr[name].take()
            if got:
                return got[-1]
            self.rr[name].wait(min(0.1, end - time.monotonic()))
        return None

    def send_goal(self, goal, timeout=5.0):
        """(goal id, the SendGoal response or None)."""
        goal_id = rt.UUID(uuid=list(os.urandom(16)))
        return goal_id, self._call("send_goal", rt.RunSendGoalRequest(goal_id=goal_id, goal=goal), timeout)

    def get_result(self, goal_id, timeout=60.0):
        """The GetResult response (status, result), answered when the run has ended."""
        return self._call("get_result", rt.RunGetResultRequest(goal_id=goal_id), timeout)

    def cancel(self, goal_id, timeout=5.0):
        info = rt.GoalInfo(goal_id=goal_id, stamp=rt.Time(sec=0, nanosec=0))
        return self._call("cancel_goal", rt.CancelGoalRequest(goal_info=info), timeout)

    def feedback_of(self, goal_id):
        return [m.feedback for m in self.feedback.take() if list(m.goal_id.uuid) == list(goal_id.uuid)]

    def statuses_of(self, goal_id):
        """The states the status topic gave this goal, in order (each array as it came)."""
        return [s.status for a in self.status.take() for s in a.status_list
                if list(s.goal_info.goal_id.uuid) == list(goal_id.uuid)]
