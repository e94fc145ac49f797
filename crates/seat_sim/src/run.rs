//! One run: the plant stepped one control period at a time with F0 held. Who chooses F0 (an
//! in-process law, a controller across DDS, a fixed current) is not this module's business.

use seat_config::{check_window, Config, ConfigError, Gravity, ModelConfig, PulseShape};
use seat_physics::{rk4_step_floors, rk4_step_with, Excitation, FloorMotion, Forces, Plant, State, Suspension};

use crate::history::{History, HistoryRow};
use crate::measures::RunMeasures;

/// Everything that defines a run besides the model parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    pub suspension: Suspension,
    pub excitation: Excitation,
    pub gravity: Gravity,
    /// Simulated time, s (rounded to whole control periods).
    pub duration: f64,
    /// RK4 step, s.
    pub time_step: f64,
    /// Control period: F0 is held this long, s (a whole multiple of `time_step`).
    pub control_period: f64,
    /// Samples before this time are not kept in the history, s (0: keep everything). The
    /// measures then cover only the recorded part.
    pub record_from: f64,
    /// Which history columns are kept.
    pub recording: Recording,
}

/// Which columns of the [`History`] a run fills.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Recording {
    /// Every column (crash runs: the measures and the CSV need them).
    Full,
    /// Only time, floor acceleration, the five accelerations and the stroke: all a
    /// transmissibility needs, at a fraction of the memory traffic. [`Simulation::finish`]
    /// needs `Full`.
    Accelerations,
    /// Nothing kept: each period's rows are handed out ([`Simulation::streamed_rows`]) and the
    /// measures computed as they come ([`crate::MeasureStream`]), so memory stays flat however
    /// long the run (the node's real-time runs, streamed to their CSV).
    Stream,
    /// Only the measures, computed as the steps come: no history, no rows handed out (the
    /// studies that return measures alone: the sweep, the comparison, the bound). The same
    /// measures as `Full` and `Stream`, bit for bit.
    Measures,
    /// Only the steady-state figures of a vibration run ([`crate::RmsStream`]: the
    /// acceleration rms of the floor and every body, the stroke's extremes), computed as the
    /// steps come: the numbers `injury::rms_over` gives on an `Accelerations` history, bit for
    /// bit, without the history.
    Rms,
}

impl RunSpec {
    /// The crash: a pulse of sink rate v0 and duration t_s in the scenario's shape (the paper's
    /// half-sine of Eq. 8 by default), gravity and run length from the scenario's crash, step and
    /// period from the numerics.
    pub fn crash(cfg: &Config, suspension: Suspension, sink_rate: f64, duration: f64) -> Self {
        let excitation = match cfg.scenario.crash.pulse_shape {
            PulseShape::HalfSine => Excitation::HalfSine { sink_rate, duration },
            PulseShape::Triangle => Excitation::Triangle { sink_rate, duration },
        };
        RunSpec {
            suspension,
            excitation,
            gravity: cfg.scenario.crash.gravity,
            duration: cfg.scenario.crash.run_duration,
            time_step: cfg.numerics.time_step,
            control_period: cfg.numerics.control_period,
            record_from: 0.0,
            recording: Recording::Full,
        }
    }

    /// Sinusoidal vibration z0 = A sin(2πft) from rest: settle, then `measure_cycles` cycles.
    pub fn vibration(cfg: &Config, suspension: Suspension, frequency: f64) -> Self {
        let v = &cfg.scenario.vibration;
        let step = cfg.numerics.vibration_time_step;
        let (settle, total) = vibration_window(cfg, frequency);
        RunSpec {
            suspension,
            excitation: Excitation::Sinusoid { amplitude: v.amplitude, frequency },
            gravity: v.gravity,
            duration: total,
            time_step: step,
            control_period: cfg.numerics.control_period.max(step),
            // Only the steady state is measured; not storing the transient saves most of the
            // memory traffic of a long low-frequency run.
            record_from: settle - 0.5 * step,
            recording: Recording::Accelerations,
        }
    }

    /// Where a vibration run's measurement is split in two halves (the spread between them says
    /// whether the steady state has settled): the middle of [record_from, duration], which is a
    /// quarter step before the measured window's middle (record_from is half a step early), so
    /// the first sample at or after it is the one nearest the middle.
    pub fn measure_midpoint(&self) -> f64 {
        0.5 * (self.record_from + self.duration)
    }
}

