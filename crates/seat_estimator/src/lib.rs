//! # seat_estimator: the law's inputs from a drop tower's instruments
//!
//! The RCLF law reads x = (z1, ż1) and w = (z0, ż0). A rig measures none of them; it has a floor
//! and a seat-pan accelerometer (specific force, REP 103 z up), a stroke sensor (z1 - z0) and a
//! light gate (ż0 at impact). [`Estimator`] rebuilds the four from those:
//! - **before impact** (samples stamped t < 0, the DAQ's pre-trigger record) it averages every
//!   channel: accelerometer bias = mean reading - (g - a_pre), where a_pre is the known downward
//!   acceleration before impact (0 at the paper's constant sink rate, g in free fall), and the rest
//!   stroke = mean stroke;
//! - **floor**: z̈0 = g - (f0 - b0), integrated by the trapezoid rule from ż0(0) = light gate;
//! - **seat**: a two-state Kalman filter on (z1, ż1) driven by z̈1 = g - (f1 - b1) and corrected by
//!   every stroke sample as a measurement of z1 = z0 + (stroke - rest stroke);
//! - **between samples** everything is predicted with the last accelerations held, so a missing,
//!   late or out-of-order sample never stops the estimate: a sample older than its channel's newest
//!   is counted in [`Counters`] and not used (its information is already superseded).
//!
//! Pure: no clock, no I/O; the same samples in the same order give the same estimates.

mod kalman;

pub use kalman::SeatFilter;

use seat_config::{EstimatorConfig, G};

/// An instrument's reading, as the estimator takes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reading {
    /// Floor accelerometer, specific force along z up, m/s².
    FloorAcceleration(f64),
    /// Seat-pan accelerometer, specific force along z up, m/s².
    SeatAcceleration(f64),
    /// Stroke z1 - z0 as measured (rest stroke and sensor offset included), m.
    Stroke(f64),
}

/// The law's inputs at one instant, the paper's signs (downward positive), positions from the
/// start of the run (t = 0).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Estimate {
    pub time: f64,
    pub floor_position: f64,
    pub floor_velocity: f64,
    pub floor_acceleration: f64,
    pub seat_position: f64,
    pub seat_velocity: f64,
    pub seat_acceleration: f64,
}

/// What happened to the samples (every one is used or counted).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    pub used: u64,
    /// Older than the newest of their channel: not used.
    pub out_of_order: u64,
    /// Not finite: not used.
    pub non_finite: u64,
    /// Pre-trigger samples averaged.
    pub pre_trigger: u64,
}

/// Running sums of the pre-trigger record.
#[derive(Debug, Clone, Copy, Default)]
struct Mean {
    sum: f64,
    n: u64,
}
impl Mean {
    fn add(&mut self, v: f64) {
        self.sum += v;
        self.n += 1;
    }
    fn get(&self) -> Option<f64> {
        (self.n > 0).then(|| self.sum / self.n as f64)
    }
}

/// One accelerometer's integration state: the last reading (as a downward acceleration, bias
/// removed) and when it was taken.
#[derive(Debug, Clone, Copy)]
struct Held {
    time: f64,
    acceleration: f64,
}

/// Floor kinematics by the trapezoid rule.
#[derive(Debug, Clone, Copy)]
struct Floor {
    time: f64,
    position: f64,
    velocity: f64,
    acceleration: f64,
}

impl Floor {
    /// To time `t` with the acceleration going linearly to `a` (a new sample) or held (`a` = the
    /// current one: a prediction).
    fn advance(&mut self, t: f64, a: f64) {
        let h = t - self.time;
        if h > 0.0 {
            (self.position, self.velocity) = kalman::kinematics(self.position, self.velocity, self.acceleration, a, h);
            self.time = t;
        }
        self.acceleration = a;
    }
}

/// The estimator of one run.
#[derive(Debug, Clone)]
pub struct Estimator {
    cfg: EstimatorConfig,
    impact_velocity: Option<f64>,
    pre: [Mean; 3],
    /// Set at the first post-trigger sample: (floor bias, seat bias, rest stroke).
    calibration: Option<(f64, f64, f64)>,
    floor: Option<Floor>,
    seat: Option<SeatFilter>,
    seat_held: Option<Held>,
    last_stroke: f64,
    counters: Counters,
}

impl Estimator {
    pub fn new(cfg: &EstimatorConfig) -> Self {
        Estimator {
            cfg: cfg.clone(),
            impact_velocity: None,
            pre: [Mean::default(); 3],
            calibration: None,
            floor: None,
            seat: None,
            seat_held: None,
            last_stroke: f64::NEG_INFINITY,
            counters: Counters::default(),
        }
    }

