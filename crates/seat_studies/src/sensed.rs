//! The closed loop through a rig's instruments: the plant's truth goes through the simulated DAQ
//! (`seat_sensors`), the estimator (`seat_estimator`) rebuilds the law's inputs, the controller
//! answers the estimate. Against the ideal loop (the controller reading the state itself) this
//! says what the sensing costs, and [`sensing_study`] where the semi-active seat stops beating
//! the passive MR one as the instruments get worse.

use seat_config::{Config, ModelConfig, Sensors};
use seat_estimator::{Estimate, Estimator, Reading};
use seat_physics::FloorMotion;
use seat_sensors::{ChannelId, Daq, SensorSample, Truth};
use seat_sim::{DelayLine, ForceChange, RunError, RunMeasures, RunSpec, SeatSample, Simulation};
use serde::Serialize;

use crate::closed_loop::{closed_loop, RclfController, SeatController};

/// The estimator's error against the plant's truth at the control instants.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct EstimateErrors {
    /// ż1, m/s.
    pub seat_velocity_rms: f64,
    pub seat_velocity_max: f64,
    /// z1 - z0, m.
    pub stroke_rms: f64,
    pub stroke_max: f64,
    /// ż0, m/s.
    pub floor_velocity_rms: f64,
    pub floor_velocity_max: f64,
}

/// Running sums behind [`EstimateErrors`].
#[derive(Default)]
struct ErrorSums {
    n: f64,
    sq: [f64; 3],
    max: [f64; 3],
}

impl ErrorSums {
    fn add(&mut self, e: &Estimate, truth: &SeatSample) {
        let d = [
            e.seat_velocity - truth.seat_velocity,
            (e.seat_position - e.floor_position) - (truth.seat_position - truth.floor.position),
            e.floor_velocity - truth.floor.velocity,
        ];
        self.n += 1.0;
        for (i, d) in d.iter().enumerate() {
            self.sq[i] += d * d;
            self.max[i] = self.max[i].max(d.abs());
        }
    }

    fn finish(&self) -> EstimateErrors {
        let rms = |i: usize| if self.n > 0.0 { (self.sq[i] / self.n).sqrt() } else { 0.0 };
        EstimateErrors {
            seat_velocity_rms: rms(0),
            seat_velocity_max: self.max[0],
            stroke_rms: rms(1),
            stroke_max: self.max[1],
            floor_velocity_rms: rms(2),
            floor_velocity_max: self.max[2],
        }
    }
}

/// A sensor sample as the estimator takes it.
pub fn reading(s: &SensorSample) -> Reading {
    match s.channel {
        ChannelId::FloorAccelerometer => Reading::FloorAcceleration(s.value),
        ChannelId::SeatAccelerometer => Reading::SeatAcceleration(s.value),
        ChannelId::Stroke => Reading::Stroke(s.value),
    }
}

/// The sample the law sees: the estimate in SeatState's shape.
pub fn estimated_sample(seq: u64, e: &Estimate) -> SeatSample {
    SeatSample {
        seq,
        time: e.time,
        floor: FloorMotion { position: e.floor_position, velocity: e.floor_velocity, acceleration: e.floor_acceleration },
        seat_position: e.seat_position,
        seat_velocity: e.seat_velocity,
    }
}

/// The plant's truth for the instruments at one instant.
pub fn truth(s: &seat_sim::StepSample) -> Truth {
    Truth { floor_acceleration: s.floor_acceleration, seat_acceleration: s.accelerations[0], stroke: s.stroke }
}

/// A finished sensed run.
pub struct SensedRun {
    pub simulation: Simulation,
    pub errors: EstimateErrors,
    pub counters: seat_estimator::Counters,
}

