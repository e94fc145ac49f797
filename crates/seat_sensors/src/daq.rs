//! The data-acquisition system of a drop test: three channels and a light gate, a pre-trigger
//! record, and the latency queue.

use std::collections::VecDeque;

use rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xorshift::XorShiftRng;

use crate::{specific_force_up, AnalogChannel, SensorError};

/// Which instrument a sample comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChannelId {
    /// Floor (carriage) accelerometer, specific force, z up, m/s².
    FloorAccelerometer,
    /// Seat-pan accelerometer, specific force, z up, m/s².
    SeatAccelerometer,
    /// Stroke z1 - z0, compression positive, m.
    Stroke,
}

/// One reading: acquired at `time` (s; t = 0 at impact, negative in the pre-trigger record),
/// available to the controller from `available`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorSample {
    pub channel: ChannelId,
    pub time: f64,
    pub available: f64,
    pub value: f64,
}

/// The plant's truth at one physics step, paper signs (downward positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// z̈0, m/s².
    pub floor_acceleration: f64,
    /// z̈1, m/s².
    pub seat_acceleration: f64,
    /// z1 - z0 as the seat sits (the rest stroke included), m.
    pub stroke: f64,
}

/// A drop test's DAQ for one run.
#[derive(Debug, Clone)]
pub struct Daq {
    channels: [(ChannelId, AnalogChannel); 3],
    dt: f64,
    pre_trigger_steps: i64,
    impact_velocity: f64,
    queue: VecDeque<SensorSample>,
}

impl Daq {
    /// For a run with physics step `dt` and true impact velocity `v0` (m/s, downward positive).
    /// Every channel's sample interval must be a whole number of steps.
    pub fn new(cfg: &seat_config::Sensors, dt: f64, v0: f64) -> Result<Self, SensorError> {
        cfg.validate()?;
        // One generator per channel (so changing one channel's rate leaves the others' noise
        // alone), seeded from the run's seed and the channel's place.
        let rng = |i: u64| XorShiftRng::seed_from_u64(cfg.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(i));
        let every = |key: &str, c: &seat_config::Channel| {
            let ratio = 1.0 / (c.rate * dt);
            if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-6 {
                return Err(SensorError::RateNotOnGrid { key: format!("sensors.{key}.rate"), rate: c.rate, step: dt });
            }
            Ok(ratio.round() as u64)
        };
        let ch = |id, key, c: &seat_config::Channel, i| Ok::<_, SensorError>((id, AnalogChannel::new(c, dt, every(key, c)?, rng(i))));
        let mut gate = rng(3);
        let n: f64 = StandardNormal.sample(&mut gate);
        Ok(Daq {
            channels: [
                ch(ChannelId::FloorAccelerometer, "floor_accelerometer", &cfg.floor_accelerometer, 0)?,
                ch(ChannelId::SeatAccelerometer, "seat_accelerometer", &cfg.seat_accelerometer, 1)?,
                ch(ChannelId::Stroke, "stroke", &cfg.stroke, 2)?,
            ],
            dt,
            pre_trigger_steps: (cfg.pre_trigger / dt).round() as i64,
            impact_velocity: v0 + cfg.impact_velocity.bias + cfg.impact_velocity.noise * n,
            queue: VecDeque::new(),
        })
    }

    /// The light gate's reading of the impact velocity, m/s, downward positive.
    pub fn impact_velocity(&self) -> f64 {
        self.impact_velocity
    }

    fn values(t: &Truth) -> [f64; 3] {
        [specific_force_up(t.floor_acceleration), specific_force_up(t.seat_acceleration), t.stroke]
    }