    /// The light gate's ż0 at impact, m/s, downward positive (before the first post-trigger
    /// sample; a later value is ignored).
    pub fn set_impact_velocity(&mut self, v0: f64) {
        if self.floor.is_none() && v0.is_finite() {
            self.impact_velocity = Some(v0);
        }
    }

    pub fn impact_velocity(&self) -> Option<f64> {
        self.impact_velocity
    }

    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// (floor accelerometer bias, seat accelerometer bias, rest stroke) once the trigger passed.
    pub fn calibration(&self) -> Option<(f64, f64, f64)> {
        self.calibration
    }

    /// Is the estimate defined yet (impact velocity known and the trigger passed)?
    pub fn is_running(&self) -> bool {
        self.floor.is_some()
    }

    /// Takes one reading acquired at `time` (s, t = 0 at impact).
    pub fn add(&mut self, time: f64, reading: Reading) {
        let v = match reading {
            Reading::FloorAcceleration(v) | Reading::SeatAcceleration(v) | Reading::Stroke(v) => v,
        };
        if !(v.is_finite() && time.is_finite()) {
            self.counters.non_finite += 1;
            return;
        }
        if time < 0.0 {
            let i = match reading {
                Reading::FloorAcceleration(_) => 0,
                Reading::SeatAcceleration(_) => 1,
                Reading::Stroke(_) => 2,
            };
            if self.calibration.is_none() {
                self.pre[i].add(v);
                self.counters.pre_trigger += 1;
            } else {
                self.counters.out_of_order += 1;
            }
            return;
        }
        if !self.start() {
            // No impact velocity yet: the sample cannot be placed; counted as not used.
            self.counters.out_of_order += 1;
            return;
        }
        let (b0, b1, rest) = self.calibration.expect("started");
        let used = match reading {
            Reading::FloorAcceleration(f) => {
                let floor = self.floor.as_mut().expect("started");
                let ok = time >= floor.time;
                if ok {
                    floor.advance(time, G - (f - b0));
                }
                ok
            }
            Reading::SeatAcceleration(f) => {
                let a = G - (f - b1);
                let held = self.seat_held.get_or_insert(Held { time: 0.0, acceleration: a });
                let ok = time >= held.time;
                if ok {
                    let seat = self.seat.as_mut().expect("started");
                    seat.predict(time, held.acceleration, a, self.cfg.acceleration_noise);
                    *held = Held { time, acceleration: a };
                }
                ok
            }
            Reading::Stroke(s) => {
                let ok = time >= self.last_stroke;
                if ok {
                    self.last_stroke = time;
                    let z0 = self.floor_at(time);
                    let held = self.seat_held.map(|h| h.acceleration).unwrap_or(0.0);
                    let seat = self.seat.as_mut().expect("started");
                    seat.predict(time, held, held, self.cfg.acceleration_noise);
                    seat.correct(z0.position + (s - rest), self.cfg.stroke_noise);
                }
                ok
            }
        };
        if used {
            self.counters.used += 1;
        } else {
            self.counters.out_of_order += 1;
        }
    }

    /// Starts the post-impact estimate if it can (impact velocity known); true once started.
    fn start(&mut self) -> bool {
        if self.floor.is_some() {
            return true;
        }
        let Some(v0) = self.impact_velocity else { return false };
        let expected = G - self.cfg.pre_impact_acceleration;
        let b0 = self.pre[0].get().map_or(0.0, |m| m - expected);
        let b1 = self.pre[1].get().map_or(0.0, |m| m - expected);
        let rest = self.pre[2].get().unwrap_or(0.0);
        self.calibration = Some((b0, b1, rest));
        self.floor = Some(Floor { time: 0.0, position: 0.0, velocity: v0, acceleration: self.cfg.pre_impact_acceleration });
        self.seat = Some(SeatFilter::new(v0, self.cfg.stroke_noise));
        true
    }

    fn floor_at(&self, t: f64) -> Floor {
        let mut f = self.floor.expect("started");
        let a = f.acceleration;
        f.advance(t.max(f.time), a);
        f
    }

    /// The law's inputs at `t` (s), predicted from the samples so far; None before the run can
    /// start (no impact velocity).
    pub fn estimate(&mut self, t: f64) -> Option<Estimate> {
        if !self.start() {
            return None;
        }
        let floor = self.floor_at(t);
        let mut seat = self.seat.clone().expect("started");
        let a1 = self.seat_held.map_or(self.cfg.pre_impact_acceleration, |h| h.acceleration);
        seat.predict(t, a1, a1, 0.0);
        Some(Estimate {
            time: t,
            floor_position: floor.position,
            floor_velocity: floor.velocity,
            floor_acceleration: floor.acceleration,
            seat_position: seat.position(),
            seat_velocity: seat.velocity(),
            seat_acceleration: a1,
        })
    }
}

#[cfg(test)]
mod tests;
