//! The plant's command reader: a thread that takes every `seat/yield_force_command` off DDS the
//! moment it arrives and stamps it with that instant (so a loop sleeping to its tick still knows
//! when each command came), admits only the run's command writer (`seat_node::admission`), and
//! hands the rest to the loop by channel.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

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

/// The reader thread of one run.
struct Running {
    commands: std::sync::mpsc::Receiver<Arrival>,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Drop for Running {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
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

    /// Starts the run's reader thread (its own small runtime waits on the DDS reader); commands
    /// above `f_max` cannot bind the run.
    pub fn start(&mut self, f_max: f64, notices: Notices) -> std::io::Result<()> {
        let rt = tokio::runtime::Builder::new_current_thread().enable_time().build()?;
        let (tx, rx) = std::sync::mpsc::channel();
        let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
        // Commands left from before this run (keep-last) answer nothing of it.
        while let Ok(Some(_)) = self.sub.take() {}
        self.admitter.reset();
        self.published_seq.store(u64::MAX, Ordering::Relaxed);
        let take = Take {
            sub: self.sub.clone(),
            admitter: self.admitter.clone(),
            undecodable: self.undecodable.clone(),
            published: self.published_seq.clone(),
            f_max,
            notices,
            tx,
        };
        let thread = std::thread::Builder::new().name("plant-commands".into()).spawn(move || rt.block_on(take.run(stop_rx)))?;
        self.running = Some(Running { commands: rx, stop: Some(stop_tx), thread: Some(thread) });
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

/// What the reader thread owns.
struct Take {
    sub: Arc<Subscription<YieldForceCommand>>,
    admitter: Admitter,
    undecodable: Arc<AtomicU64>,
    published: Arc<AtomicU64>,
    f_max: f64,
    notices: Notices,
    tx: std::sync::mpsc::Sender<Arrival>,
}

impl Take {
    async fn run(self, mut stop: tokio::sync::oneshot::Receiver<()>) {
        loop {
            tokio::select! {
                _ = &mut stop => break,
                r = self.sub.async_take() => match r {
                    Ok((c, info)) => {
                        if !self.admit(c, admission::writer_of(&info)) {
                            break;
                        }
                    }
                    Err(_) => {
                        self.undecodable.fetch_add(1, Ordering::Relaxed);
                        // Never spin: an error that persists costs this thread 1 ms a turn.
                        tokio::time::sleep(Duration::from_millis(1)).await;
                    }
                },
            }
        }
    }

    /// Admits one command, stamped now; false once the loop has gone.
    fn admit(&self, c: YieldForceCommand, writer: admission::Guid) -> bool {
        let now = Instant::now();
        let verdict = self.admitter.admit(writer, self.plausible(&c), now);
        if let Some((level, text)) = verdict.notice {
            self.notices.send(level, text);
        }
        !verdict.accepted || self.tx.send((c, now)).is_ok()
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
