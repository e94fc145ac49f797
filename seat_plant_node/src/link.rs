//! The plant loop's [`CommandLink`] over DDS: SeatState, BodyAccelerations and /clock out,
//! YieldForceCommand in. Everything that crosses it, both ways, goes to the run's [`Recorder`],
//! so the recording is complete by construction. It runs on the loop's own OS thread.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use seat_loop::{Command, CommandLink, Counters, Level};
use seat_msgs::msg::{BodyAccelerations, SeatState};
use seat_msgs::rosgraph_msgs::Clock;
use seat_node::sensor_wire::SensorMessage;
use seat_sim::SeatSample;

use crate::commands::CommandReader;
use crate::daq::{DaqRun, Reading};
use crate::notices::Notices;
use crate::publishers::{Names, Publishers};
use crate::recorder::Recorder;

/// A run as /diagnostics reports it.
#[derive(Debug, Clone, Copy)]
pub struct RunProgress {
    pub counters: Counters,
    pub in_fallback: bool,
    pub sim_time: f64,
    /// z1 - z0 of the latest state [m] (the run action's feedback).
    pub stroke: f64,
    /// The largest -z̈1 of the run so far [m/s²].
    pub peak_seat_deceleration: f64,
}

/// The latest period's progress (None between runs), shared with the node thread's /diagnostics.
pub type Progress = Arc<Mutex<Option<RunProgress>>>;

/// Real time: sim time between two `progress` events on stdout, s (and one after the last
/// period), so a soak sees its per-second counters and the drift of sim time from wall time.
const PROGRESS_EVENT_PERIOD: f64 = 1.0;

/// A real-time run's `progress` events: the wall clock they are measured on and the next one due.
struct ProgressEvents {
    /// When the real-time clock started (the grid's t = 0).
    clock_start: Instant,
    /// Sim time reached by the last period integrated, s.
    sim_time: f64,
    finished: bool,
    /// Sim time at or after which the next event is printed, s.
    next: f64,
}

/// What one run sends besides states: the /clock schedule, the DAQ, the recordings.
pub struct RunOutputs {
    /// None: no /clock; Some(period): sim time between two /clock messages, s (0: every state).
    pub clock_period: Option<f64>,
    pub daq: Option<DaqRun>,
    pub recorder: Recorder,
}

pub struct DdsLink {
    publishers: Publishers,
    names: Names,
    reader: CommandReader,
    progress: Progress,
    run: Option<RunOutputs>,
    notices: Notices,
    /// Sim time of the last /clock sent in this run.
    last_clock: Option<f64>,
    last_state: Option<SeatState>,
    /// The largest seat deceleration of the run so far, m/s² (-inf before the first state).
    peak_seat_deceleration: f64,
    /// Sim time of the last state written, s: received commands are recorded at it.
    now: f64,
    /// Real time, once the clock has started: the run's `progress` events.
    events: Option<ProgressEvents>,
}

impl DdsLink {
    pub fn new(publishers: Publishers, names: Names, reader: CommandReader, progress: Progress) -> Self {
        DdsLink {
            publishers,
            names,
            reader,
            progress,
            run: None,
            notices: Notices::default(),
            last_clock: None,
            last_state: None,
            peak_seat_deceleration: f64::NEG_INFINITY,
            now: 0.0,
            events: None,
        }
    }

    /// Before a run: its outputs, and the command reader thread (commands above `f_max` cannot
    /// bind the run to their writer).
    pub fn attach(&mut self, mut outputs: RunOutputs, f_max: f64, notices: Notices) -> std::io::Result<()> {
        outputs.recorder.tell(notices.clone());
        self.run = Some(outputs);
        self.notices = notices.clone();
        (self.last_state, self.last_clock, self.events) = (None, None, None);
        self.peak_seat_deceleration = f64::NEG_INFINITY;
        self.reader.start(f_max, notices)
    }

    /// After the run: stops the reader thread; gives the run's recorder back to finish.
    pub fn detach(&mut self) -> Recorder {
        self.reader.stop();
        self.notices = Notices::default();
        self.run.take().map(|r| r.recorder).unwrap_or_default()
    }

    fn record<T: seat_msgs::RosMsg>(&mut self, topic: fn(&Names) -> &str, msg: &T, t: f64) {
        if let Some(r) = self.run.as_mut() {
            r.recorder.record(topic(&self.names), msg, t);
        }
    }

    fn publish_sensors(&mut self, sample: &SeatSample) {
        let Some(daq) = self.run.as_mut().and_then(|r| r.daq.as_mut()) else { return };
        let readings = match daq.readings(sample) {
            Ok(r) => r,
            Err(e) => {
                self.run.as_mut().expect("checked above").daq = None;
                self.notice(Level::Error, &format!("publish_sensors: {e}"));
                return;
            }
        };
        for r in readings {
            let s = &self.publishers.sensors;
            match r {
                Reading::Gate(m) => {
                    let _ = s.gate.publish(m.clone());
                    self.record(|n| &n.impact_velocity, &m, 0.0);
                }
                Reading::Sample(SensorMessage::Floor(m), t) => {
                    let _ = s.floor.publish(m.clone());
                    self.record(|n| &n.floor_imu, &m, t);
                }
                Reading::Sample(SensorMessage::Seat(m), t) => {
                    let _ = s.seat.publish(m.clone());
                    self.record(|n| &n.seat_imu, &m, t);
                }
                Reading::Sample(SensorMessage::Stroke(m), t) => {
                    let _ = s.stroke.publish(m.clone());
                    self.record(|n| &n.stroke, &m, t);
                }
            }
        }
    }

