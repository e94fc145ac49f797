//! Range checks: a bad value is refused with the key's name and the allowed range (from
//! [`crate::limits`]), never clamped. Quantities that limit each other are checked together, and
//! the message names both.

use serde_json::Value;

use crate::limits::{self, Limit};
use crate::{Config, ModelConfig, Numerics, Scenario};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    #[error("config: {0}")]
    Parse(String),
    #[error("config: {0}")]
    Io(String),
    #[error("config: `{key}` = {value} is out of range: allowed {allowed}")]
    OutOfRange { key: String, value: f64, allowed: String },
    #[error("config: `{}` and `{}`: {why}", keys[0], keys[1])]
    Conflict { keys: [String; 2], why: String },
    #[error("config file {file}: {inner}")]
    InFile { file: String, inner: Box<ConfigError> },
}

impl ConfigError {
    pub(crate) fn in_file(self, path: &std::path::Path) -> Self {
        ConfigError::InFile { file: path.display().to_string(), inner: Box::new(self) }
    }
}

/// A quantity as the caller's user names it (config key, ROS parameter or flag) and its value.
pub type Named<'a> = (&'a str, f64);

/// The window of one run: `period` a whole multiple (>= 1) of `step`, no longer than `duration`,
/// and no more than [`limits::MAX_RECORDED_STEPS`] steps in `duration`. Each value's own range is
/// checked by its [`Limit`]; this checks how they fit together.
pub fn check_window(duration: Named, step: Named, period: Named) -> Result<(), ConfigError> {
    let conflict = |a: Named, b: Named, why: String| ConfigError::Conflict { keys: [a.0.into(), b.0.into()], why };
    for (name, v) in [duration, step, period] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ConfigError::OutOfRange { key: name.into(), value: v, allowed: "finite, > 0 s".into() });
        }
    }
    let ratio = period.1 / step.1;
    if !(ratio.is_finite() && ratio.round() >= 1.0 && (ratio - ratio.round()).abs() < 1e-6) {
        return Err(conflict(period, step, format!("{} s must be a whole multiple (>= 1) of {} s", period.1, step.1)));
    }
    if period.1 > duration.1 * (1.0 + 1e-9) {
        return Err(conflict(period, duration, format!("one period of {} s is longer than the run of {} s", period.1, duration.1)));
    }
    let steps = duration.1 / step.1;
    if steps > limits::MAX_RECORDED_STEPS {
        return Err(conflict(
            duration,
            step,
            format!(
                "{} s at {} s is {steps:.3e} steps: allowed at most {:.0e} (the run keeps every step in memory)",
                duration.1,
                step.1,
                limits::MAX_RECORDED_STEPS
            ),
        ));
    }
    Ok(())
}

/// A half-sine pulse shorter than the run it drives (else the measures would see half a pulse).
pub fn check_pulse(pulse: Named, run: Named) -> Result<(), ConfigError> {
    if pulse.1 < run.1 {
        Ok(())
    } else {
        Err(ConfigError::Conflict {
            keys: [pulse.0.into(), run.0.into()],
            why: format!("the {} s pulse must end within the {} s run", pulse.1, run.1),
        })
    }
}

/// `v` in [0, mr_damper.max_yield_force], naming `name`.
pub fn check_yield_force(name: &str, v: f64, model: &ModelConfig) -> Result<f64, ConfigError> {
    limits::YIELD_FORCE.check(name, v)?;
    let f_max = model.mr_damper.max_yield_force;
    if v > f_max {
        return Err(ConfigError::Conflict {
            keys: [name.into(), "mr_damper.max_yield_force".into()],
            why: format!("{v} N is above F_max = {f_max} N: allowed [0, F_max]"),
        });
    }
    Ok(v)
}

impl ModelConfig {
    /// Checks every value against its [`limits::MODEL`] entry and F0 <= F_max.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (key, value) in self.flatten() {
            let limit = || limits::model(&key).unwrap_or_else(|| panic!("model key `{key}` has no entry in limits::MODEL"));
            match value {
                Value::Number(n) => {
                    limit().check(&key, n.as_f64().unwrap_or(f64::NAN))?;
                }
                Value::Array(a) => {
                    for (i, x) in a.iter().enumerate() {
                        limit().check(&format!("{key}[{i}]"), x.as_f64().unwrap_or(f64::NAN))?;
                    }
                }
                // serde_json has no NaN/inf: a non-finite number comes out as null.
                Value::Null => {
                    limit().check(&key, f64::NAN)?;
                }
                // Readings (model::READINGS, names) are checked by serde.
                _ => {}
            }
        }
        check_yield_force("mr_damper.passive_yield_force", self.mr_damper.passive_yield_force, self)?;
        Ok(())
    }
}

impl Scenario {
    pub fn validate(&self) -> Result<(), ConfigError> {
        let (c, v) = (&self.crash, &self.vibration);
        limits::SINK_RATE.check("crash.sink_rate", c.sink_rate)?;
        limits::PULSE_DURATION.check("crash.duration", c.duration)?;
        limits::RUN_DURATION.check("crash.run_duration", c.run_duration)?;
        limits::VIBRATION_AMPLITUDE.check("vibration.amplitude", v.amplitude)?;
        limits::SETTLE_TIME.check("vibration.settle_time", v.settle_time)?;
        limits::MEASURE_CYCLES.check("vibration.measure_cycles", v.measure_cycles as f64)?;
        limits::SETTLE_TOLERANCE.check("vibration.settle_tolerance", v.settle_tolerance)?;
        check_pulse(("crash.duration", c.duration), ("crash.run_duration", c.run_duration))
    }
}

