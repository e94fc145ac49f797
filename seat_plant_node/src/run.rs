//! One run, in the order it happens: open the outputs, await the controller, run the loop on its
//! own OS thread (its notices come back here for rosout), finish the report.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use ros2_client::{Node, Publisher};
use ros_node_kit::{rosout, LogLevel};
use seat_loop::rt::Scheduling;
use seat_loop::{Peers, RunInfo, RunReport};
use seat_msgs::msg::InjuryAssessment;
use seat_node::admission::{Admitter, WriterBinding};

use crate::daq::DaqRun;
use crate::error::{Failure, RunError};
use crate::link::{DdsLink, RunOutputs};
use crate::notices::Notices;
use crate::publishers::Names;
use crate::recorder::{OutputPaths, Recorder};
use crate::settings::RunSettings;
use seat_config::Choice;

/// What a run needs of the node; the link is the loop thread's while a run is on.
pub struct PlantShell {
    pub node: Node,
    pub link: Arc<Mutex<DdsLink>>,
    pub injury: Publisher<InjuryAssessment>,
    pub names: Names,
    /// Shared with the command reader thread and /diagnostics.
    pub admitter: Admitter,
    /// Incompatible-QoS matches so far, named.
    pub incompatible: Arc<Mutex<Vec<String>>>,
    /// Matched peers, counted on the node's thread during a run.
    pub state: Arc<Publisher<seat_msgs::msg::SeatState>>,
    pub commands: Arc<ros2_client::Subscription<seat_msgs::msg::YieldForceCommand>>,
    /// The running loop's latest period, for /diagnostics.
    pub progress: crate::link::Progress,
}

/// How the loop thread ended.
struct LoopEnd {
    outcome: Result<seat_loop::Outcome, String>,
    scheduling: Option<Scheduling>,
    recorder: Recorder,
}

pub struct Run<'a> {
    shell: &'a PlantShell,
    s: &'a RunSettings,
    t0: Instant,
    peers: Peers,
}

impl<'a> Run<'a> {
    /// Runs once with settings `s` until it ends or `stop` is raised; the assessment it
    /// published (None if it ended before one), and whether it failed.
    pub async fn execute(
        shell: &'a PlantShell,
        s: &'a RunSettings,
        stop: &Arc<AtomicBool>,
    ) -> (Option<InjuryAssessment>, Result<(), RunError>) {
        let mut run = Run { shell, s, t0: Instant::now(), peers: Peers::default() };
        let recorder = match run.open_outputs() {
            Ok(r) => r,
            Err(e) => return (None, Err(e)),
        };
        run.await_controller().await;
        run.announce();
        match run.run_loop(recorder, stop).await {
            Ok(end) => run.finish(end).await,
            Err(e) => (None, Err(e)),
        }
    }

    fn node(&self) -> &Node {
        &self.shell.node
    }

    fn output_paths(&self) -> Option<OutputPaths> {
        (!self.s.output_dir.is_empty()).then(|| OutputPaths { dir: PathBuf::from(&self.s.output_dir), name: self.s.suspension.name() })
    }

    /// The recordings in `output_dir` (none when it is empty), and the command binding of the run.
    fn open_outputs(&mut self) -> Result<Recorder, RunError> {
        let s = self.s;
        *self.shell.progress.lock().unwrap() = None;
        self.shell.admitter.rebind(WriterBinding::new(s.controller_writer, Duration::from_secs_f64(s.rebind_after)));
        let Some(out) = self.output_paths() else { return Ok(Recorder::default()) };
        let started = seat_loop::RunStarted::new(out.name, s.pacing.mode, s.scenario.name(), s.spec.control_period, s.spec.time_step);
        Recorder::open(&out, &started, s.record_period).map_err(RunError::Outputs)
    }

    /// Waits (bounded) until a controller is there both ways, so the first state is not lost to
    /// discovery; without one the run still goes ahead and the watchdog takes over.
    async fn await_controller(&mut self) {
        let (s, node) = (self.s, self.node());
        if s.suspension.is_controlled() {
            let wait = async {
                self.shell.state.wait_for_subscription(node).await;
                self.shell.commands.wait_for_publisher(node).await;
            };
            if tokio::time::timeout(Duration::from_secs_f64(s.startup_timeout), wait).await.is_err() {
                let text = format!(
                    "no controller matched within startup_timeout = {} s: running anyway (fallback will engage)",
                    s.startup_timeout
                );
                rosout(node, LogLevel::Warn, &text);
            } else {
                // Matching comes early in discovery; the rest of it (both participants' endpoints,
                // ros_discovery_info) briefly keeps the DDS threads busy enough to delay samples by
                // tens of ms. Start once it is over.
                tokio::time::sleep(Duration::from_secs_f64(s.discovery_settle)).await;
            }
        }
        self.t0 = Instant::now();
        (self.peers.command_publishers_at_start, self.peers.state_subscribers_at_start) = self.matched();
    }

