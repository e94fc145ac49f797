//! Both timing modes against an in-memory link, no DDS: the loop logic alone.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use seat_config::Config;
use seat_loop::clock::ManualClock;
use seat_loop::{run, run_on, Command, Level, LoopSettings, MemoryLink, Mode};
use seat_sim::{History, RunSpec, Suspension};
use seat_studies::{closed_loop_delayed, offline_simulation, RclfController, SeatController};

/// The paper's controller answering in memory, quiet from sim time `quiet_from` on.
fn controller(cfg: &Config, quiet_from: f64) -> MemoryLink {
    controller_quiet(cfg, quiet_from, f64::INFINITY)
}

/// The paper's controller answering in memory, quiet for the states in [from, to) s.
fn controller_quiet(cfg: &Config, from: f64, to: f64) -> MemoryLink {
    let mut c = RclfController::from_model(&cfg.model).unwrap();
    MemoryLink::new(Box::new(move |s| {
        let (yield_force, desired_force) = c.command(s).ok()?;
        let quiet = s.time >= from - 1e-9 && s.time < to - 1e-9;
        (!quiet).then_some(Command { state_seq: s.seq, yield_force, desired_force })
    }))
}

fn settings(mode: Mode) -> LoopSettings {
    LoopSettings { mode, lockstep_timeout: 0.5, command_timeout: 0.02, fallback_yield_force: 0.0, command_delay: 0.0 }
}

fn assert_same_history(a: &History, b: &History) {
    assert_eq!(a.len(), b.len());
    for i in 0..a.len() {
        // Debug of f64 is its shortest round-trip form: equal strings = equal bits.
        assert_eq!(format!("{:?}", a.row(i)), format!("{:?}", b.row(i)), "step {i}");
    }
}

/// The defaults with the paper's 0.15 s window (the counts below are 1500 periods of 0.1 ms).
fn paper_window() -> Config {
    let mut cfg = Config::default();
    cfg.scenario.crash.run_duration = 0.15;
    cfg
}

#[test]
fn lockstep_in_memory_equals_the_offline_engine_bit_for_bit() {
    let cfg = paper_window();
    for s in Suspension::ALL {
        let spec = RunSpec::crash(&cfg, s, 6.71, 0.03);
        let mut link = controller(&cfg, f64::INFINITY);
        let out = run(&cfg.model, spec.clone(), &settings(Mode::Lockstep), &mut link, &AtomicBool::new(false)).unwrap();
        let offline = offline_simulation(&cfg, spec).unwrap();
        assert_same_history(out.sim.history(), offline.history());
        let c = out.supervisor.counters;
        assert_eq!(c.states_published, 1500);
        let answered = if s.is_controlled() { 1500 } else { 0 };
        assert_eq!((c.commands_received, c.commands_missing, c.fallback_activations), (answered, 0, 0), "{s:?}");
        assert_eq!(link.sent.len(), 1500);
        assert_eq!(link.received.len() as u64, answered);
    }
}

#[test]
fn lockstep_falls_back_when_the_controller_goes_quiet() {
    let cfg = paper_window();
    let spec = RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03);
    let mut link = controller(&cfg, 0.05);
    let mut s = settings(Mode::Lockstep);
    (s.lockstep_timeout, s.fallback_yield_force) = (0.004, 250.0);
    let out = run(&cfg.model, spec, &s, &mut link, &AtomicBool::new(false)).unwrap();
    let (sum, result) = out.finish(&cfg.model);
    let c = sum.counters;
    // States 0..=499 (t < 50 ms) are answered; the 1000 after are missing and on the fallback
    // (each waiting 1 ms for an answer that never comes).
    assert_eq!((c.commands_received, c.commands_missing, c.fallback_periods, c.fallback_activations), (500, 1000, 1000, 1));
    assert!(sum.fallback_active_at_end);
    let first = sum.fallback_times.first_fallback_s.unwrap();
    assert!((first - 0.05).abs() < 1e-9, "{first}");
    assert!((sum.fallback_times.last_valid_before_fallback_s.unwrap() - 0.0499).abs() < 1e-9);
    let h = &result.history;
    assert!(h.time.iter().zip(&h.yield_force_command).all(|(t, f)| *t < 0.05 - 1e-9 || *f == 250.0));
    assert!(link.notices.iter().any(|(l, m)| *l == Level::Warn && m.contains("fail-safe") && m.contains("250 N")), "{:?}", link.notices);
}

