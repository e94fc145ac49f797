//! Wall-clock timing of a run's exchanges: round trips (state sent to its command received),
//! the delay each command actually took effect with, and how late real-time ticks started.

use serde::{Deserialize, Serialize};

/// Most samples kept per series (a 1 kHz run fills it in 17 min; later samples are not kept and
/// `count` says how many there were).
const MAX_SAMPLES: usize = 1 << 20;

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
}

impl Series {
    fn push(&mut self, v: f64) {
        self.count += 1;
        if self.values.len() < MAX_SAMPLES {
            self.values.push(v);
        }
    }

    fn stats(&self) -> Option<Stats> {
        if self.values.is_empty() {
            return None;
        }
        let mut v = self.values.clone();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        Some(Stats { count: self.count, median: q(0.5), p99: q(0.99), p999: q(0.999), max: v[v.len() - 1] })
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
}
