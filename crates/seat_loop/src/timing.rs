//! Wall-clock timing of a run's exchanges: round trips (state sent to its command received),
//! the delay each command actually took effect with, and how late real-time ticks started.

use serde::{Deserialize, Serialize};

/// Most samples kept per series (a 1 kHz run fills it in 16 s): beyond it each new sample
/// replaces a kept one at random (a uniform reservoir of the whole run), so memory stays flat
/// however long the run; `count` and `max` are exact.
const MAX_SAMPLES: usize = 1 << 14;

/// A distribution, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    pub count: u64,
    pub median: f64,
    pub p99: f64,
    pub p999: f64,
    pub max: f64,
}

/// The timing section of a report.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// From publishing state k to receiving the command answering it (wall clock).
    pub round_trip_s: Option<Stats>,
    /// After the start of the period of the state it answers, when each command took effect in
    /// the physics (real time: its arrival, rounded up to the next physics step; lockstep: the
    /// injected `command_delay`).
    pub applied_delay_s: Option<Stats>,
    /// Real time: how late each tick started against its grid.
    pub tick_lateness_s: Option<Stats>,
    /// Real time: the loop thread's scheduling class and memory locking (None in lockstep).
    #[serde(default)]
    pub scheduling: Option<crate::rt::Scheduling>,
}

/// The samples behind [`Timing`].
#[derive(Debug, Clone, Default)]
pub struct TimingLog {
    round_trip: Series,
    applied_delay: Series,
    tick_lateness: Series,
}

#[derive(Debug, Clone, Default)]
struct Series {
    values: Vec<f64>,
    count: u64,
    max: f64,
    /// xorshift64 state of the reservoir's choices (0: not seeded yet).
    rng: u64,
}

impl Series {
    fn push(&mut self, v: f64) {
        self.count += 1;
        self.max = if self.count == 1 { v } else { self.max.max(v) };
        if self.values.len() < MAX_SAMPLES {
            self.values.push(v);
            return;
        }
        // Algorithm R: keep the new sample with probability MAX_SAMPLES / count.
        if self.rng == 0 {
            self.rng = 0x9E37_79B9_7F4A_7C15;
        }
        self.rng ^= self.rng << 13;
        self.rng ^= self.rng >> 7;
        self.rng ^= self.rng << 17;
        let j = self.rng % self.count;
        if (j as usize) < MAX_SAMPLES {
            self.values[j as usize] = v;
        }
    }

    fn stats(&self) -> Option<Stats> {
        if self.values.is_empty() {
            return None;
        }
        let mut v = self.values.clone();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        Some(Stats { count: self.count, median: q(0.5), p99: q(0.99), p999: q(0.999), max: self.max.max(v[v.len() - 1]) })
    }
}

impl TimingLog {
    pub fn round_trip(&mut self, s: f64) {
        self.round_trip.push(s);
    }

    pub fn applied_delay(&mut self, s: f64) {
        self.applied_delay.push(s);
    }

    pub fn tick_lateness(&mut self, s: f64) {
        self.tick_lateness.push(s);
    }

    pub fn summary(&self) -> Timing {
        Timing {
            round_trip_s: self.round_trip.stats(),
            applied_delay_s: self.applied_delay.stats(),
            tick_lateness_s: self.tick_lateness.stats(),
            scheduling: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_of_a_known_series() {
        let mut log = TimingLog::default();
        for k in 1..=1000 {
            log.round_trip(k as f64 * 1e-6);
        }
        let s = log.summary().round_trip_s.unwrap();
        assert_eq!(s.count, 1000);
        assert!((s.median - 500.5e-6).abs() < 1e-6 && (s.p99 - 990e-6).abs() < 1.1e-6 && s.max == 1e-3, "{s:?}");
        assert_eq!(log.summary().tick_lateness_s, None);
    }

    #[test]
    fn a_long_series_keeps_bounded_samples_and_exact_count_and_max() {
        // 2^20 samples (17 min at 1 kHz) of a ramp over [0, 1) with one outlier: 2^14 kept, the
        // quantiles of a uniform reservoir within 2% of the ramp's (the binomial spread of the
        // median of 16,384 draws is 0.4%), count and max exact.
        let mut log = TimingLog::default();
        let n = 1u64 << 20;
        for k in 0..n {
            log.tick_lateness(if k == 777_777 { 5.0 } else { k as f64 / n as f64 });
        }
        assert_eq!(log.tick_lateness.values.len(), MAX_SAMPLES);
        let s = log.summary().tick_lateness_s.unwrap();
        assert_eq!((s.count, s.max), (n, 5.0));
        assert!((s.median - 0.5).abs() < 0.02 && (s.p99 - 0.99).abs() < 0.02, "{s:?}");
    }
}
