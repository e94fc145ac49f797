"""Hostile values at 10 kHz during a lockstep crash: a rogue writer floods
seat/yield_force_command with NaN, ±inf, negative, over-F_max and far-future commands, or
seat/state with states non-finite in a field the law reads. Every one is rejected and counted,
none is applied: the crash equals the undisturbed run (1e-9), and the real controller's answers
still close every period."""
import math
import threading
import time

from seat_driver import launch
from seat_driver.compare import assert_measures_close

BAD_COMMANDS = [(math.nan, 0.0), (math.inf, 0.0), (-math.inf, 0.0), (-1.0, 0.0), (1500.5, 0.0), (1e300, 0.0),
                (100.0, math.nan)]
# NaN accelerations are valid input (the law does not read them); a rogue sending otherwise valid
# states is a matter of identity, not of values.
LAW_FIELDS = ["floor_position", "floor_velocity", "seat_position", "seat_velocity"]


class Rogue(threading.Thread):
    """Writes make(k) for k = 0, 1, ... on `publisher` every 0.1 ms (as well as Python's sleep can)."""

    def __init__(self, publisher, make):
        super().__init__(daemon=True)
        self.publisher, self.make = publisher, make
        self.stop = threading.Event()
        self.sent = 0

    def run(self):
        next_t = time.monotonic()
        while not self.stop.is_set():
            self.publisher.write(self.make(self.sent))
            self.sent += 1
            next_t += 1e-4
            delay = next_t - time.monotonic()
            if delay > 0:
                time.sleep(delay)


def crash_with(rogue, procs, domain):
    """The default lockstep crash with the rogue writing throughout: (plant, report, controller's exit line)."""
    ctl = procs(launch.controller, domain)
    rogue.start()
    try:
        plant = procs(launch.plant, domain, "exit_after_run:=true")
        assert plant.wait(120) == 0, plant.stderr_tail()
        rep = plant.wait_event("report", 1)
    finally:
        rogue.stop.set()
        rogue.join(2)
        ctl.stop()
    return plant, rep, ctl.wait_event("exit", 1)


def test_hostile_commands_at_10khz_are_rejected_and_change_nothing(procs, driver, domain, reference_run):
    def command(k):
        y, des = BAD_COMMANDS[k % len(BAD_COMMANDS)]
        # Cycle through the current-looking state numbers and one far in the future.
        seq = (k // len(BAD_COMMANDS)) % 1500 if k % 11 else 10**12
        return driver.message("YieldForceCommand", header=driver.header(0.0), state_seq=seq, desired_force=des, yield_force=y)

    rogue = Rogue(driver.publisher("/seat/yield_force_command", "YieldForceCommand"), command)
    plant, rep, _ = crash_with(rogue, procs, domain)
    c = rep["counters"]
    print(f"\nrogue sent {rogue.sent} hostile commands; plant counters {c}")
    # Rejected on their values before the controller's first answer binds the plant to it, as a
    # foreign writer's after (test_rogue_writers.py), then dropped on arrival once its writer is
    # ignored: never applied either way.
    ignored = rep["peers"]["ignored_messages"]
    assert c["commands_rejected"] + c["commands_foreign"] + ignored > 100, (c, ignored)
    assert c["commands_missing"] == 0 and c["fallback_activations"] == 0, c
    worst = assert_measures_close(rep, reference_run["report"], 1e-9, "with a rogue flooding bad commands")
    print(f"worst relative difference vs the undisturbed run: {worst:.3g}")
    err = plant.stderr_tail(100000)
    assert "rejected (not applied" in err or "publishes seat/yield_force_command: its commands are rejected" in err


def test_hostile_states_at_10khz_are_rejected_by_the_controller(procs, driver, domain, reference_run):
    def state(k):
        fields = {f: 0.0 for f in LAW_FIELDS + ["floor_acceleration", "seat_acceleration"]}
        fields[LAW_FIELDS[k % len(LAW_FIELDS)]] = [math.nan, math.inf, -math.inf][k % 3]
        return driver.message("SeatState", header=driver.header(0.0), seq=k % 1500, **fields)

    rogue = Rogue(driver.publisher("/seat/state", "SeatState"), state)
    _, rep, exit_line = crash_with(rogue, procs, domain)
    cc = exit_line["counters"]
    print(f"\nrogue sent {rogue.sent} non-finite states; controller counters {cc}; plant counters {rep['counters']}")
    assert cc["rejected_non_finite"] > 100, cc
    assert rep["counters"]["fallback_activations"] == 0, rep["counters"]
    worst = assert_measures_close(rep, reference_run["report"], 1e-9, "with a rogue flooding bad states")
    print(f"worst relative difference vs the undisturbed run: {worst:.3g}")