/// Steps a semi-active `spec` with `controller` answering the estimate built from `sensors`
/// (a crash run: the DAQ's pre-trigger record shows the seat at its sink rate, t = 0 at impact).
pub fn sensed_loop(
    model: &ModelConfig,
    spec: RunSpec,
    sensors: &Sensors,
    controller: &mut dyn SeatController,
) -> Result<SensedRun, RunError> {
    let mut sim = Simulation::new(model, spec)?;
    let v0 = sim.sample_now().floor.velocity;
    let mut daq = Daq::new(sensors, sim.spec().time_step, v0).map_err(|e| RunError::Control(e.to_string()))?;
    let mut est = Estimator::new(&sensors.estimator);
    est.set_impact_velocity(daq.impact_velocity());
    let rest = Truth { floor_acceleration: 0.0, seat_acceleration: 0.0, stroke: sim.plant().rest_stroke() };
    // Times as the node pair carries them (ROS stamps, whole ns), so a pair reading the sensor
    // topics reproduces this loop bit for bit.
    let stamp = sim_time::stamp_seconds;
    for s in daq.pre_trigger(&rest) {
        est.add(stamp(s.time), reading(&s));
    }
    let mut line = DelayLine::default();
    let mut errors = ErrorSums::default();
    while !sim.is_finished() {
        let now = sim.sample_now();
        for s in daq.available(now.time) {
            est.add(stamp(s.time), reading(&s));
        }
        let e = est.estimate(stamp(now.time)).ok_or_else(|| RunError::Control("estimator: no impact velocity".into()))?;
        errors.add(&e, &now);
        let first = sim.step_index();
        let (f0, desired) = controller.command(&estimated_sample(now.seq, &e))?;
        line.push(first, f0, desired);
        let changes: Vec<ForceChange> = line.take_period(first, sim.steps_per_period());
        sim.advance_with_changes(&changes)?;
        for s in sim.last_period() {
            daq.step(s.step, &truth(&s));
        }
    }
    Ok(SensedRun { simulation: sim, errors: errors.finish(), counters: est.counters() })
}

/// The measures a comparison reports, by name (SI; HIC15 is a number).
pub fn measure_list(m: &RunMeasures) -> [(&'static str, f64); 7] {
    [
        ("seat_peak_g", m.peaks.seat.decel_g),
        ("pelvis_kN", m.forces_kn.pelvis),
        ("upper_torso_compression_kN", m.forces_kn.upper_torso_compression),
        ("upper_torso_tension_kN", m.forces_kn.upper_torso_tension),
        ("viscera_kN", m.forces_kn.viscera),
        ("hic15", m.hic15),
        ("max_stroke_m", m.max_stroke_m),
    ]
}

/// One variant of the instruments against the ideal loop at the same control period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensingRow {
    /// What was changed from the default DAQ.
    pub variant: String,
    pub control_period_s: f64,
    /// Each measure: (name, sensed value, (sensed - ideal) / ideal; 0 where ideal is 0).
    pub measures: Vec<(String, f64, f64)>,
    /// Largest |relative difference| over the measures.
    pub worst_relative: f64,
    pub errors: EstimateErrors,
    /// Does it still beat the passive MR seat on the seat's peak deceleration and the pelvis load?
    pub beats_passive_mr: bool,
}

/// The variants of the sensing study: the default DAQ, then each imperfection made worse alone.
pub fn sensing_variants() -> Vec<(String, Sensors)> {
    let d = Sensors::default();
    let mut v = vec![("default DAQ".to_string(), d.clone())];
    let each = |f: &dyn Fn(&mut seat_config::Channel)| {
        let mut s = d.clone();
        for c in [&mut s.floor_accelerometer, &mut s.seat_accelerometer, &mut s.stroke] {
            f(c);
        }
        s
    };
    for k in [10.0, 100.0] {
        v.push((format!("noise x{k}"), each(&|c| c.noise_density *= k)));
    }
    for e in [0.02, 0.05] {
        let mut s = d.clone();
        s.floor_accelerometer.scale_error = e;
        s.seat_accelerometer.scale_error = -e;
        v.push((format!("accelerometer scale error +-{}%", e * 100.0), s));
    }
    {
        // Bias left in: no pre-trigger record to estimate it from.
        let mut s = d.clone();
        s.pre_trigger = 0.0;
        v.push(("bias 0.05 g, not estimated (no pre-trigger)".into(), s));
    }
    for ms in [1.0, 2.0, 5.0, 10.0, 20.0] {
        v.push((format!("latency {ms} ms"), each(&|c| c.latency = ms * 1e-3)));
    }
    for (rate, fc) in [(2_000.0, 400.0), (1_000.0, 200.0), (500.0, 100.0)] {
        v.push((
            format!("{rate} Hz, anti-alias {fc} Hz"),
            each(&|c| {
                c.rate = rate;
                c.antialias_cutoff = fc;
            }),
        ));
    }
    {
        let mut s = d.clone();
        s.impact_velocity.bias = 0.2;
        v.push(("light gate +0.2 m/s".into(), s));
    }
    v.push(("noise x1000".into(), each(&|c| c.noise_density *= 1000.0)));
    v
}