    /// /clock on its own grid (a hair of slack for the float sum of periods).
    fn publish_clock(&mut self, state: &SeatState, t: f64) {
        let Some(period) = self.run.as_ref().and_then(|r| r.clock_period) else { return };
        if self.last_clock.is_none_or(|c| t - c >= period * (1.0 - 1e-9)) {
            self.last_clock = Some(t);
            let c = Clock { clock: state.header.stamp.clone() };
            let _ = self.publishers.clock.publish(c.clone());
            self.record(|n| &n.clock, &c, t);
        }
    }
}

fn messages(sample: &SeatSample, a: &[f64; 5]) -> (SeatState, BodyAccelerations) {
    let header = seat_node::header(sample.time);
    let state = SeatState {
        header: header.clone(),
        seq: sample.seq,
        floor_position: sample.floor.position,
        floor_velocity: sample.floor.velocity,
        floor_acceleration: sample.floor.acceleration,
        seat_position: sample.seat_position,
        seat_velocity: sample.seat_velocity,
        seat_acceleration: a[0],
    };
    let body = BodyAccelerations {
        header,
        seq: sample.seq,
        seat_acceleration: a[0],
        pelvis_acceleration: a[1],
        upper_torso_acceleration: a[2],
        viscera_acceleration: a[3],
        head_acceleration: a[4],
    };
    (state, body)
}

impl CommandLink for DdsLink {
    fn write(&mut self, sample: &SeatSample, a: &[f64; 5]) {
        self.publish_sensors(sample);
        self.reader.published(sample.seq);
        let (state, body) = messages(sample, a);
        // The state first: it is the latency-critical one (the controller answers it).
        let _ = self.publishers.state.publish(state.clone());
        let t = sample.time;
        self.now = t;
        if sample.seq == 0 {
            self.last_clock = None;
        }
        self.publish_clock(&state, t);
        let _ = self.publishers.body.publish(body.clone());
        self.record(|n| &n.state, &state, t);
        self.record(|n| &n.body, &body, t);
        self.peak_seat_deceleration = self.peak_seat_deceleration.max(-state.seat_acceleration);
        self.last_state = Some(state);
    }

    fn resend(&mut self) {
        if let Some(s) = &self.last_state {
            tracing::debug!("no answer to state {} yet: re-sending it", s.seq);
            let _ = self.publishers.state.publish(s.clone());
        }
    }

    fn read(&mut self, deadline: Option<Instant>) -> Option<(Command, Instant)> {
        let (cmd, at) = self.reader.next(deadline)?;
        self.record(|n| &n.commands, &cmd, self.now);
        Some((Command { state_seq: cmd.state_seq, yield_force: cmd.yield_force, desired_force: cmd.desired_force }, at))
    }

    fn after_period(&mut self, sim: &seat_sim::Simulation) {
        if let Some(e) = self.events.as_mut() {
            (e.sim_time, e.finished) = (sim.time(), sim.is_finished());
        }
        if let Some(run) = self.run.as_mut() {
            if let Some(daq) = run.daq.as_mut() {
                daq.after_period(sim);
            }
            run.recorder.after_period(sim);
        }
    }

    fn clock_started(&mut self, answered_in: Option<std::time::Duration>) {
        // The machine-readable form of the notice: tests and lab scripts wait on the event.
        let event = serde_json::json!({
            "event": "clock_started", "state_0_answered": answered_in.is_some(),
            "answered_in_s": answered_in.map(|d| d.as_secs_f64()),
        });
        println!("{event}");
        self.events = Some(ProgressEvents { clock_start: Instant::now(), sim_time: 0.0, finished: false, next: PROGRESS_EVENT_PERIOD });
    }

    fn progress(&mut self, counters: &Counters, in_fallback: bool) {
        let mut counters = *counters;
        // Counted by the reader thread as they come (the loop's copy is filled at the end).
        counters.commands_foreign = self.reader.admitter().rejected();
        let stroke = self.last_state.as_ref().map_or(0.0, |s| s.seat_position - s.floor_position);
        let peak_seat_deceleration = self.peak_seat_deceleration;
        *self.progress.lock().unwrap() = Some(RunProgress { counters, in_fallback, sim_time: self.now, stroke, peak_seat_deceleration });
        // Real time, every PROGRESS_EVENT_PERIOD of sim time and after the last period: the
        // counters so far, and the sim time reached against the wall clock since the clock
        // started (the tick grid keeps them within a period; a drifting loop shows here).
        if let Some(e) = self.events.as_mut().filter(|e| e.finished || e.sim_time >= e.next - 1e-9) {
            let wall = e.clock_start.elapsed().as_secs_f64();
            e.next = ((e.sim_time + 1e-9) / PROGRESS_EVENT_PERIOD).floor() * PROGRESS_EVENT_PERIOD + PROGRESS_EVENT_PERIOD;
            let event = serde_json::json!({
                "event": "progress", "sim_time_s": e.sim_time, "wall_time_s": wall,
                "in_fallback": in_fallback, "counters": counters,
            });
            println!("{event}");
        }
    }

    fn undecodable(&self) -> u64 {
        self.reader.undecodable()
    }

    fn foreign(&self) -> u64 {
        self.reader.admitter().rejected()
    }

    fn notice(&mut self, level: Level, text: &str) {
        self.notices.send(level, text.to_string());
    }
}
