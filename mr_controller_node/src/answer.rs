//! Answering states where they arrive: on the DDS event-loop thread, inside the state
//! subscription's data-available listener (vendored rustdds fix 8, ros2-client fix 12), so that
//! a state -> command exchange costs no thread hand-off in this node (issue 20: the answer went
//! from the event loop to the node's task and back, two wake-ups of ~15-25 µs each).
//!
//! The listener does only the common case, which touches nothing but this node's own state:
//! a state of the bound plant, no parameter change pending, nothing handed to the task still
//! waiting. Everything else (the first state of a run, another writer, a parameter change) goes
//! to the node's task in arrival order, and so does every log line (/rosout) and any command
//! the reliable writer could not take at once: the listener never blocks the event loop, which
//! sends and receives for the whole participant.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use ros2_client::{MessageInfo, Publisher, Subscription};
use ros_node_kit::LogLevel;
use seat_msgs::msg::{SeatState, YieldForceCommand};
use seat_node::admission::{self, Admitter};
use tokio::sync::mpsc::UnboundedSender;

use crate::params::settings;
use crate::responder::{Responder, Response};
use crate::sensor_readers::{self, SensorReaders};
use crate::sensors;

/// How the states were answered (the exit line and /diagnostics).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct PathCounters {
    /// States answered inside the listener, on the DDS event-loop thread.
    pub answered_on_receive: u64,
    /// States handed to the node's task (run starts, other writers, parameter changes).
    pub handed_to_task: u64,
    /// Commands the reliable writer could not take at once, published by the task when there
    /// is room.
    pub commands_deferred: u64,
    /// States the task found waiting in the reader (every 200 ms it looks): the listener did not
    /// take them. 0, or a rare state the task took just as it arrived; if the listener were
    /// lost, every state, answered late.
    pub found_waiting: u64,
}

/// What the node's task does for the listener.
pub enum ToTask {
    State(Box<SeatState>, Box<MessageInfo>),
    Command(YieldForceCommand),
    Log(LogLevel, String),
}

/// Everything answering a state reads and changes, shared by the listener and the task.
pub struct Answering {
    pub states: Subscription<SeatState>,
    pub commands: Publisher<YieldForceCommand>,
    pub sensors: Option<SensorReaders>,
    pub responder: Responder,
    pub sensed: sensors::SensorInput,
    pub plant: Admitter,
    pub store: seat_node::ParameterStore,
    pub base: seat_config::ModelConfig,
    pub use_sim_time: bool,
    /// Sim time of the newest /clock (under `use_sim_time`).
    pub sim_now: Option<f64>,
    pub paths: PathCounters,
    rejected_logged: u64,
    /// States handed to the task and not yet answered: while any is, later ones follow it (the
    /// law sees states in arrival order).
    pending: u64,
    to_task: UnboundedSender<ToTask>,
}

/// Who is answering.
#[derive(Clone, Copy, PartialEq, Eq)]
enum On {
    Listener,
    Task,
}

