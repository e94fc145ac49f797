//! Real time: a wall-clock loop at the control period, the physics substepped inside; each
//! valid command takes effect at the physics step after it arrived (its wall-clock delay from
//! the state it answers, so transport latency and jitter act on the seat as on a rig), late and
//! missing commands are counted, and the seat falls back when none has been valid for
//! `command_timeout`.
//!
//! The loop runs on its own OS thread and sleeps with the OS timer (tens of µs of slack), once
//! per tick; commands are taken without blocking.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use seat_sim::{DelayLine, ForceChange, RunError, SeatSample, Simulation};

use crate::clock::Clock;
use crate::link::{CommandLink, Level};
use crate::lockstep::{wait_for_answer, Patience};
use crate::supervisor::{Offer, Supervisor};
use crate::timing::TimingLog;
use crate::{delay_steps, send_sample, LoopSettings, Outcome};

/// What stays fixed over a real-time run.
struct Pace {
    controlled: bool,
    period: Duration,
    /// The physics step, s.
    dt: f64,
    steps_per_period: u64,
    timeout: Duration,
    /// The fallback's reason, for the log and the report.
    why: String,
    passive: f64,
}

/// What the loop carries from one period to the next.
struct Wall {
    /// Valid commands by the physics step they take effect at.
    line: DelayLine,
    timing: TimingLog,
    /// When the last valid command arrived (the watchdog's clock).
    last_valid_wall: Instant,
    /// The current state has been answered.
    answered: bool,
    /// The wall-clock instant the current state was sent: sim time t_k of the physics.
    sent: Instant,
    next_tick: Instant,
}

/// The real-time loop on `clock` (the OS's in the nodes: [`crate::clock::WallClock`]).
pub fn realtime(
    mut sim: Simulation,
    mut sup: Supervisor,
    s: &LoopSettings,
    link: &mut dyn CommandLink,
    stop: &AtomicBool,
    clock: &dyn Clock,
) -> Result<Outcome, RunError> {
    let pace = Pace {
        controlled: sim.spec().suspension.is_controlled(),
        period: Duration::from_secs_f64(sim.spec().control_period),
        dt: sim.spec().time_step,
        steps_per_period: sim.steps_per_period(),
        timeout: Duration::from_secs_f64(s.command_timeout),
        why: format!("no valid yield-force command for {} s", s.command_timeout),
        passive: sim.passive_yield_force(),
    };
    let (mut line, timing) = (DelayLine::default(), TimingLog::default());
    let mut last_valid_wall = clock.now();
    let mut sample = send_sample(&sim, &mut sup, link);
    let mut answered = false;
    if pace.controlled {
        answered = handshake(&mut sup, s, link, &sample, &mut line, clock);
        last_valid_wall = clock.now();
    }
    let mut interrupted = false;
    let sent = clock.now();
    let mut wall = Wall { line, timing, last_valid_wall, answered, sent, next_tick: sent + pace.period };
    while !sim.is_finished() {
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        let t = sim_time::stamp_seconds(sample.time);
        let first = sim.step_index();
        wait_for_tick(&mut sup, link, &pace, &mut wall, (sample.seq, t), first, clock);
        let changes = period_changes(&mut sup, link, &pace, &mut wall, t, first, clock);
        sim.advance_with_changes(&changes)?;
        link.after_period(&sim);
        link.progress(&sup.counters, sup.in_fallback());
        if !sim.is_finished() {
            // Taken before the write: the state's round trip starts when it goes out.
            wall.sent = clock.now();
            sample = send_sample(&sim, &mut sup, link);
        }
        wall.answered = false;
    }
    sup.counters.commands_undecodable = link.undecodable();
    sup.counters.commands_foreign = link.foreign();
    Ok(Outcome { sim, supervisor: sup, interrupted, timing: wall.timing })
}

