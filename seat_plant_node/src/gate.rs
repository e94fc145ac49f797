//! Which yield-force commands the plant applies, and the fail-safe. DDS-free.
//!
//! A command is applied only if its `yield_force` is finite and in [0, F_max]; anything else is
//! rejected and counted, never clamped. When no valid command has arrived for
//! `command_timeout`, the seat falls back to `fallback_yield_force` (0 N by default: an MR
//! damper with no current, viscous damping only), until a valid command answers again.

use seat_msgs::msg::YieldForceCommand;
use serde::Serialize;

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Counters {
    pub states_published: u64,
    pub commands_received: u64,
    pub commands_rejected: u64,
    /// Commands answering a state older than the newest one published (real time), or that came
    /// after their period was already integrated.
    pub commands_late: u64,
    /// Control periods integrated without a command answering their state.
    pub commands_missing: u64,
    /// Repeated answers to a state already answered (a re-sent state's echo); ignored.
    pub commands_duplicate: u64,
    pub fallback_activations: u64,
    /// Control periods integrated with the fallback force.
    pub fallback_periods: u64,
    /// Real time only: control ticks that started late by more than half a period.
    pub overruns: u64,
}

/// One activation of the fail-safe.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FallbackEvent {
    /// Sim time at which the fallback period started, s.
    pub at_s: f64,
    /// Sim time of the state answered by the last valid command before it (None: no valid
    /// command yet in this run), s.
    pub last_valid_s: Option<f64>,
    /// Real time only: wall-clock time from the last valid command (or the run's start) to
    /// the fallback, s.
    pub wall_latency_s: Option<f64>,
}

/// When the fail-safe acted, in sim time (s): for the report and the fallback-latency test.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct FallbackTimes {
    /// Every activation, in order (at most [`FallbackTimes::MAX_EVENTS`] kept).
    pub events: Vec<FallbackEvent>,
    /// Sim time of the state answered by the last valid command before the first fallback.
    pub last_valid_before_fallback_s: Option<f64>,
    /// Sim time at which the first fallback period started.
    pub first_fallback_s: Option<f64>,
    /// Real time only: wall-clock time from the last valid command to the first fallback, s
    /// (the watchdog's own clock; at most command_timeout plus one period).
    pub wall_latency_s: Option<f64>,
}

impl FallbackTimes {
    pub const MAX_EVENTS: usize = 100;

    /// Records an activation; the `first_*` fields keep the first one.
    pub fn record(&mut self, e: FallbackEvent) {
        if self.first_fallback_s.is_none() {
            self.first_fallback_s = Some(e.at_s);
            self.last_valid_before_fallback_s = e.last_valid_s;
            self.wall_latency_s = e.wall_latency_s;
        }
        if self.events.len() < Self::MAX_EVENTS {
            self.events.push(e);
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Offer {
    /// Valid and answering the state the plant is waiting for.
    Current { yield_force: f64, desired_force: f64 },
    /// Valid but answering an older state.
    Late { yield_force: f64, desired_force: f64 },
    /// An echo of an answer already taken.
    Duplicate,
    /// Invalid: the reason names the field and the allowed range.
    Rejected(String),
}

#[derive(Debug, Clone)]
pub struct CommandGate {
    f_max: f64,
    pub fallback_yield_force: f64,
    pub counters: Counters,
    in_fallback: bool,
    last_taken_seq: Option<u64>,
}

impl CommandGate {
    pub fn new(f_max: f64, fallback_yield_force: f64) -> Self {
        CommandGate { f_max, fallback_yield_force, counters: Counters::default(), in_fallback: false, last_taken_seq: None }
    }

    /// Judges a command received while the plant waits for the answer to state `expected`.
    pub fn offer(&mut self, cmd: &YieldForceCommand, expected: u64) -> Offer {
        self.counters.commands_received += 1;
        let y = cmd.yield_force;
        if !(y.is_finite() && (0.0..=self.f_max).contains(&y)) {
            self.counters.commands_rejected += 1;
            return Offer::Rejected(format!(
                "YieldForceCommand state_seq {}: `yield_force` = {y} N is out of range: allowed [0, {}] N",
                cmd.state_seq, self.f_max
            ));
        }
        if !cmd.desired_force.is_finite() {
            self.counters.commands_rejected += 1;
            return Offer::Rejected(format!(
                "YieldForceCommand state_seq {}: `desired_force` = {} must be finite",
                cmd.state_seq, cmd.desired_force
            ));
        }
        if cmd.state_seq > expected {
            self.counters.commands_rejected += 1;
            return Offer::Rejected(format!("YieldForceCommand answers state_seq {} but the newest state is {expected}", cmd.state_seq));
        }
        if self.last_taken_seq.is_some_and(|s| cmd.state_seq <= s) {
            self.counters.commands_duplicate += 1;
            return Offer::Duplicate;
        }
        self.last_taken_seq = Some(cmd.state_seq);
        if cmd.state_seq == expected {
            Offer::Current { yield_force: y, desired_force: cmd.desired_force }
        } else {
            self.counters.commands_late += 1;
            Offer::Late { yield_force: y, desired_force: cmd.desired_force }
        }
    }

    pub fn in_fallback(&self) -> bool {
        self.in_fallback
    }

    /// Enters fallback; true on the transition (log it once).
    pub fn enter_fallback(&mut self) -> bool {
        if self.in_fallback {
            return false;
        }
        self.in_fallback = true;
        self.counters.fallback_activations += 1;
        true
    }

    /// Leaves fallback after a valid command; true on the transition.
    pub fn leave_fallback(&mut self) -> bool {
        std::mem::replace(&mut self.in_fallback, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmd(seq: u64, y: f64) -> YieldForceCommand {
        YieldForceCommand { state_seq: seq, yield_force: y, desired_force: y, ..Default::default() }
    }

    #[test]
    fn rejects_bad_forces_by_name_and_counts() {
        let mut g = CommandGate::new(1500.0, 0.0);
        for bad in [f64::NAN, f64::INFINITY, -1.0, 1500.5] {
            let Offer::Rejected(why) = g.offer(&cmd(0, bad), 0) else { panic!("{bad} accepted") };
            assert!(why.contains("yield_force") && why.contains("[0, 1500]"), "{why}");
        }
        assert_eq!(g.counters.commands_rejected, 4);
        assert_eq!(g.offer(&cmd(0, 1500.0), 0), Offer::Current { yield_force: 1500.0, desired_force: 1500.0 });
        assert_eq!(g.offer(&cmd(0, 1500.0), 1), Offer::Duplicate);
        assert_eq!(g.offer(&cmd(1, 10.0), 3), Offer::Late { yield_force: 10.0, desired_force: 10.0 });
        assert!(matches!(g.offer(&cmd(7, 10.0), 3), Offer::Rejected(_)));
        assert_eq!((g.counters.commands_received, g.counters.commands_late, g.counters.commands_duplicate), (8, 1, 1));
    }

    #[test]
    fn fallback_transitions_are_counted_once() {
        let mut g = CommandGate::new(1500.0, 0.0);
        assert!(g.enter_fallback());
        assert!(!g.enter_fallback());
        assert!(g.in_fallback());
        assert!(g.leave_fallback());
        assert!(!g.leave_fallback());
        assert!(g.enter_fallback());
        assert_eq!(g.counters.fallback_activations, 2);
    }
}
