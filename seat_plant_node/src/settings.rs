//! The plant's ROS parameters: their names, defaults (the paper's values, from the model
//! configuration) and the typed settings of one run built from them. Errors name the parameter
//! and its allowed range.

use ros2_client::ParameterValue;
use seat_config::ModelConfig;
use seat_node::{param_bool, param_f64, param_string, NodeError};
use seat_physics::{Excitation, FloorTable, Suspension};
use seat_sim::RunSpec;

pub type Params = Vec<(String, ParameterValue)>;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Deterministic sim time: publish state k, wait for its command, integrate, repeat.
    Lockstep,
    /// A wall-clock loop at `realtime_period`, applying the newest command.
    Realtime,
}

/// Parameters that define the model: refused while a run is in progress (a run must stay
/// one model from start to end).
pub fn is_model_parameter(name: &str) -> bool {
    name.starts_with(seat_node::MODEL_PREFIX) || name == "model_config_file" || name == "physics_step"
}

/// Every parameter with its default.
pub fn defaults(cfg: &ModelConfig, model_config_file: &str) -> Params {
    let s = |v: &str| ParameterValue::String(v.into());
    let d = ParameterValue::Double;
    let b = ParameterValue::Boolean;
    let mut p: Params = vec![
        ("mode".into(), s("lockstep")),
        ("suspension".into(), s("semi-active")),
        ("scenario".into(), s("crash")),
        ("sink_rate".into(), d(cfg.crash.sink_rate)),
        ("shock_duration".into(), d(cfg.crash.duration)),
        ("vibration_frequency".into(), d(5.0)),
        ("floor_csv".into(), s("")),
        ("run_duration".into(), d(cfg.crash.run_duration)),
        ("control_period".into(), d(cfg.controller.control_period)),
        ("realtime_period".into(), d(0.001)),
        ("physics_step".into(), d(cfg.numerics.time_step)),
        ("command_timeout".into(), d(0.02)),
        ("lockstep_timeout".into(), d(0.5)),
        ("discovery_settle".into(), d(0.5)),
        ("startup_timeout".into(), d(10.0)),
        ("fallback_yield_force".into(), d(0.0)),
        ("output_dir".into(), s("")),
        ("autostart".into(), b(true)),
        ("start_run".into(), b(false)),
        ("exit_after_run".into(), b(false)),
        ("publish_clock".into(), b(true)),
        ("model_config_file".into(), s(model_config_file)),
    ];
    p.extend(seat_node::model_parameters(cfg, None));
    p
}

/// One run's settings.
#[derive(Debug, Clone)]
pub struct RunSettings {
    pub cfg: ModelConfig,
    pub mode: Mode,
    pub suspension: Suspension,
    pub scenario: String,
    pub spec: RunSpec,
    /// Real time: fall back when no valid command came for this long (wall clock), s.
    pub command_timeout: f64,
    /// Lockstep: how long to wait for the answer to one state (wall clock; sim time is frozen
    /// meanwhile) before counting it missing and falling back, s.
    pub lockstep_timeout: f64,
    /// After the controller matched, wait this long for discovery traffic to die down, s.
    pub discovery_settle: f64,
    pub startup_timeout: f64,
    pub fallback_yield_force: f64,
    pub output_dir: String,
    pub exit_after_run: bool,
    pub publish_clock: bool,
}

fn err(name: &str, why: String) -> NodeError {
    NodeError::Param { name: name.into(), why }
}

