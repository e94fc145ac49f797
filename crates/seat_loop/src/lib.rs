//! The plant's side of the control loop, DDS-free: how a run is paced ([`lockstep`] or
//! [`realtime`]), which yield-force commands are applied and when the seat falls back to passive
//! damping ([`Supervisor`]), and what a run reports ([`RunReport`]).
//!
//! The loops talk to the controller only through a [`CommandLink`] (ros2_control's read/write
//! seam): seat_plant_node implements it over DDS, [`MemoryLink`] in memory, so both timing modes
//! are tested without DDS and the DDS tests only prove the wire.

pub mod clock;
mod link;
mod lockstep;
mod realtime;
mod report;
pub mod rt;
mod supervisor;
mod timing;
pub mod writer_binding;

pub use link::{Command, CommandLink, Level, MemoryLink};
pub use lockstep::{lockstep, OWN_STALL};
pub use realtime::realtime;
pub use report::{OutcomeSummary, Peers, RunInfo, RunReport, RunStarted};
pub use supervisor::{Counters, FallbackEvent, FallbackTimes, Offer, Supervisor};
pub use timing::{Stats, Timing, TimingLog};
pub use writer_binding::{Admission, WriterBinding, WriterSeen};

use std::sync::atomic::AtomicBool;

use seat_config::ModelConfig;
use seat_sim::{RunError, RunSpec, Simulation};

/// How sim time is paced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Deterministic sim time: send state k, wait for its command, integrate, repeat.
    Lockstep,
    /// A wall-clock loop at the control period, applying the newest command.
    Realtime,
}

impl seat_config::Choice for Mode {
    const ALL: &'static [Self] = &[Mode::Lockstep, Mode::Realtime];
    fn name(self) -> &'static str {
        match self {
            Mode::Lockstep => "lockstep",
            Mode::Realtime => "realtime",
        }
    }
}
seat_config::choice_from_str!(Mode);

impl Mode {
    pub fn name(self) -> &'static str {
        seat_config::Choice::name(self)
    }

    pub fn from_name(s: &str) -> Option<Self> {
        s.parse().ok()
    }
}

/// How the loop waits and when it fails safe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSettings {
    pub mode: Mode,
    /// Lockstep: how long to wait for the answer to one state (wall clock; sim time is frozen
    /// meanwhile) before counting it missing and falling back, s. Real time: the start-up
    /// handshake's bound.
    pub lockstep_timeout: f64,
    /// Real time: fall back when no valid command came for this long (wall clock), s.
    pub command_timeout: f64,
    /// F0 applied while on the fail-safe, N (0: an MR damper with no current).
    pub fallback_yield_force: f64,
    /// Lockstep: a transport delay injected into the physics, s: the command answering state k
    /// takes effect this long after t_k (rounded up to a physics step), as a measured real-time
    /// delay does, but reproducibly. 0: at t_k (the offline engine's zero-order hold).
    pub command_delay: f64,
}

/// How a run ended.
pub struct Outcome {
    pub sim: Simulation,
    pub supervisor: Supervisor,
    /// Stopped early (SIGINT/SIGTERM).
    pub interrupted: bool,
    pub timing: TimingLog,
}

/// Runs `spec` to its end (or until `stop`) in the mode of `settings`.
pub fn run(
    model: &ModelConfig,
    spec: RunSpec,
    settings: &LoopSettings,
    link: &mut dyn CommandLink,
    stop: &AtomicBool,
) -> Result<Outcome, RunError> {
    run_on(model, spec, settings, link, stop, &clock::WallClock)
}

/// [`run`] with a real-time run paced by `clock` (a test's [`clock::ManualClock`]).
pub fn run_on(
    model: &ModelConfig,
    spec: RunSpec,
    settings: &LoopSettings,
    link: &mut dyn CommandLink,
    stop: &AtomicBool,
    clock: &dyn clock::Clock,
) -> Result<Outcome, RunError> {
    let sim = Simulation::new(model, spec)?;
    let supervisor = Supervisor::new(model.mr_damper.max_yield_force, settings.fallback_yield_force);
    match settings.mode {
        Mode::Lockstep => lockstep(sim, supervisor, settings, link, stop),
        Mode::Realtime => realtime(sim, supervisor, settings, link, stop, clock),
    }
}

/// Physics steps of a delay `d` s at step `dt` s: rounded up (a command takes effect at the step
/// after it arrived), a hair of float noise aside.
pub fn delay_steps(d: f64, dt: f64) -> u64 {
    (d / dt - 1e-9).ceil().max(0.0) as u64
}

/// Sends the current sample and counts it.
fn send_sample(sim: &Simulation, sup: &mut Supervisor, link: &mut dyn CommandLink) -> seat_sim::SeatSample {
    let sample = sim.sample_now();
    link.write(&sample, &sim.accelerations());
    sup.counters.states_published += 1;
    sample
}
