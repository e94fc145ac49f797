//! One run's typed settings, read from the plant's parameters ([`crate::params`]). Every
//! quantity has one parameter, checked against its one range in `seat_config::limits`, whatever
//! the scenario (a bad value is refused when it is set, not when a later run needs it); errors
//! name the parameter and its allowed range.

use seat_config::{check_pulse, check_window, Config, ModelConfig, Occupant};
use seat_loop::{LoopSettings, Mode};
use seat_node::param_table::Values;
use seat_node::NodeError;
use seat_physics::{Excitation, FloorTable, Suspension};
use seat_sim::RunSpec;

use crate::params::{self as P, GravitySetting, Params, Scenario};

/// One run's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    pub model: ModelConfig,
    pub suspension: Suspension,
    pub scenario: Scenario,
    pub spec: RunSpec,
    pub pacing: LoopSettings,
    /// After the controller matched, wait this long for discovery traffic to die down, s.
    pub discovery_settle: f64,
    pub startup_timeout: f64,
    pub output_dir: String,
    pub exit_after_run: bool,
    pub publish_clock: bool,
    /// Sim time between two /clock messages, s (0: every control period).
    pub clock_period: f64,
    /// Sim time between two CSV rows, s (0: every physics step).
    pub record_period: f64,
    /// Real time: the loop thread asks for SCHED_FIFO 50 and locked memory.
    pub realtime_scheduling: bool,
    /// `publish_sensors`: the rig's instruments ([sensors] of the config) on their topics.
    pub sensors: Option<SensorSetup>,
    /// A controlled run with a larger share of its periods on the fail-safe fails.
    pub max_fallback_share: f64,
    /// `controller_writer`: the only participant obeyed (None: the first writer of the run).
    pub controller_writer: Option<[u8; 12]>,
    pub rebind_after: f64,
}

/// What the DAQ of a run needs besides the run: its configuration and the rest stroke (the
/// pre-trigger record's stroke reading).
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSetup {
    pub sensors: seat_config::Sensors,
    pub rest_stroke: f64,
}

fn err(name: &str, why: String) -> NodeError {
    NodeError::Param { name: name.into(), why }
}

/// Builds (and so validates) a run from the parameters.
pub fn run_settings(base: &Config, p: &Params) -> Result<RunSettings, NodeError> {
    let v = Values(p);
    let occupant: Occupant = v.choice(&P::OCCUPANT)?;
    let mut cfg = base.clone();
    cfg.model = occupant.apply(&seat_node::config_from_parameters(&base.model, p)?);
    cfg.scenario.crash.pulse_shape = v.choice(&P::PULSE_SHAPE)?;
    let mode: Mode = v.choice(&P::MODE)?;
    let suspension: Suspension = v.choice(&P::SUSPENSION)?;
    window(&v, mode, &mut cfg)?;
    let scenario: Scenario = v.choice(&P::SCENARIO)?;
    let spec = run_spec(&v, &cfg, suspension, scenario)?;
    let pacing = LoopSettings {
        mode,
        lockstep_timeout: v.number(&P::LOCKSTEP_TIMEOUT)?,
        command_timeout: v.number(&P::COMMAND_TIMEOUT)?,
        fallback_yield_force: v.yield_force(&P::FALLBACK_YIELD_FORCE, &cfg.model)?,
        command_delay: v.number(&P::COMMAND_DELAY)?,
    };
    Ok(RunSettings {
        sensors: sensor_setup(&v, &cfg, &spec)?,
        max_fallback_share: v.number(&P::MAX_FALLBACK_SHARE)?,
        controller_writer: v.guid_prefix(&P::CONTROLLER_WRITER)?,
        rebind_after: v.number(&P::CONTROLLER_REBIND_AFTER)?,
        suspension,
        scenario,
        spec,
        pacing,
        discovery_settle: v.number(&P::DISCOVERY_SETTLE)?,
        startup_timeout: v.number(&P::STARTUP_TIMEOUT)?,
        output_dir: v.text(&P::OUTPUT_DIR)?,
        exit_after_run: v.flag(&P::EXIT_AFTER_RUN)?,
        publish_clock: v.flag(&P::PUBLISH_CLOCK)?,
        clock_period: v.number(&P::CLOCK_PERIOD)?,
        record_period: v.number(&P::RECORD_PERIOD)?,
        realtime_scheduling: v.flag(&P::REALTIME_SCHEDULING)?,
        model: cfg.model,
    })
}