/// (start of the measured steady state, end of the run) for a vibration run, s: the settle time
/// rounded up to whole cycles (at least two), then `measure_cycles` whole cycles.
pub fn vibration_window(cfg: &Config, frequency: f64) -> (f64, f64) {
    let v = &cfg.scenario.vibration;
    let period = 1.0 / frequency;
    let settle_cycles = (v.settle_time / period).ceil().max(2.0);
    let settle = settle_cycles * period;
    (settle, settle + v.measure_cycles as f64 * period)
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RunError {
    /// The run's window (length, step, period) does not fit together.
    #[error("run: {0}")]
    Window(#[from] ConfigError),
    #[error("yield force {0} N must be finite and >= 0")]
    YieldForce(f64),
    #[error("controller: {0}")]
    Control(String),
}

/// What a controller sees at the start of control period `seq`: the motion of the floor and the
/// seat (the SeatState message without its accelerations, which [`Simulation::accelerations`]
/// gives when wanted).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatSample {
    pub seq: u64,
    /// s.
    pub time: f64,
    pub floor: FloorMotion,
    /// z1 from the start position, m.
    pub seat_position: f64,
    /// ż1, m/s.
    pub seat_velocity: f64,
}

/// A run in progress.
#[derive(Debug, Clone)]
pub struct Simulation {
    spec: RunSpec,
    plant: Plant,
    y: State,
    start: [f64; 5],
    /// Index of the control period about to start.
    k: u64,
    periods: u64,
    steps_per_period: u64,
    f0: f64,
    desired: f64,
    /// Samples before this time are not recorded (a vibration run's start transient).
    record_from: f64,
    /// The floor motion at `time()`, kept from the last step (the excitation is evaluated
    /// once per instant, not again by every reader).
    floor_now: FloorMotion,
    history: History,
    /// History length when the last `advance` began: its rows follow (instruments read them).
    period_first_row: usize,
    /// [`Recording::Stream`]: the last `advance`'s rows and the running measures.
    stream_rows: Vec<HistoryRow>,
    stream: Option<crate::MeasureStream>,
    /// [`Recording::Rms`]: the running steady-state figures.
    rms: Option<crate::RmsStream>,
    /// The floor at every step and half step, computed once for runs sharing it.
    floor_steps: Option<std::sync::Arc<FloorSteps>>,
}

/// The floor motion of a run at every physics step and half step (what each RK4 step
/// evaluates), computed once for runs that share the excitation and the time grid (a vibration
/// study's suspensions at one frequency): the same values, bit for bit, as evaluating the
/// excitation at those instants.
#[derive(Debug, Clone, PartialEq)]
pub struct FloorSteps {
    excitation: Excitation,
    time_step: f64,
    /// [at(k·dt), at(k·dt + dt/2)] for k = 0..=steps.
    motion: Vec<[FloorMotion; 2]>,
}

impl FloorSteps {
    /// Whether these are the floor steps of `spec`'s runs.
    fn fits(&self, spec: &RunSpec) -> bool {
        self.excitation == spec.excitation && self.time_step == spec.time_step
    }
}

/// The plant at one recorded physics step, as instruments on it would see it (paper signs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSample {
    /// Physics step index (time = step * time_step).
    pub step: u64,
    pub time: f64,
    /// z̈0, m/s².
    pub floor_acceleration: f64,
    /// z̈1..z̈5, m/s².
    pub accelerations: [f64; 5],
    /// z1 - z0 as the seat sits (rest stroke included), m.
    pub stroke: f64,
}

impl Simulation {
    pub fn new(cfg: &ModelConfig, spec: RunSpec) -> Result<Self, RunError> {
        check_window(("duration", spec.duration), ("time_step", spec.time_step), ("control_period", spec.control_period))?;
        let steps_per_period = (spec.control_period / spec.time_step).round() as u64;
        let period = steps_per_period as f64 * spec.time_step;
        let periods = (spec.duration / period).round().max(1.0) as u64;
        let plant = Plant::new(cfg, spec.suspension, spec.gravity);
        let y = plant.initial_state(spec.excitation.initial_velocity());
        let start = [y[0], y[1], y[2], y[3], y[4]];
        let f0 = match spec.suspension {
            Suspension::Hydraulic => 0.0,
            Suspension::PassiveMr => cfg.mr_damper.passive_yield_force,
            // u_pf(0) = 0 (Eq. 32) until the first command.
            Suspension::SemiActive => 0.0,
        };
        let record_from = spec.record_from;
        let recorded = ((spec.duration - record_from.max(0.0)) / spec.time_step).max(0.0);
        let n = (recorded as usize).min((periods * steps_per_period) as usize) + 1;
        let floor_now = spec.excitation.at(0.0);
        let streamed = matches!(spec.recording, Recording::Stream | Recording::Measures);
        let stream = streamed.then(|| crate::MeasureStream::new(cfg, &plant));
        let rms = (spec.recording == Recording::Rms)
            .then(|| crate::RmsStream::with_rest_stroke(plant.rest_stroke()).split_at(spec.measure_midpoint()));
        let streamed = streamed || rms.is_some();
        Ok(Simulation {
            spec,
            plant,
            y,
            start,
            k: 0,
            periods,
            steps_per_period,
            f0,
            desired: f0,
            record_from,
            floor_now,
            history: History::with_capacity(if streamed { 0 } else { n }),
            period_first_row: 0,
            stream_rows: Vec::new(),
            stream,
            rms,
            floor_steps: None,
        })
    }

