"""Only the controller may command the damper (issue 12, identity without security): a rogue
Cyclone DDS writer answering every state with a plausible command (the right state_seq, 0 N)
while the real controller runs is rejected and counted by writer, the crash equals the
undisturbed run (1e-9), and the report names both writers. A second plant on the state topic
is rejected by the controller the same way."""
import threading

from seat_driver import launch
from seat_driver.base import stamp_seconds
from seat_driver.compare import assert_measures_close
from test_hostile_values import crash_with


class PlausibleRogue(threading.Thread):
    """Answers every state from seq `start` on with yield force 0 N (valid, in range, the right
    state_seq: what the plant's value checks cannot tell from the controller's)."""

    def __init__(self, driver, start=100):
        super().__init__(daemon=True)
        self.d, self.start_seq = driver, start
        self.states = driver.subscription("/seat/state", "SeatState", depth=100)
        self.cmds = driver.publisher("/seat/yield_force_command", "YieldForceCommand")
        self.stop = threading.Event()
        self.sent = 0

    def run(self):
        while not self.stop.is_set():
            if not self.states.wait(0.05):
                continue
            for s in self.states.take():
                if s.seq < self.start_seq:
                    continue
                t = stamp_seconds(s.header)
                self.cmds.write(self.d.message("YieldForceCommand", header=self.d.header(t), state_seq=s.seq,
                                               desired_force=0.0, yield_force=0.0))
                self.sent += 1


def test_a_plausible_rogue_commander_is_rejected_by_writer_and_changes_nothing(procs, driver, domain, reference_run):
    # The rogue starts answering at state 100: by then the plant obeys the controller, which
    # answered state 0 (a rogue faster than the controller from the very first state would be
    # obeyed instead: without DDS Security, pin the controller with `controller_writer`).
    rogue = PlausibleRogue(driver)
    plant, rep, _ = crash_with(rogue, procs, domain)
    c = rep["counters"]
    writers = rep["peers"]["command_writers"]
    print(f"\nrogue sent {rogue.sent} plausible commands; plant counters {c}; writers {writers}")
    assert rogue.sent > 1000, rogue.sent
    # Every rogue command that reached the plant was refused as foreign, then (its writer
    # ignored) dropped on arrival; none applied.
    ignored = rep["peers"]["ignored_messages"]
    assert c["commands_foreign"] >= 1 and c["commands_foreign"] + ignored > 1000, (c, ignored)
    assert c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    bound = [w for w in writers if w["bound"]]
    others = [w for w in writers if not w["bound"]]
    assert len(bound) == 1 and bound[0]["accepted"] >= 3000 and bound[0]["rejected"] == 0, writers
    # Named by node where the participant announces one (ros_discovery_info): the controller is,
    # the plain Cyclone rogue is not.
    assert bound[0].get("node") == "/mr_controller_node", writers
    assert len(others) == 1 and others[0]["accepted"] == 0 and others[0]["rejected"] == c["commands_foreign"], writers
    worst = assert_measures_close(rep, reference_run["report"], 1e-9, "with a plausible rogue commander")
    print(f"worst relative difference vs the undisturbed run: {worst:.3g}")
    err = plant.stderr_tail(100000)
    assert f"a second writer {others[0]['guid']} publishes seat/yield_force_command" in err, err[-3000:]
    assert f"obeying command writer {bound[0]['guid']}" in err


def test_a_second_plant_is_not_answered(procs, driver, domain, reference_run):
    """A rogue 'plant' publishing plausible states on seat/state during a run: the controller
    answers only the plant it bound to, counts the other's states, and the run is undisturbed."""
    ctl = procs(launch.controller, domain)
    pub = driver.publisher("/seat/state", "SeatState")
    stop = threading.Event()
    sent = [0]

    def second_plant():
        k = 0
        while not stop.wait(0.001):
            pub.write(driver.message("SeatState", header=driver.header(1.0 + k * 1e-3), seq=5000 + k, floor_position=0.0,
                                     floor_velocity=0.0, floor_acceleration=0.0, seat_position=0.0, seat_velocity=0.0,
                                     seat_acceleration=0.0))
            k += 1
            sent[0] = k

    answers = driver.subscription("/seat/yield_force_command", "YieldForceCommand", depth=10)
    plant = procs(launch.plant, domain, "exit_after_run:=true")
    # The second plant starts once the controller answers the real one (which it is bound to).
    assert answers.wait(30), "the controller never answered the plant"
    t = threading.Thread(target=second_plant, daemon=True)
    t.start()
    try:
        assert plant.wait(120) == 0, plant.stderr_tail()
        rep = plant.wait_event("report", 1)
    finally:
        stop.set()
        t.join(2)
    ctl.stop()
    exit_line = ctl.wait_event("exit", 2)
    cc = exit_line["counters"]
    print(f"\nsecond plant sent {sent[0]} states; controller counters {cc}; writers {exit_line['state_writers']}")
    # Rejected by writer, then dropped on arrival (its writer ignored: the controller is bound to
    # its plant by name).
    ignored = exit_line["ignored_messages"]
    assert sent[0] > 20 and cc["rejected_foreign_writer"] >= 1 and cc["rejected_foreign_writer"] + ignored > 20, (sent, cc, ignored)
    assert cc["runs_started"] == 1 and cc["rejected_backwards"] == 0, cc
    assert rep["counters"]["commands_missing"] == 0 and rep["counters"]["fallback_activations"] == 0
    assert_measures_close(rep, reference_run["report"], 1e-9, "with a second plant on seat/state")
    bound = [w for w in exit_line["state_writers"] if w["bound"]]
    assert len(bound) == 1 and bound[0].get("node") == "/seat_plant_node", exit_line["state_writers"]