/// Builds (and so validates) a run from the parameters.
pub fn run_settings(base: &ModelConfig, p: &Params) -> Result<RunSettings, NodeError> {
    let mut cfg = seat_node::config_from_parameters(base, p)?;
    let mode = match param_string(p, "mode")?.as_str() {
        "lockstep" => Mode::Lockstep,
        "realtime" => Mode::Realtime,
        other => return Err(err("mode", format!("`{other}`: allowed lockstep, realtime"))),
    };
    let sus_name = param_string(p, "suspension")?;
    let suspension = Suspension::from_name(&sus_name)
        .ok_or_else(|| err("suspension", format!("`{sus_name}`: allowed hydraulic, passive-mr, semi-active")))?;
    let step = param_f64(p, "physics_step", |v| v > 0.0 && v <= 1e-3, "(0, 0.001] s")?;
    let period = match mode {
        Mode::Lockstep => param_f64(p, "control_period", |v| v > 0.0 && v <= 0.1, "(0, 0.1] s")?,
        Mode::Realtime => param_f64(p, "realtime_period", |v| (1e-4..=0.1).contains(&v), "[0.0001, 0.1] s")?,
    };
    let ratio = period / step;
    if (ratio - ratio.round()).abs() > 1e-6 || ratio.round() < 1.0 {
        let name = if mode == Mode::Lockstep { "control_period" } else { "realtime_period" };
        return Err(err(name, format!("{period} s must be a whole multiple of physics_step {step} s")));
    }
    cfg.numerics.time_step = step;
    cfg.controller.control_period = period;
    let duration = param_f64(p, "run_duration", |v| v > 0.0 && v <= 3600.0, "(0, 3600] s")?;
    let sink_rate = param_f64(p, "sink_rate", |v| v > 0.0 && v <= 100.0, "(0, 100] m/s")?;
    let ts = param_f64(p, "shock_duration", |v| v > 0.0 && v <= 1.0, "(0, 1] s")?;
    let scenario = param_string(p, "scenario")?;
    let mut spec = RunSpec::crash(&cfg, suspension, sink_rate, ts);
    match scenario.as_str() {
        "crash" => {}
        "vibration" => {
            let f = param_f64(p, "vibration_frequency", |v| v > 0.0 && v <= 100.0, "(0, 100] Hz")?;
            spec.excitation = Excitation::Sinusoid { amplitude: cfg.vibration.amplitude, frequency: f };
            spec.gravity = cfg.vibration.gravity;
        }
        "floor_csv" => {
            let path = param_string(p, "floor_csv")?;
            if path.is_empty() {
                return Err(err("floor_csv", "scenario floor_csv needs a CSV path".into()));
            }
            let table = FloorTable::from_csv(std::path::Path::new(&path), sink_rate).map_err(|e| err("floor_csv", e.to_string()))?;
            spec.excitation = Excitation::Table(table);
        }
        other => return Err(err("scenario", format!("`{other}`: allowed crash, vibration, floor_csv"))),
    }
    spec.duration = duration;
    spec.time_step = step;
    spec.control_period = period;
    let fallback = param_f64(
        p,
        "fallback_yield_force",
        |v| (0.0..=cfg.mr_damper.max_yield_force).contains(&v),
        "[0, model.mr_damper.max_yield_force] N",
    )?;
    Ok(RunSettings {
        mode,
        suspension,
        scenario,
        spec,
        command_timeout: param_f64(p, "command_timeout", |v| v > 0.0 && v <= 60.0, "(0, 60] s")?,
        lockstep_timeout: param_f64(p, "lockstep_timeout", |v| v > 0.0 && v <= 60.0, "(0, 60] s")?,
        discovery_settle: param_f64(p, "discovery_settle", |v| (0.0..=60.0).contains(&v), "[0, 60] s")?,
        startup_timeout: param_f64(p, "startup_timeout", |v| (0.0..=3600.0).contains(&v), "[0, 3600] s")?,
        fallback_yield_force: fallback,
        output_dir: param_string(p, "output_dir")?,
        exit_after_run: param_bool(p, "exit_after_run")?,
        publish_clock: param_bool(p, "publish_clock")?,
        cfg,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(p: &mut Params, name: &str, v: ParameterValue) {
        p.iter_mut().find(|(n, _)| n == name).unwrap().1 = v;
    }

    #[test]
    fn defaults_make_the_papers_crash() {
        let cfg = ModelConfig::default();
        let r = run_settings(&cfg, &defaults(&cfg, "")).unwrap();
        assert_eq!(r.mode, Mode::Lockstep);
        assert_eq!(r.suspension, Suspension::SemiActive);
        assert_eq!(r.spec, RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03));
    }

    #[test]
    fn bad_parameters_are_named() {
        let cfg = ModelConfig::default();
        for (name, v, expect) in [
            ("suspension", ParameterValue::String("air".into()), "hydraulic, passive-mr"),
            ("sink_rate", ParameterValue::Double(f64::NAN), "(0, 100]"),
            ("control_period", ParameterValue::Double(1.5e-4), "whole multiple"),
            ("fallback_yield_force", ParameterValue::Double(-5.0), "fallback_yield_force"),
            ("model.head.mass", ParameterValue::Double(0.0), "head.mass"),
            ("mode", ParameterValue::String("fast".into()), "lockstep, realtime"),
        ] {
            let mut p = defaults(&cfg, "");
            set(&mut p, name, v);
            let e = run_settings(&cfg, &p).unwrap_err().to_string();
            assert!(e.contains(expect), "{name}: {e}");
        }
        assert!(is_model_parameter("model.pelvis.mass") && !is_model_parameter("sink_rate"));
    }
}