/// The run window into `cfg`: step, the mode's control period, duration, checked together.
fn window(v: &Values, mode: Mode, cfg: &mut Config) -> Result<(), NodeError> {
    let step = v.number(&P::PHYSICS_STEP)?;
    let lockstep_period = v.number(&P::CONTROL_PERIOD)?;
    let realtime_period = v.number(&P::REALTIME_PERIOD)?;
    let (period_name, period) = match mode {
        Mode::Lockstep => (P::CONTROL_PERIOD.name, lockstep_period),
        Mode::Realtime => (P::REALTIME_PERIOD.name, realtime_period),
    };
    let duration = v.number(&P::RUN_DURATION)?;
    check_window((P::RUN_DURATION.name, duration), (P::PHYSICS_STEP.name, step), (period_name, period))?;
    (cfg.numerics.time_step, cfg.numerics.control_period) = (step, period);
    cfg.scenario.crash.run_duration = duration;
    Ok(())
}

/// The run's excitation and gravity (every scenario's parameters checked, whichever runs).
fn run_spec(v: &Values, cfg: &Config, suspension: Suspension, scenario: Scenario) -> Result<RunSpec, NodeError> {
    let sink_rate = v.number(&P::SINK_RATE)?;
    let ts = v.number(&P::SHOCK_DURATION)?;
    let frequency = v.number(&P::VIBRATION_FREQUENCY)?;
    let amplitude = v.number(&P::VIBRATION_AMPLITUDE)?;
    let gravity: GravitySetting = v.choice(&P::GRAVITY)?;
    let floor_csv = v.text(&P::FLOOR_CSV)?;
    let mut spec = RunSpec::crash(cfg, suspension, sink_rate, ts);
    match scenario {
        Scenario::Crash => check_pulse((P::SHOCK_DURATION.name, ts), (P::RUN_DURATION.name, cfg.scenario.crash.run_duration))?,
        Scenario::Vibration => {
            spec.excitation = Excitation::Sinusoid { amplitude, frequency };
            spec.gravity = cfg.scenario.vibration.gravity;
        }
        Scenario::FloorCsv => spec.excitation = Excitation::Table(floor_table(&floor_csv, sink_rate)?),
    }
    if let GravitySetting::Fixed(g) = gravity {
        spec.gravity = g;
    }
    Ok(spec)
}

/// The measured pulse of `floor_csv` (a warning when its Δv and the sink rate disagree).
fn floor_table(path: &str, sink_rate: f64) -> Result<FloorTable, NodeError> {
    let name = P::FLOOR_CSV.name;
    if path.is_empty() {
        return Err(err(name, "scenario floor_csv needs a CSV path".into()));
    }
    let table = FloorTable::from_csv(std::path::Path::new(path), sink_rate).map_err(|e| err(name, e.to_string()))?;
    if let Some(why) = table.velocity_change_mismatch() {
        tracing::warn!("floor_csv {path}: {why} (sink_rate is the pulse's initial velocity)");
    }
    Ok(table)
}