    /// The pre-trigger record: the seat moving at the constant sink rate before impact
    /// (`rest`: zero accelerations, the rest stroke), every sample stamped before t = 0.
    /// Returned at once (the record is complete when the trigger fires).
    pub fn pre_trigger(&mut self, rest: &Truth) -> Vec<SensorSample> {
        let v = Self::values(rest);
        for (i, (_, c)) in self.channels.iter_mut().enumerate() {
            c.settle(v[i]);
        }
        let mut out = Vec::new();
        for step in -self.pre_trigger_steps..0 {
            let t = step as f64 * self.dt;
            for (i, (id, c)) in self.channels.iter_mut().enumerate() {
                if let Some(value) = c.feed(step, v[i]) {
                    out.push(SensorSample { channel: *id, time: t, available: t, value });
                }
            }
        }
        out
    }

    /// One physics step at index `step` (time step·dt): readings due now join the latency queue.
    pub fn step(&mut self, step: u64, truth: &Truth) {
        let v = Self::values(truth);
        let t = step as f64 * self.dt;
        for (i, (id, c)) in self.channels.iter_mut().enumerate() {
            if let Some(value) = c.feed(step as i64, v[i]) {
                let available = t + c.config().latency;
                let s = SensorSample { channel: *id, time: t, available, value };
                let at = self.queue.partition_point(|q| q.available <= available);
                self.queue.insert(at, s);
            }
        }
    }

    /// Removes and returns, in order of availability, the samples available by time `t` (a
    /// millionth of a step of slack, so a latency of whole steps lands on its step).
    pub fn available(&mut self, t: f64) -> Vec<SensorSample> {
        let limit = t + 1e-6 * self.dt;
        let n = self.queue.partition_point(|q| q.available <= limit);
        self.queue.drain(..n).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pre_trigger_reads_one_g_and_the_rest_stroke() {
        let mut cfg = seat_config::Sensors::default();
        cfg.floor_accelerometer.bias = 0.0;
        cfg.floor_accelerometer.scale_error = 0.0;
        let mut daq = Daq::new(&cfg, 1e-4, 6.71).unwrap();
        let rest = Truth { floor_acceleration: 0.0, seat_acceleration: 0.0, stroke: 0.01 };
        let s = daq.pre_trigger(&rest);
        // 50 ms at 10 kHz, three channels, stamps -0.05 .. -0.0001.
        assert_eq!(s.len(), 3 * 500);
        assert!((s[0].time + 0.05).abs() < 1e-12 && s.iter().all(|x| x.time < 0.0));
        let floor: Vec<f64> = s.iter().filter(|x| x.channel == ChannelId::FloorAccelerometer).map(|x| x.value).collect();
        let mean = floor.iter().sum::<f64>() / floor.len() as f64;
        // +1 g within the noise of the mean (0.24 / sqrt(500) ~ 0.01) and the quantum 0.15.
        assert!((mean - seat_config::G).abs() < 0.05, "{mean}");
        let stroke = s.iter().filter(|x| x.channel == ChannelId::Stroke).map(|x| x.value).sum::<f64>() / 500.0;
        assert!((stroke - 0.0112).abs() < 2e-4, "{stroke}"); // 0.01 * 1.002 + 1 mm bias
    }

    #[test]
    fn latency_holds_samples_back() {
        let cfg = seat_config::Sensors::default();
        let mut daq = Daq::new(&cfg, 1e-4, 6.71).unwrap();
        let truth = Truth { floor_acceleration: 100.0, seat_acceleration: 0.0, stroke: 0.0 };
        daq.step(0, &truth);
        assert!(daq.available(1e-4).is_empty());
        let got = daq.available(2e-4);
        assert_eq!(got.len(), 3);
        assert_eq!(got[0].time, 0.0);
    }

    #[test]
    fn a_rate_off_the_grid_is_refused_by_name() {
        let mut cfg = seat_config::Sensors::default();
        cfg.stroke.rate = 3_000.0;
        cfg.stroke.antialias_cutoff = 500.0;
        let e = Daq::new(&cfg, 1e-4, 6.71).unwrap_err().to_string();
        assert!(e.contains("sensors.stroke.rate") && e.contains("3000"), "{e}");
    }
}