impl Numerics {
    pub fn validate(&self) -> Result<(), ConfigError> {
        limits::TIME_STEP.check("numerics.time_step", self.time_step)?;
        limits::CONTROL_PERIOD.check("numerics.control_period", self.control_period)?;
        limits::VIBRATION_TIME_STEP.check("numerics.vibration_time_step", self.vibration_time_step)?;
        Ok(())
    }
}

impl Config {
    /// Every range, then the crash run's window (run length, step, period together).
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.model.validate()?;
        self.scenario.validate()?;
        self.numerics.validate()?;
        self.sensors.validate()?;
        check_window(
            ("crash.run_duration", self.scenario.crash.run_duration),
            ("numerics.time_step", self.numerics.time_step),
            ("numerics.control_period", self.numerics.control_period),
        )?;
        // Vibration runs hold F0 over max(control_period, vibration_time_step).
        let (vts, cp) = (self.numerics.vibration_time_step, self.numerics.control_period);
        let ratio = cp.max(vts) / vts;
        if (ratio - ratio.round()).abs() >= 1e-6 {
            return Err(ConfigError::Conflict {
                keys: ["numerics.control_period".into(), "numerics.vibration_time_step".into()],
                why: format!("vibration runs hold F0 over {} s, which must be a whole multiple of the {vts} s step", cp.max(vts)),
            });
        }
        Ok(())
    }
}

/// Looks up a limit by key among every table (model, scenario, numerics, run settings).
pub fn limit(key: &str) -> Option<&'static Limit> {
    limits::model(key).or_else(|| limits::OTHER.iter().chain(crate::SENSOR_LIMITS.iter()).copied().find(|l| l.key == key))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_table_1_and_valid() {
        let c = ModelConfig::default();
        Config::default().validate().unwrap();
        assert_eq!(c.seat.mass, 13.5);
        assert_eq!(c.pelvis.mass, 29.0);
        assert_eq!(c.upper_torso.mass, 21.8);
        assert_eq!(c.viscera.mass, 6.8);
        assert_eq!(c.head.mass, 5.5);
        assert!((c.total_mass() - 76.6).abs() < 1e-12);
        assert_eq!(c.spring.k1, 22600.0);
        assert_eq!(c.cushion.k2c, 37700.0);
        assert_eq!(c.viscera.k4, 2840.0);
        assert_eq!(c.head.k5, 202300.0);
        assert_eq!(c.mr_damper.c1, 750.0);
        assert_eq!(c.cushion.c2c, 159.0);
        assert_eq!([c.pelvis.zeta, c.upper_torso.zeta, c.viscera.zeta, c.head.zeta], [0.25, 0.11, 0.5, 0.1]);
    }

    #[test]
    fn every_model_key_has_one_limit() {
        let keys: Vec<String> = ModelConfig::default().flatten().into_iter().map(|(k, _)| k).collect();
        for k in &keys {
            if !crate::READINGS.iter().any(|(r, _)| r == k) {
                assert!(limits::model(k).is_some(), "{k} has no limit");
            }
        }
        for l in limits::MODEL {
            assert!(keys.iter().any(|k| k == l.key), "limit {} names no model key", l.key);
        }
    }

    #[test]
    fn bad_values_name_key_and_range() {
        for (text, expect) in [
            ("[head]\nmass = -1.0\n", &["head.mass", "> 0 kg"][..]),
            ("[mr_damper]\ntau = 0.0\n", &["mr_damper.tau"]),
            ("[spring]\nk1 = nan\n", &["spring.k1", "NaN"]),
            ("[numerics]\ncontrol_period = 7.5e-5\n", &["numerics.control_period", "numerics.time_step", "whole multiple"]),
            ("[mr_damper]\npassive_yield_force = 2000.0\n", &["passive_yield_force", "max_yield_force"]),
            ("[crash]\nsink_rate = -5.0\n", &["crash.sink_rate", "(0, 100] m/s"]),
            ("[numerics]\ncontrol_period = 2e-4\nvibration_time_step = 1.5e-4\n", &["numerics.vibration_time_step", "whole multiple"]),
            ("[upper_torso]\nk3_stiff = [1.0, inf, 0.0]\n", &["upper_torso.k3_stiff[1]"]),
        ] {
            let e = Config::from_toml_str(text).unwrap_err().to_string();
            assert!(expect.iter().all(|x| e.contains(x)), "{text}: {e}");
        }
    }

    #[test]
    fn a_window_too_big_to_record_names_both_keys() {
        let e = Config::from_toml_str("[crash]\nrun_duration = 3600.0\n[numerics]\ntime_step = 1e-6\ncontrol_period = 1e-4\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("crash.run_duration") && e.contains("numerics.time_step") && e.contains("at most"), "{e}");
        // Each value alone is in range.
        assert!(limits::RUN_DURATION.contains(3600.0) && limits::TIME_STEP.contains(1e-6));
        assert!(check_window(("d", 0.15), ("s", 1e-4), ("p", 1e-3)).is_ok());
        assert!(check_window(("d", 0.15), ("s", 1e-4), ("p", 0.2)).unwrap_err().to_string().contains("longer than the run"));
    }
}
