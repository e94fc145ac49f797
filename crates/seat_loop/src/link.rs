//! The seam between the plant loop and whatever computes the commands.

use std::collections::VecDeque;
use std::time::Instant;

use seat_sim::SeatSample;

/// A yield-force command as the plant receives it (seat_msgs/YieldForceCommand without header).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// The `seq` of the state it answers.
    pub state_seq: u64,
    /// u_pf, the F0 to apply, N.
    pub yield_force: f64,
    /// u_p, the clipped unfiltered force (recorded, not applied), N.
    pub desired_force: f64,
}

/// Severity of a notice for the operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Info,
    Warn,
    Error,
}

/// Samples out, commands in. An implementation records what crosses it in both directions,
/// so a recording made there is complete by construction.
pub trait CommandLink {
    /// Sends the sample that starts control period `sample.seq`, with z̈1..z̈5 at that instant.
    fn write(&mut self, sample: &SeatSample, accelerations: &[f64; 5]);
    /// Sends the last state again (its answer is overdue; best-effort samples can be lost).
    fn resend(&mut self);
    /// The next command received and when it was received (the instant it came off the wire,
    /// not when it is read: a loop that sleeps to its tick still knows when each command
    /// arrived); waits until `deadline` for one (None: do not wait).
    fn read(&mut self, deadline: Option<Instant>) -> Option<(Command, Instant)>;
    /// A notice for the operator (the node's rosout).
    fn notice(&mut self, level: Level, text: &str);
    /// A real-time run's clock starts: after the answer to state 0 (`Some(how long it took)`),
    /// or without one (`None`: the handshake timed out).
    fn clock_started(&mut self, _answered_in: Option<std::time::Duration>) {}
    /// Called after each control period is integrated (a recorder streams the history here).
    fn after_period(&mut self, _sim: &seat_sim::Simulation) {}
    /// The supervisor's counters after each period and whether the fail-safe is on (a node's
    /// health report reads them while the run goes).
    fn progress(&mut self, _counters: &crate::Counters, _in_fallback: bool) {}
    /// Received samples that did not decode (counted into the report).
    fn undecodable(&self) -> u64 {
        0
    }
    /// Commands refused because another writer than the bound controller sent them.
    fn foreign(&self) -> u64 {
        0
    }
}

/// Answers a sample in memory, or not (None: the controller stays quiet for it).
pub type Responder = Box<dyn FnMut(&SeatSample) -> Option<Command> + Send>;

/// A link in memory: every written sample is answered at once by a responder (an in-process
/// controller), every sample, command and notice is kept for the test to inspect.
pub struct MemoryLink {
    responder: Responder,
    /// When an answer arrives (the OS clock by default; a test's manual clock plus a latency).
    stamp: Box<dyn Fn() -> Instant + Send>,
    inbox: VecDeque<(Command, Instant)>,
    last: Option<SeatSample>,
    pub sent: Vec<SeatSample>,
    pub resent: u64,
    pub received: Vec<Command>,
    pub notices: Vec<(Level, String)>,
}

impl MemoryLink {
    pub fn new(responder: Responder) -> Self {
        MemoryLink {
            responder,
            stamp: Box::new(Instant::now),
            inbox: VecDeque::new(),
            last: None,
            sent: Vec::new(),
            resent: 0,
            received: Vec::new(),
            notices: Vec::new(),
        }
    }

    /// Answers stamped `latency` after `clock`'s now (the loop on the same clock sees a fixed
    /// round trip, whatever the machine's load).
    pub fn on_clock(mut self, clock: crate::clock::ManualClock, latency: std::time::Duration) -> Self {
        use crate::clock::Clock as _;
        self.stamp = Box::new(move || clock.now() + latency);
        self
    }

    /// Queues a command as if it had arrived unasked (a late or stray one).
    pub fn inject(&mut self, c: Command) {
        self.inbox.push_back((c, (self.stamp)()));
    }
}

impl CommandLink for MemoryLink {
    fn write(&mut self, sample: &SeatSample, _accelerations: &[f64; 5]) {
        self.sent.push(*sample);
        self.last = Some(*sample);
        if let Some(c) = (self.responder)(sample) {
            self.inbox.push_back((c, (self.stamp)()));
        }
    }

    fn resend(&mut self) {
        self.resent += 1;
    }

    fn read(&mut self, deadline: Option<Instant>) -> Option<(Command, Instant)> {
        if let Some((c, at)) = self.inbox.pop_front() {
            self.received.push(c);
            return Some((c, at));
        }
        // Nothing will arrive in memory: wait out the deadline as a quiet wire would.
        if let Some(d) = deadline {
            let now = Instant::now();
            if d > now {
                std::thread::sleep(d - now);
            }
        }
        None
    }

    fn notice(&mut self, level: Level, text: &str) {
        self.notices.push((level, text.to_string()));
    }
}