#[test]
fn lockstep_closes_the_loop_again_when_the_controller_comes_back() {
    // Quiet for the states of 50-60 ms (a stalled controller, lost packets), then answering.
    let cfg = Config::default();
    let spec = RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03);
    let mut link = controller_quiet(&cfg, 0.05, 0.06);
    let mut s = settings(Mode::Lockstep);
    s.lockstep_timeout = 0.004;
    let t0 = std::time::Instant::now();
    let out = run(&cfg.model, spec, &s, &mut link, &AtomicBool::new(false)).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let (sum, result) = out.finish(&cfg.model);
    let c = sum.counters;
    assert_eq!((c.commands_missing, c.fallback_periods, c.fallback_activations), (100, 100, 1));
    assert!(!sum.fallback_active_at_end);
    assert!(link.notices.iter().any(|(_, m)| m.contains("leaving fallback")), "{:?}", link.notices);
    // On the fallback each state waited for its answer (1 ms), it did not race ahead: the 99
    // states after the first missing one took >= 99 ms of wall clock.
    assert!(wall >= 0.004 + 0.099, "{wall} s");
    // Closed loop from 60 ms on: the applied F0 follows the controller again (non-zero).
    let h = &result.history;
    let after: Vec<f64> = h.time.iter().zip(&h.yield_force_command).filter(|(t, _)| **t > 0.061).map(|(_, f)| *f).collect();
    assert!(after.iter().any(|f| *f > 100.0), "no yield force after the controller came back");
}

#[test]
fn lockstep_rejects_a_nan_command_and_counts_it() {
    let cfg = Config::default();
    let spec = RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03);
    let mut inner = controller(&cfg, f64::INFINITY);
    let mut link = MemoryLink::new(Box::new(move |s| {
        inner.write(s, &[0.0; 5]);
        let (mut c, _) = inner.read(None)?;
        if s.seq == 10 {
            c.yield_force = f64::NAN;
        }
        Some(c)
    }));
    let mut s = settings(Mode::Lockstep);
    s.lockstep_timeout = 0.004;
    let out = run(&cfg.model, spec, &s, &mut link, &AtomicBool::new(false)).unwrap();
    let c = out.supervisor.counters;
    assert_eq!((c.commands_rejected, c.commands_missing, c.fallback_activations), (1, 1, 1));
    // The next valid answer (state 11) ends the fallback: closed loop again.
    assert!(!out.supervisor.in_fallback());
    let rejected: Vec<_> = link.notices.iter().filter(|(_, m)| m.contains("rejected")).collect();
    assert!(rejected.len() == 1 && rejected[0].1.contains("`yield_force` = NaN N is out of range: allowed [0, 1500] N"), "{rejected:?}");
}

use seat_loop::CommandLink;

/// The plant's own thread stops while it waits for the answer to state `seq` (SIGSTOP, a
/// debugger): its read wakes `freeze` after its deadline, and the answer (sent at once) is
/// only taken after that, as from a socket nobody read during the stop.
struct FrozenWhileWaiting {
    inner: MemoryLink,
    seq: u64,
    freeze: Duration,
    held: Option<Command>,
    /// Reads of the overdue state to let pass before the freeze (1: the freeze covers the
    /// wait's last slice, after the first re-send).
    skip: u32,
}

impl CommandLink for FrozenWhileWaiting {
    fn write(&mut self, sample: &seat_sim::SeatSample, acc: &[f64; 5]) {
        self.inner.write(sample, acc);
        if sample.seq == self.seq && self.held.is_none() {
            self.held = self.inner.read(None).map(|(c, _)| c);
        }
    }
    fn resend(&mut self) {
        self.inner.resend();
    }
    fn read(&mut self, deadline: Option<std::time::Instant>) -> Option<(Command, std::time::Instant)> {
        match (self.held, deadline) {
            (Some(_), Some(d)) if self.freeze > Duration::ZERO && self.skip > 0 => {
                self.skip -= 1;
                std::thread::sleep(d.saturating_duration_since(std::time::Instant::now()));
                None
            }
            (Some(c), Some(d)) if self.freeze > Duration::ZERO => {
                std::thread::sleep(d.saturating_duration_since(std::time::Instant::now()) + self.freeze);
                self.freeze = Duration::ZERO;
                self.inner.inject(c);
                None
            }
            _ => {
                self.held = None;
                self.inner.read(deadline)
            }
        }
    }
    fn notice(&mut self, level: Level, text: &str) {
        self.inner.notice(level, text);
    }
}