/// `publish_sensors`: the DAQ's setup, refused now, naming the channel, if a rate is off the
/// physics step's grid.
fn sensor_setup(v: &Values, cfg: &Config, spec: &RunSpec) -> Result<Option<SensorSetup>, NodeError> {
    if !v.flag(&P::PUBLISH_SENSORS)? {
        return Ok(None);
    }
    let sink_rate = v.number(&P::SINK_RATE)?;
    seat_sensors::Daq::new(&cfg.sensors, spec.time_step, sink_rate).map_err(|e| err(P::PUBLISH_SENSORS.name, e.to_string()))?;
    let rest_stroke = seat_physics::Plant::new(&cfg.model, spec.suspension, spec.gravity).rest_stroke();
    Ok(Some(SensorSetup { sensors: cfg.sensors.clone(), rest_stroke }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{defaults, descriptors, is_model_parameter, refusal, CONTROLLER_ONLY};
    use ros2_client::ParameterValue;
    use seat_studies::{closed_loop_delayed, RclfController};

    fn set(p: &mut Params, name: &str, v: ParameterValue) {
        p.iter_mut().find(|(n, _)| n == name).unwrap_or_else(|| panic!("{name} not declared")).1 = v;
    }

    fn history_of(s: &RunSettings, suspension: Suspension) -> Vec<f64> {
        let mut spec = s.spec.clone();
        spec.suspension = suspension;
        // The controller is another node with its own parameters: the paper's, fixed here.
        let mut c = RclfController::from_model(&ModelConfig::default()).unwrap();
        // As the lockstep loop integrates it (an injected command_delay included).
        let delay = seat_loop::delay_steps(s.pacing.command_delay, spec.time_step);
        let sim = closed_loop_delayed(&s.model, spec, &mut c, delay).unwrap();
        let h = sim.history();
        h.time.iter().chain(&h.stroke).chain(h.acceleration.iter().flatten()).copied().collect()
    }

    /// Another valid value of a parameter, and the (parameter, value) pairs that make it matter
    /// (a vibration frequency only matters in a vibration run).
    fn another(name: &str, v: &ParameterValue, csv: [&str; 2]) -> (ParameterValue, Vec<(&'static str, ParameterValue)>) {
        let s = |x: &str| ParameterValue::String(x.into());
        let none = Vec::new();
        match (name, v) {
            ("mode", _) => (s("realtime"), none),
            ("suspension", _) => (s("hydraulic"), none),
            ("scenario", _) => (s("vibration"), none),
            ("pulse_shape", _) => (s("triangle"), none),
            ("occupant", _) => (s("hybrid3-95m"), none),
            ("controller_writer", _) => (s("01.0f.1a.2b.3c.4d.5e.6f.70.81.92.a3"), none),
            ("gravity", _) => (s("static"), none),
            ("floor_csv", _) => (s(csv[1]), vec![("scenario", s("floor_csv")), ("floor_csv", s(csv[0]))]),
            ("output_dir", _) => (s("/tmp/elsewhere"), none),
            ("model.upper_torso.k3_reading", _) => (s("compression_secant"), none),
            // Eq. 12's origin matters only under weight (the rest stroke is 0 without).
            ("model.mr_damper.displacement_origin", _) => (s("free_length"), vec![("gravity", s("static"))]),
            ("control_period", _) => (ParameterValue::Double(2e-4), none),
            ("realtime_period", _) => (ParameterValue::Double(2e-3), vec![("mode", s("realtime"))]),
            ("physics_step", _) => (ParameterValue::Double(5e-5), none),
            ("fallback_yield_force", _) => (ParameterValue::Double(100.0), vec![("mode", s("realtime"))]),
            ("command_timeout", _) => (ParameterValue::Double(0.05), vec![("mode", s("realtime"))]),
            ("realtime_scheduling", _) => (ParameterValue::Boolean(false), vec![("mode", s("realtime"))]),
            ("command_delay", _) => (ParameterValue::Double(0.002), none),
            ("max_fallback_share", _) => (ParameterValue::Double(0.5), vec![("mode", s("realtime"))]),
            ("clock_period", _) => (ParameterValue::Double(0.01), none),
            ("record_period", _) => (ParameterValue::Double(0.001), none),
            ("vibration_frequency" | "vibration_amplitude", ParameterValue::Double(x)) => {
                (ParameterValue::Double(x * 0.9), vec![("scenario", s("vibration"))])
            }
            ("model.mr_damper.max_yield_force", ParameterValue::Double(x)) => (ParameterValue::Double(x * 1.1), none),
            // The spine is never stretched past the threshold in the paper's crash: the stiff
            // branch of Eq. 10 matters when read on compression.
            ("model.upper_torso.k3_threshold", ParameterValue::Double(x)) => {
                (ParameterValue::Double(x * 0.9), vec![("model.upper_torso.k3_reading", s("compression_secant"))])
            }
            ("model.upper_torso.k3_stiff", ParameterValue::DoubleArray(a)) => (
                ParameterValue::DoubleArray(a.iter().map(|x| x * 0.9).collect()),
                vec![("model.upper_torso.k3_reading", s("compression_secant"))],
            ),
            (_, ParameterValue::Double(x)) => (ParameterValue::Double(if *x == 0.0 { 1.0 } else { x * 0.9 }), none),
            (_, ParameterValue::DoubleArray(a)) => (ParameterValue::DoubleArray(a.iter().map(|x| x * 0.9).collect()), none),
            (_, ParameterValue::Boolean(b)) => (ParameterValue::Boolean(!b), none),
            (_, other) => panic!("{name}: no other value for {other:?}"),
        }
    }

    /// The loop's parameters that act when the controller goes quiet: changing one must change
    /// what [`loop_behaviour`] shows. (`lockstep_timeout` is how long lockstep waits on the wall
    /// clock, which only the pair's tests see: tests/pair/test_faults.py.)
    const LOOP_LEVEL: [&str; 3] = ["command_timeout", "fallback_yield_force", "max_fallback_share"];

    /// What the plant's loop does with `s` (in memory, real time on a manual clock) when the
    /// paper's controller goes quiet from 20 to 60 ms: the counters, the fallback's timing, the
    /// yield force applied, and the judgement of the run.
    fn loop_behaviour(s: &RunSettings) -> String {
        use seat_studies::SeatController as _;
        assert_eq!(s.pacing.mode, seat_loop::Mode::Realtime, "the loop-level probes run in real time");
        let mut law = RclfController::from_model(&ModelConfig::default()).unwrap();
        let clock = seat_loop::clock::ManualClock::default();
        let mut link = seat_loop::MemoryLink::new(Box::new(move |x| {
            let (yield_force, desired_force) = law.command(x).ok()?;
            let quiet = x.time >= 0.02 - 1e-9 && x.time < 0.06 - 1e-9;
            (!quiet).then_some(seat_loop::Command { state_seq: x.seq, yield_force, desired_force })
        }))
        .on_clock(clock.clone(), std::time::Duration::from_micros(30));
        let stop = std::sync::atomic::AtomicBool::new(false);
        let out = seat_loop::run_on(&s.model, s.spec.clone(), &s.pacing, &mut link, &stop, &clock).unwrap();
        let (summary, result) = out.finish(&s.model);
        let info = seat_loop::RunInfo { mode: s.pacing.mode, scenario: "crash", wall_time_s: 0.0 };
        let rep = seat_loop::RunReport::new(&info, &summary, &result);
        let problems = crate::judge::problems(&rep, s);
        format!("{:?} {:?} {:?} {problems:?}", rep.counters, rep.fallback_times, result.history.yield_force_command)
    }

    /// Parameters that feed the simulated physics: changing one must change the time history.
    /// (`model.mr_damper.max_yield_force` is the command gate's F_max here: it changes which
    /// commands are applied, tested in seat_loop's supervisor, not the physics.)
    fn feeds_the_physics(name: &str) -> bool {
        (name.starts_with("model.") && name != "model.mr_damper.max_yield_force")
            || matches!(
                name,
                "suspension"
                    | "scenario"
                    | "pulse_shape"
                    | "occupant"
                    | "gravity"
                    | "floor_csv"
                    | "sink_rate"
                    | "shock_duration"
                    | "vibration_frequency"
                    | "vibration_amplitude"
                    | "run_duration"
                    | "control_period"
                    | "realtime_period"
                    | "physics_step"
                    | "mode"
                    | "command_delay"
            )
    }

    #[test]
    fn every_parameter_changes_the_run_or_is_refused_with_a_reason() {
        let dir = std::env::temp_dir().join(format!("plant-params-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // 30 and 40 ms, 6.71 m/s half-sines written as measured pulses.
        let csv = [0.03, 0.04].map(|ts: f64| {
            let path = dir.join(format!("pulse_{ts}.csv"));
            let mut text = String::from("time_s,acceleration_m_s2\n");
            for k in 0..=(ts / 1e-4).round() as u32 {
                let t = k as f64 * 1e-4;
                text += &format!("{t},{}\n", -6.71 * std::f64::consts::PI / (2.0 * ts) * (std::f64::consts::PI * t / ts).sin());
            }
            std::fs::write(&path, text).unwrap();
            path.display().to_string()
        });
        let cfg = Config::default();
        let defaults = defaults(&cfg, "");
        assert!(defaults
            .iter()
            .all(|(n, _)| !n.starts_with("model.crash") && !n.starts_with("model.numerics") && !n.starts_with("model.vibration")));
        assert!(CONTROLLER_ONLY.iter().all(|k| defaults.iter().all(|(n, _)| n != &format!("model.{k}"))));
        let mut refused = Vec::new();
        for (name, value) in &defaults {
            if name == "start_run" {
                // The trigger: not a setting of the run but the start of one (main.rs; over DDS
                // in tests/driver/test_parameters.py). It must never be refused.
                assert_eq!(refusal(name, true), None);
                continue;
            }
            if let Some(why) = refusal(name, false) {
                assert!(why.contains(name.as_str()) && why.contains("start-up"), "{name}: {why}");
                refused.push(name.clone());
                continue;
            }
            let (other, context) = another(name, value, [&csv[0], &csv[1]]);
            let mut before = defaults.clone();
            for (k, v) in &context {
                set(&mut before, k, v.clone());
            }
            let mut after = before.clone();
            set(&mut after, name, other.clone());
            let a = run_settings(&cfg, &before).unwrap_or_else(|e| panic!("{name} context: {e}"));
            let b = run_settings(&cfg, &after).unwrap_or_else(|e| panic!("{name} = {other:?} refused: {e}"));
            assert_ne!(a, b, "{name}: setting it to {other:?} changes nothing");
            if feeds_the_physics(name) {
                let changed = if name == "suspension" {
                    history_of(&a, a.suspension) != history_of(&b, b.suspension)
                } else {
                    Suspension::ALL.iter().any(|&s| history_of(&a, s) != history_of(&b, s))
                };
                assert!(changed, "{name}: accepted, but no suspension's time history changes");
            }
            if LOOP_LEVEL.contains(&name.as_str()) {
                assert_ne!(loop_behaviour(&a), loop_behaviour(&b), "{name}: accepted, but the loop does the same");
            }
        }
        assert_eq!(refused, ["autostart", "model_config_file"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn every_parameter_describes_itself_from_the_limits_table() {
        use ros2_client::parameters::NumericRange;
        let cfg = Config::default();
        let d = descriptors(&cfg);
        let names: Vec<String> = defaults(&cfg, "").into_iter().map(|(n, _)| n).collect();
        assert_eq!(d.iter().map(|x| x.name.clone()).collect::<Vec<_>>(), names);
        for x in &d {
            assert!(x.description.len() > 10, "{}: {:?}", x.name, x.description);
            assert_eq!(x.read_only, refusal(&x.name, false).is_some(), "{}", x.name);
        }
        let get = |n: &str| d.iter().find(|x| x.name == n).unwrap();
        let s = get("sink_rate");
        assert!(s.description.contains("sink rate") && s.description.ends_with("[m/s]"), "{s:?}");
        assert_eq!(s.additional_constraints, "finite, (0, 100] m/s");
        assert_eq!(s.range, NumericRange::FloatingPointRange { from_value: 0.0, to_value: 100.0, step: 0.0 });
        let m = get("model.pelvis.mass");
        assert!(m.description.contains("M2") && m.description.ends_with("[kg]"), "{m:?}");
        assert_eq!(m.range, NumericRange::NotSpecified, "> 0 kg has no upper end");
        assert!(get("model_config_file").read_only && get("model_config_file").additional_constraints.contains("start-up"));
        assert!(get("mode").description.contains("lockstep"));
    }

    #[test]
    fn defaults_make_the_papers_crash() {
        let cfg = Config::default();
        let r = run_settings(&cfg, &defaults(&cfg, "")).unwrap();
        assert_eq!(r.pacing.mode, Mode::Lockstep);
        assert_eq!(r.suspension, Suspension::SemiActive);
        assert_eq!(r.spec, RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03));
    }

    #[test]
    fn bad_parameters_are_named_with_their_range() {
        let cfg = Config::default();
        for (name, v, expect) in [
            ("suspension", ParameterValue::String("air".into()), &["hydraulic, passive-mr"][..]),
            ("sink_rate", ParameterValue::Double(f64::NAN), &["sink_rate", "(0, 100] m/s"]),
            ("control_period", ParameterValue::Double(1.5e-4), &["control_period", "physics_step", "whole multiple"]),
            ("fallback_yield_force", ParameterValue::Double(-5.0), &["fallback_yield_force", ">= 0 N"]),
            ("fallback_yield_force", ParameterValue::Double(2000.0), &["fallback_yield_force", "max_yield_force"]),
            ("model.head.mass", ParameterValue::Double(0.0), &["head.mass", "> 0 kg"]),
            ("mode", ParameterValue::String("fast".into()), &["lockstep, realtime"]),
            ("vibration_frequency", ParameterValue::Double(500.0), &["vibration_frequency", "(0, 100] Hz"]),
            ("shock_duration", ParameterValue::Double(0.4), &["shock_duration", "run_duration"]),
            ("pulse_shape", ParameterValue::String("square".into()), &["pulse_shape", "half_sine, triangle"]),
            ("occupant", ParameterValue::String("hybrid3-99m".into()), &["occupant", "hybrid3-5f", "20 to 200"]),
            ("occupant", ParameterValue::String("300kg".into()), &["occupant", "20 to 200"]),
            ("controller_writer", ParameterValue::String("0102".into()), &["controller_writer", "24 hex digits"]),
            ("gravity", ParameterValue::String("up".into()), &["gravity", "auto", "static"]),
        ] {
            let mut p = defaults(&cfg, "");
            set(&mut p, name, v);
            let e = run_settings(&cfg, &p).unwrap_err().to_string();
            assert!(expect.iter().all(|x| e.contains(x)), "{name}: {e}");
        }
        assert!(is_model_parameter("model.pelvis.mass") && !is_model_parameter("sink_rate"));
        assert!(refusal("model.pelvis.mass", true).is_some() && refusal("model.pelvis.mass", false).is_none());
    }

    #[test]
    fn every_numeric_parameter_at_and_beyond_its_edges_is_run_or_refused_by_name() {
        // The edges of each range, the next f64 beyond them, and NaN/inf: either a run or an
        // error naming the parameter, never a panic or a silently clamped value.
        let cfg = Config::default();
        let table = crate::params::numeric();
        let mut tried = 0;
        for (name, limit) in table {
            let (lo, hi) = limit.bounds();
            let mut values = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
            for edge in [lo, hi].into_iter().flatten() {
                values.extend([edge, edge.next_down(), edge.next_up()]);
            }
            for v in values {
                let mut p = defaults(&cfg, "");
                set(&mut p, name, ParameterValue::Double(v));
                tried += 1;
                match run_settings(&cfg, &p) {
                    Ok(_) => assert!(limit.contains(v), "{name} = {v} accepted outside {}", limit.allowed()),
                    Err(e) => {
                        let e = e.to_string();
                        assert!(e.contains(name), "{name} = {v}: error does not name it: {e}");
                    }
                }
            }
        }
        assert!(tried >= 70, "{tried}");
    }

    #[test]
    fn a_run_too_long_to_record_is_refused_naming_both_parameters() {
        // Each value alone is in range; together they would need 3.6e9 steps of history.
        let cfg = Config::default();
        let mut p = defaults(&cfg, "");
        set(&mut p, "physics_step", ParameterValue::Double(1e-6));
        set(&mut p, "run_duration", ParameterValue::Double(3600.0));
        let e = run_settings(&cfg, &p).unwrap_err().to_string();
        assert!(e.contains("run_duration") && e.contains("physics_step") && e.contains("at most"), "{e}");
    }
}
