//! The clock a real-time loop paces itself by: the OS's, or a manual one that moves only when
//! the loop sleeps, so a test runs the real-time logic (ticks, arrival stamps, the watchdog)
//! deterministically, without the wall clock of a loaded machine.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

pub trait Clock {
    fn now(&self) -> Instant;
    /// Returns at `t` or later.
    fn sleep_until(&self, t: Instant);
}

/// The OS's monotonic clock and timer.
pub struct WallClock;

impl Clock for WallClock {
    fn now(&self) -> Instant {
        Instant::now()
    }

    fn sleep_until(&self, t: Instant) {
        let now = Instant::now();
        if t > now {
            std::thread::sleep(t - now);
        }
    }
}

/// A clock that stands still until the loop sleeps (it then jumps to the instant slept until)
/// or a test advances it. Clones share the time (the loop's and the link's).
#[derive(Clone)]
pub struct ManualClock {
    base: Instant,
    offset: Arc<Mutex<Duration>>,
}

impl Default for ManualClock {
    fn default() -> Self {
        ManualClock { base: Instant::now(), offset: Arc::default() }
    }
}

impl ManualClock {
    /// Time since the clock was made.
    pub fn elapsed(&self) -> Duration {
        *self.offset.lock().unwrap()
    }

    pub fn advance(&self, d: Duration) {
        *self.offset.lock().unwrap() += d;
    }
}

impl Clock for ManualClock {
    fn now(&self) -> Instant {
        self.base + self.elapsed()
    }

    fn sleep_until(&self, t: Instant) {
        let mut offset = self.offset.lock().unwrap();
        *offset = (*offset).max(t.saturating_duration_since(self.base));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_manual_clock_moves_only_when_slept_or_advanced() {
        let c = ManualClock::default();
        let t0 = c.now();
        assert_eq!(c.now(), t0);
        c.sleep_until(t0 + Duration::from_millis(3));
        assert_eq!(c.now() - t0, Duration::from_millis(3));
        // Sleeping until the past does not move it back.
        c.sleep_until(t0);
        c.clone().advance(Duration::from_micros(30));
        assert_eq!(c.elapsed(), Duration::from_micros(3030));
    }
}
