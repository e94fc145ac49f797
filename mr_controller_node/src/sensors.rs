//! `input:=sensors`: the law's inputs estimated from the rig's instruments instead of read from
//! `seat/state`, DDS-free. Samples are taken in acquisition order; a new drop is recognised by
//! its pre-trigger record (a sample stamped before impact after the estimate had started) or by a
//! new light-gate message, and starts a fresh estimator. `seat/state` (or a rig's tick with the
//! same header and seq, any values) only says when to answer.

use seat_config::EstimatorConfig;
use seat_estimator::{Estimate, Estimator, Reading};

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct SensorCounters {
    pub samples: u64,
    pub light_gate_messages: u64,
    /// Stroke messages without a usable `seat_stroke` joint.
    pub unusable_stroke_messages: u64,
    pub drops_started: u64,
    /// Ticks not answered because no impact velocity was known.
    pub no_impact_velocity: u64,
    pub samples_out_of_order: u64,
    pub samples_non_finite: u64,
}

pub struct SensorInput {
    cfg: EstimatorConfig,
    /// The `impact_velocity` parameter (m/s, downward), used when no light-gate message came.
    fallback: Option<f64>,
    est: Estimator,
    /// Samples of the current drop's estimator already counted into `counters`.
    counted: seat_estimator::Counters,
    pub counters: SensorCounters,
}

impl SensorInput {
    pub fn new(cfg: &EstimatorConfig, fallback: Option<f64>) -> Self {
        let mut s =
            SensorInput { cfg: cfg.clone(), fallback, est: Estimator::new(cfg), counted: Default::default(), counters: Default::default() };
        s.reset();
        s.counters.drops_started = 0;
        s
    }

    fn reset(&mut self) {
        self.sync_counters();
        self.est = Estimator::new(&self.cfg);
        self.counted = Default::default();
        if let Some(v) = self.fallback {
            self.est.set_impact_velocity(v);
        }
        self.counters.drops_started += 1;
    }

    fn sync_counters(&mut self) {
        let c = self.est.counters();
        self.counters.samples_out_of_order += c.out_of_order - self.counted.out_of_order;
        self.counters.samples_non_finite += c.non_finite - self.counted.non_finite;
        self.counted = c;
    }

    /// A new `impact_velocity` parameter: used from the next drop on.
    pub fn set_fallback(&mut self, v0: Option<f64>) {
        self.fallback = v0;
    }

    /// A light-gate reading (m/s downward): the impact velocity of the next (or this) drop.
    pub fn on_impact_velocity(&mut self, v0: f64) {
        self.counters.light_gate_messages += 1;
        if self.est.is_running() {
            self.reset();
        }
        self.est.set_impact_velocity(v0);
    }

    /// A stroke message that names no usable joint.
    pub fn on_unusable_stroke(&mut self) {
        self.counters.unusable_stroke_messages += 1;
    }

    /// One sample, acquired at `t` (s, 0 at impact).
    pub fn on_sample(&mut self, t: f64, r: Reading) {
        self.counters.samples += 1;
        if t < 0.0 && self.est.is_running() {
            self.reset();
        }
        self.est.add(t, r);
    }

    /// The law's inputs at `t`, or why there are none.
    pub fn estimate(&mut self, t: f64) -> Result<Estimate, String> {
        self.sync_counters();
        self.est.estimate(t).ok_or_else(|| {
            self.counters.no_impact_velocity += 1;
            "no impact velocity: no message on seat/sensors/impact_velocity and parameter `impact_velocity` is 0 (unset)".to_string()
        })
    }
}

/// Drained samples in the order the estimator must take them: by acquisition time, then floor,
/// seat, stroke at one instant (a DAQ frame's order).
pub fn in_acquisition_order(samples: &mut [(f64, Reading)]) {
    let rank = |r: &Reading| match r {
        Reading::FloorAcceleration(_) => 0,
        Reading::SeatAcceleration(_) => 1,
        Reading::Stroke(_) => 2,
    };
    samples.sort_by(|a, b| a.0.total_cmp(&b.0).then(rank(&a.1).cmp(&rank(&b.1))));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_pre_trigger_record_or_light_gate_starts_a_new_drop() {
        let mut s = SensorInput::new(&EstimatorConfig::default(), None);
        assert!(s.estimate(0.0).is_err());
        assert_eq!(s.counters.no_impact_velocity, 1);
        s.on_impact_velocity(6.71);
        s.on_sample(-0.001, Reading::FloorAcceleration(9.80665));
        s.on_sample(0.001, Reading::FloorAcceleration(9.80665));
        let e = s.estimate(0.001).unwrap();
        assert!((e.floor_velocity - 6.71).abs() < 1e-12);
        // The next drop's record: a fresh estimator, which has no impact velocity until its gate.
        s.on_sample(-0.05, Reading::FloorAcceleration(9.80665));
        assert!(s.estimate(0.0).is_err());
        s.on_impact_velocity(5.0);
        assert!((s.estimate(0.0).unwrap().floor_velocity - 5.0).abs() < 1e-12);
        assert_eq!(s.counters.drops_started, 1);
        // With the parameter as fallback, no gate message is needed.
        let mut s = SensorInput::new(&EstimatorConfig::default(), Some(4.0));
        assert!((s.estimate(0.0).unwrap().floor_velocity - 4.0).abs() < 1e-12);
    }

    #[test]
    fn drained_samples_are_sorted_as_a_daq_frame() {
        let mut v = vec![
            (0.002, Reading::Stroke(0.0)),
            (0.001, Reading::SeatAcceleration(1.0)),
            (0.001, Reading::Stroke(0.0)),
            (0.001, Reading::FloorAcceleration(1.0)),
        ];
        in_acquisition_order(&mut v);
        assert_eq!(v[0], (0.001, Reading::FloorAcceleration(1.0)));
        assert_eq!(v[1], (0.001, Reading::SeatAcceleration(1.0)));
        assert_eq!(v[2], (0.001, Reading::Stroke(0.0)));
    }
}
