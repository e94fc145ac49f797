"""Hostile values at 10 kHz: a rogue writer floods seat/yield_force_command with NaN, ±inf,
negative, over-F_max and far-future commands during a lockstep crash. Every one is rejected and
counted, none is applied: the crash equals the undisturbed run (1e-9), and the real controller's
answers still close every period."""
import math
import threading
import time

from seat_driver import launch
from seat_driver.compare import assert_measures_close

def at_10khz(stop, send):
    """Calls send(k) for k = 0, 1, ... every 0.1 ms (as well as Python's sleep can) until stop is set."""
    k, next_t = 0, time.monotonic()
    while not stop.is_set():
        send(k)
        k += 1
        next_t += 1e-4
        delay = next_t - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    return k


BAD = [(math.nan, 0.0), (math.inf, 0.0), (-math.inf, 0.0), (-1.0, 0.0), (1500.5, 0.0), (1e300, 0.0),
       (100.0, math.nan)]


class Rogue(threading.Thread):
    def __init__(self, driver):
        super().__init__(daemon=True)
        self.cmds = driver.publisher("/seat/yield_force_command", "YieldForceCommand")
        self.d = driver
        self.stop = threading.Event()
        self.sent = 0

    def run(self):
        def send(k):
            y, des = BAD[k % len(BAD)]
            # Cycle through the current-looking state numbers and one far in the future.
            seq = (k // len(BAD)) % 1500 if k % 11 else 10**12
            self.cmds.write(self.d.message("YieldForceCommand", header=self.d.header(0.0), state_seq=seq,
                                           desired_force=des, yield_force=y))
            self.sent = k + 1
        at_10khz(self.stop, send)


def test_hostile_commands_at_10khz_are_rejected_and_change_nothing(procs, driver, domain, reference_run):
    ctl = procs(launch.controller, domain)
    rogue = Rogue(driver)
    rogue.start()
    try:
        plant = procs(launch.plant, domain, "exit_after_run:=true")
        assert plant.wait(120) == 0, plant.stderr_tail()
        rep = plant.wait_event("report", 1)
    finally:
        rogue.stop.set()
        rogue.join(2)
        ctl.stop()
    c = rep["counters"]
    print(f"\nrogue sent {rogue.sent} hostile commands; plant counters {c}")
    assert c["commands_rejected"] > 100, c
    assert c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    worst = assert_measures_close(rep, reference_run["report"], 1e-9, "with a rogue flooding bad commands")
    print(f"worst relative difference vs the undisturbed run: {worst:.3g}")
    assert "rejected (not applied" in plant.stderr_tail(100000)


class RogueStates(threading.Thread):
    """Floods seat/state with states non-finite in a field the law reads (each in turn) at 10 kHz.
    (NaN accelerations are valid input: the law does not read them; a rogue sending otherwise valid
    states is a matter of identity, not of values.)"""

    FIELDS = ["floor_position", "floor_velocity", "seat_position", "seat_velocity"]

    def __init__(self, driver):
        super().__init__(daemon=True)
        self.states = driver.publisher("/seat/state", "SeatState")
        self.d = driver
        self.stop = threading.Event()
        self.sent = 0

    def run(self):
        def send(k):
            fields = {f: 0.0 for f in self.FIELDS + ["floor_acceleration", "seat_acceleration"]}
            fields[self.FIELDS[k % len(self.FIELDS)]] = [math.nan, math.inf, -math.inf][k % 3]
            self.states.write(self.d.message("SeatState", header=self.d.header(0.0), seq=k % 1500, **fields))
            self.sent = k + 1
        at_10khz(self.stop, send)


def test_hostile_states_at_10khz_are_rejected_by_the_controller(procs, driver, domain, reference_run):
    ctl = procs(launch.controller, domain)
    rogue = RogueStates(driver)
    rogue.start()
    try:
        plant = procs(launch.plant, domain, "exit_after_run:=true")
        assert plant.wait(120) == 0, plant.stderr_tail()
        rep = plant.wait_event("report", 1)
    finally:
        rogue.stop.set()
        rogue.join(2)
        ctl.stop()
    exit_line = ctl.wait_event("exit", 1)
    cc = exit_line["counters"]
    print(f"\nrogue sent {rogue.sent} non-finite states; controller counters {cc}; plant counters {rep['counters']}")
    assert cc["rejected_non_finite"] > 100, cc
    assert rep["counters"]["fallback_activations"] == 0, rep["counters"]
    worst = assert_measures_close(rep, reference_run["report"], 1e-9, "with a rogue flooding bad states")
    print(f"worst relative difference vs the undisturbed run: {worst:.3g}")