#[test]
fn lockstep_does_not_count_its_own_stall_against_the_controller() {
    let cfg = paper_window();
    let spec = RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03);
    // Frozen 20x OWN_STALL past a 4 ms deadline: without the rule, state 300 falls back.
    // Frozen over the wait's first slice (up to the first re-send, at 2 ms) or over its last
    // (from the re-send to the deadline).
    for skip in [0, 1] {
        let freeze = seat_loop::OWN_STALL * 20;
        let mut link = FrozenWhileWaiting { inner: controller(&cfg, f64::INFINITY), seq: 300, freeze, held: None, skip };
        let mut s = settings(Mode::Lockstep);
        s.lockstep_timeout = 0.004;
        let out = run(&cfg.model, spec.clone(), &s, &mut link, &AtomicBool::new(false)).unwrap();
        let c = out.supervisor.counters;
        assert_eq!((c.commands_received, c.commands_missing, c.fallback_activations, c.commands_late), (1500, 0, 0, 0), "skip {skip}");
        assert!(link.freeze.is_zero(), "the freeze never happened");
        assert!(link.inner.resent >= 1, "the overdue state was not re-sent");
        assert_same_history(out.sim.history(), offline_simulation(&cfg, spec.clone()).unwrap().history());
    }
}

#[test]
fn lockstep_with_an_injected_delay_equals_the_offline_engine_with_that_delay() {
    let cfg = Config::default();
    let spec = RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03);
    let undelayed = offline_simulation(&cfg, spec.clone()).unwrap();
    for delay in [2e-4, 2e-3, 0.0125] {
        let mut link = controller(&cfg, f64::INFINITY);
        let mut s = settings(Mode::Lockstep);
        s.command_delay = delay;
        let out = run(&cfg.model, spec.clone(), &s, &mut link, &AtomicBool::new(false)).unwrap();
        let steps = seat_loop::delay_steps(delay, cfg.numerics.time_step);
        let mut c = RclfController::from_model(&cfg.model).unwrap();
        let offline = closed_loop_delayed(&cfg.model, spec.clone(), &mut c, steps).unwrap();
        assert_same_history(out.sim.history(), offline.history());
        let timing = out.timing.summary();
        assert!((timing.applied_delay_s.unwrap().median - delay).abs() < 1e-12);
        // And the delay is felt: the seat's peak deceleration moves.
        let (_, r) = out.finish(&cfg.model);
        let base = undelayed.clone().finish(&cfg.model).measures.peaks.seat.decel_g;
        println!("command delay {delay} s: seat peak {:.3} g (undelayed {base:.3} g)", r.measures.peaks.seat.decel_g);
        assert!(r.measures.peaks.seat.decel_g != base);
    }
}

#[test]
fn realtime_in_memory_equals_the_offline_engine_with_one_step_of_delay() {
    // On a manual clock, each answer arrives 30 µs after its state (within the first physics
    // step of its period), so it takes effect at step 1 (0.1 ms): the real-time loop must then
    // equal the offline loop at 1 ms with a one-step transport delay, exactly, and tick on time.
    let mut cfg = Config::default();
    cfg.scenario.crash.run_duration = 0.06;
    cfg.numerics.control_period = 1e-3;
    let spec = RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03);
    let clock = ManualClock::default();
    let mut link = controller(&cfg, f64::INFINITY).on_clock(clock.clone(), Duration::from_micros(30));
    let out = run_on(&cfg.model, spec.clone(), &settings(Mode::Realtime), &mut link, &AtomicBool::new(false), &clock).unwrap();
    // Paced: 60 periods of 1 ms on the loop's clock, each tick on time.
    assert_eq!(clock.elapsed(), Duration::from_millis(60));
    let c = out.supervisor.counters;
    assert_eq!((c.states_published, c.commands_missing, c.fallback_activations, c.overruns), (60, 0, 0, 0));
    let mut ctl = RclfController::from_model(&cfg.model).unwrap();
    assert_same_history(out.sim.history(), closed_loop_delayed(&cfg.model, spec, &mut ctl, 1).unwrap().history());
    let t = out.timing.summary();
    assert_eq!(t.applied_delay_s.unwrap().max, 1e-4);
    assert_eq!(t.tick_lateness_s.unwrap().max, 0.0);
    let rt = t.round_trip_s.unwrap();
    assert!(rt.count == 59 && (rt.max - 30e-6).abs() < 1e-12, "{t:?}");
}

#[test]
fn realtime_on_a_manual_clock_falls_back_exactly_one_timeout_after_the_last_answer() {
    // The watchdog on the loop's clock: answers stop after the state at 30 ms; with a 10 ms
    // command_timeout the first fallback period is the first tick more than 10 ms after the last
    // answer's arrival (30 ms + 30 µs): the tick at 41 ms, ending the period of the state at
    // 40 ms, which runs on the fail-safe; nothing earlier.
    let mut cfg = Config::default();
    cfg.scenario.crash.run_duration = 0.06;
    cfg.numerics.control_period = 1e-3;
    let spec = RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03);
    let clock = ManualClock::default();
    let mut link = controller_quiet(&cfg, 0.0305, f64::INFINITY).on_clock(clock.clone(), Duration::from_micros(30));
    let mut s = settings(Mode::Realtime);
    s.command_timeout = 0.01;
    let out = run_on(&cfg.model, spec, &s, &mut link, &AtomicBool::new(false), &clock).unwrap();
    let (sum, _) = out.finish(&cfg.model);
    let c = sum.counters;
    assert_eq!(c.fallback_activations, 1, "{c:?}");
    let ev = sum.fallback_times.events[0];
    assert!((ev.at_s - 0.040).abs() < 1e-9 && ev.last_valid_s.is_some_and(|t| (t - 0.030).abs() < 1e-9), "{ev:?}");
    let latency = ev.wall_latency_s.unwrap();
    assert!((latency - (0.011 - 30e-6)).abs() < 1e-9, "{latency}");
    assert_eq!(c.fallback_periods, 20, "{c:?}");
}