impl Answering {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        states: Subscription<SeatState>,
        commands: Publisher<YieldForceCommand>,
        sensors: Option<SensorReaders>,
        responder: Responder,
        sensed: sensors::SensorInput,
        plant: Admitter,
        store: seat_node::ParameterStore,
        base: seat_config::ModelConfig,
        use_sim_time: bool,
        to_task: UnboundedSender<ToTask>,
    ) -> Self {
        Answering {
            states,
            commands,
            sensors,
            responder,
            sensed,
            plant,
            store,
            base,
            use_sim_time,
            sim_now: None,
            paths: PathCounters::default(),
            rejected_logged: 0,
            pending: 0,
            to_task,
        }
    }

    /// Installs the listener on the state subscription, then takes what arrived before it.
    pub fn listen(shared: &Arc<Mutex<Answering>>) -> Result<(), String> {
        let weak = Arc::downgrade(shared);
        let listener = move || {
            if let Some(a) = weak.upgrade() {
                a.lock().unwrap_or_else(|p| p.into_inner()).take_all();
            }
        };
        let a = shared.lock().unwrap();
        a.states.set_on_data_available(Some(Box::new(listener))).map_err(|e| format!("state listener: {e}"))?;
        drop(a);
        shared.lock().unwrap().take_all();
        Ok(())
    }

    /// The task's look for states the listener left (see [`PathCounters::found_waiting`]).
    pub fn take_waiting(&mut self) {
        let before = self.paths.answered_on_receive + self.paths.handed_to_task;
        self.take_all();
        self.paths.found_waiting += self.paths.answered_on_receive + self.paths.handed_to_task - before;
    }

    /// Every state that has arrived: answered here, or handed to the task.
    fn take_all(&mut self) {
        while let Ok(Some((state, info))) = self.states.take() {
            if self.answerable_here(&info) {
                self.paths.answered_on_receive += 1;
                self.on_state(state, &info, On::Listener);
            } else {
                self.paths.handed_to_task += 1;
                self.pending += 1;
                let _ = self.to_task.send(ToTask::State(Box::new(state), Box::new(info)));
            }
        }
    }

    /// The common case: the bound plant, no parameter change to apply, nothing queued ahead.
    fn answerable_here(&self, info: &MessageInfo) -> bool {
        self.pending == 0
            && !self.store.changed.load(std::sync::atomic::Ordering::Acquire)
            && self.plant.is_bound(&admission::writer_of(info))
    }

    /// A state handed to the task, answered there.
    pub fn on_handed_state(&mut self, state: SeatState, info: &MessageInfo) {
        self.pending = self.pending.saturating_sub(1);
        self.on_state(state, info, On::Task);
    }

    fn log(&self, level: LogLevel, text: String) {
        let _ = self.to_task.send(ToTask::Log(level, text));
    }

    /// One state: admitted if it is the plant's, answered with the law's command.
    fn on_state(&mut self, state: SeatState, info: &MessageInfo, on: On) {
        let plausible = self.sensors.is_some()
            || [state.floor_position, state.floor_velocity, state.seat_position, state.seat_velocity].iter().all(|x| x.is_finite());
        let verdict = self.plant.admit(admission::writer_of(info), plausible, Instant::now());
        if let Some((level, text)) = verdict.notice {
            self.log(admission::log_level(level), text);
        }
        if !verdict.accepted {
            self.responder.counters.rejected_foreign_writer += 1;
            return;
        }
        if on == On::Task {
            self.apply_parameter_changes();
        }
        match self.respond(&state) {
            Response::Command { state_seq, desired_force, yield_force } | Response::Repeat { state_seq, desired_force, yield_force } => {
                self.send(&state, state_seq, desired_force, yield_force)
            }
            Response::Reject(why) => self.rejected(&why),
        }
    }

    /// Parameters changed since the last state: the law's from the next run.
    fn apply_parameter_changes(&mut self) {
        if !self.store.take_changed() {
            return;
        }
        match settings(&self.base, &self.store.snapshot()) {
            Ok(st) => {
                let _ = self.responder.set_params(st.law, st.stamp_tolerance);
                self.sensed.set_fallback(st.impact_velocity);
                self.log(LogLevel::Info, "parameters changed: the law's from the next run".into());
            }
            Err(e) => self.log(LogLevel::Warn, format!("parameters not applied: {e}")),
        }
    }

    /// The law's answer to a state, from the state itself or (sensor input) from the estimate at
    /// its stamp.
    fn respond(&mut self, state: &SeatState) -> Response {
        let Some(r) = &self.sensors else { return self.responder.on_state(state) };
        r.drain(&mut self.sensed);
        match self.sensed.estimate(seat_node::stamp_seconds(&state.header)) {
            Ok(e) => {
                // Best effort: never waits.
                let _ = r.estimated.publish(sensor_readers::estimated_state(state, &e));
                let m = mr_control::Measured {
                    seat_position: e.seat_position,
                    seat_velocity: e.seat_velocity,
                    floor_position: e.floor_position,
                    floor_velocity: e.floor_velocity,
                };
                self.responder.on_tick(state, m)
            }
            Err(why) => Response::Reject(format!("SeatState seq {}: {why}", state.seq)),
        }
    }

    /// The command answering `state`, stamped with sim time from /clock under `use_sim_time`,
    /// else with the state's own stamp (the instant the command answers). A reliable window
    /// with no room defers it to the task, which waits for room without holding anything.
    fn send(&mut self, state: &SeatState, state_seq: u64, desired_force: f64, yield_force: f64) {
        let own = seat_node::stamp_seconds(&state.header);
        let stamp = if self.use_sim_time { self.sim_now.unwrap_or(own) } else { own };
        let cmd = YieldForceCommand { header: seat_node::header(stamp), state_seq, desired_force, yield_force };
        // Never waits, on either path: the task holds this state's lock, which the listener
        // on the event loop (the thread that would make room) then waits for.
        match self.commands.try_publish(cmd) {
            Ok(()) => {}
            Err(ros2_client::ros2::WriteError::WouldBlock { data }) => {
                self.paths.commands_deferred += 1;
                let _ = self.to_task.send(ToTask::Command(data));
            }
            Err(e) => self.log(LogLevel::Warn, format!("publish failed: {e:?}")),
        }
    }

    /// Counts all, logs the first few and then every 1000th (a 1 kHz stream of bad states must
    /// not flood /rosout).
    fn rejected(&mut self, why: &str) {
        self.rejected_logged += 1;
        if self.rejected_logged <= 5 || self.rejected_logged.is_multiple_of(1000) {
            self.log(LogLevel::Warn, format!("rejected: {why}"));
        }
    }
}
