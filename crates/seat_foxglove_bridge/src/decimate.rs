//! Decimation to `max_rate` per topic, on the wall clock (a browser's budget is per wall second,
//! whatever the sim time does): two forwarded messages of a topic are at least 1/max_rate apart,
//! so no second holds more than max_rate + 1 of them. A message that comes sooner waits in one
//! slot, replaced by any newer one, and goes out when its turn comes: the view always ends on the
//! newest sample (a run's last state, a latched assessment), never on one dropped for the rate.

use std::time::{Duration, Instant};

/// One topic's gate: when it may forward next.
#[derive(Debug)]
pub struct RateGate {
    interval: Duration,
    next: Option<Instant>,
}

impl RateGate {
    /// A gate for `max_rate` messages a second (> 0).
    pub fn new(max_rate: f64) -> Self {
        RateGate { interval: Duration::from_secs_f64(1.0 / max_rate), next: None }
    }

    /// True (and the turn taken) when a message may go out at `now`.
    pub fn admit(&mut self, now: Instant) -> bool {
        if self.next.is_some_and(|n| now < n) {
            return false;
        }
        self.next = Some(now + self.interval);
        true
    }

    /// When the next turn comes (None: now).
    pub fn next_turn(&self) -> Option<Instant> {
        self.next
    }
}

/// A gate and the newest message waiting for its turn.
#[derive(Debug)]
pub struct Decimator<M> {
    gate: RateGate,
    waiting: Option<M>,
}

impl<M> Decimator<M> {
    pub fn new(max_rate: f64) -> Self {
        Decimator { gate: RateGate::new(max_rate), waiting: None }
    }

    /// A message received at `now`: returned if it goes out now, else kept (replacing the one
    /// waiting, which is dropped: the count of those is the caller's).
    pub fn offer(&mut self, m: M, now: Instant) -> Offer<M> {
        if self.waiting.is_none() && self.gate.admit(now) {
            return Offer::Send(m);
        }
        match self.waiting.replace(m) {
            Some(_) => Offer::Replaced,
            None => Offer::Kept,
        }
    }

    /// When the waiting message is due (None: nothing waits).
    pub fn due(&self) -> Option<Instant> {
        self.waiting.as_ref().map(|_| self.gate.next_turn().unwrap_or_else(Instant::now))
    }

    /// The waiting message, if its turn has come at `now`.
    pub fn take_due(&mut self, now: Instant) -> Option<M> {
        if self.waiting.is_some() && self.gate.admit(now) {
            self.waiting.take()
        } else {
            None
        }
    }
}

/// What became of an offered message.
#[derive(Debug, PartialEq)]
pub enum Offer<M> {
    /// Forward it now.
    Send(M),
    /// It waits for the next turn.
    Kept,
    /// It waits, and replaced an older waiting one (dropped).
    Replaced,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 10 kHz for 1 s through a 200 Hz decimator, the waiting one sent at each turn.
    #[test]
    fn a_10_khz_stream_comes_out_at_max_rate_ending_on_the_newest() {
        let t0 = Instant::now();
        let mut d = Decimator::new(200.0);
        let mut sent = vec![];
        for k in 0..10_000u32 {
            let now = t0 + Duration::from_micros(100 * k as u64);
            if let Some(m) = d.take_due(now) {
                sent.push((now, m));
            }
            if let Offer::Send(m) = d.offer(k, now) {
                sent.push((now, m));
            }
        }
        let end = t0 + Duration::from_secs(2);
        if let Some(m) = d.take_due(end) {
            sent.push((end, m));
        }
        assert!((199..=201).contains(&sent.len()), "{}", sent.len());
        assert_eq!(sent.last().unwrap().1, 9_999, "the newest is never lost");
        for w in sent.windows(2) {
            assert!(w[1].0 - w[0].0 >= Duration::from_millis(5), "{:?}", w[1].0 - w[0].0);
            assert!(w[1].1 > w[0].1, "in order");
        }
    }

    #[test]
    fn a_slow_topic_passes_untouched() {
        let t0 = Instant::now();
        let mut d = Decimator::new(200.0);
        for k in 0..10u64 {
            assert_eq!(d.offer(k, t0 + Duration::from_secs(k)), Offer::Send(k));
        }
        assert_eq!(d.due(), None);
    }

    #[test]
    fn a_message_inside_the_interval_waits_and_is_replaced_by_a_newer_one() {
        let t0 = Instant::now();
        let mut d = Decimator::new(100.0);
        assert_eq!(d.offer(1, t0), Offer::Send(1));
        assert_eq!(d.offer(2, t0 + Duration::from_millis(1)), Offer::Kept);
        assert_eq!(d.offer(3, t0 + Duration::from_millis(2)), Offer::Replaced);
        assert_eq!(d.due(), Some(t0 + Duration::from_millis(10)));
        assert_eq!(d.take_due(t0 + Duration::from_millis(9)), None);
        assert_eq!(d.take_due(t0 + Duration::from_millis(10)), Some(3));
    }
}