    pub fn spec(&self) -> &RunSpec {
        &self.spec
    }

    /// The floor motion at every step and half step of this run, for [`Self::use_floor_steps`]
    /// of the runs that share its excitation and time grid.
    pub fn floor_steps(&self) -> FloorSteps {
        let steps = self.periods * self.steps_per_period;
        let (ex, dt) = (&self.spec.excitation, self.spec.time_step);
        let motion = (0..=steps)
            .map(|k| {
                let t = self.time_at(k);
                [ex.at(t), ex.at(t + 0.5 * dt)]
            })
            .collect();
        FloorSteps { excitation: ex.clone(), time_step: dt, motion }
    }

    /// Reads the floor from `steps` instead of evaluating the excitation (the same values);
    /// ignored unless they were made for this run's excitation and time step.
    pub fn use_floor_steps(&mut self, steps: std::sync::Arc<FloorSteps>) {
        if steps.fits(&self.spec) {
            self.floor_steps = Some(steps);
        }
    }

    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// Number of control periods in the run.
    pub fn periods(&self) -> u64 {
        self.periods
    }

    pub fn is_finished(&self) -> bool {
        self.k >= self.periods
    }

    /// Time at step index i (computed, not accumulated, so every run sees identical instants).
    #[inline]
    fn time_at(&self, step: u64) -> f64 {
        step as f64 * self.spec.time_step
    }

    /// Time at the start of the next control period, s.
    pub fn time(&self) -> f64 {
        self.time_at(self.k * self.steps_per_period)
    }

    /// The yield-force magnitude the suspension applies when no controller is involved (passive
    /// seats) — what `advance` should be given for them.
    pub fn passive_yield_force(&self) -> f64 {
        self.f0
    }

    /// z̈1..z̈5 now, with the F0 currently held (the BodyAccelerations topic).
    pub fn accelerations(&self) -> [f64; 5] {
        self.plant.accelerations_from(&self.plant.forces(&self.floor_now, &self.y, self.f0))
    }

    /// The sample a controller (or the SeatState topic) sees now.
    pub fn sample_now(&self) -> SeatSample {
        SeatSample {
            seq: self.k,
            time: self.time(),
            floor: self.floor_now,
            seat_position: self.y[0] - self.start[0],
            seat_velocity: self.y[5],
        }
    }

    /// Forces and accelerations at (t, y) with the held F0; records them unless `t` is before
    /// `record_from`. Returns the accelerations (the RK4 step's k1).
    fn sample(&mut self, t: f64, floor: &FloorMotion) -> [f64; 5] {
        let f = self.plant.forces(floor, &self.y, self.f0);
        let a = self.plant.accelerations_from(&f);
        if t >= self.record_from {
            self.record(t, floor, &f, &a);
        }
        a
    }

