//! The two timing modes. Both step the same `seat_sim::Simulation` one control period at a
//! time with F0 held, so a lockstep run equals the offline engine's run with the same period.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ros2_client::Node;
use ros_node_kit::{rosout, LogLevel};
use seat_msgs::msg::SeatState;
use seat_sim::Simulation;

use crate::gate::{CommandGate, FallbackEvent, FallbackTimes, Offer};
use crate::io::Io;
use crate::settings::RunSettings;

/// How a run ended.
pub struct Outcome {
    pub sim: Simulation,
    pub gate: CommandGate,
    /// Stopped early by SIGINT/SIGTERM.
    pub interrupted: bool,
    pub fallback_times: FallbackTimes,
}

fn apply_offer(node: &Node, gate: &mut CommandGate, offer: &Offer) -> Option<(f64, f64)> {
    match offer {
        Offer::Current { yield_force, desired_force } | Offer::Late { yield_force, desired_force } => {
            if gate.leave_fallback() {
                rosout(node, LogLevel::Info, "valid yield-force commands again: leaving fallback");
            }
            Some((*yield_force, *desired_force))
        }
        Offer::Duplicate => None,
        Offer::Rejected(why) => {
            let n = gate.counters.commands_rejected;
            if n <= 5 || n % 1000 == 0 {
                rosout(node, LogLevel::Warn, &format!("rejected (not applied, {n} so far): {why}"));
            }
            None
        }
    }
}

fn fall_back(
    node: &Node,
    gate: &mut CommandGate,
    timeout: f64,
    t: f64,
    times: &mut FallbackTimes,
    last_valid: Option<f64>,
    wall_latency: Option<f64>,
) -> f64 {
    if gate.enter_fallback() {
        times.record(FallbackEvent { at_s: t, last_valid_s: last_valid, wall_latency_s: wall_latency });
        rosout(
            node,
            LogLevel::Warn,
            &format!(
                "no valid yield-force command for {timeout} s (sim time {t:.4} s): fail-safe, applying fallback_yield_force = {} N",
                gate.fallback_yield_force
            ),
        );
    }
    gate.counters.fallback_periods += 1;
    gate.fallback_yield_force
}

/// Lockstep: publish state k, wait for the command answering k (semi-active only), integrate
/// one period, repeat. A state whose answer is overdue is re-sent every 5 ms; no answer within
/// `lockstep_timeout` (wall clock) is a missing command and engages the fallback, after which
/// each state waits at most 1 ms so a dead controller cannot stall the run.
pub async fn lockstep(node: &Node, io: &mut Io, s: &RunSettings, stop: &AtomicBool) -> Result<Outcome, seat_sim::RunError> {
    let mut sim = Simulation::new(&s.cfg, s.spec.clone())?;
    let mut gate = CommandGate::new(s.cfg.mr_damper.max_yield_force, s.fallback_yield_force);
    let controlled = s.suspension.is_controlled();
    let timeout = Duration::from_secs_f64(s.lockstep_timeout);
    // Re-send a state whose answer is overdue (best-effort samples can be lost): the controller
    // repeats its answer to a repeated state without stepping its lag twice.
    let resend = Duration::from_millis(5).min(timeout / 2);
    let mut times = FallbackTimes::default();
    let mut last_valid: Option<f64> = None;
    let mut interrupted = false;
    while !sim.is_finished() {
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        let state = io.publish_sample(&sim);
        gate.counters.states_published += 1;
        let t = state_time(&state);
        let (f0, desired) = if controlled {
            let answer = if gate.in_fallback() {
                // On fallback: do not wait (a dead controller must not stall the run), but take
                // any valid answer that has come in; it ends the fallback.
                drain_answers(node, io, &mut gate, &state)
            } else {
                wait_for_answer(node, io, &mut gate, &state, timeout, resend).await
            };
            match answer {
                Some(fd) => {
                    last_valid = Some(t);
                    fd
                }
                None => {
                    gate.counters.commands_missing += 1;
                    let f = fall_back(node, &mut gate, s.lockstep_timeout, t, &mut times, last_valid, None);
                    (f, f)
                }
            }
        } else {
            let f = sim.passive_yield_force();
            (f, f)
        };
        sim.advance(f0, desired)?;
    }
    Ok(Outcome { sim, gate, interrupted, fallback_times: times })
}

/// Takes every command already received, without waiting; the newest valid one wins.
fn drain_answers(node: &Node, io: &mut Io, gate: &mut CommandGate, state: &SeatState) -> Option<(f64, f64)> {
    let mut newest = None;
    while let Ok(Some((cmd, _))) = io.commands.take() {
        let topic = io.names.commands.clone();
        io.record(&topic, &cmd, state_time(state));
        let offer = gate.offer(&cmd, state.seq);
        if let Some(fd) = apply_offer(node, gate, &offer) {
            newest = Some(fd);
        }
    }
    newest
}

fn state_time(s: &SeatState) -> f64 {
    seat_node::stamp_seconds(&s.header)
}

