//! The plant's command reader: every `seat/yield_force_command` is taken off DDS the moment it
//! arrives, inside the subscription's data-available listener on the DDS event-loop thread
//! (vendored rustdds fix 8), and stamped with that instant (so a loop sleeping to its tick still
//! knows when each command came); the run's command writer is admitted (`seat_node::admission`)
//! and its commands go to the loop by channel, with no thread in between. A command of any other
//! writer, or one while such a command is still being judged, goes to the `plant-commands`
//! thread instead, in arrival order: rejecting a writer may ignore it in the DDS participant,
//! which the event-loop thread must not wait for.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Instant;

use ros2_client::Subscription;
use seat_msgs::msg::YieldForceCommand;
use seat_node::admission::{self, Admitter};

use crate::notices::Notices;

/// A command as it came off the wire, and when.
pub type Arrival = (YieldForceCommand, Instant);

/// A command may bind the run to its writer only if it answers one of this many states just
/// published.
const PLAUSIBLE_STATES: u64 = 16;

pub struct CommandReader {
    sub: Arc<Subscription<YieldForceCommand>>,
    admitter: Admitter,
    /// Samples on the command topic that did not decode.
    undecodable: Arc<AtomicU64>,
    /// seq of the newest state published (u64::MAX: none yet), for the plausibility test.
    published_seq: Arc<AtomicU64>,
    running: Option<Running>,
}