    fn record(&mut self, t: f64, floor: &FloorMotion, f: &Forces, a: &[f64; 5]) {
        if let Some(r) = self.rms.as_mut() {
            r.push(t, floor.acceleration, a, self.y[0] - floor.position);
            return;
        }
        if let Some(m) = self.stream.as_mut() {
            let (y, s) = (&self.y, &self.start);
            let row = HistoryRow {
                time_s: t,
                floor_position_m: floor.position,
                floor_velocity_m_s: floor.velocity,
                floor_acceleration_m_s2: floor.acceleration,
                seat_position_m: y[0] - s[0],
                pelvis_position_m: y[1] - s[1],
                upper_torso_position_m: y[2] - s[2],
                viscera_position_m: y[3] - s[3],
                head_position_m: y[4] - s[4],
                seat_velocity_m_s: y[5],
                pelvis_velocity_m_s: y[6],
                upper_torso_velocity_m_s: y[7],
                viscera_velocity_m_s: y[8],
                head_velocity_m_s: y[9],
                seat_acceleration_m_s2: a[0],
                pelvis_acceleration_m_s2: a[1],
                upper_torso_acceleration_m_s2: a[2],
                viscera_acceleration_m_s2: a[3],
                head_acceleration_m_s2: a[4],
                stroke_m: y[0] - floor.position,
                yield_force_command_n: self.f0,
                desired_force_n: self.desired,
                damper_yield_force_n: f.yield_force,
                end_stop_force_n: f.end_stop,
                neck_compression_m: y[4] - y[2],
                lumbar_load_n: f.spine,
            };
            m.push(&row);
            if self.spec.recording == Recording::Stream {
                self.stream_rows.push(row);
            }
            return;
        }
        let h = &mut self.history;
        if self.spec.recording == Recording::Accelerations {
            h.time.push(t);
            h.floor_acceleration.push(floor.acceleration);
            for (col, ai) in h.acceleration.iter_mut().zip(a) {
                col.push(*ai);
            }
            h.stroke.push(self.y[0] - floor.position);
            return;
        }
        h.time.push(t);
        h.floor_position.push(floor.position);
        h.floor_velocity.push(floor.velocity);
        h.floor_acceleration.push(floor.acceleration);
        // One index over five parallel columns and the state vector's two halves.
        #[allow(clippy::needless_range_loop)]
        for i in 0..5 {
            h.position[i].push(self.y[i] - self.start[i]);
            h.velocity[i].push(self.y[5 + i]);
            h.acceleration[i].push(a[i]);
        }
        h.stroke.push(self.y[0] - floor.position);
        h.yield_force_command.push(self.f0);
        h.desired_force.push(self.desired);
        h.damper_yield_force.push(f.yield_force);
        h.end_stop_force.push(f.end_stop);
        h.neck_compression.push(self.y[4] - self.y[2]);
        h.lumbar_load.push(f.spine);
    }

    /// Integrates one control period with F0 = `yield_force` held; `desired_force` is only
    /// recorded (the unfiltered u_p, for Fig. 4f).
    pub fn advance(&mut self, yield_force: f64, desired_force: f64) -> Result<(), RunError> {
        self.advance_with_changes(&[ForceChange { step: 0, yield_force, desired_force }])
    }

    /// Physics steps in one control period.
    pub fn steps_per_period(&self) -> u64 {
        self.steps_per_period
    }

    /// Index of the physics step about to be integrated (the run's whole-step clock).
    pub fn step_index(&self) -> u64 {
        self.k * self.steps_per_period
    }

    /// Integrates one control period in which F0 changes at the given steps of the period (a
    /// command taking effect when it arrived, not at the period's start): before step `c.step`
    /// of each change, F0 = `c.yield_force`. Until the first change the F0 held so far stays.
    /// `changes` must be sorted by step; steps past the period are ignored.
    pub fn advance_with_changes(&mut self, changes: &[ForceChange]) -> Result<(), RunError> {
        if let Some(c) = changes.iter().find(|c| !(c.yield_force.is_finite() && c.yield_force >= 0.0)) {
            return Err(RunError::YieldForce(c.yield_force));
        }
        if self.is_finished() {
            return Ok(());
        }
        let first = self.k * self.steps_per_period;
        let dt = self.spec.time_step;
        let mut floor = self.floor_now;
        self.period_first_row = self.history.len();
        self.stream_rows.clear();
        let mut next_change = changes.iter().peekable();
        for j in 0..self.steps_per_period {
            while let Some(c) = next_change.next_if(|c| c.step <= j) {
                self.f0 = c.yield_force;
                self.desired = c.desired_force;
            }
            let t = self.time_at(first + j);
            let a = self.sample(t, &floor);
            let k1 = Plant::derivative_from(&self.y, &a);
            let k = (first + j) as usize;
            let shared = self.floor_steps.as_ref().and_then(|s| Some((s.motion.get(k)?[1], s.motion.get(k + 1)?[0])));
            let next = match shared {
                Some((mid, next)) => {
                    self.y = rk4_step_floors(&self.plant, &self.y, dt, self.f0, &k1, &mid, &next);
                    next
                }
                None => {
                    let next = self.spec.excitation.at(self.time_at(first + j + 1));
                    self.y = rk4_step_with(&self.plant, &self.spec.excitation, t, &self.y, dt, self.f0, &k1, &next);
                    next
                }
            };
            floor = next;
        }
        self.k += 1;
        self.floor_now = floor;
        if self.is_finished() {
            let t = self.time_at(self.k * self.steps_per_period);
            self.sample(t, &floor);
        }
        Ok(())
    }

    pub fn history(&self) -> &History {
        &self.history
    }