async fn wait_for_answer(
    node: &Node,
    io: &mut Io,
    gate: &mut CommandGate,
    state: &SeatState,
    wait: Duration,
    resend: Duration,
) -> Option<(f64, f64)> {
    let deadline = tokio::time::Instant::now() + wait;
    let mut resend_at = tokio::time::Instant::now() + resend;
    loop {
        let wake = deadline.min(resend_at);
        tokio::select! {
            r = io.commands.async_take() => {
                let Ok((cmd, _)) = r else { continue };
                let topic = io.names.commands.clone();
                io.record(&topic, &cmd, state_time(state));
                let offer = gate.offer(&cmd, state.seq);
                let current = matches!(offer, Offer::Current { .. });
                let applied = apply_offer(node, gate, &offer);
                if current {
                    return applied;
                }
            }
            _ = tokio::time::sleep_until(wake) => {
                let now = tokio::time::Instant::now();
                if now >= deadline {
                    return None;
                }
                tracing::debug!("no answer to state {} yet: re-sending it", state.seq);
                io.republish_state(state);
                resend_at = now + resend;
            }
        }
    }
}

/// Real time: a wall-clock loop at the control period, physics substepped inside; applies the
/// newest valid command (zero-order hold), counts late and missing commands, falls back when
/// none has been valid for `command_timeout`.
///
/// The loop sleeps with the OS timer (tens of µs of slack) rather than tokio's, whose 1 ms
/// granularity makes a 1 kHz loop jitter by a whole period; it yields to the runtime once per
/// period so the shutdown signal is still seen. Commands are taken without blocking.
pub async fn realtime(node: &Node, io: &mut Io, s: &RunSettings, stop: &AtomicBool) -> Result<Outcome, seat_sim::RunError> {
    let mut sim = Simulation::new(&s.cfg, s.spec.clone())?;
    let mut gate = CommandGate::new(s.cfg.mr_damper.max_yield_force, s.fallback_yield_force);
    let controlled = s.suspension.is_controlled();
    let period = Duration::from_secs_f64(s.spec.control_period);
    let timeout = Duration::from_secs_f64(s.command_timeout);
    let mut times = FallbackTimes::default();
    let mut held = sim.passive_yield_force();
    let mut desired = held;
    let mut last_valid_wall = Instant::now();
    let mut last_valid: Option<f64> = None;
    let mut state = io.publish_sample(&sim);
    gate.counters.states_published += 1;
    let mut answered = false;
    if controlled {
        // Handshake before the clock starts: the first exchange on fresh DDS endpoints takes
        // 5-30 ms here (measured), which would trip a 20 ms watchdog at t = 0. Wait for the
        // answer to state 0 as lockstep does (bounded by lockstep_timeout), then start.
        let resend = Duration::from_millis(5);
        let t0 = Instant::now();
        if let Some((y, d)) = wait_for_answer(node, io, &mut gate, &state, Duration::from_secs_f64(s.lockstep_timeout), resend).await {
            held = y;
            desired = d;
            last_valid = Some(state_time(&state));
            answered = true;
            rosout(
                node,
                LogLevel::Info,
                &format!("real-time clock started: state 0 answered in {:.1} ms", t0.elapsed().as_secs_f64() * 1e3),
            );
        } else {
            rosout(node, LogLevel::Warn, &format!("real-time clock started without an answer to state 0 within {} s", s.lockstep_timeout));
        }
        last_valid_wall = Instant::now();
    }
    let mut interrupted = false;
    let mut next_tick = Instant::now() + period;
    while !sim.is_finished() {
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        // Wait for the next tick, taking commands as they come.
        let tick = next_tick;
        loop {
            while let Ok(Some((cmd, _))) = io.commands.take() {
                let topic = io.names.commands.clone();
                io.record(&topic, &cmd, state_time(&state));
                let offer = gate.offer(&cmd, state.seq);
                if matches!(offer, Offer::Current { .. }) {
                    answered = true;
                }
                if let Some((y, d)) = apply_offer(node, &mut gate, &offer) {
                    held = y;
                    desired = d;
                    last_valid_wall = Instant::now();
                    last_valid = Some(state_time(&state));
                }
            }
            let now = Instant::now();
            if now >= tick {
                if now - tick > period / 2 {
                    gate.counters.overruns += 1;
                }
                // Ticks stay on the fixed grid: after a stall the missed periods are integrated
                // back to back (their commands count as missing), so sim time = wall time on
                // average, as for the physical seat a rig would be. The watchdog runs on the
                // wall clock (`wall_latency_s` in the report).
                next_tick = tick + period;
                break;
            }
            // One sleep to the tick (the OS timer has tens of µs of slack), then one more pass
            // over the commands: polling in between only takes CPU from the DDS threads that
            // carry the samples (measured: more lost states with a 50 µs poll).
            std::thread::sleep(tick - now);
        }
        let f0 = if controlled {
            if !answered {
                gate.counters.commands_missing += 1;
            }
            let quiet = last_valid_wall.elapsed();
            if quiet > timeout {
                fall_back(node, &mut gate, s.command_timeout, state_time(&state), &mut times, last_valid, Some(quiet.as_secs_f64()))
            } else {
                held
            }
        } else {
            held
        };
        sim.advance(f0, if gate.in_fallback() { f0 } else { desired })?;
        if !sim.is_finished() {
            state = io.publish_sample(&sim);
            gate.counters.states_published += 1;
        }
        answered = false;
        tokio::task::yield_now().await;
    }
    Ok(Outcome { sim, gate, interrupted, fallback_times: times })
}