#[test]
fn realtime_falls_back_within_the_command_timeout_of_the_last_command() {
    let mut cfg = Config::default();
    cfg.scenario.crash.run_duration = 0.1;
    cfg.numerics.control_period = 1e-3;
    let spec = RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03);
    let mut link = controller(&cfg, 0.03);
    let mut s = settings(Mode::Realtime);
    s.command_timeout = 0.01;
    let out = run(&cfg.model, spec, &s, &mut link, &AtomicBool::new(false)).unwrap();
    // The loop's own clock: how late its ticks started (a loaded machine delays them).
    let late = out.timing.summary().tick_lateness_s.unwrap().max;
    let (sum, _) = out.finish(&cfg.model);
    // The window the silenced controller opened is the last one (a tick stalled by more than
    // the 10 ms timeout before 29 ms, on a loaded machine, opens an earlier one: see the end).
    let ev = sum.fallback_times.events.last().expect("a fallback window");
    let (first, wall) = (ev.at_s, ev.wall_latency_s.unwrap());
    // Last answer to the state at 29 ms, taken at once (wall clock ~29 ms). Period k is decided
    // at the tick ending it (wall ~k + 1 ms), so the watchdog (> 10 ms quiet) trips for the
    // period starting at 38 ms on an idle machine, later (never earlier) on a busy one.
    assert_eq!(ev.last_valid_s, Some(0.029));
    assert!(wall > 0.01 && first >= 0.038 - 1e-9, "fallback at {first} s after {wall} s quiet");
    // And never later than the check at the next tick allows: the watchdog is read at every
    // tick, so it trips at most one period (1 ms) after the 10 ms timeout, plus however late
    // that tick started by the loop's own measure (its largest tick lateness), plus 0.2 ms for
    // the work of the tick itself; in sim time, as many periods after 38 ms as that lateness
    // spans.
    assert!(wall <= 0.01 + 1e-3 + late + 2e-4, "fallback after {wall} s quiet; ticks at most {late} s late");
    let periods_late = (late / 1e-3).ceil();
    assert!(first <= 0.039 + periods_late * 1e-3 + 1e-9, "fallback at {first} s; ticks at most {late} s late");
    assert!(sum.fallback_active_at_end);
    // Only that window, unless the loop's own clock saw a tick later than the timeout (the
    // only way to an earlier one): then the earlier windows' periods are missing too.
    if late <= 0.01 {
        assert_eq!(sum.counters.fallback_activations, 1);
        assert_eq!(sum.counters.commands_missing, 70);
    } else {
        assert!(sum.counters.fallback_activations >= 1 && sum.counters.commands_missing >= 70, "{:?}", sum.counters);
    }
}

#[test]
fn the_run_report_round_trips_through_json() {
    let mut cfg = Config::default();
    cfg.scenario.crash.run_duration = 0.1;
    let spec = RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03);
    let mut link = controller(&cfg, 0.05);
    let mut s = settings(Mode::Lockstep);
    s.lockstep_timeout = 0.002;
    let (summary, result) = run(&cfg.model, spec, &s, &mut link, &AtomicBool::new(false)).unwrap().finish(&cfg.model);
    let info = seat_loop::RunInfo { mode: Mode::Lockstep, scenario: "crash", wall_time_s: 1.25 };
    let rep = seat_loop::RunReport::new(&info, &summary, &result);
    assert_eq!((rep.sink_rate, rep.shock_duration, rep.counters.fallback_activations), (Some(6.71), Some(0.03), 1));
    let text = serde_json::to_string(&rep).unwrap();
    // The keys labs' scripts read stay where they were (flat measures, counters, fallback times).
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in
        ["event", "suspension", "mode", "sink_rate", "peaks", "forces_kN", "hic15", "end_stop", "counters", "fallback_times", "sim_time_s"]
    {
        assert!(v.get(key).is_some(), "{key} missing from {text}");
    }
    let back: seat_loop::RunReport = serde_json::from_str(&text).unwrap();
    assert_eq!(back, rep);
}