    /// [`Recording::Rms`]: the steady-state figures so far (None otherwise).
    pub fn rms_stream(&self) -> Option<&crate::RmsStream> {
        self.rms.as_ref()
    }

    /// [`Recording::Stream`] / [`Recording::Measures`]: the measures so far (None otherwise).
    pub fn measure_stream(&self) -> Option<&crate::MeasureStream> {
        self.stream.as_ref()
    }

    /// [`Recording::Stream`]: the rows the last `advance` recorded (empty otherwise).
    pub fn streamed_rows(&self) -> &[HistoryRow] {
        &self.stream_rows
    }

    /// The instants the last `advance` recorded, in order (the period's steps, and the final
    /// instant after the last period), read back from its rows in whichever recording the run
    /// keeps (none before `record_from`).
    pub fn last_period(&self) -> impl Iterator<Item = StepSample> + '_ {
        let dt = self.spec.time_step;
        let h = &self.history;
        let kept = (self.period_first_row..h.len()).map(move |i| StepSample {
            step: (h.time[i] / dt).round() as u64,
            time: h.time[i],
            floor_acceleration: h.floor_acceleration[i],
            accelerations: std::array::from_fn(|k| h.acceleration[k][i]),
            stroke: h.stroke[i],
        });
        let streamed = self.stream_rows.iter().map(move |r| StepSample {
            step: (r.time_s / dt).round() as u64,
            time: r.time_s,
            floor_acceleration: r.floor_acceleration_m_s2,
            accelerations: [
                r.seat_acceleration_m_s2,
                r.pelvis_acceleration_m_s2,
                r.upper_torso_acceleration_m_s2,
                r.viscera_acceleration_m_s2,
                r.head_acceleration_m_s2,
            ],
            stroke: r.stroke_m,
        });
        kept.chain(streamed)
    }

    /// Ends the run and computes its measures (needs [`Recording::Full`], `Stream` or
    /// `Measures`).
    pub fn finish(self, cfg: &ModelConfig) -> RunResult {
        let measures = match (&self.stream, self.spec.recording) {
            (Some(m), _) => m.measures(),
            (None, Recording::Full) => RunMeasures::from_history(cfg, &self.plant, &self.history),
            (None, _) => panic!("Simulation::finish needs a full or streamed recording"),
        };
        let rest_stroke = self.plant.rest_stroke();
        RunResult { suspension: self.spec.suspension, spec: self.spec, history: self.history, measures, rest_stroke }
    }
}

/// A change of the held yield force at physics step `step` of a control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceChange {
    pub step: u64,
    /// F0 from that step on, N.
    pub yield_force: f64,
    /// u_p recorded with it, N.
    pub desired_force: f64,
}

/// Commands in flight between a controller and the damper: each takes effect at a physics step
/// of the run (the step of the state it answers plus the transport delay, measured or injected).
#[derive(Debug, Clone, Default)]
pub struct DelayLine {
    /// (run step at which it takes effect, F0, u_p), in order of that step.
    pending: std::collections::VecDeque<(u64, f64, f64)>,
}

impl DelayLine {
    /// A command taking effect at run step `at`.
    pub fn push(&mut self, at: u64, yield_force: f64, desired_force: f64) {
        let i = self.pending.partition_point(|(s, _, _)| *s <= at);
        self.pending.insert(i, (at, yield_force, desired_force));
    }

    /// Removes and returns the changes due before the end of the period starting at run step
    /// `first` and `steps` long, as steps of that period (an overdue one at step 0).
    pub fn take_period(&mut self, first: u64, steps: u64) -> Vec<ForceChange> {
        let mut out = Vec::new();
        self.take_period_into(first, steps, &mut out);
        out
    }

    /// [`DelayLine::take_period`] into `out` (cleared first): a loop that reuses one buffer
    /// allocates nothing per period.
    pub fn take_period_into(&mut self, first: u64, steps: u64, out: &mut Vec<ForceChange>) {
        out.clear();
        while let Some(&(at, yield_force, desired_force)) = self.pending.front() {
            if at >= first + steps {
                break;
            }
            self.pending.pop_front();
            out.push(ForceChange { step: at.saturating_sub(first), yield_force, desired_force });
        }
    }

    /// Forgets every command in flight (the fail-safe took over).
    pub fn clear(&mut self) {
        self.pending.clear();
    }
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub suspension: Suspension,
    pub spec: RunSpec,
    pub history: History,
    pub measures: RunMeasures,
    /// z1 - z0 at rest (non-zero under static gravity), m.
    pub rest_stroke: f64,
}
