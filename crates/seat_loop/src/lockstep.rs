//! Lockstep: deterministic sim time. Send state k, wait for the command answering k
//! (semi-active only), integrate one period with it, repeat; a lockstep run equals the offline
//! engine's run with the same period, bit for bit.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use seat_sim::{DelayLine, ForceChange, RunError, Simulation};

use crate::link::CommandLink;
use crate::supervisor::{Offer, Supervisor};
use crate::timing::TimingLog;
use crate::{delay_steps, send_sample, LoopSettings, Outcome};

/// A state whose answer is overdue is re-sent every 5 ms (best-effort samples can be lost; the
/// controller repeats its answer to a repeated state without stepping its lag twice). No answer
/// within `lockstep_timeout` (wall clock) is a missing command and engages the fallback. On the
/// fallback each state still waits up to [`FALLBACK_WAIT`] for its answer: a dead controller
/// slows the run by at most that per period, and a controller that comes back (a stall, lost
/// packets) closes the loop again at the first answer, instead of the run racing to its end
/// open loop while the controller is away.
pub const FALLBACK_WAIT: Duration = Duration::from_millis(1);

/// With `command_delay` > 0 the answer to state k takes effect that long after t_k (the physics
/// feels a fixed transport delay, reproducibly); with 0 at t_k, as offline.
pub fn lockstep(
    mut sim: Simulation,
    mut sup: Supervisor,
    s: &LoopSettings,
    link: &mut dyn CommandLink,
    stop: &AtomicBool,
) -> Result<Outcome, RunError> {
    let controlled = sim.spec().suspension.is_controlled();
    let timeout = Duration::from_secs_f64(s.lockstep_timeout);
    let resend = Duration::from_millis(5).min(timeout / 2);
    let why = format!("no valid yield-force command for {} s", s.lockstep_timeout);
    let spp = sim.steps_per_period();
    let delay = delay_steps(s.command_delay, sim.spec().time_step);
    let mut line = DelayLine::default();
    let mut timing = TimingLog::default();
    let mut interrupted = false;
    while !sim.is_finished() {
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        // The instant the state goes out (taken before the write: its round trip starts there).
        let sent = Instant::now();
        let sample = send_sample(&sim, &mut sup, link);
        let t = sim_time::stamp_seconds(sample.time);
        let first = sim.step_index();
        let changes = if controlled {
            let wait = if sup.in_fallback() { FALLBACK_WAIT.min(timeout) } else { timeout };
            match wait_for_answer(&mut sup, link, (sample.seq, t), &Patience { wait, full: timeout, resend }) {
                Some(((y, d), arrived)) => {
                    timing.round_trip(arrived.duration_since(sent).as_secs_f64());
                    timing.applied_delay(delay as f64 * sim.spec().time_step);
                    line.push(first + delay, y, d);
                    line.take_period(first, spp)
                }
                None => {
                    sup.counters.commands_missing += 1;
                    // The fail-safe acts in the plant, at once; commands in flight are dropped.
                    let f = sup.fall_back(t, None, &why, link);
                    line.clear();
                    vec![ForceChange { step: 0, yield_force: f, desired_force: f }]
                }
            }
        } else {
            let f = sim.passive_yield_force();
            vec![ForceChange { step: 0, yield_force: f, desired_force: f }]
        };
        sim.advance_with_changes(&changes)?;
        link.after_period(&sim);
        link.progress(&sup.counters, sup.in_fallback());
    }
    sup.counters.commands_undecodable = link.undecodable();
    sup.counters.commands_foreign = link.foreign();
    Ok(Outcome { sim, supervisor: sup, interrupted, timing })
}

/// How long a state waits for its answer.
pub(crate) struct Patience {
    /// At most this long...
    pub wait: Duration,
    /// ...or this long once an answer ends a fallback (the controller is back).
    pub full: Duration,
    /// The state is re-sent this often while its answer is overdue.
    pub resend: Duration,
}

/// A wake-up this much later than the wait asked for means the waiting thread itself did not
/// run (its process was stopped, or it was descheduled): that time is the plant's, not the
/// controller's, and is not counted against the answer. Well above the scheduling noise of a
/// loaded 2-core machine (~1-2 ms), well below any `lockstep_timeout` worth setting.
pub const OWN_STALL: Duration = Duration::from_millis(5);

/// Waits (at most `p.wait`) for the command answering `state` (seq, stamp time), re-sending
/// the state every `p.resend`; returns its forces and when it arrived. Valid late commands are
/// counted but not applied; one that ends a fallback extends the wait to `p.full`, so the state
/// it is catching up to gets its answer instead of the loop falling back again. The deadline
/// and the re-send are checked after every command, so a stream of rejected ones cannot hold
/// them off. Time the waiter overslept by more than [`OWN_STALL`] moves the deadline on by as
/// much: a plant stopped mid-wait (SIGSTOP, a debugger) wakes to the answer waiting in its
/// socket, not to a fallback the controller did nothing to earn.
pub(crate) fn wait_for_answer(
    sup: &mut Supervisor,
    link: &mut dyn CommandLink,
    state: (u64, f64),
    p: &Patience,
) -> Option<((f64, f64), Instant)> {
    let (seq, t) = state;
    let start = Instant::now();
    let (mut limit, mut lost) = (p.wait, Duration::ZERO);
    let mut resend_at = start + p.resend;
    loop {
        let asked = (start + limit + lost).min(resend_at);
        let got = link.read(Some(asked));
        let overslept = Instant::now().saturating_duration_since(asked);
        if overslept > OWN_STALL {
            // The lost time, and one re-send period more: a stall over the wait's last slice
            // still leaves the answer (waiting in the socket, or re-asked) time to be read.
            lost += overslept + p.resend.min(p.wait);
        }
        if let Some((cmd, arrived)) = got {
            let was_in_fallback = sup.in_fallback();
            let offer = sup.take(&cmd, seq, t, link);
            if matches!(offer, Offer::Current { .. }) {
                return offer.forces().map(|f| (f, arrived));
            }
            if was_in_fallback && !sup.in_fallback() {
                limit = limit.max(p.full);
            }
        }
        let now = Instant::now();
        if now >= start + limit + lost {
            return None;
        }
        if now >= resend_at {
            link.resend();
            resend_at = now + p.resend;
        }
    }
}
