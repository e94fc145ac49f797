//! The report of one plant run: written by seat_plant_node (stdout line and
//! `<suspension>_report.json`), read back by `seat-testbed report` and the tests. One type, so
//! writer and readers cannot disagree on a key.

use injury::{InjuryRow, Thresholds};
use seat_physics::Excitation;
use seat_sim::{RunMeasures, RunResult};
use serde::{Deserialize, Serialize};

use crate::supervisor::{Counters, FallbackTimes};
use crate::timing::Timing;
use crate::{Mode, Outcome};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// Always `report` (the stdout line's event tag).
    pub event: String,
    /// False in the placeholder written when a run starts ([`RunStarted`]): a file still saying
    /// so was left by a plant that stopped before the end of its run.
    #[serde(default = "yes")]
    pub complete: bool,
    /// `hydraulic`, `passive-mr` or `semi-active`.
    pub suspension: String,
    /// `lockstep` or `realtime`.
    pub mode: String,
    /// `crash`, `vibration` or `floor_csv`.
    pub scenario: String,
    /// v0 of a half-sine crash, m/s (null for other excitations).
    pub sink_rate: Option<f64>,
    /// t_s of a half-sine crash, s (null for other excitations).
    pub shock_duration: Option<f64>,
    pub control_period: f64,
    pub physics_step: f64,
    /// The same measures `seat-testbed shock --format json` gives per suspension.
    #[serde(flatten)]
    pub measures: RunMeasures,
    pub injury: Vec<InjuryRow>,
    pub counters: Counters,
    pub fallback_active_at_end: bool,
    /// Stopped early by SIGINT/SIGTERM.
    pub interrupted: bool,
    pub fallback_times: FallbackTimes,
    pub wall_time_s: f64,
    /// Sim time reached, s.
    pub sim_time_s: f64,
    /// Every output file that could not be written, each with its path and the error.
    #[serde(default)]
    pub output_errors: Vec<String>,
    /// True when a measure came out non-finite (the run diverged): its numbers mean nothing.
    #[serde(default)]
    pub diverged: bool,
    /// The DDS peers as the plant's own endpoints saw them (filled by the node).
    #[serde(default)]
    pub peers: Peers,
    /// Round trips, the delay commands took effect with, tick lateness (wall clock).
    #[serde(default)]
    pub timing: Timing,
    /// Why a completed run still failed (the plant exits 1 with `exit_after_run`): its controller
    /// never answered, or too many of its periods ran on the fail-safe. Empty when it did not.
    #[serde(default)]
    pub problems: Vec<String>,
}

/// Self-supervision of the plant's DDS: how many endpoints its command reader and state writer
/// were matched with, when the run started and when it ended, and when the controller went
/// away (no command publisher matched) or came back during the run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Peers {
    pub command_publishers_at_start: u64,
    pub command_publishers_at_end: u64,
    pub state_subscribers_at_start: u64,
    pub state_subscribers_at_end: u64,
    /// Wall-clock times from the start of the run, s, at which no command publisher was matched.
    pub controller_lost_at_s: Vec<f64>,
    /// ... and at which one was matched again.
    pub controller_back_at_s: Vec<f64>,
    /// Every incompatible-QoS match of the plant's endpoints so far (topic, policy, both values):
    /// a peer that matched nothing because of its QoS.
    #[serde(default)]
    pub incompatible_qos: Vec<String>,
    /// Every writer of `seat/yield_force_command` heard from in the run: the one the plant was
    /// bound to, and every other (its commands rejected and counted, never applied).
    #[serde(default)]
    pub command_writers: Vec<crate::WriterSeen>,
    /// Datagrams and submessages dropped on arrival because their writer had been rejected and
    /// ignored (a flood costs receiving them, nothing more).
    #[serde(default)]
    pub ignored_messages: u64,
}

fn yes() -> bool {
    true
}

/// What `<suspension>_report.json` holds while a run is going (replaced by the [`RunReport`] at
/// its end), so that a killed plant leaves a file that says it is incomplete.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunStarted {
    pub event: String,
    pub complete: bool,
    pub suspension: String,
    pub mode: String,
    pub scenario: String,
    pub control_period: f64,
    pub physics_step: f64,
}

impl RunStarted {
    pub fn new(suspension: &str, mode: Mode, scenario: &str, control_period: f64, physics_step: f64) -> Self {
        RunStarted {
            event: "report".into(),
            complete: false,
            suspension: suspension.into(),
            mode: mode.name().into(),
            scenario: scenario.into(),
            control_period,
            physics_step,
        }
    }
}

/// What the report says besides the run itself.
pub struct RunInfo<'a> {
    pub mode: Mode,
    pub scenario: &'a str,
    pub wall_time_s: f64,
}

impl RunReport {
    /// The report of a finished run (`result` is `outcome.sim` finished).
    pub fn new(info: &RunInfo, outcome: &OutcomeSummary, result: &RunResult) -> Self {
        let (sink_rate, shock_duration) = match result.spec.excitation {
            Excitation::HalfSine { sink_rate, duration } | Excitation::Triangle { sink_rate, duration } => {
                (Some(sink_rate), Some(duration))
            }
            _ => (None, None),
        };
        let m = result.measures;
        RunReport {
            event: "report".into(),
            complete: true,
            suspension: result.suspension.name().into(),
            mode: info.mode.name().into(),
            scenario: info.scenario.into(),
            sink_rate,
            shock_duration,
            control_period: result.spec.control_period,
            physics_step: result.spec.time_step,
            measures: m,
            injury: m.injury(&Thresholds::default()),
            counters: outcome.counters,
            fallback_active_at_end: outcome.fallback_active_at_end,
            interrupted: outcome.interrupted,
            fallback_times: outcome.fallback_times.clone(),
            wall_time_s: info.wall_time_s,
            sim_time_s: outcome.sim_time_s,
            output_errors: Vec::new(),
            diverged: !m.is_finite(),
            peers: Peers::default(),
            timing: outcome.timing.clone(),
            problems: Vec::new(),
        }
    }
}

/// What an [`Outcome`] says of the loop, kept when its simulation is finished into a result.
#[derive(Debug, Clone)]
pub struct OutcomeSummary {
    pub timing: Timing,
    pub counters: Counters,
    pub fallback_active_at_end: bool,
    pub interrupted: bool,
    pub fallback_times: FallbackTimes,
    pub sim_time_s: f64,
}

impl Outcome {
    /// The loop's summary and the finished run with its measures.
    pub fn finish(self, model: &seat_config::ModelConfig) -> (OutcomeSummary, RunResult) {
        let summary = OutcomeSummary {
            timing: self.timing.summary(),
            counters: self.supervisor.counters,
            fallback_active_at_end: self.supervisor.in_fallback(),
            interrupted: self.interrupted,
            fallback_times: self.supervisor.fallback_times.clone(),
            sim_time_s: self.sim.time(),
        };
        (summary, self.sim.finish(model))
    }
}