/// One run's listener and its thread for the commands it does not admit itself.
struct Running {
    commands: mpsc::Receiver<Arrival>,
    sub: Arc<Subscription<YieldForceCommand>>,
    slow: Option<mpsc::Sender<Slow>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// What the `plant-commands` thread gets.
enum Slow {
    Command(YieldForceCommand, admission::Guid, Instant),
    Stop,
}

impl Drop for Running {
    fn drop(&mut self) {
        // Takes effect asynchronously; the listener's channels then lead nowhere until it does.
        let _ = self.sub.set_on_data_available(None);
        if let Some(slow) = self.slow.take() {
            let _ = slow.send(Slow::Stop);
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl CommandReader {
    /// `admitter`: the binding of the command topic (its peer `/ns/mr_controller_node`).
    pub fn new(sub: Subscription<YieldForceCommand>, admitter: Admitter) -> Self {
        CommandReader {
            sub: Arc::new(sub),
            admitter,
            undecodable: Default::default(),
            published_seq: Arc::new(AtomicU64::new(u64::MAX)),
            running: None,
        }
    }

    /// The subscription (the node's thread counts its matched publishers).
    pub fn subscription(&self) -> &Arc<Subscription<YieldForceCommand>> {
        &self.sub
    }

    /// The run's binding, shared with /diagnostics and the report.
    pub fn admitter(&self) -> &Admitter {
        &self.admitter
    }

    /// Starts the run's listener and its thread; commands above `f_max` cannot bind the run.
    pub fn start(&mut self, f_max: f64, notices: Notices) -> std::io::Result<()> {
        self.running = None;
        let (tx, rx) = mpsc::channel();
        let (slow_tx, slow_rx) = mpsc::channel();
        // Commands left from before this run (keep-last) answer nothing of it.
        while let Ok(Some(_)) = self.sub.take() {}
        self.admitter.reset();
        self.published_seq.store(u64::MAX, Ordering::Relaxed);
        let judge = Arc::new(Judge {
            admitter: self.admitter.clone(),
            published: self.published_seq.clone(),
            f_max,
            notices,
            tx,
            pending: AtomicU64::new(0),
        });
        let j = judge.clone();
        let thread = std::thread::Builder::new().name("plant-commands".into()).spawn(move || j.run(slow_rx))?;
        let listener = Listener { sub: self.sub.clone(), judge, undecodable: self.undecodable.clone(), slow: slow_tx.clone() };
        self.sub
            .set_on_data_available(Some(Box::new(move || listener.take_all())))
            .map_err(|e| std::io::Error::other(format!("command listener: {e}")))?;
        self.running = Some(Running { commands: rx, sub: self.sub.clone(), slow: Some(slow_tx), thread: Some(thread) });
        Ok(())
    }

    /// Stops the reader thread.
    pub fn stop(&mut self) {
        self.running = None;
    }

    /// The state `seq` was just published.
    pub fn published(&self, seq: u64) {
        self.published_seq.store(seq, Ordering::Relaxed);
    }

    /// The next admitted command, waiting until `deadline` (None: do not wait).
    pub fn next(&self, deadline: Option<Instant>) -> Option<Arrival> {
        let r = self.running.as_ref().expect("CommandReader::start before a run");
        // A std channel: its timed wait has no 1 ms timer granularity.
        match deadline {
            None => r.commands.try_recv().ok(),
            Some(d) => r.commands.recv_timeout(d.saturating_duration_since(Instant::now())).ok(),
        }
    }

    pub fn undecodable(&self) -> u64 {
        self.undecodable.load(Ordering::Relaxed)
    }
}

/// Admission, shared by the listener and the `plant-commands` thread.
struct Judge {
    admitter: Admitter,
    published: Arc<AtomicU64>,
    f_max: f64,
    notices: Notices,
    tx: mpsc::Sender<Arrival>,
    /// Commands handed to the thread and not yet judged: while any is, later ones follow it.
    pending: AtomicU64,
}

impl Judge {
    /// The `plant-commands` thread: the commands the listener did not admit itself.
    fn run(&self, slow: mpsc::Receiver<Slow>) {
        while let Ok(Slow::Command(c, writer, at)) = slow.recv() {
            self.admit(c, writer, at);
            self.pending.fetch_sub(1, Ordering::AcqRel);
        }
    }

    /// Admits one command that arrived `at`.
    fn admit(&self, c: YieldForceCommand, writer: admission::Guid, at: Instant) {
        let verdict = self.admitter.admit(writer, self.plausible(&c), at);
        if let Some((level, text)) = verdict.notice {
            self.notices.send(level, text);
        }
        if verdict.accepted {
            // The loop may have ended the run: nobody to tell.
            let _ = self.tx.send((c, at));
        }
    }

    /// Plausible: answers one of the last states published, finite forces in [0, F_max].
    fn plausible(&self, c: &YieldForceCommand) -> bool {
        let newest = self.published.load(Ordering::Relaxed);
        newest != u64::MAX
            && c.state_seq <= newest
            && newest - c.state_seq < PLAUSIBLE_STATES
            && (0.0..=self.f_max).contains(&c.yield_force)
            && c.desired_force.is_finite()
    }
}

/// The data-available listener, on the DDS event-loop thread.
struct Listener {
    sub: Arc<Subscription<YieldForceCommand>>,
    judge: Arc<Judge>,
    undecodable: Arc<AtomicU64>,
    slow: mpsc::Sender<Slow>,
}

impl Listener {
    fn take_all(&self) {
        loop {
            match self.sub.take() {
                Ok(Some((c, info))) => {
                    let at = Instant::now();
                    let writer = admission::writer_of(&info);
                    if self.judge.pending.load(Ordering::Acquire) == 0 && self.judge.admitter.is_bound(&writer) {
                        self.judge.admit(c, writer, at);
                    } else {
                        self.judge.pending.fetch_add(1, Ordering::AcqRel);
                        if self.slow.send(Slow::Command(c, writer, at)).is_err() {
                            self.judge.pending.fetch_sub(1, Ordering::AcqRel);
                        }
                    }
                }
                Ok(None) => break,
                Err(_) => {
                    // Counted; the next arrival calls again (never spin here: this thread
                    // sends and receives for the whole participant).
                    self.undecodable.fetch_add(1, Ordering::Relaxed);
                    break;
                }
            }
        }
    }
}