/// The sensing study at sink rate `v0` for each control period: every variant against the ideal
/// loop, and whether it still beats the passive MR seat.
pub fn sensing_study(cfg: &Config, v0: f64, control_periods: &[f64], variants: &[(String, Sensors)]) -> Result<Vec<SensingRow>, RunError> {
    use rayon::prelude::*;
    let duration = cfg.scenario.crash.duration;
    let passive = crate::offline_run(cfg, RunSpec::crash(cfg, seat_sim::Suspension::PassiveMr, v0, duration))?.measures;
    let jobs: Vec<(f64, &(String, Sensors))> = control_periods.iter().flat_map(|&p| variants.iter().map(move |v| (p, v))).collect();
    let ideal: Vec<RunMeasures> = control_periods
        .par_iter()
        .map(|&p| {
            let mut c = cfg.clone();
            c.numerics.control_period = p;
            let spec = RunSpec::crash(&c, seat_sim::Suspension::SemiActive, v0, duration);
            Ok(closed_loop(&c.model, spec, &mut RclfController::from_model(&c.model)?)?.finish(&c.model).measures)
        })
        .collect::<Result<_, RunError>>()?;
    jobs.par_iter()
        .map(|&(p, (name, sensors))| {
            let mut c = cfg.clone();
            c.numerics.control_period = p;
            let spec = RunSpec::crash(&c, seat_sim::Suspension::SemiActive, v0, duration);
            let run = sensed_loop(&c.model, spec, sensors, &mut RclfController::from_model(&c.model)?)?;
            let m = run.simulation.finish(&c.model).measures;
            let base = &ideal[control_periods.iter().position(|&q| q == p).expect("period listed")];
            let measures: Vec<(String, f64, f64)> = measure_list(&m)
                .iter()
                .zip(measure_list(base))
                .map(|(&(n, v), (_, b))| (n.to_string(), v, if b != 0.0 { (v - b) / b } else { 0.0 }))
                .collect();
            let worst_relative = measures.iter().map(|x| x.2.abs()).fold(0.0, f64::max);
            let beats_passive_mr = m.peaks.seat.decel_g < passive.peaks.seat.decel_g && m.forces_kn.pelvis < passive.forces_kn.pelvis;
            Ok(SensingRow { variant: name.clone(), control_period_s: p, measures, worst_relative, errors: run.errors, beats_passive_mr })
        })
        .collect()
}

/// One DAQ frame of a drop test as a lab's CSV export has it: specific forces in g (z up, +1 at
/// rest), stroke in mm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct DropFrame {
    pub time_s: f64,
    pub floor_g: f64,
    pub seat_g: f64,
    pub stroke_mm: f64,
}

impl DropFrame {
    /// The frame as the three DAQ samples it holds, in SI (specific force m/s², stroke m), each
    /// available when acquired (a recording has no latency left in it).
    pub fn samples(&self) -> [SensorSample; 3] {
        let g = seat_config::G;
        [
            (ChannelId::FloorAccelerometer, self.floor_g * g),
            (ChannelId::SeatAccelerometer, self.seat_g * g),
            (ChannelId::Stroke, self.stroke_mm * 1e-3),
        ]
        .map(|(channel, value)| SensorSample { channel, time: self.time_s, available: self.time_s, value })
    }