    /// The run's start, on rosout and as a JSON event line (tests and lab scripts wait on the
    /// event, never on the wording of the log line).
    fn announce(&self) {
        let s = self.s;
        let text = format!("run: {} {} {:?}, period {} s", s.suspension.name(), s.scenario.name(), s.pacing.mode, s.spec.control_period);
        rosout(self.node(), LogLevel::Info, &text);
        let event = serde_json::json!({
            "event": "run", "suspension": s.suspension.name(), "scenario": s.scenario.name(), "mode": s.pacing.mode.name(),
            "control_period": s.spec.control_period, "time_step": s.spec.time_step,
        });
        println!("{event}");
    }

    /// (command publishers, state subscribers) matched now.
    fn matched(&self) -> (u64, u64) {
        let node = self.node();
        (self.shell.commands.get_publisher_count(node) as u64, self.shell.state.get_subscription_count(node) as u64)
    }

    /// The loop on its own OS thread; its notices go to rosout and the controller's presence is
    /// watched while it runs.
    async fn run_loop(&mut self, recorder: Recorder, stop: &Arc<AtomicBool>) -> Result<LoopEnd, RunError> {
        let (done_tx, mut done_rx) = tokio::sync::oneshot::channel();
        let (note_tx, mut note_rx) = tokio::sync::mpsc::unbounded_channel();
        self.spawn_loop(recorder, stop.clone(), note_tx, done_tx)?;
        let mut watch = tokio::time::interval(Duration::from_millis(200));
        let mut controller_there = self.peers.command_publishers_at_start > 0;
        let end = loop {
            tokio::select! {
                Some((level, text)) = note_rx.recv() => rosout(self.node(), seat_node::admission::log_level(level), &text),
                _ = watch.tick(), if self.s.suspension.is_controlled() => self.watch_controller(&mut controller_there),
                done = &mut done_rx => break done.map_err(|_| RunError::LoopThreadDied)?,
            }
        };
        while let Ok((level, text)) = note_rx.try_recv() {
            rosout(self.node(), seat_node::admission::log_level(level), &text);
        }
        Ok(end)
    }

    fn spawn_loop(
        &self,
        recorder: Recorder,
        stop: Arc<AtomicBool>,
        notes: crate::notices::Sender,
        done: tokio::sync::oneshot::Sender<LoopEnd>,
    ) -> Result<(), RunError> {
        let s = self.s;
        let (model, mut spec, pacing, link) = (s.model.clone(), s.spec.clone(), s.pacing, self.shell.link.clone());
        // Streamed: the rows go to the CSV as each period ends and the measures are computed as
        // they come, so memory stays flat however long the run.
        spec.recording = seat_sim::Recording::Stream;
        let outputs = RunOutputs {
            clock_period: s.publish_clock.then_some(s.clock_period),
            daq: s.sensors.clone().map(|setup| DaqRun::new(setup, s.spec.time_step)),
            recorder,
        };
        let (rt_wanted, f_max) = (s.realtime_scheduling, s.model.mr_damper.max_yield_force);
        let body = move || {
            // Before the command reader thread starts, which inherits the class (arrivals are
            // stamped as promptly as the loop runs).
            let scheduling = (pacing.mode == seat_loop::Mode::Realtime).then(|| seat_loop::rt::enter(rt_wanted));
            let (outcome, recorder) = {
                let mut link = link.lock().unwrap_or_else(|p| p.into_inner());
                let outcome = match link.attach(outputs, f_max, Notices::to(notes)) {
                    Ok(()) => seat_loop::run(&model, spec, &pacing, &mut *link, &stop).map_err(|e| e.to_string()),
                    Err(e) => Err(format!("loop runtime: {e}")),
                };
                (outcome, link.detach())
            };
            // The node's handle is the last one again before it hears the run is over.
            drop(link);
            let _ = done.send(LoopEnd { outcome, scheduling, recorder });
        };
        std::thread::Builder::new().name("plant-loop".into()).spawn(body).map(|_| ()).map_err(RunError::Spawn)
    }

    /// The controller gone, or back (logged, and in the report's peers).
    fn watch_controller(&mut self, there_before: &mut bool) {
        if let Some((level, text)) = self.shell.admitter.maintain(Instant::now()) {
            rosout(self.node(), seat_node::admission::log_level(level), &text);
        }
        let there = self.matched().0 > 0;
        let at = self.t0.elapsed().as_secs_f64();
        if *there_before && !there {
            self.peers.controller_lost_at_s.push(at);
            let text = format!("the controller is gone: no YieldForceCommand publisher matched ({at:.3} s into the run)");
            rosout(self.node(), LogLevel::Warn, &text);
        } else if !*there_before && there {
            self.peers.controller_back_at_s.push(at);
            rosout(self.node(), LogLevel::Info, &format!("a controller is matched again ({at:.3} s into the run)"));
        }
        *there_before = there;
    }

