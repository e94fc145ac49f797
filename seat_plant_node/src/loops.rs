//! The two timing modes. Both step the same `seat_sim::Simulation` one control period at a
//! time with F0 held, so a lockstep run equals the offline engine's run with the same period.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ros2_client::Node;
use ros_node_kit::{rosout, LogLevel};
use seat_msgs::msg::SeatState;
use seat_sim::Simulation;

use crate::gate::{CommandGate, Offer};
use crate::io::Io;
use crate::settings::RunSettings;

/// How a run ended.
pub struct Outcome {
    pub sim: Simulation,
    pub gate: CommandGate,
    /// Stopped early by SIGINT/SIGTERM.
    pub interrupted: bool,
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

fn fall_back(node: &Node, gate: &mut CommandGate, timeout: f64, t: f64) -> f64 {
    if gate.enter_fallback() {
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
    let mut interrupted = false;
    while !sim.is_finished() {
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        let t_pub = Instant::now();
        let state = io.publish_sample(&sim);
        gate.counters.states_published += 1;
        let pub_dt = t_pub.elapsed();
        let (f0, desired) = if controlled {
            let wait = if gate.in_fallback() { Duration::from_millis(1) } else { timeout };
            let t_wait = Instant::now();
            let answer = wait_for_answer(node, io, &mut gate, &state, wait, resend).await;
            if t_wait.elapsed() > Duration::from_millis(3) || pub_dt > Duration::from_millis(3) {
                tracing::debug!("state {}: publish took {:?}, answer took {:?}", state.seq, pub_dt, t_wait.elapsed());
            }
            match answer {
                Some(fd) => fd,
                None => {
                    gate.counters.commands_missing += 1;
                    let f = fall_back(node, &mut gate, s.lockstep_timeout, state_time(&state));
                    (f, f)
                }
            }
        } else {
            let f = sim.passive_yield_force();
            (f, f)
        };
        sim.advance(f0, desired)?;
    }
    Ok(Outcome { sim, gate, interrupted })
}

fn state_time(s: &SeatState) -> f64 {
    seat_node::stamp_seconds(&s.header)
}

async fn wait_for_answer(node: &Node, io: &mut Io, gate: &mut CommandGate, state: &SeatState, wait: Duration, resend: Duration) -> Option<(f64, f64)> {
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
pub async fn realtime(node: &Node, io: &mut Io, s: &RunSettings, stop: &AtomicBool) -> Result<Outcome, seat_sim::RunError> {
    let mut sim = Simulation::new(&s.cfg, s.spec.clone())?;
    let mut gate = CommandGate::new(s.cfg.mr_damper.max_yield_force, s.fallback_yield_force);
    let controlled = s.suspension.is_controlled();
    let period = Duration::from_secs_f64(s.spec.control_period);
    let timeout = Duration::from_secs_f64(s.command_timeout);
    let mut tick = tokio::time::interval(period);
    // Keep the average rate: a late tick is followed by quick ones (counted as overruns).
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Burst);
    tick.tick().await;
    let mut held = sim.passive_yield_force();
    let mut desired = held;
    let mut last_valid = Instant::now();
    let mut state = io.publish_sample(&sim);
    gate.counters.states_published += 1;
    let mut answered = false;
    let mut interrupted = false;
    while !sim.is_finished() {
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        tokio::select! {
            scheduled = tick.tick() => {
                if scheduled.elapsed() > period {
                    gate.counters.overruns += 1;
                }
                let f0 = if controlled {
                    if !answered {
                        gate.counters.commands_missing += 1;
                    }
                    if last_valid.elapsed() > timeout {
                        fall_back(node, &mut gate, s.command_timeout, state_time(&state))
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
            }
            r = io.commands.async_take(), if controlled => {
                let Ok((cmd, _)) = r else { continue };
                let topic = io.names.commands.clone();
                io.record(&topic, &cmd, state_time(&state));
                let offer = gate.offer(&cmd, state.seq);
                if matches!(offer, Offer::Current { .. }) {
                    answered = true;
                }
                if let Some((y, d)) = apply_offer(node, &mut gate, &offer) {
                    held = y;
                    desired = d;
                    last_valid = Instant::now();
                }
            }
        }
    }
    Ok(Outcome { sim, gate, interrupted })
}