    /// Puts one DAQ sample in its column ([`Self::samples`] the other way).
    fn put(&mut self, s: &SensorSample) {
        match s.channel {
            ChannelId::FloorAccelerometer => self.floor_g = s.value / seat_config::G,
            ChannelId::SeatAccelerometer => self.seat_g = s.value / seat_config::G,
            ChannelId::Stroke => self.stroke_mm = s.value * 1e3,
        }
    }
}

/// A simulated drop test as raw DAQ channels.
#[derive(Debug, Clone, PartialEq)]
pub struct DropRecord {
    pub frames: Vec<DropFrame>,
    /// The light gate's reading, m/s, downward positive.
    pub impact_velocity: f64,
}

/// Runs `spec` (any suspension; the semi-active one with the paper's law on the true state) and
/// records what the DAQ `sensors` would have: every channel at one common rate, the pre-trigger
/// record first. The channels' rates must be equal (a frame holds one sample of each).
pub fn record_drop(cfg: &Config, spec: RunSpec, sensors: &Sensors) -> Result<DropRecord, RunError> {
    let rates = [sensors.floor_accelerometer.rate, sensors.seat_accelerometer.rate, sensors.stroke.rate];
    if rates.iter().any(|&r| r != rates[0]) {
        return Err(RunError::Control(format!(
            "sensors: a drop record needs one rate on every channel (floor {} Hz, seat {} Hz, stroke {} Hz)",
            rates[0], rates[1], rates[2]
        )));
    }
    let mut sim = Simulation::new(&cfg.model, spec)?;
    let mut daq = Daq::new(sensors, sim.spec().time_step, sim.sample_now().floor.velocity).map_err(|e| RunError::Control(e.to_string()))?;
    let mut samples = daq.pre_trigger(&Truth { floor_acceleration: 0.0, seat_acceleration: 0.0, stroke: sim.plant().rest_stroke() });
    let mut law = RclfController::from_model(&cfg.model)?;
    let controlled = sim.spec().suspension.is_controlled();
    while !sim.is_finished() {
        let (f0, desired) =
            if controlled { law.command(&sim.sample_now())? } else { (sim.passive_yield_force(), sim.passive_yield_force()) };
        sim.advance(f0, desired)?;
        for s in sim.last_period() {
            daq.step(s.step, &truth(&s));
        }
        samples.extend(daq.available(f64::INFINITY));
    }
    // Frames by acquisition time (the latency only delays availability).
    samples.sort_by(|a, b| a.time.total_cmp(&b.time));
    let mut frames: Vec<DropFrame> = Vec::new();
    for s in samples {
        if frames.last().is_none_or(|f| f.time_s != s.time) {
            frames.push(DropFrame { time_s: s.time, floor_g: f64::NAN, seat_g: f64::NAN, stroke_mm: f64::NAN });
        }
        frames.last_mut().expect("pushed").put(&s);
    }
    Ok(DropRecord { frames, impact_velocity: daq.impact_velocity() })
}

/// Replays a drop record through the estimator and the paper's law in open loop (commands
/// computed, not applied: the way a lab checks a controller on real data before a live drop).
/// Returns (time, estimate, yield force) at every stroke sample after impact.
pub fn replay_drop(model: &ModelConfig, record: &DropRecord, sensors: &Sensors) -> Result<Vec<(f64, Estimate, f64)>, RunError> {
    let mut est = Estimator::new(&sensors.estimator);
    est.set_impact_velocity(record.impact_velocity);
    let mut law = RclfController::from_model(model)?;
    let mut out = Vec::new();
    for (seq, f) in record.frames.iter().enumerate() {
        for s in f.samples() {
            est.add(s.time, reading(&s));
        }
        if f.time_s >= 0.0 {
            let e = est.estimate(f.time_s).ok_or_else(|| RunError::Control("estimator: no impact velocity".into()))?;
            let (force, _) = law.command(&estimated_sample(seq as u64, &e))?;
            out.push((f.time_s, e, force));
        }
    }
    Ok(out)
}