/// Handshake before the clock starts: the first exchange on fresh DDS endpoints takes 5-30 ms
/// here (measured), which would trip a 20 ms watchdog at t = 0. Waits for the answer to state 0
/// as lockstep does (bounded by lockstep_timeout); the answer takes effect at t = 0. True when
/// it came.
fn handshake(
    sup: &mut Supervisor,
    s: &LoopSettings,
    link: &mut dyn CommandLink,
    sample: &SeatSample,
    line: &mut DelayLine,
    clock: &dyn Clock,
) -> bool {
    let t0 = clock.now();
    let t = sim_time::stamp_seconds(sample.time);
    let handshake = Duration::from_secs_f64(s.lockstep_timeout);
    let patience = Patience { wait: handshake, full: handshake, resend: Duration::from_millis(5) };
    match wait_for_answer(sup, link, (sample.seq, t), &patience) {
        Some(((y, d), _)) => {
            line.push(0, y, d);
            let answered_in = clock.now().saturating_duration_since(t0);
            let ms = answered_in.as_secs_f64() * 1e3;
            link.notice(Level::Info, &format!("real-time clock started: state 0 answered in {ms:.1} ms"));
            link.clock_started(Some(answered_in));
            true
        }
        None => {
            link.notice(Level::Warn, &format!("real-time clock started without an answer to state 0 within {} s", s.lockstep_timeout));
            link.clock_started(None);
            false
        }
    }
}

/// Waits for the next tick, taking commands as they come; `state` is the current state's
/// (seq, stamp time), `first` the physics step the period starts at.
fn wait_for_tick(
    sup: &mut Supervisor,
    link: &mut dyn CommandLink,
    pace: &Pace,
    wall: &mut Wall,
    state: (u64, f64),
    first: u64,
    clock: &dyn Clock,
) {
    let tick = wall.next_tick;
    loop {
        take_commands(sup, link, pace, wall, state, first);
        let now = clock.now();
        if now >= tick {
            let late = now - tick;
            wall.timing.tick_lateness(late.as_secs_f64());
            if late > pace.period / 2 {
                sup.counters.overruns += 1;
            }
            // Ticks stay on the fixed grid: after a stall the missed periods are integrated
            // back to back (their commands count as missing), so sim time = wall time on
            // average, as for the physical seat a rig would be. The watchdog runs on the
            // wall clock (`wall_latency_s` in the report).
            wall.next_tick = tick + pace.period;
            return;
        }
        // One sleep to the tick, then one more pass over the commands: polling in between
        // only takes CPU from the DDS threads that carry the samples (measured: more lost
        // states with a 50 µs poll).
        clock.sleep_until(tick);
    }
}

/// One pass over the commands that have arrived, bounded: a flood of commands cannot hold the
/// tick off (at most 64 per pass). Each valid one is queued on the delay line.
fn take_commands(sup: &mut Supervisor, link: &mut dyn CommandLink, pace: &Pace, wall: &mut Wall, (seq, t): (u64, f64), first: u64) {
    for _ in 0..64 {
        let Some((cmd, arrived)) = link.read(None) else { break };
        let offer = sup.take(&cmd, seq, t, link);
        if let Some((y, d)) = offer.forces() {
            // Effective at the physics step after its arrival, counted from the start of
            // this period (nothing arrives in no time: at least step 1).
            let after = delay_steps(arrived.duration_since(wall.sent).as_secs_f64(), pace.dt).max(1);
            wall.line.push(first + after, y, d);
            wall.last_valid_wall = arrived;
            if matches!(offer, Offer::Current { .. }) {
                wall.answered = true;
                wall.timing.round_trip(arrived.duration_since(wall.sent).as_secs_f64());
                wall.timing.applied_delay(after as f64 * pace.dt);
            }
        }
    }
}

/// The yield-force changes of the period starting at step `first`: the delay line's, the
/// fallback's once no valid command has come for `command_timeout`, or the passive force of an
/// uncontrolled seat. Counts the state as missing when it went unanswered.
fn period_changes(
    sup: &mut Supervisor,
    link: &mut dyn CommandLink,
    pace: &Pace,
    wall: &mut Wall,
    t: f64,
    first: u64,
    clock: &dyn Clock,
) -> Vec<ForceChange> {
    if !pace.controlled {
        return vec![ForceChange { step: 0, yield_force: pace.passive, desired_force: pace.passive }];
    }
    if !wall.answered {
        sup.counters.commands_missing += 1;
    }
    let quiet = clock.now().saturating_duration_since(wall.last_valid_wall);
    if quiet > pace.timeout {
        let f = sup.fall_back(t, Some(quiet.as_secs_f64()), &pace.why, link);
        wall.line.clear();
        vec![ForceChange { step: 0, yield_force: f, desired_force: f }]
    } else {
        wall.line.take_period(first, pace.steps_per_period)
    }
}
