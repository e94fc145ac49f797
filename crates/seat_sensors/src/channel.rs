//! One analog channel: transducer (scale, bias, noise), anti-alias filter, converter.

use rand_distr::{Distribution, StandardNormal};
use rand_xorshift::XorShiftRng;

use crate::Butterworth2;

/// A channel fed the truth at every physics step; a reading is taken every `every` steps.
#[derive(Debug, Clone)]
pub struct AnalogChannel {
    cfg: seat_config::Channel,
    filter: Butterworth2,
    rng: XorShiftRng,
    /// Noise standard deviation per physics step: white noise of one-sided density n over the
    /// Nyquist band 1/(2 dt) has variance n² / (2 dt).
    step_noise: f64,
    quantum: f64,
    every: u64,
}

impl AnalogChannel {
    /// `every` = physics steps per sample (checked by the caller).
    pub fn new(cfg: &seat_config::Channel, dt: f64, every: u64, rng: XorShiftRng) -> Self {
        AnalogChannel {
            filter: Butterworth2::new(cfg.antialias_cutoff, dt),
            step_noise: cfg.noise_density / (2.0 * dt).sqrt(),
            quantum: 2.0 * cfg.range / 2f64.powi(cfg.resolution_bits as i32),
            cfg: cfg.clone(),
            rng,
            every,
        }
    }

    /// The transducer's output for `truth`, before the filter.
    fn transduce(&mut self, truth: f64) -> f64 {
        let n: f64 = StandardNormal.sample(&mut self.rng);
        (1.0 + self.cfg.scale_error) * truth + self.cfg.bias + self.step_noise * n
    }

    /// Starts the filter settled on a constant `truth` (noise-free), as a DAQ running long before.
    pub fn settle(&mut self, truth: f64) {
        self.filter.settle((1.0 + self.cfg.scale_error) * truth + self.cfg.bias);
    }

    /// One physics step; at `step` a multiple of the sample interval, the converter's reading.
    pub fn feed(&mut self, step: i64, truth: f64) -> Option<f64> {
        let x = self.transduce(truth);
        let y = self.filter.filter(x);
        (step.rem_euclid(self.every as i64) == 0).then(|| self.convert(y))
    }

    /// Saturation at ±range, then rounding to the converter's quantum (mid-tread).
    fn convert(&self, y: f64) -> f64 {
        let r = self.cfg.range;
        ((y.clamp(-r, r) / self.quantum).round() * self.quantum).clamp(-r, r)
    }

    pub fn config(&self) -> &seat_config::Channel {
        &self.cfg
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_core::SeedableRng;

    fn quiet() -> seat_config::Channel {
        seat_config::Channel { noise_density: 0.0, bias: 0.0, scale_error: 0.0, ..seat_config::Channel::crash_accelerometer(0.0) }
    }

    #[test]
    fn saturates_and_quantises() {
        let mut c = quiet();
        c.range = 10.0;
        c.resolution_bits = 4; // quantum 20/16 = 1.25
        let mut ch = AnalogChannel::new(&c, 1e-4, 1, XorShiftRng::seed_from_u64(1));
        ch.settle(3.0);
        // 3 / 1.25 = 2.4 quanta: rounds to 2 (2.5); readings only on the sample grid.
        assert_eq!(ch.feed(0, 3.0), Some(2.5));
        let mut ch = AnalogChannel::new(&c, 1e-4, 2, XorShiftRng::seed_from_u64(1));
        ch.settle(50.0);
        assert_eq!(ch.feed(1, 50.0), None);
        assert_eq!(ch.feed(2, 50.0), Some(10.0));
        ch.settle(-50.0);
        assert_eq!(ch.feed(-2, -50.0), Some(-10.0));
    }

    #[test]
    fn noise_rms_matches_the_density_over_the_band() {
        let c = seat_config::Channel { bias: 0.0, scale_error: 0.0, resolution_bits: 24, ..seat_config::Channel::crash_accelerometer(0.0) };
        let mut ch = AnalogChannel::new(&c, 1e-5, 1, XorShiftRng::seed_from_u64(7));
        ch.settle(0.0);
        let n = 400_000;
        let s2: f64 = (0..n).map(|i| ch.feed(i, 0.0).unwrap().powi(2)).sum::<f64>() / n as f64;
        let want = c.noise_rms();
        assert!((s2.sqrt() / want - 1.0).abs() < 0.03, "rms {} want {want}", s2.sqrt());
    }

    #[test]
    fn same_seed_same_samples() {
        let c = seat_config::Channel::crash_accelerometer(0.01);
        let run = |seed| {
            let mut ch = AnalogChannel::new(&c, 1e-4, 1, XorShiftRng::seed_from_u64(seed));
            (0..100).map(|i| ch.feed(i, 9.8).unwrap()).collect::<Vec<_>>()
        };
        assert_eq!(run(3), run(3));
        assert_ne!(run(3), run(4));
    }
}