    /// The report, the recordings finished, the assessment published; then whether it failed.
    async fn finish(mut self, end: LoopEnd) -> (Option<InjuryAssessment>, Result<(), RunError>) {
        let LoopEnd { outcome, scheduling, mut recorder } = end;
        if let Some(sc) = &scheduling {
            rosout(self.node(), LogLevel::Info, &format!("real-time loop ran {}, memory {}", sc.class, sc.memory));
        }
        let outcome = match outcome {
            Ok(o) => o,
            Err(e) => {
                // The placeholder report stays: it says the run did not complete.
                recorder.finish();
                return (None, Err(RunError::Loop(e)));
            }
        };
        let (summary, result) = outcome.finish(&self.s.model);
        let mut rep = self.report(&summary, &result, scheduling);
        let msg = crate::report::assessment(&rep);
        // Every recording finished (each attempted whatever happened to the others), then the
        // report, then tell the world (a script reacting to the assessment finds the files complete).
        recorder.record(&self.shell.names.injury, &msg, rep.sim_time_s);
        recorder.flush(&result.history);
        rep.output_errors = recorder.finish();
        self.write_report(&mut rep);
        let published = self.shell.injury.async_publish(msg.clone()).await.map_err(|e| Failure::Publish(format!("{e:?}")));
        match serde_json::to_string(&rep) {
            Ok(line) => println!("{line}"),
            Err(e) => eprintln!("seat_plant_node: report: {e}"),
        }
        self.warn_fallbacks(&rep);
        // Give the reliable, latched assessment a moment to reach late subscribers' first
        // handshake before a possible exit (publishing is asynchronous).
        tokio::time::sleep(Duration::from_millis(100)).await;
        let mut failed: Vec<Failure> = rep.output_errors.iter().cloned().map(Failure::Output).collect();
        failed.extend(rep.problems.iter().cloned().map(Failure::Judged));
        if rep.diverged {
            failed.push(Failure::Diverged);
        }
        failed.extend(published.err());
        (Some(msg), if failed.is_empty() { Ok(()) } else { Err(RunError::Failed(failed)) })
    }

    /// The run's report: the loop's results, the peers, the judgement.
    fn report(&mut self, summary: &seat_loop::OutcomeSummary, result: &seat_sim::RunResult, scheduling: Option<Scheduling>) -> RunReport {
        let s = self.s;
        let info = RunInfo { mode: s.pacing.mode, scenario: s.scenario.name(), wall_time_s: self.t0.elapsed().as_secs_f64() };
        let mut rep = RunReport::new(&info, summary, result);
        let mut peers = std::mem::take(&mut self.peers);
        (peers.command_publishers_at_end, peers.state_subscribers_at_end) = self.matched();
        if s.suspension.is_controlled() && peers.command_publishers_at_end == 0 {
            rosout(self.node(), LogLevel::Warn, "no controller matched at the end of the run (no YieldForceCommand publisher)");
        }
        peers.incompatible_qos = self.shell.incompatible.lock().unwrap().clone();
        self.shell.admitter.names().refresh(self.node());
        (peers.command_writers, rep.counters.commands_foreign) = self.shell.admitter.snapshot();
        peers.ignored_messages = self.shell.admitter.dropped();
        rep.peers = peers;
        rep.timing.scheduling = scheduling;
        rep.problems = crate::judge::problems(&rep, s);
        for p in &rep.problems {
            rosout(self.node(), LogLevel::Error, p);
        }
        rep
    }

    /// Written beside and renamed over the placeholder: a kill mid-write leaves the placeholder,
    /// never half a report.
    fn write_report(&self, rep: &mut RunReport) {
        let Some(out) = self.output_paths() else { return };
        let path = out.report();
        let text = serde_json::to_string_pretty(&rep).expect("a report serialises");
        let tmp = path.with_extension("json.tmp");
        if let Err(e) = std::fs::write(&tmp, text).and_then(|_| std::fs::rename(&tmp, &path)) {
            // Nothing half-written stays behind: the placeholder says the run did not report.
            let _ = std::fs::remove_file(&tmp);
            rep.output_errors.push(format!("{}: {e}", path.display()));
        }
    }

    fn warn_fallbacks(&self, rep: &RunReport) {
        let c = rep.counters;
        if c.fallback_activations > 0 {
            let text =
                format!("run finished with {} fallback activation(s), {} periods on fallback", c.fallback_activations, c.fallback_periods);
            rosout(self.node(), LogLevel::Warn, &text);
        }
    }
}
